"""Validation of collected datasets (``study.nc``, ``summary.nc``) with xarray.

:func:`validate` checks a dataset against the declarations of a layout
module and returns every problem at once.  The declarations are read
generically from the module's upper-case names:

``<KIND>_COORDS``    mapping name -> Var: required coordinates
``<KIND>_ATTRS``     names (or mapping) of required global attributes
``<KIND>_RUN_DIMS``  the run dimensions that ``RUN`` in a Var's dims stands for
                     (default: :data:`results_schema.layout.STUDY_RUN_DIMS`)
``<KIND>_*``         any other mapping name -> Var: required data variables

``kind="study"`` reads :mod:`results_schema.layout` and
:mod:`results_schema.study_extras` (the ``STUDY_*`` names);
any other kind reads ``results_schema/<kind>_layout.py`` (for ``"summary"``,
``summary_layout.py``, written by the analysis), imported only when asked
for; if that module has no ``<KIND>_`` names, all its upper-case names are
used.  ``RUN`` expands to the run dimensions followed by the extra run
dimensions of the dataset (dimensions no declaration names: ``variant``, or
in a study collected before it the other parameters a sweep varies), in the
dataset's order.  A coordinate declared without dimensions (``freq``) may lie
on the extra dimensions (``freq`` on ``variant`` when a sweep varies it).

A study's ``status`` values must be those of
:data:`results_schema.layout.CELL_STATUSES`, and its ``failed_runs`` and
``missing_runs`` must list exactly the runs of the sweep
(:func:`results_schema.study_extras.is_design_run`) with those statuses: an
'absent' cell is no run, neither missing nor failed.

Needs xarray: virtual environment only (YADE's interpreter uses
:mod:`results_schema.run_file`).
"""

import importlib
import json
from collections.abc import Mapping

from . import layout, netcdf, states, study_extras

RUN = layout.RUN


def _is_var(obj):
    return all(hasattr(obj, a) for a in ("units", "long_name", "dtype", "dims"))


def declarations(kind="study"):
    """The declarations of ``kind``.

    Returns
    -------
    dict
        ``coords`` (name -> Var), ``variables`` (name -> Var), ``attrs``
        (list of names), ``run_dims`` (tuple), ``schema_version`` (str or None).

    Raises
    ------
    ValueError
        If the layout module of ``kind`` cannot be imported.
    """
    if kind == "study":
        modules = [layout, study_extras]
    else:
        name = "results_schema.%s_layout" % kind
        try:
            modules = [importlib.import_module(name)]
        except ImportError as err:
            raise ValueError("no declarations for kind %r: cannot import %s (%s)" % (kind, name, err))
    prefix = kind.upper() + "_"
    found = {"coords": {}, "variables": {}, "attrs": [], "run_dims": None,
             "schema_version": getattr(modules[0], "SCHEMA_VERSION", None)}
    for module, name in _declared_names(modules, prefix):
        value = getattr(module, name)
        suffix = name[len(prefix):] if name.startswith(prefix) else name
        if isinstance(value, Mapping) and value and all(_is_var(v) for v in value.values()):
            if suffix.endswith("COORDS"):
                found["coords"].update(value)
            elif suffix.endswith("ATTRS"):
                found["attrs"].extend(value)
            else:
                found["variables"].update(value)
        elif isinstance(value, (tuple, list)) and all(isinstance(v, str) for v in value):
            if suffix.endswith("RUN_DIMS"):
                found["run_dims"] = tuple(value)
            elif suffix.endswith("ATTRS"):
                found["attrs"].extend(value)
    if found["run_dims"] is None:
        found["run_dims"] = tuple(layout.STUDY_RUN_DIMS)
    return found


def _declared_names(modules, prefix):
    """(module, name) of the declarations: the ``prefix`` names, else all upper-case names."""
    out = []
    for module in modules:
        names = [n for n in dir(module) if n.startswith(prefix)]
        if not names:
            names = [n for n in dir(module) if n.isupper() and not n.startswith("_")]
        out.extend((module, n) for n in names)
    return out


def _dtype_ok(values, dtype):
    kind = values.dtype.kind
    if dtype.startswith("float"):
        return kind == "f"
    if dtype.startswith("int"):
        return kind in "iu"
    if dtype == "bool":
        return kind in "biu"
    if dtype == "str":
        if kind in "US":
            return True
        if kind == "O":
            flat = values.ravel()
            return all(isinstance(v, str) for v in flat[:50])
        return False
    return True


def validate(ds, kind="study"):
    """Check ``ds`` against the declarations of ``kind``.

    Parameters
    ----------
    ds : xarray.Dataset
    kind : str
        'study' (``study.nc``) or 'summary' (``summary.nc``), or another
        kind with a ``results_schema/<kind>_layout.py``.

    Returns
    -------
    list of str
        Every problem found (missing coordinate or variable, wrong dims,
        wrong dtype, wrong or missing units, missing long_name, missing
        attribute, unlabelled dimension...); empty if ``ds`` is valid.
    """
    import xarray as xr

    if not isinstance(ds, xr.Dataset):
        return ["not an xarray.Dataset: %r" % type(ds).__name__]
    decl = declarations(kind)
    problems = []
    run_dims = decl["run_dims"]

    named = set(run_dims)
    for var in list(decl["coords"].values()) + list(decl["variables"].values()):
        named.update(d for d in var.dims if d != RUN)
    extras = [d for d in ds.dims if d not in named]

    def expand(dims):
        out = []
        for d in dims:
            out.extend(list(run_dims) + extras if d == RUN else [d])
        return tuple(out)

    for name in decl["attrs"]:
        if name not in ds.attrs:
            problems.append("attribute %r missing" % name)
    version = decl["schema_version"]
    if version is not None and "schema_version" in ds.attrs and str(ds.attrs["schema_version"]) != version:
        problems.append("attribute 'schema_version' is %r, expected %r" % (ds.attrs["schema_version"], version))
    for name in ("sweep", "failed_runs", "missing_runs"):
        if name in decl["attrs"] and name in ds.attrs:
            try:
                json.loads(ds.attrs[name])
            except (TypeError, ValueError):
                problems.append("attribute %r is not JSON text" % name)

    for name, var in decl["coords"].items():
        if name not in ds.coords:
            problems.append("coordinate %r missing" % name)
            continue
        actual = tuple(ds[name].dims)
        expected = expand(var.dims)
        allowed = [expected]
        if name in extras:
            allowed.append((name,))
        if RUN not in var.dims:
            # e.g. amplitude: (gamma,) plus variant (or an older study's freq) where the sweep varies freq;
            # freq: () or (variant,)
            present = tuple(d for d in actual if d in extras)
            allowed.append(expected + present)
        if actual not in allowed:
            problems.append("coordinate %r has dims %s, expected %s" % (name, actual, expected))
        problems.extend(_check_var("coordinate", name, ds[name], var))

    for name, var in decl["variables"].items():
        if name not in ds.variables:
            problems.append("variable %r missing" % name)
            continue
        actual = tuple(ds[name].dims)
        expected = expand(var.dims)
        allowed = [expected]
        if RUN not in var.dims:
            # per-intruder or per-gamma values gain the sweep's extra run dims, after the listed ones
            allowed.append(expected + tuple(d for d in actual if d in extras))
        if actual not in allowed:
            problems.append("variable %r has dims %s, expected %s" % (name, actual, expected))
        problems.extend(_check_var("variable", name, ds[name], var))

    for dim in list(run_dims) + extras:
        if dim not in ds.dims:
            if any(RUN in v.dims or dim in v.dims for v in decl["variables"].values()):
                problems.append("dimension %r missing" % dim)
            continue
        if dim not in ds.coords:
            problems.append("dimension %r has no coordinate (its values are unlabelled)" % dim)
        elif not ds.indexes[dim].is_unique:
            problems.append("coordinate %r has repeated values, so selection by label is ambiguous" % dim)

    if kind == "study":
        problems.extend(_status_problems(ds))

    declared = set(decl["coords"]) | set(decl["variables"])
    for name in ds.variables:
        if name in declared:
            continue
        attrs = ds[name].attrs
        if "units" not in attrs and not netcdf.is_text(ds[name].values):
            problems.append("%s %r has no units" % ("coordinate" if name in ds.coords else "variable", name))
        if not attrs.get("long_name"):
            problems.append("%s %r has no long_name" % ("coordinate" if name in ds.coords else "variable", name))
    return problems


def _status_problems(ds):
    """A study's statuses against its ``failed_runs`` and ``missing_runs`` (list of str)."""
    if "status" not in ds.variables or "run_id" not in ds.variables:
        return []
    problems = []
    status = [str(v) for v in ds["status"].values.ravel()]
    run_id = [str(v) for v in ds["run_id"].values.ravel()]
    unknown = sorted(set(status) - set(layout.CELL_STATUSES))
    if unknown:
        problems.append("variable 'status' has values %s, expected %s"
                        % (", ".join(repr(u) for u in unknown), ", ".join(repr(str(c)) for c in layout.CELL_STATUSES)))
    for name, wanted in (("failed_runs", states.FAILED), ("missing_runs", states.MISSING)):
        try:
            listed = json.loads(ds.attrs[name])
        except (KeyError, TypeError, ValueError):
            continue
        if not isinstance(listed, list):
            continue
        found = set(r for s, r in zip(status, run_id) if s == wanted and study_extras.is_design_run(s, r))
        if set(str(r) for r in listed) != found:
            problems.append("attribute %r lists %d runs, but %d runs of the sweep have status %r"
                            % (name, len(listed), len(found), wanted))
    return problems


def _check_var(what, name, array, var):
    problems = []
    attrs = array.attrs
    if "units" not in attrs:
        # text has none (Var.attrs); a store written before that said units = ''
        if var.units != "":
            problems.append("%s %r has no units (expected %r)" % (what, name, var.units))
    elif str(attrs["units"]) != var.units:
        problems.append("%s %r has units %r, expected %r" % (what, name, attrs["units"], var.units))
    if not attrs.get("long_name"):
        problems.append("%s %r has no long_name" % (what, name))
    if not _dtype_ok(array.values, var.dtype):
        problems.append("%s %r has dtype %s, expected %s" % (what, name, array.dtype, var.dtype))
    return problems
