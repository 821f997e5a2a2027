"""Shared fixtures: the real smoke study, run once per test session.

``smoke_store`` runs ``python run.py sweep`` and ``collect`` with the real
YADE on the ``smoke`` preset (4 tiny quasi-2D runs, well under a minute on
2 cores) and returns the study directory holding ``study.nc``.  Tests that
change a store work on a copy (``store_copy``); the shared one stays as made.
A machine without ``yade`` fails these tests: it is not a reason to skip.

Tests marked ``slurm`` need the one-node Slurm that ``make cluster-test``
starts (``cluster/slurm_local.sh``): without ``--slurm`` they are skipped,
saying so; with it (as that target runs them) a missing Slurm fails them.
"""

import json
import os
import shutil
import subprocess
import sys
import time

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUN_PY = os.path.join(REPO, "run.py")


class Completed(object):
    """Result of a ``run.py`` invocation: exit status, output, wall time."""

    def __init__(self, argv, returncode, output, wall):
        self.argv = argv
        self.returncode = returncode
        self.output = output
        self.wall = wall

    def __repr__(self):
        return "run.py %s -> %s in %.1f s\n%s" % (" ".join(self.argv), self.returncode, self.wall, self.output)


def pytest_addoption(parser):
    parser.addoption("--slurm", action="store_true", default=False,
                     help="run the tests marked slurm, on the Slurm of cluster/slurm_local.sh (make cluster-test)")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--slurm"):
        return
    # make test runs on machines without Slurm: those tests have a target of their own
    skip = pytest.mark.skip(reason="needs the one-node Slurm: run by `make cluster-test` (pytest --slurm)")
    for item in items:
        if "slurm" in item.keywords:
            item.add_marker(skip)


def run_py(*argv, env=None, timeout=600, cwd=None):
    """Run ``python run.py ARGV`` in a subprocess; return a :class:`Completed`."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    t0 = time.time()
    proc = subprocess.run([sys.executable, RUN_PY] + [str(a) for a in argv], cwd=cwd or REPO, env=full_env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
    return Completed([str(a) for a in argv], proc.returncode, proc.stdout, time.time() - t0)


def journal(path):
    """Entries of ``DIR/journal.jsonl``."""
    with open(os.path.join(str(path), "journal.jsonl")) as handle:
        return [json.loads(line) for line in handle if line.strip()]


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory):
    """The real smoke sweep and collection, once: dict(out, sweep, collect, wall)."""
    out = str(tmp_path_factory.mktemp("smoke") / "store")
    t0 = time.time()
    sweep = run_py("sweep", "--preset", "smoke", "--out", out, "--jobs", "2")
    assert sweep.returncode == 0, sweep
    collect = run_py("collect", "--out", out)
    assert collect.returncode == 0, collect
    wall = time.time() - t0
    sys.stderr.write("\nsmoke preset: sweep %.1f s + collect %.1f s (wall, 2 jobs)\n" % (sweep.wall, collect.wall))
    return {"out": out, "sweep": sweep, "collect": collect, "wall": wall}


@pytest.fixture(scope="session")
def smoke_store(smoke_run):
    """Path (str) of a real, collected smoke study directory (contains study.nc).

    Shared by the whole session: copy it before changing anything.
    """
    return smoke_run["out"]


@pytest.fixture
def store_copy(smoke_store, tmp_path):
    """``store_copy(drop=())``: a copy of the smoke store without the runs in ``drop``.

    The copy keeps the runs, the deposited beds, the sweep and the journal,
    but no study.nc, snapshots or lock.
    """
    def make(drop=(), name="copy"):
        dst = str(tmp_path / name)
        shutil.copytree(smoke_store, dst, ignore=shutil.ignore_patterns("study.nc", "snapshots", ".lock"))
        for run_id in drop:
            os.remove(os.path.join(dst, "runs", run_id + ".h5"))
        return dst
    return make


def write_fake_run(runs_dir, values, record_interval=0.005, duration=0.4, depth_rate=0.01, snapshots=True,
                   particles=7):
    """Write a run file in the layout of results_schema.layout, with h5py (unit tests only).

    Its depth is ``depth_rate * time`` and its tilt ``100 * depth_rate * time``
    (straight lines, so interpolation has an exact answer); returns
    (run_id, path).  The end-to-end tests use real YADE runs instead.
    """
    import h5py
    import numpy as np

    from results_schema import layout, parameters
    from results_schema.run_file import CHECKSUM_ATTR, checksum

    record = parameters.normalize(values)
    rid = parameters.run_id(record)
    os.makedirs(runs_dir, exist_ok=True)
    path = os.path.join(runs_dir, rid + ".h5")
    count = int(round(duration / record_interval)) + 1
    time_ = np.arange(count) * record_interval
    series = dict((name, np.zeros(count)) for name in layout.RUN_SERIES)
    series["time"] = time_
    series["depth"] = depth_rate * time_
    series["tilt"] = 100 * depth_rate * time_
    series["wall_x"] = 0.001 * np.sin(2 * np.pi * record["freq"] * time_)
    attrs = {}
    for name, var in layout.RUN_ATTRS.items():
        attrs[name] = {"str": "x", "int64": 1, "float64": 0.5}[var.dtype]
    attrs.update(schema_version=layout.SCHEMA_VERSION, run_id=rid, status="ok", exit_status=0,
                 n_grains=record["n_grains"], wall_time=3.0, bed_surface_z=0.05, parameters=json.dumps(record),
                 model_version=parameters.PARAMETERS_VERSION)
    with h5py.File(path, "w") as h5:
        for name, value in attrs.items():
            h5.attrs[name] = value
        group = h5.create_group("series")
        for name, var in layout.RUN_SERIES.items():
            data = series[name].astype("int64") if var.dtype == "int64" else series[name]
            ds = group.create_dataset(name, data=data)
            ds.attrs["units"] = var.units
            ds.attrs[CHECKSUM_ATTR] = checksum(ds[()])
        if snapshots:
            for stage, t in (("initial", 0.0), ("final", float(time_[-1]))):
                g = h5.create_group("snapshots/" + stage)
                g.attrs["time"] = t
                fields = {"position": np.full((particles, 3), 0.01 + t), "radius": np.full(particles, 0.002),
                          "velocity": np.zeros((particles, 3)),
                          "is_intruder": (np.arange(particles) >= particles - 2).astype("int64")}
                for field, data in fields.items():
                    g.create_dataset(field, data=data).attrs[CHECKSUM_ATTR] = checksum(data)
    return rid, path


@pytest.fixture
def fake_run():
    """:func:`write_fake_run`, for tests that need run files without YADE."""
    return write_fake_run
