"""How a store's netCDF files are written: one encoding for ``study.nc``, ``summary.nc`` and the snapshots.

A real CF checker (``cfchecks``, tests/test_cf_checker.py) reads what is
written here, and its rules decide the encoding:

- **Text is a char array** (CF 1.8 §2.2): a netCDF-4 variable-length
  string is a type the conventions do not list, and ``cfchecks`` 4.1
  crashes on a string coordinate.  xarray writes a char array with a
  ``string<N>`` dimension and reads it back as text.
- **A coordinate has no fill value** (§2.5.1: missing values are not
  allowed in a coordinate variable).
- **A float variable fills with NaN**, and is compressed unless the
  caller says not to (the snapshots: particle positions hardly compress).

"""

import numpy as np


def _missing(value):
    """Whether an element of an object array of text is missing (None or NaN)."""
    return value is None or (isinstance(value, float) and value != value)


def is_text(array):
    """Whether an array holds text: numpy unicode or bytes, or objects of which every non-missing one is str.

    A missing value (None or NaN) in an object array of text is written as
    the empty string (a char array has no fill value here).
    """
    kind = array.dtype.kind
    if kind in "US":
        return True
    if kind == "O":
        present = [v for v in np.asarray(array).ravel() if not _missing(v)]
        return bool(present) and all(isinstance(v, str) for v in present)
    return False


def encoding(ds, compress=True):
    """The ``encoding`` argument of ``Dataset.to_netcdf`` for a store file.

    Parameters
    ----------
    ds : xarray.Dataset
    compress : bool
        zlib level 4 on float data variables.

    Returns
    -------
    dict
        Variable name to its encoding.
    """
    out = {}
    for name, var in ds.variables.items():
        enc = {}
        if name in ds.coords:
            enc["_FillValue"] = None
        if is_text(var.values):
            enc.update(dtype="S1", _FillValue=None)
        elif var.dtype.kind == "f" and name not in ds.coords:
            enc["_FillValue"] = np.nan
            if compress:
                enc.update(zlib=True, complevel=4)
        out[name] = enc
    return out


def write_dataset(ds, path, compress=True):
    """Write ``ds`` to ``path`` (netCDF-4) with :func:`encoding`.

    The callers write to a temporary name and rename it
    (:func:`results_schema.atomic.atomic_path`), so that a run that dies
    leaves the old file or the new one.

    Parameters
    ----------
    ds : xarray.Dataset
    path : str
    compress : bool
        See :func:`encoding`.
    """
    ds = _missing_text_as_empty(ds)
    ds.to_netcdf(path, engine="netcdf4", format="NETCDF4", encoding=encoding(ds, compress))


def _missing_text_as_empty(ds):
    """``ds`` with None or NaN in a text variable replaced by '' (a char array has no other missing value)."""
    out = ds
    for name, var in ds.variables.items():
        if var.dtype.kind != "O" or name in ds.indexes or not is_text(var.values):
            continue
        values = np.asarray(var.values)
        missing = np.asarray(np.frompyfunc(_missing, 1, 1)(values), dtype=bool)
        if missing.any():
            if out is ds:
                out = ds.copy()
            out[name] = var.copy(data=np.where(missing, "", values))
    return out
