"""The folded tilt (results_schema.tilt) and the regime rule (sinktilt.analysis.regime), on known answers."""

import numpy as np
import pytest

from sinktilt.analysis import regime as reg
from results_schema.tilt import FOLD_PERIOD, fold_intruder_tilt, fold_period, fold_tilt

FREQ = 5.0
T = np.arange(0.0, 6.0 + 1e-9, 0.005)
FLOOR = 4e-3  # depth floor (m)


@pytest.mark.parametrize("raw,folded", [(0.0, 0.0), (12.5, 12.5), (44.0, 44.0), (46.0, 44.0), (79.0, 11.0),
                                        (90.0, 0.0), (137.8, 42.2), (-20.0, 20.0), (180.0, 0.0), (270.5, 0.5)])
def test_square_rotated_by_known_angles(raw, folded):
    assert fold_tilt(raw, 90.0) == pytest.approx(folded, abs=1e-9)
    assert fold_intruder_tilt(raw, "noring") == pytest.approx(folded, abs=1e-9)


def test_ring_is_not_folded_and_nan_stays_nan():
    raw = np.array([0.0, 12.5, 79.0, 137.8, np.nan])
    np.testing.assert_array_equal(fold_intruder_tilt(raw, "ring"), raw)
    assert fold_period("ring") is None and FOLD_PERIOD["noring"] == 90.0
    folded = fold_tilt(raw, 90.0)
    assert np.isnan(folded[-1]) and np.all(folded[:-1] <= 45.0)


def test_unknown_shape_must_be_declared():
    with pytest.raises(KeyError, match="intruder = 'pyramid' is not an intruder shape .*SHAPES"):
        fold_period("pyramid")


def _run(final_raw, immersion_gain, overshoot=0.0, tau=0.5):
    """Raw tilt rising to final_raw (degree), passing final_raw + overshoot; immersion gained (m)."""
    raw = final_raw * -np.expm1(-T / tau) + overshoot * np.exp(-((T - 1.0) / 0.2) ** 2)
    immersion = 1e-3 + immersion_gain * -np.expm1(-2.0 * np.clip(T - 0.2, 0.0, None))
    return raw, immersion


def _regime(raw, immersion, intruder="noring"):
    from sinktilt.analysis import final

    folded = fold_intruder_tilt(raw, intruder)
    fi = final.final_value(T, immersion, FREQ)[0]
    gain = final.gain_after(T, immersion, 1.0 / FREQ, fi)
    return reg.regime(gain, FLOOR, float(np.max(raw)), final.final_value(T, folded, FREQ)[0])


def test_regimes_of_synthetic_series():
    assert _regime(*_run(2.0, 1e-3)) == "at rest"
    assert _regime(*_run(3.0, 15e-3)) == "sinks upright"
    assert _regime(*_run(25.0, 10e-3)) == "tilts"
    assert _regime(*_run(25.0, 1e-3)) == "tilts"  # leaning in place is not at rest
    # a square rolled onto its next face: folded ~0 at the end, but it left its face
    raw, imm = _run(90.0, 12e-3)
    assert fold_intruder_tilt(raw, "noring")[-1] < 1.0
    assert _regime(raw, imm) == "topples"
    # a Ring at 90 degree is not folded: it toppled too
    assert _regime(raw, imm, "ring") == "topples"
    # rocking past 45 degree and back upright counts as toppled
    assert _regime(*_run(3.0, 12e-3, overshoot=50.0)) == "topples"
    # a rock of 12 degree that comes back: not at rest, not tilted
    assert _regime(*_run(3.0, 1e-3, overshoot=9.0)) == "sinks upright"


def test_regime_thresholds_and_unknowns():
    assert reg.regime(1e-3, FLOOR, 9.9, 9.9) == "at rest"
    assert reg.regime(1e-3, FLOOR, 10.0, 9.9) == "sinks upright"
    assert reg.regime(1e-2, FLOOR, 45.0, 10.1) == "tilts"
    assert reg.regime(1e-2, FLOOR, 45.1, 0.0) == "topples"
    assert reg.regime(float("nan"), FLOOR, 50.0, 0.0) == "topples"
    assert reg.regime(float("nan"), FLOOR, 5.0, 5.0) == ""
    assert reg.regime(1e-2, FLOOR, float("nan"), 5.0) == ""
    assert [r for r in reg.REGIMES if reg.is_tilted(r)] == ["topples", "tilts"]


def test_a_body_taller_or_flatter_than_square_folds_over_half_a_turn():
    assert fold_period("noring", aspect=1.0) == 90.0
    assert fold_period("noring", aspect=2.0) == 180.0 == fold_period("noring", aspect=0.5)
    assert fold_period("ring", aspect=2.0) is None
    # a tall body lying on its side is tilted by 90 degree, not upright
    assert fold_intruder_tilt(90.0, "noring", aspect=2.0) == 90.0
    assert fold_intruder_tilt(90.0, "noring") == 0.0
    assert fold_intruder_tilt(178.0, "noring", aspect=2.0) == pytest.approx(2.0)


def test_the_rotation_since_the_start_is_the_angle_the_axis_turned():
    from results_schema.tilt import rotation_since_start
    # a body leaning 14 degree that keeps its lean has not turned
    np.testing.assert_allclose(rotation_since_start([14.0, 14.0, 14.0], [0.0, 0.0, 0.0]), 0.0, atol=1e-6)
    # in the plane: leaning 10 degree one way, then 10 degree the other way, is a 20 degree turn
    np.testing.assert_allclose(rotation_since_start([10.0, 0.0, 10.0], [0.0, 0.0, 180.0]), [0.0, 10.0, 20.0],
                               atol=1e-6)
    # an upright start: the rotation is the raw tilt, whatever the (undefined) azimuth of the start
    np.testing.assert_allclose(rotation_since_start([0.0, 30.0, 91.0], [123.0, 0.0, 180.0]), [0.0, 30.0, 91.0],
                               atol=1e-6)
    # 3D: tilted 30 degree at azimuth 0, then 30 degree at azimuth 90: the axes are 41.4 degree apart
    assert rotation_since_start([30.0, 30.0], [0.0, 90.0])[1] == pytest.approx(41.41, abs=0.01)
    # NaN where the tilt is; without an azimuth (an older study) the raw tilt
    assert np.isnan(rotation_since_start([np.nan, 5.0, np.nan], [np.nan, 0.0, 0.0])).tolist() == [True, False, True]
    np.testing.assert_array_equal(rotation_since_start([3.0, 7.0]), [3.0, 7.0])


def test_a_leaning_body_that_keeps_its_lean_sinks_upright_and_one_that_turns_tilts():
    from sinktilt.analysis.pipeline import analyze_run
    lean = np.full(T.shape, 14.0)
    depth = 0.01 * -np.expm1(-2.0 * T)
    immersion = 1e-3 + depth
    still = analyze_run(T, depth, lean, FREQ, immersion=immersion, rotation=np.zeros(T.shape))
    assert still["start_tilt"] == pytest.approx(14.0) and still["final_tilt_folded"] == pytest.approx(14.0)
    assert still["max_rotation"] == 0.0 and np.isnan(still["tilt_passage_time"])
    assert reg.regime(still["immersion_after_startup"], FLOOR, still["max_rotation"],
                      still["final_rotation_folded"]) == "sinks upright"
    # the same body turning 20 degree more, linearly over 2 s: it passes 10 degree at 1 s
    turn = np.clip(10.0 * T, 0.0, 20.0)
    moved = analyze_run(T, depth, lean + turn, FREQ, immersion=immersion, rotation=turn)
    assert moved["tilt_passage_time"] == pytest.approx(1.0, abs=1e-6) and np.isnan(moved["topple_passage_time"])
    assert moved["record_end"] == pytest.approx(T[-1])
    assert reg.regime(moved["immersion_after_startup"], FLOOR, moved["max_rotation"],
                      moved["final_rotation_folded"]) == "tilts"


def test_first_passage_interpolates_and_censors():
    from sinktilt.analysis.final import first_passage
    t = np.array([0.0, 1.0, 2.0, 3.0])
    assert first_passage(t, [0.0, 4.0, 12.0, 8.0], 10.0) == pytest.approx(1.75)
    assert first_passage(t, [11.0, 4.0, 12.0, 8.0], 10.0) == 0.0
    assert np.isnan(first_passage(t, [0.0, 4.0, 9.9, np.nan], 10.0))


def test_count_judges_the_included_runs_with_a_regime_only():
    from sinktilt.analysis.regime import TILTED, count
    regimes = np.array([["topples", "tilts", "", "sinks upright"], ["tilts", "topples", "topples", "at rest"]])
    included = np.array([[1, 1, 1, 0], [1, 0, 1, 1]])
    k, n = count(regimes, included, TILTED)
    assert k.tolist() == [2, 2] and n.tolist() == [2, 3]
    k, n = count(regimes, included, "topples", axis=None)
    assert (int(k), int(n)) == (2, 5)
