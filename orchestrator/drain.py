"""Finish the running runs and start no more: a sweep's gentle stop, asked for by a signal.

``kill -USR1 PID`` (PID is the sweep's, which it prints when it starts)
lets every run that is running end as it would, journalled and with its run
file, and starts none of the runs still queued.  The sweep then says how
many it left, journals its end as :data:`SWEEP_OUTCOME`, and ``run.py``
exits with :data:`EXIT_STATUS`; the same command resumes with the runs it
left.  Ctrl-C and SIGTERM still stop the running runs at once.

Why a signal: a campaign in parts must end a session with its run files
finished.  Stopping it at once loses the runs in progress; letting it run
starts runs that cannot finish.  A sweep started in the background
(``setsid nohup``) has no terminal to type into, and a signal reaches it
from any shell.

Which executors honour it is each executor's ``drains``: the local one
starts nothing more; the others (a yade-batch table, a Dask cluster that has
every run queued) say that they cannot and go on.
"""

import contextlib
import signal
import threading

#: the signal that asks for it
SIGNAL = signal.SIGUSR1
#: the sweep's journalled outcome when it stopped so
SWEEP_OUTCOME = "drained"
#: run.py's exit status then: the runs that ran are done, some were not started
EXIT_STATUS = 3

_asked = threading.Event()


def request(signum=None, frame=None):
    """Ask the sweep to start no more runs (the signal handler; callable directly)."""
    _asked.set()


def requested():
    """Whether it has been asked for since :func:`listening` began."""
    return _asked.is_set()


@contextlib.contextmanager
def listening():
    """Within this block, :data:`SIGNAL` asks for the gentle stop; the old handler comes back after it.

    Only the main thread may set a handler: elsewhere (a test calling
    ``run.py``'s ``main`` from a thread) the block only clears the request.
    """
    _asked.clear()
    try:
        previous = signal.signal(SIGNAL, request)
    except ValueError:
        previous = None
    try:
        yield
    finally:
        if previous is not None:
            signal.signal(SIGNAL, previous)
        _asked.clear()


def hint(pid):
    """The line a sweep prints when it starts: how to stop it either way."""
    return ("to stop: `kill -USR1 %d` finishes the running runs and starts no more (rerun the same command to "
            "resume); Ctrl-C or `kill %d` stops them now" % (pid, pid))
