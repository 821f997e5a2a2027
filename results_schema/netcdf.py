"""How a store's netCDF files are written: one encoding for ``study.nc``, ``summary.nc`` and the snapshots.

A real CF checker (``cfchecks``, tests/test_cf_checker.py) reads what is
written here, and its rules decide the encoding:

- **Text is a char array** (CF 1.8 §2.2): a netCDF-4 variable-length
  string is a type the conventions do not list, and ``cfchecks`` 4.1
  crashes on a string coordinate.  xarray writes a char array with a
  ``string<N>`` dimension and reads it back as text.
- **A coordinate has no fill value** (§2.5.1: missing values are not
  allowed in a coordinate variable).
- **A float variable fills with NaN.**

Every array of at least :data:`COMPRESS_MIN_BYTES` is compressed (zlib
level 4 after the byte shuffle), whatever it holds: floats, integers and
text alike (the ``provenance`` JSON of a 225-run study, 1.07 MB, takes
0.06 MB).  A smaller one is stored contiguous and uncompressed, because
netCDF-C keeps a compressed variable's chunks in a version-1 B-tree whose
first node alone takes 2.6-3.6 kB, more than zlib can save on a few hundred
bytes (docs/performance.md §15 has the numbers: the smoke study's summary
took 462 kB with its floats compressed, and takes 194 kB).  An integer that the layout
declares a narrower ``storage`` type for (:class:`results_schema.layout.Var`:
the summary's 0/1 flags in int8) is written in it, after a check that every
value fits.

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


#: An array smaller than this (bytes as stored) is written contiguous and uncompressed: see the module's
#: docstring.  Measured on the smoke study's two files and six archived ones (docs/performance.md §15): of the
#: thresholds 2, 4, 8, 16 and 64 kB, 4 kB gave each file's smallest size, or one within 1 kB of it.
COMPRESS_MIN_BYTES = 4096
#: How an array of at least COMPRESS_MIN_BYTES is compressed: zlib after the byte shuffle, as the run files
#: (yade_scripts/output.py COMPRESSION)
ZLIB = dict(zlib=True, complevel=4, shuffle=True)


def stored_bytes(values, dtype=None):
    """The bytes an array takes in the file before compression: text as a char array of its longest UTF-8 string.

    Parameters
    ----------
    values : numpy.ndarray
    dtype : numpy.dtype or str, optional
        The type it is stored in (default its own).
    """
    values = np.asarray(values)
    if is_text(values):
        longest = max([len(str(v).encode("utf-8")) for v in values.ravel() if not _missing(v)] + [1])
        return values.size * longest
    return values.size * np.dtype(dtype or values.dtype).itemsize


def encoding(ds, compress=True, declared=None):
    """The ``encoding`` argument of ``Dataset.to_netcdf`` for a store file.

    Parameters
    ----------
    ds : xarray.Dataset
    compress : bool
        zlib (:data:`ZLIB`) on every array of at least
        :data:`COMPRESS_MIN_BYTES`; ``False`` compresses nothing (the
        snapshots, which are not archived: orchestrator.collect.write_netcdf).
    declared : mapping of name to results_schema.layout.Var, optional
        The layout's declarations: an integer variable declared with a
        narrower ``storage`` type is written in it.

    Returns
    -------
    dict
        Variable name to its encoding.

    Raises
    ------
    ValueError
        If a value does not fit its declared storage type (:meth:`results_schema.layout.Var.stored`).
    """
    out = {}
    for name, var in ds.variables.items():
        enc = {}
        if name in ds.coords:
            enc["_FillValue"] = None
        dtype = None
        if is_text(var.values):
            enc.update(dtype="S1", _FillValue=None)
        elif var.dtype.kind == "f" and name not in ds.coords:
            enc["_FillValue"] = np.nan
        elif var.dtype.kind in "iu" and declared is not None and name in declared \
                and declared[name].storage != declared[name].dtype:
            # the check that every value fits: numpy would wrap one that does not
            dtype = declared[name].stored(var.values, name).dtype
            enc["dtype"] = dtype
        if compress and var.ndim and stored_bytes(var.values, dtype) >= COMPRESS_MIN_BYTES:
            enc.update(ZLIB)
        out[name] = enc
    return out


def write_dataset(ds, path, compress=True, declared=None):
    """Write ``ds`` to ``path`` (netCDF-4) with :func:`encoding`.

    The callers write to a temporary name and rename it
    (:func:`results_schema.atomic.atomic_path`), so that a run that dies
    leaves the old file or the new one.

    Parameters
    ----------
    ds : xarray.Dataset
    path : str
    compress, declared
        See :func:`encoding`.
    """
    ds = _missing_text_as_empty(ds)
    ds.to_netcdf(path, engine="netcdf4", format="NETCDF4", encoding=encoding(ds, compress, declared))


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
