"""Each cell's regime predicted from the inputs alone, against the one its seeds had (issue 30).

The map's models (:mod:`sinktilt.analysis.tilt_onset`) decide from the body's
immersion s.  Here s is the predicted one
(:mod:`sinktilt.analysis.predicted_immersion`: the sinking predictor fitted on
the shape's other Γ, never on the cell's own runs), so a prediction uses
the shape, Γ, the walls' ramp, the settled start and the bed's sliding
onset Γ_s, and no outcome of the cell.  The rules:

- the **floating diagnostic** (:data:`BASELINES`' last rule): the body
  topples where it would float unstable at s, at any Γ; no parameter;
- the **floating** and the **Coulomb-torque models**, their one parameter
  fitted on the H/W = 1 cells fed the same predicted s
  (:func:`sinktilt.analysis.regime_map.compare_with_model`): for a study of
  H/W = 1 shapes alone that fit is in-sample;
- the other rules of :data:`BASELINES`, which take no immersion.

Each is scored as the map's models are: right on tilted (tilts or topples)
and right on toppled, against the majority of the cell's seeds.
"""

from collections import OrderedDict

import numpy as np

from . import regime_map, tilt_onset
from .regime import TILTED, TILTS, TOPPLES

#: Rules without a free parameter to score the models against, each (name, tilted?, toppled?) of
#: (block, gamma, depth, gamma_slide): the share of cells each gets right says what a model's one
#: parameter buys (docs/regime.md).
BASELINES = (
    ("nothing tilts", lambda b, g, d, s: False, lambda b, g, d, s: False),
    ("every body tilts from Gamma_s on, none topples", lambda b, g, d, s: g >= s, lambda b, g, d, s: False),
    ("a footed body tilts from Gamma_s on, a flat base never, none topples (the model's step 2 alone)",
     lambda b, g, d, s: g >= s and b.footed, lambda b, g, d, s: False),
    ("a body topples when it floats unstable at its immersion, at any Gamma (the floating diagnostic)",
     lambda b, g, d, s: tilt_onset.floating_unstable(b, d), lambda b, g, d, s: tilt_onset.floating_unstable(b, d)),
)
#: the rule of :data:`BASELINES` that takes the immersion and has no parameter
FLOATING_DIAGNOSTIC = BASELINES[-1][0]
#: the immersion the predictions take (a column of :func:`sinktilt.analysis.regime_map.regime_table`)
DEPTH = "predicted_immersion"


#: what a rule of :data:`BASELINES` says of a body it expects neither to tilt nor topple: the rules
#: do not tell a body at rest from one that sinks upright
NEITHER = "upright or at rest"


def regime_of(tilted, toppled):
    """The regime a rule's two answers name: topples, tilts, or :data:`NEITHER`."""
    return TOPPLES if toppled else (TILTS if tilted else NEITHER)


def majority(row):
    """(tilted, toppled) of a map row: whether more than half of its judged seeds tilted, toppled."""
    return row["tilted"] > row["seeds"] / 2.0, row["toppled"] > row["seeds"] / 2.0


def predict_cells(rows, gamma_slide, width, member, models=True):
    """Every rule's regime of each map row that has a predicted immersion.

    Parameters
    ----------
    rows : list of dict
        :func:`sinktilt.analysis.regime_map.regime_table` rows with their
        ``predicted_immersion`` (:func:`sinktilt.analysis.predicted_immersion.add_to_rows`).
    gamma_slide : float
        The bed's sliding onset Γ_s (NaN: no rule that needs it is applied).
    width, member : float
        The body's width and its members' diameter (m).
    models : bool
        Also fit and apply the two models (they need a judged H/W = 1 cell).

    Returns
    -------
    cells : list of dict
        The judged rows with a finite predicted immersion.
    rules : OrderedDict
        {rule name: [predicted regime of each cell]}, the floating
        diagnostic first, then the fitted models, then the other baselines.
    fitted : dict
        {model key: the :func:`sinktilt.analysis.regime_map.compare_with_model` result} of the models applied.
    """
    cells = [r for r in rows if r["seeds"] > 0 and np.isfinite(r[DEPTH])]
    rules, fitted = OrderedDict(), {}
    if not cells or not np.isfinite(gamma_slide):
        return cells, rules, fitted
    shapes = regime_map.blocks(cells, width, member)
    by_name = dict((name, (tilts, topples)) for name, tilts, topples in BASELINES)
    order = [FLOATING_DIAGNOSTIC]
    tilts, topples = by_name[FLOATING_DIAGNOSTIC]
    rules[FLOATING_DIAGNOSTIC] = [regime_of(tilts(b, r["gamma"], r[DEPTH], gamma_slide),
                                            topples(b, r["gamma"], r[DEPTH], gamma_slide))
                                  for b, r in zip(shapes, cells)]
    if models and any(r["aspect"] == 1.0 for r in cells):
        for key in sorted(tilt_onset.MODELS):
            model = regime_map.compare_with_model(cells, gamma_slide, width=width, member=member, model=key,
                                                  depth=DEPTH)
            fitted[key] = model
            rules[key] = [model["predicted"][(r["aspect"], r["feet"], r["gamma"])] for r in cells]
    for name, tilts, topples in BASELINES:
        if name not in order:
            rules[name] = [regime_of(tilts(b, r["gamma"], r[DEPTH], gamma_slide),
                                     topples(b, r["gamma"], r[DEPTH], gamma_slide))
                           for b, r in zip(shapes, cells)]
    return cells, rules, fitted


def score(cells, regimes):
    """(right on tilted, right on toppled, cells) of one rule's regimes against the cells' seed majorities."""
    truth = [majority(r) for r in cells]
    said = [(g in TILTED, g == TOPPLES) for g in regimes]
    n = len(cells)
    if not n:
        return float("nan"), float("nan"), 0
    return (sum(s[0] == t[0] for s, t in zip(said, truth)) / float(n),
            sum(s[1] == t[1] for s, t in zip(said, truth)) / float(n), n)
