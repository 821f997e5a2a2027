"""A lock on a study directory, so that two orchestrators never both write it.

Uses ``flock`` on ``DIR/.lock``: the kernel drops the lock when the holder
exits, however it exits, so there are no stale locks to clean up by hand.
The holder writes its pid, host, start time and command into the file so
that the refused orchestrator can say who holds it.
"""

import errno
import fcntl
import json
import os
import socket
import sys

from results_schema.errors import BadInput

from .journal import now_iso


class LockedError(BadInput, RuntimeError):
    """The directory is locked by another orchestrator."""


class NotWritableError(BadInput, OSError):
    """The study directory cannot be written."""


class StoreLock(object):
    """Exclusive lock on a study directory.

    Parameters
    ----------
    path : str
        The lock file (``DIR/.lock``).
    """

    def __init__(self, path):
        self.path = path
        self._fd = None

    def acquire(self):
        """Take the lock or raise :class:`LockedError` at once (never waits).

        Raises
        ------
        LockedError
            Another orchestrator holds it.
        NotWritableError
            The folder cannot be written (a read-only file system, no
            permission): every stage writes into it, so none can run there.
        """
        folder = os.path.dirname(self.path)
        try:
            os.makedirs(folder, exist_ok=True)
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as err:
            raise NotWritableError(
                "cannot write the study folder %s (%s): every stage writes there (the lock, runs, study.nc, "
                "summary.nc, figures); copy the folder somewhere writable and give that as --out"
                % (folder, err.strerror or err))
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as err:
            if err.errno not in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                os.close(fd)
                raise
            holder = _read_holder(fd)
            os.close(fd)
            raise LockedError(
                "%s is in use by another orchestrator (%s); wait for it to finish, or use another --out"
                % (os.path.dirname(self.path), holder))
        info = {"pid": os.getpid(), "host": socket.gethostname(), "since": now_iso(),
                "command": " ".join(sys.argv)}
        os.ftruncate(fd, 0)
        os.pwrite(fd, (json.dumps(info) + "\n").encode("utf-8"), 0)
        self._fd = fd
        return self

    def release(self):
        """Release the lock (no-op if not held)."""
        if self._fd is not None:
            os.ftruncate(self._fd, 0)
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None

    @property
    def held(self):
        """True while this object holds the lock."""
        return self._fd is not None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()


def _read_holder(fd):
    try:
        text = os.pread(fd, 4096, 0).decode("utf-8", "replace").strip()
        info = json.loads(text)
        return "pid %s on %s since %s: %s" % (info.get("pid"), info.get("host"), info.get("since"),
                                               info.get("command"))
    except (ValueError, OSError):
        return "holder unknown"
