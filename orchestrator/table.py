"""yade-batch job tables: write ``DIR/jobs.table``, read (and check) a table.

The format is YADE's (``yade.utils.TableParamReader``): blank-separated
columns, the first non-comment line holds the column names, ``#`` starts a
comment, ``=`` repeats the value above, and each value is a Python literal
or a little arithmetic (so text is quoted), read by
:func:`results_schema.cells.evaluate_cell` without ``eval`` (the run script
reads its line the same way, not with YADE's ``readParamsFromTable``).  The
``description`` column holds the run id, which names the log file
(``--log DIR/logs/@.log``); the ``out`` column the run file.
"""

import os
import re
import shlex
from collections import OrderedDict

from results_schema import parameters as P
from results_schema.cells import CellError, evaluate_cell

from results_schema import atomic
from .sweep_spec import Sweep, SweepError, normalize_candidates

#: Columns a table may have besides parameters (ignored when reading).
SPECIAL_COLUMNS = ("description", "out")
_UNSAFE = re.compile(r"[\s#'\"\\]")


def path_problems(path, what):
    """Problems of a path that must go into a table or a yade-batch log pattern."""
    problems = []
    if _UNSAFE.search(path):
        problems.append("%s %r contains blanks, quotes, backslashes or '#', which a yade-batch table "
                        "cannot hold" % (what, path))
    if re.search(r"[$%@]", path):
        problems.append("%s %r contains '$', '%%' or '@', which yade-batch's --log pattern replaces"
                        % (what, path))
    return problems


def table_problems(sweep):
    """Values of a sweep that a yade-batch table cannot hold (list of str)."""
    problems = []
    for record in sweep.records:
        for name, value in record.params.items():
            try:
                format_value(value)
            except ValueError as err:
                problems.append("run %s (%s): parameter %r: %s" % (record.run_id, sweep.label(record), name, err))
    return problems


def format_value(value):
    """A parameter value as a table cell (a Python literal without blanks)."""
    if isinstance(value, bool):
        return "True" if value else "False"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, int):
        return str(value)
    text = str(value)
    if _UNSAFE.search(text):
        raise ValueError("value %r cannot go into a yade-batch table (blanks, quotes or '#')" % text)
    return repr(text)


def relative_to(path, cwd):
    """``path`` relative to ``cwd`` if it lies inside it, else absolute."""
    path = os.path.abspath(path)
    cwd = os.path.abspath(cwd)
    if os.path.commonpath([path, cwd]) == cwd:
        return os.path.relpath(path, cwd)
    return path


def batch_command(store, jobs, cwd, table_path=None, executable=None):
    """The yade-batch command line (list of str) that runs ``table_path`` from ``cwd``."""
    table_path = table_path or store.table_path
    command = ["yade-batch", "--log", os.path.join(relative_to(store.logs_dir, cwd), "@.log"),
               "-j", str(jobs), "--job-threads", "1", "--disable-pynotify"]
    if executable:
        command += ["--executable", executable]
    command += [relative_to(table_path, cwd), os.path.join("yade_scripts", "shake.py")]
    return command


def write_table(path, rows, cwd, title=""):
    """Write a yade-batch table atomically.

    Parameters
    ----------
    path : str
        The table file.
    rows : list of (run_id, params, out_path)
        One line per run: full parameter record and run file path.
    cwd : str
        Where yade-batch will run (the repository root); ``out`` paths are
        written relative to it when inside it.
    title : str
        Comment lines put at the top.
    """
    columns = ["description"] + [n for n in P.PARAMETERS]
    lines = [[c for c in columns]]
    for run_id, params, out_path in rows:
        values = dict(params)
        values["out"] = relative_to(out_path, cwd)
        lines.append([run_id] + [format_value(values[n]) for n in P.PARAMETERS])
    widths = [max(len(line[i]) for line in lines) for i in range(len(columns))]
    text = "".join("# %s\n" % t for t in title.splitlines()) if title else ""
    for line in lines:
        text += "  ".join(cell.ljust(w) for cell, w in zip(line, widths)).rstrip() + "\n"
    atomic.write_text(path, text)


def read_table(path):
    """Read a yade-batch table.

    Returns
    -------
    rows : list of (line_number, OrderedDict)
        The parameter values of each line (special columns left out).
    problems : list of str
        Every malformed line, each naming file, line and column.
    """
    problems = []
    try:
        with open(path, encoding="utf-8") as handle:
            raw = handle.read().splitlines()
    except OSError as err:
        return [], ["cannot read %s: %s" % (path, err.strerror or err)]
    headings = None
    rows = []
    previous = {}
    for number, line in enumerate(raw, 1):
        line = re.sub(r"\s*#.*", "", line)
        if not line.strip():
            continue
        cells = line.split()
        if headings is None:
            headings = [c[:-1] if c.endswith("!") else c for c in cells]
            for name in headings:
                if name.startswith("!") or name in SPECIAL_COLUMNS or name in P.PARAMETERS:
                    continue
                problems.append("%s:%d: column %r is not a parameter" % (path, number, name))
            continue
        if len(cells) != len(headings):
            problems.append("%s:%d: %d values for %d columns" % (path, number, len(cells), len(headings)))
            continue
        values = OrderedDict()
        for name, cell in zip(headings, cells):
            if name.startswith("!") or name in SPECIAL_COLUMNS or name not in P.PARAMETERS:
                continue
            if cell == "=":
                if name not in previous:
                    problems.append("%s:%d: column %r: '=' with no value above" % (path, number, name))
                    continue
                cell = previous[name]
            previous[name] = cell
            if cell == "*":
                continue  # readParamsFromTable: '*' means the default
            try:
                values[name] = evaluate_cell(cell)
            except CellError as err:
                problems.append("%s:%d: column %r: cannot read value %r: %s" % (path, number, name, cell, err))
        rows.append((number, values))
    if headings is None:
        problems.append("%s: no column names (empty table)" % path)
    return rows, problems


def sweep_from_table(path):
    """A :class:`~orchestrator.sweep_spec.Sweep` of a yade-batch table's lines.

    Raises
    ------
    SweepError
        Listing every bad line, column and value, by line number.
    """
    rows, problems = read_table(path)
    candidates = []
    for number, values in rows:
        origin = dict((name, "%s:%d: column %r" % (path, number, name)) for name in values)
        candidates.append((values, origin, list(values)))
    records = normalize_candidates(candidates, problems, path)
    if problems:
        raise SweepError(problems, path)
    name = os.path.splitext(os.path.basename(path))[0]
    spec = {"table": os.path.abspath(path), "runs": [dict(v) for _, v in rows]}
    return Sweep(name, records, spec, title="yade-batch table %s" % path, kind="table", source=path)


def shell_join(command):
    """A command list as one shell line."""
    return " ".join(shlex.quote(c) for c in command)
