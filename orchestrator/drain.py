"""Finish the running runs and start no more: a sweep's gentle stop, asked for by a signal.

``kill -USR1 PID`` (PID is the sweep's, which it prints when it starts)
lets every run that is running end as it would, journalled and with its run
file, and starts none of the runs still queued.  The sweep then says how
many it left, journals its end as :data:`SWEEP_OUTCOME`, the later stages
of ``run.py all`` are not run, and ``run.py`` exits with
:data:`EXIT_STATUS` (1 if a run failed: failures come first); the same
command resumes with the runs it left.  Ctrl-C and SIGTERM still stop the
running runs at once.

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
#: what signal.signal returns when it could not set a handler (not the main thread): nothing to put back
_NOT_SET = object()


def request(signum=None, frame=None):
    """Ask the sweep to start no more runs (the signal handler; callable directly)."""
    _asked.set()


def requested():
    """Whether it has been asked for since :func:`listening` began (or :func:`clear` was last called)."""
    return _asked.is_set()


def clear():
    """Forget a request: a new sweep starts unasked."""
    _asked.clear()


@contextlib.contextmanager
def listening():
    """Within this block, :data:`SIGNAL` asks for the gentle stop; the old handler comes back after it.

    ``run.py`` listens for its whole life (``orchestrator.cli.main``), so
    that the signal never meets its default action, which ends the process
    at once, unjournalled: between the sweep's hint and its runs, during the
    later stages, or a second time after the runs.  Only the main thread
    may set a handler: elsewhere (the Python API from a thread) the block
    only clears the request.
    """
    _asked.clear()
    try:
        previous = signal.signal(SIGNAL, request)
    except ValueError:
        previous = _NOT_SET
    try:
        yield
    finally:
        if previous is not _NOT_SET:
            signal.signal(SIGNAL, previous)
        _asked.clear()


def for_a_sweep():
    """The context a sweep runs its runs in: :func:`listening`, unless the caller listens already.

    ``run.py`` listens for its whole life; a sweep started from the Python
    API listens while its runs run.  The sweep clears the request itself,
    when it starts (:func:`orchestrator.sweep_runner.run_sweep`), so that one
    sent after its hint is never forgotten.
    """
    if signal.getsignal(SIGNAL) is request:
        return contextlib.nullcontext()
    return listening()


def hint(pid):
    """The line a sweep prints when it starts: how to stop it either way."""
    return ("to stop: `kill -USR1 %d` finishes the running runs and starts no more (rerun the same command to "
            "resume); Ctrl-C or `kill %d` stops them now" % (pid, pid))
