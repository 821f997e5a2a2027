"""The command line of ``run.py``: the whole study, or one stage of it."""

import argparse
import importlib
import logging
import os
import shlex
import signal
import sys
import textwrap

from . import cost as costs
from . import drain
from .machine import speed_factor
from .journal import measured_pace, read_journal
from .executors.base import default_jobs, make_executor
from . import stage_stamps
from .lock import LockedError, StoreLock
from .options import add_options
from results_schema.errors import BadInput, SinktiltError
from results_schema import states

from .store import REPO_ROOT, Store
from .sweep_spec import SweepError

STAGES = ("all", "sweep", "collect", "analyze", "figures", "report", "table", "presets")
#: the stages other packages provide: stage -> (module, function)
EXTERNAL = {
    "analyze": ("sinktilt.analysis.pipeline", "analyze_store"),
    "figures": ("sinktilt.plots", "make_figures"),
    "report": ("sinktilt.plots.report", "write_report"),
}

EPILOG = """\
stages:
  all       (default) sweep, collect, analyze, figures, report
  sweep     run the runs not yet done into DIR/runs/ (missing or invalid ones only)
  collect   gather DIR/runs/*.h5 into DIR/study.nc (and DIR/snapshots/)
  analyze   DIR/study.nc -> DIR/summary.nc (sinktilt.analysis.pipeline)
  figures   the figures from the store (sinktilt.plots.make_figures)
  report    DIR/report.md (sinktilt.plots.report)
  table     write DIR/jobs.table for yade-batch and print the command that runs it
  presets   list the presets with their run counts and estimated cost

The runs of a study come from --preset NAME (sinktilt/presets/NAME.toml), --sweep FILE.toml
(a sweep file of your own, same format) or --table FILE (a yade-batch table).
Every stage is resumable: rerunning does only what is missing.  A study
directory DIR holds runs/ (one HDF5 file per run), logs/, beds/, journal.jsonl
(start and end of every run), failures.json, study.nc and summary.nc.
A running sweep stops gently on `kill -USR1 PID` (the running runs finish, no
more start; exit status 3) and at once on Ctrl-C or `kill PID`.

examples:
  python run.py presets
  python run.py --preset quick --out results/quick
  python run.py sweep --preset smoke --out /tmp/smoke --jobs 2 --timeout 600
  python run.py table --preset paper2d --out results/paper2d    # then run the printed yade-batch command
  python run.py collect --out results/paper2d
  python run.py sweep --preset paper3d --out /shared/p3d --executor dask --scheduler tcp://head:8786
"""


class InputProblems(BadInput):
    """Bad input found before anything started; ``problems`` lists all of it."""

    def __init__(self, problems):
        self.problems = list(problems)
        Exception.__init__(self, "; ".join(self.problems))


def build_parser():
    """The argparse parser of ``run.py``."""
    parser = argparse.ArgumentParser(
        prog=program_name(), formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EPILOG,
        description=wrap("sinktilt: YADE DEM study of intruders sinking or tilting in a laterally shaken "
                         "granular bed. Runs a sweep of YADE simulations, collects them into a labelled "
                         "xarray store (netCDF4/HDF5), analyses them and makes the figures and the report."))
    parser.add_argument("stage", nargs="?", default="all", choices=STAGES, metavar="STAGE",
                        help="one of: %s (default: all)" % ", ".join(STAGES))
    add_options(parser)
    parser.add_argument("--version", action="version", version=version_text())
    loudness = parser.add_mutually_exclusive_group()
    loudness.add_argument("-q", "--quiet", action="store_true", help="print only warnings and errors")
    loudness.add_argument("-v", "--verbose", action="store_true", help="print debug messages too")
    return parser


def program_name():
    """``sinktilt`` when run as the installed console script, else ``run.py``."""
    return "sinktilt" if os.path.basename(sys.argv[0] if sys.argv else "") == "sinktilt" else "run.py"


def version_text():
    """'run.py (sinktilt) 0.2.0 (model 3, run file schema 3)' (``sinktilt`` for the console script)."""
    from results_schema import layout, parameters
    from . import __version__
    return "%s (sinktilt) %s (model %d, run file schema %s)" % (
        program_name(), __version__, parameters.PARAMETERS_VERSION, layout.SCHEMA_VERSION)


#: the logger every stage's messages go through (``-q``: warnings and errors only; ``-v``: debug too)
LOG = logging.getLogger("sinktilt")


class _Stream(logging.StreamHandler):
    """A stream handler that lets a closed pipe through (logging would print a traceback per line)."""

    def handleError(self, record):
        if isinstance(sys.exc_info()[1], BrokenPipeError):
            raise sys.exc_info()[1]
        logging.StreamHandler.handleError(self, record)


def setup_logging(verbosity):
    """Messages to standard output, warnings and errors to standard error; ``verbosity`` -1, 0 or 1."""
    LOG.handlers[:] = []
    LOG.propagate = False
    out = _Stream(sys.stdout)
    out.addFilter(lambda record: record.levelno < logging.WARNING)
    err = _Stream(sys.stderr)
    err.setLevel(logging.WARNING)
    for handler in (out, err):
        handler.setFormatter(logging.Formatter("%(message)s"))
        LOG.addHandler(handler)
    LOG.setLevel({-1: logging.WARNING, 0: logging.INFO, 1: logging.DEBUG}[verbosity])


def _emit(level, text):
    """Send one line to the ``sinktilt`` logger at ``level`` and flush it (logging set up if it is not)."""
    if not LOG.handlers:
        setup_logging(0)
    LOG.log(level, text)
    for handler in LOG.handlers:
        handler.flush()


def say(text):
    """Print a message line (the ``sinktilt`` logger at INFO: standard output unless ``-q``)."""
    _emit(logging.INFO, text)


def warn(text):
    """Print a warning line (standard error, also with ``-q``): data set aside, not lost silently."""
    _emit(logging.WARNING, text)


def complain(text):
    """Print an error line (standard error, also with ``-q``)."""
    _emit(logging.ERROR, text)


def load_source(args):
    """The Sweep named by --preset, --sweep or --table (None if none given).

    Raises
    ------
    orchestrator.sweep_spec.SweepError
    """
    if args.preset:
        from .presets import load_preset
        return load_preset(args.preset)
    if args.sweep:
        from .sweep_spec import load_sweep_file
        return load_sweep_file(args.sweep, kind="sweep")
    if args.table:
        from .table import sweep_from_table
        return sweep_from_table(args.table)
    return None


def source_arguments(args):
    """The command-line words naming the sweep source (for printed commands)."""
    if args.preset:
        return ["--preset", args.preset]
    if args.sweep:
        return ["--sweep", args.sweep]
    if args.table:
        return ["--table", args.table]
    return []


def rerun_command(args):
    """``f(run_ids) -> str``: the command that reruns the given runs."""
    def command(run_ids):
        words = ["python", "run.py", "sweep"] + source_arguments(args) + ["--out", args.out]
        if args.executor != "local":
            words += ["--executor", args.executor]
        if args.scheduler:
            words += ["--scheduler", args.scheduler]
        if args.timeout is not None:
            words += ["--timeout", "%g" % args.timeout]
        if args.threads_when_idle:
            words += ["--threads-when-idle"]
        words += ["--runs", ",".join(run_ids)]
        return " ".join(shlex.quote(w) for w in words)
    return command


def check_arguments(args):
    """Problems of the command line itself (list of str)."""
    problems = []
    if args.stage != "presets" and not args.out:
        problems.append("stage %r needs --out DIR (the study directory)" % args.stage)
    if args.stage in ("all", "sweep", "table") and not (args.preset or args.sweep or args.table):
        problems.append("stage %r needs the runs: --preset NAME, --sweep FILE.toml or --table FILE "
                        "(see `python run.py presets`)" % args.stage)
    if args.jobs is not None and args.jobs < 1:
        problems.append("--jobs %d: must be at least 1" % args.jobs)
    if args.timeout is not None and not args.timeout >= 0:
        problems.append("--timeout %g: must be a number of seconds (0: no timeout)" % args.timeout)
    if args.scheduler and args.executor != "dask":
        problems.append("--scheduler needs --executor dask")
    if args.out and os.path.exists(args.out) and not os.path.isdir(args.out):
        problems.append("--out %s: exists and is not a directory" % args.out)
    # the stages after the sweep read a study: refused before anything (the lock, a folder) is created
    if args.out and args.stage == "collect" and not os.path.isdir(args.out):
        problems.append("stage 'collect' needs a study folder: --out %s does not exist (run `run.py sweep` "
                        "first)" % args.out)
    if args.out and args.stage in ("analyze", "figures", "report") and \
            not os.path.exists(Store(args.out).study_path):
        problems.append("stage %r needs a collected study: no study.nc in --out %s (run `run.py sweep` and "
                        "`run.py collect` first)" % (args.stage, args.out))
    for flag, given in (("--dry-run", args.dry_run), ("--threads-when-idle", args.threads_when_idle)):
        if given and args.stage not in ("all", "sweep"):
            problems.append("%s: only for the stages sweep and all (got %r)" % (flag, args.stage))
    return problems


def stage_presets(args):
    """List the presets: runs, beds, estimated core-seconds and wall time."""
    from .presets import PRESETS_DIR, load_preset, preset_names
    jobs = args.jobs or default_jobs()
    names = preset_names()
    say("presets in %s (cost from %s particle-steps per core-second on the model's machine, scaled to this one: "
        "%s; wall time on %d cores):"
        % (PRESETS_DIR, ", ".join("%.2g in %s" % (v, k) for k, v in costs.THROUGHPUT.items()), speed_factor()[1],
           jobs))
    say("  %-9s %5s %5s %14s %12s  %s" % ("name", "runs", "beds", "core-seconds", "wall", "title"))
    bad = []
    for name in names:
        try:
            sweep = load_preset(name)
        except SweepError as err:
            bad.extend(err.problems)
            say("  %-9s (does not load: %d problems, below)" % (name, len(err.problems)))
            continue
        cost = costs.sweep_cost(sweep.records)
        say("  %-9s %5d %5d %14.0f %12s  %s" % (
            name, cost["runs"], cost["beds"], cost["core_seconds"],
            costs.format_seconds(costs.wall_estimate(cost, jobs)), sweep.title))
    if bad:
        raise InputProblems(bad)
    return 0


def stage_table(args, sweep, store):
    """Write DIR/jobs.table (runs not done) and print the yade-batch command."""
    from .sweep_runner import make_tasks, plan, write_sweep_file
    from .table import batch_command, shell_join, write_table
    store.ensure_dirs()
    write_sweep_file(sweep, store, say)
    done, todo = plan(sweep, store, _only(args))
    tasks = make_tasks(sweep, store, [r for r, _ in todo])
    write_table(store.table_path, [(t.run_id, t.params, t.out_path) for t in tasks], REPO_ROOT,
                title="sinktilt yade-batch job table: sweep %r, %d of %d runs (the ones not done yet)\n"
                      "run from the repository root (%s):\n  %s\nthen: python run.py collect --out %s"
                      % (sweep.name, len(tasks), len(done) + len(todo), REPO_ROOT,
                         shell_join(batch_command(store, args.jobs or default_jobs(), REPO_ROOT)), args.out))
    say("wrote %s: %d runs to do (%d of the sweep's %d are done)"
        % (store.table_path, len(tasks), len(done), len(done) + len(todo)))
    say("run it from %s with:\n  %s" % (REPO_ROOT, shell_join(batch_command(store, args.jobs or default_jobs(),
                                                                         REPO_ROOT))))
    say("then collect with:\n  python run.py collect --out %s" % args.out)
    return 0


class DryRun(object):
    """What a sweep would do, from :func:`dry_run` (the API's ``sinktilt.sweep(..., dry_run=True)``).

    Attributes
    ----------
    done : list of str
        Ids of the runs whose output exists and validates.
    todo : list of (str, str, str, float)
        The runs to do, in the order they would start: id, label, why
        ('missing', or 'invalid: ' and the problems), estimated core-seconds.
    core_seconds, wall_seconds : float
        The estimate, deposition and settling included (0 with nothing to do).
    jobs : int
        The runs at once the wall time assumes.
    """

    def __init__(self, done, todo, core_seconds, wall_seconds, jobs):
        self.done, self.todo = done, todo
        self.core_seconds, self.wall_seconds, self.jobs = core_seconds, wall_seconds, jobs

    def __repr__(self):
        return "DryRun(%d done, %d to do, %.0f core-seconds, %.0f s of wall time at %d at a time)" % (
            len(self.done), len(self.todo), self.core_seconds, self.wall_seconds, self.jobs)


def dry_run(sweep, store, only, args):
    """Print what ``sweep`` would run into ``store`` and what it would cost; create nothing; return a DryRun."""
    from .sweep_runner import bed_interleaved, describe_timeouts, plan, run_timeouts
    done, todo = plan(sweep, store, only)
    why = dict((r.run_id, reason) for r, reason in todo)
    records = bed_interleaved([r for r, _ in todo])
    jobs = args.jobs or default_jobs()
    result = DryRun([r.run_id for r in done], [(r.run_id, sweep.label(r), why[r.run_id], costs.run_cost(r.params))
                                               for r in records], 0.0, 0.0, jobs)
    missing = sum(1 for _, why in todo if why == states.MISSING)
    say("dry run: sweep %r into %s: %d runs; %d done, %d to run (%d missing, %d invalid)"
        % (sweep.name, store.root, len(done) + len(todo), len(done), len(todo), missing, len(todo) - missing))
    if records:
        estimate = costs.sweep_cost(records, cached=store)
        say("  estimated %.2g core-hours (%d beds to deposit, %d intruders to settle, %d of them found in %s), "
            "about %s of wall time at %d at a time"
            % (estimate["core_seconds"] / 3600.0, estimate["beds"], estimate["settles"], estimate["cached"],
               os.path.relpath(store.beds_dir, store.root), costs.format_seconds(costs.wall_estimate(estimate, jobs)),
               jobs))
        result.core_seconds = estimate["core_seconds"]
        result.wall_seconds = costs.wall_estimate(estimate, jobs)
        say("  the cost model scaled to this machine: %s" % speed_factor()[1])
        pace = measured_pace(read_journal(store.journal_path))
        if pace:
            say("  at this study's own pace, about %s: its latest sweep's %d finished runs took %.2fx their "
                "estimates (%s, on %s, %s at a time)"
                % (costs.format_seconds(result.wall_seconds * pace["ratio"]), pace["runs"], pace["ratio"],
                   str(pace["since"])[:16].replace("T", " "), pace["host"], pace["jobs"]))
        say("  " + describe_timeouts(run_timeouts(records, args.timeout), args.timeout))
        for record in records:
            say("  %s  %s  ~%s" % (record.run_id, sweep.label(record),
                                    costs.format_seconds(costs.run_cost(record.params))))
    say("dry run: nothing was run or written")
    return result


def _only(args):
    if not args.runs:
        return None
    return [r.strip() for r in args.runs.split(",") if r.strip()]


def stage_external(stage, out):
    """Call a stage of sinktilt.analysis or sinktilt.plots, imported only now (xarray, matplotlib)."""
    module_name, function_name = EXTERNAL[stage]
    result = getattr(importlib.import_module(module_name), function_name)(out)
    if isinstance(result, (list, tuple)):
        say("%s: %d files%s" % (stage, len(result), "".join("\n  " + str(p) for p in result)))
    else:
        say("%s: wrote %s" % (stage, result))
    return result


def main(argv=None):
    """Run ``run.py`` with ``argv``; return the exit status.

    0: done; 1: done, but some runs failed or a stage failed; 2: bad input
    (every problem listed, nothing started); 3: stopped gently
    (``kill -USR1``, :mod:`orchestrator.drain`): the runs that ran are done,
    the others and the later stages not started (1 instead if a run failed).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    setup_logging(-1 if args.quiet else (1 if args.verbose else 0))
    # a batch system's SIGTERM stops the runs as Ctrl-C does, journalled
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        # and SIGUSR1 stops a sweep gently, whenever it comes (orchestrator/drain.py)
        with drain.listening():
            return _main(args)
    except InputProblems as err:
        complain("%s: nothing started; %d problem%s:\n%s" % (
            program_name(), len(err.problems), "" if len(err.problems) == 1 else "s", "\n".join("  - " + p for p in err.problems)))
        return 2
    except SinktiltError as err:
        # every stage's errors for the user (results_schema/errors.py): a message and an exit status
        complain("%s: %s" % (program_name(), err))
        return err.exit_status
    except KeyboardInterrupt:
        complain("run.py: interrupted; running runs were stopped and journalled; rerun the same command to resume")
        return 130
    except BrokenPipeError:
        # the reader went away (`run.py table | head`): stop quietly, and let
        # the interpreter's last flush go nowhere instead of raising again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    finally:
        signal.signal(signal.SIGTERM, previous)


def _terminate(signum, frame):
    raise KeyboardInterrupt("signal %d" % signum)


def _main(args):
    return execute(args)[0]


def execute(args):
    """Run the stage(s) ``args`` name; return ``(status, results)``.

    The command line and the Python API (:mod:`sinktilt`) share it.
    ``results`` maps each stage run to what it returned (the sweep: a
    :class:`~orchestrator.sweep_runner.SweepResult`; collect: the study's path;
    analyze, report: the file written; figures: the list of files).

    Raises
    ------
    InputProblems
        Bad input, every problem listed; nothing was started.
    """
    if args.stage == "presets":
        problems = check_arguments(args)
        if problems:
            raise InputProblems(problems)
        return stage_presets(args), {}
    problems = check_arguments(args)
    sweep = None
    try:
        sweep = load_source(args)
    except SweepError as err:
        problems.extend(err.problems)
    only = _only(args)
    if sweep is not None and only:
        unknown = [i for i in only if i not in sweep.by_id()]
        problems.extend("--runs: %r is not a run of sweep %r" % (i, sweep.name) for i in unknown)
    if problems:
        raise InputProblems(problems)
    store = Store(args.out)
    if args.dry_run:
        return 0, {"sweep": dry_run(sweep, store, only, args)}
    executor = None
    if args.stage in ("all", "sweep"):
        try:
            executor = make_executor(args.executor, args.jobs, args.scheduler, args.timeout, args.threads_when_idle)
        except ValueError as err:
            raise InputProblems([str(err)])
        problems.extend(executor.preflight(store))
    if args.stage == "table" or (executor is not None and executor.needs_table):
        from .table import path_problems, table_problems
        if args.stage == "table":
            problems.extend(path_problems(store.root, "--out"))
        problems.extend(table_problems(sweep))
    lock = StoreLock(store.lock_path)
    if not problems:
        try:
            lock.acquire()
        except LockedError as err:
            problems.append(str(err))
    if problems:
        if executor is not None:
            executor.close()
        raise InputProblems(problems)
    try:
        return _run_stages(args, sweep, store, executor, only)
    finally:
        if executor is not None:
            executor.close()
        lock.release()


def _run_stages(args, sweep, store, executor, only):
    from .sweep_runner import run_sweep
    status, results = 0, {}
    stages = ["sweep", "collect", "analyze", "figures", "report"] if args.stage == "all" else [args.stage]
    for stage in stages:
        if stage == "table":
            return stage_table(args, sweep, store), {"table": store.table_path}
        if stage == "sweep":
            result = run_sweep(sweep, store, executor, timeout=args.timeout, only=only, say=say,
                               rerun_command=rerun_command(args))
            results[stage] = result
            if result.failures:
                status = 1
            if result.stop_asked:
                # asked to stop: no later stage (it would read a study with runs still to come); a failure
                # says more than the stop, so it keeps its status
                return status or drain.EXIT_STATUS, results
        elif drain.requested():
            # a gentle stop asked for after the sweep: no further stage starts
            say("stopped gently before %s: rerun the same command to go on" % stage)
            return status or drain.EXIT_STATUS, results
        elif stage == "collect":
            # xarray is imported only for the stages that need it
            from .collect import collect
            collect(store, sweep, say=say, force=args.force, warn=warn)
            results[stage] = store.study_path
        else:
            # hashed once, before the stage: what it read is what the stamp says
            before = stage_stamps.fingerprint(store, stage)
            if not args.redo and stage_stamps.up_to_date(store, stage, before):
                say("%s: up to date (its inputs and code are unchanged since it ran; --redo redoes it)" % stage)
                results[stage] = stage_stamps.outputs(store, stage)
                continue
            stage_stamps.forget(store, stage)
            results[stage] = stage_external(stage, store.root)
            stage_stamps.record(store, stage, before)
    return status, results


def wrap(text):
    """Wrap a paragraph to 78 columns."""
    return "\n".join(textwrap.wrap(text, 78))
