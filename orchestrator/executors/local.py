"""The local executor: ``jobs`` YADE processes at a time on this machine.

Each run is its own process (YADE cannot share an interpreter); threads here
only wait on them, so a thread pool is the process pool.

Every run is single-threaded (``yade -j1``), unless the user asks for
``--threads-when-idle``: then a run that starts when fewer runs are left
than cores are free gets the cores no queued run will take
(:func:`idle_threads`), as the last runs of a sweep do.  It is an opt-in
because a threaded run is not the single-threaded run bit for bit
(docs/performance.md section 12.3): a resumed sweep would not equal a clean
one, and a run's file would depend on when it ran.
"""

import concurrent.futures
import threading

from .. import drain
from ..runner import kill_group, run_one
from .base import Executor, find_program


def idle_threads(jobs, busy, left):
    """OpenMP threads for a run that starts now: its share of the cores that no run still to start will take.

    Parameters
    ----------
    jobs : int
        Cores the sweep may use (``--jobs``).
    busy : int
        Cores held by the runs running besides this one: the sum of their
        threads (each run counted as one when all are single-threaded).
        Counting threads, not runs, keeps a sweep's threads within ``jobs``:
        with 4 jobs and 2 runs left the first gets 2 threads, and the
        second the 2 cores left, not 3.
    left : int
        Runs not yet started, this one included (at least 1).

    Returns
    -------
    int
        ``max(1, (jobs - busy) // left)``: 1 while runs wait for a core, more
        when the free cores outnumber the runs left.

    Examples
    --------
    >>> [idle_threads(4, busy, left) for busy, left in ((0, 3), (1, 2), (2, 1))]
    [1, 1, 2]
    >>> idle_threads(2, 0, 1), idle_threads(1, 0, 1)
    (2, 1)
    """
    return max(1, (jobs - busy) // left)


class LocalExecutor(Executor):
    """Run tasks as local processes, ``jobs`` at a time.

    Parameters
    ----------
    jobs : int, optional
        Runs at the same time (default: the cores here).
    threads_when_idle : bool, optional
        Give a starting run the idle cores that no queued run will take
        (:func:`idle_threads`; ``--threads-when-idle``).  Off: every run is
        ``yade -j1``.
    """

    name = "local"
    gives_idle_threads = True
    drains = True

    def __init__(self, jobs=None, threads_when_idle=False):
        Executor.__init__(self, jobs)
        self.threads_when_idle = bool(threads_when_idle)
        self._procs = set()
        self._lock = threading.Lock()
        self._stopping = False
        self._left = 0         # runs not yet started
        self._running = {}     # run_id -> threads of the runs running now

    @classmethod
    def from_options(cls, jobs=None, scheduler=None, timeout=None, threads_when_idle=False):
        return cls(jobs, threads_when_idle=threads_when_idle)

    def describe(self):
        """'local (2 jobs)', or 'local (2 jobs, threads when idle)' with the opt-in."""
        return "%s (%d jobs%s)" % (self.name, self.jobs, ", threads when idle" if self.threads_when_idle else "")

    def preflight(self, store):
        """A missing ``yade`` stops the local executor."""
        if find_program("yade") is None:
            return ["executor local: the 'yade' program is not on PATH (install it with `make setup`, "
                    "i.e. apt-get install yade python3-h5py)"]
        return []

    def run(self, tasks, events, store):
        """Run ``tasks`` in a pool; on KeyboardInterrupt kill the running ones and re-raise."""
        self._left = len(tasks)
        pool = concurrent.futures.ThreadPoolExecutor(max_workers=self.jobs, thread_name_prefix="run")
        futures = [pool.submit(self._one, task, events) for task in tasks]
        try:
            pending = set(futures)
            while pending:
                # a short wait keeps the main thread responsive to Ctrl-C
                done, pending = concurrent.futures.wait(pending, timeout=0.5)
                for future in done:
                    future.result()
        except BaseException:
            self._stopping = True
            for future in futures:
                future.cancel()
            with self._lock:
                procs = list(self._procs)
            for proc in procs:
                kill_group(proc)
            pool.shutdown(wait=True, cancel_futures=True)
            raise
        pool.shutdown(wait=True)

    def _one(self, task, events):
        # a queued run starts only now, when a slot frees: after a gentle stop it does not start at all
        if not self._start(task):
            return
        try:
            events.started(task)
            outcome = run_one(task, on_spawn=self._add, on_exit=self._remove)
        finally:
            with self._lock:
                self._running.pop(task.run_id, None)
        if not self._stopping:
            events.finished(task, outcome)

    def _start(self, task):
        """Count ``task`` as started and set its threads (1 without the opt-in); False: it is not to start.

        The stop flags are read under the lock that counts the start, so a run
        is either counted as started or left, never both.
        """
        with self._lock:
            if self._stopping or drain.requested():
                return False
            if self.threads_when_idle:
                task.threads = idle_threads(self.jobs, sum(self._running.values()), self._left)
            self._left -= 1
            self._running[task.run_id] = task.threads
            return True

    def _add(self, proc):
        with self._lock:
            self._procs.add(proc)

    def _remove(self, proc):
        with self._lock:
            self._procs.discard(proc)
