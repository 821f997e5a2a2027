"""The archived validation studies still say what docs/validation.md says, and regenerate.

Reads only the stored files under validation/ (fast); the regeneration test
runs the figures and report stages on a copy.
"""

import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VALIDATION = os.path.join(REPO, "validation")


def _open(name, what="summary"):
    with xr.open_dataset(os.path.join(VALIDATION, name, what + ".nc")) as ds:
        return ds.load()


def _slip_ratio(name):
    return _open(name)["surface_slip_ratio"].mean("seed").squeeze("intruder", drop=True)


def test_bed_sliding_threshold_rises_with_stiffness():
    soft = _open("bare-bed")
    stiff = _open("bare-bed-stiffness")
    assert float(soft["gamma_slide"].squeeze()) == pytest.approx(0.15)
    assert float(stiff["gamma_slide"].sel(contact_time=0.0005).squeeze()) == pytest.approx(0.2)
    assert float(stiff["gamma_slide"].sel(contact_time=0.00025).squeeze()) == pytest.approx(0.3)


def test_elastic_wobble_falls_with_stiffness():
    at_005 = [float(_slip_ratio("bare-bed").sel(gamma=0.05)),
              float(_slip_ratio("bare-bed-stiffness").sel(gamma=0.05, contact_time=0.0005)),
              float(_slip_ratio("bare-bed-stiffness").sel(gamma=0.05, contact_time=0.00025))]
    assert at_005[0] > 0.2 and at_005[2] < 0.05
    assert at_005[0] > at_005[1] > at_005[2]


@pytest.fixture(scope="module")
def lite():
    return _open("paper2d-lite").squeeze("seed")


def test_onsets_and_ring_tilt_thresholds(lite):
    assert float(lite["gamma_onset"].sel(intruder="noring")) == pytest.approx(0.2)
    assert float(lite["gamma_tilt_onset"].sel(intruder="ring")) == pytest.approx(0.2)
    assert float(lite["gamma_tilt_plateau"].sel(intruder="ring")) == pytest.approx(0.75)
    # the No-ring reaches no plateau in range
    assert np.isnan(float(lite["gamma_plateau"].sel(intruder="noring")))


def test_depth_shape_and_ring_tipping(lite):
    depth = lite["final_depth"]
    noring = depth.sel(intruder="noring").values
    assert noring[0] < 3e-3  # a couple of mm at Gamma = 0.1
    assert 0.4 < noring[-1] / 0.04 < 0.6  # half the intruder height at Gamma = 1.3
    high = lite["final_tilt"].sel(intruder="ring", gamma=[0.75, 1.0, 1.3]).values
    assert np.all(high > 90.0)
    # documented disagreement with the experiment: the Ring sinks at least as much
    g = lite["gamma"].values
    above = g >= 0.2
    assert np.all(depth.sel(intruder="ring").values[above] >= depth.sel(intruder="noring").values[above])


def test_times(lite):
    sink = lite["sink_time"].sel(intruder="noring").values
    assert np.all(np.diff(sink[:4]) > 0)  # rising from Gamma 0.1 to 0.4
    ring = lite.sel(intruder="ring")
    ratio = (ring["sink_time"] / ring["tilt_time"]).values
    assert 0.7 < np.nanmedian(ratio[lite["gamma"].values >= 0.2]) < 1.3


@pytest.mark.parametrize("name", ["paper2d-lite", "bare-bed"])
def test_figures_and_report_regenerate_from_the_archive(tmp_path, name):
    copy = tmp_path / name
    shutil.copytree(os.path.join(VALIDATION, name), copy, ignore=shutil.ignore_patterns("figures", "report.*"))
    for stage in ("figures", "report"):
        proc = subprocess.run([sys.executable, os.path.join(REPO, "run.py"), stage, "--out", str(copy)],
                              capture_output=True, text=True, cwd=REPO, timeout=600)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    for fig in os.listdir(os.path.join(VALIDATION, name, "figures")):
        assert (copy / "figures" / fig).stat().st_size > 0
    assert (copy / "report.md").stat().st_size > 1000


DEFAULTS = dict(slab_gap=1.05, restitution=0.5, contact_time=0.001, timestep_fraction=0.08)


def test_runs_are_deterministic_across_studies(lite):
    sens = _open("sensitivity").squeeze("gamma")
    for intruder in ("noring", "ring"):
        again = sens["final_depth"].sel(intruder=intruder, seed=1, **DEFAULTS)
        # the raw series are bit-identical (same run id); the studies' common time
        # grids differ (the dt/2 run records at other times), hence 1e-3
        assert float(again) == pytest.approx(float(lite["final_depth"].sel(intruder=intruder, gamma=0.5)),
                                             rel=1e-3)


def test_halving_the_time_step_lowers_the_depth_below_every_seed():
    sens = _open("sensitivity").squeeze("gamma")
    for intruder in ("noring", "ring"):
        seeds = sens["final_depth"].sel(intruder=intruder, **DEFAULTS).values
        half = float(sens["final_depth"].sel(intruder=intruder, seed=1, **dict(DEFAULTS, timestep_fraction=0.04)))
        assert np.isfinite(seeds).all() and half < seeds.min()


def test_small_3d_cylinders_topple_at_strong_shaking():
    s = _open("3d-small")
    tilt = s["final_tilt_mean"].sel(gamma=[0.8, 1.2])
    assert float(tilt.min()) > 70.0
    assert float(s["final_tilt_mean"].sel(intruder="ring", gamma=0.2)) < 5.0
