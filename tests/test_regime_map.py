"""The regime map's table from a study: shapes read from each run's parameters, per-shape fractions."""

import json

import numpy as np
import pytest
import xarray as xr

from sinktilt.analysis import regime_map as M


def test_the_shape_of_a_run_is_its_aspect_ratio_and_feet_in_members():
    base = dict(intruder_diameter=0.04, grain_diameter=0.004, ring_height_ratio=0.2)
    assert M.shape_of(dict(base, intruder="noring", intruder_height=0.04)) == (1.0, (0, 0))
    assert M.shape_of(dict(base, intruder="ring", intruder_height=0.04)) == (1.0, (2, 2))
    assert M.shape_of(dict(base, intruder="ring", intruder_height=0.08, ring_height_ratio=0.1,
                           right_foot_ratio=0.0)) == (2.0, (2, 0))
    assert M.shape_of(dict(base, intruder="ring", intruder_height=0.04, ring_height_ratio=0.4,
                           right_foot_ratio=0.5)) == (1.0, (4, 2))
    assert M.shape_of(dict(base, intruder="none", intruder_height=0.04)) is None


def _study_and_summary(regimes):
    """A study with one shape per intruder (noring 1:1 flat, ring 1:1 with 2 x 2 feet), 2 Gamma, 3 seeds."""
    intruders, gammas, seeds = ["noring", "ring"], [0.3, 0.8], [1, 2, 3]
    prov = np.empty((2, 2, 3), dtype=object)
    for i, intr in enumerate(intruders):
        for j, g in enumerate(gammas):
            for k, s in enumerate(seeds):
                prov[i, j, k] = json.dumps({"parameters": dict(
                    intruder=intr, gamma=g, seed=s, intruder_diameter=0.04, intruder_height=0.04,
                    grain_diameter=0.004, ring_height_ratio=0.2)})
    coords = dict(intruder=intruders, gamma=gammas, seed=seeds)
    study = xr.Dataset({"provenance": (("intruder", "gamma", "seed"), prov)}, coords=coords)
    reg = np.array(regimes, dtype=object)
    tilted = np.isin(reg, ["tilts", "topples"]).sum(axis=2) / 3.0
    summary = xr.Dataset({
        "regime": (("intruder", "gamma", "seed"), reg),
        "final_immersion": (("intruder", "gamma", "seed"), np.full((2, 2, 3), 0.01)),
        "fraction_tilted": (("intruder", "gamma"), tilted),
        "fraction_tilted_lo": (("intruder", "gamma"), tilted * 0.5),
        "fraction_tilted_hi": (("intruder", "gamma"), np.minimum(1, tilted + 0.3)),
    }, coords=coords)
    return study, summary


def test_the_table_gathers_each_shape_and_gamma():
    up, tilt = "sinks upright", "tilts"
    study, summary = _study_and_summary([[[up, up, up], [up, tilt, up]], [[up, tilt, tilt], [tilt, tilt, "topples"]]])
    rows = M.regime_table(study, summary)
    assert [(r["aspect"], r["feet"], r["gamma"]) for r in rows] == [
        (1.0, (0, 0), 0.3), (1.0, (0, 0), 0.8), (1.0, (2, 2), 0.3), (1.0, (2, 2), 0.8)]
    assert [r["fraction_tilted"] for r in rows] == pytest.approx([0, 1 / 3., 2 / 3., 1])
    assert [r["regime"] for r in rows] == [up, up, tilt, tilt]
    assert all(r["seeds"] == 3 and r["final_immersion"] == pytest.approx(0.01) for r in rows)
    assert [(r["tilted"], r["toppled"]) for r in rows] == [(0, 0), (1, 0), (2, 0), (3, 1)]
    # the model on it: trained on every row, the flat square sinks upright and the footed one tilts
    result = M.compare_with_model(rows, gamma_slide=0.2, train=lambda r: True)
    assert result["predicted"][(1.0, (0, 0), 0.3)] == "sinks upright"
    assert result["predicted"][(1.0, (2, 2), 0.3)] == "tilts"
    assert result["train"][1] == 1.0 and result["interval"][0] <= result["value"] <= result["interval"][1]
    assert result["model"] == "coulomb" and result["symbol"] == "φ"
    floating = M.compare_with_model(rows, gamma_slide=0.2, train=lambda r: True, model="floating")
    assert floating["symbol"] == "M" and floating["interval"][0] <= floating["value"] <= floating["interval"][1]


def test_the_onset_immersion_takes_every_seed_at_the_cells_median_time_to_tilt_at_its_bases_middle():
    t = np.arange(0.0, 3.0001, 0.01)
    width, period = 0.04, 0.2
    sink = [0.01 * t, 0.02 * t, 0.03 * t]                # three seeds sinking at 1, 2 and 3 cm/s
    upright = [np.zeros_like(t)] * 3
    # two of the three seeds tilted, at 1.0 and 2.0 s: every seed is taken at the median, 2.0 s, over one period
    tilted = [True, True, False]
    onset = M.onset_immersion(t, sink, upright, [0.03, 0.06, 0.09], [0.0] * 3, [1.0, 2.0, np.nan], tilted, width,
                              period)
    assert onset == pytest.approx(np.mean([0.02, 0.04, 0.06]))
    # a base tilted by 30 degree at that time: its middle is W/2 sin 30 = 10 mm above its lowest corner
    leaning = [np.full_like(t, 30.0)] * 3
    onset = M.onset_immersion(t, sink, leaning, [0.03, 0.06, 0.09], [0.0] * 3, [1.0, 2.0, np.nan], tilted, width,
                              period)
    assert onset == pytest.approx(np.mean([0.02, 0.04, 0.06]) - 0.01)
    # most seeds never passed 10°: the final values decide, at the base's middle
    final = np.mean([0.03, 0.05, 0.09])
    onset = M.onset_immersion(t, sink, upright, [0.03, 0.06, 0.09], [0.0, 30.0, 0.0], [1.0, np.nan, np.nan],
                              [True, False, False], width, period)
    assert onset == pytest.approx(final)
    # two passed 10° and one of them came back: taken at the median passage, or at the end if majority_only
    came_back = ([1.0, 2.0, np.nan], [True, False, False])
    assert M.onset_immersion(t, sink, upright, [0.03, 0.06, 0.09], [0.0, 30.0, 0.0], *came_back, width,
                             period) == pytest.approx(np.mean([0.02, 0.04, 0.06]))
    assert M.onset_immersion(t, sink, upright, [0.03, 0.06, 0.09], [0.0, 30.0, 0.0], *came_back, width, period,
                             majority_only=True) == pytest.approx(final)
    assert np.isnan(M.onset_immersion(t, [], [], [], [], [], [], width, period))
    with pytest.raises(ValueError, match="depth"):
        M.model_cases([], depth="immersion")


def test_a_cells_regime_is_its_seeds_majority_toppled_then_tilted():
    up, rest, tilt, top = "sinks upright", "at rest", "tilts", "topples"
    assert M.cell_regime([top, tilt, up]) == tilt          # 2 of 3 tilted, 1 toppled: a three-way tie no more
    assert M.cell_regime([top, top, up]) == top
    assert M.cell_regime([top, up]) == up                  # a tie of tilted against not counts as not
    assert M.cell_regime([rest, rest, tilt]) == rest
    assert M.cell_regime([rest, up, tilt]) == up
    assert M.cell_regime(["", ""]) == ""


def test_the_censored_median_needs_more_than_half_the_runs_to_cross():
    nan = float("nan")
    assert M.censored_median([1.0, 2.0, nan]) == 2.0
    assert np.isnan(M.censored_median([1.0, nan, nan]))
    assert M.censored_median([3.0, 1.0, 2.0, 4.0]) == 2.5
    assert np.isnan(M.censored_median([1.0, 2.0, nan, nan]))
    assert np.isnan(M.censored_median([]))


@pytest.mark.parametrize("aspect,angle", [(0.5, 63.43), (1.0, 45.0), (2.0, 26.57)])
def test_a_flat_blocks_overturn_angle_is_atan_of_half_its_width_over_its_centres_height(aspect, angle):
    from sinktilt.analysis.tilt_onset import Block
    assert Block(0.04, aspect * 0.04).overturn_angle == pytest.approx(angle, abs=0.01)
    # feet raise the centre of mass: a footed square overturns sooner
    assert Block(0.04, 0.04, feet=(2, 2)).overturn_angle < 45.0


def test_the_maps_model_boundaries_fall_on_the_cell_edges_where_its_regime_changes():
    """Solid where the model passes to tilted, dashed where it passes to toppled, none where it does not change."""
    from matplotlib.figure import Figure
    from sinktilt.plots.regime_map import BOUNDARIES, _draw_boundary
    ax = Figure().subplots()
    # aspect row 0: rest | upright | tilts | topples; row 1: upright | upright | topples | (no cell)
    grid = [["at rest", "sinks upright", "tilts", "topples"], ["sinks upright", "sinks upright", "topples", None]]
    (_, tilted, tilt_line), (_, toppled, topple_line) = BOUNDARIES[:2]
    _draw_boundary(ax, grid, tilted, tilt_line)
    _draw_boundary(ax, grid, toppled, topple_line)
    lines = [(tuple(line.get_xdata()), tuple(line.get_ydata()), line.get_color()) for line in ax.get_lines()]
    tilt, topple = tilt_line["color"], topple_line["color"]
    assert sorted(l for l in lines if l[2] == tilt) == sorted([
        ((1.5, 1.5), (-0.5, 0.5), tilt),     # row 0: upright | tilts (rest | upright is no tilt edge)
        ((1.5, 1.5), (0.5, 1.5), tilt),      # row 1: upright | topples
    ])
    assert sorted(l for l in lines if l[2] == topple) == sorted([
        ((2.5, 2.5), (-0.5, 0.5), topple),   # row 0: tilts | topples
        ((1.5, 1.5), (0.5, 1.5), topple),    # row 1: upright | topples
        ((1.5, 2.5), (0.5, 0.5), topple),    # column 2: tilts under topples
    ])
