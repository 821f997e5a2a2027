"""The executor interface and the factory behind ``--executor``."""

import os
import shutil


class Executor(object):
    """Base class: runs :class:`~orchestrator.runner.RunTask` objects.

    Parameters
    ----------
    jobs : int
        Runs at the same time (each YADE run is single-threaded).
    """

    name = "base"

    def __init__(self, jobs=None):
        self.jobs = int(jobs or default_jobs())

    def preflight(self, store):
        """Problems that would stop this executor (list of str), checked before any run.

        Parameters
        ----------
        store : orchestrator.store.Store
            The study directory the runs will write to.
        """
        return []

    def run(self, tasks, events, store):
        """Run every task; call ``events.started(task, ...)`` and ``events.finished(task, outcome)``.

        Parameters
        ----------
        tasks : list of RunTask
        store : orchestrator.store.Store
        events : object
            With methods ``started(task, time=None, host=None)`` and
            ``finished(task, outcome)`` (outcome as from
            :func:`orchestrator.runner.run_one`).
        """
        raise NotImplementedError

    def close(self):
        """Free resources (clusters, connections)."""

    def describe(self):
        """A short description for the journal and messages."""
        return "%s (%d jobs)" % (self.name, self.jobs)


def default_jobs():
    """The number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def find_program(name):
    """Absolute path of ``name`` on PATH, or None."""
    return shutil.which(name)


def make_executor(name, jobs=None, scheduler=None, timeout=None):
    """Build the executor called ``name`` ('local', 'yade-batch' or 'dask')."""
    if name == "local":
        from .local import LocalExecutor
        return LocalExecutor(jobs)
    if name == "yade-batch":
        from .yadebatch import YadeBatchExecutor
        return YadeBatchExecutor(jobs, timeout=timeout)
    if name == "dask":
        try:
            import distributed  # noqa: F401  (the cluster extra, not a dependency of the default path)
        except ImportError:
            from results_schema.errors import BadInput
            raise BadInput("--executor dask needs Dask's distributed, which the default install leaves out: "
                           "pip install 'sinktilt[cluster]' (or dask[distributed])") from None
        from .dask_cluster import DaskExecutor
        return DaskExecutor(jobs, scheduler=scheduler)
    raise ValueError("unknown executor %r (choose from %s)" % (name, ", ".join(EXECUTORS)))


EXECUTORS = ("local", "yade-batch", "dask")
