"""Collect the run files of a study into ``DIR/study.nc`` and ``DIR/snapshots/``.

The study puts every run on a common time grid: the coarsest record interval
among the runs, from 0 to the longest recorded time, by linear interpolation;
a run's values past its last record (and failed or missing runs) are NaN.
Its dimensions are intruder, gamma and seed (every combination of their
values), then ``variant`` if the sweep varies other parameters, then time.
``variant`` holds the combinations of those parameters' values that the
sweep has (:meth:`orchestrator.sweep_spec.Sweep.variants`), not their product,
and each of them is a coordinate on it; every other run parameter is a
scalar coordinate (all with units and long names, from
:mod:`results_schema.parameters`).  A cell that is no run of the sweep has
status ``'absent'`` (``'missing'`` is a run of the sweep not done yet);
``amplitude`` follows from gamma, freq and gravity, on (gamma,) or (gamma,
variant).  Every recorded series of the layout is copied; the folded tilt
``tilt_folded`` is derived from ``tilt`` and the run's intruder
(:mod:`results_schema.tilt`).  Names, units and long names come from
:mod:`results_schema.layout` (whose docstring describes the study) and
:mod:`results_schema.study_extras`; the result is checked with
:func:`results_schema.validate.validate` before it is written (atomically).
"""

import hashlib
import json
import logging
import os
import shutil
from collections import OrderedDict

import h5py
import numpy as np
import xarray as xr

from results_schema import cf, layout, netcdf
from results_schema import parameters as P
from results_schema import study_extras
from results_schema.errors import SinktiltError
from results_schema.tilt import fold_intruder_tilt
from results_schema.run_file import validate_run_file
from results_schema.validate import validate

from results_schema.atomic import atomic_path
from .journal import last_ends, now_iso, read_journal
from .records import RunRecord
from .sweep_spec import Sweep
from results_schema.states import FAILED, MISSING, OK, STUDY_STATUSES, study_status
from .sweep_runner import stored_sweep

#: bump when collection changes what it writes from the same inputs
#: (3: the ``variant`` dimension, 'absent' cells, every parameter a coordinate)
COLLECTOR_VERSION = 4

#: debug messages (``run.py -v``) say what was read, set aside and written, and why
LOG = logging.getLogger("sinktilt")

#: Every per-run variable of a study: the layout's, then those read from run attributes.
RUN_VARS = OrderedDict(list(layout.STUDY_RUN_VARS.items()) + list(study_extras.STUDY_RUN_ATTR_VARS.items()))


class CollectError(SinktiltError, RuntimeError):
    """Collection could not produce a valid study."""


class RunData(object):
    """What collection needs from one valid run file."""

    def __init__(self, path):
        self.path = path
        with h5py.File(path, "r") as h5:
            self.attrs = OrderedDict((k, _py(v)) for k, v in h5.attrs.items())
            self.params = json.loads(self.attrs.pop("parameters"))
            self.series = OrderedDict((name, np.asarray(h5["series"][name][()], dtype="float64"))
                                      for name in layout.RUN_SERIES)
            self.has_snapshots = "snapshots" in h5 and len(h5["snapshots"]) > 0


def _py(value):
    """An HDF5 attribute as plain Python (JSON-able)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):
        return [_py(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def sweep_from_files(store):
    """A sweep of the valid run files found in ``DIR/runs`` (when no sweep is recorded)."""
    records = []
    if os.path.isdir(store.runs_dir):
        for name in sorted(os.listdir(store.runs_dir)):
            if not name.endswith(".h5"):
                continue
            path = os.path.join(store.runs_dir, name)
            problems = validate_run_file(path)
            if problems:
                LOG.debug("collect: %s: not a valid run file, not collected: %s", path, "; ".join(problems[:3]))
                continue
            with h5py.File(path, "r") as h5:
                params = json.loads(_py(h5.attrs["parameters"]))
            records.append(RunRecord(P.normalize(params), path))
    return Sweep("", records, {}, "runs found in %s" % store.runs_dir, kind="files", source=store.runs_dir)


#: Below this many runs collection reads the files in this process: a pool
#: of worker processes costs more than it saves.
PARALLEL_MIN_RUNS = 64


def collect_jobs(jobs, n):
    """Worker processes to read ``n`` run files with (``jobs``: None = the cores, at most 8)."""
    if jobs is None:
        jobs = min(os.cpu_count() or 1, 8)
    return 1 if n < PARALLEL_MIN_RUNS else max(1, min(jobs, n))


def _map(function, tasks, jobs):
    """``[function(t) for t in tasks]``, in ``jobs`` worker processes when there are enough tasks."""
    jobs = collect_jobs(jobs, len(tasks))
    if jobs == 1:
        return [function(t) for t in tasks]
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(function, tasks, chunksize=max(1, len(tasks) // (4 * jobs))))


def _read_if_valid(task):
    """``(path, run_id)`` -> (its :class:`RunData` or None, the file's problems)."""
    path, run_id = task
    if not os.path.exists(path):
        return None, []
    problems = validate_run_file(path, expected_run_id=run_id)
    return (None if problems else RunData(path)), problems


def run_states(sweep, store, jobs=None, say=None):
    """Status of every run of the sweep.

    Parameters
    ----------
    sweep : Sweep
    store : Store
    jobs : int, optional
        Worker processes that read the files (:func:`collect_jobs`).
    say : callable, optional
        Told of every run file that exists but does not validate (a
        checksum that fails, a truncated file): it is set aside as
        ``<run_id>.h5.invalid``, never collected, and the run counts as
        missing, so a resume reruns it.

    Returns
    -------
    OrderedDict
        run_id -> (status, RunData or None, last journal ``end`` entry or None);
        status is 'ok' (valid file), 'failed' (last attempt failed) or
        'missing' (never attempted, or interrupted).
    """
    ends = last_ends(read_journal(store.journal_path))
    read = _map(_read_if_valid, [(store.run_file(r.run_id), r.run_id) for r in sweep.records], jobs)
    states = OrderedDict()
    for record, (data, problems) in zip(sweep.records, read):
        end = ends.get(record.run_id)
        if problems:
            path = store.run_file(record.run_id)
            shutil.move(path, path + ".invalid")
            if say:
                say("collect: run %s: set aside as %s.invalid, not collected: %s"
                    % (record.run_id, os.path.basename(path), "; ".join(problems[:3])))
        status = study_status(data is not None, end.get("outcome") if end else None)
        states[record.run_id] = (status, data, end)
        LOG.debug("collect: run %s (%s): %s", record.run_id, sweep.label(record),
                  _how_read(store.run_file(record.run_id), status, data, end, problems))
    return states


def _how_read(path, status, data, end, problems):
    """What collection made of one run's file, for the debug log: read (its records), set aside, or absent and why."""
    if data is not None:
        time = data.series["time"]
        return "%s: read %s (%d records to t = %.4g s)" % (status, path, time.size, time[-1] if time.size else np.nan)
    if problems:
        return "%s: %s set aside, %d problems" % (status, path, len(problems))
    last = ("its last attempt in the journal ended %s (%s)" % (end.get("outcome"), end.get("end"))) if end \
        else "never started, by the journal"
    return "%s: no %s; %s" % (status, path, last)


def other_model_runs(sweep, store):
    """{model version: run files} of the run files in ``store`` that no record of ``sweep`` names, by the model
    that wrote them, for the versions other than this code's (empty if every file is this model's or named).

    A run id hashes the model version and the model's defaults, so an archive of an earlier model names
    its runs by ids this code no longer computes from the same sweep: its files are there, but are not
    this sweep's runs.
    """
    import glob
    named = set(store.run_file(r.run_id) for r in sweep.records)
    out = OrderedDict()
    for path in sorted(glob.glob(os.path.join(store.runs_dir, "*.h5"))):
        if path in named:
            continue
        try:
            with h5py.File(path, "r") as h5:
                version = int(h5.attrs.get("model_version", -1))
        except (OSError, ValueError, TypeError):
            continue
        if version != P.PARAMETERS_VERSION:
            out.setdefault(version, []).append(path)
    return out


def collected_run_ids(study):
    """The ids of the completed ('ok') runs of a collected study (a set)."""
    status = study["status"].values.ravel().astype(str)
    ids = study["run_id"].values.ravel().astype(str)
    return set(i for i, st in zip(ids, status) if st == OK)


def _coord_values(sweep, name):
    """The sorted distinct values of parameter ``name`` among the sweep's runs (an array)."""
    return _parameter_array(name, sorted(set(r.params[name] for r in sweep.records)))


def _parameter_array(name, values):
    """``values`` of parameter ``name`` as an array of its type (float64, int64 or text)."""
    kind = P.PARAMETERS[name].kind
    if kind is float:
        return np.array(values, dtype="float64")
    if kind in (int, bool):
        return np.array([int(v) for v in values], dtype="int64")
    return np.array(values, dtype=object)


def _coord_attrs(name):
    if name in layout.STUDY_COORDS:
        return layout.STUDY_COORDS[name].attrs()
    param = P.PARAMETERS[name]
    if param.kind is str:   # text has no units (CF 1.8 section 3.1), as layout.Var.attrs
        return {"long_name": param.doc}
    return {"units": param.units or "1", "long_name": param.doc}


def time_grid(runs):
    """The common time grid (s) of a list of :class:`RunData`.

    The step is the coarsest record interval among the runs (each run's
    median interval), from 0 to the longest recorded time.
    """
    if not runs:
        return np.zeros(0)
    steps = [float(np.median(np.diff(r.series["time"]))) for r in runs]
    step = max(steps)
    end = max(float(r.series["time"][-1]) for r in runs)
    count = int(np.floor(end / step + 1e-6)) + 1
    return np.arange(count) * step


def interpolate(grid, time, values):
    """``values(time)`` linearly interpolated on ``grid``, NaN outside the recorded span."""
    out = np.full(grid.shape, np.nan)
    if time.size == 0:
        return out
    tol = 1e-9 * max(1.0, abs(float(time[-1])))
    inside = (grid >= time[0] - tol) & (grid <= time[-1] + tol)
    out[inside] = np.interp(grid[inside], time, values)
    return out


def provenance(record, status, data, end, store):
    """The JSON text of a run's provenance."""
    info = OrderedDict([("run_id", record.run_id), ("status", status), ("parameters", record.params)])
    if data is not None:
        info["file"] = os.path.relpath(data.path, store.root) if store else data.path
        info["attributes"] = data.attrs
    if end is not None and status != OK:
        info["last_attempt"] = OrderedDict((k, end.get(k)) for k in (
            "outcome", "exit_status", "message", "log", "log_tail", "start", "end", "host"))
    return json.dumps(info, default=str)


def build_study(sweep, states, store=None):
    """Build the study dataset (not written).

    Parameters
    ----------
    sweep : Sweep
    states : mapping
        As returned by :func:`run_states`.
    store : Store, optional
        For relative file names in the provenance.

    Returns
    -------
    xarray.Dataset
        Dims intruder, gamma, seed (dense), ``variant`` if the sweep varies
        other parameters (the combinations it has, labelled, each of those
        parameters a coordinate on it), and time; every other id parameter
        a scalar coordinate (:func:`parameter_coords`).  Cells that are no
        run of the sweep have status ``'absent'``; ``missing_runs`` and
        ``failed_runs`` list runs of the sweep.
    """
    variants = sweep.variants()
    extra = list(variants.names)
    dims = list(layout.STUDY_RUN_DIMS) + ([layout.VARIANT] if extra else [])
    coords = OrderedDict()
    for name in layout.STUDY_RUN_DIMS:
        coords[name] = (name, _coord_values(sweep, name), _coord_attrs(name))
    if extra:
        coords[layout.VARIANT] = (layout.VARIANT, np.array(variants.labels, dtype=object),
                                  layout.VARIANT_COORD.attrs())
    coords.update(parameter_coords(sweep, variants))
    shape = tuple(len(coords[d][1]) for d in dims)
    index = dict((d, dict((v, i) for i, v in enumerate(coords[d][1].tolist()))) for d in layout.STUDY_RUN_DIMS)
    variant_of = dict(zip(sweep.run_ids, variants.index))

    ok_runs = [data for status, data, _ in states.values() if status == OK]
    grid = time_grid(ok_runs)
    time_attrs = dict(layout.STUDY_COORDS["time"].attrs())
    time_attrs["comment"] = ("common grid: the coarsest record interval among the runs, from 0 to the longest "
                             "run; linear interpolation; NaN past a run's end and for failed, missing or "
                             "absent runs")
    coords["time"] = ("time", grid, time_attrs)

    series_decl = OrderedDict(list(layout.STUDY_SERIES.items()) + list(study_extras.STUDY_DERIVED_SERIES.items()))
    data_vars = OrderedDict()
    for name in series_decl:
        data_vars[name] = np.full(shape + (grid.size,), np.nan)
    run_vars = OrderedDict()
    for name, var in RUN_VARS.items():
        if var.dtype == "str":
            run_vars[name] = np.full(shape, "", dtype=object)
        else:
            run_vars[name] = np.full(shape, np.nan)
    # every cell is no run of the sweep until a run of the sweep fills it
    run_vars["status"][...] = str(layout.ABSENT)
    by_id = sweep.by_id()
    failed, missing = [], []
    for run_id, (status, data, end) in states.items():
        record = by_id[run_id]
        cell = tuple(index[d][_key(record.params[d])] for d in layout.STUDY_RUN_DIMS)
        if extra:
            cell += (variant_of[run_id],)
        run_vars["run_id"][cell] = run_id
        run_vars["status"][cell] = str(status)   # plain text: xarray refuses a mix of str and its subclasses
        run_vars["provenance"][cell] = provenance(record, status, data, end, store)
        if status == FAILED:
            failed.append(run_id)
        elif status == MISSING:
            missing.append(run_id)
        if data is None:
            continue
        time = data.series["time"]
        for name in layout.STUDY_SERIES:
            data_vars[name][cell] = interpolate(grid, time, data.series[name])
        # folded on the common grid, so that tilt_folded is exactly the fold of the study's tilt
        data_vars["tilt_folded"][cell] = fold_intruder_tilt(
            data_vars["tilt"][cell], record.params["intruder"],
            record.params["intruder_height"] / record.params["intruder_diameter"])
        for name, var in RUN_VARS.items():
            if name in ("run_id", "status", "provenance"):
                continue
            if name == "recorded_duration":
                run_vars[name][cell] = float(time[-1])
                continue
            value = data.attrs.get(name, record.params.get(name))
            if var.dtype == "str":
                run_vars[name][cell] = "" if value is None else str(value)
            else:
                run_vars[name][cell] = _float(value)

    variables = OrderedDict()
    for name, var in series_decl.items():
        variables[name] = (dims + ["time"], data_vars[name], var.attrs())
    for name, var in RUN_VARS.items():
        variables[name] = (dims, run_vars[name], var.attrs())
    coords["amplitude"] = _amplitude(coords, extra)

    attrs = OrderedDict([
        ("schema_version", layout.SCHEMA_VERSION),
        ("model_version", single_model_version(run_vars["model_version"])),
        ("title", sweep.title or "sinktilt study %s" % sweep.name),
        ("preset", sweep.name if sweep.kind == "preset" else ""),
        ("sweep", json.dumps(sweep.describe(), default=str)),
        ("failed_runs", json.dumps(failed)),
        ("missing_runs", json.dumps(missing)),
        ("sweep_kind", sweep.kind),
        ("varied", json.dumps(list(sweep.varied))),
        (layout.LAYOUT_ATTR, layout.LAYOUT_VARIANT),
        ("created", now_iso()),
    ])
    attrs.update(cf.global_attrs("run.py collect"))
    # runs made by different run scripts (script_sha256) are flagged, not hidden
    scripts = sorted(set(str(data.attrs.get("script_sha256", "")) for data in ok_runs))
    attrs["run_script_sha256"] = json.dumps(scripts)
    attrs["mixed_run_scripts"] = int(len(scripts) > 1)
    return xr.Dataset(variables, coords=coords, attrs=attrs)


def parameter_coords(sweep, variants):
    """The coordinates of the run parameters other than intruder, gamma and seed.

    Parameters
    ----------
    sweep : Sweep
    variants : orchestrator.sweep_spec.Variants
        ``sweep.variants()``.

    Returns
    -------
    OrderedDict
        Coordinate name (:func:`results_schema.study_extras.parameter_coord_name`)
        -> ``(dims, values, attrs)``: on ``variant`` for the parameters in
        ``variants.names``, scalar for every other id parameter (its one
        value in the sweep).  ``freq`` is always there (NaN for a sweep
        without runs); units and long name from :func:`_coord_attrs`.
    """
    coords = OrderedDict()
    for name in P.ID_PARAMETERS:
        if name in layout.STUDY_RUN_DIMS:
            continue
        coord = study_extras.parameter_coord_name(name)
        if name in variants.names:
            k = variants.names.index(name)
            coords[coord] = (layout.VARIANT, _parameter_array(name, [v[k] for v in variants.values]),
                             _coord_attrs(name))
        elif sweep.records:
            coords[coord] = ((), _parameter_array(name, [sweep.records[0].params[name]])[0], _coord_attrs(name))
    if "freq" not in coords:
        coords["freq"] = ((), np.nan, _coord_attrs("freq"))
    return coords


def _amplitude(coords, extra):
    """The ``amplitude`` coordinate: on (gamma,), or (gamma, variant) where freq or gravity vary."""
    gamma = np.asarray(coords["gamma"][1], dtype="float64")
    freq = np.asarray(coords["freq"][1], dtype="float64")
    gravity = np.asarray(coords["gravity"][1], dtype="float64") if "gravity" in coords else 9.81
    if "freq" in extra or "gravity" in extra:
        amplitude = P.shaking_amplitude(gamma[:, None], freq, gravity)
        dims = ("gamma", layout.VARIANT)
    else:
        amplitude = P.shaking_amplitude(gamma, freq, gravity)
        dims = ("gamma",)
    return dims, np.asarray(amplitude, dtype="float64"), layout.STUDY_COORDS["amplitude"].attrs()


def single_model_version(versions):
    """The one model version of a study's runs (the current one if none ran yet).

    Run ids hash the model version, so a sweep's run files all come from one
    model; this is the check that it stays so: runs of several models in one
    study raise, instead of being compared silently.

    Raises
    ------
    CollectError
        If the runs were made by more than one model version.
    """
    found = sorted(set(int(v) for v in np.asarray(versions, dtype=float).ravel() if np.isfinite(v)))
    if len(found) > 1:
        raise CollectError("runs from model versions %s in one study: rerun them with one version of "
                           "yade_scripts/ (results_schema.parameters.PARAMETERS_VERSION)"
                           % ", ".join(map(str, found)))
    return found[0] if found else P.PARAMETERS_VERSION


def _key(value):
    if isinstance(value, bool):
        return int(value)
    return value


def _float(value):
    try:
        return float(value)
    except (TypeError, ValueError):
        return np.nan


def inputs_fingerprint(sweep, states):
    """A hash of everything a study is built from (sweep, run files, failures)."""
    parts = [COLLECTOR_VERSION, layout.SCHEMA_VERSION, sweep.name, sweep.kind, sweep.run_ids]
    for run_id, (status, data, end) in states.items():
        if data is not None:
            stat = os.stat(data.path)
            parts.append([run_id, status, stat.st_size, stat.st_mtime_ns])
        else:
            parts.append([run_id, status, (end or {}).get("end")])
    return hashlib.sha256(json.dumps(parts, default=str).encode("utf-8")).hexdigest()


def write_netcdf(ds, path, compress=True):
    """Write ``ds`` as a store file (:mod:`results_schema.netcdf`), atomically (temporary name, then rename).

    ``compress=False`` for the per-run snapshots.  They are a cache, never
    archived (.gitignore: collect rebuilds them from the run files), so
    their bytes never reach the pack, and zlib would cost each file 8-27 ms
    more CPU (2000 to 8200 grains) to save 29-33 % of a local disk's bytes
    (docs/performance.md §15; at the issue-15 target of collecting 1000
    runs in a minute that is up to 27 s more).
    """
    with atomic_path(path) as tmp:
        netcdf.write_dataset(ds, tmp, compress=compress)


def collect(store, sweep=None, say=print, force=False, jobs=None, warn=None):
    """Collect ``store``'s runs into ``DIR/study.nc`` and ``DIR/snapshots/``.

    A ``study.nc`` that holds more completed runs than the run files now
    give (one was set aside as invalid, or deleted) is not overwritten by the
    smaller study unless ``force``: :class:`CollectError` says which runs it
    would lose.

    Parameters
    ----------
    store : Store
    sweep : Sweep, optional
        Default: the sweep recorded in ``DIR/sweep.json``, else the valid run
        files found in ``DIR/runs``.
    say : callable
        Told of progress.
    force : bool
        Rebuild even if ``study.nc`` is up to date, or if it would shrink.
    warn : callable, optional
        Told of every run file set aside (default: ``say``); the command
        line's goes to standard error whatever ``-q`` says.
    jobs : int, optional
        Worker processes reading run files and writing snapshots (default:
        the cores, at most 8; one below :data:`PARALLEL_MIN_RUNS` runs).

    Returns
    -------
    str
        The path of ``study.nc``.

    Raises
    ------
    CollectError
        If there is nothing to collect, or the built dataset does not
        validate (a bug: every problem is listed).
    """
    if sweep is None:
        sweep = stored_sweep(store)
    if sweep is None:
        sweep = sweep_from_files(store)
        say("collect: no sweep recorded in %s; collecting the %d valid run files in %s"
            % (store.sweep_path, len(sweep.records), store.runs_dir))
    if not sweep.records:
        raise CollectError("nothing to collect in %s: no sweep and no valid run files" % store.root)
    LOG.debug("collect: %d runs of the %s %r (%s), from %s", len(sweep.records), sweep.kind, sweep.name,
              sweep.source or "no file", store.runs_dir)
    states = run_states(sweep, store, jobs, warn or say)
    snapshots = write_snapshots(sweep, states, store, jobs)
    fingerprint = inputs_fingerprint(sweep, states)
    LOG.debug("collect: inputs %s (sweep, run files' sizes and times, journal)%s", fingerprint[:12],
              "; --force: rebuilding whatever study.nc holds" if force else "")
    if not force and os.path.exists(store.study_path):
        try:
            with xr.open_dataset(store.study_path, engine="netcdf4") as old:
                LOG.debug("collect: %s was built from inputs %s", store.study_path,
                          str(old.attrs.get("inputs_sha256", "unrecorded"))[:12])
                if old.attrs.get("inputs_sha256") == fingerprint:
                    say("collect: %s is up to date (%d runs)" % (store.study_path, len(states)))
                    return store.study_path
                before = collected_run_ids(old)
        except (OSError, ValueError, KeyError):
            before = set()
        now = set(run_id for run_id, (status, _, _) in states.items() if status == OK)
        lost = sorted(before - now)
        older = other_model_runs(sweep, store) if lost else {}
        if lost and older:
            raise CollectError(
                "collect: the run files in %s were written by model %s (%s files); this code is model %d, whose "
                "run ids for the same sweep differ, so it cannot collect them again. %s stays the record of "
                "those runs, and their snapshots cannot be rebuilt by this code: check out a commit of that "
                "model (`git log -S \"PARAMETERS_VERSION = %s\" -- results_schema/parameters.py`) to collect them"
                % (store.runs_dir, "/".join("%d" % v for v in older), "/".join("%d" % len(f) for f in older.values()),
                   P.PARAMETERS_VERSION, store.study_path, sorted(older)[-1]))
        if lost:
            raise CollectError(
                "collect: %s holds %d completed runs that the run files no longer give (%s%s): it is kept as it "
                "is. Rerun them (`run.py sweep` with the same runs), or `run.py collect --force` to write the "
                "smaller study" % (store.study_path, len(lost), ", ".join(lost[:5]), ", ..." if len(lost) > 5
                                   else ""))
    ds = build_study(sweep, states, store)
    ds.attrs["inputs_sha256"] = fingerprint
    problems = validate(ds, kind="study")
    if problems:
        raise CollectError("the collected study does not validate:\n" + "\n".join("  - " + p for p in problems))
    write_netcdf(ds, store.study_path)
    counts = OrderedDict((s, 0) for s in STUDY_STATUSES)
    for status, _, _ in states.values():
        counts[status] += 1
    variants = "; %d variants" % ds.sizes[layout.VARIANT] if layout.VARIANT in ds.dims else ""
    say("collect: wrote %s (%s%s; %d time points; %d snapshot files)"
        % (store.study_path, ", ".join("%d %s" % (n, s) for s, n in counts.items()), variants, ds.sizes["time"],
           snapshots))
    return store.study_path


def write_snapshots(sweep, states, store, jobs=None):
    """Write ``DIR/snapshots/<run_id>.nc`` for every ok run with snapshots; return how many exist.

    A snapshot file newer than its run file is kept as it is.
    """
    by_id = sweep.by_id()
    count = 0
    todo = []
    for run_id, (status, data, _) in states.items():
        if status != OK or not data.has_snapshots:
            continue
        count += 1
        path = store.snapshot_file(run_id)
        if not (os.path.exists(path) and os.path.getmtime(path) >= os.path.getmtime(data.path)):
            todo.append((data, by_id[run_id], path))
    if todo:
        os.makedirs(store.snapshots_dir, exist_ok=True)
        _map(_write_snapshot, todo, jobs)
    LOG.debug("collect: snapshots of %d runs: %d written to %s, %d kept (newer than their run files)", count,
              len(todo), store.snapshots_dir, count - len(todo))
    return count


def _write_snapshot(task):
    """``(RunData, RunRecord, path)``: build the run's snapshot dataset and write it."""
    data, record, path = task
    write_netcdf(build_snapshot(data, record), path, compress=False)


#: the series whose first and last values a snapshot file keeps as ``pose_initial`` and ``pose_final``
SNAPSHOT_POSE = ("center_x", "center_y", "center_z", "tilt", "tilt_azimuth")


def build_snapshot(data, record):
    """The snapshot dataset of one run (dims snapshot, particle, xyz)."""
    groups = OrderedDict()
    times = OrderedDict()
    with h5py.File(data.path, "r") as h5:
        for name in layout.SNAPSHOTS:
            if name in h5["snapshots"]:
                group = h5["snapshots"][name]
                groups[name] = dict((f, np.asarray(group[f][()])) for f in layout.SNAPSHOT_FIELDS)
                times[name] = _float(_py(group.attrs.get("time", np.nan)))
        # the intruder's pose at the first and last record: a smooth intruder has no member sphere in the
        # snapshot, so the figures draw its envelope there (sinktilt/plots/intruder_outline.py)
        series = h5["series"]
        pose = np.array([np.asarray(series[name][()], dtype=float) for name in SNAPSHOT_POSE])
    count = max(len(g["radius"]) for g in groups.values())
    variables = OrderedDict()
    for field, var in layout.SNAPSHOT_FIELDS.items():
        integer = var.dtype.startswith("int")
        shape = (len(layout.SNAPSHOTS), count) + ((3,) if "xyz" in var.dims else ())
        # -1 marks "no particle" where the two snapshots differ in size (a flag's int8 holds it)
        array = np.full(shape, -1 if integer else np.nan, dtype=var.dtype if integer else "float64")
        for i, name in enumerate(layout.SNAPSHOTS):
            if name in groups:
                values = groups[name][field]
                array[i, :len(values)] = values
        variables[field] = (("snapshot",) + var.dims, array, var.attrs())
    coords = {
        "snapshot": ("snapshot", np.array(layout.SNAPSHOTS, dtype=object),
                     {"long_name": "when: start ('initial') or end ('final') of shaking"}),
        "particle": ("particle", np.arange(count, dtype="int64"), {"units": "1", "long_name": "particle index"}),
        "xyz": ("xyz", np.array(["x", "y", "z"], dtype=object), {"long_name": "component"}),
    }
    params = record.params
    attrs = OrderedDict([
        ("schema_version", layout.SCHEMA_VERSION),
        ("run_id", record.run_id), ("intruder", params["intruder"]),
        ("gamma", params["gamma"]), ("seed", params["seed"]),
        ("amplitude", P.shaking_amplitude(params["gamma"], params["freq"], params["gravity"])),
        ("geometry", params["geometry"]),
        ("box_y", params["box_y"]),  # the period of a bed periodic along y (sinktilt.plots.snapshots)
        ("time_initial", times.get("initial", np.nan)), ("time_final", times.get("final", np.nan)),
        ("pose_names", " ".join(SNAPSHOT_POSE)),
        ("pose_initial", pose[:, 0] if pose.shape[1] else np.full(len(SNAPSHOT_POSE), np.nan)),
        ("pose_final", pose[:, -1] if pose.shape[1] else np.full(len(SNAPSHOT_POSE), np.nan)),
        ("parameters", json.dumps(params, sort_keys=True)),
    ])
    return xr.Dataset(variables, coords=coords, attrs=attrs)
