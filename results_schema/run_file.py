"""Validation of a raw run file (``DIR/runs/<run_id>.h5``).

Needs only h5py and numpy, so YADE's interpreter can check what it wrote and
the orchestrator can decide whether a run is done ("done" means the file
exists and validates).
"""

import json
import os

from . import layout
from . import states
from . import parameters as _parameters


def read_parameters(h5):
    """Return the parameter record stored in an open run file (dict)."""
    return json.loads(h5.attrs["parameters"])


#: Attribute of every series and snapshot array: SHA-256 of its stored bytes
CHECKSUM_ATTR = "sha256"
#: Run files of this schema on carry checksums (older archives do not)
CHECKSUMS_SINCE_SCHEMA = 3


def checksum(array):
    """SHA-256 (hex) of an array's bytes, as stored (its dtype, C order)."""
    import hashlib
    import numpy as np
    return hashlib.sha256(np.ascontiguousarray(array).tobytes()).hexdigest()


def _checksum_problem(path, where, dataset, required):
    """A problem if ``dataset``'s bytes do not match its checksum ('' if they do, or it has none and needs none)."""
    stored = dataset.attrs.get(CHECKSUM_ATTR)
    if stored is None:
        return "%s: %s has no checksum" % (path, where) if required else ""
    try:
        values = dataset[()]
    except OSError as err:
        # a damaged compressed chunk does not inflate: h5py cannot give the values to check
        return "%s: %s could not be read to check its checksum (%s; the file was altered or truncated)" % (
            path, where, err)
    if _text(stored) != checksum(values):
        return "%s: %s does not match its checksum (the file was altered or truncated)" % (path, where)
    return ""


def validate_run_file(path, expected_run_id=None):
    """Check a run file against :mod:`results_schema.layout`.

    Parameters
    ----------
    path : str
        The HDF5 file.
    expected_run_id : str, optional
        If given, the file's ``run_id`` attribute must equal it.

    Returns
    -------
    list of str
        Every problem found; empty if the file is valid.
    """
    import h5py

    if not os.path.exists(path):
        return ["%s: no such file" % path]
    problems = []
    try:
        h5 = h5py.File(path, "r")
    except (OSError, IOError) as err:
        return ["%s: not a readable HDF5 file (%s)" % (path, err)]
    try:
        with h5:
            _inspect(h5, path, expected_run_id, problems)
    except (OSError, KeyError, ValueError) as err:
        # h5py raises these on a truncated or corrupted file
        problems.append("%s: unreadable content (%s: %s)" % (path, type(err).__name__, err))
    return problems


def _inspect(h5, path, expected_run_id, problems):
    """Append to ``problems`` what is wrong in the open run file ``h5``."""
    import numpy as np
    # h5py looks each name up in the file: read the names once (a tenth of
    # the time of collecting 1000 runs went on these lookups)
    attrs = h5.attrs
    present = set(attrs.keys())
    for name in layout.RUN_ATTRS:
        if name not in present:
            problems.append("%s: attribute %r missing" % (path, name))
    try:
        # files from before model versions were recorded are model 1
        version = int(attrs["model_version"]) if "model_version" in present else 1
    except (TypeError, ValueError):
        problems.append("%s: model_version %r is not an integer" % (path, attrs["model_version"]))
        version = _parameters.PARAMETERS_VERSION
    if "parameters" not in present:
        problems.append("%s: attribute 'parameters' missing" % path)
    elif version != _parameters.PARAMETERS_VERSION:
        # an archive of another model: its parameters and id follow that
        # model's table and defaults, which this one cannot check
        pass
    else:
        try:
            record = _parameters.normalize(read_parameters(h5))
            if "run_id" in present and _parameters.run_id(record) != _text(attrs["run_id"]):
                problems.append("%s: run_id %r does not match its parameters" % (path, _text(attrs["run_id"])))
        except (ValueError, TypeError) as err:
            hint = ""
            if "unknown parameter" in str(err):
                # the run script wrote a parameter this process does not know: the
                # repository changed under a running sweep, or the file is newer
                hint = (" (written by a newer yade_scripts/ than this Python process's "
                        "results_schema; if the repository was updated during the sweep, "
                        "rename the .h5.invalid files back and rerun the sweep)")
            problems.append("%s: stored parameters do not validate: %s%s" % (path, err, hint))
    schema = _text(attrs["schema_version"]) if "schema_version" in present else ""
    if schema and schema not in layout.READABLE_RUN_SCHEMAS:
        problems.append("%s: schema_version %r, expected one of %s"
                        % (path, schema, ", ".join(layout.READABLE_RUN_SCHEMAS)))
    if "status" in present and _text(attrs["status"]) != states.OK:
        problems.append("%s: status %r" % (path, _text(attrs["status"])))
    if expected_run_id is not None and "run_id" in present and _text(attrs["run_id"]) != expected_run_id:
        problems.append("%s: run_id %r, expected %r" % (path, _text(attrs["run_id"]), expected_run_id))
    if "series" not in h5:
        problems.append("%s: group 'series' missing" % path)
        return
    required = schema.isdigit() and int(schema) >= CHECKSUMS_SINCE_SCHEMA
    series = h5["series"]
    stored = set(series.keys())
    lengths = set()
    for name, var in layout.RUN_SERIES.items():
        if name not in stored:
            problems.append("%s: series %r missing" % (path, name))
            continue
        data = series[name]
        if data.ndim != 1:
            problems.append("%s: series %r has %d dimensions, expected 1" % (path, name, data.ndim))
        lengths.add(data.shape[0] if data.ndim else -1)
        if _text(data.attrs.get("units", "")) != var.units:
            problems.append("%s: series %r units %r, expected %r"
                            % (path, name, _text(data.attrs.get("units", "")), var.units))
        for bad in (_type_problem(path, "series %r" % name, data, var),
                    _checksum_problem(path, "series %r" % name, data, required)):
            if bad:
                problems.append(bad)
    if len(lengths) > 1:
        problems.append("%s: series have different lengths %s" % (path, sorted(lengths)))
    if "time" in stored and series["time"].ndim == 1:
        time = series["time"][()]
        if time.size < 2:
            problems.append("%s: fewer than 2 records" % path)
        elif not np.all(np.diff(time) > 0):
            problems.append("%s: time is not increasing" % path)
    if "snapshots" in h5:
        for snap in h5["snapshots"]:
            problems.extend(_field_problems(path, h5["snapshots"][snap], layout.SNAPSHOT_FIELDS, required,
                                            "snapshot %r lacks %%r" % snap, "snapshot %r field %%r" % snap))
    if "frames" in h5:
        group = h5["frames"]
        problems.extend(_field_problems(path, group, layout.FRAME_FIELDS, required, "frames lack %r",
                                        "frames field %r"))
        if all(field in group for field in ("time", "position", "radius")):
            n_frames, n_particles = group["time"].shape[0], group["radius"].shape[0]
            if group["position"].shape != (n_frames, n_particles, 3):
                problems.append("%s: frames position has shape %s, not (%d frames, %d particles, 3)"
                                % (path, group["position"].shape, n_frames, n_particles))


def _field_problems(path, group, fields, required, lacks, where):
    """What is wrong with the arrays ``fields`` of one HDF5 group: one missing (``lacks % field``) or not
    matching its checksum (named ``where % field``)."""
    out = []
    for field, var in fields.items():
        if field not in group:
            out.append("%s: %s" % (path, lacks % field))
            continue
        for bad in (_type_problem(path, where % field, group[field], var),
                    _checksum_problem(path, where % field, group[field], required)):
            if bad:
                out.append(bad)
    return out


def _type_problem(path, where, dataset, var):
    """A problem if ``dataset`` is not of the kind ``var`` declares (integer or float; '' if it is).

    The kind, not the width: a run file written before the archive's diet
    stores ``is_intruder`` as int64 where the layout now says int8, and
    means the same.
    """
    kinds = "biu" if var.dtype.startswith(("int", "uint", "bool")) else "f" if var.dtype.startswith("float") else ""
    if kinds and dataset.dtype.kind not in kinds:
        return "%s: %s is stored as %s, where the layout declares %s" % (path, where, dataset.dtype, var.dtype)
    return ""


def _text(value):
    """HDF5 string attributes may come back as bytes; return str."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    return str(value)
