"""Known answers for per-run values (sinktilt.analysis.cycles, sinktilt.analysis.final)."""

import numpy as np
import pytest

from sinktilt.analysis import cycles, final

FREQ = 5.0
PERIOD = 1.0 / FREQ
T = np.arange(0.0, 8.0 + 1e-9, 0.005)
H, RATE = 0.04, 1.5  # final depth (m), 1/s
# The mean of exp(-a t) over one cycle centred on t is exp(-a t) * S.
S = np.sinh(RATE * PERIOD / 2) / (RATE * PERIOD / 2)


def _depth(seed=0, osc=5e-4, noise=2e-4):
    rng = np.random.default_rng(seed)
    return H * -np.expm1(-RATE * T) + osc * np.sin(2 * np.pi * FREQ * T) + rng.normal(0, noise, T.size)


def test_cycle_means_cancel_the_oscillation_and_drop_partial_cycles():
    t = np.arange(0.0, 2.1 + 1e-9, 0.005)  # 10.5 cycles recorded
    y = 3.0 + 0.7 * np.sin(2 * np.pi * FREQ * t + 0.4) + 0.2 * np.cos(4 * np.pi * FREQ * t)
    tm, m, s = cycles.cycle_means(t, y, FREQ)
    assert tm.size == 10
    np.testing.assert_allclose(tm, (np.arange(10) + 0.5) * PERIOD)
    np.testing.assert_allclose(m, 3.0, atol=1e-12)
    assert np.all(s > 0.4)


def test_cycle_means_exact_for_uneven_sampling():
    # 4.96 ms does not divide 0.2 s; the record ends at 0.3968 s yet covers two
    # cycles (the collector's grid of the smoke preset)
    t = np.arange(81) * 0.00496
    y = 2.0 + 0.5 * t + 0.7 * np.sin(2 * np.pi * FREQ * t + 0.4)
    tm, m, _ = cycles.cycle_means(t, y, FREQ)
    assert m.size == 2
    np.testing.assert_allclose(m, 2.0 + 0.5 * tm, atol=3e-3)


def test_cycle_means_nan_cycle():
    y = np.ones_like(T)
    y[(T >= 1.0) & (T < 1.2)] = np.nan
    _, m, _ = cycles.cycle_means(T, y, FREQ)
    assert np.isnan(m[5]) and m.size == 40
    np.testing.assert_allclose(m[:5], 1.0, rtol=1e-12)


def test_final_value_and_spread():
    mean, std, n = final.final_value(T, _depth(), FREQ)
    assert n == 5
    assert mean == pytest.approx(H, abs=1e-4)
    assert 0 < std < 1e-4
    # a short record averages at most its last quarter
    short = T <= 1.6
    assert final.final_value(T[short], _depth()[short], FREQ)[2] == 2


def test_sink_time_band_known_answer():
    # |m - H| = H S exp(-a t) reaches the 5 % band at ln(S / 0.05) / a
    expected = np.log(S / final.REL_BAND) / RATE
    for seed in range(3):
        assert final.sink_time(T, _depth(seed), FREQ) == pytest.approx(expected, abs=0.05)


def test_sink_time_cyclic_known_answer():
    # cycle-to-cycle change 2 H S sinh(a T / 2) exp(-a t) at the boundary t
    tol = final.REL_TOL * H
    expected = np.log(2 * H * S * np.sinh(RATE * PERIOD / 2) / tol) / RATE
    # noise on a cycle-to-cycle change shifts the crossing: within one cycle
    for seed in range(3):
        assert final.sink_time_cyclic(T, _depth(seed), FREQ) == pytest.approx(expected, abs=PERIOD)


def test_tilt_time_known_answer():
    rng = np.random.default_rng(4)
    theta_f, tau = 25.0, 0.5
    theta = theta_f * -np.expm1(-T / tau) + 0.5 * np.sin(2 * np.pi * FREQ * T) + rng.normal(0, 0.2, T.size)
    s = np.sinh(PERIOD / (2 * tau)) / (PERIOD / (2 * tau))
    assert final.tilt_time(T, theta, FREQ) == pytest.approx(tau * np.log(s / final.REL_BAND), abs=0.05)
    tol = final.REL_TOL * theta_f
    cyc = tau * np.log(2 * theta_f * s * np.sinh(PERIOD / (2 * tau)) / tol)
    assert final.tilt_time_cyclic(T, theta, FREQ) == pytest.approx(cyc, abs=PERIOD)


def test_no_motion_settles_at_once_and_steady_drift_never():
    rng = np.random.default_rng(7)
    still = rng.normal(0, 2e-4, T.size)
    assert final.sink_time(T, still, FREQ) == 0.0
    assert final.sink_time_cyclic(T, still, FREQ) == pytest.approx(0.5 * PERIOD + 0.5 * PERIOD)
    drift = 0.005 * T  # 1 mm per cycle, never cyclic
    assert np.isnan(final.sink_time_cyclic(T, drift, FREQ))
    assert np.isnan(final.sink_time(T, drift, FREQ))


def test_initial_sink_velocity():
    for seed in range(3):
        v0 = final.initial_sink_velocity(T, _depth(seed), FREQ)
        assert v0 == pytest.approx(H * RATE, rel=0.03)
    # a record of one or two cycles: a lower degree, still exact for a straight line
    for n_cycles in (1, 2):
        t = np.arange(0.0, n_cycles * PERIOD, 0.005)
        line = 0.02 * t + 1e-3 * np.sin(2 * np.pi * FREQ * t)
        assert cycles.initial_slope(t, line, freq=FREQ) == pytest.approx(0.02, rel=1e-3)
    # without the frequency: raw polynomial over the first 10 % of the record
    clean = H * -np.expm1(-RATE * T)
    assert cycles.initial_slope(T, clean) == pytest.approx(H * RATE, rel=0.01)


def test_fast_slow_split_known_answer():
    # the cycle-averaged rate falls below 10 % of v0 at ln(10 c) / a, depth 0.9 H
    c = 2 * S * np.sinh(RATE * PERIOD / 2) / (RATE * PERIOD)
    split = final.fast_slow_split(T, _depth(1), FREQ)
    assert split["fast_sink_time"] == pytest.approx(np.log(10 * c) / RATE, abs=0.1)
    assert split["fast_sink_depth"] == pytest.approx(0.9 * H, rel=0.03)
    assert split["creep_depth"] == pytest.approx(0.1 * H, rel=0.3)
    assert split["creep_rate"] > 0
    # a run that does not sink has no fast stage
    rng = np.random.default_rng(2)
    assert np.isnan(final.fast_slow_split(T, -1e-3 * np.ones_like(T) + rng.normal(0, 1e-5, T.size),
                                          FREQ)["fast_sink_time"])


def test_final_rate_known_answer():
    # exponential approach: the cycle means of the last 10 cycles (mid-times
    # 6.1 ... 7.9 s) are H (1 - S exp(-RATE t)); the rate is their line's slope
    rate = final.final_rate(T, _depth(osc=5e-4, noise=0.0), FREQ)
    tm = 6.1 + PERIOD * np.arange(10)
    expected = np.polyfit(tm, H * (1 - S * np.exp(-RATE * tm)), 1)[0]
    assert rate == pytest.approx(expected, rel=1e-3)
    # a steady creep of 1 mm/s on top of an oscillation is recovered exactly
    steady = 1e-3 * T + 5e-4 * np.sin(2 * np.pi * FREQ * T)
    assert final.final_rate(T, steady, FREQ) == pytest.approx(1e-3, rel=1e-6)
    # no whole cycles: undefined
    assert np.isnan(final.final_rate(T[:20], steady[:20], FREQ))


def test_final_rotation_rate_known_answer():
    """2 deg/s under a cyclic wobble is 2.0 deg/s; only the last 2 s of whole cycles count."""
    wobble = 8.0 * np.sin(2 * np.pi * FREQ * T + 0.4) + 3.0 * np.cos(4 * np.pi * FREQ * T)
    rate, why = final.final_rotation_rate(T, 2.0 * T + wobble, FREQ)
    assert rate == pytest.approx(2.0, abs=1e-9) and why == ""
    # 10 deg/s up to 6 s, then 2 deg/s: a window longer than 2 s, or not at the end, sees the faster turning
    theta = np.where(T < 6.0, 10.0 * T, 60.0 + 2.0 * (T - 6.0)) + wobble
    assert final.final_rotation_rate(T, theta, FREQ)[0] == pytest.approx(2.0, abs=1e-9)
    assert final.final_rotation_rate(T, theta, FREQ, window=4.0)[0] > 4.0
    # a body turning back is negative: the sign is kept, the report takes |rate|
    assert final.final_rotation_rate(T, 30.0 - 1.5 * T, FREQ)[0] == pytest.approx(-1.5, abs=1e-9)
    # a partial last cycle is dropped: the window ends with the last whole cycle (8 s of 8.1 s)
    longer = np.arange(0.0, 8.1 + 1e-9, 0.005)
    theta = np.where(longer < 8.0, 2.0 * longer, 16.0 + 50.0 * (longer - 8.0))
    assert final.final_rotation_rate(longer, theta, FREQ)[0] == pytest.approx(2.0, abs=1e-9)


def test_final_rotation_rate_is_nan_with_its_reason_for_a_short_record():
    theta = 2.0 * T
    rate, why = final.final_rotation_rate(T[:300], theta[:300], FREQ)  # 7 whole cycles, 1.4 s
    assert np.isnan(rate) and why == "the record's whole cycles span 1.4 s, less than the 2 s window"
    rate, why = final.final_rotation_rate(T[:20], theta[:20], FREQ)
    assert np.isnan(rate) and why == "no whole shaking cycle"
    # a rotation lost over the last 2 s but for two cycles: too few to fit
    gappy = np.where((T > 6.0) & (T < 7.6), np.nan, theta)
    rate, why = final.final_rotation_rate(T, gappy, FREQ)
    assert np.isnan(rate) and why == "fewer than 3 cycles with a finite rotation in the last 2 s"
    # a record of exactly the window (the default study's 2 s) has its rate
    two = T[T <= 2.0 + 1e-9]
    assert final.final_rotation_rate(two, 2.0 * two, FREQ) == (pytest.approx(2.0, abs=1e-9), "")


def test_window_slope_takes_the_cycles_inside_the_open_window():
    tm = (np.arange(10) + 0.5) * PERIOD
    y = np.where(tm < 1.0, 0.0, 5.0 * tm)
    assert cycles.window_slope(tm, y, (1.0, 2.0)) == pytest.approx(5.0)
    assert cycles.window_slope(tm, y, (0.0, 1.0)) == pytest.approx(0.0)
    # two finite means are no trend
    assert np.isnan(cycles.window_slope(tm, np.where(tm > 1.5, y, np.nan), (1.0, 2.0)))


def test_rocking_amplitude_is_told_from_a_steady_lean():
    from sinktilt.analysis.cycles import oscillation_amplitude
    lean = 12.0 + 0.0 * T
    rocking = 20.0 + 15.0 * np.sin(2 * np.pi * FREQ * T + 0.3) + 0.5 * T  # rocks, and drifts
    assert oscillation_amplitude(T, lean, FREQ) == pytest.approx(0.0, abs=1e-12)
    assert oscillation_amplitude(T, rocking, FREQ) == pytest.approx(15.0, rel=0.01)


def test_gain_after_a_time():
    y = 0.01 + 0.002 * T  # 1 cm at once, then 2 mm/s
    assert final.gain_after(T, y, 0.2, float(y[-1])) == pytest.approx(0.002 * (8.0 - 0.2))
    assert np.isnan(final.gain_after(T, y, 9.0, float(y[-1])))
    assert np.isnan(final.gain_after(T, y, 0.2, float("nan")))


def test_final_immersion_against_a_synthetic_surface():
    # the base sinks as the depth; the local surface beside it falls by 4 mm (compaction):
    # immersion = surface_z - base_z ends at H - 4 mm, by the same final-value rule as the depth
    surface_z = 0.05 - 0.004 * -np.expm1(-RATE * T)
    base_z = 0.05 - _depth(seed=3)
    immersion = surface_z - base_z
    value, spread, n = final.final_value(T, immersion, FREQ)
    assert value == pytest.approx(H - 0.004, abs=2e-4) and n == final.FINAL_CYCLES and spread < 1e-4
    depth_value = final.final_value(T, _depth(seed=3), FREQ)[0]
    assert depth_value - value == pytest.approx(0.004, abs=1e-5)
    # and the part gained after a start-up of one cycle
    gain = final.gain_after(T, immersion, PERIOD, value)
    assert gain == pytest.approx((H - 0.004) * np.exp(-RATE * PERIOD), abs=5e-4)
    # without a recorded immersion (older studies): NaN, not an error
    assert np.isnan(final.final_value(T, np.full(T.shape, np.nan), FREQ)[0])
