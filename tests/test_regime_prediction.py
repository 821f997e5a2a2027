"""The regime predicted from the inputs alone (issue 30): the rules, their scores, the report's section."""

import os

import numpy as np
import pytest

from sinktilt.analysis import predicted_immersion, regime_prediction, tilt_onset
from sinktilt.plots import data, prediction_section, report

HERE = os.path.dirname(os.path.abspath(__file__))
VALIDATION = os.path.join(os.path.dirname(HERE), "validation")
WIDTH, MEMBER = 0.04, 0.004


def _row(aspect, feet, gamma, seeds, tilted, toppled, s_over_h):
    """A map row as :func:`regime_map.regime_table` gives it, with a predicted immersion s / H_tot."""
    height = tilt_onset.Block(WIDTH, aspect * WIDTH, feet=feet, member=MEMBER).total_height
    return dict(aspect=aspect, feet=feet, gamma=gamma, seeds=seeds, tilted=tilted, toppled=toppled,
                regime="topples" if toppled > seeds / 2 else ("tilts" if tilted > seeds / 2 else "sinks upright"),
                predicted_immersion=s_over_h * height, onset_immersion=np.nan, final_immersion=np.nan)


def test_the_floating_diagnostic_topples_where_the_body_would_float_unstable():
    """H/W = 1 at s = 0.1 floats stable (6 s (1 - s) = 0.54 < 1); at s = 0.5 unstable (1.5); H/W = 2 at 0.1 too (2.16)."""
    rows = [_row(1.0, (0, 0), 0.5, 3, 0, 0, 0.1), _row(1.0, (0, 0), 0.8, 3, 3, 3, 0.5),
            _row(2.0, (0, 0), 0.5, 3, 3, 2, 0.1), _row(1.0, (0, 0), 0.9, 0, 0, 0, 0.5)]  # the last: no judged seed
    cells, rules, fitted = regime_prediction.predict_cells(rows, 0.3, WIDTH, MEMBER, models=False)
    assert len(cells) == 3 and not fitted
    said = rules[regime_prediction.FLOATING_DIAGNOSTIC]
    assert said == [regime_prediction.NEITHER, "topples", "topples"]
    # right on tilted: all three; on toppled: all three (the H/W = 2 cell toppled in 2 of 3)
    assert regime_prediction.score(cells, said) == (1.0, 1.0, 3)
    # "nothing tilts" is right on the first cell only
    assert regime_prediction.score(cells, rules["nothing tilts"])[:2] == pytest.approx((1 / 3, 1 / 3))
    # every cell is above the sliding onset; without Gamma_s nothing is predicted
    assert rules["every body tilts from Gamma_s on, none topples"] == ["tilts"] * 3
    assert regime_prediction.predict_cells(rows, float("nan"), WIDTH, MEMBER)[1] == {}


def test_the_models_are_fitted_on_the_squares_fed_the_predicted_immersion():
    rows = [_row(1.0, (0, 0), g, 3, 0, 0, 0.3) for g in (0.2, 0.4)] + \
           [_row(1.0, (2, 2), g, 3, 3, 3 * (g > 0.3), 0.5) for g in (0.2, 0.4)] + [_row(2.0, (0, 0), 0.4, 3, 3, 3, 0.4)]
    cells, rules, fitted = regime_prediction.predict_cells(rows, 0.1, WIDTH, MEMBER)
    assert sorted(fitted) == sorted(tilt_onset.MODELS) and all(f["depth"] == "predicted_immersion"
                                                               for f in fitted.values())
    assert list(rules)[:3] == [regime_prediction.FLOATING_DIAGNOSTIC] + sorted(tilt_onset.MODELS)
    assert all(len(v) == len(cells) == 5 for v in rules.values())


def test_a_study_over_three_gamma_says_why_it_has_no_prediction():
    study, summary = data.load_full_store(os.path.join(VALIDATION, "quick-model3"))
    text = "\n".join(prediction_section.lines(study, summary, report._table))
    assert prediction_section.TITLE in text
    assert "No prediction: the sinking predictor needs %d Γ" % predicted_immersion.MIN_GAMMAS in text
    assert "this study has at most 3" in text


def test_the_report_predicts_each_cell_of_an_archived_map_from_the_inputs():
    """paper2d's two shapes over 8 Gamma (seeds 1-2, to keep it short): every cell predicted, every rule scored."""
    study, summary = data.load_full_store(os.path.join(VALIDATION, "paper2d"))
    pick = dict(seed=[0, 1])
    text = "\n".join(prediction_section.lines(study.isel(pick), summary.isel(pick), report._table))
    assert prediction_section.TITLE in text and "No prediction" not in text
    assert "| floating diagnostic (no parameter) |" in text and "over the 16 cells with a prediction" in text
    table = [line for line in text.splitlines() if line.startswith("| 1 |")]
    assert len(table) == 16
    # the predicted s / H is a fraction of the body, and each rule names a regime
    for line in table:
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert 0.0 < float(cells[5]) < 1.5
        assert all(c in ("at rest", "sinks upright", "tilts", "topples", regime_prediction.NEITHER) for c in cells[6:])
    for rule in ("nothing tilts", "Coulomb-torque model", "floating model"):
        assert "| %s" % rule in text
