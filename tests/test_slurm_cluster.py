"""The Dask executor on a real Slurm: dask-jobqueue's SLURMCluster, as the README shows it.

``make cluster-test`` starts a one-node Slurm on this machine
(``cluster/slurm_local.sh up``: munged, slurmctld and slurmd on 127.0.0.1)
and runs these tests with ``pytest --slurm``; without ``--slurm`` they are
skipped (tests/conftest.py), and with it a machine without Slurm fails them.

Each test starts a ``SLURMCluster`` with the README's own arguments (read
from its code block, so the README shows what ran) plus the ones that keep it
on this machine's loopback, scales it to the README's number of jobs, and runs
``run.py sweep --preset smoke --executor dask --scheduler ADDRESS``.  The run
files must be bit-identical to those of the local sweep of the same preset
(``smoke_store``): every checksummed array (series, snapshots, frames) has
the same SHA-256.  One test cancels (``scancel``) the Slurm job whose worker
runs a YADE run: Dask gives the lost run to the other worker, and each run
ends once, ok.
"""

import ast
import datetime
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
import time

import h5py
import pytest

from results_schema.run_file import CHECKSUM_ATTR, validate_run_file

from .conftest import REPO, RUN_PY, journal, run_py
from .test_orchestrator_e2e import IDS, ends, starts

pytestmark = pytest.mark.slurm

#: seconds for both jobs' workers to join (a few on an idle machine; two campaign runs on its cores make it a minute)
WORKERS_TIMEOUT = 300
#: seconds a smoke sweep may take: 1 min on 2 idle cores, but 10 with other work keeping them busy
SWEEP_TIMEOUT = 1800


def readme_cluster():
    """The README's SLURMCluster keyword arguments (dict) and its ``cluster.scale(jobs=N)`` (int).

    Read from the ```python block of "### Scaling out" with :mod:`ast`, so
    that what the README tells a cluster user is what these tests run.
    """
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        text = f.read()
    section = text.split("### Scaling out", 1)[1].split("\n## ", 1)[0]
    # the block is indented in its list item: dedented, it is the Python a user pastes
    (block,) = [textwrap.dedent(b) for b in re.findall(r"```python\n(.*?)```", section, flags=re.S)
                if "SLURMCluster(" in b]
    kwargs, jobs = None, None
    for node in ast.walk(ast.parse(block)):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "SLURMCluster":
            kwargs = dict((k.arg, ast.literal_eval(k.value)) for k in node.keywords)
        if isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "scale":
            jobs = ast.literal_eval([k.value for k in node.keywords if k.arg == "jobs"][0])
    assert kwargs and jobs, "the README's Slurm block has no SLURMCluster(...) and cluster.scale(jobs=N)"
    return kwargs, jobs


def slurm_problem():
    """Why no Slurm job could start here ('' if the node takes jobs)."""
    for program in ("sbatch", "squeue", "scancel", "sinfo"):
        if shutil.which(program) is None:
            return ("'%s' is not on PATH: Slurm is not installed here. `make cluster-test` installs it and starts "
                    "a one-node Slurm (cluster/slurm_local.sh up)" % program)
    if not os.environ.get("SLURM_CONF") or not os.path.exists(os.environ["SLURM_CONF"]):
        return ("SLURM_CONF is %r, not a slurm.conf: `make cluster-test` sets it; by hand, "
                "eval \"$(cluster/slurm_local.sh env)\"" % os.environ.get("SLURM_CONF"))
    done = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, timeout=60)
    states = done.stdout.split()
    # 'comp': the jobs of an earlier test are still completing; the node takes new ones after
    if done.returncode != 0 or not any(s.startswith(("idle", "mix", "alloc", "comp")) for s in states):
        return ("no Slurm node takes jobs (sinfo: %s %s): start it with cluster/slurm_local.sh up"
                % (done.stdout.strip(), done.stderr.strip()))
    return ""


def queued_jobs():
    """Ids (str) of the Slurm jobs queued or running."""
    return subprocess.run(["squeue", "-h", "-o", "%i"], capture_output=True, text=True, check=True).stdout.split()


@pytest.fixture
def slurm_cluster(tmp_path):
    """A SLURMCluster of the README's arguments and jobs, its workers joined: (cluster, client).

    Its jobs are cancelled at the end, whatever happened.
    """
    problem = slurm_problem()
    if problem:
        pytest.fail(problem)
    from dask_jobqueue import SLURMCluster
    from distributed import Client

    kwargs, jobs = readme_cluster()
    # this machine only: the loopback, the venv's Python, the job logs in the test's folder; and a worker
    # process may take minutes to start (import Dask) when other work keeps both cores busy, where the
    # nanny's default of 60 s would give up on it
    kwargs.update(interface="lo", python=sys.executable, scheduler_options={"dashboard_address": None},
                  log_directory=str(tmp_path / "slurm-logs"), local_directory=str(tmp_path / "dask-worker"),
                  death_timeout=WORKERS_TIMEOUT)
    before = set(queued_jobs())
    cluster = SLURMCluster(**kwargs)
    client = Client(cluster, set_as_default=False)
    try:
        cluster.scale(jobs=jobs)
        t0 = time.time()
        client.wait_for_workers(jobs, timeout=WORKERS_TIMEOUT)
        sys.stderr.write("\nslurm: %d jobs' workers joined in %.1f s\n" % (jobs, time.time() - t0))
        yield cluster, client
    finally:
        client.close()
        cluster.close()  # scancels its jobs
        # their cores free again before the next test asks for jobs (KillWait is 5 s in slurm_local.sh)
        deadline = time.time() + 60
        while set(queued_jobs()) - before and time.time() < deadline:
            time.sleep(1)
        mine = set(queued_jobs()) - before
        if mine:
            subprocess.run(["scancel"] + sorted(mine))


def worker_jobs(client):
    """{worker address: its Slurm job id}, from each worker's own environment."""
    return client.run(lambda: os.environ.get("SLURM_JOB_ID"))


def checksummed_arrays(out):
    """{run_id: {array path: SHA-256}} of every run file of ``out`` (each validated first)."""
    result = {}
    for path in sorted(glob.glob(os.path.join(out, "runs", "*.h5"))):
        run_id = os.path.basename(path)[:-3]
        assert validate_run_file(path, run_id) == [], path  # the checksums match the bytes
        sums = {}
        with h5py.File(path, "r") as h5:
            h5.visititems(lambda name, obj: sums.__setitem__(name, obj.attrs[CHECKSUM_ATTR])
                          if isinstance(obj, h5py.Dataset) and CHECKSUM_ATTR in obj.attrs else None)
        result[run_id] = sums
    return result


def assert_same_runs(out, smoke_store):
    """The run files of ``out`` are the local smoke sweep's, bit for bit."""
    mine, local = checksummed_arrays(out), checksummed_arrays(smoke_store)
    assert sorted(mine) == sorted(local) == sorted(IDS)
    for run_id in IDS:
        assert mine[run_id] == local[run_id], run_id
        assert any(name.startswith("frames/") for name in mine[run_id]), "the smoke runs keep frames"
    assert not glob.glob(os.path.join(out, "runs", "*.invalid")) + glob.glob(os.path.join(out, "**", "*.tmp*"),
                                                                             recursive=True)


def sweep_argv(out, cluster):
    return ["sweep", "--preset", "smoke", "--out", out, "--executor", "dask", "--scheduler",
            cluster.scheduler_address]


def test_a_smoke_sweep_on_slurm_equals_the_local_one(slurm_cluster, smoke_store, tmp_path):
    cluster, client = slurm_cluster
    jobs = worker_jobs(client)
    # each worker is a Slurm job of its own, of this cluster, and imports this checkout's orchestrator
    assert sorted(jobs.values()) == sorted(job.job_id for job in cluster.workers.values()), jobs
    assert set(client.run(lambda: __import__("orchestrator").__file__).values()) == {
        os.path.join(REPO, "orchestrator", "__init__.py")}
    out = str(tmp_path / "slurm")
    done = run_py(*sweep_argv(out, cluster), timeout=SWEEP_TIMEOUT)
    assert done.returncode == 0, done
    assert "dask (scheduler %s)" % cluster.scheduler_address in done.output
    assert "4 ran (4 ok)" in done.output
    sys.stderr.write("slurm: the smoke sweep on 2 Slurm jobs took %.1f s\n" % done.wall)
    assert sorted(starts(out)) == sorted(IDS)
    assert sorted(e["run_id"] for e in ends(out) if e["outcome"] == "ok") == sorted(IDS)
    assert_same_runs(out, smoke_store)


def stamp(iso):
    """POSIX time of an ISO 8601 time of the journal."""
    return datetime.datetime.fromisoformat(iso).timestamp()


def executing(client):
    """{Slurm job id: run ids its worker is running now}."""
    def running(dask_worker):
        # task keys are "sinktilt-<run_id>-<nonce>" (orchestrator/executors/dask_cluster.py)
        return (os.environ.get("SLURM_JOB_ID"),
                [str(ts.key).split("-")[1] for ts in dask_worker.state.executing])
    return dict(client.run(running).values())


def test_a_cancelled_slurm_job_loses_its_run_and_dask_redoes_it_once(slurm_cluster, smoke_store, tmp_path):
    cluster, client = slurm_cluster
    out = str(tmp_path / "cancelled")
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, RUN_PY] + sweep_argv(out, cluster), cwd=REPO, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        # a job whose worker runs a YADE run that has begun (its log has YADE's lines)
        victim, lost = None, []
        deadline = time.time() + SWEEP_TIMEOUT
        while victim is None and time.time() < deadline and proc.poll() is None:
            for job, run_ids in executing(client).items():
                logs = [os.path.join(out, "logs", r + ".log") for r in run_ids]
                if run_ids and all(os.path.exists(p) and os.path.getsize(p) > 400 for p in logs):
                    victim, lost = job, run_ids
                    break
            time.sleep(0.2)
        assert victim is not None, "no worker ran a run within %d s" % SWEEP_TIMEOUT
        killed_at = time.time()
        subprocess.run(["scancel", victim], check=True)
        output, _ = proc.communicate(timeout=SWEEP_TIMEOUT)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, output
    assert victim not in queued_jobs()
    assert "4 ran (4 ok)" in output and "0 failed" in output, output

    entries = journal(out)
    finished = ends(out)
    # each run ends once, ok; the lost ones started again after the scancel, on the other job's worker
    assert sorted(e["run_id"] for e in finished) == sorted(IDS), finished
    assert all(e["outcome"] == "ok" for e in finished), finished
    assert sorted(starts(out)) == sorted(IDS)
    # a redone run: journalled as started before the scancel, its run file made by an attempt begun after it
    first = dict((e["run_id"], stamp(e["time"])) for e in entries if e["event"] == "start")
    last = dict((e["run_id"], stamp(e["start"])) for e in finished)
    redone = sorted(r for r in IDS if first[r] < killed_at < last[r])
    assert redone == sorted(lost), (lost, first, last, killed_at)
    assert [e for e in entries if e["event"] == "sweep_end"][-1]["outcome"] == "ok"
    assert json.load(open(os.path.join(out, "failures.json"))) == []
    assert sorted(os.listdir(os.path.join(out, "runs"))) == sorted([r + ".h5" for r in IDS] + [r + ".json" for r in IDS])
    sys.stderr.write("slurm: scancel of job %s mid-run lost %s; %d runs redone, %d ends for %d runs, all ok\n"
                     % (victim, ", ".join(lost), len(redone), len(finished), len(IDS)))
    assert_same_runs(out, smoke_store)
    # a resume finds nothing to do: no run was left half-done
    again = run_py("sweep", "--preset", "smoke", "--out", out, timeout=SWEEP_TIMEOUT)
    assert again.returncode == 0 and "4 done, 0 to run" in again.output, again
