"""The wheel is a whole install: the ``sinktilt`` console script and the Python API work from it alone.

The wheel is built from a copy of the sources (the work tree stays clean),
installed without dependencies into a prefix of its own (the venv's
packages supply numpy, xarray, ...), and run from a folder outside the
repository, so that nothing can come from the checkout: the console
script lists the presets packaged with it and runs a real tiny YADE sweep
with the YADE scripts packaged with it.  The wheel has four import roots
(sinktilt, orchestrator, results_schema, yade_scripts), so that the API runs
from a folder holding the user's own ``analysis.py`` and ``figures.py``
(issue 28).
"""

import glob
import json
import os
import shutil
import subprocess
import sys
import sysconfig

import pytest

from .conftest import REPO

#: what the wheel is built from
SOURCES = ("pyproject.toml", "README.md", "LICENSE", "sinktilt", "orchestrator", "results_schema", "yade_scripts")

TINY = """title = "one tiny run from the wheel"
[base]
geometry = "plane"
n_grains = 200
grain_spread = 0.2
box_x = 0.08
intruder = "noring"
intruder_diameter = 0.016
intruder_height = 0.016
contact_time = 0.001
ramp_cycles = 1.0
duration = 0.25
gamma = 0.5
"""


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(prefix, environment) of the wheel installed into a fresh prefix."""
    work = tmp_path_factory.mktemp("wheel")
    source = work / "source"
    source.mkdir()
    for name in SOURCES:
        path = os.path.join(REPO, name)
        if os.path.isdir(path):
            shutil.copytree(path, source / name, ignore=shutil.ignore_patterns("__pycache__", "*.log"))
        else:
            shutil.copy(path, source / name)
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation",
                            str(source), "-w", str(work / "dist")], capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stdout + built.stderr
    wheels = glob.glob(str(work / "dist" / "sinktilt-*.whl"))
    assert len(wheels) == 1, wheels
    prefix = work / "prefix"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-index", "--prefix",
                           str(prefix), wheels[0]], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    site = sysconfig.get_path("purelib", vars={"base": str(prefix), "platbase": str(prefix)})
    # the wheel's packages first, then the venv's (numpy, xarray, ...); never the checkout
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([site, sysconfig.get_path("purelib")]))
    return prefix, site, env, work


def _run(installed, *argv, timeout=300):
    prefix, site, env, work = installed
    outside = work / "elsewhere"
    outside.mkdir(exist_ok=True)
    return subprocess.run([str(prefix / "bin" / "sinktilt")] + [str(a) for a in argv], cwd=str(outside), env=env,
                          capture_output=True, text=True, timeout=timeout)


def test_the_wheel_holds_the_packages_presets_and_yade_scripts(installed):
    prefix, site, env, work = installed
    for path in ("orchestrator/executors/local.py", "sinktilt/presets/quick.toml", "yade_scripts/shake.py",
                 "sinktilt/__init__.py", "results_schema/parameters.py"):
        assert os.path.exists(os.path.join(site, path)), path
    version = _run(installed, "--version")
    assert version.returncode == 0 and version.stdout.startswith("sinktilt (sinktilt) "), version
    listed = _run(installed, "presets")
    assert listed.returncode == 0, listed.stderr
    assert os.path.join(site, "sinktilt", "presets") in listed.stdout and "quick" in listed.stdout
    # the metadata says what the code is and under which licence (issue 28)
    info = glob.glob(os.path.join(site, "sinktilt-*.dist-info", "METADATA"))
    assert len(info) == 1
    text = open(info[0], encoding="utf-8").read()
    assert "License: MIT" in text and "Author: the sinktilt developers" in text
    assert "Project-URL: Paper, https://arxiv.org/abs/1605.08024" in text
    dask = [line for line in text.splitlines() if line.startswith("Requires-Dist: dask")]
    assert dask and all("extra ==" in line for line in dask), dask  # Dask only in the extras (cluster, test)


def test_the_installed_console_script_runs_a_real_sweep_and_the_api_reads_it(installed):
    prefix, site, env, work = installed
    sweep = work / "tiny.toml"
    sweep.write_text(TINY)
    out = work / "study"
    ran = _run(installed, "sweep", "--sweep", sweep, "--out", out, "--jobs", "1")
    assert ran.returncode == 0, ran.stdout + ran.stderr
    files = glob.glob(str(out / "runs" / "*.h5"))
    assert len(files) == 1
    # the run came from the installed YADE scripts, not from the checkout
    log = open(glob.glob(str(out / "logs" / "*.log"))[0]).read()
    assert os.path.join(site, "yade_scripts", "shake.py") in log and REPO + "/yade_scripts" not in log
    code = ("import sinktilt, sys; study = sinktilt.collect(sys.argv[1]); "
            "assert sinktilt.__file__.startswith(sys.argv[2]), sinktilt.__file__; "
            "print(int(study.sizes['seed']), sorted(study.data_vars)[:1])")
    api = subprocess.run([sys.executable, "-c", code, str(out), site], cwd=str(work), env=env, capture_output=True,
                         text=True, timeout=300)
    assert api.returncode == 0, api.stdout + api.stderr
    assert os.path.exists(out / "study.nc")


#: a user's own modules, named as the generic packages the wheel once put at the top of site-packages
USERS_OWN = ("analysis", "figures", "presets", "plots")

#: run from the user's folder (its modules first on sys.path, as in any script or notebook there)
API_BESIDE_USERS_OWN = """
import json, os, sys
import analysis, figures, presets, plots
mine = [m.WHOSE for m in (analysis, figures, presets, plots)]
import sinktilt
summary = sinktilt.analyze(sys.argv[1])
fig = sinktilt.figure("fig07_final_values", sys.argv[1])
import sinktilt.analysis.pipeline, sinktilt.plots
print(json.dumps(dict(
    mine=mine, still_mine=[sys.modules[n].__file__ == os.path.abspath(n + ".py") for n in ("analysis", "figures")],
    code=[m.__file__ for m in (sinktilt, sinktilt.analysis.pipeline, sinktilt.plots)],
    api=[callable(sinktilt.figures), callable(sinktilt.presets), sorted(sinktilt.presets())],
    summary=dict(summary.sizes), figure=type(fig).__name__, axes=len(fig.axes))))
"""


def test_the_wheel_has_one_import_root_and_the_api_runs_beside_a_users_analysis_py(installed, tmp_path):
    """Issue 28: a folder holding the user's own analysis.py and figures.py shadows nothing of the wheel's."""
    prefix, site, env, work = installed
    # site-packages gains the four import roots and nothing generic
    tops = sorted(n for n in os.listdir(site) if not n.endswith(".dist-info"))
    assert tops == ["orchestrator", "results_schema", "sinktilt", "yade_scripts"], tops
    record = glob.glob(os.path.join(site, "sinktilt-*.dist-info", "RECORD"))[0]
    roots = set(line.split("/")[0] for line in open(record, encoding="utf-8") if not line.startswith(".."))
    assert sorted(r for r in roots if not r.endswith(".dist-info")) == tops
    assert os.path.exists(os.path.join(site, "sinktilt", "presets", "quick.toml"))
    assert not os.path.exists(os.path.join(site, "sinktilt", "presets", "__init__.py"))
    # a small archived study, analysed and drawn from a folder of the user's own modules
    store = tmp_path / "study"
    store.mkdir()
    shutil.copy(os.path.join(REPO, "validation", "paper2d-ramp", "study.nc"), store / "study.nc")
    users = tmp_path / "users-folder"
    users.mkdir()
    for name in USERS_OWN:
        (users / (name + ".py")).write_text("WHOSE = 'mine'\n")
    ran = subprocess.run([sys.executable, "-c", API_BESIDE_USERS_OWN, str(store)], cwd=str(users), env=env,
                         capture_output=True, text=True, timeout=300)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    got = json.loads(ran.stdout.strip().splitlines()[-1])
    assert got["mine"] == ["mine"] * 4 and got["still_mine"] == [True, True]
    assert all(path.startswith(site) for path in got["code"]), got["code"]
    assert got["api"] == [True, True, ["paper2d", "paper3d", "quick", "regime", "smoke"]]
    assert got["summary"]["gamma"] == 2 and got["figure"] == "Figure" and got["axes"] > 0
    assert os.path.exists(store / "summary.nc")
