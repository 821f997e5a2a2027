"""Write the archived stores in the present encoding, their values untouched (issue 29).

    .venv/bin/python validation/migrate_format.py [--check] [NAME ...]

Archives written before the store's encoding was fixed for a real CF
checker keep text as netCDF-4 variable-length strings with ``units = ""``
(``cfchecks`` 4.1 crashes on them), give their coordinates a
``_FillValue``, and their summaries name the measured start tilt
``initial_tilt``, the run parameter's name, so that ``xr.merge([study,
summary])`` fails.  For every ``validation/*/study.nc`` and ``summary.nc``
(or those of the NAMEs given) that differs, this rewrites it through the
one writer, :func:`results_schema.netcdf.write_dataset` (text as char
arrays, no fill value on a coordinate), with:

- no ``units`` attribute on a text variable;
- ``time`` without ``standard_name`` and ``axis``: it is the time since the
  shaking started, in s, with no reference date, so not a CF time axis
  (CF 1.8 §4.4; ``cfchecks`` calls it an error);
- a summary's ``initial_tilt`` variable renamed ``start_tilt`` (where the
  study holds the parameter ``initial_tilt`` as a coordinate);
- a history line naming this script.

Every variable's values and its other attributes are compared before and
after (as the project reads them, :func:`results_schema.reading.load_dataset`),
and the old file is kept unless all are the same.  Run twice, it changes
nothing the second time.  With ``--check`` it writes nothing and exits 1 if
a file would change.
"""

import argparse
import datetime
import os
import sys

import netCDF4
import numpy as np
import xarray as xr

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from migrate_attrs import archived_files  # noqa: E402  (validation/, beside this script)
from results_schema import netcdf  # noqa: E402
from results_schema.atomic import atomic_path  # noqa: E402
from results_schema.reading import load_dataset  # noqa: E402
from results_schema.study_folder import SUMMARY_FILE  # noqa: E402

#: the summary's old name of the measured start tilt, and its present one (results_schema.summary_layout)
RENAMED = {"initial_tilt": "start_tilt"}
#: the study's time coordinate, and the attributes that declared it a CF time axis
TIME = "time"
TIME_AXIS_ATTRS = ("standard_name", "axis")
WHAT = "validation/migrate_format.py: written in the present encoding (text as char arrays, no fill value on " \
       "coordinates), values unchanged"


def _needs(path):
    """What is out of date in one file: a list of reasons (empty if none)."""
    reasons = []
    with netCDF4.Dataset(path) as ds:
        coords = set()
        for name, var in ds.variables.items():
            coords.update(getattr(var, "coordinates", "").split())
        for name, var in ds.variables.items():
            text = var.dtype is str
            if text:
                reasons.append("text %r as a variable-length string" % name)
            if text and "units" in var.ncattrs():
                reasons.append("text %r has units" % name)
            if (name in ds.dimensions or name in coords) and "_FillValue" in var.ncattrs():
                reasons.append("coordinate %r has a _FillValue" % name)
            if name == TIME and any(k in var.ncattrs() for k in TIME_AXIS_ATTRS):
                reasons.append("%r declared a CF time axis without a reference date" % name)
        if os.path.basename(path) == SUMMARY_FILE:
            for old in RENAMED:
                # the parameter is a scalar; the measured value lies on the run dimensions
                if old in ds.variables and ds.variables[old].ndim > 0:
                    reasons.append("the measured %r under the parameter's name" % old)
    return reasons


def _raw(path):
    """The file as xarray decodes it without time or fill decoding: the values compared."""
    with xr.open_dataset(path, decode_times=False, decode_timedelta=False) as ds:
        return ds.load()


def migrate(path, now, write=True):
    """Rewrite one file in the present encoding; the reasons it needed it (empty: it did not)."""
    reasons = _needs(path)
    if not reasons or not write:
        return reasons
    before = _raw(path)
    ds = before.copy()
    renamed = _renamed(path, before)
    for old, new in renamed.items():
        if old in ds.coords:
            ds = ds.reset_coords(old)  # a measured value, not a coordinate (summary_layout)
        ds = ds.rename({old: new})
    for name in ds.variables:
        if netcdf.is_text(ds[name].values):
            ds[name].attrs.pop("units", None)
        # the old file's encoding (its coordinates list, chunks, fill values) is not carried over:
        # write_dataset gives the present one
        ds[name].encoding = {}
    if TIME in ds.variables:
        for key in TIME_AXIS_ATTRS:
            ds[TIME].attrs.pop(key, None)
    history = ds.attrs.get("history", "")
    ds.attrs["history"] = "%s: %s" % (now, WHAT) + ("\n" + history if history else "")
    with atomic_path(path) as tmp:
        netcdf.write_dataset(ds, tmp)
        after = _raw(tmp)
        problems = _differences(before, after, renamed)
        if problems:
            raise SystemExit("%s: not rewritten, the new file differs: %s" % (path, "; ".join(problems[:5])))
    load_dataset(path)  # readable as the project reads it
    return reasons


def _renamed(path, ds):
    """{old: new} of the measured values of a summary stored under a parameter's name."""
    if os.path.basename(path) != SUMMARY_FILE:
        return {}
    return dict((o, n) for o, n in RENAMED.items() if o in ds.variables and ds[o].ndim > 0)


def _differences(before, after, renamed):
    """Where ``after`` differs from ``before`` beyond the renames, the text units and the history."""
    problems = []
    for name in before.variables:
        new = renamed.get(name, name)
        if new not in after.variables:
            problems.append("%s missing" % name)
            continue
        a, b = before[name], after[new]
        if a.dims != b.dims:
            problems.append("%s dims %s -> %s" % (name, a.dims, b.dims))
            continue
        if a.dtype.kind in "fc":
            same = np.array_equal(a.values, b.values, equal_nan=True)
        else:
            same = np.array_equal(np.asarray(a.values).astype(str), np.asarray(b.values).astype(str))
        if not same:
            problems.append("%s values" % name)
        kept = dict((k, v) for k, v in a.attrs.items() if not (k == "units" and netcdf.is_text(a.values))
                    and not (name == TIME and k in TIME_AXIS_ATTRS))
        if {k: str(v) for k, v in kept.items()} != {k: str(v) for k, v in b.attrs.items()}:
            problems.append("%s attributes" % name)
    extra = [k for k in after.attrs if k != "history" and str(after.attrs[k]) != str(before.attrs.get(k))]
    if extra:
        problems.append("global attributes %s" % extra)
    return problems


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("names", nargs="*", help="only these archives (validation/NAME)")
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a file would change")
    args = parser.parse_args(argv)
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    files = [p for p in archived_files() if not args.names or os.path.basename(os.path.dirname(p)) in args.names]
    changed = 0
    for path in files:
        reasons = migrate(path, now, write=not args.check)
        if reasons:
            changed += 1
            print("%s %s: %s" % ("would rewrite" if args.check else "rewrote", os.path.relpath(path, HERE),
                                 "; ".join(reasons[:3])
                                 + (" ..." if len(reasons) > 3 else "")))
    print("%d of %d archived files %s" % (changed, len(files), "would change" if args.check else "changed"))
    return 1 if (args.check and changed) else 0


if __name__ == "__main__":
    sys.exit(main())
