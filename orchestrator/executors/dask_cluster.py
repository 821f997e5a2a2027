"""The Dask executor: runs as tasks on a Dask distributed cluster.

With ``--scheduler ADDRESS`` the runs go to an existing cluster (for example
one started by dask-jobqueue on Slurm); the workers must see the same file
system (the study directory and the repository) and have ``yade`` on PATH.
Without an address a LocalCluster of ``jobs`` single-threaded worker
processes is started.  Results are taken as each run finishes
(``as_completed``), and workers report each start through a Dask event topic.

A worker lost mid-run (its Slurm job cancelled, past its walltime,
preempted) takes its YADE run down with it: Slurm signals the job's whole
process tree, and ``setpriv --pdeathsig`` (:func:`orchestrator.runner.guarded`)
covers a worker killed alone.  The scheduler gives the lost task to another
worker, up to ``distributed.scheduler.allowed-failures`` times (3), after
which its ``KilledWorker`` is recorded as a failed run.  The run's first
start stays its ``start`` entry in the journal and the attempt that made its
file is its ``end`` (whose ``start`` says when that attempt began), so each
run still ends once (``tests/test_slurm_cluster.py`` cancels a job mid-run).
"""

import logging
import socket
import uuid

from results_schema import states

from ..journal import now_iso
from ..runner import log_tail, run_one
from .base import Executor, find_program

LOG = logging.getLogger("sinktilt")

#: Seconds to wait for a scheduler before calling it unreachable.
CONNECT_TIMEOUT = 5
#: Dask event topic the workers use to announce that a run started.
START_TOPIC = "sinktilt-run-start"


def run_on_worker(task):
    """Run ``task`` on a Dask worker: announce the start, then :func:`run_one`."""
    try:
        from distributed import get_worker
        get_worker().log_event(START_TOPIC, {"run_id": task.run_id, "start": now_iso(),
                                             "host": socket.gethostname()})
    except Exception:  # noqa: BLE001 - outside a worker (tests, sync client) just run it
        pass
    return run_one(task)


def _which_yade():
    import shutil
    return shutil.which("yade")


class DaskExecutor(Executor):
    """Run tasks on a Dask cluster (existing, or a LocalCluster)."""

    name = "dask"

    @classmethod
    def check_available(cls):
        try:
            import distributed  # noqa: F401  (the cluster extra, not a dependency of the default path)
        except ImportError:
            from results_schema.errors import BadInput
            raise BadInput("--executor dask needs Dask's distributed, which the default install leaves out: "
                           "pip install 'sinktilt[cluster]' (or dask[distributed])") from None

    @classmethod
    def from_options(cls, jobs=None, scheduler=None, timeout=None, threads_when_idle=False):
        return cls(jobs, scheduler=scheduler)

    def __init__(self, jobs=None, scheduler=None, connect_timeout=CONNECT_TIMEOUT):
        Executor.__init__(self, jobs)
        self.scheduler = scheduler
        self.connect_timeout = connect_timeout
        self.client = None
        self.cluster = None

    def describe(self):
        """'dask (scheduler ADDRESS)' or 'dask (LocalCluster, N workers)'."""
        if self.scheduler:
            return "dask (scheduler %s)" % self.scheduler
        return "dask (LocalCluster, %d workers)" % self.jobs

    def preflight(self, store):
        """Dask importable; the scheduler reachable (short timeout); ``yade`` on the workers."""
        import distributed
        if not self.scheduler:
            if find_program("yade") is None:
                return ["executor dask: the 'yade' program is not on PATH of this machine, where the "
                        "LocalCluster's workers would run"]
            return []
        try:
            self.client = distributed.Client(self.scheduler, timeout="%ds" % self.connect_timeout,
                                             set_as_default=False)
        except (OSError, TimeoutError, ValueError) as err:
            return ["--scheduler %s: no Dask scheduler reachable within %d s (%s: %s)"
                    % (self.scheduler, self.connect_timeout, type(err).__name__, err)]
        try:
            found = self.client.run(_which_yade)
        except Exception as err:  # noqa: BLE001 - report, do not crash the preflight
            return ["--scheduler %s: could not query the workers (%s)" % (self.scheduler, err)]
        missing = sorted(w for w, path in found.items() if not path)
        if missing:
            return ["--scheduler %s: 'yade' is not on PATH of worker(s) %s" % (self.scheduler, ", ".join(missing))]
        return []

    def _connect(self):
        if self.client is not None:
            return
        import distributed
        # processes, one thread each: a worker waits on one YADE process
        self.cluster = distributed.LocalCluster(n_workers=self.jobs, threads_per_worker=1, processes=True,
                                                dashboard_address=None, silence_logs=40)
        self.client = distributed.Client(self.cluster, set_as_default=False)

    def run(self, tasks, events, store):
        """Submit every task; report each as it finishes."""
        import distributed
        self._connect()
        by_id = dict((t.run_id, t) for t in tasks)

        def on_start(event):
            msg = event[1] if isinstance(event, (tuple, list)) else event
            task = by_id.get(msg.get("run_id"))
            if task is not None:
                events.started(task, time=msg.get("start"), host=msg.get("host"))

        self.client.subscribe_topic(START_TOPIC, on_start)
        futures = {}
        for task in tasks:
            # unique keys: a rerun of the same run must not reuse a cached result
            key = "sinktilt-%s-%s" % (task.run_id, uuid.uuid4().hex[:8])
            # the worker's own log of the start goes to the worker, not here
            LOG.debug("dask: submitting run %s as %s: %s (cwd %s, log %s)", task.run_id, key, " ".join(task.command()),
                      task.cwd, task.log_path)
            futures[self.client.submit(run_on_worker, task, key=key, pure=False)] = task
        try:
            for future in distributed.as_completed(list(futures), loop=self.client.loop):
                task = futures[future]
                try:
                    outcome = future.result()
                except Exception as err:  # noqa: BLE001 - a lost worker is a failed run, not a crash
                    outcome = {"run_id": task.run_id, "outcome": str(states.FAILED), "exit_status": None,
                               "start": None, "end": now_iso(), "wall_time": None, "log": task.log_path,
                               "message": "Dask task failed: %s: %s" % (type(err).__name__, err),
                               "log_tail": log_tail(task.log_path)}
                events.finished(task, outcome)
        except BaseException:
            self.client.cancel(list(futures))
            raise
        finally:
            try:
                self.client.unsubscribe_topic(START_TOPIC)
            except Exception:  # noqa: BLE001
                pass

    def close(self):
        """Close the client and the LocalCluster, if one was started."""
        if self.client is not None:
            self.client.close()
            self.client = None
        if self.cluster is not None:
            self.cluster.close()
            self.cluster = None
