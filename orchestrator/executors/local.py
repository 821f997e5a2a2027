"""The local executor: ``jobs`` YADE processes at a time on this machine.

Each run is its own process (YADE cannot share an interpreter); threads here
only wait on them, so a thread pool is the process pool.
"""

import concurrent.futures
import threading

from ..runner import kill_group, run_one
from .base import Executor, find_program


class LocalExecutor(Executor):
    """Run tasks as local processes, ``jobs`` at a time."""

    name = "local"

    def __init__(self, jobs=None):
        Executor.__init__(self, jobs)
        self._procs = set()
        self._lock = threading.Lock()
        self._stopping = False

    def preflight(self, store):
        """A missing ``yade`` stops the local executor."""
        if find_program("yade") is None:
            return ["executor local: the 'yade' program is not on PATH (install it with `make setup`, "
                    "i.e. apt-get install yade python3-h5py)"]
        return []

    def run(self, tasks, events, store):
        """Run ``tasks`` in a pool; on KeyboardInterrupt kill the running ones and re-raise."""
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
        if self._stopping:
            return
        events.started(task)
        outcome = run_one(task, on_spawn=self._add, on_exit=self._remove)
        if not self._stopping:
            events.finished(task, outcome)

    def _add(self, proc):
        with self._lock:
            self._procs.add(proc)

    def _remove(self, proc):
        with self._lock:
            self._procs.discard(proc)
