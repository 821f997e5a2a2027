"""The README's code for reading the results runs as written.

On the default study (the archived one), and, for the block that reads a
sweep with a ``variant`` dimension, on a study collected from fake run
files of ``validation/sensitivity.toml`` (the archive of that sweep predates
the dimension).
"""

import os
import re

import matplotlib

matplotlib.use("Agg")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def python_blocks(section):
    """The ```python blocks of the README section whose heading is ``section``."""
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        text = f.read()
    body = text.split("### " + section, 1)[1].split("\n#", 1)[0]
    return re.findall(r"```python\n(.*?)```", body, flags=re.S)


def sensitivity_study(root):
    """``root/study.nc`` collected from fake run files of every run of validation/sensitivity.toml."""
    from orchestrator.collect import collect
    from orchestrator.store import Store
    from orchestrator.sweep_spec import load_sweep_file
    from tests.conftest import write_fake_run

    sweep = load_sweep_file(os.path.join(REPO, "validation", "sensitivity.toml"))
    store = Store(str(root))
    store.ensure_dirs()
    for record in sweep.records:
        write_fake_run(store.runs_dir, dict(record.params), snapshots=False)
    return collect(store, sweep, say=lambda s: None)


def test_reading_the_results_runs_as_written(monkeypatch, tmp_path):
    blocks = python_blocks("Reading the results")
    assert len(blocks) == 3 and "results/sensitivity/" in blocks[1] and "validation/sensitivity/" in blocks[2]
    sensitivity = os.path.dirname(sensitivity_study(tmp_path / "sensitivity"))
    # `make run` writes results/quick; the archived default study is the same sweep
    monkeypatch.chdir(REPO)
    spaces = []
    for code in blocks:
        code = code.replace("results/quick/", "validation/quick/").replace("results/sensitivity/",
                                                                           sensitivity + "/")
        namespace = {}
        exec(compile(code, "README.md", "exec"), namespace)
        assert "ds" in namespace
        namespace["ds"].close()
        spaces.append(namespace)
    # the sweep collected now, and the archive in the old layout stacked into the same view
    for namespace in spaces[1:]:
        assert list(namespace["halved"]["timestep_fraction"].values) == [0.04]
        assert namespace["halved"].sizes["variant"] == 1
    assert spaces[2]["ds"].sizes["variant"] == 6 and int((spaces[2]["ds"].status == "ok").sum()) == 16


def test_from_python_runs_as_written(monkeypatch, tmp_path):
    blocks = python_blocks("From Python")
    assert blocks
    monkeypatch.chdir(REPO)
    for code in blocks:
        code = code.replace("results/quick", "validation/quick").replace('"final_values.png"',
                                                                          repr(str(tmp_path / "f.png")))
        namespace = {}
        exec(compile(code, "README.md", "exec"), namespace)
        assert namespace["fig"].axes and (tmp_path / "f.png").stat().st_size > 0
        namespace["study"].close()
        namespace["summary"].close()
