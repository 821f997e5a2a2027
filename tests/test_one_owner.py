"""One spelling of each concept (issue 28): a grep of the library finds the run states only in their owner."""

import os
import re

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIBRARY = ("analysis", "figures", "orchestrator", "results_schema", "sinktilt", "yade_scripts")
#: a run state written as a literal in code (docstrings quote them in single quotes)
STATE_LITERAL = re.compile(r"\"(ok|failed|missing|timeout|interrupted|absent)\"")
#: the one owner, and the one line that names another thing: coreutils' timeout program
ALLOWED = {os.path.join("results_schema", "states.py"): None,
           os.path.join("orchestrator", "executors", "yadebatch.py"): 'find_program("timeout")'}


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
