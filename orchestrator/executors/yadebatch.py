"""The yade-batch executor: YADE's own batch runner on a job table.

Writes ``DIR/jobs.table`` for the runs to do and runs, from the repository
root::

    yade-batch --log DIR/logs/@.log -j JOBS --job-threads 1 DIR/jobs.table yade_scripts/shake.py

following its output to report each run's start and end; its own output
goes to ``DIR/logs/yade-batch.log``.  A per-run timeout wraps YADE in
coreutils ``timeout`` (yade-batch's ``--executable``).
"""

import logging
import os
import re
import subprocess
import time

from results_schema import states

from ..journal import now_iso
from ..runner import judge, kill_group, run_environment
from ..table import batch_command, path_problems, read_table, relative_to, write_table
from .base import Executor, find_program

_STARTED = re.compile(r"^#(\d+) \(([^)/\s]+)(?:/\d+)?(?: \[[^\]]*\])?\) started on")
_ENDED = re.compile(r"^#(\d+) \(([^)/\s]+)(?:/\d+)?\) (done|FAILED) +\(exit status (-?\d+)\)")
#: exit statuses of coreutils timeout: the run hit its limit (TERM, or KILL after -k)
_TIMEOUT_STATUSES = (124, 137)


def wait_status_to_exit(status):
    """yade-batch reports ``os.system``'s wait status; return the exit status (negative: signal)."""
    if status > 255 or status == 0:
        return status >> 8
    return -(status & 0x7F)


class YadeBatchExecutor(Executor):
    """Run tasks through ``yade-batch`` on a written job table."""

    name = "yade-batch"
    needs_table = True

    @classmethod
    def from_options(cls, jobs=None, scheduler=None, timeout=None, threads_when_idle=False):
        return cls(jobs, timeout=timeout)

    def __init__(self, jobs=None, timeout=None):
        Executor.__init__(self, jobs)
        self.timeout = timeout

    def preflight(self, store):
        """``yade`` and ``yade-batch`` on PATH; the study path usable in a table and a log pattern."""
        problems = []
        for program in ("yade", "yade-batch"):
            if find_program(program) is None:
                problems.append("executor yade-batch: the %r program is not on PATH (install YADE with "
                                "`make setup`)" % program)
        if self.timeout != 0 and find_program("timeout") is None:
            problems.append("executor yade-batch: a run timeout needs coreutils' 'timeout' program "
                            "(or --timeout 0 for none)")
        problems.extend(path_problems(store.root, "--out"))
        return problems

    def run(self, tasks, events, store):
        """Write the table of ``tasks``, run yade-batch on it, report runs as it does."""
        from ..store import REPO_ROOT
        cwd = tasks[0].cwd if tasks else REPO_ROOT
        rows = [(t.run_id, t.params, t.out_path) for t in tasks]
        write_table(store.table_path, rows, cwd,
                    title="sinktilt yade-batch job table (%d runs), written %s by the yade-batch executor"
                    % (len(rows), now_iso()))
        _, problems = read_table(store.table_path)
        if problems:
            raise RuntimeError("the written table does not read back: " + "; ".join(problems))
        executable = None
        limits = [t.timeout for t in tasks if t.timeout]
        if limits:
            # one table, one limit: the longest run's (-k: a run that ignores
            # SIGTERM is killed 5 s later)
            executable = "timeout -k 5 %g %s" % (max(limits), find_program("yade") or "yade")
        command = batch_command(store, self.jobs, cwd, store.table_path, executable)
        by_id = dict((t.run_id, t) for t in tasks)
        started = {}
        ended = set()
        os.makedirs(store.logs_dir, exist_ok=True)
        batch_log = os.path.join(store.logs_dir, "yade-batch.log")
        with open(batch_log, "a", encoding="utf-8") as log:
            log.write("# %s: %s (cwd %s)\n" % (now_iso(), " ".join(command), cwd))
            logging.getLogger("sinktilt").debug("yade-batch: %s (cwd %s, log %s)", " ".join(command), cwd,
                                                batch_log)
            log.flush()
            proc = subprocess.Popen(command, cwd=cwd, env=run_environment(), stdout=subprocess.PIPE,
                                    stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True,
                                    bufsize=1, start_new_session=True)
            try:
                for line in proc.stdout:
                    log.write(line)
                    log.flush()
                    match = _STARTED.match(line)
                    if match and match.group(2) in by_id:
                        run_id = match.group(2)
                        started[run_id] = (time.time(), now_iso())
                        events.started(by_id[run_id])
                        continue
                    match = _ENDED.match(line)
                    if match and match.group(2) in by_id and match.group(2) not in ended:
                        run_id = match.group(2)
                        ended.add(run_id)
                        events.finished(by_id[run_id],
                                        self._outcome(by_id[run_id], started.get(run_id),
                                                      wait_status_to_exit(int(match.group(4)))))
                status = proc.wait()
            except BaseException:
                kill_group(proc)
                raise
        for task in tasks:
            if task.run_id not in ended:
                outcome = self._outcome(task, started.get(task.run_id), None)
                if outcome["outcome"] != states.OK:
                    outcome["message"] = ("yade-batch (exit status %s) did not report this run; see %s"
                                          % (status, relative_to(batch_log, cwd)))
                events.finished(task, outcome)

    def _outcome(self, task, start, status):
        t0, start_iso = start if start else (None, None)
        outcome = {"run_id": task.run_id, "start": start_iso, "end": now_iso(),
                   "wall_time": (time.time() - t0) if t0 else None, "exit_status": status,
                   "host": os.uname().nodename, "log": task.log_path}
        timed_out = bool(task.timeout) and status in _TIMEOUT_STATUSES
        return judge(task, outcome, status, timed_out)
