"""sinktilt.analysis.yield_margin and sinktilt.analysis.pivot (issue 30): the margin derived from the bed's yield.

Each moment is checked against the forces it stands for, computed here
another way: the pressures integrated over the immersed part, and a pivot
recovered from a body turned about a known point.
"""

import math

import numpy as np
import pytest

from sinktilt.analysis import pivot, tilt_onset, yield_margin
from sinktilt.analysis.regime import AT_REST, SINKS_UPRIGHT, TILTS, TOPPLES

SQUARE = tilt_onset.Block(0.04, 0.04)


def test_rankine_coefficients_are_the_textbook_ones():
    # phi = 30 degrees: K_p = 3, K_a = 1/3 (Rankine's theory, e.g. Craig's Soil Mechanics)
    assert yield_margin.rankine(math.tan(math.radians(30.0))) == pytest.approx((3.0, 1.0 / 3.0))
    assert yield_margin.rankine(0.0) == (1.0, 1.0)          # a frictionless bed: a fluid's pressure
    with pytest.raises(ValueError, match="mu"):
        yield_margin.rankine(-0.1)


@pytest.mark.parametrize("aspect, s", [(1.0, 0.25), (0.5, 0.6), (2.0, 0.4)])
def test_the_buoyant_righting_moment_is_the_displaced_bed_turned_about_the_base(aspect, s):
    """The immersed part of the body turned by a small theta about its base's middle, integrated column by column."""
    block = tilt_onset.Block(0.04, aspect * 0.04)
    w, h = block.width, block.total_height
    depth, theta = s * h, 1e-3
    # in space z' = z cos theta - x sin theta: the column at body x is immersed up to L(x) above the base
    x = np.linspace(-w / 2, w / 2, 200001)
    length = np.minimum(h, (depth + x * math.sin(theta)) / math.cos(theta))
    # the displaced bed's weight (rho g = 1) acts up at the immersed part's centroid: its moment about the pivot
    # is the integral of the space x, x cos theta + z sin theta, over the immersed part
    righting = np.trapezoid(x * math.cos(theta) * length + math.sin(theta) * length ** 2 / 2.0, x) / theta
    assert yield_margin.buoyant_righting(block, depth) == pytest.approx(righting, rel=2e-3)
    assert yield_margin.overturning(block) == pytest.approx(w * h * h / 2.0)
    f = 6.0 * aspect ** 2 / (1.0 + 6.0 * s * s * aspect ** 2)
    assert yield_margin.instability(block, depth) == pytest.approx(f)


def test_the_side_moment_is_the_earth_pressure_integrated_over_the_immersed_sides():
    depth, mu = 0.012, 0.3
    passive, active = yield_margin.rankine(mu)
    z = np.linspace(0.0, depth, 20001)                         # depth below the surface
    lateral = np.trapezoid((passive - active) * z * (depth - z), z)          # about the base, d - z above it
    # each side's normal force times mu, at W / 2 from the pivot
    shear = mu * (np.trapezoid(passive * z, z) + np.trapezoid(active * z, z)) * SQUARE.width / 2.0
    assert yield_margin.side_moment(SQUARE, depth, mu, wall_friction=False) == pytest.approx(lateral, rel=1e-6)
    assert yield_margin.side_moment(SQUARE, depth, mu) == pytest.approx(lateral + shear, rel=1e-6)
    assert yield_margin.side_moment(SQUARE, depth, 0.0) == 0.0


def test_the_margins_and_the_base_share_are_the_moments_over_the_righting_ones():
    depth, mu, theta = 0.01, 0.25, math.radians(10.0)
    s = depth / SQUARE.total_height
    side = yield_margin.side_moment(SQUARE, depth, mu)
    righting = yield_margin.buoyant_righting(SQUARE, depth)
    assert yield_margin.base_margin(SQUARE, depth, mu, theta) == pytest.approx(1.0 + side / (righting * theta))
    # the floating model's terms: over m g BM theta with BM = W^2 / (12 s H)
    bm = SQUARE.width ** 2 / (12.0 * s * SQUARE.total_height)
    expected = 1.0 + side / (SQUARE.width * SQUARE.total_height * bm * theta)
    assert yield_margin.floating_frame_margin(SQUARE, depth, mu, theta) == pytest.approx(expected)
    assert math.isnan(yield_margin.floating_frame_margin(SQUARE, 0.0, mu, theta))
    # the unbuoyed weight on rigid ground, at half the base's width
    rigid = yield_margin.rigid_base_moment(SQUARE, depth)
    assert rigid == pytest.approx((1.0 - s) * SQUARE.width * SQUARE.total_height * SQUARE.width / 2.0)
    share = yield_margin.base_share_needed(SQUARE, depth, mu, theta)
    net = (yield_margin.overturning(SQUARE) - righting) * theta - side
    assert share == pytest.approx(net / rigid) and 0.0 < share < 1.0
    # a flat plate (H / W = 0.25) half immersed is stable on the buoyancy alone: nothing is asked of its base
    plate = tilt_onset.Block(0.08, 0.02)
    assert yield_margin.instability(plate, 0.01) < 1.0 and yield_margin.base_share_needed(plate, 0.01, mu) == 0.0


def test_the_balance_about_the_base_is_the_floating_rule_with_its_own_ratio_and_margin():
    footed = tilt_onset.Block(0.04, 0.04, feet=(2, 2))
    plate = tilt_onset.Block(0.08, 0.02)
    slide = 0.25
    assert yield_margin.predict_about_base(SQUARE, 0.2, 0.01, 0.25, slide) == AT_REST
    # the square is unstable about its base by F = 4.36 at s = 0.25; its sides' yield holds 1.57 of it
    assert yield_margin.instability(SQUARE, 0.01) == pytest.approx(6.0 / (1.0 + 6.0 / 16.0))
    assert yield_margin.base_margin(SQUARE, 0.01, 0.25) == pytest.approx(1.574, abs=1e-3)
    assert yield_margin.predict_about_base(SQUARE, 0.6, 0.01, 0.25, slide) == TOPPLES
    assert yield_margin.predict_about_base(plate, 0.6, 0.01, 0.25, slide) == SINKS_UPRIGHT
    wide_footed = tilt_onset.Block(0.08, 0.02, feet=(1, 1))
    assert yield_margin.predict_about_base(wide_footed, 0.6, 0.012, 0.25, slide) == TILTS
    assert yield_margin.predict_about_base(footed, 0.6, 0.01, 0.25, slide) == TOPPLES


FREQ = 5.0
T = np.arange(0.0, 6.0 + 1e-9, 0.005)


def _turned_about(pivot_height, centre_height=0.02, rate_deg=12.0, drift=0.0, plateau=None):
    """A body turning about a point ``pivot_height`` above its lowest point, unevenly (``rate_deg`` /s on
    average, as a shaken body does) and up to ``plateau`` degrees if given, drifting sideways at ``drift``
    (m/s), with the walls' oscillation on its x: (centre x, centre z, base z, tilt, azimuth)."""
    phi = np.radians(rate_deg) * (T + 0.9 * np.sin(2 * np.pi * 0.4 * T) / (2 * np.pi * 0.4))
    if plateau is not None:
        phi = np.minimum(phi, np.radians(plateau))
    arm = centre_height - pivot_height
    wobble = 0.5e-3 * np.sin(2 * np.pi * FREQ * T)
    x = 0.1 + arm * np.sin(phi) + wobble + drift * T
    base = 0.05 - pivot_height * (1 - np.cos(phi))
    centre = base + centre_height * np.cos(phi)
    return x, centre, base, np.degrees(phi), np.zeros_like(T)


@pytest.mark.parametrize("height", [0.0, 0.008, -0.01])
def test_the_pivot_is_found_where_the_body_turns(height):
    got, centre, reason = pivot.pivot_height(T, FREQ, *_turned_about(height))
    assert reason == "" and centre == pytest.approx(0.02)
    assert got == pytest.approx(height, abs=5e-4)


def test_a_sideways_drift_is_not_taken_for_a_lower_pivot():
    """A body drifting 2 mm/s towards its lean as it turns about its base: the fit's drift takes it."""
    got, _, reason = pivot.pivot_height(T, FREQ, *_turned_about(0.0, drift=2e-3))
    assert reason == "" and got == pytest.approx(0.0, abs=5e-4)


def test_the_fit_ends_with_the_turn():
    """A body that turns to 20 degrees and then only drifts: the drift after the turn does not count."""
    x, cz, bz, tilt, azimuth = _turned_about(0.008, plateau=20.0)
    after = tilt >= 20.0 - 1e-9
    x = np.where(after, x + 5e-3 * (T - T[after][0]), x)
    got, _, reason = pivot.pivot_height(T, FREQ, x, cz, bz, tilt, azimuth)
    # (the cycle in which the turn ends holds a little of the drift after it: 1 mm of a 20 mm centre height)
    assert reason == "" and got == pytest.approx(0.008, abs=1e-3)
    # nor does the turn past the topple angle: a body that rolls over keeps to its first 45 degrees
    x, cz, bz, tilt, azimuth = _turned_about(0.008, rate_deg=30.0)
    rolled = np.radians(tilt) > np.radians(45.0)
    x = np.where(rolled, x + 0.05 * np.sin(np.radians(tilt) - np.radians(45.0)), x)
    assert pivot.pivot_height(T, FREQ, x, cz, bz, tilt, azimuth)[0] == pytest.approx(0.008, abs=5e-4)


def test_a_body_leaning_the_other_way_has_the_same_pivot():
    x, cz, bz, tilt, azimuth = _turned_about(0.008)
    mirrored = 0.2 - x
    got, _, _ = pivot.pivot_height(T, FREQ, mirrored, cz, bz, tilt, azimuth + 180.0)
    assert got == pytest.approx(0.008, abs=5e-4)


def test_the_pivot_says_why_not():
    x, cz, bz, tilt, azimuth = _turned_about(0.0, rate_deg=1.0)        # 6 degrees in 6 s
    assert pivot.pivot_height(T, FREQ, x, cz, bz, tilt, azimuth)[2] == "never turned 10 degree"
    x, cz, bz, tilt, azimuth = _turned_about(0.0, rate_deg=100.0)      # past 45 degrees within half a second
    assert pivot.pivot_height(T, FREQ, x, cz, bz, tilt, azimuth)[2] == (
        "its turn ended (at its largest, or past 45 degree) within 4 cycles")


def test_a_square_is_stable_about_its_base_only_when_nearly_immersed():
    """F = 1 at s = sqrt(5/6): below it the square tips on its buoyancy alone; a flat plate never asks the base."""
    h = SQUARE.total_height
    assert yield_margin.instability(SQUARE, math.sqrt(5.0 / 6.0) * h) == pytest.approx(1.0)
    assert yield_margin.instability(SQUARE, 0.9 * h) > 1.0 > yield_margin.instability(SQUARE, 0.95 * h)
    assert yield_margin.base_share_needed(SQUARE, 0.95 * h, 0.0) == 0.0
    # a tower of H = 8 W barely immersed: at 10 degrees its centre is past its base's edge (atan(1/8) = 7.1
    # degrees), so not even rigid ground holds it
    tower = tilt_onset.Block(0.01, 0.08)
    assert yield_margin.base_share_needed(tower, 0.004, 0.25) > 1.0


def test_coulomb_passive_pressure_is_rankines_on_a_smooth_wall_and_the_textbook_value_with_friction():
    mu = math.tan(math.radians(30.0))
    assert yield_margin.coulomb_passive(mu, 0.0) == pytest.approx(yield_margin.rankine(mu)[0])
    # phi = 30, delta = 15 degrees: K_p = 4.98 (Coulomb's passive coefficient for a vertical wall and a level
    # bed, as tabulated in Das, Principles of Foundation Engineering), whose normal component is K_p cos delta
    got = yield_margin.coulomb_passive(mu, math.tan(math.radians(15.0)))
    assert got / math.cos(math.radians(15.0)) == pytest.approx(4.98, abs=0.01)


def test_the_claims_script_refuses_a_study_without_one_friction(monkeypatch):
    """It names what it found instead of assuming a friction."""
    import os
    import sys
    import xarray as xr
    monkeypatch.syspath_prepend(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "validation"))
    import yield_margin_claims
    with pytest.raises(SystemExit, match="records no 'friction'"):
        yield_margin_claims.contact_friction(xr.Dataset())
    with pytest.raises(SystemExit, match=r"several friction \(\[0.3, 0.5\]\)"):
        yield_margin_claims.contact_friction(xr.Dataset(dict(friction=("variant", [0.3, 0.5]))))
    assert yield_margin_claims.contact_friction(xr.Dataset(dict(friction=("variant", [0.3, 0.3])))) == 0.3


def test_an_immersion_that_is_not_a_number_is_refused_and_a_full_one_asks_nothing_of_the_base():
    with pytest.raises(ValueError, match="depth: nan is not an immersion"):
        yield_margin.predict_about_base(SQUARE, 0.6, float("nan"), 0.25, 0.25)
    # fully immersed the square is stable on the buoyancy alone (F < 1), and its base carries nothing
    assert yield_margin.instability(SQUARE, SQUARE.total_height) < 1.0
    assert yield_margin.rigid_base_moment(SQUARE, SQUARE.total_height) == 0.0
    assert yield_margin.base_share_needed(SQUARE, SQUARE.total_height, 0.25) == 0.0
    # so is any body fully immersed, however tall: F = 6 k / (1 + 6 k) with k = (H/W)^2
    tower = tilt_onset.Block(0.01, 0.08)
    assert yield_margin.instability(tower, tower.total_height) == pytest.approx(384.0 / 385.0)
    assert yield_margin.base_share_needed(tower, tower.total_height, 0.0) == 0.0


def test_a_steady_turn_cannot_tell_a_pivot_from_a_drift():
    phi = np.radians(12.0) * T                                  # a turn at a constant rate
    x = 0.1 + 0.02 * np.sin(phi) + 1e-3 * T
    base = np.full(T.size, 0.05)
    got, _, reason = pivot.pivot_height(T, FREQ, x, base + 0.02 * np.cos(phi), base, np.degrees(phi),
                                        np.zeros_like(T))
    assert math.isnan(got) and reason.startswith("its turn was too steady to tell a pivot from a drift")
