"""Reading the store for the figures: study, summary, snapshots, and labels.

Everything a figure needs goes through here, so that the figures read only
``DIR/study.nc``, ``DIR/summary.nc`` and ``DIR/snapshots/`` and tolerate a
variable that is absent (they say so on themselves instead of failing).
The runs of a study are the cells of :func:`design_runs` (a cell with status
'absent' is no run of the sweep); the figures show one ``variant``
(:func:`first_of_extra_dims`), :func:`load_full_store` gives them all.
"""

import glob
import json
import os

import numpy as np
import xarray as xr

from results_schema.errors import BadInput
from results_schema.layout import VARIANT
from results_schema import shapes, states
from results_schema.study_extras import is_design_run
from results_schema.study_folder import STUDY_FILE, SUMMARY_FILE, Study


#: Display order of the intruders (others follow in study order): the shape table's bodies.
INTRUDER_ORDER = shapes.BODIES

#: Units shown on the axes instead of the stored SI units, with the factor.
_DISPLAY_UNITS = {"m": ("mm", 1e3), "m/s": ("mm/s", 1e3)}


class MissingInputError(BadInput, FileNotFoundError):
    """A store file the figures or report need is absent."""


def _open(path):
    # load and close: the figures must not keep the store's files open
    # (another stage may rewrite them) and read every value more than once
    from results_schema.reading import load_dataset
    return load_dataset(path)


def require_files(out_dir, names):
    """Raise :class:`MissingInputError` naming every absent file of ``names``."""
    missing = [os.path.join(out_dir, n) for n in names if not os.path.exists(os.path.join(out_dir, n))]
    if missing:
        raise MissingInputError(
            "missing input file%s: %s (run `python run.py collect/analyze --out %s` first)"
            % ("s" if len(missing) > 1 else "", ", ".join(missing), out_dir))


def load_full_store(out_dir):
    """Open the whole study and summary of a store: every variant (the report counts its runs so).

    Parameters
    ----------
    out_dir : str
        The store directory holding ``study.nc`` and ``summary.nc``.

    Returns
    -------
    study, summary : xarray.Dataset
        Loaded into memory, files closed.

    Raises
    ------
    MissingInputError
        Naming every missing file.
    """
    folder = Study(out_dir)
    require_files(out_dir, [STUDY_FILE, SUMMARY_FILE])
    return _open(folder.study_path), _open(folder.summary_path)


def load_store(out_dir):
    """Open the study and the summary of a store, as the figures are drawn.

    Parameters
    ----------
    out_dir : str
        The store directory holding ``study.nc`` and ``summary.nc``.

    Returns
    -------
    study, summary : xarray.Dataset
        Loaded into memory, files closed; one value kept of the run
        dimensions beyond intruder, gamma and seed
        (:func:`first_of_extra_dims`; :func:`load_full_store` keeps them all).

    Raises
    ------
    MissingInputError
        Naming every missing file.
    """
    study, summary = load_full_store(out_dir)
    return first_of_extra_dims(study), first_of_extra_dims(summary)


#: The dimensions the figures plot against; any other is a swept parameter.
PLOTTED_DIMS = ("intruder", "gamma", "seed", "time")
#: Attribute naming the extra dimensions the figures reduced to one value.
EXTRA_DIMS_NOTE = "figures_extra_dims"


def first_of_extra_dims(ds):
    """Keep one value of every run dimension beyond intruder, gamma, seed.

    The figures are drawn against Γ for each intruder; a sweep over another
    parameter (a frequency, say) would need a figure per value.  Until then
    they show one value and say so (attribute :data:`EXTRA_DIMS_NOTE`): of
    ``variant``, the combination with the most runs of the sweep
    (:func:`design_runs`; the first of those tied), so that a base with a
    few one-change variants shows the base; of an older study's other
    dimensions, the first value.  The study and its summary have the same
    runs, so they keep the same variant.
    """
    extra = [d for d in ds.dims if d not in PLOTTED_DIMS]
    if not extra:
        return ds
    chosen = dict((d, 0) for d in extra)
    if VARIANT in chosen and isinstance(ds, xr.Dataset) and "status" in ds.variables:
        design = design_runs(ds)
        counts = design.sum([d for d in design.dims if d != VARIANT]).values
        chosen[VARIANT] = int(np.argmax(counts))
    note = ", ".join("%s = %s" % (d, ds[d].values[i] if d in ds.coords else i) for d, i in chosen.items())
    reduced = ds.isel(chosen)
    reduced.attrs[EXTRA_DIMS_NOTE] = note
    return reduced


def snapshot_paths(out_dir):
    """Map run_id -> path of the snapshot files in ``out_dir/snapshots`` (sorted)."""
    paths = sorted(glob.glob(os.path.join(Study(out_dir).snapshots_dir, "*.nc")))
    return dict((os.path.splitext(os.path.basename(p))[0], p) for p in paths)


def load_snapshot(path):
    """Open one snapshot file (loaded, closed)."""
    return _open(path)


def get(ds, name):
    """The variable ``name`` of ``ds`` or None if the dataset lacks it."""
    if ds is None or name not in ds.variables:
        return None
    return ds[name]


def intruders(ds):
    """The intruder labels of a dataset, No-ring first (list of str)."""
    if ds is None or "intruder" not in ds.coords:
        return []
    present = [str(v) for v in np.atleast_1d(ds["intruder"].values)]
    ordered = [n for n in INTRUDER_ORDER if n in present]
    return ordered + [n for n in present if n not in ordered]


def intruder_name(intruder):
    """Display name of an intruder label (a label the shape table does not know is shown as it is)."""
    return shapes.label(intruder)


def ok_runs(study):
    """Boolean DataArray (intruder, gamma, seed): the run completed ('ok')."""
    status = get(study, "status")
    if status is None:
        # no status recorded: a run counts if it has any depth value
        return study["depth"].notnull().any("time")
    return status.astype(str) == str(states.OK)


def design_runs(study):
    """Boolean DataArray over the run dims: the cell is a run of the sweep (done or not).

    Every count of runs counts these: a cell with status 'absent' (or, in an
    older study, 'missing' without a run id) is no run
    (:func:`results_schema.study_extras.is_design_run`).
    """
    status = get(study, "status")
    if status is None:
        return ok_runs(study)
    run_id = get(study, "run_id")
    ids = run_id.values if run_id is not None else np.full(status.shape, None, dtype=object)
    flags = np.vectorize(is_design_run, otypes=[bool])(status.values, ids)
    return xr.DataArray(flags, dims=status.dims, coords=status.coords)


def display(values, units):
    """Values and units as shown on the axes (metres become millimetres).

    Parameters
    ----------
    values : array_like or float
    units : str
        The stored units (the variable's ``units`` attribute).

    Returns
    -------
    values : numpy.ndarray or float
    units : str
    """
    shown, factor = _DISPLAY_UNITS.get(units, (units, 1.0))
    return np.asarray(values, dtype=float) * factor, shown


def units_of(da, default=""):
    """The ``units`` attribute of a DataArray (``default`` if absent)."""
    if da is None:
        return default
    return str(da.attrs.get("units", default))


def axis_label(text, units):
    """An axis label ``text [units]``; dimensionless quantities say so."""
    if units in ("1", "", None):
        return "%s (dimensionless)" % text
    if units == "degree":
        units = "°"
    return "%s [%s]" % (text, units)


def gamma_label(study=None):
    """Axis label of Gamma (units from the study's ``gamma`` coordinate)."""
    units = units_of(get(study, "gamma"), "1")
    return axis_label("Γ = A(2πf)²/g", units)


def intruder_height(study, intruder):
    """Median recorded intruder height (m) of an intruder's runs, or None."""
    height = get(study, "intruder_height")
    if height is None or intruder not in intruders(study):
        return None
    values = np.asarray(height.sel(intruder=intruder).values, dtype=float)
    values = values[np.isfinite(values)]
    return float(np.median(values)) if values.size else None


def gammas(ds):
    """The Gamma values of a dataset (float array)."""
    return np.asarray(ds["gamma"].values, dtype=float)


def seed_count(ok, intruder):
    """Number of seeds with at least one completed run of ``intruder``."""
    sub = ok.sel(intruder=intruder)
    return int(sub.any("gamma").sum()) if "seed" in sub.dims else int(bool(sub.any()))


def provenance(study, intruder, gamma, seed):
    """The provenance record of one run as one flat dict ({} if absent).

    The collector nests the run file's attributes under ``attributes`` and a
    failed run's last attempt under ``last_attempt``; both are merged in, the
    top-level keys (run_id, status, parameters) taking precedence.
    """
    prov = get(study, "provenance")
    if prov is None:
        return {}
    try:
        text = str(prov.sel(intruder=intruder, gamma=gamma, seed=seed).values)
    except KeyError:
        return {}
    return provenance_record(text)


def provenance_record(text):
    """One run's provenance text (JSON) as one flat dict ({} if empty or not JSON); see :func:`provenance`."""
    try:
        text = str(text)
        record = json.loads(text) if text.strip() else {}
    except ValueError:
        return {}
    if not isinstance(record, dict):
        return {}
    flat = {}
    for nested in ("attributes", "last_attempt"):
        if isinstance(record.get(nested), dict):
            flat.update(record[nested])
    flat.update((k, v) for k, v in record.items() if k not in ("attributes", "last_attempt"))
    return flat


def run_values(summary, name, intruder):
    """Per-run values of a summary variable for one intruder, or None.

    Returns
    -------
    xarray.DataArray or None
        Dims (gamma, seed), with runs the summary left out (``included``
        false) set to NaN.
    """
    da = get(summary, name)
    if da is None or intruder not in intruders(summary):
        return None
    da = da.sel(intruder=intruder)
    included = get(summary, "included")
    if included is not None and set(included.dims) >= set(da.dims):
        da = da.where(included.sel(intruder=intruder).astype(bool))
    return da


def scalar(summary, name, intruder):
    """A per-intruder scalar of the summary as float (NaN if absent)."""
    da = get(summary, name)
    if da is None:
        return float("nan")
    if "intruder" in da.dims:
        if intruder not in intruders(summary):
            return float("nan")
        da = da.sel(intruder=intruder)
    try:
        return float(da.values)
    except (TypeError, ValueError):
        return float("nan")


def text(summary, name, intruder):
    """A per-intruder text variable of the summary ('' if absent)."""
    da = get(summary, name)
    if da is None:
        return ""
    if "intruder" in da.dims:
        if intruder not in intruders(summary):
            return ""
        da = da.sel(intruder=intruder)
    value = da.values
    if isinstance(value, bytes):
        value = value.decode("utf-8", "replace")
    return str(value) if value is not None else ""
