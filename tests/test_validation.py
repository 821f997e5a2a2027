"""The archived validation studies still say what docs/validation.md says, and regenerate.

Reads only the stored files under validation/ (fast); the regeneration test
runs the figures and report stages on a copy.
"""

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from results_schema import parameters as P

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VALIDATION = os.path.join(REPO, "validation")


def assert_quoted(claims, text, pairs):
    """Each ``(source, quoted)`` pair: ``source`` is a line (or part of one) of the claims output, and every
    string of ``quoted`` stands in ``text`` (the README's or the docs' paragraph that quotes it)."""
    for source, quoted in pairs:
        assert source in claims, source
        for q in quoted:
            assert q in text, q


def _open(name, what="summary"):
    from results_schema.reading import load_dataset
    return load_dataset(os.path.join(VALIDATION, name, what + ".nc"))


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


@pytest.fixture(scope="module")
def seeds():
    return _open("paper2d-seeds")


def test_onsets_and_ring_tilt_thresholds(seeds):
    # docs/validation.md section 2: onsets low (soft bed), Ring tilt saturating at 0.75
    assert float(seeds["gamma_onset"].sel(intruder="noring")) == pytest.approx(0.2)
    assert float(seeds["gamma_onset"].sel(intruder="ring")) == pytest.approx(0.15)
    assert float(seeds["gamma_tilt_onset"].sel(intruder="ring")) == pytest.approx(0.15)
    assert float(seeds["gamma_tilt_plateau"].sel(intruder="ring")) == pytest.approx(0.75)
    assert (seeds["n_seeds"] == 3).all()


def test_depth_shape_and_ring_tipping(seeds):
    mean = seeds["final_depth_mean"]
    noring = mean.sel(intruder="noring").values
    assert noring[0] < 3e-3  # a couple of mm at Gamma = 0.1
    assert 0.4 < noring[-1] / 0.04 < 0.6  # half the intruder height at Gamma = 1.3
    assert np.all(np.diff(noring) > -1e-3)  # rising with Gamma, within a millimetre
    ring_tilt = seeds["final_tilt_mean"].sel(intruder="ring")
    assert 80.0 < float(ring_tilt.sel(gamma=0.75)) < 105.0  # the paper's DEM: 80-90
    assert np.all(ring_tilt.sel(gamma=[1.0, 1.3]).values > 100.0)  # and beyond: it goes over
    # documented disagreement with the experiment: the Ring sinks deeper, in every seed from 0.75
    depth = seeds["final_depth"]
    diff = (depth.sel(intruder="ring") - depth.sel(intruder="noring")).sel(gamma=[0.75, 1.0, 1.3])
    assert float(diff.min()) > 1e-3
    at_least = (depth.sel(intruder="ring") > depth.sel(intruder="noring")).sel(gamma=seeds["gamma"] >= 0.15)
    assert int(at_least.sum()) == 20 and at_least.size == 24


def test_no_ring_leans_at_low_gamma_and_rocks_above(seeds):
    noring = seeds.sel(intruder="noring")
    rocking = noring["tilt_oscillation"].mean("seed")
    assert float(rocking.sel(gamma=[0.1, 0.15, 0.2]).max()) < 2.0
    assert float(rocking.sel(gamma=[0.3, 0.4, 0.5, 0.75, 1.0, 1.3]).min()) > 5.0
    assert float(noring["final_tilt_mean"].sel(gamma=0.2)) > 5.0  # not the experiment's < 5 degrees
    assert float(noring["final_tilt_spread"].sel(gamma=1.3)) > 25.0  # the tilt's random walk


def test_times(seeds):
    sink = seeds["sink_time_mean"].sel(intruder="noring")
    assert float(sink.sel(gamma=0.1)) < 0.5 and float(sink.sel(gamma=[0.4, 0.5]).min()) > 3.0
    assert float(sink.sel(gamma=1.3)) < 2.0  # falling again at strong shaking
    ring = seeds.sel(intruder="ring")
    ratio = (ring["sink_time"] / ring["tilt_time"]).where(seeds["gamma"] >= 0.15)
    assert 0.8 < float(ratio.median()) < 1.2


def test_seed_one_is_the_first_pass(seeds, lite):
    # same run ids: the archived depth of paper2d-seeds' seed 1 is paper2d-lite's
    again = seeds["final_depth"].sel(seed=1, gamma=lite["gamma"])
    np.testing.assert_allclose(again.values, lite["final_depth"].values, rtol=1e-3)


@pytest.mark.parametrize("name", ["paper2d-seeds", "3d-large", "bare-bed"])
def test_figures_and_report_regenerate_from_the_archive(tmp_path, name):
    copy = tmp_path / name
    shutil.copytree(os.path.join(VALIDATION, name), copy, ignore=shutil.ignore_patterns("figures", "report.*"))
    for stage in ("figures", "report"):
        proc = subprocess.run([sys.executable, os.path.join(REPO, "run.py"), stage, "--out", str(copy)],
                              capture_output=True, text=True, cwd=REPO, timeout=600)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    # every archived figure comes back, unless the store's data cannot give it (an older archive kept a
    # placeholder for it): that one is listed with its reason instead
    from sinktilt.plots.style import read_not_drawn
    not_drawn = read_not_drawn(str(copy))
    for fig in os.listdir(os.path.join(VALIDATION, name, "figures")):
        if os.path.splitext(fig)[0] in not_drawn or fig.endswith(".json"):
            continue
        assert (copy / "figures" / fig).stat().st_size > 0, fig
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


def test_stiff_bed_keeps_the_no_ring_upright_at_low_gamma():
    stiff = _open("paper2d-stiff").squeeze("seed")
    tilt = stiff["final_tilt"].sel(intruder="noring")
    assert float(tilt.sel(gamma=[0.2, 0.3]).max()) < 5.0  # soft bed: 11.8 and 16.7 degrees
    assert 20.0 < float(tilt.sel(gamma=1.0)) < 45.0  # the paper's DEM: ~25 at 1.25
    assert float(stiff["final_tilt"].sel(intruder="ring", gamma=0.3)) < 5.0


def test_sinking_after_the_first_cycle_follows_the_bed_sliding_threshold():
    # docs/validation.md section 3: the bare bed slides from 0.15 (1 ms) and 0.3 (0.25 ms)
    soft = _open("paper2d-seeds")["sink_after_first_cycle"].sel(intruder="noring").mean("seed")
    assert float(soft.sel(gamma=0.1)) < 0.5e-3 and float(soft.sel(gamma=0.15)) > 1e-3
    stiff = _open("paper2d-stiff").squeeze("seed")["sink_after_first_cycle"].sel(intruder="noring")
    assert float(stiff.sel(gamma=0.2)) < 0.5e-3 and float(stiff.sel(gamma=0.3)) > 3e-3


def test_five_seconds_is_long_enough_for_the_no_ring():
    s = _open("paper2d-seeds")
    assert int(s["depth_settled"].sum()) == 53 and int(s["included"].sum()) == 54
    rate = s["final_sink_rate"].where(s["gamma"] >= 0.3).sel(intruder="noring").values.ravel()
    rate = rate[np.isfinite(rate)]
    assert abs(rate.mean()) < 2 * rate.std(ddof=1) / np.sqrt(rate.size)  # no net sinking left


def test_comparison_figures_regenerate(tmp_path, monkeypatch):
    sys.path.insert(0, VALIDATION)
    try:
        import make_figures
    finally:
        sys.path.remove(VALIDATION)
    for name in ("bare-bed", "bare-bed-stiffness") + tuple(v[0] for v in make_figures.VARIANTS):
        if os.path.isdir(os.path.join(VALIDATION, name)):
            os.makedirs(tmp_path / name)
            for f in ("summary.nc", "study.nc"):
                shutil.copy(os.path.join(VALIDATION, name, f), tmp_path / name / f)
    monkeypatch.setattr(make_figures, "HERE", str(tmp_path))
    make_figures.main()
    for fig in ("fig_bed_stiffness.png", "fig_paper2d_variants.png"):
        assert (tmp_path / fig).read_bytes() == open(os.path.join(VALIDATION, fig), "rb").read(), fig


def test_large_3d_cylinders_saturate_and_topple():
    s = _open("3d-large")
    assert (s["n_seeds"] == 2).all()
    tilt = s["final_tilt_mean"]
    assert float(tilt.sel(gamma=[0.8, 1.2]).min()) > 65.0
    assert float(tilt.sel(intruder="ring", gamma=0.2)) < 10.0
    depth = s["final_depth_mean"]
    # saturating from 0.8: the last step adds less than a tenth
    for intruder in ("noring", "ring"):
        d = depth.sel(intruder=intruder)
        assert float(d.sel(gamma=1.2) - d.sel(gamma=0.8)) < 0.1 * float(d.sel(gamma=1.2))
    assert float((depth.sel(intruder="ring") - depth.sel(intruder="noring")).sel(gamma=[0.4, 0.8, 1.2]).min()) > 0
    assert int(s["depth_settled"].sum()) == 16


def test_without_the_start_up_drop_the_onset_is_the_papers():
    ramp = _open("paper2d-ramp").squeeze(("intruder", "seed"))
    stiff = _open("paper2d-stiff").squeeze("seed").sel(intruder="noring")
    depth = ramp["final_depth"]
    # the 0.1 H = 4 mm floor is crossed between 0.2 and 0.3 (the stiff bed slides from 0.3)
    assert float(depth.sel(gamma=0.2)) < 4e-3 < float(depth.sel(gamma=0.3))
    # about half the depth of the runs with the start-up drop, still upright
    for g in (0.2, 0.3):
        assert float(depth.sel(gamma=g)) < 0.6 * float(stiff["final_depth"].sel(gamma=g))
    assert float(ramp["final_tilt"].max()) < 10.0


def test_undamped_settling_removes_the_drop_at_gamma_zero():
    study = _open("paper2d-settle", "study")
    drop = np.abs(study["depth"]).max("time").squeeze(("intruder", "gamma", "seed"))
    assert float(drop.sel(settle_undamped=0)) > 2e-3  # 2.47 mm without any shaking
    assert float(drop.sel(settle_undamped=1)) < 0.05e-3


def test_frictionless_faces_leave_the_no_ring_tilt_near_the_seed_spread():
    smooth = _open("paper2d-smooth-walls").squeeze("seed").sel(intruder="noring")
    seeds = _open("paper2d-seeds").sel(intruder="noring", gamma=smooth["gamma"].values)
    dev = (smooth["final_tilt"] - seeds["final_tilt_mean"]) / seeds["final_tilt_spread"]
    assert float(np.abs(dev).max()) < 1.5
    assert float(smooth["tilt_oscillation"].sel(gamma=0.3)) < 2.0  # a steady lean at 0.3


# ------------------------------------------------ the default study (docs/validation.md section 0.4)
@pytest.fixture(scope="module")
def quick():
    """The default study as `make run` runs it now (sinktilt/presets/quick.toml)."""
    return _open("quick")


@pytest.fixture(scope="module")
def quick_model3():
    """The default study of sessions 6-19: model 3, the rough base, Gamma 0.3 / 0.4 / 0.55, 3 seeds, 2 s."""
    return _open("quick-model3")


@pytest.fixture(scope="module")
def quick_1000():
    """The default study of sessions 4-5, on the 1000-grain 20 cm bed that validation/small-bed replaced."""
    return _open("quick-1000")


def test_the_default_study_is_this_model_and_its_predecessors_models_3_and_2(quick, quick_model3):
    assert int(quick.attrs["model_version"]) == P.PARAMETERS_VERSION
    assert int(_open("quick", "study").attrs["model_version"]) == P.PARAMETERS_VERSION
    assert int(quick_model3.attrs["model_version"]) == 3
    assert int(_open("quick-model3", "study").attrs["model_version"]) == 3
    assert int(_open("quick-1000", "study").attrs["model_version"]) == 3
    assert int(_open("quick-model2").attrs["model_version"]) == 2
    assert int(_open("paper2d-seeds").attrs["model_version"]) == 1  # the old archives say so


def test_the_default_study_is_the_calibrated_bed(quick):
    """sinktilt/presets/quick.toml runs the bed validation/small-bed calibrated: 1500 grains in the paper's 30 cm box."""
    study = _open("quick", "study")
    assert set(study["n_grains"].values.ravel()) == {1500}
    assert json.loads(str(study["provenance"].values.ravel()[0]))["parameters"]["box_x"] == 0.30


def _design_script():
    return _validation_script("default_study_design")


def test_the_default_study_runs_the_design_the_archives_give(quick):
    """Issue 26's rules on the archives (validation/default_study_design.py) set the preset and its archive:
    the length by which every run-length run is in its 10 s class, a Gamma below paper2d's onset, the
    Gamma of base-roughness's largest contrast, and the seeds that fit 15 min on every machine timed."""
    from orchestrator.presets import load_preset
    design = _design_script().design()
    assert design == {"duration": 5.0, "gamma": [0.1, 0.5], "seed": [1]}
    records = load_preset("quick").records
    assert {r.params["duration"] for r in records} == {design["duration"]}
    assert sorted({r.params["gamma"] for r in records}) == design["gamma"]
    assert sorted({r.params["seed"] for r in records}) == design["seed"]
    assert list(quick.gamma.values) == design["gamma"] and float(quick["record_end"].min()) >= design["duration"]
    assert [int(s) for s in quick.seed.values] == design["seed"]


def _passages(tilt, topple, end=10.0):
    """A summary shaped as run-length's (one intruder, one Gamma) with these passage times (NaN: never)."""
    n = len(tilt)
    coords = dict(intruder=["noring"], gamma=[0.5], seed=np.arange(1, n + 1))
    dims = ("intruder", "gamma", "seed")
    shaped = lambda values: (dims, np.asarray(values, float).reshape(1, 1, n))  # noqa: E731
    return xr.Dataset(dict(tilt_passage_time=shaped(tilt), topple_passage_time=shaped(topple),
                           record_end=shaped([end] * n)), coords=coords)


def test_the_default_study_length_rule_on_passages_it_is_given():
    """The length is the first whole second after the last passage of R through 10 or 45 deg."""
    script = _design_script()
    nan = np.nan
    assert script.class_duration(_passages([1.0, 2.5, nan], [4.55, nan, nan]))[0] == 5.0
    assert script.class_duration(_passages([1.0, 2.5, nan], [5.1, nan, nan]))[0] == 6.0
    assert script.class_duration(_passages([0.4, nan], [nan, nan]))[0] == 1.0
    assert script.class_duration(_passages([nan, nan], [nan, nan]))[0] == 1.0
    duration, table = script.class_duration(_passages([1.0, 2.5, 3.2], [4.55, nan, nan]))
    assert [int(table[t].sum()) for t in (1, 2, 3, 4, 5)] == [3, 3, 2, 1, 0]
    # a run that topples at 4.55 s is tilted at 4 s and toppled at 5 s
    assert list(script.class_at([1.0, 1.0, nan], [4.55, nan, nan], 4.0)) == [1, 1, 0]
    assert list(script.class_at([1.0, 1.0, nan], [4.55, nan, nan], 5.0)) == [2, 1, 0]


def test_the_default_study_length_is_the_first_without_a_later_class_change():
    """On run-length: one second less and two runs still change class by R (the last topple is at 4.55 s)."""
    duration, table = _design_script().class_duration()
    assert duration == 5.0 and int(table[5].sum()) == 0 and int(table[4].sum()) == 2


def test_the_default_study_gamma_rules_on_summaries_they_are_given():
    script = _design_script()
    onset = xr.Dataset(dict(gamma_onset=("intruder", [0.3, 0.3])), coords=dict(intruder=["noring", "ring"],
                                                                              gamma=[0.1, 0.2, 0.3, 0.5]))
    assert script.onset_gamma(onset) == (0.2, 0.3)
    with pytest.raises(SystemExit, match="different onsets"):
        script.onset_gamma(onset.assign(gamma_onset=("intruder", [0.2, 0.3])))
    rotation = np.array([[[10.0, 12.0], [20.0, 22.0]], [[50.0, 40.0], [30.0, 30.0]]])  # intruder, gamma, seed
    contrast = xr.Dataset(dict(max_rotation=(("intruder", "gamma", "seed", "variant"), rotation[..., None])),
                          coords=dict(intruder=["noring", "ring"], gamma=[0.3, 0.5], seed=[1, 2],
                                      variant=[script.SMOOTH]))
    gamma, medians = script.contrast_gamma(contrast)
    assert gamma == 0.3 and list(medians.values) == [34.0, 9.0]


def test_the_default_study_seeds_fit_the_slowest_machine_timed():
    """The seeds rule: two seeds (1.03x the 2 s design) took 29.2 min on session 20's machine, so the study
    keeps one (0.51x), predicted within 15 min there; the rule takes the most seeds that fit everywhere."""
    script = _design_script()
    design = script.design()
    one, two = (dict(design, seed=list(range(1, n + 1))) for n in (1, 2))
    assert 0.45 < script.relative_cost(one) < 0.55 and 0.9 < script.relative_cost(two) < 1.1
    assert max(m for _, m in script.predicted_minutes(one)) <= script.CAP_MINUTES
    assert max(m for _, m in script.predicted_minutes(two)) > script.CAP_MINUTES
    # with the slow machine's time halved, two seeds would fit; with a cap of a minute none does: the fewest
    halved = tuple((w, m / 2.0 if m > 20 else m, r) for w, m, r in script.MEASURED)
    assert script.seeds_rule(design["duration"], design["gamma"], measured=halved) == [1, 2]
    assert script.seeds_rule(design["duration"], design["gamma"], choices=(3, 1, 2), measured=halved) == [1, 2]
    assert script.seeds_rule(design["duration"], design["gamma"], cap=1.0) == [1]


def test_the_model_3_default_study_showed_the_contrast(quick_model3):
    """The calibrated bed on model 3 (docs/validation.md 0.4.1): the Ring tilted in 7 of its 9 runs, the No-ring in 3."""
    quick = quick_model3
    regime = quick["regime"]
    tilted = regime.isin(["tilts", "topples"])
    assert int(tilted.sel(intruder="ring").sum()) == 7 and int(tilted.sel(intruder="noring").sum()) == 3
    # the No-ring sinks upright in 2 of 3 seeds at every Gamma
    for g in quick.gamma.values:
        assert list(regime.sel(intruder="noring", gamma=g).values).count("sinks upright") == 2, g
    # the Ring leans more than the No-ring at every Gamma, on average over the seeds
    mean = quick["final_tilt_folded_mean"]
    assert bool((mean.sel(intruder="ring") > mean.sel(intruder="noring")).all()), mean.values
    # the No-ring's immersion grows with Gamma
    imm = quick["final_immersion_mean"].sel(intruder="noring").values
    assert np.all(np.diff(imm) > 0), imm


def test_the_1000_grain_bed_showed_the_contrast(quick_1000):
    """At Gamma = 0.3 the Ring tilted in every seed, the No-ring sank upright in 2 of 3 (the bed of sessions 4-5)."""
    quick = quick_1000
    folded = quick["final_tilt_folded"].sel(gamma=0.3)
    assert float(quick["fraction_tilted"].sel(intruder="ring", gamma=0.3)) == 1.0
    assert list(quick["regime"].sel(intruder="noring", gamma=0.3).values).count("sinks upright") == 2
    # at every Gamma the No-ring leans less than the Ring, on average over the seeds
    mean = quick["final_tilt_folded_mean"]
    assert bool((mean.sel(intruder="noring") < 0.6 * mean.sel(intruder="ring")).all()), mean.values
    assert float(folded.sel(intruder="noring").mean()) < 10.0 < float(folded.sel(intruder="ring").min())
    # the No-ring's immersion grows with Gamma (every Gamma is above its sinking onset)
    imm = quick["final_immersion_mean"].sel(intruder="noring").values
    assert np.all(np.diff(imm) > 0) and imm[0] > 0.25 * 0.04, imm
    # above Gamma = 0.3 the No-ring tilts too (2 of 3): the contrast is a window, not a regime
    assert float(quick["fraction_tilted"].sel(intruder="noring", gamma=0.55)) == pytest.approx(2 / 3)
    assert float(quick["fraction_toppled"].sel(intruder="ring", gamma=0.55)) == pytest.approx(2 / 3)


def test_the_larger_time_step_kept_the_physics():
    """Model 3 (dt = t_c / 8) against model 2 (t_c / 12.5) on the same beds and settled intruders, over the
    same first 2 s: the means over seeds differ by less than the seeds' spread (docs/performance.md)."""
    from sinktilt.analysis.pipeline import analyze_study
    old = _open("quick-model2", "study")
    old = analyze_study(old.sel(time=old.time[old.time <= 2.0 + 1e-9]))
    new = _open("quick-1000")
    for name in ("final_immersion", "final_depth", "final_tilt_folded"):
        a, b = old[name], new[name]
        spread = np.maximum(a.std("seed", ddof=1), b.std("seed", ddof=1))
        gap = np.abs(a.mean("seed") - b.mean("seed"))
        assert bool((gap <= spread).all()), (name, gap.values, spread.values)
    # the same start, bit for bit: the same bed and settled intruder, whatever the shaking's time step
    old_study, new_study = _open("quick-model2", "study"), _open("quick-1000", "study")
    for name in ("bed_surface_z", "center_z", "center_x", "tilt"):
        a, b = old_study[name], new_study[name]
        if "time" in a.dims:
            a, b = a.isel(time=0), b.isel(time=0)
        np.testing.assert_array_equal(a.values, b.values, err_msg=name)


@pytest.mark.parametrize("name", ["quick", "quick-model3"])
def test_the_default_bed_stays_amorphous(name):
    study = _open(name, "study")
    psi6 = study["psi6"]
    assert float(psi6.isel(time=0).max()) < 0.65
    assert float(psi6.isel(time=slice(-20, None)).max()) < 0.66  # a 1 % bed reaches 0.9 (model2-checks)


#: the archives (model 3, and the default study of this model) whose summary.nc the current analysis must reproduce from their study.nc
REANALYSED = ("quick", "quick-model3", "convergence", "paper2d", "small-bed", "regime", "regime-aspect", "3d-wide")


@pytest.mark.parametrize("name", REANALYSED)
def test_reanalysing_an_archived_study_gives_its_summary(name):
    """An analysis regression fails here instead of leaving the archived claims green (issue 13)."""
    from sinktilt.analysis.pipeline import analyze_study
    archived = _open(name)
    again = analyze_study(_open(name, "study"))
    compared = [n for n in ("final_immersion", "final_tilt_folded", "final_depth", "max_tilt_raw", "max_rotation",
                            "surface_slip_ratio", "sink_time", "tilt_passage_time", "fraction_tilted")
                if n in archived]
    assert "final_immersion" in compared and "fraction_tilted" in compared
    for n in compared:
        np.testing.assert_allclose(again[n].values, archived[n].values, rtol=1e-9, equal_nan=True, err_msg=n)
    assert (again["regime"].values == archived["regime"].values).all()


def test_a_campaign_resumes_from_its_committed_run_files(tmp_path):
    """The committed run files of an archive are what a resume finds: nothing of them is run again."""
    import glob
    import shutil
    from tests.conftest import run_py
    from orchestrator.presets import load_preset
    runs = sorted(glob.glob(os.path.join(VALIDATION, "quick", "runs", "*.h5")))
    n = len(load_preset("quick").records)
    assert len(runs) == n
    os.makedirs(tmp_path / "study" / "runs")
    for path in runs:
        shutil.copy(path, tmp_path / "study" / "runs")
    done = run_py("sweep", "--preset", "quick", "--out", tmp_path / "study", "--dry-run")
    # a run id hashes the model version, so under a later model an archive's files are another model's
    # runs, never taken for this one's (the model-3 sweep resumed from them, session 11)
    archived = int(_open("quick", "study").attrs["model_version"])
    expected = "%d done, 0 to run" % n if archived == P.PARAMETERS_VERSION else "0 done, %d to run" % n
    assert done.returncode == 0 and expected in done.output, done


def test_collecting_an_archive_of_an_earlier_model_says_so(tmp_path):
    """A model-3 archive's run files are not this model's runs: collect says which model wrote them and keeps
    the archived study.nc, instead of calling its runs lost."""
    import hashlib
    import shutil
    from tests.conftest import run_py
    archived = int(_open("quick-model3", "study").attrs["model_version"])
    assert archived < P.PARAMETERS_VERSION
    copy = tmp_path / "quick-model3"
    shutil.copytree(os.path.join(VALIDATION, "quick-model3"), copy, ignore=shutil.ignore_patterns("figures", "report.*"))
    before = hashlib.sha256((copy / "study.nc").read_bytes()).hexdigest()
    done = run_py("collect", "--out", copy)
    assert done.returncode != 0
    assert "were written by model %d (18 files); this code is model %d" % (archived, P.PARAMETERS_VERSION) \
        in done.output, done.output
    assert hashlib.sha256((copy / "study.nc").read_bytes()).hexdigest() == before


@pytest.fixture(scope="module")
def paper2d():
    return _open("paper2d")


def _seeds(summary, name, intruder, gamma):
    """The analysed seeds' values of one cell, as validation/paper2d_claims.py reads them."""
    sys.path.insert(0, VALIDATION)
    from paper2d_claims import ok
    return ok(summary, name, intruder, gamma)


def _regimes(summary, intruder, gammas):
    return [str(r) for g in gammas for r in summary["regime"].sel(intruder=intruder, gamma=g).values]


def test_paper2d_is_complete_model_3_and_settled(paper2d):
    """docs/validation.md 0.5: 80 valid run files, model 3, the depth settled in 75 of them."""
    import glob
    from results_schema.run_file import validate_run_file
    runs = sorted(glob.glob(os.path.join(VALIDATION, "paper2d", "runs", "*.h5")))
    assert len(runs) == 80 and all(validate_run_file(p) == [] for p in runs)
    assert int(paper2d.attrs["model_version"]) == 3
    assert int(paper2d["included"].sum()) == 80
    assert int(paper2d["depth_settled"].sum()) == 75


def test_paper2d_the_ring_topples_and_the_no_ring_does_not(paper2d):
    """The contrast on the paper's bed: pooled over Gamma >= 0.4 the Ring topples in 20/25, the No-ring in 5/25."""
    from scipy import stats
    strong = [g for g in paper2d.gamma.values if g >= 0.4]
    ring, noring = (_regimes(paper2d, i, strong) for i in ("ring", "noring"))
    assert ring.count("topples") == 20 and noring.count("topples") == 5
    assert stats.fisher_exact([[20, 5], [5, 20]])[1] < 1e-4
    # and within each Gamma (exact, stratified by Gamma)
    from sinktilt.analysis.thresholds import stratified_exact_test
    tables = [tuple((r.count("topples"), len(r) - r.count("topples")) for r in (_regimes(paper2d, i, [g])
                                                                                for i in ("ring", "noring")))
              for g in strong]
    assert stratified_exact_test(tables)[2] < 1e-4
    # both tilt in every seed from 0.4 to 0.75: the fraction tilted alone shows no contrast there
    for g in (0.4, 0.5, 0.75):
        assert all(r in ("tilts", "topples") for i in ("ring", "noring") for r in _regimes(paper2d, i, [g]))
    # neither tilts below 0.3
    assert set(_regimes(paper2d, "ring", [0.1, 0.2]) + _regimes(paper2d, "noring", [0.1, 0.2])) <= {"at rest",
                                                                                                   "sinks upright"}


def test_paper2d_tilts_are_the_papers_dem(paper2d):
    """The Ring ends 73 +- 17 deg at Gamma 1.3 (paper's DEM 80-90), the No-ring 24 +- 14 (paper's DEM ~25)."""
    sys.path.insert(0, VALIDATION)
    from convergence_table import difference, interval
    ring, half_ring, _ = interval(_seeds(paper2d, "final_tilt_folded", "ring", 1.3))
    noring, half_noring, _ = interval(_seeds(paper2d, "final_tilt_folded", "noring", 1.3))
    assert ring + half_ring > 80 and ring - half_ring < 60 < ring, (ring, half_ring)
    assert noring - half_noring < 25 < noring + half_noring, (noring, half_noring)
    for g in (0.1, 0.2):
        assert interval(_seeds(paper2d, "final_tilt_folded", "noring", g))[0] < 6
    for g in (0.5, 1.0, 1.3):  # the Ring's folded tilt exceeds the No-ring's, the interval excluding 0
        gap, half = difference(_seeds(paper2d, "final_tilt_folded", "noring", g),
                               _seeds(paper2d, "final_tilt_folded", "ring", g))
        assert gap > half > 0, (g, gap, half)


def test_paper2d_both_sink_alike_by_the_centre_and_plateau_short_of_full_sinking(paper2d):
    sys.path.insert(0, VALIDATION)
    from convergence_table import difference, interval
    height = 0.04
    gaps = [difference(_seeds(paper2d, "final_depth", "noring", g), _seeds(paper2d, "final_depth", "ring", g))
            for g in paper2d.gamma.values]
    assert all(gap > -half for gap, half in gaps)  # the Ring never sinks less
    assert sum(abs(gap) <= half for gap, half in gaps) == 6 and max(gap for gap, _ in gaps) < 0.1 * height
    assert float(paper2d["gamma_onset"].sel(intruder="noring")) == float(paper2d["gamma_onset"].sel(intruder="ring")) == 0.2
    assert float(paper2d["gamma_plateau"].sel(intruder="noring")) == 0.5
    deep = [interval(_seeds(paper2d, "final_depth", "noring", g))[0] for g in (0.5, 0.75, 1.0, 1.3)]
    assert all(0.5 * height < d < 0.7 * height for d in deep), deep  # a plateau at 0.6 H, not H


def test_paper2d_the_rings_sink_time_is_its_tilt_time(paper2d):
    for g in paper2d.gamma.values:
        if g < 0.3:
            continue
        cell = paper2d.sel(intruder="ring", gamma=g)
        ratio = (cell["sink_time"] / cell["tilt_time"]).values
        assert 0.8 < np.median(ratio[np.isfinite(ratio)]) < 1.2, g


#: the seeds every level of the convergence study has
SEEDS = (1, 2, 3)


def _convergence_cell(summary, name, intruder, gamma, contact_time, timestep_fraction, seeds=None):
    """One level's values over ``seeds`` (default: every seed the design gives that level)."""
    hit = (np.isclose(summary.contact_time.values, contact_time) &
           np.isclose(summary.timestep_fraction.values, timestep_fraction))
    variant = summary.variant.values[np.flatnonzero(hit)[0]]
    cell = summary.sel(intruder=intruder, gamma=gamma, variant=variant)
    if seeds is not None:
        cell = cell.sel(seed=list(seeds))
    if VALIDATION not in sys.path:
        sys.path.insert(0, VALIDATION)
    from convergence_table import designed
    return cell[name].values[designed(cell["status"].values)]


def test_the_immersion_agrees_across_time_steps_and_stiffness_at_three_seeds():
    """docs/validation.md 0.6: every level within 4 mm of the finest, the default's interval always holding 0
    (seeds 1-3, which every level has: the ten at Gamma 0.3 are the next test's)."""
    from scipy import stats
    summary = _open("convergence")
    assert summary.attrs["model_version"] == 3 and "variant" in summary.dims
    for intruder in ("noring", "ring"):
        for gamma in (0.3, 0.75):
            finest = 0.02
            fine = _convergence_cell(summary, "final_immersion", intruder, gamma, 0.00025, finest, SEEDS)
            default = _convergence_cell(summary, "final_immersion", intruder, gamma, 0.00025, 0.125, SEEDS)
            stiff = _convergence_cell(summary, "final_immersion", intruder, gamma, 0.000125, 0.125, SEEDS)
            for fraction in (0.04, 0.08, 0.125):
                if fraction == finest:
                    continue
                coarse = _convergence_cell(summary, "final_immersion", intruder, gamma, 0.00025, fraction, SEEDS)
                assert np.isfinite(coarse).all() and np.isfinite(fine).all()
                assert abs(coarse.mean() - fine.mean()) < 0.004, (intruder, gamma, fraction)
            # the defaults: no difference a Welch test finds, from the finest step or the stiffer contacts
            assert stats.ttest_ind(default, fine, equal_var=False).pvalue > 0.05, (intruder, gamma)
            assert stats.ttest_ind(default, stiff, equal_var=False).pvalue > 0.05, (intruder, gamma)
            assert abs(stiff.mean() - default.mean()) < 0.0025, (intruder, gamma)


def test_ten_seeds_bound_the_default_time_steps_bias_at_gamma_0_3():
    """docs/validation.md 0.6: t_c/8 against t_c/25 over 10 seeds, immersion within 1 mm with a half-width
    under 4 mm, the same seeds' share tilted to one seed in ten."""
    sys.path.insert(0, VALIDATION)
    from convergence_table import difference
    summary = _open("convergence")
    for intruder in ("noring", "ring"):
        cells = [_convergence_cell(summary, "final_immersion", intruder, 0.3, 0.00025, f) for f in (0.04, 0.125)]
        assert [np.isfinite(c).sum() for c in cells] == [10, 10]
        gap, half = difference(*cells)
        assert abs(gap) < 0.001 and abs(gap) <= half < 0.004, (intruder, gap, half)
        tilted = [sum(str(r) in ("tilts", "topples") for r in _convergence_cell(summary, "regime", intruder, 0.3,
                                                                                 0.00025, f)) for f in (0.04, 0.125)]
        assert abs(tilted[0] - tilted[1]) <= 1, (intruder, tilted)


# ------------------------------------------------ the calibrated small bed (docs/performance.md section 10)
def _small_bed_variant(summary, n_grains, box_x):
    hit = (summary["n_grains_parameter"].values == n_grains) & np.isclose(summary["box_x"].values, box_x)
    return summary["variant"].values[np.flatnonzero(hit)[0]]


def test_the_box_length_sets_where_the_bed_slides():
    s = _open("small-bed")
    slide = dict(((n, box), float(s["gamma_slide"].sel(intruder="none", variant=_small_bed_variant(s, n, box))))
                 for n, box in ((2000, 0.30), (1500, 0.30), (1333, 0.20), (1000, 0.20)))
    assert slide[(2000, 0.30)] == slide[(1500, 0.30)] == 0.25  # 30 cm, 10.7 and 8.1 cm deep
    assert slide[(1333, 0.20)] == slide[(1000, 0.20)] == 0.3   # 20 cm, 10.8 and 8.1 cm deep
    assert np.isnan(float(s["gamma_slide"].sel(intruder="none", variant=_small_bed_variant(s, 650, 0.16))))


def test_the_calibrated_bed_keeps_the_paper_size_beds_immersion_and_the_quick_bed_does_not():
    s = _open("small-bed")
    ref, calibrated, quick = (_small_bed_variant(s, n, box) for n, box in ((2000, 0.30), (1500, 0.30), (1000, 0.20)))

    def immersion(variant, intruder, gamma):
        cell = s.sel(variant=variant, intruder=intruder, gamma=gamma)
        return cell["final_immersion"].where(cell["included"] == 1).values

    for intruder in ("noring", "ring"):
        for gamma in (0.3, 0.5):
            paper = immersion(ref, intruder, gamma)
            paper = paper[np.isfinite(paper)]
            assert paper.size == 6
            spread = paper.std(ddof=1)
            small = immersion(calibrated, intruder, gamma)
            assert abs(np.nanmean(small) - paper.mean()) <= spread, (intruder, gamma)
    # the 20 cm box: its No-ring 3.9 mm shallower at Gamma 0.3, beyond the paper-size bed's spread
    paper = immersion(ref, "noring", 0.3)
    gap = np.nanmean(immersion(quick, "noring", 0.3)) - np.nanmean(paper)
    assert -0.0045 < gap < -0.0035 and abs(gap) > np.nanstd(paper, ddof=1)


# ------------------------------------------------ the regime map (docs/regime.md, issue 14)
#: seeds judged in every cell of validation/regime so far (the campaign runs in parts)
REGIME_SEEDS = 3


@pytest.fixture(scope="module")
def regime():
    """The regime campaign read as validation/regime_claims.py reads it: (rows, models, study, summary)."""
    sys.path.insert(0, VALIDATION)
    import regime_claims
    study, summary, rows, models, _, _ = regime_claims.load(os.path.join(VALIDATION, "regime"))
    return dict(rows=rows, models=models, study=study, summary=summary, claims=regime_claims)


def _pooled(regime, **where):
    return regime["claims"].pooled(regime["rows"], **where)


def test_regime_map_has_its_seeds_on_model_3(regime):
    """Every cell of the 3 x 5 x 5 map has its seeds judged so far (REGIME_SEEDS), on model 3."""
    assert int(regime["summary"].attrs["model_version"]) == 3
    rows = regime["rows"]
    assert len(rows) == 75 and all(r["seeds"] >= REGIME_SEEDS for r in rows)


def test_regime_tall_bodies_topple_at_every_gamma_and_wide_ones_never(regime):
    """H/W = 2: toppled in every judged run, even below the sliding onset; H/W = 0.5: in none."""
    tilted, toppled, seeds = _pooled(regime, aspect=2.0)
    assert seeds >= 25 * REGIME_SEEDS and toppled == seeds
    tilted, toppled, seeds = _pooled(regime, aspect=0.5)
    assert seeds >= 25 * REGIME_SEEDS and toppled == 0 and tilted < seeds / 3.0


def test_regime_a_foundation_makes_the_square_tilt_and_topple_more_than_a_flat_base(regime):
    """H/W = 1 from the sliding onset on (every Gamma >= 0.25, the pooling chosen after seed 2): the flat base
    toppled in at most 1 of its runs, the footed shapes in a third or more; Fisher p < 0.05 on toppled and on
    tilted.  The pooling fixed before seed 2 (Gamma 0.25-0.6) does not reach 5 % on toppled (docs/regime.md)."""
    from scipy import stats
    slid = lambda g: g >= 0.25  # noqa: E731
    flat_tilted, flat_toppled, flat = _pooled(regime, aspect=1.0, feet=(0, 0), gamma=slid)
    tilted, toppled, footed = _pooled(regime, aspect=1.0, feet=lambda f: f != (0, 0), gamma=slid)
    assert flat == 4 * REGIME_SEEDS and flat_toppled <= 1 and toppled >= footed / 3.0
    assert stats.fisher_exact([[toppled, footed - toppled], [flat_toppled, flat - flat_toppled]])[1] < 0.05
    assert stats.fisher_exact([[tilted, footed - tilted], [flat_tilted, flat - flat_tilted]])[1] < 0.05
    prefixed = lambda g: 0.25 <= g <= 0.6  # noqa: E731
    _, flat_toppled, flat = _pooled(regime, aspect=1.0, feet=(0, 0), gamma=prefixed)
    _, toppled, footed = _pooled(regime, aspect=1.0, feet=lambda f: f != (0, 0), gamma=prefixed)
    assert stats.fisher_exact([[toppled, footed - toppled], [flat_toppled, flat - flat_toppled]])[1] > 0.05


def test_regime_the_contrast_within_each_gamma_reads_as_pooled(regime):
    """The exact test stratified by Gamma: every Gamma >= 0.25 toppled p < 0.01, the pre-fixed 0.25-0.6 > 0.05,
    seed 3 alone > 0.05, and the footed shapes topple more than the margins expect (docs/regime.md)."""
    claims, rows = regime["claims"], regime["rows"]
    gammas = sorted(set(r["gamma"] for r in rows))
    observed, expected, p = claims.by_gamma(rows, [g for g in gammas if g >= 0.25], "toppled")
    assert observed > expected and p < 0.01
    assert claims.by_gamma(rows, [g for g in gammas if 0.25 <= g <= 0.6], "toppled")[2] > 0.05
    alone = claims.seeds_only(regime["study"], regime["summary"], {3})
    assert claims.by_gamma(alone, [g for g in gammas if g >= 0.25], "toppled")[2] > 0.05


def test_regime_sinking_below_the_onset_grows_with_the_bodys_height(regime):
    """Below Gamma_s the bed still yields under a tall body: the immersion gained rises with H/W."""
    gained = regime["claims"].gained_below_onset(regime["study"], regime["summary"], 0.25)
    means = [np.nanmean(gained[a]) for a in (0.5, 1.0, 2.0)]
    assert means[0] < means[1] < means[2] and means[2] > 0.01, means


def test_regime_the_floating_criterion_sorts_the_other_aspect_ratios_toppling(regime):
    """Fitted on H/W = 1, the floating model is right on toppled or not in >= 85 % of the other cells, better
    there than the Coulomb-torque model (a test of the criterion's form: those cells do not pin M).  Its
    margin is bounded by the seeds' bootstrap, the Coulomb-torque model's φ is not (every draw reaches 1)."""
    floating, coulomb = regime["models"]["floating"], regime["models"]["coulomb"]
    assert floating["test"][2] >= 0.85 and floating["test"][2] > coulomb["test"][2]
    assert 1.0 < floating["interval"][0] <= floating["value"] <= floating["interval"][1] < 3.0
    assert floating["bootstrap"][0] <= floating["value"] <= floating["bootstrap"][1] < 3.0
    assert floating["bootstrap"][2] < 0.05 and coulomb["bootstrap"][2] > 0.5


def test_regime_models_frozen_on_seeds_1_2_score_seed_3_as_they_scored_before(regime):
    """The values committed before seed 3 was collected (regime_claims.FROZEN) are what seeds 1+2 still give;
    scored on seed 3 alone, the floating model is right on toppled in >= 85 % of the other aspect ratios'
    cells, and M refitted on all three seeds lies in the seeds 1+2 bootstrap interval."""
    from sinktilt.analysis import regime_map, tilt_onset
    claims = regime["claims"]
    fitted_on, scored_on, depth, on_record = claims.FROZEN[1]
    assert (fitted_on, scored_on, depth) == ({1, 2}, {3}, regime_map.MODEL_DEPTH)
    first = claims.seeds_only(regime["study"], regime["summary"], fitted_on)
    later = claims.seeds_only(regime["study"], regime["summary"], scored_on)
    assert sum(r["seeds"] for r in later) == 75
    earlier = {}
    for key in tilt_onset.MODELS:
        earlier[key] = regime_map.compare_with_model(first, 0.25, model=key, depth=depth)
        assert earlier[key]["value"] == pytest.approx(on_record[key])
    _, _, cases = regime_map.model_cases(later, depth=depth)
    others = [c for c in cases if abs(c[0].height - c[0].width) >= 1e-12]
    assert tilt_onset.score(others, on_record["floating"], 0.25, predictor=tilt_onset.predict_floating)[2] >= 0.85
    lo, hi, _ = earlier["floating"]["bootstrap"]
    assert lo <= regime["models"]["floating"]["value"] <= hi


def test_regime_bodies_tilt_before_their_depth_settles(regime):
    """Every foundation: the rotation reaches 10 degree before the sink time in >= 90 % of the runs that do both."""
    first = [ratio < 1 for ratios in regime["claims"].tilt_over_sink(regime["study"], regime["summary"]).values()
             for ratio in ratios]
    assert len(first) >= 50 and np.mean(first) >= 0.9


def test_regime_without_shaking_nothing_sinks_or_turns():
    """validation/regime-rest: the map's tall bodies and the flat square at Gamma = 0 all stay at rest, so the
    shaking, not the settling, topples the tall bodies at Gamma = 0.15."""
    summary = _open("regime-rest")
    regimes = [str(r) for r in summary["regime"].values.ravel() if str(r)]
    assert len(regimes) == 6 and set(regimes) == {"at rest"}
    assert float(np.nanmax(summary["max_rotation"].values)) < 1.0
    assert float(np.nanmax(np.abs(summary["immersion_after_startup"].values))) < 0.0005


def test_regime_aspect_the_floating_model_frozen_on_the_map_predicts_the_unseen_aspect_ratios(regime):
    """validation/regime-aspect (H/W 1.25-1.75, flat and on two 0.2 W feet, Gamma 0.35 and 0.6, 3 seeds): the
    models as the complete map fitted them, on record before it ran (regime_claims.ASPECT_ON_RECORD), scored
    on it.  The floating model is right on toppled in >= 11 of its 12 cells, the Coulomb-torque model (which
    never topples a flat base) in at most half; every flat block of H/W >= 1.5 toppled."""
    from sinktilt.analysis import regime_map, tilt_onset
    claims = regime["claims"]
    folder = os.path.join(VALIDATION, "regime-aspect")
    rows = regime_map.regime_table(_open("regime-aspect", "study"), _open("regime-aspect"))
    assert len(rows) == 12 and all(r["seeds"] == 3 for r in rows)
    _, _, cases = regime_map.model_cases(rows)
    score = dict((key, tilt_onset.score(cases, value, claims.ASPECT_GAMMA_SLIDE,
                                        predictor=tilt_onset.MODELS[key][0]))
                 for key, value in claims.ASPECT_ON_RECORD.items())
    assert score["floating"][2] >= 11 / 12.0 and score["coulomb"][2] <= 0.5
    _, toppled, seeds = claims.pooled(rows, feet=(0, 0), aspect=lambda a: a >= 1.5)
    assert seeds == 12 and toppled == seeds
    assert os.path.exists(os.path.join(folder, "figures", "fig_regime_map.png"))


# ------------------------------------------------ 3d-wide: D/d = 8 in 3D (docs/validation.md 7c, issue 13)
#: the runs of 3d-wide done so far (the campaign runs in parts: 6 of 18 after session 10, 12 after session 11,
#: 18 of 20 after session 12, then 20 of 20)
THREE_D_WIDE_RUNS = 20


def test_3d_wide_runs_are_valid_model_3_and_resume_from_the_archive():
    """The committed run files validate and are the sweep's; a dry run into the archive has them done."""
    import glob
    from results_schema.run_file import validate_run_file
    runs = sorted(glob.glob(os.path.join(VALIDATION, "3d-wide", "runs", "*.h5")))
    assert len(runs) >= THREE_D_WIDE_RUNS and all(validate_run_file(p) == [] for p in runs)
    summary = _open("3d-wide")
    assert int(summary.attrs["model_version"]) == 3 and int(summary["included"].sum()) >= THREE_D_WIDE_RUNS
    proc = subprocess.run([sys.executable, os.path.join(REPO, "run.py"), "sweep", "--sweep",
                           os.path.join(VALIDATION, "3d-wide.toml"), "--out", os.path.join(VALIDATION, "3d-wide"),
                           "--dry-run"], capture_output=True, text=True, cwd=REPO, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    # a model-3 archive: under a later model its files are another model's runs (the ids hash the version)
    done = len(runs) if int(summary.attrs["model_version"]) == P.PARAMETERS_VERSION else 0
    assert "%d done" % done in proc.stdout


def _3d_wide_cell(summary, intruder, gamma):
    """The analysed seeds of one 3d-wide cell."""
    return summary.sel(intruder=intruder, gamma=gamma).where(
        summary["included"].sel(intruder=intruder, gamma=gamma) == 1, drop=True)


def test_3d_wide_below_the_sliding_onset_none_topples_and_most_seeds_sink_upright():
    """Gamma = 0.3, every seed done: none topples (largest rotation < 45 deg), at least 2 of 3 sink upright, to
    0.2-0.5 H, the bed's surface barely sliding (slip < 0.2 A); at 0.6 the No-ring sinks deeper in every seed than
    at 0.3 in any, and its surface slides about A/2 (docs/validation.md 7c)."""
    summary = _open("3d-wide")
    height = float(summary["intruder_height_parameter"])
    for intruder in ("noring", "ring"):
        sel = _3d_wide_cell(summary, intruder, 0.3)
        regimes = [str(r) for r in sel["regime"].values]
        assert len(regimes) >= 3 and "topples" not in regimes, (intruder, regimes)
        assert regimes.count("sinks upright") >= 2.0 / 3.0 * len(regimes), (intruder, regimes)
        assert np.all(sel["max_rotation"].values < 45.0)
        assert np.all((0.2 * height < sel["final_immersion"].values) & (sel["final_immersion"].values < 0.5 * height))
        assert np.all(sel["surface_slip_ratio"].values < 0.2)
    low, high = (_3d_wide_cell(summary, "noring", g) for g in (0.3, 0.6))
    assert high.sizes["seed"] >= 4
    assert float(high["final_immersion"].min()) > float(low["final_immersion"].max())
    assert np.all(np.abs(high["surface_slip_ratio"].values - 0.5) < 0.1)


def test_3d_wide_at_the_sliding_onset_the_footing_topples_the_cylinder_first_and_the_flat_base_in_half():
    """Gamma = 0.6, 4 seeds (docs/validation.md 7c): the Ring topples (rotation past 45 deg) in every seed, the
    No-ring in at most half, and on each seed's bed the Ring first; the folded tilts differ beyond their Welch
    interval, the toppled fractions not (Fisher p > 0.05: 4 seeds are too few); at 1.2 the No-ring topples too."""
    from scipy import stats
    summary = _open("3d-wide")
    ring, flat = (_3d_wide_cell(summary, i, 0.6) for i in ("ring", "noring"))
    assert ring.sizes["seed"] == flat.sizes["seed"] == 4
    assert all(str(r) == "topples" for r in ring["regime"].values) and np.all(ring["max_rotation"].values > 45.0)
    flat_toppled = sum(str(r) == "topples" for r in flat["regime"].values)
    assert 0 < flat_toppled <= 2
    # censored at the record's end where it never toppled
    flat_time = np.where(np.isfinite(flat["topple_passage_time"].values), flat["topple_passage_time"].values,
                         flat["record_end"].values)
    assert np.all(ring["topple_passage_time"].values < flat_time)
    welch = stats.ttest_ind(ring["final_tilt_folded"].values, flat["final_tilt_folded"].values, equal_var=False)
    assert ring["final_tilt_folded"].mean() - flat["final_tilt_folded"].mean() > 20.0 and welch.pvalue < 0.05
    assert stats.fisher_exact([[4, 0], [flat_toppled, 4 - flat_toppled]])[1] > 0.05
    strong = _3d_wide_cell(summary, "noring", 1.2)
    assert all(str(r) == "topples" for r in strong["regime"].values)


def test_3d_wide_by_its_base_a_toppled_body_sits_shallower_than_one_that_stood():
    """Gamma = 0.6: by the base's middle, every toppled run (of either intruder) is shallower than every run that
    stood; by the lowest point (which a lean deepens by (D/2) sin theta) the Rings are the deeper."""
    sys.path.insert(0, VALIDATION)
    from paper2d_claims import base_middle
    from sinktilt.analysis.final import final_value
    study = xr.load_dataset(os.path.join(VALIDATION, "3d-wide", "study.nc"))
    summary = _open("3d-wide")
    t, freq = study["time"].values, float(study["freq"].values)
    toppled, stood = [], []
    for intruder in ("noring", "ring"):
        cell = _3d_wide_cell(summary, intruder, 0.6)
        for seed, regime in zip(cell["seed"].values, cell["regime"].values):
            depth = final_value(t, base_middle(study.sel(intruder=intruder, gamma=0.6, seed=seed)), freq)[0]
            (toppled if str(regime) == "topples" else stood).append(depth)
    assert len(toppled) == 6 and len(stood) == 2
    assert max(toppled) < min(stood)
    lowest = {i: _3d_wide_cell(summary, i, 0.6)["final_immersion"].values for i in ("noring", "ring")}
    assert lowest["ring"].mean() > lowest["noring"].mean()


BASE_ROUGHNESS = os.path.join(VALIDATION, "base-roughness")


def test_base_roughness_reuses_paper2ds_rough_runs_and_resumes():
    """Issue 26, test 1: the rough runs of seeds 1-5 are paper2d's own files, and a resume runs none twice."""
    import filecmp
    import glob
    from tests.conftest import run_py
    ours = dict((os.path.basename(p), p) for p in glob.glob(os.path.join(BASE_ROUGHNESS, "runs", "*.h5")))
    theirs = dict((os.path.basename(p), p) for p in glob.glob(os.path.join(VALIDATION, "paper2d", "runs", "*.h5")))
    shared = sorted(set(ours) & set(theirs))
    assert len(shared) == 40  # 2 intruders x 4 Gamma x 5 seeds
    assert all(filecmp.cmp(ours[n], theirs[n], shallow=False) for n in shared)
    plan = run_py("sweep", "--sweep", os.path.join(VALIDATION, "base-roughness.toml"), "--out", BASE_ROUGHNESS,
                  "--dry-run")
    # a model-3 campaign: under model 3 a resume found its run files done; under a later model they are
    # another model's runs (the ids hash the version), and nothing of them is taken for this one's
    archived = int(xr.open_dataset(os.path.join(BASE_ROUGHNESS, "summary.nc")).attrs["model_version"])
    done = len(ours) if archived == P.PARAMETERS_VERSION else 0
    assert plan.returncode == 0 and "%d done, %d to run" % (done, 128 - done) in plan.output, plan


def test_base_roughness_claims_come_from_its_summary():
    """claims.txt is what the claims script prints from the archived summary (the pre-registered tests)."""
    script = os.path.join(VALIDATION, "base_roughness_claims.py")
    out = subprocess.run([sys.executable, script, BASE_ROUGHNESS], capture_output=True, text=True, check=True)
    with open(os.path.join(BASE_ROUGHNESS, "claims.txt"), encoding="utf-8") as f:
        assert out.stdout == f.read()
    # fewer seeds than the design's 8: every test is labelled interim
    seeds = int(out.stdout.split(" of the design's")[0].rsplit(" ", 1)[1])
    assert ("INTERIM" in out.stdout) == (seeds < 8)


def test_sink_prediction_claims_come_from_paper2d():
    """validation/sink-prediction/claims.txt is what its script prints from paper2d's archive (issue 30)."""
    script = os.path.join(VALIDATION, "sink_prediction_claims.py")
    out = subprocess.run([sys.executable, script, os.path.join(VALIDATION, "paper2d")], capture_output=True,
                         text=True, check=True)
    with open(os.path.join(VALIDATION, "sink-prediction", "claims.txt"), encoding="utf-8") as f:
        assert out.stdout == f.read()
    # every run of the flat base gets a p (the old recipe left 48 of 80 runs without one)
    assert "runs with a p: 40 of 40" in out.stdout


def test_sink_prediction_reads_the_one_variant_it_is_told_and_refuses_to_guess():
    """--variant picks a variant by its parameters; a study with variants and none named, a value no variant has,
    and a variant named for a study without any are each refused with what there is (no fit is run)."""
    sys.path.insert(0, VALIDATION)
    import sink_prediction_claims as spc
    study, summary = _open("base-roughness", "study"), _open("base-roughness")
    one, its, why = spc.one_variant(study, summary, {"intruder_surface": "smooth"})
    assert why == "" and "variant" not in its.dims and str(its["intruder_surface"].values) == "smooth"
    assert str(one["intruder_surface"].values) == "smooth" and one.sizes["seed"] == 8
    assert "2 variants (intruder_surface=rough, intruder_surface=smooth)" in spc.one_variant(study, summary, {})[2]
    assert spc.one_variant(study, summary, {"intruder_surface": "glass"})[2] == \
        "no variant of the study has intruder_surface=glass"
    flat, flat_summary = _open("paper2d", "study"), _open("paper2d")
    assert spc.one_variant(flat, flat_summary, {"intruder_surface": "smooth"})[2].startswith("the study has no variants")
    assert spc.one_variant(flat, flat_summary, {})[2] == ""
    script = os.path.join(VALIDATION, "sink_prediction_claims.py")
    bad = subprocess.run([sys.executable, script, os.path.join(VALIDATION, "base-roughness"), "--variant", "smooth"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "NAME=VALUE" in bad.stderr and "Traceback" not in bad.stderr


def test_sink_prediction_on_the_smooth_base_is_what_the_script_prints_and_the_docs_quote():
    """validation/sink-prediction/claims-base-roughness-smooth.txt is what the script prints from base-roughness's
    smooth arm, and docs/validation.md's section 0.8 quotes it and the rough arm's file."""
    script = os.path.join(VALIDATION, "sink_prediction_claims.py")
    out = subprocess.run([sys.executable, script, os.path.join(VALIDATION, "base-roughness"), "--variant",
                          "intruder_surface=smooth"], capture_output=True, text=True, check=True)
    with open(os.path.join(VALIDATION, "sink-prediction", "claims-base-roughness-smooth.txt"), encoding="utf-8") as f:
        assert out.stdout == f.read()
    with open(os.path.join(VALIDATION, "sink-prediction", "claims-base-roughness-rough.txt"), encoding="utf-8") as f:
        rough = f.read()
    with open(os.path.join(REPO, "docs", "validation.md"), encoding="utf-8") as f:
        docs = f.read()
    section = docs.split("**On the smooth base, the same fits on `base-roughness`**", 1)[1].split("\n### ", 1)[0]
    assert_quoted(out.stdout, section, [
        ("alpha 46.0 mm per unit Gamma, Gamma* 0.000, h_max 25.7 mm, c 1.64 1/s, n 0.00; rms 2.83 mm",
         ("α 46.0 mm", "h_max 25.7 mm", "c 1.64 /s", "rms 2.83")),
        ("0.3  *    8/8               12.7          17.2        3.9    -4.5      -3.3", ("−4.5", "z −3.3")),
        ("0.5       7/8               25.6          22.2        1.6    +3.4      +5.5", ("+3.4", "+5.5")),
        ("0.75      7/8               23.4          25.7        2.5    -2.3      -2.4", ("−2.3", "−2.4")),
        ("1    *    4/8               23.5          26.2        2.5    -2.7      -2.2", ("−2.7", "−2.2")),
        ("final |error| below the baseline's in 0 of 2 (median 2.8 against 1.4 mm)", ("0 of 2 (median 2.8 against 1.4",)),
    ])
    assert_quoted(rough, section, [
        ("alpha 45.9 mm per unit Gamma, Gamma* 0.000, h_max 25.1 mm, c 1.67 1/s, n 0.00; rms 1.84 mm",
         ("α 45.9 mm", "h_max 25.1 mm", "c 1.67 /s", "1.84 mm")),
        ("final |error| below the baseline's in 1 of 2 (median 1.9 against 2.1 mm)", ("1 of 2 (1.9 against 2.1",)),
    ])
    for gamma_line, error in (("0.3  *    8/8", "-2.6"), ("0.5       8/8", "+2.4"), ("0.75      4/8", "-1.5"),
                              ("1    *    6/8", "-3.1")):
        line = next(l for l in rough.splitlines() if l.strip().startswith(gamma_line.strip()) and "noring" not in l)
        assert error in line and error.replace("-", "−") in section, (gamma_line, error)
    assert out.stdout.count("|z| <= 2 in 0 of 2") >= 2 and rough.count("|z| <= 2 in 0 of 2") >= 2


def test_the_post_ramp_fits_that_chase_a_straight_tail_are_as_the_docs_count_them():
    """validation/post_ramp_fit_check.py on paper2d gives the count docs/validation.md 0.8 quotes (a real
    re-analysis of the archive; nothing is written)."""
    script = os.path.join(VALIDATION, "post_ramp_fit_check.py")
    out = subprocess.run([sys.executable, script, "paper2d"], capture_output=True, text=True, check=True).stdout
    line = "paper2d: 160 converged fits; H > 10 H0 in 9, > 100 H0 in 8; largest H / H0 1.5e+05"
    assert line in out, out
    with open(os.path.join(REPO, "docs", "validation.md"), encoding="utf-8") as f:
        docs = f.read()
    assert "In 9 of paper2d's 160" in docs and "up to 1.5 × 10⁵ times" in docs
    bad = subprocess.run([sys.executable, script, "no-such-study"], capture_output=True, text=True)
    assert bad.returncode == 2 and "not a study folder" in bad.stderr and "Traceback" not in bad.stderr


def test_yield_margin_claims_come_from_the_regime_map():
    """validation/yield-margin/claims.txt is what its script prints from the regime map's and paper2d's archives
    (issue 30)."""
    script = os.path.join(VALIDATION, "yield_margin_claims.py")
    out = subprocess.run([sys.executable, script, os.path.join(VALIDATION, "regime"),
                          os.path.join(VALIDATION, "paper2d")], capture_output=True, text=True, check=True)
    with open(os.path.join(VALIDATION, "yield-margin", "claims.txt"), encoding="utf-8") as f:
        assert out.stdout == f.read()
    # the margin it compares with is the one of record (docs/regime.md)
    assert "fitted M 1.73 [1.70, 1.76], bootstrap [1.11, 2.51]" in out.stdout


def test_yield_margin_numbers_in_the_docs_are_the_claims():
    """docs/regime.md's section on the derived margin quotes validation/yield-margin/claims.txt."""
    with open(os.path.join(VALIDATION, "yield-margin", "claims.txt"), encoding="utf-8") as f:
        claims = f.read()
    with open(os.path.join(os.path.dirname(VALIDATION), "docs", "regime.md"), encoding="utf-8") as f:
        docs = " ".join(f.read().split("## The margin M derived from the bed's yield", 1)[1]
                        .split("\n## ", 1)[0].split())
    pairs = [("paper2d noring: 27 runs with a pivot (turned 10 degree, not too steadily); the pivot's height over "
              "the centre's: median -0.52, quartiles -1.00 to -0.06", ("| paper2d's No-ring | −0.52 | −1.00 to −0.06 | 27 |",)),
             ("paper2d ring: 26 runs with a pivot (turned 10 degree, not too steadily); the pivot's height over the "
              "centre's: median -0.24", ("| paper2d's Ring | −0.24 | | 26 |",)),
             ("regime noring: 23 runs with a pivot (turned 10 degree, not too steadily); the pivot's height over the "
              "centre's: median -0.11", ("| the map's flat bases | −0.11 | | 23 |",)),
             ("regime ring: 97 runs with a pivot (turned 10 degree, not too steadily); the pivot's height over the "
              "centre's: median -0.05, quartiles -0.24 to 0.13", ("| the map's footed shapes | −0.05 | −0.24 to 0.13 | 97 |",)),
             ("mu = Gamma_s 0.25 (K_p", ("Γ_s = 0.25",)), ("mu = contact friction 0.3 (K_p", ("contact friction 0.3",)),
             ("about the base (mu = Gamma_s): F 4.18 to 7.22 against the sides' margin 1.32 to 2.30; the sides hold 0 of "
              "25 cells", ("F is 4.18 to 7.22 against the sides' margin of 1.32 to 2.30", "hold none", "25 H/W = 1")),
             ("about the base (mu = contact friction): F 4.18 to 7.22 against the sides' margin 1.41 to 2.62",
              ("1.41 to 2.62 at μ = 0.3",)),
             ("the flat square at the median s 0.25: F 4.39; the sides (mu = Gamma_s) alone hold it up to 1.7 degree; "
              "they would need 6.0 times their moment to hold it at 10 degree",
              ("median s 0.25 has F 4.39", "up to 1.7°", "6.0 times their moment")),
             ("over Rankine's: 1.33; a square is unstable about its base (F > 1) up to s 0.91",
              ("1.33 times Rankine's at μ = 0.25", "up to s 0.91")),
             ("needed (mu = Gamma_s): median 0.19, range 0.14 to 0.23", ("median 0.19 (range 0.14 to 0.23)",)),
             ("with Gamma 0.75 (p 1e-05); with F minus the sides' margin 0.18 (p 0.4); with the base's share needed "
              "0.31 (p 0.1)", ("(Spearman 0.75)", "margin (0.18)", "needed (0.31)")),
             ("in the floating model's terms (mu = Gamma_s): median 1.22, range 1.06 to 1.86; without the sides' shear "
              "median 1.05, range 1.01 to 1.30", ("1.06 to 1.86 (median 1.22; 1.01 to 1.30 without",)),
             ("fitted M 1.73 [1.70, 1.76], bootstrap [1.11, 2.51]", ("1.73, bootstrap 1.11 to 2.51",)),
             ("84 /  44 % |  64 /  62 %  about the base with the sides' yield, mu = Gamma_s",
              ("84 / 44 % at H/W = 1 and 64 / 62 %",)),
             ("76 /  80 % |  66 /  90 %  the floating model, M 1.73", ("76 / 80 % and 66 / 90 %",)),
             ("84 /  44 % |  66 /  82 %  the floating model with M = 1", ("M = 1 gets 84 / 44 % and 66 / 82 %",))]
    assert_quoted(claims, docs, pairs)


def test_sink_prediction_numbers_in_the_docs_are_the_claims():
    """docs/validation.md 0.8 quotes validation/sink-prediction/claims.txt (each number beside its source line)."""
    with open(os.path.join(VALIDATION, "sink-prediction", "claims.txt"), encoding="utf-8") as f:
        claims = f.read()
    with open(os.path.join(os.path.dirname(VALIDATION), "docs", "validation.md"), encoding="utf-8") as f:
        # the section's text with its line breaks as spaces
        docs = " ".join(f.read().split("### 0.8 ", 1)[1].split("## The archives", 1)[0].split())
    pairs = [("runs with a p: 40 of 40; best p = 0 in 29", ("40 of 40",)),
             ("autocorrelation: median 0.38", ("median 0.38",)),
             ("Gamma <= 1: 35 with a p; interval holds all of [0, 1] (indifferent) in 31, leaves out p = 1 in 3, "
              "p = 0 in 1", ("31 of 35", "p = 1 in 3 and p = 0 in 1")),
             ("Gamma <= 1: 30 with a p; interval holds all of [0, 1] (indifferent) in 24", ("24 of 30",)),
             ("Gamma = 1.3: 5 with a p; interval holds all of [0, 1] (indifferent) in 5, leaves out p = 1 in 0, "
              "p = 0 in 0; best p = 0 in 4", ("5 of 5", "0 in 4 of 5")),
             ("runs with a p: 31 of 40", ("31 of 40",)),
             ("no p (8): fewer than 6 whole cycles", ("8 had fewer than 6",)),
             ("alpha 50.3 mm per unit Gamma, Gamma* 0.027, h_max 23.6 mm, c 1.66 1/s, n 0.01",
              ("50.3 mm", "0.027", "23.6 mm", "1.66 /s", "n 0.01")),
             ("inside (6 Gamma): |z| <= 2 in 3 of 6; final |error| below the baseline's in 2 of 6 (median 1.9 "
              "against 1.5 mm); curve rms below the baseline's in 2 of 6 (median 2.3 against 2.2 mm); curve rms "
              "over the seeds' scatter: median 1.22",
              ("3 of the 6", "2 of 6 (median 1.9 against 1.5 mm)", "2 of 6 (median 2.3 against 2.2 mm)",
               "median 1.22")),
             ("at the ends (2 Gamma): |z| <= 2 in 2 of 2; final |error| below the baseline's in 2 of 2 (median 0.8 "
              "against 2.6 mm)", ("2 of 2, median 0.8 against 2.6 mm",)),
             ("0.75      2/5               23.4          26.0        0.8    -2.7      -4.7", ("−2.7", "−4.7", "2 of 5")),
             ("1         4/5               23.9          26.7        1.0    -2.8      -5.8", ("−2.8", "−5.8")),
             ("0.5    5/5       23.1", ("23.1 mm at 0.5",)),
             ("1.3    5/5       23.3     2.30        54.1", ("54.1 mm/s",))]
    assert_quoted(claims, docs, pairs)


def _regime_prediction_table():
    """The frozen part-1 table of validation/regime-prediction/claims.txt: {(aspect, feet, Gamma): s / H per input}."""
    with open(os.path.join(VALIDATION, "regime-prediction", "claims.txt"), encoding="utf-8") as f:
        text = f.read()
    table = {}
    for line in text.split("\n1. ", 1)[1].split("\n2. ", 1)[0].splitlines()[2:]:
        aspect, feet, gamma, *regime, onset, final, predicted = line.split()
        left, right = (int(v) for v in feet.split(","))
        table[(float(aspect), (left, right), float(gamma))] = dict(
            regime=" ".join(regime), onset_immersion=float(onset), final_immersion=float(final),
            predicted_immersion=float(predicted))
    return text, table


def test_regime_prediction_scores_come_from_the_frozen_immersions():
    """Every score of the claims follows from its table, and two shapes' predictions are recomputed (issue 30)."""
    sys.path.insert(0, VALIDATION)
    import regime_prediction_claims as rp
    from sinktilt.analysis import predicted_immersion, regime_map
    text, table = _regime_prediction_table()
    study, summary = _open("regime", "study"), _open("regime")
    rows = regime_map.regime_table(study, summary)
    assert len(rows) == len(table) == 75
    for r in rows:
        frozen = table[(r["aspect"], r["feet"], r["gamma"])]
        height = rp.body_height(r)
        assert (r["regime"] or "-") == frozen["regime"]
        assert round(r["onset_immersion"] / height, 2) == frozen["onset_immersion"]
        # the frozen prediction, to the table's precision, stands in for the 75 fits
        r["predicted_immersion"] = frozen["predicted_immersion"] * height
    import io
    from contextlib import redirect_stdout
    out = io.StringIO()
    with redirect_stdout(out):
        rp.print_scores(rows, 0.25)
        rp.print_baselines(rows, 0.25)
    # the scores printed from the frozen predictions are the claims' (rounded inputs change no regime call here)
    assert out.getvalue() in text, out.getvalue()
    # two shapes' predictions recomputed from the archive: the flat square and the tall two-footed body
    predicted = predicted_immersion.predicted_immersions(study, summary, shapes=[(1.0, (0, 0)), (2.0, (2, 2))])
    assert len(predicted) == 10
    for (aspect, feet, gamma), value in predicted.items():
        height = rp.body_height(dict(aspect=aspect, feet=feet))
        assert round(value / height, 2) == table[(aspect, feet, gamma)]["predicted_immersion"], (aspect, feet, gamma)


def test_the_start_spread_of_a_prediction_the_data_fix_is_nil():
    """The flat square's held-out predictions: every start within 1 % of the best cost predicts the same s / H
    (to 0.005), and the best is the frozen table's value; the spread the docs quote for H/W = 2 is not there."""
    sys.path.insert(0, VALIDATION)
    import regime_prediction_claims as rp
    from sinktilt.analysis import predicted_immersion
    _, table = _regime_prediction_table()
    study, summary = _open("regime", "study"), _open("regime")
    spread = predicted_immersion.start_spread(study, summary, shapes=[(1.0, (0, 0))])
    assert len(spread) == 5
    height = rp.body_height(dict(aspect=1.0, feet=(0, 0)))
    for key, row in spread.items():
        assert row["low"] <= row["best"] <= row["high"] and row["near"] >= 1
        assert (row["high"] - row["low"]) / height < 0.005, key
        assert round(row["best"] / height, 2) == table[key]["predicted_immersion"], key


def test_regime_prediction_numbers_in_the_docs_are_the_claims():
    """docs/regime.md's section on the predicted immersion quotes validation/regime-prediction/claims.txt."""
    text, table = _regime_prediction_table()
    claims = " ".join(text.replace("/  ", "/ ").replace("  /", " /").split())
    with open(os.path.join(os.path.dirname(VALIDATION), "docs", "regime.md"), encoding="utf-8") as f:
        docs = " ".join(f.read().split("## The models fed with a predicted immersion", 1)[1].split("\n## ", 1)[0].split())
    pairs = [("input predicted_immersion φ = 0.54 [0.47, 0.60]; H/W = 1: 76 / 96 %; the others: 58 / 62 %", "58 / 62 %"),
             ("input final_immersion φ = 0.53 [0.46, 0.60]; H/W = 1: 76 / 96 %; the others: 58 / 60 %", "58 / 60 %"),
             ("input onset_immersion φ = 0.67 [0.33, 1.00]; H/W = 1: 76 / 88 %; the others: 58 / 58 %", "58 / 58 %"),
             ("input predicted_immersion M = 2.93 [2.93, 2.93]; H/W = 1: 76 / 84 %; the others: 60 / 84 %", "60 / 84 %"),
             ("input onset_immersion M = 1.73 [1.70, 1.76]; H/W = 1: 76 / 80 %; the others: 66 / 90 %", "66 / 90 %"),
             ("86 / 86 % a body topples when it floats unstable", "86 / 86 %"),
             ("92 / 92 % a body topples when it floats unstable at its immersion, at any Gamma (the floating "
              "diagnostic) [input onset_immersion]", "92 / 92 %")]
    for line, quoted in pairs:
        assert line in claims, line
        assert quoted in docs, quoted
    assert "M moves to 2.93" in docs
    tall = [v["predicted_immersion"] for (aspect, _, _), v in table.items() if aspect == 2.0]
    assert "%.2f–%.2f of the height" % (min(tall), max(tall)) in docs


def test_the_archive_matches_its_manifest():
    """validation/MANIFEST.sha256 lists every committed archive file with its SHA-256 (issue 29)."""
    sys.path.insert(0, VALIDATION)
    import manifest
    assert manifest.read_manifest(), "validation/MANIFEST.sha256 is missing: run validation/manifest.py --write"
    assert manifest.problems() == []


def test_no_archived_figure_is_a_placeholder():
    """Older archives committed one-panel notices ("no snapshot of a Ring run ...") as figures (issue 29); the
    present code lists such a figure in figures/not_drawn.json instead. validation/drop_placeholders.py removed the
    19 of them; a figure that says in its PNG that it misses data is one the present code still draws so."""
    sys.path.insert(0, VALIDATION)
    import drop_placeholders
    assert drop_placeholders.main(["--check"]) == 0


def test_the_archive_tracks_only_what_an_archive_keeps():
    """Future archives must not grow the pack by more than their run files and summaries (issue 29): git tracks
    under validation/ only run files, the study and its summary, the sweep and its journal, claims text, PNGs,
    reports, sweep files, scripts and the manifest (validation/manifest.py ARCHIVABLE); never snapshots/, PDFs,
    GIFs, beds, logs or parameter files, which `collect` and `figures` rebuild."""
    sys.path.insert(0, VALIDATION)
    import manifest
    tracked = subprocess.run(["git", "-C", VALIDATION, "ls-files", "-z", "--", "."], capture_output=True,
                             check=True).stdout.decode("utf-8").split("\0")
    assert manifest.unexpected([n for n in tracked if n]) == []
    # the rule can fail: each of what is rebuilt is refused, also one folder down
    rebuilt = ["quick/snapshots/0378f53fc28485d6.nc", "quick/figures/fig07_final_values.pdf",
               "quick/figures/animation.gif", "quick/beds/bed-0123.yade.bz2", "quick/logs/0378f53fc28485d6.log",
               "quick/runs/0378f53fc28485d6.json", "quick/runs/0378f53fc28485d6.h5.invalid", "quick/stages.json",
               "quick/jobs.table", "quick/extra/runs/0378f53fc28485d6.h5", "figure.pdf"]
    assert manifest.unexpected(rebuilt + ["quick/runs/0378f53fc28485d6.h5", "quick/study.nc"]) == rebuilt


def test_every_archived_store_file_carries_the_provenance_contract(tmp_path):
    """Every validation/*/study.nc and summary.nc: history, source, the paper's own title, no machine path (issue 29).

    validation/migrate_attrs.py brought the older archives there; its rewrite is checked on a copy to
    touch only the global attributes, and to change nothing when run again.
    """
    import json
    import netCDF4
    import shutil
    from results_schema import cf
    sys.path.insert(0, VALIDATION)
    import migrate_attrs
    files = migrate_attrs.archived_files()
    assert len(files) >= 50
    for path in files:
        with netCDF4.Dataset(path) as ds:
            attrs = {k: ds.getncattr(k) for k in ds.ncattrs()}
        assert attrs.get("history") and attrs.get("source") and attrs.get("references") == cf.REFERENCES, path
        assert attrs.get("Conventions") == cf.CONVENTIONS, path
        if "sweep" in attrs:
            assert not os.path.isabs(json.loads(attrs["sweep"])["source"] or ""), path
        assert migrate_attrs.wanted_attrs(attrs, "now") is None, path
    # the rewrite itself, on a copy of a file that lacks everything: only the global attributes change
    old = tmp_path / "study.nc"
    shutil.copy(os.path.join(VALIDATION, "sensitivity", "study.nc"), old)
    with netCDF4.Dataset(old, "a") as ds:
        for key in ("history", "source", "references"):
            ds.delncattr(key)
        sweep = json.loads(ds.getncattr("sweep"))
        ds.setncattr("sweep", json.dumps(dict(sweep, source="/home/someone/sinktilt/validation/sensitivity.toml")))
    with xr.open_dataset(old) as ds:
        before = ds.load()
    assert migrate_attrs.migrate(str(old), "2026-01-01T00:00:00Z") is True
    with xr.open_dataset(old) as ds:
        after = ds.load()
    assert set(after.variables) == set(before.variables)
    for name in before.variables:
        assert after[name].identical(before[name]), name
    assert json.loads(after.attrs["sweep"])["source"] == "validation/sensitivity.toml"
    assert after.attrs["history"].startswith("2026-01-01T00:00:00Z: validation/migrate_attrs.py")
    assert migrate_attrs.migrate(str(old), "2026-01-02T00:00:00Z") is False


def test_every_archived_store_file_is_in_the_present_encoding():
    """validation/migrate_format.py brought every archived file to the store's encoding (issue 29): each study
    and its summary merge, and the real CF checker finds no error in two of them."""
    import warnings
    sys.path.insert(0, VALIDATION)
    import migrate_format
    from tests.cf_checker import cfchecks
    files = migrate_format.archived_files()
    assert [p for p in files if migrate_format.migrate(p, "now", write=False)] == []
    for study_path in [p for p in files if p.endswith("study.nc")]:
        summary_path = os.path.join(os.path.dirname(study_path), "summary.nc")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            with xr.open_dataset(study_path) as study, xr.open_dataset(summary_path) as summary:
                xr.merge([study, summary], compat="no_conflicts", join="outer")
    for name in ("quick", "sensitivity"):
        for kind in ("study.nc", "summary.nc"):
            errors, warned, _ = cfchecks(os.path.join(VALIDATION, name, kind))
            assert errors == [], (name, kind, errors)
            assert all("(5): Possible incorrect declaration of a coordinate variable" in w for w in warned), warned


def _synthetic_run_length_study(rotation_of_t, duration=10.0, n_seeds=3):
    """A study.nc/summary.nc pair shaped as run-length's, every run turning in the plane by ``rotation_of_t``.

    ``rotation_of_t(t)`` (deg), or ``rotation_of_t(t, intruder, seed)``: the signed angle of the axis from
    vertical in the x-z plane, which may pass 180 (stored as the raw tilt 0-180 and the azimuth 0 or 180).
    The centre sinks below the local surface at 1 mm/s; the lowest point's immersion too.
    """
    import inspect
    t = np.round(np.arange(0.0, duration + 1e-9, 0.005), 6)
    seeds = list(range(1, n_seeds + 1))
    coords = dict(intruder=["noring", "ring"], gamma=[0.5, 0.75], seed=seeds, time=t)
    shape = (2, 2, n_seeds, t.size)
    per_run = len(inspect.signature(rotation_of_t).parameters) == 3
    phi = np.empty(shape)
    for i, intruder in enumerate(coords["intruder"]):
        for k, seed in enumerate(seeds):
            phi[i, :, k] = rotation_of_t(t, intruder, seed) if per_run else rotation_of_t(t)
    x, z = np.sin(np.radians(phi)), np.cos(np.radians(phi))
    tilt, azimuth = np.degrees(np.arccos(np.clip(z, -1, 1))), np.where(x >= 0, 0.0, 180.0)
    dims = ("intruder", "gamma", "seed", "time")
    sinking = np.broadcast_to(0.001 * t, shape).copy()
    study = xr.Dataset(dict(tilt=(dims, tilt), tilt_azimuth=(dims, azimuth), immersion=(dims, sinking),
                            surface_z=(dims, np.full(shape, 0.1)), center_z=(dims, 0.1 - sinking)), coords=coords)
    del coords["time"]
    cell = ("intruder", "gamma", "seed")
    rotation = np.abs(phi - phi[..., :1])
    passage = dict((what, np.where((rotation > deg).any(-1), t[np.argmax(rotation > deg, axis=-1)], np.nan))
                   for what, deg in (("tilt", 10.0), ("topple", 45.0)))
    summary = xr.Dataset(dict(included=(cell, np.ones(shape[:3], int)), record_end=(cell, np.full(shape[:3], duration)),
                              tilt_passage_time=(cell, passage["tilt"]),
                              topple_passage_time=(cell, passage["topple"])), coords=coords)
    return study, summary


def _validation_script(name):
    """The module ``validation/NAME.py``, imported with validation/ on the path only while importing."""
    import importlib
    sys.path.insert(0, VALIDATION)
    try:
        return importlib.import_module(name)
    finally:
        sys.path.remove(VALIDATION)


def _run_length_claims():
    return _validation_script("run_length_claims")


def test_run_length_measures_recover_a_known_rotation():
    """The run-length claims' slopes, plateau and largest rotations on a rotation of 3 deg/s up to 5 s, then flat."""
    rl = _run_length_claims()
    study, summary = _synthetic_run_length_study(lambda t: np.minimum(3.0 * t, 15.0))
    runs = rl.Runs(study, summary)
    assert list(runs.complete) == [0, 1, 2]
    np.testing.assert_allclose(runs.r_end, 15.0)
    np.testing.assert_allclose(runs.r_five, 15.0)
    np.testing.assert_allclose(runs.slopes(runs.rotation, (1.0, 3.0)), 3.0, atol=1e-9)
    np.testing.assert_allclose(runs.slopes(runs.rotation, rl.LATE), 0.0, atol=1e-9)
    np.testing.assert_allclose(runs.slopes(runs.centre_depth_mm, rl.LATE), 1.0, atol=1e-9)  # 1 mm/s
    level, when = rl.plateau(runs)
    np.testing.assert_allclose(level, 15.0)
    # within 3 deg of 15 from the cycle that starts when 3 t passes 12 deg: t = 4 s
    np.testing.assert_allclose(when, 4.0, atol=0.2)
    text = rl.claims(study, summary)
    assert "INTERIM" in text and "3 of the design's 9 seeds" in text
    # 3 seeds cannot show a slope below 1 deg/s (the smallest one-sided exact p is 1/8): no duration yet
    assert "the duration by this rule: none within 10 s" in text
    # 9 seeds can: the slopes over [T - 2, T] are 0 from T = 7 on
    text = rl.claims(*_synthetic_run_length_study(lambda t: np.minimum(3.0 * t, 15.0), n_seeds=9))
    assert "INTERIM" not in text and "the duration by this rule: 7 s" in text
    assert "L2n noring still sinking over 6-10 s: S_s > 0 (one-sided Wilcoxon): p = 0.002, Holm 0.012 -> " \
           "supported; median +1.000 mm/s" in text


def test_run_length_measures_see_a_rotation_that_keeps_growing():
    """A rotation growing 2 deg/s to the end is never called stopped, and never has a plateau time."""
    rl = _run_length_claims()
    study, summary = _synthetic_run_length_study(lambda t: 2.0 * t, n_seeds=9)
    level, when = rl.plateau(rl.Runs(study, summary))
    assert np.isinf(when).all()
    text = rl.claims(study, summary)
    assert "L1n noring still turning over 6-10 s: S_theta > 0 (one-sided Wilcoxon): p = 0.002, Holm 0.012 -> " \
           "supported" in text
    assert "the duration by this rule: none within 10 s (no T from which every later window is stopped); " \
           "the later tests run 10 s" in text


def test_run_length_a_falling_rotation_is_not_steady():
    """Turning back at 2 deg/s over 3-10 s: not steady, not stopped at any T, no plateau (the referee's M2)."""
    rl = _run_length_claims()
    study, summary = _synthetic_run_length_study(lambda t: np.where(t < 3.0, 10.0 * t, 30.0 - 2.0 * (t - 3.0)),
                                                 n_seeds=9)
    level, when = rl.plateau(rl.Runs(study, summary))
    assert np.isinf(when).all()
    text = rl.claims(study, summary)
    assert "not called steady (|S_theta| not shown below 1 deg/s" in text and "steady by 6 s" not in text
    assert "-> stopped" not in text and "the duration by this rule: none within 10 s" in text


def test_run_length_a_quiet_spell_does_not_set_the_duration():
    """Flat over 2-5 s, then turning 3 deg/s: no T is chosen, though the 2-s windows up to 5 s are still (M3)."""
    rl = _run_length_claims()
    text = rl.claims(*_synthetic_run_length_study(
        lambda t: np.where(t < 2.0, 5.0 * t, np.where(t < 5.0, 10.0, 10.0 + 3.0 * (t - 5.0))), n_seeds=9))
    assert "T =  4 s (slope over 2-4 s)" in text and "-> stopped" in text.split("T =  4 s", 1)[1].split("\n")[0]
    assert "the duration by this rule: none within 10 s" in text


def test_run_length_a_last_cycle_outside_the_band_is_censored():
    """A jump of 6 deg in the last cycle: the plateau is censored, not an IndexError (M1)."""
    rl = _run_length_claims()
    study, summary = _synthetic_run_length_study(lambda t: np.where(t < 9.8, 5.0, 11.0))
    level, when = rl.plateau(rl.Runs(study, summary))
    assert np.isinf(when).all()
    rl.claims(study, summary)


def test_run_length_l4_counts_only_the_ring_toppling_more():
    """Only the No-ring topples: McNemar is significant, but L4 is refuted, not supported (M4); a body rolling
    past 180 deg keeps counting (the rotation unwrapped in the plane)."""
    rl = _run_length_claims()

    def angle(t, intruder, seed):
        return np.minimum(40.0 * t, 200.0) if intruder == "noring" else np.minimum(1.0 * t, 5.0)
    study, summary = _synthetic_run_length_study(angle, n_seeds=9)
    runs = rl.Runs(study, summary)
    np.testing.assert_allclose(runs.r_end[0], 200.0)
    text = rl.claims(study, summary)
    l4 = [line for line in text.splitlines() if line.strip().startswith("L4 ")][0]
    assert "not shown (the discordant pairs favour the No-ring: refuted)" in l4 and "No-ring only 18" in l4
    assert "18 runs turned past 135 deg" in text


def test_run_length_stop_and_window_are_the_preregistered_ones():
    """Every study's final_rotation_rate and report use run-length's 1 deg/s stop and 2 s trend window
    (sinktilt.analysis.final): the claims script's, which must stay hypotheses.md's numbers."""
    from sinktilt.analysis import final
    rl = _run_length_claims()
    assert rl.STOPPED_DEG_PER_S == final.STOPPED_ROTATION_RATE == 1.0
    assert rl.TREND_WINDOW == final.ROTATION_RATE_WINDOW == 2.0
    with open(os.path.join(VALIDATION, "run-length", "hypotheses.md"), encoding="utf-8") as f:
        text = " ".join(f.read().split())
    assert "shown below 1°/s" in text and "over [T − 2 s, T]" in text


def test_final_rotation_rate_is_run_lengths_slope_at_its_end():
    """The archived run-length study analysed now: each run's final_rotation_rate is the claims' slope
    over 8-10 s (the duration's last window), to the bit: one rule, not two."""
    from sinktilt.analysis.pipeline import analyze_study
    rl = _run_length_claims()
    study, summary = rl.load(os.path.join(VALIDATION, "run-length"))
    runs = rl.Runs(study, summary)
    again = analyze_study(study)["final_rotation_rate"].transpose("intruder", "gamma", "seed")
    expected = runs.slopes(runs.rotation, (10.0 - rl.TREND_WINDOW, 10.0))
    np.testing.assert_array_equal(again.sel(intruder=list(rl.INTRUDERS)).values, expected)
    assert np.isfinite(expected).all()


def _printed_and_preregistered(script, study):
    """(what validation/SCRIPT prints, validation/STUDY/hypotheses.md with its whitespace collapsed)."""
    done = subprocess.run([sys.executable, os.path.join(VALIDATION, script)], capture_output=True, text=True, cwd=REPO)
    assert done.returncode == 0, done.stderr
    with open(os.path.join(VALIDATION, study, "hypotheses.md"), encoding="utf-8") as f:
        return done.stdout, " ".join(f.read().split())


def test_run_length_hypotheses_quote_its_power_script():
    """validation/run-length/hypotheses.md's seeds and powers are what run_length_power.py prints."""
    printed, text = _printed_and_preregistered("run_length_power.py", "run-length")
    assert "Gamma 0.5: +36.1, Gamma 0.75: +35.7" in printed and "(+36.1° and +35.7°" in text
    assert "median +0.66, sd 2.13 deg/s" in printed and "median +0.66°/s, sd 2.13°/s" in text
    assert "Wilcoxon 9.0 seeds" in printed and "9.0 for the Wilcoxon" in text
    assert "seeds: 9 (" in printed and "**9 seeds**" in text
    for intruder, quoted in (("noring", "0.82 at alpha 0.05, 0.37 at Holm's first step alpha/6"),
                             ("ring  ", "0.95 at alpha 0.05, 0.66 at Holm's first step alpha/6")):
        assert [line for line in printed.splitlines() if line.startswith(intruder + " simulated") and quoted in line]
    assert "L1n has power 0.82 at α = 0.05 and 0.37 at Holm's first step α/6; L1r 0.95 and 0.66" in text


def test_the_readme_quotes_base_roughness_claims():
    """The README's paragraph on issue 26's test 1 quotes validation/base-roughness/claims.txt (each number
    beside the claims line it comes from)."""
    with open(os.path.join(BASE_ROUGHNESS, "claims.txt"), encoding="utf-8") as f:
        claims = f.read()
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        readme = " ".join(f.read().split("**The flat base's roughness is not why it tilts**", 1)[1]
                          .split("`docs/validation.md` has each", 1)[0].split())
    assert "8 of the design's 8 seeds complete" in claims and "8 seeds" in readme
    pairs = [("p = 0.73, Holm 1 -> not shown; median -1.9 deg", ("−1.9°", "p = 0.73")),
             ("upright on smooth only 2, on rough only 2, both 0, neither 28", ("upright in 2 of the 32",)),
             ("Gamma 0.3  smooth: upright 2 of 8", ("upright in 2, 0 and 0 of 8 seeds",)),
             ("Gamma 0.5  smooth: upright 0 of 8", ("upright in 2, 0 and 0 of 8 seeds",)),
             ("Gamma 0.75 smooth: upright 0 of 8", ("upright in 2, 0 and 0 of 8 seeds",)),
             ("p = 1.1e-05, Holm 6.6e-05 -> supported; Ring only 21, No-ring only 1", ("21 pairs against 1",
                                                                                       "p = 1.1 × 10⁻⁵"))]
    assert_quoted(claims, readme, pairs)


def test_the_readme_quotes_run_length_claims():
    """The README's paragraph on issue 26's test 2 quotes validation/run-length/claims.txt (each number beside
    the claims line it comes from)."""
    with open(os.path.join(VALIDATION, "run-length", "claims.txt"), encoding="utf-8") as f:
        claims = f.read()
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        readme = " ".join(f.read().split("**Nor is the run length**", 1)[1].split("`docs/validation.md` has each", 1)[0]
                          .split())
    assert "9 of the design's 9 seeds complete" in claims and "9 seeds" in readme
    pairs = [("noring: 0 of 18 runs change class", ("No run changes class between 5 and 10 s",)),
             ("ring  : 0 of 18 runs change class", ("No run changes class between 5 and 10 s",)),
             ("Gamma 0.5 : upright 0 of 9", ("upright in 0 of 9 seeds at each Γ",)),
             ("Gamma 0.75: upright 0 of 9", ("upright in 0 of 9 seeds at each Γ",)),
             ("-> refuted", ("refuted again",)),
             ("Holm 0.041 -> supported; median +1.60 deg/s, Hodges-Lehmann +1.40 deg/s", ("+1.40°/s, Holm 0.041",)),
             ("Holm 0.016 -> supported; median +0.434 mm/s, Hodges-Lehmann +0.370 mm/s", ("+0.370 mm/s",
                                                                                          "Holm 0.016")),
             ("none within 10 s", ("no window is shown stopped", "run 10 s")),
             ("Holm 0.0098 -> supported; median +30.4 deg", ("+30.4°, Holm 0.0098",)),
             ("Ring only 13, No-ring only 0", ("13 (seed, Γ) pairs", "0 the other way"))]
    assert_quoted(claims, readme, pairs)


def test_run_length_numbers_in_the_docs_are_the_claims():
    """docs/validation.md 0.10 quotes validation/run-length/claims.txt (each number beside its source line)."""
    with open(os.path.join(VALIDATION, "run-length", "claims.txt"), encoding="utf-8") as f:
        claims = f.read()
    with open(os.path.join(REPO, "docs", "validation.md"), encoding="utf-8") as f:
        docs = " ".join(f.read().split("### 0.10 ", 1)[1].split("## 7. ", 1)[0].split())
    pairs = [("p = 0.027, Holm 0.055 -> not shown", ("0.027 (0.055)", "**refuted** (claims.txt: \"not shown\")")),
             ("p = 0.85", ("(p = 0.85)",)), ("median +0.72 deg/s, Hodges-Lehmann +0.58 deg/s", ("+0.72°/s", "+0.58°/s")),
             ("p = 0.014, Holm 0.041 -> supported; median +1.60 deg/s, Hodges-Lehmann +1.40 deg/s",
              ("0.014 (0.041)", "+1.60°/s", "+1.40°/s")),
             ("p = 0.25, Holm 0.25 -> not shown; median +0.172 mm/s, Hodges-Lehmann +0.087 mm/s",
              ("0.25 (0.25)", "+0.172 mm/s", "+0.087 mm/s")),
             ("p = 0.0039, Holm 0.016 -> supported; median +0.434 mm/s, Hodges-Lehmann +0.370 mm/s",
              ("0.0039 (0.016)", "+0.434 mm/s", "+0.370 mm/s")),
             ("p = 0.002, Holm 0.0098 -> supported; median +30.4 deg, Hodges-Lehmann +32.2 deg",
              ("0.002 (0.0098)", "+30.4°", "+32.2°")),
             ("p = 2.4e-04, Holm 0.0015 -> supported; Ring only 13, No-ring only 0, both 5, neither 0",
              ("2.4 × 10⁻⁴ (0.0015)", "Ring only 13, No-ring only 0, both 5, neither 0")),
             ("noring |slope| seed median 1.95 deg/s (Gamma medians 0.81/2.91)", ("1.95°/s", "No-ring 0.81 and 2.91°/s")),
             ("ring |slope| seed median 2.34 deg/s (Gamma medians 0.83/3.85)", ("2.34°/s", "Ring 0.83 and 3.85°/s")),
             ("late median |S_theta| noring 1.03, ring 1.66 deg/s", ("No-ring 1.03, Ring 1.66°/s",)),
             ("noring Gamma 0.5 : 6 of 9 settle, plateau median 12.2 deg, time median 6.2 s", ("6 of 9", "12.2°")),
             ("ring   Gamma 0.5 : 7 of 9 settle, plateau median 53.5 deg", ("7 of 9", "53.5°")),
             ("the 7 still moving end at a median 29.4 deg", ("29.4°",)),
             ("the 7 still moving end at a median 73.4 deg", ("73.4°",)),
             ("events 18 vs 18 of 18, p = 2.1e-04", ("2.1 × 10⁻⁴",)),
             ("events 18 vs 5 of 18, p = 3.5e-07", ("3.5 × 10⁻⁷", "5 of 18 No-ring runs")),
             ("median +4.1 deg, p = 0.38, Holm 0.77", ()), ("tilt 46.8", ("46.8°",))]
    assert_quoted(claims, docs, pairs)
    # the smallest p of the stopped test over the windows, and the R(10 s) ranges, from the claims' own lines
    import re
    below = [float(p) for p in re.findall(r"below 1: p = ([0-9.]+)", claims)]
    assert min(below) == 0.92 and "the smallest one-sided p is 0.92" in docs
    ranges = {}
    for line in claims.splitlines():
        m = re.match(r"\s*(noring|ring)\s+Gamma ([0-9.]+)\s+R\(10 s\)\s+(.*)", line)
        if m:
            ranges[m.group(1), m.group(2)] = [float(v) for v in m.group(3).split()]
    noring = ranges["noring", "0.5"] + ranges["noring", "0.75"]
    assert "%.1f° to %.1f°" % (min(noring), max(noring)) in docs
    for gamma in ("0.5", "0.75"):
        assert "%.1f–%.1f°" % (min(ranges["ring", gamma]), max(ranges["ring", gamma])) in docs


def test_base_roughness_numbers_in_the_docs_are_the_claims():
    """docs/validation.md 0.7 quotes validation/base-roughness/claims.txt (each number beside its source line)."""
    with open(os.path.join(BASE_ROUGHNESS, "claims.txt"), encoding="utf-8") as f:
        claims = f.read()
    with open(os.path.join(REPO, "docs", "validation.md"), encoding="utf-8") as f:
        docs = " ".join(f.read().split("### 0.7 ", 1)[1].split("### 0.8 ", 1)[0].split())
    pairs = [("median -1.9 deg, Hodges-Lehmann -1.7 deg, n = 8", ("−1.9°", "−1.7°", "p = 0.73")),
             ("Gamma 0.5 : median +10.6 deg", ("+10.6°",)), ("Gamma 1   : median -24.7 deg", ("24.7° more",)),
             ("p = 0.0039, Holm 0.02 -> supported; median +30.1 deg, Hodges-Lehmann +28.7 deg",
              ("30.1°", "28.7°", "p = 0.0039")),
             ("Ring only 21, No-ring only 1, both 5, neither 5", ("21 (seed, Γ) pairs", "(both 5, neither 5)")),
             ("H4 Ring R, rough - smooth, seed means (two-sided Wilcoxon): p = 0.38", ("p = 0.38",)),
             ("median -0.36 mm", ("−0.36 mm",)), ("Gamma 0.3  smooth: upright 2 of 8", ("2, 0 and 0",)),
             ("smooth: Ring vs No-ring, stratified by seed: events 26 vs 6 of 32, p = 5.6e-07", ("5.6 × 10⁻⁷",))]
    assert_quoted(claims, docs, pairs)


# ------------------------------------------------ side-walls: issue 26's test 3, pre-registered
def test_side_walls_design_is_what_its_pre_registration_and_power_calculation_say():
    """validation/side-walls: the sweep's arms and seeds, the hypotheses' numbers from side_walls_power.py."""
    from orchestrator.sweep_spec import load_sweep_file
    printed, text = _printed_and_preregistered("side_walls_power.py", "side-walls")
    assert "seeds: 6 per arm" in printed and "**6 seeds per arm**, the issue's floor" in text
    assert "8.0, 10.5, 36.9; sd 16.0 deg (95 % interval 8-101 from 3 seeds)" in printed
    assert "8.0, 10.5 and 36.9° (sd 16.0°, whose 95 % interval from 3 seeds is 8–101°)" in text
    assert "a reduction of 15 deg (d = 0.94): 15.5 seeds per arm for power 0.8 (Mann-Whitney); power with 6 " \
           "seeds: 0.43" in printed and "power 0.43 for a reduction of 15°" in text
    assert "upright (L < 10 deg) at Gamma 0.6: 1 of 4 seeds" in printed and "in 1 of 3d-wide's 4 seeds" in text
    assert "walled 1 of 6 upright; periodic upright k of 6, one-sided Fisher p: 0: 1.0000, 1: 0.7727, 2: 0.5000, " \
           "3: 0.2727, 4: 0.1212, 5: 0.0400, 6: 0.0076" in printed and "p = 0.040, 6 of 6 p = 0.0076" in text
    assert "seed 2 14.8 (+8.0, -12.7)" in printed and "seed 4 42.7 (+32.7, -33.7)" in printed
    assert "+8.0°, −12.7° and +32.7°, −33.7°" in text
    records = [r.params for r in load_sweep_file(os.path.join(VALIDATION, "side-walls.toml")).records]
    periodic = [r for r in records if r["geometry"] == P.PERIODIC_Y and r["intruder"] == "noring"]
    walled = [r for r in records if r["geometry"] == "3d"]
    assert sorted({r["seed"] for r in periodic}) == [1, 2, 3, 4, 5, 6] and len(periodic) == 12
    # the check (seed 1 at 0.6) failed (session 20), so as pre-registered the walled arm is every seed at
    # both Gamma on model 4, and 3d-wide's runs are not used
    assert sorted((r["seed"], r["gamma"]) for r in walled) == [(s, g) for s in range(1, 7) for g in (0.3, 0.6)]
    noring = [r for r in records if r["intruder"] == "noring"]
    assert len(noring) == 24 and {r["intruder_surface"] for r in records} == {"rough"}
    # the secondary Ring: periodic, Gamma 0.6, seeds 1-3
    assert sorted((r["geometry"], r["gamma"], r["seed"]) for r in records if r["intruder"] == "ring") == [
        (P.PERIODIC_Y, 0.6, s) for s in (1, 2, 3)]
    # one change between the arms: the geometry
    strip = ("geometry", "seed", "gamma")
    records = noring
    assert len({tuple((k, v) for k, v in r.items() if k not in strip) for r in records}) == 1


def test_side_walls_lean_cancels_a_symmetric_rocking():
    """L of a body leaning 5 deg in the shaking plane while rocking +-15 deg each cycle is 5 deg, R 20."""
    from sinktilt.analysis.lean import last_cycle_lean, lean_trend
    freq = 5.0  # 3d-wide's and side-walls' shaking
    t = np.arange(0.0, 3.0 + 1e-9, 0.005)  # 3d-wide's record: 5 ms
    phi = 5.0 + 15.0 * np.sin(2 * np.pi * freq * t)  # the axis' angle in the x-z plane (deg)
    tilt, azimuth = np.abs(phi), np.where(phi >= 0, 0.0, 180.0)
    total, along_x, along_y = last_cycle_lean(t, tilt, azimuth, freq)
    assert total == pytest.approx(5.0, abs=0.05) and along_x == pytest.approx(5.0, abs=0.05)
    assert along_y == pytest.approx(0.0, abs=1e-9) and tilt.max() == pytest.approx(20.0, abs=0.05)
    # leaning towards +y instead, growing by 2 deg/s: L_y carries it, the trend over 2-3 s is 2 deg/s
    growing = 5.0 + 2.0 * t
    total, along_x, along_y = last_cycle_lean(t, growing, np.full_like(t, 90.0), freq)
    assert along_y == pytest.approx(total, rel=1e-6) and abs(along_x) < 1e-6
    assert total == pytest.approx(5.0 + 2.0 * 2.9, abs=0.01)  # the mean over the last cycle, 2.8-3.0 s
    assert lean_trend(t, growing, np.full_like(t, 90.0), freq, (2.0, 3.0)) == pytest.approx(2.0, rel=0.01)
    # a record shorter than a cycle has no lean
    assert np.isnan(last_cycle_lean(t[:10], tilt[:10], azimuth[:10], freq)[0])


def _side_walls_claims():
    return _validation_script("side_walls_claims")


def _side_walls_datasets(lean, gammas, seeds, geometries, included, rocking=0.0):
    """A study.nc/summary.nc pair shaped as side-walls' (``geometries`` on a variant) or 3d-wide's (one, scalar).

    ``lean(geometry, intruder, gamma, seed)`` gives (L_x, L_y) in deg, held over the whole 3 s; the axis also
    rocks by ``rocking`` deg in the shaking plane at the 5 Hz of the shaking, which whole-cycle means cancel.
    ``included(geometry, intruder, gamma, seed)`` says whether the run is analysed.  R is the largest tilt, the
    immersion 10 mm + L/10, the surface slip ratio 0.1 at Gamma 0.3 and 0.5 at 0.6.
    """
    freq = 5.0
    t = np.round(np.arange(0.0, 3.0 + 1e-9, 0.005), 6)
    intruders = ["noring", "ring"]
    variant = len(geometries) > 1
    shape = (2, len(gammas), len(seeds)) + ((len(geometries),) if variant else ())
    series = dict((n, np.full(shape + (t.size,), np.nan)) for n in ("tilt", "tilt_azimuth", "immersion"))
    run = dict((n, np.full(shape, np.nan)) for n in ("included", "max_rotation", "final_immersion",
                                                      "surface_slip_ratio", "tilt_passage_time",
                                                      "topple_passage_time", "record_end", "bed_packing_fraction",
                                                      "intruder_mass"))
    for idx in np.ndindex(*shape):
        geometry = geometries[idx[3]] if variant else geometries[0]
        cell = (geometry, intruders[idx[0]], gammas[idx[1]], seeds[idx[2]])
        run["included"][idx] = int(included(*cell))
        if not run["included"][idx]:
            continue
        lx, ly = lean(*cell)
        phi_x = np.radians(lx + rocking * np.sin(2 * np.pi * freq * t))
        axis = np.array([np.tan(phi_x), np.full(t.shape, np.tan(np.radians(ly))), np.ones(t.shape)])
        axis /= np.linalg.norm(axis, axis=0)
        tilt = np.degrees(np.arccos(axis[2]))
        series["tilt"][idx] = tilt
        series["tilt_azimuth"][idx] = np.degrees(np.arctan2(axis[1], axis[0]))
        total = np.degrees(np.arctan(np.hypot(np.tan(np.radians(lx)), np.tan(np.radians(ly)))))
        series["immersion"][idx] = (10.0 + total / 10.0) * 1e-3
        run["max_rotation"][idx] = tilt.max()
        run["final_immersion"][idx] = (10.0 + total / 10.0) * 1e-3
        run["surface_slip_ratio"][idx] = 0.1 if cell[2] == 0.3 else 0.5
        for name, deg in (("tilt_passage_time", 10.0), ("topple_passage_time", 45.0)):
            run[name][idx] = t[np.argmax(tilt > deg)] if (tilt > deg).any() else np.nan
        run["record_end"][idx] = t[-1]
        run["bed_packing_fraction"][idx] = 0.556 if geometry == "3d" else 0.567
        run["intruder_mass"][idx] = 0.015
    dims = ("intruder", "gamma", "seed") + (("variant",) if variant else ())
    coords = dict(intruder=intruders, gamma=list(gammas), seed=list(seeds), freq=freq)
    if variant:
        coords["variant"] = ["geometry=%s" % g for g in geometries]
        coords["geometry"] = ("variant", list(geometries))
    else:
        coords["geometry"] = geometries[0]
    study = xr.Dataset(dict([(n, (dims + ("time",), v)) for n, v in series.items()]
                            + [(n, (dims, run[n])) for n in ("bed_packing_fraction", "intruder_mass")]),
                       coords=dict(coords, time=t))
    summary = xr.Dataset(dict((n, (dims, run[n].astype(int) if n == "included" else run[n]))
                              for n in run if n not in ("bed_packing_fraction", "intruder_mass")), coords=coords)
    return study, summary


def _side_walls_sources(walled, periodic, periodic_gammas=(0.3, 0.6), rocking=0.0):
    """(campaign, archive) Sources of a synthetic side-walls campaign and 3d-wide archive.

    ``walled(seed)``, ``periodic(seed)``: the No-ring's (L_x, L_y) in deg at both Gamma; the Rings lean 60 deg.
    The campaign has every run of side-walls.toml (the periodic No-ring only at ``periodic_gammas``), and the
    check's; the archive 3d-wide's runs at Gamma 0.3 (seeds 1-3), 0.6 (seeds 1-4) and 1.2 (seeds 1-3).
    """
    sw = _side_walls_claims()

    def lean(geometry, intruder, gamma, seed):
        if intruder == "ring":
            return (60.0, 0.0)
        return walled(seed) if geometry == "3d" else periodic(seed)

    def in_campaign(geometry, intruder, gamma, seed):
        if geometry == P.PERIODIC_Y:
            return gamma in periodic_gammas if intruder == "noring" else gamma == 0.6 and seed <= 3
        return intruder == "noring" and ((gamma, seed) not in sw.ARCHIVE_CELLS or (gamma, seed) == (0.6, 1))

    def in_archive(geometry, intruder, gamma, seed):
        return (gamma, seed) in sw.ARCHIVE_CELLS or (gamma == 1.2 and seed <= 3)

    campaign = _side_walls_datasets(lean, (0.3, 0.6), sw.SEEDS, ("3d", P.PERIODIC_Y), in_campaign, rocking)
    archive = _side_walls_datasets(lean, (0.3, 0.6, 1.2), (1, 2, 3, 4), ("3d",), in_archive, rocking)
    return sw.Source("synthetic side-walls", *campaign), sw.Source("synthetic 3d-wide", *archive)


def _side_walls_line(text, start):
    lines = [line for line in text.splitlines() if line.strip().startswith(start)]
    assert len(lines) == 1, (start, lines)
    return lines[0]


def test_side_walls_claims_find_a_walled_lean_of_25_deg():
    """The walled No-ring leaning 25 deg (split between x and y), the periodic upright at 3 deg, both rocking
    +-15 deg in the shaking plane: L recovers each lean, W1 and W2 are both at their smallest p (1/C(12,6)),
    Holm over two doubles it, both supported, the criterion met, nothing interim."""
    sw = _side_walls_claims()
    campaign, archive = _side_walls_sources(lambda s: (20.0 + 0.3 * s, 15.0), lambda s: (3.0 + 0.2 * s, 0.5),
                                            rocking=15.0)
    walled, periodic, ring, walled_ring = sw.build_arms(campaign, archive, sw.Check(sw.CHECK_PASSED, ["synthetic"]))
    assert list(walled.complete) == list(periodic.complete) == list(range(6))
    np.testing.assert_allclose(walled.lean_x, 20.0 + 0.3 * np.array(sw.SEEDS)[None, :] + 0 * walled.lean, atol=0.05)
    np.testing.assert_allclose(walled.lean_y, 15.0, atol=0.05)
    assert np.all((walled.lean > 24.0) & (walled.lean < 27.0)) and np.all(periodic.lean < 5.0)
    # R counts the rocking, L does not: the upright periodic body passes 10 deg by R
    assert np.all(periodic.max_rotation > 15.0)
    # seeds 1-3 and 4 at 0.6 come from the archive when the check passed, the rest from the campaign
    assert walled.source[0, 0] == "synthetic 3d-wide" and walled.source[0, 3] == "synthetic side-walls"
    assert walled.source[1, 3] == "synthetic 3d-wide" and walled.source[1, 5] == "synthetic side-walls"
    tests = sw.primary_tests(walled, periodic)
    smallest = 1.0 / 924.0  # C(12, 6): every periodic seed below every walled one; 6 of 6 upright against 0 of 6
    assert len(tests) == 2 and [t.pvalue for t in tests] == pytest.approx([smallest, smallest], rel=1e-9)
    text = sw.claims(campaign, archive, sw.Check(sw.CHECK_PASSED, ["synthetic"]))
    assert "INTERIM" not in text and "Holm over 2, alpha 0.05" in text
    w1 = _side_walls_line(text, "W1 seed means of L")
    assert "p = 0.0011, Holm 0.0022 -> supported" in w1 and "periodic 6 vs walled 6 seeds" in w1
    shift = float(w1.split("Hodges-Lehmann shift ")[1].split()[0])
    assert -23.5 < shift < -21.0
    assert "p = 0.0011, Holm 0.0022 -> supported" in _side_walls_line(text, "W2 upright")
    assert "upright: periodic 6 of 6, walled 0 of 6" in text
    assert "Holm within the secondary family of 9" in text
    assert "toppled: periodic 0 of 6, walled 0 of 6" in text
    assert "-> met\n" in text and "W1 and the criterion hold" in text
    assert "periodic Ring: L 60.0 60.0 60.0 deg" in text and "toppled 3 of 3 (seeds 1,2,3)" in text


def test_side_walls_claims_the_null_is_not_shown():
    """Both arms leaning 12-18 deg, interleaved seed by seed: W1 and W2 are refuted by the pre-registered rule
    (not shown), and the decision is "W1 not shown"; the experiment's criterion is refuted."""
    sw = _side_walls_claims()
    campaign, archive = _side_walls_sources(lambda s: (12.0 + s, 0.0), lambda s: (12.5 + s, 0.0))
    text = sw.claims(campaign, archive, sw.Check(sw.CHECK_PASSED, ["synthetic"]))
    assert "INTERIM" not in text
    for start in ("W1 seed means of L", "W2 upright"):
        line = _side_walls_line(text, start)
        assert "-> refuted by the pre-registered rule (Holm p >= 0.05): not shown" in line, line
        assert float(line.split("p = ")[1].split(",")[0]) > 0.5
    assert "upright: periodic 0 of 6, walled 0 of 6" in text
    assert "-> refuted\n" in text and "W1 not shown: the side walls are not shown to matter" in text


def test_side_walls_claims_holm_keeps_a_family_of_two():
    """With the periodic arm done at Gamma 0.6 only, W1 has no p: it counts as 1, so W2's smallest p is still
    doubled (0.0022), not left alone as in a family of one; the whole is interim."""
    sw = _side_walls_claims()
    campaign, archive = _side_walls_sources(lambda s: (25.0 + 0.3 * s, 0.0), lambda s: (3.0, 0.0),
                                            periodic_gammas=(0.6,))
    text = sw.claims(campaign, archive, sw.Check(sw.CHECK_PASSED, ["synthetic"]))
    assert "periodic 0 of 6 (seeds none): INTERIM" in text
    assert "p = n/a, Holm 1 -> INTERIM" in _side_walls_line(text, "W1 seed means of L")
    assert "p = 0.0011, Holm 0.0022 -> INTERIM" in _side_walls_line(text, "W2 upright")
    assert "Holm over 2" in text


def test_side_walls_claims_say_when_an_arm_or_the_study_is_missing(tmp_path):
    """No side-walls study yet: the claims say so, run on the walled arm alone (3d-wide's seeds 1-4, the
    numbers hypotheses.md quotes), interim, without a traceback; a failed check drops 3d-wide's runs."""
    sw = _side_walls_claims()
    absent = str(tmp_path / "side-walls")
    out = subprocess.run([sys.executable, os.path.join(VALIDATION, "side_walls_claims.py"), absent],
                         capture_output=True, text=True, cwd=str(tmp_path))
    assert out.returncode == 0 and out.stderr == "", out.stderr
    text = out.stdout
    assert "does not exist yet (no run of it has been made)" in text and "The bit-identity check (PENDING)" in text
    assert "walled 3 of 6 (seeds 1,2,3), periodic 0 of 6 (seeds none): INTERIM" in text
    assert "periodic No-ring: no runs; periodic Ring: no runs" in text
    # 3d-wide's walled No-ring as side_walls_power.py and hypotheses.md give it
    assert "walled   seed means of L over Gamma 0.3/0.6: seed 1 8.0, seed 2 10.5, seed 3 36.9" in text
    assert "upright: periodic 0 of 0, walled 1 of 4" in text and "INTERIM: nothing decided" in text
    # the campaign present but the check failed: the walled arm is the campaign's runs only
    campaign, archive = _side_walls_sources(lambda s: (25.0, 0.0), lambda s: (3.0, 0.0))
    walled = sw.build_arms(campaign, archive, sw.Check(sw.CHECK_FAILED, ["synthetic"]))[0]
    assert set(walled.source.ravel()) <= {"synthetic side-walls", ""} and list(walled.complete) == [4, 5]
    text = sw.claims(campaign, archive, sw.Check(sw.CHECK_FAILED, ["synthetic"]))
    assert "the walled arm is rerun on model 4 for all 6 seeds; 3d-wide's numbers are not used" in text
    assert "walled 2 of 6 (seeds 5,6)" in text and "INTERIM" in text


def _side_walls_run_file(path, params, series, snapshots):
    import h5py
    with h5py.File(path, "w") as f:
        f.attrs["parameters"] = json.dumps(params)
        for name, values in series.items():
            f["series/" + name] = values
        for name, values in snapshots.items():
            f["snapshots/" + name] = values


def test_side_walls_bit_identity_check_sees_one_changed_series(tmp_path):
    """The check passes on two run files equal in every shared series and snapshot (one series only in the
    model-4 file is named, not failed) and in the summary's values; one ulp in one series, in a snapshot, in
    R, or a parameter changed fails it, naming what differs; without the model-4 run it is pending."""
    sw = _side_walls_claims()
    record = sw.check_record()
    rng = np.random.default_rng(3)
    series = dict((n, rng.normal(size=601)) for n in sw.CHECK_REQUIRED_SERIES + ("kinetic_energy",))
    snapshots = {"initial/position": rng.normal(size=(50, 3)), "final/position": rng.normal(size=(50, 3))}
    old_params = dict((k, v) for k, v in record.params.items() if k not in sw.MODEL3_EQUIVALENT)
    side, wide = tmp_path / "side-walls", tmp_path / "3d-wide"
    (side / "runs").mkdir(parents=True)
    (wide / "runs").mkdir(parents=True)
    with open(wide / "sweep.json", "w") as f:
        json.dump({"records": [{"run_id": "0123456789abcdef", "params": old_params}]}, f)
    new_file, old_file = str(side / "runs" / (record.run_id + ".h5")), str(wide / "runs" / "0123456789abcdef.h5")
    campaign, archive = _side_walls_sources(lambda s: (8.0, 4.0), lambda s: (3.0, 0.0))

    def check(new_series=series, new_snapshots=snapshots, new_params=record.params, campaign=campaign):
        _side_walls_run_file(new_file, new_params, new_series, new_snapshots)
        return sw.run_check(str(side), str(wide), campaign, archive, record)

    assert sw.run_check(str(side), str(wide), campaign, archive, record).state == sw.CHECK_PENDING
    _side_walls_run_file(old_file, old_params, series, snapshots)
    done = check(dict(series, corner_x=np.zeros(601)))
    assert done.state == sw.CHECK_PASSED, done.lines
    text = "\n".join(done.lines)
    assert "compared bit for bit: 8 series, 2 snapshot arrays; all equal" in text
    assert "left out: series/corner_x, only in the model-4 run file" in text
    assert "model 4 adds intruder_friction = -1.0, intruder_surface = 'rough'" in text
    changed = dict(series, tilt=series["tilt"].copy())
    changed["tilt"][300] = np.nextafter(changed["tilt"][300], np.inf)
    done = check(changed)
    assert done.state == sw.CHECK_FAILED and "DIFFERENT: series/tilt" in "\n".join(done.lines)
    moved = dict(snapshots, **{"final/position": snapshots["final/position"] + 1e-15})
    done = check(new_snapshots=moved)
    assert done.state == sw.CHECK_FAILED and "DIFFERENT: snapshots/final/position" in "\n".join(done.lines)
    done = check(new_params=dict(record.params, friction=0.5))
    assert done.state == sw.CHECK_FAILED and "friction 0.5 vs 0.3" in "\n".join(done.lines)
    summary = campaign.summary.copy(deep=True)
    at = dict(intruder="noring", gamma=0.6, seed=1, variant="geometry=3d")
    summary["max_rotation"].loc[at] = np.nextafter(float(summary["max_rotation"].loc[at]), np.inf)
    done = check(campaign=sw.Source("synthetic side-walls", campaign.study, summary))
    assert done.state == sw.CHECK_FAILED and "summary values DIFFERENT (R)" in "\n".join(done.lines)
    without = dict((k, v) for k, v in series.items() if k != "immersion")
    done = check(without)
    assert done.state == sw.CHECK_FAILED and "not in both files, so not compared: immersion" in "\n".join(done.lines)


def test_side_walls_part_one_is_the_check_then_both_arms_seeds_1_to_3(tmp_path):
    """--runs-for-seeds 1,2,3 --intruder noring lists the 12 runs of part 1 (both arms, both Gamma), the check
    first: the walled arm is the campaign's own since the check failed."""
    sw = _side_walls_claims()
    ids = sw.part_run_ids([1, 2, 3], ("noring",), str(tmp_path))
    assert len(ids) == 12 and ids[0] == sw.check_record().run_id


def _side_walls_png(path):
    """The text chunks of a PNG file, after checking that it is one and that it decodes."""
    from PIL import Image
    with open(path, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", path
    with Image.open(path) as img:
        img.verify()
    with Image.open(path) as img:
        assert img.format == "PNG" and min(img.size) > 100
        return dict(img.info)


def test_side_walls_kaplan_meier_steps_are_the_hand_computed_survival():
    """The walled runs at Gamma 0.6 tilting at 0.5, 1.0, 1.0 and 2.0 s, one censored at 1.5 s and one at 3 s:
    S = 5/6 after 0.5 s, x 3/5 = 1/2 after 1.0 s, x 1/2 = 1/4 after 2.0 s (two at risk), to 3 s; a run
    without an L is not in the curve, as in the log-rank test; the upright periodic arm stays at 1."""
    sw = _side_walls_claims()
    campaign, archive = _side_walls_sources(lambda s: (25.0, 0.0), lambda s: (3.0, 0.0))
    walled, periodic = sw.build_arms(campaign, archive, sw.Check(sw.CHECK_PASSED, ["synthetic"]))[:2]
    j = sw.GAMMAS.index(sw.CRITERION_GAMMA)
    walled.tilt_passage[j] = [0.5, np.nan, 1.0, np.nan, 1.0, 2.0]
    walled.record_end[j] = [3.0, 1.5, 3.0, 3.0, 3.0, 3.0]
    runs = sw.survival_data(walled, periodic, "tilt_passage")
    x, y, censored_x, censored_y = sw.survival_steps(*runs["walled"])
    np.testing.assert_allclose(x, [0.0, 0.5, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(y, [1.0, 5 / 6, 1 / 2, 1 / 4, 1 / 4])
    np.testing.assert_allclose(censored_x, [1.5, 3.0])
    np.testing.assert_allclose(censored_y, [1 / 2, 1 / 4])
    x, y, censored_x, censored_y = sw.survival_steps(*runs["periodic"])
    np.testing.assert_allclose(x, [0.0, 3.0])
    np.testing.assert_allclose(y, [1.0, 1.0])
    assert censored_x.size == 6 and np.all(censored_y == 1.0)
    # seed 6 without an L at 0.6: out of W2's and the log-rank's seeds, so out of the curve (5 runs)
    walled.lean[j, 5] = np.nan
    x, y, _, _ = sw.survival_steps(*sw.survival_data(walled, periodic, "tilt_passage")["walled"])
    np.testing.assert_allclose(x, [0.0, 0.5, 1.0, 3.0])
    np.testing.assert_allclose(y, [1.0, 4 / 5, 2 / 5, 2 / 5])


def test_side_walls_figures_are_pngs_titled_interim_while_seeds_are_missing(tmp_path):
    """--figures' two PNGs from the synthetic studies: confirmatory with every seed (the lean figure's medians
    are lean_medians' at Gamma/Gamma_s 0.5 and 1, Gamma_s 0.6 in both arms); INTERIM in the title with the
    periodic arm at Gamma 0.6 only, whose Gamma_s the lean figure then says is unknown, not guessed."""
    sw = _side_walls_claims()
    passed = sw.Check(sw.CHECK_PASSED, ["synthetic"])
    campaign, archive = _side_walls_sources(lambda s: (20.0 + s, 0.0), lambda s: (3.0 + 0.2 * s, 0.0))
    paths = sw.write_figures(str(tmp_path / "full"), campaign, archive, passed)
    assert [os.path.basename(p) for p in paths] == ["fig_side_walls_survival.png", "fig_side_walls_lean.png"]
    for path in paths:
        title = _side_walls_png(path)["Title"]
        assert "INTERIM" not in title and "No-ring" in title, title
    walled, periodic = sw.build_arms(campaign, archive, passed)[:2]
    fig = sw.draw_lean(walled, periodic, "title")
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    for arm in ("walled", "periodic"):
        assert "%s runs: 6 seeds" % arm in labels
        assert "%s seed median over 6 complete seeds; Γ$_s$ = 0.600" % arm in labels
    medians = [line for line in fig.axes[0].get_lines() if line.get_label().startswith("walled seed median")]
    np.testing.assert_allclose(medians[0].get_xdata(), [0.5, 1.0])
    np.testing.assert_allclose(medians[0].get_ydata(), sw.lean_medians(walled))
    assert fig.axes[0].get_ylabel().endswith("[°]") and "(dimensionless)" in fig.axes[0].get_xlabel()

    campaign, archive = _side_walls_sources(lambda s: (20.0 + s, 0.0), lambda s: (3.0, 0.0), periodic_gammas=(0.6,))
    paths = sw.write_figures(str(tmp_path / "interim"), campaign, archive, passed)
    for path in paths:
        title = _side_walls_png(path)["Title"]
        assert title.startswith("INTERIM: ") and "fewer than the design's 6 complete seeds" in title, title
    walled, periodic = sw.build_arms(campaign, archive, passed)[:2]
    labels = [t.get_text() for t in sw.draw_lean(walled, periodic, "title").axes[0].get_legend().get_texts()]
    assert "periodic: 6 runs of 6 seeds with an L; Γ$_s$ unknown (no seed has a run at both Γ yet): not placed" \
        in labels
    fig = sw.draw_survival(walled, periodic, "title")
    assert [t.get_text() for t in fig.legends[0].get_texts()][:2] == ["walled: 6 seeds at Γ 0.6",
                                                                      "periodic: 6 seeds at Γ 0.6"]
    assert "past it: walled 6 of 6, periodic 0 of 6" in fig.axes[0].get_title()


def test_side_walls_figures_without_the_campaign(tmp_path, capsys):
    """No side-walls folder yet: --figures draws both from 3d-wide's walled arm alone, INTERIM, no traceback."""
    sw = _side_walls_claims()
    out = tmp_path / "figures"
    assert sw.main([str(tmp_path / "side-walls"), "--figures", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "does not exist yet" in printed and "figure: %s" % (out / "fig_side_walls_lean.png") in printed
    for name in (sw.SURVIVAL_FIGURE, sw.LEAN_FIGURE):
        assert _side_walls_png(str(out / name))["Title"].startswith("INTERIM: ")


#: issue 26's tests 4 and 5, pre-registered with a power script each: (study, power script, the arms' control)
PREREGISTERED = [("size-ratio", "size_ratio_power.py", dict(grain_diameter=0.004)),
                 ("friction-yield", "friction_yield_power.py", dict(friction=0.3, intruder_friction=-1.0))]


def _preregistered_sweep(name):
    from orchestrator.sweep_spec import load_sweep_file
    return load_sweep_file(os.path.join(VALIDATION, name + ".toml"))


def _run_length_gammas():
    import tomllib
    with open(os.path.join(VALIDATION, "run-length.toml"), "rb") as f:
        return sorted(float(g) for g in tomllib.load(f)["product"]["gamma"])


@pytest.mark.parametrize("name, script, control", PREREGISTERED, ids=[p[0] for p in PREREGISTERED])
def test_preregistered_seeds_are_the_power_calculations(name, script, control):
    """hypotheses.md quotes every line its power script prints and fixes the seeds it chooses; the sweep file
    runs every arm, intruder and Gamma at exactly seeds 1..N, at run-length's two Gamma and one duration."""
    import re
    out = subprocess.run([sys.executable, os.path.join(VALIDATION, script), "--no-monte-carlo"],
                         capture_output=True, text=True, check=True, cwd=REPO).stdout
    seeds = int(re.search(r"^seeds: (\d+) per arm", out, re.M).group(1))
    with open(os.path.join(VALIDATION, name, "hypotheses.md"), encoding="utf-8") as f:
        hypotheses = f.read()
    for line in out.splitlines():
        assert line in hypotheses, line
    assert "**%d seeds** per arm" % seeds in hypotheses
    assert "The design is fixed at %d seeds." % seeds in hypotheses
    cells = {}
    for record in _preregistered_sweep(name).records:
        p = dict(record.params)
        seed = p.pop("seed")
        cells.setdefault(json.dumps(p, sort_keys=True), set()).add(seed)
    assert all(s == set(range(1, seeds + 1)) for s in cells.values()), cells.values()
    params = [json.loads(k) for k in cells]
    assert sorted(set(p["gamma"] for p in params)) == _run_length_gammas()
    assert set(p["intruder"] for p in params) == {"noring", "ring"}
    assert len(set(p["duration"] for p in params)) == 1
    arms = set(json.dumps(dict((k, v) for k, v in p.items() if k not in ("intruder", "gamma")), sort_keys=True)
               for p in params)
    assert len(cells) == len(arms) * 2 * 2


@pytest.mark.parametrize("name, script, control", PREREGISTERED, ids=[p[0] for p in PREREGISTERED])
def test_preregistered_arms_change_one_thing(name, script, control):
    """Each arm differs from its control run (the same intruder, Gamma and seed) in its one change only: the
    grains' size and number at the same estimated depth, with the same intruder body (size-ratio), or one
    friction, the intruder's held where the bed's changes (friction-yield).  The control arm is one set of
    runs for both campaigns, and at the placeholder's 10 s it holds run-length's runs."""
    from results_schema import intruder_geometry as G
    records = _preregistered_sweep(name).records

    def is_control(p):
        return all(p[k] == v for k, v in control.items())

    controls = dict(((r.params["intruder"], r.params["gamma"], r.params["seed"]), r.params)
                    for r in records if is_control(r.params))
    assert len(controls) * 2 < len(records)

    def body(p):
        shape = G.square(p["intruder_diameter"], p["intruder_height"], p["grain_diameter"],
                         p["grain_diameter"] * p["member_diameter_ratio"] / 2.0, ring=p["intruder"] == "ring",
                         ring_height_ratio=p["ring_height_ratio"], ring_thickness_ratio=p["ring_thickness_ratio"],
                         smooth=p["intruder_surface"] == "smooth")
        return np.array([b for box in shape.boxes for b in box]), shape.bottom, shape.volume / p["grain_diameter"]

    for r in records:
        p = r.params
        c = controls[(p["intruder"], p["gamma"], p["seed"])]
        changed = set(k for k in p if p[k] != c[k])
        if name == "size-ratio":
            assert changed <= {"grain_diameter", "n_grains", "member_diameter_ratio"}, changed
            assert P.estimated_bed_height(p) == pytest.approx(P.estimated_bed_height(c), rel=1e-12)
            boxes, bottom, area = body(p)
            boxes_c, bottom_c, area_c = body(c)
            np.testing.assert_allclose(boxes, boxes_c, rtol=0, atol=1e-12)
            assert bottom == pytest.approx(bottom_c, abs=1e-12) and area == pytest.approx(area_c, rel=1e-12)
        else:
            assert changed in (set(), {"intruder_friction"}, {"friction", "intruder_friction"}), changed
            if "friction" in changed:  # the bed's friction: the intruder's contacts keep the control's
                assert p["intruder_friction"] == c["friction"]
    if name == "size-ratio":
        ratios = sorted(set(round(r.params["intruder_diameter"] / r.params["grain_diameter"], 9) for r in records))
        assert ratios == [10.0, 14.0, 20.0]
    ids = dict((n, set(r.run_id for r in _preregistered_sweep(n).records
                       if all(r.params[k] == v for k, v in c.items())))
               for n, _, c in PREREGISTERED)
    # the D/d = 10 arm and friction-yield's control: the same runs (the smaller seed list inside the larger)
    shared = ids["size-ratio"] & ids["friction-yield"]
    assert shared == min(ids.values(), key=len)
    run_length = set(r.run_id for r in _preregistered_sweep("run-length").records)
    if all(r.params["duration"] == 10.0 for r in records):
        assert run_length <= shared


def _default_study_claims():
    with open(os.path.join(VALIDATION, "quick", "claims.txt"), encoding="utf-8") as f:
        return f.read()


def test_default_study_claims_are_what_the_script_prints_now():
    """validation/quick/claims.txt is validation/default_study_design.py's output on the archives."""
    done = subprocess.run([sys.executable, os.path.join(VALIDATION, "default_study_design.py")], cwd=REPO,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout == _default_study_claims()


def test_the_readme_and_docs_quote_the_default_study_claims():
    """The README's paragraph and docs/validation.md 0.4 quote validation/quick/claims.txt."""
    claims = _default_study_claims()
    with open(os.path.join(REPO, "README.md"), encoding="utf-8") as f:
        readme = " ".join(f.read().split("**The default study**", 1)[1].split("![Fig. 7", 1)[0].split())
    with open(os.path.join(REPO, "docs", "validation.md"), encoding="utf-8") as f:
        docs = f.read()
    docs = " ".join(docs.split("### 0.4 The default study", 1)[1].split("#### 0.4.1", 1)[0].split())
    pairs = [("noring Gamma 0.1  seed 1: R   8.0 deg (upright)", ("8.0°",)),
             ("ring   Gamma 0.1  seed 1: R   3.1 deg", ("3.1°",)),
             ("Gamma 0.5: R(Ring) - R(No-ring) by seed: +29.0 deg", ("+29.0°",)),
             ("ring   Gamma 0.5  seed 1: R  62.3 deg (toppled), topples", ("62.3°",)),
             ("noring Gamma 0.5  seed 1: R  33.3 deg (tilted)", ("33.3°",)),
             ("rate +5.25 deg/s (still turning)", ("5.25",)),
             ("1 seed: 0.51x; 7.2 min on session 19's machine, 14.6 min on session 20's machine", ("14.6 min",)),
             ("measured: 29.2 min on session 20's machine", ("29.2 min",)), ("-> T = 5 s", ("5 s",))]
    assert_quoted(claims, readme, pairs)
    docs_pairs = pairs + [("T =  4 s:  2 runs change class by R later", ("2 runs still change at 4 s",)),
                          ("the last passages: tilt 2.03 s, topple 4.55 s", ("4.55 s",)),
                          ("2 seeds: 1.03x", ("1.03×",)), ("1 seed: 0.51x", ("0.51×",)),
                          ("measured: 14.1 min on session 19's machine", ("14.1 min",)),
                          ("noring Gamma 0.5 : R still grows by a seed median 0.0 deg", ("0.0° and 3.5° (No-ring)",)),
                          ("noring Gamma 0.75: R still grows by a seed median 3.5 deg", ("0.0° and 3.5° (No-ring)",)),
                          ("ring   Gamma 0.5 : R still grows by a seed median 2.3 deg", ("2.3° and 11.8° (Ring)",)),
                          ("ring   Gamma 0.75: R still grows by a seed median 11.8 deg", ("2.3° and 11.8° (Ring)",)),
                          ("regime changes in 1 of 9 seeds", ("1 and 3 of 9 No-ring seeds",)),
                          ("regime changes in 3 of 9 seeds", ("1 and 3 of 9 No-ring seeds",)),
                          ("2 still below 10 deg at 5 s; the last passage at 3.00 s", ("2 of 8 No-ring runs",
                                                                                       "the last at 3.00 s")),
                          ("Gamma 0.5 : +36.1 deg", ("+36.1°",)), ("Gamma 0.75: +35.7 deg", ("+35.7°",)),
                          ("Gamma 0.3 : +26.4 deg", ("+26.4°",)), ("Gamma 1   : +19.9 deg", ("+19.9°",)),
                          ("still turning at the end: 1 of 4 runs", ("Still turning: 1 of 4 runs",)),
                          ("descent 5.0 mm", ("5.0 mm",))]
    assert_quoted(claims, docs, docs_pairs)


def test_the_default_study_designs_cost_ratios_do_not_depend_on_the_machine(monkeypatch):
    """They are taken at the factor of the machine that timed make run, whatever this one's, and leave the
    caller's SINKTILT_MACHINE_FACTOR as it was."""
    from orchestrator.machine import FACTOR_ENV
    monkeypatch.syspath_prepend(VALIDATION)
    import default_study_design as design
    one_seed = {"duration": 5.0, "gamma": [0.1, 0.5], "seed": [1]}
    ratios = []
    for factor in ("1", "5.1"):
        monkeypatch.setenv(FACTOR_ENV, factor)
        ratios.append(design.relative_cost(one_seed))
        assert os.environ[FACTOR_ENV] == factor
    assert ratios[0] == ratios[1]
    monkeypatch.delenv(FACTOR_ENV)
    design.relative_cost(one_seed)
    assert FACTOR_ENV not in os.environ
    assert design.ratio_machine_factor() == pytest.approx(2.2105, abs=1e-4)
