"""bench/campaign_throughput.py: a run is set against the estimate for the machine it ran on (its journal's)."""

import glob
import json
import math
import os
import shutil
import sys

import h5py
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "bench"))

import campaign_throughput  # noqa: E402
from orchestrator import cost  # noqa: E402


def _journal(folder, events):
    with open(os.path.join(folder, "journal.jsonl"), "w", encoding="utf-8") as f:
        for e in events:
            f.write(json.dumps(e) + "\n")


def test_the_ratio_is_against_the_estimate_on_the_runs_own_machine(tmp_path, monkeypatch):
    from orchestrator.machine import FACTOR_ENV
    monkeypatch.setenv(FACTOR_ENV, "1")          # this machine: the model's own (no probe)
    runs = tmp_path / "runs"
    runs.mkdir()
    source = sorted(glob.glob(os.path.join(REPO, "validation", "quick", "runs", "*.h5")))[0]
    run_id = os.path.basename(source)[:-len(".h5")]
    shutil.copy(source, runs)
    _journal(tmp_path, [{"event": "sweep_start", "machine_factor": 3.0}, {"event": "start", "run_id": run_id}])
    row = campaign_throughput.study_rows(str(tmp_path))[0]
    with h5py.File(source, "r") as h5:
        a = h5.attrs
        params = json.loads(a["parameters"])
        wall, shake_wall = float(a["wall_time"]), float(a["shake_wall_time"])
        work = float(a["shake_steps"]) * int(a["n_grains"] + a["n_intruder_members"])
        reused = bool(a["bed_reused"])
    # the run reused its bed, so its wall time is set against the estimate without the deposition
    assert reused
    # on a machine 3x the model's, the work takes a third of the model's time and the start-up the same
    work_seconds = cost.run_cost(params) - cost.STARTUP
    assert row[2] == pytest.approx(wall / (work_seconds / 3.0 + cost.STARTUP))
    assert row[3] == pytest.approx(work / shake_wall / 3.0)
    # without the journal's factor the run has no ratio, rather than this machine's
    os.remove(tmp_path / "journal.jsonl")
    unknown = campaign_throughput.study_rows(str(tmp_path))[0]
    assert math.isnan(unknown[2]) and math.isnan(unknown[3])
