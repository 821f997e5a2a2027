"""sinktilt.analysis.sink_fit and sinktilt.analysis.sink_predictor (issue 30): Eq. 9 from the start of the shaking, and a predictor.

Each fit is checked on records made from known constants, with the walls'
oscillation and noise on top, and must give the constants back.
"""

import numpy as np
import pytest

from sinktilt.analysis import sink_fit, sink_predictor

FREQ = 5.0
T = np.arange(0.0, 5.0 + 1e-9, 0.005)


def _record(h, amplitude=0.6e-3, noise=0.1e-3, seed=0):
    """A depth record: the model plus the walls' oscillation plus white noise (m)."""
    rng = np.random.default_rng(seed)
    return h + amplitude * np.sin(2 * np.pi * FREQ * T + 0.3) + noise * rng.standard_normal(T.size)


def test_universal_curve_solves_its_equation():
    tau = np.linspace(0.0, 6.0, 601)
    assert sink_fit.universal_curve(tau, 0.0) == pytest.approx(1.0 - np.exp(-tau))
    assert sink_fit.universal_curve(tau, 1.0) == pytest.approx(np.tanh(tau))
    for p in (0.3, 0.5):
        u = sink_fit.universal_curve(tau, p)
        slope = np.gradient(u, tau)
        assert slope[5:-5] == pytest.approx(1.0 - u[5:-5] ** (p + 1.0), abs=2e-4)
        # between the closed forms: a larger p saturates sooner
        assert np.all(u[1:] <= np.tanh(tau[1:]) + 1e-9) and np.all(u[1:] >= 1.0 - np.exp(-tau[1:]) - 1e-9)
    with pytest.raises(ValueError, match="p must be in"):
        sink_fit.universal_curve(tau, 1.5)


def test_shaking_clock_is_the_integral_of_the_ramp():
    t = np.linspace(0.0, 3.0, 3001)
    for n in (0.0, 1.0, 2.5):
        clock = sink_fit.shaking_clock(t, 1.0, n)
        integrand = np.minimum(t, 1.0) ** n
        by_trapezoid = np.concatenate([[0.0], np.cumsum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(t))])
        assert clock == pytest.approx(by_trapezoid, abs=1e-5)
    assert sink_fit.shaking_clock(t, 0.0, 2.0) == pytest.approx(t)
    assert sink_fit.shaking_clock(t, float("nan"), 2.0) == pytest.approx(t)


@pytest.mark.parametrize("p", [0.0, 1.0])
def test_fit_from_start_gives_the_constants_back(p):
    h = sink_fit.model_depth(T, 0.022, 1.4, p, 1.0, 1.5)
    fit = sink_fit.fit_from_start(T, _record(h), FREQ, 1.0, p=p)
    assert fit["success"] and fit["reason"] == ""
    assert fit["h_eq"] == pytest.approx(0.022, rel=0.02)
    assert fit["rate"] == pytest.approx(1.4, rel=0.05)
    assert fit["n"] == pytest.approx(1.5, abs=0.3)
    assert fit["b"] == pytest.approx(1.4 * 0.022, rel=0.05)
    assert fit["a"] == pytest.approx(fit["b"] / fit["h_eq"] ** (p + 1.0))
    assert fit["rms"] < 0.2e-3 and fit["n_cycles"] == 25


def test_fit_from_start_without_a_ramp_is_eq10_from_zero():
    h = 0.015 * (1.0 - np.exp(-2.0 * T))
    fit = sink_fit.fit_from_start(T, _record(h, noise=0.0), FREQ, 0.0)
    assert fit["h_eq"] == pytest.approx(0.015, rel=0.01) and fit["rate"] == pytest.approx(2.0, rel=0.03)
    assert np.isnan(fit["n"])


def test_fit_from_start_says_why_not():
    flat = sink_fit.fit_from_start(T, _record(np.zeros_like(T)), FREQ, 1.0)
    assert not flat["success"] and "no net sinking" in flat["reason"] and np.isnan(flat["h_eq"])
    linear = sink_fit.fit_from_start(T, _record(0.004 * T), FREQ, 1.0)
    assert not linear["success"] and "does not saturate" in linear["reason"]
    short = sink_fit.fit_from_start(T, _record(0.004 * T), FREQ, 1.0, t_end=0.9)
    assert short["reason"] == "fewer than 6 whole cycles before the end of the fit (4)"


def test_fit_stops_where_the_body_toppled():
    h = sink_fit.model_depth(T, 0.02, 1.5, 0.0, 1.0, 1.0)
    h = np.where(T > 3.0, h + 0.02 * (T - 3.0), h)     # after 3 s the depth is a turning body's
    whole = sink_fit.fit_from_start(T, _record(h), FREQ, 1.0)
    cut = sink_fit.fit_from_start(T, _record(h), FREQ, 1.0, t_end=3.0)
    assert cut["n_cycles"] == 15
    assert cut["h_eq"] == pytest.approx(0.02, rel=0.03)
    # the whole record, turn and all, is not a saturating sink
    assert not whole["success"] and "does not saturate" in whole["reason"]


def test_effective_count_of_correlated_residuals():
    # white noise keeps (nearly) its count; an AR(1) series of phi = 0.6 counts about n (1 - 0.6) / (1 + 0.6)
    rng = np.random.default_rng(1)
    white = rng.standard_normal(4000)
    n_white, r_white = sink_fit.effective_count(white)
    assert abs(r_white) < 0.05 and n_white > 3600
    ar = np.zeros(4000)
    for i in range(1, ar.size):
        ar[i] = 0.6 * ar[i - 1] + white[i]
    n_ar, r_ar = sink_fit.effective_count(ar)
    assert r_ar == pytest.approx(0.6, abs=0.05) and n_ar == pytest.approx(4000 * 0.4 / 1.6, rel=0.15)
    # an anticorrelated series counts as many as it has, never more
    assert sink_fit.effective_count([1.0, -1.0] * 10)[0] == 20


def test_scan_p_bounds_p_where_the_data_do():
    # p = 0 with little noise: the interval holds 0 and leaves 1 out
    h0 = sink_fit.model_depth(T, 0.02, 1.0, 0.0, 1.0, 1.0)
    s0 = sink_fit.scan_p(T, _record(h0, noise=0.05e-3), FREQ, 1.0)
    assert s0["best_p"] <= 0.1 and s0["p_lo"] == 0.0 and s0["p_hi"] < 1.0 and s0["at_edge"] == "low"
    # p = 1: the best is the grid's top end, flagged as the edge
    h1 = sink_fit.model_depth(T, 0.02, 1.0, 1.0, 1.0, 1.0)
    s1 = sink_fit.scan_p(T, _record(h1, noise=0.05e-3), FREQ, 1.0)
    assert s1["best_p"] >= 0.9 and s1["p_hi"] == 1.0 and s1["at_edge"] == "high"
    # noise as large as the difference between the curves: p is not bounded ("indifferent")
    s_noisy = sink_fit.scan_p(T, _record(h0, noise=3e-3, seed=3), FREQ, 1.0)
    assert s_noisy["at_edge"] == "both"
    assert s0["n_eff"] <= s0["n_cycles"] and np.isfinite(s0["lag1"])
    # a run that does not sink says so
    none = sink_fit.scan_p(T, _record(np.zeros_like(T)), FREQ, 1.0)
    assert np.isnan(none["best_p"]) and "no net sinking" in none["reason"]


CONSTANTS = dict(alpha=0.06, gamma_star=0.05, h_max=0.024, c=1.6, n=0.5)


def test_predict_depth_sums_the_ramp_exactly():
    # against the step-by-step recurrence the closed-form sum replaces
    for gamma in (0.2, 0.8):
        h = sink_predictor.predict_depth(T, gamma, 1.0, CONSTANTS)
        step, hh, t_now, brute = 1e-4, 0.0, 0.0, [0.0]
        grid = np.arange(0.0, 5.0 + step / 2, step)
        for t_next in grid[1:]:
            g_t = gamma * min(1.0, (0.5 * (t_now + t_next)) / 1.0)
            target = float(sink_predictor.equilibrium_depth(g_t, 0.06, 0.05, 0.024))
            if target > hh:
                hh = target + (hh - target) * np.exp(-1.6 * g_t ** 0.5 * step)
            brute.append(hh)
            t_now = t_next
        assert h == pytest.approx(np.interp(T, grid, brute), abs=2e-5)
    # the layer is shallower than the buoyancy depth at Gamma = 0.2, deeper at 0.8
    assert sink_predictor.predict_depth([30.0], 0.2, 1.0, CONSTANTS)[0] == pytest.approx(0.06 * 0.15, rel=1e-3)
    assert sink_predictor.predict_depth([30.0], 0.8, 1.0, CONSTANTS)[0] == pytest.approx(0.024, rel=1e-3)
    # below the onset nothing sinks
    assert np.all(sink_predictor.predict_depth(T, 0.04, 1.0, CONSTANTS) == 0.0)


def _synthetic_runs(gammas=(0.1, 0.2, 0.3, 0.5, 0.75, 1.0), seeds=3, noise=0.3e-3):
    runs = []
    for gamma in gammas:
        for seed in range(seeds):
            h = _record(sink_predictor.predict_depth(T, gamma, 1.0, CONSTANTS), noise=noise, seed=seed)
            mid, mean = sink_fit.depth_cycles(T, h, FREQ)
            runs.append(sink_predictor.Run(gamma, seed, 1.0, FREQ, mid, mean, float("nan"), False))
    return runs


def test_predictor_fits_the_constants_back_and_predicts_held_out_gamma():
    runs = _synthetic_runs()
    fitted = sink_predictor.fit(runs)
    assert fitted["success"]
    for name, value in CONSTANTS.items():
        assert fitted["constants"][name] == pytest.approx(value, rel=0.1, abs=0.02), name
    rows = sink_predictor.leave_one_gamma_out(runs)
    assert [r["gamma"] for r in rows] == [0.1, 0.2, 0.3, 0.5, 0.75, 1.0]
    for r in rows:
        assert abs(r["error"]) < 1.5e-3, r["gamma"]
        assert r["curve_rms"] < 2 * r["seed_scatter"] + 0.2e-3 and r["baseline_curve_rms"] > 0
    with pytest.raises(ValueError, match="at least 3"):
        sink_predictor.fit([r for r in runs if r.gamma in (0.1, 0.2)])


def test_the_baseline_interpolates_and_extrapolates_in_gamma():
    curves = {0.2: np.array([[1.0, 3.0], [2.0, 4.0]]), 0.4: np.array([[3.0, 5.0], [np.nan, 6.0]])}
    # cycle 0: means 2 and 4 at 0.2 and 0.4; cycle 1: 3 and 6
    assert sink_predictor.baseline_curve(curves, 0.3, 2) == pytest.approx([3.0, 4.5])
    assert sink_predictor.baseline_curve(curves, 0.6, 2) == pytest.approx([6.0, 9.0])   # linear beyond the last
    assert sink_predictor.baseline_curve(curves, 0.0, 2) == pytest.approx([0.0, 0.0])   # clipped at 0
    # the seeds' scatter about their mean, pooled: cycle 0 (1, 3), cycle 1 (2, 4): sqrt((1 + 1 + 1 + 1) / 2)
    assert sink_predictor.seed_scatter(curves[0.2]) == pytest.approx(np.sqrt(2.0))


def test_predictor_leaves_toppled_seeds_out_of_the_final_depth():
    runs = _synthetic_runs(gammas=(0.2, 0.3, 0.5, 1.0), seeds=2)
    runs[-1] = runs[-1]._replace(toppled=True)
    rows = sink_predictor.leave_one_gamma_out(runs)
    last = rows[-1]
    assert last["toppled"] == 1 and last["standing"] == 1 and np.isnan(last["seed_sd"]) and np.isnan(last["z"])
    assert last["measured_final"] == pytest.approx(sink_predictor.final_depth(runs[-2]))


def test_the_figure_draws_the_held_out_prediction_over_paper2d():
    import os
    from sinktilt import plots
    from sinktilt.plots.sink_prediction import NAME
    store = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "validation", "paper2d")
    fig = plots.draw_figure(NAME, store)
    axes = fig.axes
    assert len(axes) == 16   # 2 intruders x 8 Gamma
    dashed = [line for ax in axes for line in ax.get_lines() if line.get_linestyle() == "--"]
    assert len(dashed) == 16
    # the first panel's title is the held-out row's error at Gamma = 0.1
    study, summary = plots.data.load_store(store)
    row = sink_predictor.leave_one_gamma_out(sink_predictor.runs_of(study, summary, "noring"))[0]
    assert axes[0].get_title().startswith("Γ = 0.1: error %+.1f mm" % (1e3 * row["error"]))


def _rotation_toppling_at(t_topple):
    """A rotation record (degree) that stays near 0, then turns past the topple angle at ``t_topple``."""
    from sinktilt.analysis import regime
    return np.where(T < t_topple, 0.5, regime.TOPPLE_DEG + 10.0 * (T - t_topple))


def test_every_analysed_run_keeps_its_fits_from_the_start_in_the_summary():
    """analyze_run keeps Eq. 10 from the start and the p scan, cut at the run's own topple (issue 30)."""
    from sinktilt.analysis.pipeline import analyze_run
    h = sink_fit.model_depth(T, 0.022, 1.4, 0.0, 1.0, 1.5)
    upright = analyze_run(T, _record(h, noise=0.05e-3), np.zeros_like(T), FREQ, ramp_time=1.0)
    assert upright["start_fit_h_eq"] == pytest.approx(0.022, rel=0.02)
    assert upright["start_fit_rate"] == pytest.approx(1.4, rel=0.05)
    assert upright["start_fit_b"] == pytest.approx(1.4 * 0.022, rel=0.05)
    assert upright["start_fit_n"] == pytest.approx(1.5, abs=0.3)
    assert upright["start_fit_rms"] < 0.2e-3 and upright["start_fit_reason"] == ""
    assert upright["p_scan_best"] <= 0.1 and upright["p_scan_low"] == 0.0 and upright["p_scan_high"] < 1.0
    assert upright["p_scan_reason"] == ""
    # after its topple the depth is a turning body's: the summary's fit stops there, as the whole record cannot
    turned = np.where(T > 3.0, h + 0.02 * (T - 3.0), h)
    tilt = _rotation_toppling_at(3.0)
    toppled = analyze_run(T, _record(turned), tilt, FREQ, ramp_time=1.0)
    assert toppled["topple_passage_time"] == pytest.approx(3.0, abs=0.01)
    cut = sink_fit.fit_from_start(T, _record(turned), FREQ, 1.0, t_end=toppled["topple_passage_time"])
    assert toppled["start_fit_h_eq"] == cut["h_eq"]
    # a body that toppled within a few cycles has no fit, and says why
    early = analyze_run(T, _record(turned), _rotation_toppling_at(0.9), FREQ, ramp_time=1.0)
    assert np.isnan(early["start_fit_h_eq"]) and np.isnan(early["p_scan_best"])
    assert early["start_fit_reason"].startswith("fewer than 6 whole cycles")
    assert early["p_scan_reason"] == early["start_fit_reason"]


def _summary_of_one_fit_and_one_failure():
    """The summary of a study of two runs: one that sinks as Eq. 10 (h_eq 20 mm, rate 1.2 /s), one that failed."""
    import xarray as xr
    from sinktilt.analysis.pipeline import analyze_study
    h = sink_fit.model_depth(T, 0.02, 1.2, 0.0, 1.0, 1.0)
    depth = np.stack([_record(h), np.full(T.size, np.nan)])[None, :, None, :]
    study = xr.Dataset(
        dict(depth=(("intruder", "gamma", "seed", "time"), depth),
             tilt=(("intruder", "gamma", "seed", "time"), np.zeros_like(depth)),
             status=(("intruder", "gamma", "seed"), np.array([[["ok"], ["failed"]]], dtype=object)),
             freq=FREQ, ramp_time=1.0),
        coords=dict(intruder=["noring"], gamma=[0.5, 0.8], seed=[1], time=T))
    return analyze_study(study)


def test_the_summary_declares_the_fits_from_the_start():
    """summary.nc carries them with units and their rule, and a run left out has NaN and no reason."""
    from results_schema import summary_layout
    summary = _summary_of_one_fit_and_one_failure()
    for name in ("start_fit_h_eq", "start_fit_rate", "start_fit_b", "start_fit_n", "start_fit_rms",
                 "start_fit_reason", "p_scan_best", "p_scan_low", "p_scan_high", "p_scan_reason"):
        assert summary[name].attrs == dict(summary_layout.SUMMARY_VARS[name].attrs(),
                                           criterion=summary[name].attrs.get("criterion")), name
    assert "fit_from_start" in summary["start_fit_h_eq"].attrs["criterion"]
    assert "scan_p" in summary["p_scan_best"].attrs["criterion"]
    at = dict(intruder="noring", seed=1)
    assert float(summary["start_fit_h_eq"].sel(gamma=0.5, **at)) == pytest.approx(0.02, rel=0.03)
    assert np.isnan(float(summary["start_fit_h_eq"].sel(gamma=0.8, **at)))
    assert str(summary["start_fit_reason"].sel(gamma=0.8, **at).values) == ""


def _table(header, rows):
    return [" | ".join(header)] + [" | ".join(r) for r in rows]


def test_the_report_tabulates_the_fits_from_the_start_per_gamma():
    """The report's section: the medians in display units, how many runs fitted, and the p counts."""
    from sinktilt.plots import start_fit_section
    lines = start_fit_section.lines(_summary_of_one_fit_and_one_failure(), _table)
    assert lines[0] == start_fit_section.TITLE
    fitted = next(l for l in lines if l.startswith("No-ring | 0.5 |")).split(" | ")
    assert fitted[2] == "1/1" and float(fitted[3]) == pytest.approx(20.0, rel=0.03)   # h_eq in mm
    assert float(fitted[4]) == pytest.approx(1.2, rel=0.05) and float(fitted[5]) == pytest.approx(24.0, rel=0.06)
    # the one run has a p, its interval (0 to 0.1 for a record made at p = 0) is not the whole grid, and its best is 0
    assert fitted[8] == "1; 0; 1"
    failed = next(l for l in lines if l.startswith("No-ring | 0.8 |")).split(" | ")
    assert failed[2] == "0/0" and failed[3] == failed[8] == "—"


def test_the_report_says_when_a_summary_predates_the_fits_from_the_start():
    """An archived summary analysed before these fits gets the command that adds them, not a traceback."""
    from sinktilt.plots import start_fit_section
    summary = _summary_of_one_fit_and_one_failure().drop_vars(["p_scan_best", "start_fit_n"])
    lines = start_fit_section.lines(summary, _table)
    assert "Not in this summary (start_fit_n, p_scan_best)" in lines[2] and "run.py analyze --out DIR" in lines[2]
