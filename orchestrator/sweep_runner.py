"""Run a sweep into a study directory: resume, journal, failure records.

"Done" means the run file exists and validates.  A sweep runs only the runs
that are not done (missing, or with a file that does not validate, which is
moved to ``<run_id>.h5.invalid`` and redone, and said so), records each
start and end in ``DIR/journal.jsonl``, keeps going when a run fails, and
writes the failed runs (id, parameters, exit status, log, last log lines)
to ``DIR/failures.json``.
"""

import json
import logging
import os
import shutil
import socket
import sys
import threading
import time
from collections import OrderedDict

from results_schema.run_file import validate_run_file

from results_schema import atomic
from . import cost
from . import drain
from . import machine
from .journal import Journal, last_ends, read_journal
from .progress import Progress
from .runner import RunTask
from results_schema.states import FAILED, FAILURES, INTERRUPTED, MISSING, OK
from .store import REPO_ROOT, SCRIPT, StoreUnwritable
from .sweep_spec import Sweep

#: the command line's logger: -v shows its debug lines
LOG = logging.getLogger("sinktilt")


class SweepResult(object):
    """What a sweep did.

    Attributes
    ----------
    total : int
        Runs in the sweep (or the ``--runs`` subset).
    already_done : list of str
        Ids that were done before it started.
    ran : list of str
        Ids it ran.
    invalid : dict
        run_id -> problems of the file that was redone.
    ok : list of str
    failures : list of dict
        Failure records of the runs that are not done at the end.
    not_started : list of str
        Ids left unstarted by a gentle stop (:mod:`orchestrator.drain`); empty otherwise.
    stop_asked : bool
        Whether a gentle stop was asked for during the sweep, runs left or not.
    wall_time : float
    """

    def __init__(self):
        self.total = 0
        self.already_done = []
        self.ran = []
        self.invalid = OrderedDict()
        self.ok = []
        self.failures = []
        self.not_started = []
        self.stop_asked = False
        self.wall_time = 0.0

    @property
    def drained(self):
        """Whether a gentle stop left runs unstarted."""
        return bool(self.not_started)


def write_sweep_file(sweep, store, say=print):
    """Record the sweep in ``DIR/sweep.json``; say so if it replaces another."""
    old = load_sweep_json(store)
    if old is not None and (old.get("run_ids") != sweep.run_ids or old.get("name") != sweep.name):
        say("note: %s held sweep %r (%d runs); it now holds %r (%d runs); run files of both are kept"
            % (store.root, old.get("name"), len(old.get("run_ids", [])), sweep.name, len(sweep.records)))
    atomic.write_json(store.sweep_path, sweep.to_json())


def load_sweep_json(store):
    """The JSON of ``DIR/sweep.json`` (dict) or None."""
    if not os.path.exists(store.sweep_path):
        return None
    with open(store.sweep_path, encoding="utf-8") as handle:
        return json.load(handle)


def stored_sweep(store):
    """The :class:`~orchestrator.sweep_spec.Sweep` recorded in ``DIR/sweep.json``, or None."""
    data = load_sweep_json(store)
    if data is None:
        return None
    return Sweep.from_json(data, store.sweep_path)


def plan(sweep, store, only=None):
    """Split a sweep into done runs and runs to do.

    Parameters
    ----------
    sweep : Sweep
    store : Store
    only : iterable of str, optional
        Consider only these run ids.

    Returns
    -------
    done : list of RunRecord
    todo : list of (RunRecord, str)
        Each with its reason: 'missing' or 'invalid: <problems>'.
    """
    wanted = set(only) if only else None
    done, todo = [], []
    debug = LOG.isEnabledFor(logging.DEBUG)
    for record in sweep.records:
        if wanted is not None and record.run_id not in wanted:
            continue
        path = store.run_file(record.run_id)
        if not os.path.exists(path):
            todo.append((record, MISSING))
            if debug:
                LOG.debug("plan: run %s (%s): to do, no %s", record.run_id, sweep.label(record), path)
            continue
        problems = validate_run_file(path, expected_run_id=record.run_id)
        if problems:
            todo.append((record, "invalid: " + "; ".join(problems[:3])))
            if debug:
                LOG.debug("plan: run %s (%s): to do, %s does not validate: %s", record.run_id,
                          sweep.label(record), path, "; ".join(problems[:3]))
        else:
            done.append(record)
            if debug:
                LOG.debug("plan: run %s (%s): done, %s validates", record.run_id, sweep.label(record), path)
    return done, todo


def bed_interleaved(records):
    """Order runs so that consecutive runs use different prepared states where possible.

    Runs sharing a bed (same seed and bed parameters) reuse the one that the
    first of them deposits, and runs sharing a settled intruder
    (:data:`results_schema.parameters.SETTLE_PARAMETERS`) the state the first
    of them settles.  Starting one run per settled state first, those of
    different beds one after the other, means parallel runs rarely deposit a
    bed or settle an intruder twice.
    """
    by_bed = _round_robin(records, lambda r: r.bed_key)
    return _round_robin(by_bed, lambda r: r.settle_key or r.run_id)


def _round_robin(records, key):
    """``records`` regrouped by ``key`` (groups in order of first appearance), one of each group in turn."""
    groups = OrderedDict()
    for record in records:
        groups.setdefault(key(record), []).append(record)
    ordered = []
    while groups:
        for k in list(groups):
            ordered.append(groups[k].pop(0))
            if not groups[k]:
                del groups[k]
    return ordered


def run_timeouts(records, timeout=None):
    """Each run's timeout (s, or None for none).

    ``timeout`` None: the cost model's default for the run
    (:func:`orchestrator.cost.run_timeout`); 0: no timeout; else that many
    seconds for every run.
    """
    if timeout is None:
        return [cost.run_timeout(r.params) for r in records]
    return [timeout if timeout > 0 else None for _ in records]


def describe_timeouts(timeouts, timeout=None):
    """The plan's words for the timeouts of :func:`run_timeouts`."""
    if timeout is None:
        low, high = cost.format_seconds(min(timeouts)), cost.format_seconds(max(timeouts))
        return ("timeout per run %g x its estimate + %g s (%s; --timeout S to set, 0 for none)"
                % (cost.TIMEOUT_FACTOR, cost.TIMEOUT_MARGIN, low if low == high else low + " to " + high))
    if timeout > 0:
        return "timeout %g s per run" % timeout
    return "no timeout"


def make_tasks(sweep, store, records, timeout=None, script=SCRIPT, cwd=REPO_ROOT):
    """Write each run's JSON parameter file and return its :class:`RunTask`.

    ``timeout`` as in :func:`run_timeouts`.
    """
    tasks = []
    for record, limit in zip(records, run_timeouts(records, timeout)):
        params = OrderedDict(record.params)
        params["out"] = store.run_file(record.run_id)
        if params["bed_cache"] == "auto":
            # the store owns its paths: the run script is told, not left to guess from the out folder
            params["bed_cache"] = store.beds_dir
        if params.get("vtk_dir") and not os.path.isabs(params["vtk_dir"]):
            # ParaView files go into the study, not wherever the run happens to start
            params["vtk_dir"] = os.path.join(store.root, params["vtk_dir"])
        atomic.write_json(store.params_file(record.run_id), params)
        tasks.append(RunTask(record.run_id, sweep.label(record), store.params_file(record.run_id),
                             store.run_file(record.run_id), store.log_file(record.run_id), script, cwd,
                             timeout=limit, yade="yade", params=params))
    return tasks


#: words in a failed run's log that say its file could not be written
_WRITE_ERRORS = ("No space left on device", "Read-only file system", "Disk quota exceeded", "is not writable")


class _Events(object):
    """Journal and progress updates as runs start and end (thread-safe).

    A failed run whose log says its file could not be written, or after which
    the study cannot take another run file (:meth:`Store.write_problem`),
    stops the sweep with :class:`StoreUnwritable`: the runs done stay valid,
    and a resume after making room completes it.
    """

    def __init__(self, journal, progress, executor_name, result, store=None, estimates=None):
        self.store = store
        # run_id -> the cost model's core-seconds for it (its share of the preparation included), journalled
        # at its start so that a later --dry-run can set the study's own pace against the model
        self.estimates = dict(estimates or {})
        self.journal = journal
        self.progress = progress
        self.executor = executor_name
        self.result = result
        self.started_ids = set()
        self.ended_ids = set()
        self.lock = threading.Lock()

    def started(self, task, time=None, host=None):
        with self.lock:
            if task.run_id in self.started_ids or task.run_id in self.ended_ids:
                return
            self.started_ids.add(task.run_id)
        extra = {"estimate_seconds": self.estimates[task.run_id]} if task.run_id in self.estimates else {}
        self.journal.write("start", run_id=task.run_id, label=task.label, log=task.log_path,
                           executor=self.executor, host=host or socket.gethostname(), threads=task.threads,
                           time=time, **extra)
        self.progress.started(task.label)

    def finished(self, task, outcome):
        with self.lock:
            if task.run_id in self.ended_ids:
                return
            first_start = task.run_id not in self.started_ids
        if first_start:
            self.started(task, time=outcome.get("start"), host=outcome.get("host"))
        with self.lock:
            self.ended_ids.add(task.run_id)
            self.result.ran.append(task.run_id)
            if outcome.get("outcome") == OK:
                self.result.ok.append(task.run_id)
        fields = dict(outcome)
        fields.pop("run_id", None)
        fields["label"] = task.label
        fields["threads"] = task.threads
        if outcome.get("outcome") != OK:
            fields["params"] = task.params
        self.journal.write("end", run_id=task.run_id, **fields)  # StoreUnwritable if it cannot
        self.progress.finished(task.label, outcome.get("outcome", str(FAILED)), outcome.get("wall_time"),
                               outcome.get("message", ""))
        if outcome.get("outcome") != OK and self.store is not None:
            said = " ".join(outcome.get("log_tail") or [])
            problem = self.store.write_problem()
            if problem or any(words in said for words in _WRITE_ERRORS):
                raise StoreUnwritable(problem or "run %s could not write its file (its log: %s)"
                                      % (task.run_id, said[-300:]))

    def interrupted(self, tasks):
        for task in tasks:
            if task.run_id in self.started_ids and task.run_id not in self.ended_ids:
                try:
                    self.journal.write("end", run_id=task.run_id, label=task.label, outcome=INTERRUPTED,
                                       log=task.log_path, message="the orchestrator was interrupted")
                except StoreUnwritable:
                    return  # a full disk: the journal's last words are lost, the run files are not


def failure_records(sweep, store, only=None):
    """Failure records of the runs not done whose last attempt failed (:data:`results_schema.states.FAILURES`).

    Returns
    -------
    list of dict
        run_id, label, outcome, exit_status, message, log, log_tail, params,
        start, end: from the run's last ``end`` entry in the journal.
    """
    ends = last_ends(read_journal(store.journal_path))
    wanted = set(only) if only else None
    records = []
    for record in sweep.records:
        if wanted is not None and record.run_id not in wanted:
            continue
        end = ends.get(record.run_id)
        if end is None or end.get("outcome") not in FAILURES:
            continue  # done, never started, or interrupted (a resume runs it: results_schema.states)
        if not validate_run_file(store.run_file(record.run_id), expected_run_id=record.run_id):
            continue
        records.append(OrderedDict([
            ("run_id", record.run_id), ("label", sweep.label(record)), ("outcome", end.get("outcome")),
            ("exit_status", end.get("exit_status")), ("message", end.get("message", "")),
            ("log", end.get("log", store.log_file(record.run_id))), ("log_tail", end.get("log_tail", [])),
            ("params", record.params), ("start", end.get("start")), ("end", end.get("end")),
        ]))
    return records


def run_sweep(sweep, store, executor, timeout=None, only=None, progress_stream=None, bar=None,
              say=print, rerun_command=None):
    """Run what is not done of ``sweep`` into ``store`` with ``executor``.

    Parameters
    ----------
    sweep : Sweep
    store : Store
    executor : orchestrator.executors.Executor
        Its ``preflight`` must already have passed.
    timeout : float, optional
        Per-run timeout in seconds; None: each run's default
        (:func:`orchestrator.cost.run_timeout`); 0: none.
    only : list of str, optional
        Run only these ids (they must be in the sweep).
    progress_stream : file, optional
        Where progress goes (default standard error).
    bar : bool, optional
        Force the progress bar on or off (default: on a terminal).
    say : callable
        Prints a message line.
    rerun_command : callable, optional
        ``rerun_command(run_ids) -> str``, the command that reruns failed runs.

    Returns
    -------
    SweepResult
    """
    result = SweepResult()
    t0 = time.time()
    # a sweep starts unasked; a gentle stop asked for from now on is kept (orchestrator/drain.py)
    drain.clear()
    store.ensure_dirs()
    for path in store.remove_stale_temporaries():
        say("  removed %s, left half-written by a run that died" % os.path.relpath(path, store.root))
    write_sweep_file(sweep, store, say)
    done, todo = plan(sweep, store, only)
    result.total = len(done) + len(todo)
    result.already_done = [r.run_id for r in done]
    missing = [r for r, why in todo if why == MISSING]
    invalid = [(r, why) for r, why in todo if why != MISSING]
    say("sweep %r: %d runs; %d done, %d to run (%d missing, %d invalid)"
        % (sweep.name, result.total, len(done), len(todo), len(missing), len(invalid)))
    journal = Journal(store.journal_path)
    for record, why in invalid:
        say("  run %s (%s): its run file is %s; it is redone" % (record.run_id, sweep.label(record), why))
        result.invalid[record.run_id] = why
        journal.write("invalid", run_id=record.run_id, label=sweep.label(record), problems=why)
        path = store.run_file(record.run_id)
        if os.path.exists(path):
            shutil.move(path, path + ".invalid")
    if todo:
        records = bed_interleaved([r for r, _ in todo])
        try:
            tasks = make_tasks(sweep, store, records, timeout)
            problem = store.write_problem()
        except OSError as err:
            problem = "cannot write in %s: %s" % (store.root, err.strerror or err)
        if problem:
            raise StoreUnwritable("%s; nothing was started. Make room (or make the folder writable) and rerun "
                                  "the same command" % problem)
        estimate = cost.sweep_cost(records, cached=store)
        factor, factor_source = machine.speed_factor()
        # the estimate and the machine factor it used, so that an archive's journal can check the cost model
        # against the times it records (bench/rate_over_time.py)
        journal.write("sweep_start", sweep=sweep.name, runs=result.total, to_run=len(tasks),
                      executor=executor.describe(), jobs=executor.jobs, pid=os.getpid(),
                      host=socket.gethostname(), command=" ".join(sys.argv), machine_factor=factor,
                      machine_factor_source=factor_source, estimate_core_seconds=estimate["core_seconds"],
                      estimate_wall_seconds=cost.wall_estimate(estimate, executor.jobs))
        say("running %d runs with %s; %s" % (len(tasks), executor.describe(),
                                             describe_timeouts([t.timeout for t in tasks], timeout)))
        say("estimated %.2g core-hours (%d beds to deposit and %d intruders to settle; %d found cached), about %s "
            "of wall time at %d at a time (orchestrator/cost.py; %s)"
            % (estimate["core_seconds"] / 3600.0, estimate["beds"], estimate["settles"], estimate["cached"],
               cost.format_seconds(cost.wall_estimate(estimate, executor.jobs)), executor.jobs, factor_source))
        shares = cost.run_shares(records, cached=store)
        progress = Progress(len(tasks), progress_stream, bar,
                            estimates={task.label: share for task, share in zip(tasks, shares)})
        events = _Events(journal, progress, executor.name, result, store,
                         estimates=dict((task.run_id, share) for task, share in zip(tasks, shares)))
        try:
            with drain.for_a_sweep():
                if executor.drains:
                    say(drain.hint(os.getpid()))
                executor.run(tasks, events, store)
                result.stop_asked = drain.requested()
            if result.stop_asked and executor.drains:
                result.not_started = [t.run_id for t in tasks if t.run_id not in result.ran]
            elif result.stop_asked:
                say("a gentle stop was asked for, but the %s executor cannot start fewer runs: it ran them all"
                    % executor.name)
        except BaseException as err:
            events.interrupted(tasks)
            try:
                journal.write("sweep_end", sweep=sweep.name, outcome=str(INTERRUPTED),
                              wall_time=time.time() - t0)
            except StoreUnwritable:
                pass
            if isinstance(err, StoreUnwritable):
                done_now = len(result.ok) + len(result.already_done)
                raise StoreUnwritable("%s; the sweep stopped. The %d runs done are valid; make room (or make the "
                                      "folder writable) and rerun the same command to resume" % (err, done_now))
            raise
        finally:
            progress.close()
    result.failures = failure_records(sweep, store, only)
    try:
        atomic.write_json(store.failures_path, result.failures)
    except OSError as err:
        raise StoreUnwritable("cannot write %s: %s; the runs done are valid: make room and rerun the same command"
                              % (store.failures_path, err.strerror or err))
    result.wall_time = time.time() - t0
    if todo:
        outcome = drain.SWEEP_OUTCOME if result.drained else str(OK) if not result.failures else "failures"
        journal.write("sweep_end", sweep=sweep.name, outcome=outcome, ran=len(result.ran), ok=len(result.ok),
                      failed=len(result.failures), not_started=len(result.not_started), wall_time=result.wall_time)
    report(result, store, say, rerun_command)
    return result


def report(result, store, say=print, rerun_command=None):
    """Print the end of a sweep: counts, what failed, how to rerun it."""
    say("sweep done in %.1f s: %d ran (%d ok), %d were already done, %d failed"
        % (result.wall_time, len(result.ran), len(result.ok), len(result.already_done), len(result.failures)))
    if result.drained:
        say("stopped gently: the running runs finished, %d were not started; rerun the same command to resume"
            % len(result.not_started))
    if not result.failures:
        return
    say("failed runs (records in %s, journal %s):" % (store.failures_path, store.journal_path))
    for failure in result.failures:
        say("  %s (%s): %s %s; log %s" % (failure["run_id"], failure["label"], failure["outcome"],
                                          failure["message"], failure["log"]))
        for line in failure["log_tail"][-5:]:
            say("      | " + line)
    if rerun_command:
        say("rerun them with: " + rerun_command([f["run_id"] for f in result.failures]))
