"""sinktilt.analysis.pipeline end to end: a synthetic store with known answers, and the real smoke store."""

import hashlib
import json
import os

import numpy as np
import pytest
import xarray as xr

from sinktilt.analysis.pipeline import analyze_store
from results_schema import layout, summary_layout
from sinktilt.analysis import thresholds as thr
from tests.synthetic import (synthetic_final_depth, synthetic_final_immersion, synthetic_final_tilt,
                                      write_synthetic_store)

FAILED = ("ring", 0.6, 2)
MISSING = ("noring", 1.2, 1)
TOPPLED = ("noring", 1.05, 1)  # rolls onto its next face: raw tilt 90, folded 0
STEP = 0.15  # the synthetic Gamma grid's step above 0.3


def _md5(path):
    with open(path, "rb") as f:
        return hashlib.md5(f.read()).hexdigest()


def _schema_problems(ds):
    """Problems against summary_layout: results_schema.validate when present, and a direct check."""
    problems = []
    from results_schema.validate import validate
    problems += validate(ds, kind="summary")
    run_dims = list(layout.STUDY_RUN_DIMS)
    for name, var in summary_layout.SUMMARY_VARS.items():
        if name not in ds:
            problems.append("missing %s" % name)
            continue
        dims = []
        for d in var.dims:
            dims += run_dims if d == layout.RUN else [d]
        if tuple(ds[name].dims) != tuple(dims):
            problems.append("%s dims %s != %s" % (name, ds[name].dims, dims))
        # text declares units '' and carries none (layout.Var.attrs)
        if ds[name].attrs.get("units", "") != var.units or not ds[name].attrs.get("long_name"):
            problems.append("%s units/long_name" % name)
    for name in summary_layout.SUMMARY_COORDS:
        if name not in ds.coords:
            problems.append("missing coordinate %s" % name)
    for name in summary_layout.SUMMARY_ATTRS:
        if name not in ds.attrs:
            problems.append("missing attribute %s" % name)
    return problems


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("synthetic_store"))
    write_synthetic_store(out, failed=[FAILED], missing=[MISSING], toppled=[TOPPLED])
    path = analyze_store(out)
    with xr.open_dataset(path) as ds:
        summary = ds.load()
    return out, path, summary


def test_summary_validates(synthetic):
    _, path, s = synthetic
    assert path.endswith("summary.nc")
    assert _schema_problems(s) == []
    assert s.attrs["schema_version"] == layout.SCHEMA_VERSION
    assert "criterion" in s["gamma_plateau"].attrs and "criterion" in s["sink_time"].attrs


def test_failed_and_missing_runs_left_out_and_named(synthetic):
    _, _, s = synthetic
    excluded = json.loads(s.attrs["excluded_runs"])
    assert sorted((e["intruder"], e["gamma"], e["seed"], e["status"]) for e in excluded) == \
        sorted([FAILED + ("failed",), MISSING + ("missing",)])
    for intr, g, seed in (FAILED, MISSING):
        run = s.sel(intruder=intr, gamma=g, seed=seed)
        assert int(run["included"]) == 0
        assert str(run["exclusion_reason"].values) != ""
        assert np.isnan(float(run["final_depth"]))
        assert int(s["n_seeds"].sel(intruder=intr, gamma=g)) == 1
    assert int(s["included"].sum()) == s["included"].size - 2


def test_known_final_values_and_times(synthetic):
    out, _, s = synthetic
    with xr.open_dataset(os.path.join(out, "study.nc")) as study:
        truth = json.loads(study.attrs["synthetic_truth"])
    inc = s["included"] == 1
    for g in s.gamma.values:
        expected = synthetic_final_depth(g, truth["onset"], truth["plateau"], truth["height"])
        fd = s["final_depth"].sel(gamma=g).where(inc.sel(gamma=g))
        np.testing.assert_allclose(fd.values[np.isfinite(fd.values)], expected, atol=3e-4)
    # band sink time of h = dh (1 - exp(-k t)): ln(S / 0.05) / k, S the cycle-mean factor
    k, period = truth["sink_rate"], 1.0 / truth["freq"]
    S = np.sinh(k * period / 2) / (k * period / 2)
    sinking = s["final_depth"] > 0.01
    st = s["sink_time"].where(sinking).values
    np.testing.assert_allclose(st[np.isfinite(st)], np.log(S / 0.05) / k, atol=0.05)
    # band tilt time of theta_f (1 - exp(-t / tau)), band max(5 %, 1 degree)
    tau = truth["tilt_tau"]
    s_t = np.sinh(period / (2 * tau)) / (period / (2 * tau))
    for g in s.gamma.values:
        theta_f = synthetic_final_tilt("ring", g, truth["onset"], truth["plateau"], truth["ring_tilt"])
        if theta_f < 5:
            continue
        band = max(0.05 * theta_f, 1.0)
        tt = s["tilt_time"].sel(intruder="ring", gamma=g).where(inc.sel(intruder="ring", gamma=g)).values
        np.testing.assert_allclose(tt[np.isfinite(tt)], tau * np.log(s_t * theta_f / band), atol=0.05)
    # Eq. 10 fits recover the rate; p = 0 preferred
    a = s["fit_p0_a"].where(sinking).values
    np.testing.assert_allclose(a[np.isfinite(a)], k, rtol=0.02)
    bp = s["best_p"].where(sinking).values
    assert np.all(bp[np.isfinite(bp)] <= 0.1)
    # every included synthetic run has settled well before its end (8 s)
    assert np.all(s["depth_settled"].values[inc.values] == 1)
    assert np.all(s["tilt_settled"].sel(intruder="ring").values[inc.sel(intruder="ring").values] == 1)
    # below the onset nothing is fitted
    assert np.all(np.isnan(s["fit_p0_a"].sel(gamma=0.1).values))


def test_known_thresholds(synthetic):
    out, _, s = synthetic
    with xr.open_dataset(os.path.join(out, "study.nc")) as study:
        truth = json.loads(study.attrs["synthetic_truth"])
    for intr in ("noring", "ring"):
        i = s.sel(intruder=intr)
        assert abs(float(i["gamma_onset"]) - truth["onset"]) <= STEP + 1e-9
        assert abs(float(i["gamma_plateau"]) - truth["plateau"]) <= STEP + 1e-9
        assert abs(float(i["gamma_onset_fit"]) - truth["onset"]) <= 0.02
        # Eq. 1 is fitted to the sinking after the start-up (one cycle here): exp(-k / f) of the depth
        after = np.exp(-truth["sink_rate"] / truth["freq"])
        assert float(i["alpha"]) == pytest.approx(after * truth["height"] / (truth["plateau"] - truth["onset"]),
                                                  rel=0.05)
        assert abs(float(i["gamma_immersion_onset"]) - truth["onset"]) <= STEP + 1e-9
        assert str(i["gamma_onset_reason"].values) == "" and str(i["gamma_plateau_reason"].values) == ""
    ring = s.sel(intruder="ring")
    assert abs(float(ring["gamma_tilt_onset"]) - truth["onset"]) <= STEP + 1e-9
    assert abs(float(ring["gamma_tilt_plateau"]) - truth["plateau"]) <= STEP + 1e-9
    assert float(ring["plateau_tilt"]) == pytest.approx(truth["ring_tilt"], abs=1.0)
    noring = s.sel(intruder="noring")
    assert np.isnan(float(noring["gamma_tilt_onset"]))
    assert "floor" in str(noring["gamma_tilt_onset_reason"].values)


def test_rerun_gives_the_same_files(synthetic):
    out, path, s = synthetic
    csv = os.path.join(out, "summary.csv")
    before = _md5(path), _md5(csv)
    analyze_store(out)
    assert (_md5(path), _md5(csv)) == before
    with open(csv) as f:
        lines = f.read().splitlines()
    assert lines[0].startswith("intruder,gamma,seed,")
    assert len(lines) == 1 + s["included"].size
    assert not [n for n in os.listdir(out) if ".tmp" in n]


def test_short_single_run_store(tmp_path):
    # the shape of a smoke sweep: one intruder, one Gamma, one seed, 2.5 cycles
    write_synthetic_store(str(tmp_path), intruders=("noring",), gammas=(0.6,), seeds=(1,), duration=0.5)
    with xr.open_dataset(analyze_store(str(tmp_path))) as s:
        assert _schema_problems(s) == []
        assert int(s["included"].sum()) == 1
        assert np.isfinite(float(s["final_depth"].squeeze()))
        assert np.isnan(float(s["gamma_plateau"].squeeze()))
        assert str(s["gamma_plateau_reason"].squeeze().values) != ""
        # 2 whole cycles: no rate of the rotation over the last 2 s, and why
        assert np.isnan(float(s["final_rotation_rate"].squeeze()))
        assert str(s["final_rotation_rate_reason"].squeeze().values) == \
            "the record's whole cycles span 0.4 s, less than the 2 s window"


def test_missing_study_is_reported(tmp_path):
    with pytest.raises(FileNotFoundError, match="study.nc"):
        analyze_store(str(tmp_path))


def test_smoke_store_end_to_end(smoke_store, tmp_path):
    """The real YADE smoke sweep (fixture from tests/conftest.py) into a valid summary."""
    store = smoke_store
    # analyse a copy: the fixture's store may be shared with other tests
    import shutil
    shutil.copy(os.path.join(str(store), "study.nc"), str(tmp_path / "study.nc"))
    path = analyze_store(str(tmp_path))
    with xr.open_dataset(path) as s:
        assert _schema_problems(s) == []
        with xr.open_dataset(str(tmp_path / "study.nc")) as study:
            ok = (study["status"] == "ok") & study["depth"].notnull().any("time")
            assert int(s["included"].sum()) == int(ok.sum())
        inc = s["included"] == 1
        assert bool(np.isfinite(s["final_depth"].where(inc)).sum() == inc.sum())
        # the smoke runs last 0.4 s: every analysed run says why it has no final rotation rate
        reasons = s["final_rotation_rate_reason"].values[inc.values]
        assert np.isnan(s["final_rotation_rate"].values[inc.values]).all()
        assert all("less than the 2 s window" in str(r) for r in reasons), reasons
    assert os.path.exists(str(tmp_path / "summary.csv"))


def _rolling_store(path, geometry):
    """Two seeds of one run each whose axis turns at 60 deg/s in the x-z plane, past 180 deg (240 at 4 s)."""
    from tests.synthetic import make_synthetic_study
    study = make_synthetic_study(intruders=("noring",), gammas=(0.6,), seeds=(1, 2), duration=4.0)
    t = study["time"].values
    phi = 60.0 * t + 4.0 * np.sin(2 * np.pi * 5.0 * t)
    x, z = np.sin(np.radians(phi)), np.cos(np.radians(phi))
    tilt = np.broadcast_to(np.degrees(np.arccos(np.clip(z, -1, 1))), study["tilt"].shape)
    azimuth = np.broadcast_to(np.where(x >= 0, 0.0, 180.0), study["tilt"].shape)
    study["tilt"] = (study["tilt"].dims, tilt.copy(), study["tilt"].attrs)
    study["tilt_azimuth"] = (study["tilt"].dims, azimuth.copy(), study["tilt_azimuth"].attrs)
    if geometry:
        study = study.assign_coords(geometry=((), geometry, {"long_name": "bed geometry"}))
    os.makedirs(path, exist_ok=True)
    study.to_netcdf(os.path.join(path, "study.nc"))
    with xr.open_dataset(analyze_store(path)) as s:
        return s.load()


def test_final_rotation_rate_is_unwrapped_in_the_plane(tmp_path):
    """A body rolling past 180 deg at 60 deg/s: 60 deg/s in the plane; elsewhere the angle from the start's axis
    turns back after 180 (it is symmetric about 3 s over the last 2 s: no trend)."""
    plane = _rolling_store(str(tmp_path / "plane"), "plane")
    assert _schema_problems(plane) == []
    np.testing.assert_allclose(plane["final_rotation_rate"].values, 60.0, atol=1e-6)
    assert (plane["final_rotation_rate_reason"].values == "").all()
    var = plane["final_rotation_rate"]
    assert var.attrs["units"] == "degree/s" and "last 2 s" in var.attrs["criterion"]
    for geometry in ("3d", None):  # a 3D bed, and a study that does not say
        other = _rolling_store(str(tmp_path / str(geometry)), geometry)
        np.testing.assert_allclose(other["final_rotation_rate"].values, 0.0, atol=1e-6)


def test_final_rotation_rate_of_the_synthetic_runs(synthetic):
    """The synthetic tilts have settled by 8 s: rates near 0; the runs left out have none and no reason."""
    _, _, s = synthetic
    inc = (s["included"] == 1).values
    rate = s["final_rotation_rate"].values
    assert np.isfinite(rate[inc]).all() and np.nanmax(np.abs(rate[inc])) < 0.2
    assert np.isnan(rate[~inc]).all() and (s["final_rotation_rate_reason"].values == "").all()


def test_known_immersion_folded_tilt_and_fit_offsets(synthetic):
    out, _, s = synthetic
    with xr.open_dataset(os.path.join(out, "study.nc")) as study:
        truth = json.loads(study.attrs["synthetic_truth"])
    inc = s["included"] == 1
    k, t_up = truth["sink_rate"], 1.0 / truth["freq"]
    assert np.allclose(s["startup_end"].where(inc).values[inc.values], t_up)
    for g in s.gamma.values:
        expected = synthetic_final_immersion(g, truth["onset"], truth["plateau"], truth["height"],
                                             truth["surface_drop"])
        fi = s["final_immersion"].sel(gamma=g).where(inc.sel(gamma=g)).values
        np.testing.assert_allclose(fi[np.isfinite(fi)], expected, atol=3e-4)
        mean = float(s["final_immersion_mean"].sel(intruder="noring", gamma=g))
        assert mean == pytest.approx(expected, abs=3e-4)
    # the Ring has no symmetry: folded = raw; the toppled No-ring is back on a face
    ring = s.sel(intruder="ring")
    np.testing.assert_array_equal(ring["final_tilt_folded"].values, ring["final_tilt"].values)
    top = s.sel(intruder=TOPPLED[0], gamma=TOPPLED[1], seed=TOPPLED[2])
    assert float(top["final_tilt"]) > 85.0 and float(top["final_tilt_folded"]) < 5.0
    assert float(top["max_tilt_raw"]) > 85.0 and str(top["regime"].values) == "topples"
    # h = h0 + Eq. 10 from the end of the start-up: a = k, h0 the depth there, b the rate there
    sinking = s["sink_after_startup"] > 0.01
    for g in s.gamma.values[s.gamma.values >= 0.6]:
        dh = synthetic_final_depth(g, truth["onset"], truth["plateau"], truth["height"])
        sel = s.sel(gamma=g).where(sinking.sel(gamma=g))
        h0 = sel["fit_p0_h0"].values[np.isfinite(sel["fit_p0_h0"].values)]
        b = sel["fit_p0_b"].values[np.isfinite(sel["fit_p0_b"].values)]
        np.testing.assert_allclose(h0, dh * -np.expm1(-k * t_up), atol=5e-4)
        np.testing.assert_allclose(b, k * dh * np.exp(-k * t_up), rtol=0.05)


def test_regimes_and_seed_fractions(synthetic):
    _, _, s = synthetic
    reg = s["regime"]
    inc = s["included"] == 1
    low = reg.sel(gamma=[0.1, 0.2, 0.3])
    assert set(low.values.ravel()) == {"at rest"}
    noring = reg.sel(intruder="noring", gamma=[0.45, 0.6, 0.75, 0.9]).values.ravel()
    assert set(noring) == {"sinks upright"}
    assert reg.sel(intruder="ring", gamma=0.45).values.tolist() == ["sinks upright"] * 2  # 8 degree < 10
    ring_high = reg.sel(intruder="ring", gamma=s.gamma[s.gamma >= 0.6]).where(
        inc.sel(intruder="ring", gamma=s.gamma[s.gamma >= 0.6]), "").values.ravel()
    assert set(ring_high) - {""} == {"tilts"}
    assert str(reg.sel(intruder=FAILED[0], gamma=FAILED[1], seed=FAILED[2]).values) == ""
    assert "'topples' if max_rotation > 45" in reg.attrs["criterion"]
    frac = s["fraction_tilted"]
    assert float(frac.sel(intruder="ring", gamma=0.9)) == 1.0
    assert float(s["fraction_tilted_lo"].sel(intruder="ring", gamma=0.9)) == pytest.approx(
        thr.wilson_interval(2, 2)[1])
    assert float(frac.sel(intruder="ring", gamma=0.6)) == 1.0  # the one included seed
    assert float(s["fraction_tilted_lo"].sel(intruder="ring", gamma=0.6)) == pytest.approx(
        thr.wilson_interval(1, 1)[1])
    assert float(frac.sel(intruder="noring", gamma=0.9)) == 0.0
    assert float(s["fraction_tilted_hi"].sel(intruder="noring", gamma=0.9)) == pytest.approx(
        thr.wilson_interval(0, 2)[2])
    at = dict(intruder=TOPPLED[0], gamma=TOPPLED[1])
    assert float(frac.sel(**at)) == 0.5 and float(s["fraction_toppled"].sel(**at)) == 0.5
    assert float(s["fraction_toppled"].sel(intruder="ring", gamma=0.9)) == 0.0
