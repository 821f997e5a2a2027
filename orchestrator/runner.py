"""Run one YADE process for one run: command, environment, timeout, outcome.

:func:`run_one` is what every executor calls, in this process (local), in a
Dask worker, or (for yade-batch) its equivalent is built from the table.  It
never raises for a failed run: the outcome says what happened.
"""

import glob
import logging
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

from results_schema.run_file import validate_run_file
from results_schema import states

from .journal import now_iso

#: the command line's logger: -v shows its debug lines
LOG = logging.getLogger("sinktilt")

#: Lines of a failed run's log kept in its failure record.
TAIL_LINES = 20
#: Seconds a timed-out run gets between SIGTERM and SIGKILL.
KILL_GRACE = 5.0


class RunTask(object):
    """Everything needed to run one parameter record (picklable, for Dask).

    Parameters
    ----------
    run_id, label : str
    params_path, out_path, log_path : str
        Absolute paths of the JSON parameter file, the run file and the log.
    script : str
        The YADE script (``yade_scripts/shake.py``).
    cwd : str
        Working directory of the process (the repository root).
    timeout : float or None
        Seconds after which the run is killed.
    yade : str
        The ``yade`` executable.
    params : dict
        The parameter record (for failure records).
    threads : int
        OpenMP threads of the YADE process (``yade -jN``).  1, the default,
        for every run but those the local executor gives idle cores
        (``--threads-when-idle``): a threaded run is not the single-threaded
        run bit for bit (docs/performance.md section 12.3).
    """

    def __init__(self, run_id, label, params_path, out_path, log_path, script, cwd, timeout=None,
                 yade="yade", params=None, threads=1):
        self.run_id = run_id
        self.label = label
        self.params_path = params_path
        self.out_path = out_path
        self.log_path = log_path
        self.script = script
        self.cwd = cwd
        self.timeout = timeout
        self.yade = yade
        self.params = dict(params or {})
        self.threads = int(threads)

    def command(self):
        """The YADE command line (list of str): ``-j1`` unless the run was given threads."""
        return [self.yade, "-n", "-j%d" % self.threads, "-x", self.script, "--params", self.params_path,
                "--out", self.out_path]


def run_environment(threads=1):
    """Environment of a YADE run: ``threads`` OpenMP threads (1: single-threaded), no display, idle threads asleep.

    Parameters
    ----------
    threads : int, optional
        The run's ``yade -jN``; OMP_NUM_THREADS says the same, so that
        nothing in the process starts more threads than the run was given.

    Returns
    -------
    dict
    """
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = str(int(threads))
    # A YADE given more than one thread (yade -jN) spins them at every barrier by default (GNU OpenMP's
    # active wait).  On cores shared with other runs the spinning threads take the core from the one doing
    # the work: a tiny 3D run with -j2 took 20x the CPU and wall time of -j1, and with "passive" the same
    # as -j1 (docs/performance.md section 12).  A single-threaded run has no threads to wait: unchanged.
    env["OMP_WAIT_POLICY"] = "passive"
    env.pop("DISPLAY", None)
    # the venv's variables must not leak into YADE's own interpreter
    for name in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV"):
        env.pop(name, None)
    return env


def guarded(command):
    """``command`` run so that it dies with the thread that started it.

    The runs get their own session (so a timeout can kill the whole group),
    which also means they would outlive a killed orchestrator or Dask worker;
    util-linux ``setpriv --pdeathsig`` sends them SIGTERM when that happens.
    """
    setpriv = shutil.which("setpriv")
    if setpriv and sys.platform.startswith("linux"):
        return [setpriv, "--pdeathsig", "TERM"] + list(command)
    return list(command)


def run_one(task, on_spawn=None, on_exit=None):
    """Run ``task`` to completion (or timeout) and return its outcome.

    Parameters
    ----------
    task : RunTask
    on_spawn, on_exit : callable, optional
        Called with the ``subprocess.Popen`` after it starts and after it
        ends, so that the caller can kill it on interruption.

    Returns
    -------
    dict
        ``run_id``, ``outcome`` ('ok', 'failed' or 'timeout'),
        ``exit_status`` (int; negative: killed by that signal), ``start``,
        ``end`` (ISO 8601), ``wall_time`` (s), ``host``, ``log``,
        ``message``, and for a failed run ``log_tail`` (last lines).
    """
    try:
        os.makedirs(os.path.dirname(task.log_path), exist_ok=True)
        open(task.log_path, "w").close()
    except OSError as err:
        from .store import StoreUnwritable
        raise StoreUnwritable("cannot write the log %s: %s" % (task.log_path, err.strerror or err))
    # a run killed earlier (kill -9, a killed orchestrator) may have left its half-written file
    remove_temporaries(task)
    start, t0 = now_iso(), time.time()
    outcome = {"run_id": task.run_id, "start": start, "host": socket.gethostname(), "log": task.log_path}
    timed_out = False
    status = None
    # append mode: YADE shares the file; our header and footer go at its end
    with open(task.log_path, "a", encoding="utf-8") as log:
        log.write("# sinktilt run %s (%s)\n# command: %s\n# cwd: %s\n# started %s on %s\n"
                  % (task.run_id, task.label, " ".join(task.command()), task.cwd, start, outcome["host"]))
        log.flush()
        LOG.debug("run %s: starting %s (cwd %s, log %s)", task.run_id, " ".join(task.command()), task.cwd,
                  task.log_path)
        try:
            # own session: a timeout kills YADE and anything it started
            proc = subprocess.Popen(guarded(task.command()), stdout=log, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, cwd=task.cwd, env=run_environment(task.threads),
                                    start_new_session=True)
        except OSError as err:
            log.write("# could not start %s: %s\n" % (task.yade, err))
            status = 127
            proc = None
        if proc is not None:
            if on_spawn:
                on_spawn(proc)
            try:
                status = proc.wait(timeout=task.timeout)
            except subprocess.TimeoutExpired:
                timed_out = True
                status = kill_group(proc)
            finally:
                if on_exit:
                    on_exit(proc)
                remove_temporaries(task, proc.pid)
        wall = time.time() - t0
        log.write("\n# sinktilt: %s, exit status %s, wall time %.1f s\n"
                  % ("timed out after %g s" % task.timeout if timed_out else "ended", status, wall))
    outcome.update(end=now_iso(), wall_time=wall, exit_status=status)
    return judge(task, outcome, status, timed_out)


def remove_temporaries(task, pid=None):
    """Remove what a dead YADE run of ``task`` left half-written.

    The run file is written to ``<run_id>.h5.tmp<pid>`` and renamed
    (``yade_scripts/output.py``), a bed or settled state to
    ``<name>.tmp<pid>.yade.bz2`` (``scene.save_bed``).  The study's lock
    makes the run id ours alone, so any temporary of the run file is stale;
    a cached state's temporary is removed only for ``pid``, the process
    that has just ended, since other runs may be writing theirs.

    Parameters
    ----------
    task : RunTask
    pid : int, optional
        The ended process (its own temporaries in the bed cache go too).
    """
    stale = glob.glob(glob.escape(task.out_path) + ".tmp*")
    cache = task.params.get("bed_cache")
    if pid is not None and cache and cache != "auto" and os.path.isdir(cache):
        stale += glob.glob(os.path.join(glob.escape(cache), "*.tmp%d.yade.bz2" % pid))
    for path in stale:
        try:
            os.remove(path)
        except OSError:
            pass


def judge(task, outcome, status, timed_out=False):
    """Decide a run's outcome from its exit status and its run file.

    "Done" means the run file validates; a failed run's invalid file is moved
    to ``<run_id>.h5.invalid`` and the last lines of its log are attached.

    Parameters
    ----------
    task : RunTask
    outcome : dict
        Filled in with ``outcome``, ``message`` and, on failure, ``log_tail``.
    status : int or None
        Exit status (negative: killed by that signal).
    timed_out : bool

    Returns
    -------
    dict
        ``outcome``.
    """
    problems = validate_run_file(task.out_path, expected_run_id=task.run_id)
    if not problems:
        # "done" means the file validates, whatever happened at exit
        outcome["outcome"] = str(states.OK)
        outcome["message"] = "" if status == 0 and not timed_out else (
            "exit status %s%s, but the run file validates" % (status, " (timed out)" if timed_out else ""))
        return outcome
    if timed_out:
        outcome["outcome"] = str(states.TIMEOUT)
        outcome["message"] = "killed after the timeout of %g s" % task.timeout
    elif status != 0:
        outcome["outcome"] = str(states.FAILED)
        outcome["message"] = describe_exit(status, log_tail(task.log_path))
    else:
        outcome["outcome"] = str(states.FAILED)
        outcome["message"] = "exit status 0 but the run file is not valid: " + "; ".join(problems[:3])
    if os.path.exists(task.out_path):
        # keep it for inspection, out of the way of the next attempt
        shutil.move(task.out_path, task.out_path + ".invalid")
    outcome["log_tail"] = log_tail(task.log_path)
    return outcome


def describe_exit(status, tail):
    """'exit status 4 (the run diverged and its watchdog stopped it): <the run script's last word>'."""
    from results_schema.exit_status import MEANING
    text = "exit status %s" % status
    if status in MEANING:
        text += " (%s)" % MEANING[status]
    said = [line for line in tail if line.startswith("shake.py:")]
    if said:
        text += ": " + said[-1][len("shake.py:"):].strip()
    return text


def kill_group(proc):
    """SIGTERM the process group of ``proc``, SIGKILL after a grace period; return its status."""
    for sig, wait in ((signal.SIGTERM, KILL_GRACE), (signal.SIGKILL, None)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            pass
        try:
            return proc.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            continue
    return proc.wait()


def log_tail(path, lines=TAIL_LINES):
    """The last ``lines`` lines of a text file (list of str, [] if unreadable)."""
    try:
        with open(path, "rb") as handle:
            handle.seek(0, os.SEEK_END)
            size = handle.tell()
            handle.seek(max(0, size - 64 * 1024))
            text = handle.read().decode("utf-8", "replace")
    except OSError:
        return []
    return text.splitlines()[-lines:]
