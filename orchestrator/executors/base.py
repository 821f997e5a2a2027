"""The executor interface, and the registry behind ``--executor``.

An executor is a subclass of :class:`Executor` named in :data:`REGISTRY`
(name -> module and class, imported only when picked: Dask's distributed
is an extra).  It says what it needs from the options
(:meth:`Executor.from_options`), whether it can run here at all
(:meth:`Executor.check_available`), whether it runs a yade-batch
table (:attr:`Executor.needs_table`) and whether it can give runs idle
cores as threads (:attr:`Executor.gives_idle_threads`).  Adding one is a
module with its class and one line in :data:`REGISTRY`.
"""

import importlib
import os
import shutil
from collections import OrderedDict


class Executor(object):
    """Base class: runs :class:`~orchestrator.runner.RunTask` objects.

    Parameters
    ----------
    jobs : int
        Runs at the same time (each YADE run is single-threaded, unless the
        executor gives idle cores to runs: ``--threads-when-idle``).
    """

    name = "base"
    #: whether the runs go through a yade-batch table (DIR/jobs.table), whose paths and cells are checked first
    needs_table = False
    #: whether ``--threads-when-idle`` is honoured (the local executor's
    #: :func:`~orchestrator.executors.local.idle_threads`); the others run every run single-threaded and refuse it
    gives_idle_threads = False
    #: whether it starts no more runs once :func:`orchestrator.drain.requested` (``kill -USR1``): the local
    #: executor does; a yade-batch table or a Dask cluster with every run queued goes on
    drains = False

    def __init__(self, jobs=None):
        self.jobs = int(jobs or default_jobs())

    @classmethod
    def check_available(cls):
        """Raise :class:`results_schema.errors.BadInput` if this executor cannot run in this install."""

    @classmethod
    def from_options(cls, jobs=None, scheduler=None, timeout=None, threads_when_idle=False):
        """The executor from the command line's ``--jobs``, ``--scheduler``, ``--timeout`` and
        ``--threads-when-idle`` (each takes what it uses)."""
        return cls(jobs)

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


#: name -> (module, class) of every executor ``--executor`` can pick, in the order of the help
REGISTRY = OrderedDict([
    ("local", ("orchestrator.executors.local", "LocalExecutor")),
    ("yade-batch", ("orchestrator.executors.yadebatch", "YadeBatchExecutor")),
    ("dask", ("orchestrator.executors.dask_cluster", "DaskExecutor")),
])
EXECUTORS = tuple(REGISTRY)


def executor_class(name):
    """The :class:`Executor` subclass registered as ``name`` (ValueError naming the known ones otherwise)."""
    if name not in REGISTRY:
        raise ValueError("unknown executor %r (choose from %s)" % (name, ", ".join(EXECUTORS)))
    module, cls = REGISTRY[name]
    return getattr(importlib.import_module(module), cls)


def make_executor(name, jobs=None, scheduler=None, timeout=None, threads_when_idle=False):
    """Build the executor registered as ``name`` from the command line's options.

    Raises
    ------
    ValueError
        For an unknown name, or ``threads_when_idle`` with an executor that
        does not give runs threads (the message names the option).
    """
    cls = executor_class(name)
    if threads_when_idle and not cls.gives_idle_threads:
        raise ValueError("--threads-when-idle: only the local executor gives runs idle cores as threads; "
                         "--executor %s runs every run single-threaded (leave the option out)" % name)
    cls.check_available()
    return cls.from_options(jobs=jobs, scheduler=scheduler, timeout=timeout, threads_when_idle=threads_when_idle)
