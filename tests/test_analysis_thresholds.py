"""Known answers for the thresholds across Gamma (sinktilt.analysis.thresholds)."""

import numpy as np
import pytest

from sinktilt.analysis import thresholds as thr

HEIGHT = 0.044  # m


def _dh(gamma, onset, plateau, noise=0.0, seed=0):
    """Eq. 1 capped at the intruder height: alpha (Gamma - Gamma*) up to the plateau."""
    rng = np.random.default_rng(seed)
    alpha = HEIGHT / (plateau - onset)
    dh = np.clip(alpha * (gamma - onset), 0.0, HEIGHT)
    return dh + rng.normal(0.0, noise, gamma.size)


@pytest.mark.parametrize("onset,plateau,step", [(0.3, 0.75, 0.1), (0.3, 0.75, 0.15), (0.42, 0.95, 0.15),
                                                 (0.27, 0.8, 0.05)])
@pytest.mark.parametrize("seed", [0, 1])
def test_onset_and_plateau_within_one_step(onset, plateau, step, seed):
    gamma = np.round(np.arange(0.1, 1.3 + 1e-9, step), 10)
    noise = 5e-4
    dh = _dh(gamma, onset, plateau, noise, seed)
    floor = thr.noise_floor(0.1 * HEIGHT, [noise])
    alpha = HEIGHT / (plateau - onset)
    g_on, reason = thr.gamma_onset(gamma, dh, floor)
    assert reason == ""
    # the rule's value is the first grid Gamma past the floor crossing,
    # onset + floor / alpha: within one step above it ...
    crossing = onset + floor / alpha
    assert -0.01 <= g_on - crossing <= step + 0.01
    # ... hence within one step of the true onset whenever floor / alpha is
    # below a step (all cases here but the fine 0.05 grid)
    if floor / alpha < step:
        assert abs(g_on - onset) <= step + 1e-9
    g_pl, level, reason = thr.gamma_plateau(gamma, dh, noise=noise, onset=g_on)
    assert reason == ""
    assert abs(g_pl - plateau) <= step + 1e-9
    assert level == pytest.approx(HEIGHT, rel=0.03)
    # Eq. 1's intercept has no such bias: within one step always
    fit = thr.fit_eq1(gamma, dh, g_on, g_pl)
    assert fit["reason"] == ""
    assert abs(fit["gamma_star"] - onset) <= step
    assert fit["alpha"] == pytest.approx(alpha, rel=0.15)


def test_eq1_fit_exact_without_noise():
    gamma = np.array([0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9, 1.05, 1.2])
    dh = _dh(gamma, 0.3, 0.75)
    fit = thr.fit_eq1(gamma, dh, 0.45, 0.75)
    assert fit["n_points"] == 2
    assert fit["gamma_star"] == pytest.approx(0.3, abs=1e-12)
    assert fit["alpha"] == pytest.approx(HEIGHT / 0.45, rel=1e-12)
    assert np.isnan(fit["alpha_err"])  # two points: no error estimate


def test_range_without_plateau_is_nan_with_reason():
    # Ring-like: still rising at the top of the range
    gamma = np.round(np.arange(0.1, 1.21, 0.1), 10)
    dh = _dh(gamma, 0.3, 1.6)
    g_on, _ = thr.gamma_onset(gamma, dh, 0.1 * HEIGHT)
    g_pl, level, reason = thr.gamma_plateau(gamma, dh, onset=g_on)
    assert np.isnan(g_pl) and np.isnan(level)
    assert "does not reach a plateau" in reason
    # two equal values at the top after a rise beyond the tolerance span too few Gammas
    top = np.array([0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 10.0]) * 1e-3
    g_pl2, _, reason2 = thr.gamma_plateau(gamma, top, onset=0.3)
    assert np.isnan(g_pl2) and "does not reach a plateau" in reason2
    # the fit then uses every point above the onset
    fit = thr.fit_eq1(gamma, dh, g_on)
    assert fit["gamma_star"] == pytest.approx(0.3, abs=1e-9)
    assert fit["n_points"] == int(np.sum(gamma >= g_on - 1e-12))


def test_flat_stretch_after_a_peak_is_not_a_plateau():
    # a noisy single-seed curve: deep at 0.45, then flat lower down
    gamma = np.array([0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.2])
    dh = np.array([0.3, 0.6, 1.5, 6.4, 2.5, 3.0, 5.4]) * 1e-3
    g_on, _ = thr.gamma_onset(gamma, dh, 0.002)
    assert g_on == 0.45
    g_pl, level, reason = thr.gamma_plateau(gamma, dh, onset=g_on)
    assert np.isnan(g_pl) and "does not reach a plateau" in reason
    # flat after the peak: a dip, not a saturation
    dip = np.array([0.3, 0.6, 1.5, 6.4, 3.0, 3.0, 3.0]) * 1e-3
    g_dip, _, reason_dip = thr.gamma_plateau(gamma, dip, onset=g_on)
    assert np.isnan(g_dip) and "no saturation" in reason_dip and "0.45" in reason_dip
    # nor does Eq. 1 describe it: the line through 0.45 .. 1.2 meets zero far away
    fit = thr.fit_eq1(gamma, dh, g_on, g_pl)
    assert np.isnan(fit["alpha"]) and "does not describe" in fit["reason"]


def test_no_onset_in_range():
    gamma = np.linspace(0.1, 1.2, 9)
    rng = np.random.default_rng(3)
    dh = rng.normal(0.0, 3e-4, gamma.size)
    g_on, reason = thr.gamma_onset(gamma, dh, 0.1 * HEIGHT)
    assert np.isnan(g_on) and "floor" in reason
    g_pl, _, reason = thr.gamma_plateau(gamma, dh, onset=g_on)
    assert np.isnan(g_pl) and "no onset" in reason
    assert thr.fit_eq1(gamma, dh, g_on)["reason"] == "no onset in range"


def test_onset_below_range_and_outlier_below_onset():
    gamma = np.linspace(0.4, 1.2, 9)
    g_on, reason = thr.gamma_onset(gamma, _dh(gamma, 0.3, 0.75), 0.1 * HEIGHT)
    assert np.isnan(g_on) and "below the range" in reason
    # one spurious deep run below the onset does not move it: the rule needs
    # every higher Gamma above the floor
    gamma = np.array([0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9])
    dh = _dh(gamma, 0.3, 0.75)
    dh[1] = 0.01
    assert thr.gamma_onset(gamma, dh, 0.1 * HEIGHT)[0] == 0.45


def test_tilt_onset_and_saturation():
    # Ring tilt: none below 0.25, steep rise, saturating at 25 degree from 0.75
    gamma = np.round(np.arange(0.1, 1.25, 0.05), 10)
    rng = np.random.default_rng(1)
    theta = 25.0 * np.clip((gamma - 0.25) / 0.5, 0, 1) + np.abs(rng.normal(0, 0.5, gamma.size))
    floor = thr.noise_floor(thr.TILT_FLOOR, [0.5])
    g_on, _ = thr.gamma_onset(gamma, theta, floor)
    assert abs(g_on - 0.25) <= 0.05 + 0.05  # the floor (5 degree) is crossed one step in
    g_pl, level, reason = thr.gamma_plateau(gamma, theta, noise=0.5, onset=g_on)
    assert reason == "" and abs(g_pl - 0.75) <= 0.05 + 1e-9
    assert level == pytest.approx(25.0, abs=1.0)


def test_seed_statistics():
    v = np.array([[1.0, 3.0, np.nan], [2.0, np.nan, np.nan], [np.nan, np.nan, np.nan]])
    mean, spread, ci, n = thr.seed_statistics(v, axis=1)
    np.testing.assert_allclose(mean[:2], [2.0, 2.0])
    assert np.isnan(mean[2])
    assert spread[0] == pytest.approx(np.sqrt(2.0))
    assert np.isnan(spread[1]) and np.isnan(ci[1])
    # t(0.975, 1) = 12.706
    assert ci[0] == pytest.approx(12.706 * np.sqrt(2.0) / np.sqrt(2.0), rel=1e-3)
    np.testing.assert_array_equal(n, [2, 1, 0])


def test_growth_of_56_percent_after_the_candidate_is_not_a_plateau():
    # each step beyond 0.4 is small beside the steep rise into it (the step-by-step rule of
    # schema 1 found a plateau at 0.4 here), but the depth still grows by 56 % after it
    gamma = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.75, 1.0, 1.3])
    dh = np.array([0.0, 0.5, 2.0, 10.0, 11.2, 12.4, 13.6, 14.8, 15.6]) * 1e-3
    assert dh[-1] / dh[3] == pytest.approx(1.56)
    g_pl, level, reason = thr.gamma_plateau(gamma, dh, noise=1e-4, onset=0.3)
    # not at 0.4: the plateau starts only at 0.75, beyond which the depth grows by < 15 %
    assert reason == "" and g_pl == 0.75 and (dh[-1] - dh[6]) / dh[6] < 0.15
    # without the Gammas past 1.0 there are too few left to call it one
    g_pl, level, reason = thr.gamma_plateau(gamma[:-1], dh[:-1], noise=1e-4, onset=0.3)
    assert np.isnan(g_pl) and np.isnan(level) and "does not reach a plateau" in reason
    # the same curve saturating after 0.4 (within 15 % of the value there) does
    flat = dh.copy()
    flat[4:] = dh[3] * np.array([1.05, 1.1, 1.12, 1.14, 1.15])
    g_pl, level, reason = thr.gamma_plateau(gamma, flat, noise=1e-4, onset=0.3)
    assert reason == "" and g_pl == 0.4 and level == pytest.approx(np.mean(flat[3:]))


def test_plateau_tolerance_is_cumulative_and_relative_to_the_value_there():
    gamma = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    dh = np.array([0.0, 4.0, 10.0, 11.0, 11.9, 11.9]) * 1e-3
    # from 0.3: |11.9 - 10| = 1.9 > 15 % of 10; from 0.4: 0.9 <= 1.65, over 3 Gammas
    g_pl, _, reason = thr.gamma_plateau(gamma, dh, onset=0.2)
    assert reason == "" and g_pl == 0.4
    g_pl, _, _ = thr.gamma_plateau(gamma, dh, onset=0.2, rel_tol=0.2)
    assert g_pl == 0.3
    # a noise allowance above the relative tolerance widens it
    g_pl, _, _ = thr.gamma_plateau(gamma, dh, onset=0.2, noise=0.5e-3)
    assert g_pl == 0.3


@pytest.mark.parametrize("k,n,lo,hi", [(0, 3, 0.0, 0.5615), (3, 3, 0.4385, 1.0), (2, 3, 0.2077, 0.9385),
                                       (5, 10, 0.2366, 0.7634)])
def test_wilson_interval_known_values(k, n, lo, hi):
    p, a, b = thr.wilson_interval(k, n)
    assert p == pytest.approx(k / n)
    assert a == pytest.approx(lo, abs=1e-4) and b == pytest.approx(hi, abs=1e-4)


def test_wilson_interval_of_no_seeds_is_nan_and_arrays_work():
    assert all(np.isnan(v) for v in thr.wilson_interval(0, 0))
    p, lo, hi = thr.wilson_interval(np.array([0, 1, 2]), np.array([2, 2, 2]))
    assert np.allclose(p, [0, 0.5, 1]) and lo[0] == 0.0 and hi[2] == 1.0 and np.all(lo <= p) and np.all(p <= hi)


@pytest.mark.parametrize("table", [((1, 11), (22, 26)), ((3, 0), (0, 3)), ((0, 4), (6, 10)), ((2, 5), (7, 1))])
@pytest.mark.parametrize("alternative", ["two-sided", "greater", "less"])
def test_stratified_exact_test_of_one_stratum_is_fishers(table, alternative):
    from scipy.stats import fisher_exact

    observed, _, p = thr.stratified_exact_test([table], alternative=alternative)
    assert observed == table[0][0]
    assert p == pytest.approx(fisher_exact(table, alternative=alternative)[1], rel=1e-9)


def test_stratified_exact_test_agrees_with_enumerating_every_table_of_the_margins():
    import itertools
    from math import comb

    strata = [((2, 1), (1, 4)), ((0, 3), (2, 2)), ((3, 0), (1, 1))]

    def weight(a, first, events, total):
        return comb(first, a) * comb(total - first, events - a) / comb(total, events)

    margins = [(a + b, a + c, a + b + c + d) for (a, b), (c, d) in strata]
    ranges = [range(max(0, m - (t - f)), min(f, m) + 1) for f, m, t in margins]
    by_total = {}
    for counts in itertools.product(*ranges):
        w = np.prod([weight(a, *m) for a, m in zip(counts, margins)])
        by_total[sum(counts)] = by_total.get(sum(counts), 0.0) + w
    observed = sum(t[0][0] for t in strata)
    greater = sum(w for t, w in by_total.items() if t >= observed)
    two_sided = sum(w for w in by_total.values() if w <= by_total[observed] * (1 + 1e-7))
    expected = sum(f * m / t for f, m, t in margins)
    assert thr.stratified_exact_test(strata, "greater") == pytest.approx((observed, expected, greater))
    assert thr.stratified_exact_test(strata)[2] == pytest.approx(two_sided)


def test_stratified_exact_test_sees_no_contrast_that_only_the_strata_make():
    # group 1 is tested mostly where events are common: pooled it looks different, within a stratum it is not
    from scipy.stats import fisher_exact

    strata = [((9, 1), (1, 0)), ((0, 1), (0, 9))]
    pooled = ((9, 2), (1, 9))
    assert fisher_exact(pooled)[1] < 0.01
    observed, expected, p = thr.stratified_exact_test(strata)
    assert p == pytest.approx(1.0) and observed == pytest.approx(expected, abs=0.5)


def test_stratified_exact_test_leaves_empty_strata_out():
    table = ((2, 5), (7, 1))
    assert thr.stratified_exact_test([table, ((0, 0), (0, 0))]) == pytest.approx(thr.stratified_exact_test([table]))
    assert thr.stratified_exact_test([((0, 0), (0, 0))]) == (0.0, 0.0, 1.0)


def test_stratified_exact_test_names_a_bad_alternative_and_a_negative_count():
    with pytest.raises(ValueError, match="alternative"):
        thr.stratified_exact_test([((1, 1), (1, 1))], alternative="bigger")
    with pytest.raises(ValueError, match="negative"):
        thr.stratified_exact_test([((1, -1), (1, 1))])
