"""Write a run's HDF5 file atomically, with its provenance (runs inside YADE)."""

import datetime
import hashlib
import json
import os
import socket
import subprocess
import time

import h5py
import numpy as np

from results_schema import layout, parameters
from results_schema import states
from results_schema.run_file import CHECKSUM_ATTR, checksum, validate_run_file

#: How every array of a run file is stored, the dimension scales' indices
#: too: gzip level 4 after the byte shuffle, which groups the slowly varying
#: high bytes of neighbouring floats (a series shrinks to 0.59 of its bytes,
#: against 0.69 with gzip alone; measured on base-roughness's run files).
#: Lossless: the checksums are of the values.  Left out: the three ``xyz``
#: labels (48 bytes; HDF5 would compress only the pointers of variable-length
#: strings) and the attributes (HDF5 filters no attribute).
COMPRESSION = dict(compression="gzip", compression_opts=4, shuffle=True)
#: The HDF5 file format of a run file: 1.10's compact object headers and
#: chunk indices (a run file of base-roughness shrinks to 0.82 of its bytes
#: with COMPRESSION, against 0.98 in the 1.8 format that h5py writes by
#: default, whose metadata outweighs the saving).  Pinned to 1.10, not
#: 'latest', so Debian's HDF5 1.10 (YADE's h5py) reads what a newer one writes.
FILE_FORMAT = ("v110", "v110")


def _write_array(group, name, data, var):
    """One array of a run file: in its declared type, compressed, with its units, long name and the checksum of its
    values.

    Raises
    ------
    ValueError
        If an integer does not fit the declared type (``layout.Var.stored``: a flag stored as int8).
    """
    ds = group.create_dataset(name, data=var.stored(data, "%s/%s" % (group.name, name)), **COMPRESSION)
    ds.attrs["units"] = var.units
    ds.attrs["long_name"] = var.long_name
    ds.attrs[CHECKSUM_ATTR] = checksum(ds[()])


#: the labels of the ``xyz`` dimension of positions and velocities
XYZ_LABELS = ("x", "y", "z")


def _name_dimensions(group, fields):
    """Make a group's arrays self-describing to netCDF readers: each dimension of ``fields`` a dimension scale.

    Without scales, netCDF-4 and xarray see ``phony_dim_0``...; with them a
    run file's group opens as a dataset, ``xr.open_dataset(run_h5, group="frames")``,
    its arrays on the layout's dimensions (``frame``, ``particle``, ``xyz``).
    A dimension that is one of the arrays (the series' ``time``) is its own
    coordinate; another gets an index (``xyz`` the labels x, y, z).

    Parameters
    ----------
    group : h5py.Group
        The group, its arrays written.
    fields : mapping of name to layout.Var
        Its arrays and their declared dimensions (``dims``; a series has none
        declared and lies on ``time``).
    """
    dims_of = dict((name, var.dims or ("time",)) for name, var in fields.items())
    scales = {}
    for name, dims in dims_of.items():
        for axis, dim in enumerate(dims):
            if dim in scales:
                continue
            if dim not in group:
                size = group[name].shape[axis]
                if dim == "xyz" and size == len(XYZ_LABELS):
                    group.create_dataset(dim, data=np.array(XYZ_LABELS, dtype=object), dtype=h5py.string_dtype())
                else:
                    # uncompressed, the particle index of a 2000-grain bed's snapshots took 32 kB, a tenth of
                    # its run file (docs/performance.md §15)
                    group.create_dataset(dim, data=np.arange(size, dtype="int64"), **COMPRESSION)
            group[dim].make_scale(dim)
            scales[dim] = group[dim]
    for name, dims in dims_of.items():
        if name in scales:
            continue
        for axis, dim in enumerate(dims):
            group[name].dims[axis].attach_scale(scales[dim])


def script_hash(script_dir):
    """SHA-256 over the YADE scripts and the parameter table, in name order."""
    digest = hashlib.sha256()
    files = sorted(f for f in os.listdir(script_dir) if f.endswith(".py"))
    paths = [os.path.join(script_dir, f) for f in files]
    paths.append(parameters.__file__)
    for path in paths:
        with open(path, "rb") as f:
            digest.update(os.path.basename(path).encode() + b"\0" + f.read())
    return digest.hexdigest()


def git_commit(repo_dir):
    """The repository's HEAD commit, with '-dirty' if the work tree differs; '' if unknown."""
    try:
        head = subprocess.run(["git", "-C", repo_dir, "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10)
        if head.returncode != 0:
            return ""
        dirty = subprocess.run(["git", "-C", repo_dir, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10)
        return head.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return ""


def _iso(seconds):
    return datetime.datetime.fromtimestamp(seconds, datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def write_run_file(out, record, result, script_dir, repo_dir, started):
    """Write ``out`` (temporary name, then rename) and check it validates.

    Parameters
    ----------
    out : str
        Final path of the run file.
    record : dict
        The normalised parameter record.
    result : simulation.Result
    script_dir, repo_dir : str
        For the script hash and the git commit.
    started : float
        ``time.time()`` when the run started.
    """
    import yade.config
    from yade import O
    ended = time.time()
    rid = parameters.run_id(record)
    attrs = dict(result.attrs)
    attrs.update({
        "schema_version": layout.SCHEMA_VERSION, "model_version": parameters.PARAMETERS_VERSION, "run_id": rid, "status": str(states.OK), "exit_status": 0,
        "yade_version": str(yade.config.version), "script_sha256": script_hash(script_dir),
        # what the process ran with, not what was asked for (results_schema.layout.RUN_COST_ATTRS)
        "threads": int(O.numThreads),
        "git_commit": git_commit(repo_dir), "host": socket.gethostname(),
        "start_time": _iso(started), "end_time": _iso(ended), "wall_time": ended - started,
        "parameters": json.dumps(record),
    })
    tmp = "%s.tmp%d" % (out, os.getpid())
    try:
        with h5py.File(tmp, "w", libver=FILE_FORMAT) as h5:
            for name, value in attrs.items():
                h5.attrs[name] = value
            group = h5.create_group("series")
            for name, var in layout.RUN_SERIES.items():
                _write_array(group, name, result.series[name], var)
            _name_dimensions(group, layout.RUN_SERIES)
            if result.snapshots:
                snaps = h5.create_group("snapshots")
                for stage, snap in result.snapshots.items():
                    g = snaps.create_group(stage)
                    g.attrs["time"] = snap["time"]
                    for field, var in layout.SNAPSHOT_FIELDS.items():
                        _write_array(g, field, snap[field], var)
                    _name_dimensions(g, layout.SNAPSHOT_FIELDS)
            if result.frames is not None and result.frames.times:
                g = h5.create_group("frames")
                fields = {"time": result.frames.times, "position": result.frames.positions,
                          "radius": result.frames.radius, "is_intruder": result.frames.is_intruder}
                for field, var in layout.FRAME_FIELDS.items():
                    _write_array(g, field, fields[field], var)
                _name_dimensions(g, layout.FRAME_FIELDS)
        problems = validate_run_file(tmp, expected_run_id=rid)
        if problems:
            raise RuntimeError("run file does not validate: %s" % "; ".join(problems))
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
