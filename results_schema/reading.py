"""Open a store's netCDF file (study.nc, summary.nc) with a message, not a traceback, when it is unreadable.

A study.nc cut short (a full disk, a copy interrupted, a file still being
written) makes netCDF4 raise ``OSError: NetCDF: HDF error`` from deep in
xarray; :func:`load_dataset` turns that into :class:`UnreadableStoreFile`,
which names the file and says how to rebuild it.
"""

from .errors import BadInput
from .study_folder import STUDY_FILE, SUMMARY_FILE

#: how each store file is rebuilt, by name
REBUILD = {STUDY_FILE: "`python run.py collect --force --out DIR` rebuilds it from the run files",
           SUMMARY_FILE: "`python run.py analyze --out DIR` rebuilds it from %s" % STUDY_FILE}


class UnreadableStoreFile(BadInput, OSError):
    """A store file exists but is not a readable netCDF file."""


def text_as_str(ds):
    """``ds`` with its text variables as numpy str arrays instead of object arrays of str.

    xarray decodes a UTF-8 char array (how the store writes text,
    :mod:`results_schema.netcdf`) to an object array.  A 0-d object
    variable then breaks ``Dataset.where`` (xarray 2026.9: "'str' object has
    no attribute 'dtype'"), which a selection of one intruder and Γ makes of
    every per-intruder text; a str array does not.
    """
    from .netcdf import is_text
    text = [name for name, var in ds.variables.items() if var.dtype == object and is_text(var.values)]
    if not text:
        return ds
    out = ds.copy()
    for name in text:
        converted = ds[name].astype(str)
        if name in ds.coords:
            out = out.assign_coords({name: converted})
        else:
            out[name] = converted
    return out


def integers_widened(ds):
    """``ds`` with every integer variable stored narrower than int64 (a summary's flags in int8) as int64.

    The code computes with int64 (:class:`results_schema.layout.Var`
    ``dtype``); a file may store a flag or a count in fewer bytes
    (``storage``).  Widened on reading, a sum or a difference of flags
    cannot wrap around as int8 arithmetic would, and every reader gets the
    values and types it had before the files were narrowed.
    """
    narrow = [name for name, var in ds.variables.items() if var.dtype.kind in "iu" and var.dtype.itemsize < 8]
    if not narrow:
        return ds
    out = ds.copy()
    for name in narrow:
        wide = ds[name].astype("int64")
        if name in ds.coords:
            out = out.assign_coords({name: wide})
        else:
            out[name] = wide
    return out


def load_dataset(path):
    """The dataset at ``path``, loaded into memory and the file closed.

    Raises
    ------
    UnreadableStoreFile
        If the file is not readable netCDF (truncated, or not netCDF at all).
    FileNotFoundError
        If it does not exist (the caller says what makes it).
    """
    import os

    import xarray as xr
    if not os.path.exists(path):
        raise FileNotFoundError(path)
    try:
        with xr.open_dataset(path) as ds:
            return integers_widened(text_as_str(ds.load()))
    except (OSError, ValueError, KeyError) as err:
        name = os.path.basename(path)
        how = REBUILD.get(name, "rebuild it with the stage that writes it").replace(
            "DIR", os.path.dirname(path) or ".")
        raise UnreadableStoreFile("%s is not a readable netCDF file (%s): it may be truncated or still being "
                                  "written; %s" % (path, err, how)) from None
