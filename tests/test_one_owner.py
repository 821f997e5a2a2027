"""One spelling of each concept (issue 28): a grep of the library finds the run states only in their owner."""

import os
import re

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIBRARY = ("orchestrator", "results_schema", "sinktilt", "yade_scripts")  # sinktilt holds analysis/ and plots/
#: a run state written as a literal in code (docstrings quote them in single quotes)
STATE_LITERAL = re.compile(r"\"(ok|failed|missing|timeout|interrupted|absent)\"")
#: the one owner, and the lines that name another thing: coreutils' timeout program, the --timeout option
ALLOWED = {os.path.join("results_schema", "states.py"): None,
           os.path.join("orchestrator", "executors", "yadebatch.py"): 'find_program("timeout")',
           os.path.join("orchestrator", "options.py"): 'Option("timeout", "--timeout"'}


def _library_files():
    for package in LIBRARY:
        for folder, _, files in os.walk(os.path.join(REPO, package)):
            for name in files:
                if name.endswith(".py"):
                    yield os.path.relpath(os.path.join(folder, name), REPO)
    yield "run.py"


def test_run_states_are_spelled_only_in_results_schema_states():
    found = []
    for path in _library_files():
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if not STATE_LITERAL.search(line):
                    continue
                if path in ALLOWED and (ALLOWED[path] is None or ALLOWED[path] in line):
                    continue
                found.append("%s:%d: %s" % (path, number, line.strip()))
    assert found == [], "\n".join(found)


def test_the_states_compare_equal_to_what_files_store():
    import json
    import numpy as np
    from results_schema import states
    assert states.OK == "ok" and str(states.ABSENT) == "absent" and "%s" % states.FAILED == "failed"
    assert json.dumps([states.MISSING]) == '["missing"]'
    assert np.array([states.OK, states.TIMEOUT]).dtype.kind == "U"
    assert states.CELL_STATUSES == ("ok", "failed", "missing", "absent")


#: a study folder's file names, spelled only by their owner
FOLDER_LITERAL = re.compile(r"\"(study|summary)\.nc\"|\"summary\.csv\"|\"report\.(md|html)\"")


def test_the_study_folder_names_its_files_once():
    """Library and claims scripts take every path of a study folder from results_schema.study_folder."""
    owner = os.path.join("results_schema", "study_folder.py")
    scripts = [os.path.join("validation", n) for n in os.listdir(os.path.join(REPO, "validation")) if n.endswith(".py")]
    found = []
    for path in list(_library_files()) + scripts:
        if path == owner:
            continue
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                code = line.split("#", 1)[0]
                if FOLDER_LITERAL.search(code) and '"""' not in code:
                    found.append("%s:%d: %s" % (path, number, line.strip()))
    assert found == [], "\n".join(found)


def test_the_orchestrators_store_is_a_study():
    from orchestrator.store import Store
    from results_schema.study_folder import Study
    store = Store("somewhere")
    assert isinstance(store, Study) and store.summary_path.endswith(os.path.join("somewhere", "summary.nc"))


def test_the_api_and_the_command_line_make_the_same_arguments_from_one_table():
    """sinktilt.* fill the stages' arguments from orchestrator.options, as run.py's parser does, without argparse."""
    from orchestrator.cli import build_parser
    from orchestrator.options import OPTIONS, stage_arguments
    cli = vars(build_parser().parse_args(["sweep", "--out", "d", "--sweep", "s.toml", "--jobs", "3", "--timeout",
                                          "60", "--runs", "a,b", "--dry-run"]))
    api = vars(stage_arguments("sweep", "d", dict(sweep_file="s.toml", jobs=3, timeout=60, runs=["a", "b"],
                                                  dry_run=True)))
    assert api == cli
    assert set(api) == set(o.dest for o in OPTIONS) | {"stage", "quiet", "verbose"}
    with open(os.path.join(REPO, "sinktilt", "__init__.py"), encoding="utf-8") as f:
        api_source = f.read()
    assert "argparse" not in api_source and "_actions" not in api_source


def test_every_executor_comes_from_the_one_registry():
    from orchestrator.executors.base import EXECUTORS, REGISTRY, Executor, executor_class, make_executor
    assert EXECUTORS == ("local", "yade-batch", "dask")
    for name in REGISTRY:
        cls = executor_class(name)
        assert issubclass(cls, Executor) and cls.name == name
        assert cls.needs_table == (name == "yade-batch")
    assert make_executor("local", jobs=3).jobs == 3
    batch = make_executor("yade-batch", jobs=2, timeout=30.0)
    assert batch.timeout == 30.0 and batch.jobs == 2
    import pytest
    with pytest.raises(ValueError, match="unknown executor 'slurm' \\(choose from local, yade-batch, dask\\)"):
        make_executor("slurm")


def test_the_periodic_geometry_is_spelled_only_in_the_parameter_table():
    # every module says results_schema.parameters.PERIODIC_Y (docstrings quote the name in backticks)
    found = []
    for path in _library_files():
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if re.search(r"[\"']3d_periodic_y[\"']", line) and path != os.path.join("results_schema",
                                                                                           "parameters.py"):
                    found.append("%s:%d: %s" % (path, number, line.strip()))
    assert found == [], "\n".join(found)


def _string_literals(path):
    """(line, value) of every plain string literal of a Python file (docstrings and f-strings included)."""
    import ast
    import tokenize
    with open(os.path.join(REPO, path), encoding="utf-8") as f:
        for tok in tokenize.generate_tokens(f.readline):
            if tok.type == tokenize.STRING:
                try:
                    yield tok.start[0], ast.literal_eval(tok.string)
                except (ValueError, SyntaxError):
                    continue


def test_every_shape_is_spelled_only_in_the_shape_table():
    """A shape's name, label and colour are literals in results_schema/shapes.py alone (issue 28).

    The bare bed's name, "none", is also matplotlib's "no line" and the bed cache's "never": a literal "none" is
    a shape only on a line that speaks of an intruder.
    """
    from results_schema import shapes
    owner = os.path.join("results_schema", "shapes.py")
    spelled = set(shapes.NAMES) - {shapes.NONE}
    for s in shapes.SHAPE_LIST:
        spelled |= {s.label} | ({s.colour, s.marker} - {None, "o", "s"})  # "o" and "s" are any figure's markers
    # the snapshots draw every intruder in one red ("intruder in red", their caption says): not a shape's colour
    other = {os.path.join("sinktilt", "plots", "snapshots.py"): 'INTRUDER_FILL = "#d62728"'}
    found = []
    for path in _library_files():
        if path == owner:
            continue
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            lines = f.read().splitlines()
        for number, value in _string_literals(path):
            line = lines[number - 1]
            if other.get(path) == line.strip():
                continue
            if value in spelled or (value == shapes.NONE and "intruder" in line):
                found.append("%s:%d: %s" % (path, number, line.strip()))
    assert found == [], "\n".join(found)


def test_nothing_outside_yade_scripts_imports_it():
    """The geometry lives in results_schema (pure numpy): the figures and the analysis do not import yade_scripts."""
    found = []
    for path in _library_files():
        if path.startswith("yade_scripts"):
            continue
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if re.match(r"\s*(from yade_scripts|import yade_scripts|import intruder_geometry)", line):
                    found.append("%s:%d: %s" % (path, number, line.strip()))
    assert found == [], "\n".join(found)
    assert not os.path.exists(os.path.join(REPO, "yade_scripts", "intruder_geometry.py"))


def _regime_scope():
    """The library and the claims scripts: what must take the regimes from sinktilt.analysis.regime."""
    scripts = sorted(os.path.join("validation", n) for n in os.listdir(os.path.join(REPO, "validation"))
                     if n.endswith(".py"))
    return list(_library_files()) + scripts


#: the owner of the regimes' names and of their counting
REGIME_OWNER = os.path.join("sinktilt", "analysis", "regime.py")
_NAMES = r"(reg\.|regime\.)?(TILTED|TOPPLES|TILTS|AT_REST|SINKS_UPRIGHT)\b"
#: counting by hand with the owner's names: sum(r in TILTED ...), regimes.count(TOPPLES), np.isin(r, TILTED);
#: a sum of counts that regime.count made (the claims pool them over Gamma) is not one
HAND_COUNT = re.compile(r"\bsum\(.*(\bin|==)\s+" + _NAMES + r"|\.count\(\s*" + _NAMES
                        + r"|\bisin\([^)]*\b" + _NAMES)


def _regime_literals(paths):
    """file:line of every line with a string literal that is a regime's name, in ``paths`` (the owner left out).

    A literal is one whose whole value is a name ("topples"); prose that
    quotes a name inside a docstring, a label or the criterion's text is
    a longer string and is not one.
    """
    from sinktilt.analysis.regime import REGIMES
    found = []
    for path in paths:
        if path == REGIME_OWNER:
            continue
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            lines = f.read().splitlines()
        numbers = sorted(set(number for number, value in _string_literals(path) if value in REGIMES))
        found += ["%s:%d: %s" % (path, number, lines[number - 1].strip()) for number in numbers]
    return found


def test_the_regimes_are_spelled_only_in_sinktilt_analysis_regime():
    """Library and claims scripts compare and count with regime.AT_REST, TOPPLES, TILTS, SINKS_UPRIGHT (issue 28)."""
    found = _regime_literals(_regime_scope())
    assert found == [], "\n".join(found)


def test_the_regimes_are_counted_only_through_regime_count():
    found = []
    for path in _regime_scope():
        if path == REGIME_OWNER:
            continue
        with open(os.path.join(REPO, path), encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if HAND_COUNT.search(line.split("#", 1)[0]):
                    found.append("%s:%d: %s" % (path, number, line.strip()))
    assert found == [], "\n".join(found)


def test_the_regime_grep_finds_a_planted_literal(tmp_path):
    """The two greps above can fail: a module that spells a regime, or counts one by hand, is named by file:line."""
    planted = tmp_path / "planted.py"
    planted.write_text('"""A docstring that says "topples" is prose."""\n'
                       'TOPPLED = sum(r == "topples" for r in regimes)\n', encoding="utf-8")
    # an absolute path: os.path.join(REPO, path) is then the path itself
    assert _regime_literals([str(planted)]) == ['%s:2: TOPPLED = sum(r == "topples" for r in regimes)' % planted]
    for by_hand in ("tilted = sum(r in TILTED for r in regimes)", "k = sum(r == reg.TOPPLES for r in judged)",
                    "values.count(AT_REST)", "np.isin(regimes, reg.TILTED).sum()"):
        assert HAND_COUNT.search(by_hand), by_hand
    for through_count in ("k, n = count(regimes, included, TILTED)",
                          "sum(fraction(summary, i, g, TOPPLES)[j] for g in strong)"):
        assert not HAND_COUNT.search(through_count), through_count


def test_the_regimes_named_constants_are_what_the_summary_stores():
    from sinktilt.analysis import regime as reg
    assert (reg.AT_REST, reg.TOPPLES, reg.TILTS, reg.SINKS_UPRIGHT) == ("at rest", "topples", "tilts", "sinks upright")
    assert reg.REGIMES == ("at rest", "topples", "tilts", "sinks upright") and reg.TILTED == ("topples", "tilts")
    k, n = reg.count(["tilts", "", "topples", "at rest"], None, reg.TILTED)
    assert (k, n) == (2, 3)
    k, n = reg.count(["tilts", "", "topples", "at rest"], [1, 1, 0, 1], reg.TILTED)
    assert (k, n) == (1, 2)
