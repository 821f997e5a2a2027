"""The stages' options, declared once: the command line's parser and the Python API are both built from them.

Each :class:`Option` has its attribute name (what the stages read:
``args.jobs``), its command-line flag, its Python keyword (``--sweep
FILE`` is ``sweep_file=`` in the API, beside the ``sweep`` function), its
type and its help.  :func:`add_options` puts them on an ``argparse``
parser for ``run.py``; :func:`stage_arguments` makes the same arguments
from keywords for ``sinktilt.sweep(out, jobs=2)``, checking each value's
type as the command line's conversion would, without a parser.
"""

import os
from types import SimpleNamespace

from results_schema.errors import BadInput


class Option(object):
    """One option of the stages.

    Parameters
    ----------
    dest : str
        The attribute the stages read.
    flag : str
        The command line's flag.
    kind : type
        ``str``, ``int``, ``float``, ``bool`` (a flag that takes no value) or
        ``list`` (run ids: a comma-separated string on the command line, a
        list or a string in Python).
    help : str
    metavar : str, optional
    choices : sequence, optional
    default : optional
    group : str, optional
        Options of one group exclude each other (``--preset``, ``--sweep``,
        ``--table``).
    keyword : str, optional
        The API's name, where it is not ``dest``.
    """

    def __init__(self, dest, flag, kind, help, metavar=None, choices=None, default=None, group=None, keyword=None):
        self.dest, self.flag, self.kind, self.help = dest, flag, kind, help
        self.metavar, self.choices, self.default, self.group = metavar, choices, default, group
        self.keyword = keyword or dest


def _options():
    from .executors.base import EXECUTORS, default_jobs
    return (
        Option("preset", "--preset", str, "a preset, sinktilt/presets/NAME.toml (see `run.py presets`)", "NAME",
               group="source"),
        Option("sweep", "--sweep", str, "your own sweep file (same format as the presets)", "FILE.toml",
               group="source", keyword="sweep_file"),
        Option("table", "--table", str, "a yade-batch table whose lines are the runs", "FILE", group="source"),
        Option("out", "--out", str, "the study directory", "DIR"),
        Option("executor", "--executor", str,
               "local: a pool of processes on this machine (default); yade-batch: YADE's batch runner on "
               "DIR/jobs.table; dask: a Dask cluster (--scheduler) or a LocalCluster",
               choices=EXECUTORS, default="local"),
        Option("jobs", "--jobs", int, "runs at a time, each single-threaded unless --threads-when-idle (default: "
                                      "the %d cores here)" % default_jobs(), "N"),
        Option("threads_when_idle", "--threads-when-idle", bool,
               "sweep, all (local executor): when fewer runs are left than cores are free, give the starting run "
               "the idle cores as OpenMP threads (yade -jN, N = free cores // runs left: on 2 cores a sweep's last "
               "run gets 2). Off by default: a threaded run is not bit-identical to a single-threaded one, so a "
               "resumed sweep would not equal a clean one (docs/performance.md 12.3); each run file records its "
               "'threads'", default=False),
        Option("scheduler", "--scheduler", str,
               "with --executor dask: address of a running Dask scheduler, e.g. tcp://head:8786 (default: start "
               "a LocalCluster of --jobs workers)", "ADDR"),
        Option("timeout", "--timeout", float,
               "kill a run after S seconds (it is recorded as failed; default: 3x the run's estimate + 1 min; "
               "0: no limit)", "S"),
        Option("runs", "--runs", list, "sweep only these run ids (as printed for failed runs)", "ID[,ID...]"),
        Option("force", "--force", bool, "collect: rebuild study.nc even if up to date, or if it would hold fewer "
                                         "completed runs than the one there", default=False),
        Option("redo", "--redo", bool, "analyze, figures, report: redo them even if their inputs and code are "
                                       "unchanged since they ran (DIR/stages.json)", default=False),
        Option("dry_run", "--dry-run", bool, "sweep, all: print the plan (runs done and to do, their cost and "
                                             "timeouts) and stop; nothing is run or written", default=False),
    )


#: the options, in the order of ``run.py --help``
OPTIONS = _options()


def add_options(parser):
    """Add :data:`OPTIONS` to an ``argparse`` parser."""
    groups = {}
    for option in OPTIONS:
        target = parser
        if option.group:
            if option.group not in groups:
                groups[option.group] = parser.add_mutually_exclusive_group()
            target = groups[option.group]
        if option.kind is bool:
            target.add_argument(option.flag, dest=option.dest, action="store_true", help=option.help)
            continue
        target.add_argument(option.flag, dest=option.dest, metavar=option.metavar, choices=option.choices,
                            default=option.default, help=option.help,
                            type=option.kind if option.kind in (int, float) else None)


def _checked(stage, option, value):
    """``value`` as the stage reads it, or BadInput naming the option and what it expects."""
    if value is None:
        return None

    def refuse(expected):
        raise BadInput("sinktilt.%s: option %s = %r: expected %s" % (stage, option.keyword, value, expected))
    if option.kind is bool:
        if not isinstance(value, bool):
            refuse("True or False")
        return value
    if option.kind in (int, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                (option.kind is int and isinstance(value, float) and not value.is_integer()):
            refuse("a whole number" if option.kind is int else "a number")
        return option.kind(value)
    if option.kind is list:
        if isinstance(value, str):
            return value
        try:
            ids = list(value)
        except TypeError:
            refuse("run ids (a list of str)")
        if not all(isinstance(v, str) for v in ids):
            refuse("run ids (a list of str)")
        return ",".join(ids)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if not isinstance(value, str):
        refuse("text")
    return value


def stage_arguments(stage, out, options):
    """The arguments of ``stage`` on ``out`` from the API's keywords, as the command line would give them.

    Parameters
    ----------
    stage : str
        A stage of ``run.py``.
    out : str or path or None
        The study directory.
    options : dict
        The API's keywords (:attr:`Option.keyword`).

    Returns
    -------
    types.SimpleNamespace
        Every option's ``dest`` (its default where not given), ``stage``,
        ``quiet`` and ``verbose`` (False).

    Raises
    ------
    TypeError
        For a keyword that is no option (the message lists the known ones).
    BadInput
        For a value of the wrong type, naming the option.
    """
    by_keyword = dict((o.keyword, o) for o in OPTIONS if o.dest != "out")
    args = SimpleNamespace(stage=stage, quiet=False, verbose=False, **dict((o.dest, o.default) for o in OPTIONS))
    args.out = _checked(stage, Option("out", "--out", str, ""), out)
    for key, value in options.items():
        if key not in by_keyword:
            raise TypeError("sinktilt.%s: unknown option %r (known: %s)" % (stage, key, ", ".join(sorted(by_keyword))))
        setattr(args, by_keyword[key].dest, _checked(stage, by_keyword[key], value))
    return args
