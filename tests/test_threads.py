"""A run with OpenMP threads (``yade -j2``), for real on the tiny 3D bed.

A sweep runs YADE single-threaded (``-j1``) unless told otherwise, and that
path is unchanged bit for bit.  A threaded run gets the orchestrator's environment, whose
OpenMP threads sleep when idle (``OMP_WAIT_POLICY=passive``: spinning ones
cost a shared machine 20x the CPU, docs/performance.md section 12).  The physics is the same:
the threads only sum each body's forces in another order, so the series of
a short run agree to round-off, not bit for bit (on this rough bed, whose
-j1 runs are bit-reproducible: 2e-12 m in depth after 0.15 s).  No timing is checked here (bench/yade/profile_shake3d.py
measures the speed).

So a sweep gives a run threads only when the user asks, ``run.py sweep
--threads-when-idle``: the local executor then gives a run that starts with
fewer runs left than free cores the cores no queued run will take
(:func:`orchestrator.executors.local.idle_threads`), and the run file and the
journal record its ``threads``.  Without the option the YADE command and its
environment are those of every sweep before it.
"""

import glob
import json
import os
import shutil
import subprocess

import h5py
import numpy as np
import pytest

from orchestrator.executors.base import make_executor
from orchestrator.executors.local import LocalExecutor, idle_threads
from orchestrator.runner import RunTask, run_environment
from results_schema.run_file import validate_run_file
from tests.conftest import journal, run_py
from tests.tiny_beds import TINY_3D, base_toml
from tests.yade_run import REPO, SHAKE, run_shake, yade_executable


def _threaded(params, out, tmp_path, threads):
    """shake.py on ``params`` as the orchestrator starts a run given ``threads`` (its command and environment)."""
    json_path = os.path.join(str(tmp_path), os.path.basename(str(out)) + ".json")
    with open(json_path, "w") as f:
        json.dump(params, f)
    task = RunTask("threaded", "threaded", json_path, str(out), str(out) + ".log", SHAKE, REPO,
                   yade=yade_executable(), threads=threads)
    return subprocess.run(task.command(), cwd=REPO, env=run_environment(threads), capture_output=True, text=True,
                          timeout=900)


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    """The tiny 3D No-ring at Gamma 0.5 run single-threaded (which deposits and settles) and with two threads."""
    tmp = tmp_path_factory.mktemp("threads")
    params = dict(TINY_3D, intruder="noring", gamma=0.5, duration=0.15, ramp_cycles=0.0,
                  bed_cache=str(tmp / "beds"))
    one = tmp / "one.h5"
    proc = run_shake(params, one, tmp)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    two = tmp / "two.h5"
    proc = _threaded(params, two, tmp, 2)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return one, two


def test_a_threaded_run_keeps_the_physics_to_round_off(pair):
    one, two = pair
    with h5py.File(one, "r") as a, h5py.File(two, "r") as b:
        # the same settled state (loaded from the cache), the same steps and records
        assert b.attrs["settle_reused"] == 1 and a.attrs["shake_steps"] == b.attrs["shake_steps"]
        for name, tolerance in (("wall_x", 1e-12), ("depth", 1e-9), ("center_x", 1e-9), ("tilt", 1e-4)):
            x, y = a["series"][name][()], b["series"][name][()]
            assert x.shape == y.shape and len(x) > 10, name
            assert np.nanmax(np.abs(x - y)) < tolerance, (name, np.nanmax(np.abs(x - y)))
        # each file says what YADE ran with (O.numThreads)
        assert a.attrs["threads"] == 1 and b.attrs["threads"] == 2


@pytest.mark.parametrize("jobs, busy, left, threads", [
    (4, 0, 3, 1), (4, 1, 2, 1), (4, 2, 1, 2),   # 3 runs left on 4 cores: the last gets the 2 cores left
    (2, 0, 1, 2),                               # one run on 2 cores
    (1, 0, 1, 1),                               # one core: never more than one thread
    (2, 0, 5, 1), (2, 1, 1, 1),                 # runs queued, or a core each: single-threaded
    (4, 0, 2, 2),                               # 2 runs on 4 cores: 2 each (then busy 2, left 1: 2, not 3)
    (8, 1, 2, 3),
])
def test_a_starting_run_gets_the_cores_no_run_still_to_start_will_take(jobs, busy, left, threads):
    assert idle_threads(jobs, busy, left) == threads


class _Started(object):
    """The executor's events: the threads of each run as it starts."""

    def __init__(self):
        self.threads = {}

    def started(self, task, time=None, host=None):
        self.threads[task.run_id] = task.threads

    def finished(self, task, outcome):
        pass


def _fake_runs(tmp_path, n):
    """``n`` tasks of a stand-in ``yade`` that writes its -jN and OMP_NUM_THREADS, waits 1 s and fails."""
    fake = tmp_path / "fake-yade"
    fake.write_text('#!/bin/sh\nfor a; do out="$a"; done\necho "$2 $OMP_NUM_THREADS" > "$out.said"\nsleep 1\n'
                    'exit 1\n')
    fake.chmod(0o755)
    return [RunTask("r%d" % i, "r%d" % i, str(tmp_path / "p.json"), str(tmp_path / ("r%d.h5" % i)),
                    str(tmp_path / "logs" / ("r%d.log" % i)), "shake.py", str(tmp_path), yade=str(fake))
            for i in range(n)]


@pytest.mark.parametrize("option, expected", [(False, "-j1 1"), (True, "-j2 2")])
def test_the_local_executor_gives_idle_cores_only_when_asked(tmp_path, option, expected):
    # two runs at once on 4 cores: both start together, so each finds the other running (2 threads, not 3)
    tasks = _fake_runs(tmp_path, 2)
    events = _Started()
    LocalExecutor(4, threads_when_idle=option).run(tasks, events, None)
    assert events.threads == {"r0": int(expected[-1]), "r1": int(expected[-1])}
    for task in tasks:
        with open(task.out_path + ".said") as f:
            assert f.read().split() == expected.split()


def test_without_the_option_a_run_is_started_exactly_as_before():
    # make chaos and the resume tests compare sweeps bit for bit: the command and environment are unchanged
    task = RunTask("abc", "label", "/p.json", "/o.h5", "/o.log", "shake.py", "/", yade="yade")
    assert task.command() == ["yade", "-n", "-j1", "-x", "shake.py", "--params", "/p.json", "--out", "/o.h5"]
    env = run_environment()
    assert env["OMP_NUM_THREADS"] == "1" and env["OMP_WAIT_POLICY"] == "passive"
    assert RunTask("abc", "label", "/p.json", "/o.h5", "/o.log", "shake.py", "/", threads=3).command()[2] == "-j3"
    assert run_environment(3)["OMP_NUM_THREADS"] == "3" and run_environment(3)["OMP_WAIT_POLICY"] == "passive"


def test_only_the_local_executor_takes_the_option_and_says_so(tmp_path):
    assert make_executor("local", jobs=2, threads_when_idle=True).threads_when_idle
    assert not make_executor("local", jobs=2).threads_when_idle
    for name in ("yade-batch", "dask"):
        with pytest.raises(ValueError, match="--threads-when-idle: only the local executor"):
            make_executor(name, jobs=2, threads_when_idle=True)
        done = run_py("sweep", "--preset", "smoke", "--out", tmp_path / name, "--executor", name,
                      "--threads-when-idle")
        assert done.returncode == 2 and "--threads-when-idle: only the local executor" in done.output, done
        assert "Traceback" not in done.output and not os.path.exists(tmp_path / name)
    done = run_py("collect", "--out", tmp_path, "--threads-when-idle")
    assert done.returncode == 2 and "--threads-when-idle: only for the stages sweep and all" in done.output, done


@pytest.fixture(scope="module")
def one_run_sweeps(tmp_path_factory):
    """A one-run sweep on the tiny 2D bed with --jobs 2, with --threads-when-idle and then, in a second study
    that has the first's bed and settled intruder, without it."""
    tmp = tmp_path_factory.mktemp("idle")
    sweep = tmp / "one.toml"
    sweep.write_text(base_toml(intruder="ring", gamma=0.5, duration=0.2))
    threaded, single = tmp / "threaded", tmp / "single"
    done = run_py("sweep", "--sweep", sweep, "--out", threaded, "--jobs", "2", "--threads-when-idle")
    assert done.returncode == 0, done
    shutil.copytree(threaded / "beds", single / "beds")
    again = run_py("sweep", "--sweep", sweep, "--out", single, "--jobs", "2")
    assert again.returncode == 0, again
    return {"threaded": (threaded, done), "single": (single, again)}


@pytest.mark.parametrize("study, threads", [("threaded", 2), ("single", 1)])
def test_a_sweeps_last_run_gets_the_idle_core_only_with_the_option(one_run_sweeps, study, threads):
    out, done = one_run_sweeps[study]
    assert ("local (2 jobs, threads when idle)" in done.output) == (threads > 1), done
    entries = [e for e in journal(out) if e["event"] in ("start", "end")]
    assert [(e["event"], e["threads"]) for e in entries] == [("start", threads), ("end", threads)]
    run_id = entries[0]["run_id"]
    path = str(out / "runs" / (run_id + ".h5"))
    assert validate_run_file(path, expected_run_id=run_id) == []
    with h5py.File(path, "r") as h5:
        assert h5.attrs["threads"] == threads and h5.attrs["threads"].dtype == np.int64
    with open(entries[0]["log"]) as f:
        assert " -j%d -x " % threads in f.read()


def test_run_files_from_before_the_threads_were_recorded_stay_valid():
    # optional (results_schema.layout.RUN_COST_ATTRS): the archived campaigns ran single-threaded, and a resume
    # must not rerun them for want of the attribute
    archived = sorted(glob.glob(os.path.join(REPO, "validation", "3d-wide", "runs", "*.h5")))[:2]
    assert archived
    for path in archived:
        with h5py.File(path, "r") as h5:
            assert "threads" not in h5.attrs
        assert validate_run_file(path) == []


def test_the_command_that_reruns_failed_runs_keeps_the_option():
    from orchestrator.cli import build_parser, rerun_command
    for words, kept in ((["--threads-when-idle"], True), ([], False)):
        args = build_parser().parse_args(["sweep", "--preset", "smoke", "--out", "d"] + words)
        assert ("--threads-when-idle" in rerun_command(args)(["abc"])) == kept
