"""Known answers for the Newtonian model (sinktilt.analysis.model): Eqs. 7, 10-13."""

import numpy as np
import pytest

from sinktilt.analysis import model

FREQ = 5.0
T = np.arange(0.0, 8.0 + 1e-9, 0.005)
# p = 0: h_eq = b/a = 40 mm, time constant 0.67 s;
# p = 1: h_eq = sqrt(b/a) = 38.7 mm, sqrt(ab) = 1.55 1/s.
P0 = dict(a=1.5, b=0.06)
P1 = dict(a=40.0, b=0.06)


def _noisy(h, seed, osc=5e-4, noise=2e-4, phase=0.3):
    """The model curve plus a 5 Hz oscillation and white noise (m)."""
    rng = np.random.default_rng(seed)
    return h + osc * np.sin(2 * np.pi * FREQ * T + phase) + rng.normal(0.0, noise, T.size)


def test_closed_forms_solve_eq9():
    # h' + a h^(p+1) = b, checked by finite differences
    for fn, par, q in ((model.h_p0, P0, 1), (model.h_p1, P1, 2)):
        h = fn(T, **par)
        dh = np.gradient(h, T)
        residual = dh[5:-5] + par["a"] * h[5:-5] ** q - par["b"]
        assert np.max(np.abs(residual)) < 1e-4 * par["b"]
        assert h[0] == 0.0


@pytest.mark.parametrize("freq", [None, FREQ])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fit_p0_recovers_a_b(seed, freq):
    h = _noisy(model.h_p0(T, **P0), seed)
    fit = model.fit_p0(T, h, freq=freq)
    assert fit["success"]
    assert fit["a"] == pytest.approx(P0["a"], rel=0.02)
    assert fit["b"] == pytest.approx(P0["b"], rel=0.02)
    assert 0 < fit["a_err"] < 0.02 * P0["a"]
    assert 0 < fit["b_err"] < 0.02 * P0["b"]


@pytest.mark.parametrize("freq", [None, FREQ])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fit_p1_recovers_a_b(seed, freq):
    h = _noisy(model.h_p1(T, **P1), seed)
    fit = model.fit_p1(T, h, freq=freq)
    assert fit["success"]
    assert fit["a"] == pytest.approx(P1["a"], rel=0.02)
    assert fit["b"] == pytest.approx(P1["b"], rel=0.02)


def test_fit_of_nonsinking_series_is_nan():
    rng = np.random.default_rng(5)
    fit = model.fit_p0(T, rng.normal(0.0, 2e-4, T.size) - 1e-3)
    assert not fit["success"] and np.isnan(fit["a"])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_right_p_preferred(seed):
    h0 = _noisy(model.h_p0(T, **P0), seed)
    h1 = _noisy(model.h_p1(T, **P1), seed)
    # the closed-form fits: the true p fits better
    assert model.fit_p0(T, h0)["rms"] < model.fit_p1(T, h0)["rms"]
    assert model.fit_p1(T, h1)["rms"] < model.fit_p0(T, h1)["rms"]
    # the paper's recipe (Eq. 12), both ways of choosing a(p), b(p)
    for variant in ("slope", "interp"):
        r0 = model.paper_recipe(T, h0, variant=variant, freq=FREQ)
        r1 = model.paper_recipe(T, h1, variant=variant, freq=FREQ)
        assert r0["best_p"] <= 0.1, (variant, r0["sq_residuals"])
        assert r1["best_p"] >= 0.9, (variant, r1["sq_residuals"])


def test_paper_recipe_slope_variant_parameters():
    h = _noisy(model.h_p0(T, **P0), 3)
    r = model.paper_recipe(T, h, freq=FREQ)
    assert r["variant"] == "slope"
    np.testing.assert_allclose(r["p"], np.round(np.arange(0, 1.01, 0.1), 1))
    assert r["curves"].shape == (11, T.size)
    assert r["b_slope"] == pytest.approx(P0["b"], rel=0.03)
    assert r["h_eq"] == pytest.approx(P0["b"] / P0["a"], rel=0.01)
    # a(p) = b / h_eq^(p+1), b the same for every p
    np.testing.assert_allclose(r["a"], r["b_slope"] / r["h_eq"] ** (r["p"] + 1))
    np.testing.assert_allclose(r["b"], r["b_slope"])
    # every curve saturates at h_eq = (b/a)^(1/(p+1))
    np.testing.assert_allclose(r["curves"][:, -1], r["h_eq"], rtol=0.02)


def test_solve_eq7_matches_closed_forms_without_inertia():
    # a huge g makes the inertial time b/g vanish: Eq. 7 -> Eq. 9
    h0 = model.solve_eq7(T, P0["a"], P0["b"], 0.0, g=1e7)
    h1 = model.solve_eq7(T, P1["a"], P1["b"], 1.0, g=1e7)
    np.testing.assert_allclose(h0, model.h_p0(T, **P0), atol=1e-6)
    np.testing.assert_allclose(h1, model.h_p1(T, **P1), atol=1e-6)


def test_solve_eq7_inertia_lags_by_b_over_g():
    g = 9.81
    h = model.solve_eq7(T, P0["a"], P0["b"], 0.0, g=g)
    closed = model.h_p0(T, **P0)
    lag = P0["b"] / g  # inertial time (s)
    assert h[-1] == pytest.approx(P0["b"] / P0["a"], rel=1e-5)
    # starting from rest, the intruder lags behind Eq. 10 by about the
    # inertial time: never more than b * (b/g) in depth
    assert np.max(np.abs(closed - h)) < 1.05 * P0["b"] * lag
    assert np.max(closed - h) > 0.5 * P0["b"] * lag
    # and it settles at h_eq = (b/a)^(1/(p+1)) for a fractional p
    # (relaxation rate near h_eq: a (p+1) h_eq^p = 4 1/s)
    hp = model.solve_eq7(T, 20.0, 0.05, 0.5)
    assert hp[-1] == pytest.approx((0.05 / 20.0) ** (1 / 1.5), rel=1e-4)


def test_solve_tilted_constant_angle_and_upright():
    upright = model.solve_tilted(T, P0["a"], P0["b"], lambda s: 0.0)
    np.testing.assert_allclose(upright, model.solve_eq7(T, P0["a"], P0["b"], 0.0), atol=1e-7)
    theta = np.full(T.shape, np.pi / 4)
    tilted = model.solve_tilted(T, P0["a"], P0["b"], theta)
    assert tilted[-1] == pytest.approx(P0["b"] / P0["a"] * np.cos(np.pi / 4), rel=1e-4)
    with pytest.raises(ValueError):
        model.solve_tilted(T, P0["a"], P0["b"], theta[:-1])


def test_tilt_family_fig10():
    fam = model.tilt_family(T, P0["a"], P0["b"], tilt_time=1.0)
    keys = sorted(fam)
    np.testing.assert_allclose(keys, np.arange(6) * np.pi / 15, atol=1e-12)
    finals = [fam[k][-1] for k in keys]
    # more tilt, smaller final depth: (b/a) cos(theta_max)
    assert np.all(np.diff(finals) < 0)
    np.testing.assert_allclose(finals, P0["b"] / P0["a"] * np.cos(keys), rtol=1e-3)
    # all curves coincide at the start, before the tilt has grown
    early = T < 0.1
    for k in keys:
        np.testing.assert_allclose(fam[k][early], fam[0.0][early], atol=2e-5)


def test_smooth_ramp():
    assert model.smooth_ramp(0.0, 1.0, 2.0) == 0.0
    assert model.smooth_ramp(1.0, 1.0, 2.0) == pytest.approx(0.5)
    assert model.smooth_ramp(5.0, 1.0, 2.0) == 1.0


@pytest.mark.parametrize("fn,fit,par", [(model.h_p0, model.fit_p0, P0), (model.h_p1, model.fit_p1, P1)])
@pytest.mark.parametrize("seed", [0, 1])
def test_fits_with_an_offset_after_a_start_up_recover_known_parameters(fn, fit, par, seed):
    # a 1 s ramp-like start-up: a 3 mm drop the model does not describe, then
    # h = h0 + Eq. 10/11 counted from the end of the start-up
    t_up, h0 = 1.0, 3e-3
    start_up = h0 * np.clip(T / t_up, 0.0, 1.0) ** 2 + 2e-3 * np.sin(7.0 * T) * (T < t_up)
    h = _noisy(np.where(T < t_up, start_up, h0 + fn(np.clip(T - t_up, 0.0, None), **par)), seed)
    res = fit(T, h, freq=FREQ, t_start=t_up)
    assert res["success"]
    assert res["a"] == pytest.approx(par["a"], rel=0.03)
    assert res["b"] == pytest.approx(par["b"], rel=0.03)
    assert res["h0"] == pytest.approx(h0, abs=3e-4)
    # from t = 0 the start-up biases the same model
    naive = fit(T, h, freq=FREQ)
    assert abs(naive["b"] / par["b"] - 1.0) > 0.1 or abs(naive["h0"] - h0) > 1e-3


def test_fit_without_sinking_after_the_start_up_is_nan():
    h = _noisy(np.where(T < 1.0, 5e-3 * T, 5e-3), 4)  # a start-up drop only
    res = model.fit_p0(T, h, freq=FREQ, t_start=1.0)
    assert not res["success"] and np.isnan(res["a"]) and np.isnan(res["h0"])
