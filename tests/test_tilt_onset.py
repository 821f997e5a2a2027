"""The tilt and topple model (sinktilt/analysis/tilt_onset.py): its limits, and its fit recovering a known φ."""

import math

import pytest

from sinktilt.analysis import tilt_onset as T

W = 0.04
D = 0.004


def test_the_block_knows_its_envelope():
    flat, feet = T.Block(W, W), T.Block(W, W, feet=(2, 2))
    assert flat.z_com == pytest.approx(W / 2) and flat.volume == pytest.approx(W * W)
    assert feet.volume == pytest.approx(W * W + 2 * (2 * D) ** 2)
    assert feet.total_height == pytest.approx(W + 2 * D) and feet.z_com > W / 2 + D
    area, z_b = feet.immersed(2 * D)         # the feet only
    assert area == pytest.approx(2 * (2 * D) ** 2) and z_b == pytest.approx(D)
    area, z_b = flat.immersed(W / 2)
    assert area == pytest.approx(W * W / 2) and z_b == pytest.approx(W / 4)
    assert T.Block(W, W, feet=(0, 2)).feet == (2, 0)   # the deeper foot is the left one


def test_a_dry_flat_square_topples_only_past_the_tipping_ratio_and_slides_first():
    flat = T.Block(W, W)
    # no immersion: lambda = 1, the classic W / 2 z_c = 1 for a square
    assert T.gamma_topple(flat, 0.0, 1.0, 0.2) == pytest.approx(1.0)
    assert T.predict(flat, 1.2, 0.0, 1.0, 0.2) == "sinks upright"       # its base slides first (mu_b 0.3)
    assert T.predict(flat, 0.1, 0.0, 1.0, 0.2) == "at rest"
    # immersed, the fluid carries part of the weight and the threshold falls
    assert T.gamma_topple(flat, W / 2, 1.0, 0.2) < T.gamma_topple(flat, W / 4, 1.0, 0.2) < 1.0


def test_taller_bodies_topple_sooner_and_footed_ones_tilt_from_sliding_on():
    onsets = [T.gamma_topple(T.Block(W, a * W), a * W / 2, 1.0, 0.2) for a in (0.5, 1.0, 2.0)]
    assert onsets[0] > onsets[1] > onsets[2]
    feet = T.Block(W, W, feet=(2, 2))
    assert T.predict(feet, 0.25, 0.01, 1.0, 0.2) == "tilts"
    assert T.predict(feet, 0.15, 0.01, 1.0, 0.2) == "at rest"
    tall = T.Block(W, 2 * W)
    assert T.gamma_topple(tall, W, 1.0, 0.2) == pytest.approx(0.30)   # H/W = 2, half immersed: = mu_b
    assert T.predict(tall, 0.5, W, 1.0, 0.2) == "topples"


@pytest.mark.parametrize("aspect, feet, quarter, half", [
    # the referee's table (docs/regime.md), computed independently: phi = 1, Gamma_s = 0.2, immersed to
    # a quarter and a half of the envelope's height
    (0.5, (0, 0), 1.51, 1.05), (1.0, (0, 0), 0.76, 0.55), (1.0, (2, 2), 0.64, 0.47), (2.0, (0, 0), 0.39, 0.30),
    (2.0, (4, 4), 0.33, 0.26), (0.5, (4, 4), 0.80, 0.66)])
def test_the_topple_threshold_matches_an_independent_calculation(aspect, feet, quarter, half):
    block = T.Block(W, aspect * W, feet=feet)
    for share, expected in ((0.25, quarter), (0.5, half)):
        assert T.gamma_topple(block, share * block.total_height, 1.0, 0.2) == pytest.approx(expected, abs=0.006)


def test_floating_stability_the_parameter_free_diagnostic():
    assert not T.floating_unstable(T.Block(W, W / 2), W / 4)        # a wide block floats upright
    assert T.floating_unstable(T.Block(W, W), W / 2)                  # (1)^2 < 6 * 0.25
    assert not T.floating_unstable(T.Block(W, W), 0.1 * W)            # 1 > 6 * 0.09
    assert T.floating_unstable(T.Block(W, 2 * W), 0.2 * W)


def test_the_fit_recovers_phi_from_a_map_the_model_made_and_scores_the_rest():
    shapes = [T.Block(W, a * W, feet=f) for a in (0.5, 1.0, 2.0) for f in ((0, 0), (1, 1), (2, 2), (4, 4))]
    gammas = [0.15, 0.3, 0.5, 0.8, 1.2]
    truth, slide = 0.6, 0.2
    cases = []
    for b in shapes:
        for g in gammas:
            depth = min(0.8, 0.3 + 0.3 * g) * b.total_height
            regime = T.predict(b, g, depth, truth, slide)
            n = 3
            cases.append((b, g, depth, n, n if regime in ("tilts", "topples") else 0, n if regime == "topples" else 0))
    assert 0 < sum(c[5] for c in cases) < 3 * len(cases)        # some topple, some do not
    train = [c for c in cases if c[0].height == W]
    test = [c for c in cases if c[0].height != W]
    phi, (lo, hi), loss = T.fit_phi(train, slide)
    assert lo <= truth <= hi
    assert T.score(train, phi, slide)[1] == 1.0
    assert T.score(test, phi, slide)[1] >= 0.9
    assert math.isfinite(loss)


def test_the_floating_margin_is_one_at_neutral_stability_and_the_floating_model_topples_past_its_margin():
    square = T.Block(W, W)
    # 6 s (1 - s) (H/W)^2: half immersed, 1.5; neutral (= 1) where 6 s (1 - s) = 1
    assert T.floating_margin(square, W / 2) == pytest.approx(1.5)
    s = (1 - math.sqrt(1 - 4 / 6.0)) / 2
    assert T.floating_margin(square, s * W) == pytest.approx(1.0)
    assert T.floating_margin(T.Block(W, 2 * W), W) == pytest.approx(6.0)      # H/W = 2 half immersed
    # feet raise the envelope's height, and with it the margin at the same immersed fraction
    feet = T.Block(W, W, feet=(4, 4))
    assert T.floating_margin(feet, feet.total_height / 2) > T.floating_margin(square, W / 2)
    slide = 0.25
    assert T.predict_floating(square, 0.2, W / 2, 1.2, slide) == "at rest"
    assert T.predict_floating(square, 0.6, W / 2, 1.2, slide) == "topples"          # 1.5 > 1.2
    assert T.predict_floating(square, 0.6, W / 2, 2.0, slide) == "sinks upright"          # 1.5 < 2
    assert T.predict_floating(T.Block(W, W, feet=(2, 2)), 0.6, 0.2 * W, 2.0, slide) == "tilts"


def test_an_upright_cylinders_floating_margin_is_four_thirds_the_rectangles():
    """8 s (1 - s) (H/D)^2: half immersed with H = D, 2 against the square's 1.5; neutral where 8 s (1 - s) = 1."""
    assert T.cylinder_floating_margin(W, W, W / 2) == pytest.approx(2.0)
    assert T.cylinder_floating_margin(W, W, W / 2) == pytest.approx(4 / 3.0 * T.floating_margin(T.Block(W, W), W / 2))
    s = (1 - math.sqrt(1 - 4 / 8.0)) / 2
    assert T.cylinder_floating_margin(W, W, s * W) == pytest.approx(1.0)
    assert T.cylinder_floating_margin(W, 2 * W, W / 2) == pytest.approx(0.5)     # twice as wide: a quarter
    assert T.cylinder_floating_margin(W, W, 2 * W) == 0.0                         # fully under: s clamped to 1


def test_the_fit_recovers_the_floating_margin_from_a_map_the_floating_model_made():
    shapes = [T.Block(W, a * W, feet=f) for a in (0.5, 1.0, 2.0) for f in ((0, 0), (1, 1), (2, 2), (4, 4))]
    truth, slide, n = 1.7, 0.25, 3
    cases = []
    for b in shapes:
        for g, share in ((0.15, 0.2), (0.3, 0.4), (0.6, 0.55), (1.2, 0.7)):
            depth = share * b.total_height
            regime = T.predict_floating(b, g, depth, truth, slide)
            cases.append((b, g, depth, n, n if regime in ("tilts", "topples") else 0, n if regime == "topples" else 0))
    assert 0 < sum(c[5] for c in cases) < n * len(cases)
    predictor, grid, symbol = T.MODELS["floating"]
    value, (lo, hi), _ = T.fit(cases, slide, grid=grid, predictor=predictor)
    assert lo <= truth <= hi and symbol == "M"
    assert T.score(cases, value, slide, predictor=predictor)[1:] == (1.0, 1.0)
    # the Coulomb-torque model cannot make the same map exactly: the two models differ
    phi = T.fit_phi(cases, slide)[0]
    assert T.score(cases, phi, slide)[2] < 1.0


def test_the_bootstrap_spans_the_brackets_of_the_seeds_drawn_again():
    """A footed square that topples in more of its seeds the stronger Γ from 0.65 on brackets φ near 0.65.
    Drawing each cell's seeds again widens the bracket, thirty times as many seeds a cell shrink it back, and a
    map whose every cell is unanimous draws the same seeds every time: its interval is the fit's bracket."""
    import numpy as np
    from sinktilt.analysis import tilt_onset as T
    square, footed = T.Block(0.04, 0.04), T.Block(0.04, 0.04, feet=(2, 2))
    split = [(footed, g, 0.015, 3, 3, k) for g, k in ((0.3, 0), (0.63, 0), (0.65, 1), (0.67, 2), (0.69, 3),
                                                     (0.72, 3), (0.9, 3))]
    flat = [(square, g, 0.01, 3, 0, 0) for g in (0.3, 0.6, 1.2)]
    value, (lo_fit, hi_fit), _ = T.fit(split + flat, 0.25)
    assert 0.55 < lo_fit <= value <= hi_fit < 0.75
    lo, hi, edge = T.bootstrap(split + flat, 0.25, draws=300)
    assert lo < lo_fit and hi > hi_fit and edge < 0.05
    dense = [(b, g, d, 30 * n, 30 * k, 30 * x) for b, g, d, n, k, x in split] + flat
    assert T.fit(dense, 0.25)[1] == (lo_fit, hi_fit)
    assert T.bootstrap(dense, 0.25, draws=300)[:2] == (lo_fit, hi_fit)
    unanimous = [(footed, g, 0.015, 3, 3, 3 * (g >= 0.66)) for g in (0.3, 0.63, 0.65, 0.67, 0.69)] + flat
    _, bracket, _ = T.fit(unanimous, 0.25)
    assert T.bootstrap(unanimous, 0.25, draws=50)[:2] == bracket
    assert all(np.isnan(T.bootstrap([], 0.25)))
