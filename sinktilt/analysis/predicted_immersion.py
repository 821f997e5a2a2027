"""The regime models' input predicted from the inputs, not measured on the outcome (issue 30).

The regime models (:mod:`sinktilt.analysis.tilt_onset`) decide from the body's
immersion s.  The map gives them the depth measured when most of a cell's
seeds had tilted (:func:`sinktilt.analysis.regime_map.onset_immersion`), a time that
is itself the outcome.  Here s comes from the sinking predictor instead
(:mod:`sinktilt.analysis.sink_predictor`): for each shape, fitted on the shape's
other Γ and run at this one, from the walls' ramp and Γ alone, added to
the immersion the body had when the shaking started (the settled state, an
input of the run, not its outcome)::

    s_predicted = s(t = 0) + h_predicted(end of the record)

which is where the body would be had it sunk upright.  The same Γ's runs
are never used for its own prediction.  A shape with fewer than
:data:`sinktilt.analysis.sink_predictor` needs (3 Γ to fit, 1 held out) gets none.
"""

from collections import OrderedDict

import numpy as np

from . import sink_predictor
from .regime_map import run_parameters, shape_of
from .sink_fit import cycle_average

#: the fewest Γ of a shape: three to fit the predictor, one held out
MIN_GAMMAS = 4


def shape_runs(study, summary):
    """{shape: [(Run, immersion at t = 0 in m), ...]} of every included run, shape as :func:`regime_map.shape_of`."""
    t = study["time"].values
    out = OrderedDict()
    for where, params in run_parameters(study):
        shape = shape_of(params)
        if shape is None or not int(summary["included"].isel(where)):
            continue
        ramp = float(study["ramp_time"].isel(where)) if "ramp_time" in study else 0.0
        run = sink_predictor.run_from_record(t, study["depth"].isel(where).values, float(params["freq"]), ramp,
                                             float(summary["topple_passage_time"].isel(where)), params["gamma"],
                                             params["seed"])
        if run is None:
            continue
        start = float(study["immersion"].isel(where).values[0])
        out.setdefault(shape, []).append((run, start))
    return out


def _predicted(study, pairs, gamma, constants):
    """The held-out cell's seeds' mean of s(t = 0) plus the prediction's final depth with ``constants`` (m)."""
    held = [(r, s0) for r, s0 in pairs if r.gamma == gamma]
    longest = max((r for r, _ in held), key=lambda r: r.mid.size)
    # the whole record's last cycles, not those of the longest run up to its topple
    n_cycles = int(round((study["time"].values[-1] + 1e-9) * longest.freq))
    last = (np.arange(n_cycles - sink_predictor.FINAL_CYCLES, n_cycles) + 0.5) / longest.freq
    final = float(np.mean(cycle_average(
        lambda tt: sink_predictor.predict_depth(tt, gamma, longest.ramp_time, constants), last, longest.freq)))
    return float(np.mean([s0 for _, s0 in held])) + final


def _predictable(study, summary, shapes):
    """(shape, [(Run, s0), ...], [Run, ...]) of each shape with at least :data:`MIN_GAMMAS` Γ (of ``shapes``)."""
    for shape, pairs in shape_runs(study, summary).items():
        if shapes is not None and shape not in shapes:
            continue
        runs = [r for r, _ in pairs]
        if len(set(r.gamma for r in runs)) >= MIN_GAMMAS:
            yield shape, pairs, runs


def predicted_immersions(study, summary, shapes=None):
    """{(aspect, feet, Γ): predicted immersion (m)} of every shape with at least :data:`MIN_GAMMAS` Γ.

    Parameters
    ----------
    study, summary : xarray.Dataset
        A collected map and its analysis.
    shapes : collection of (aspect, feet), optional
        Only these shapes (all by default).

    Returns
    -------
    OrderedDict
        The cell's seeds' mean of s(t = 0) plus the prediction's final depth
        (its mean over the last :data:`sinktilt.analysis.sink_predictor.FINAL_CYCLES`
        cycles of the cell's longest record), the predictor fitted on the
        shape's other Γ.
    """
    out = OrderedDict()
    for shape, pairs, runs in _predictable(study, summary, shapes):
        for gamma, fitted in sink_predictor.held_out_fits(runs).items():
            out[(shape[0], shape[1], gamma)] = _predicted(study, pairs, gamma, fitted["constants"])
    return out


#: a start whose cost is within this fraction of the best fits as well (its rms within half of it)
NEAR_BEST = 0.01


def start_spread(study, summary, shapes=None, near_best=NEAR_BEST):
    """How far the data fix each prediction: the range of it over the fit's starts that end as good as the best.

    The predictor's fit tries eight starts (:func:`sinktilt.analysis.sink_predictor.fit`). Where the
    training Γ leave a constant loose (a cap the training layers never reach), starts end at the same cost
    with other constants, and the held-out prediction is one of several equally good ones; where the cost
    is rugged, one start alone reaches the best, and another machine's rounding may find another minimum.

    Parameters
    ----------
    study, summary, shapes
        As for :func:`predicted_immersions`.
    near_best : float
        A start counts as fitting as well as the best if its cost is within this fraction of the best's.

    Returns
    -------
    OrderedDict
        {(aspect, feet, Γ): dict(best=, low=, high= (m), near= (starts within ``near_best`` of the best
        cost), second= (the next start's cost over the best, 1 where two tie))}.
    """
    out = OrderedDict()
    for shape, pairs, runs in _predictable(study, summary, shapes):
        for gamma, fitted in sink_predictor.held_out_fits(runs).items():
            costs = sorted(cost for cost, _ in fitted["starts"])
            near = [_predicted(study, pairs, gamma, k) for cost, k in fitted["starts"]
                    if cost <= costs[0] * (1.0 + near_best)]
            out[(shape[0], shape[1], gamma)] = dict(
                best=_predicted(study, pairs, gamma, fitted["constants"]), low=min(near), high=max(near),
                near=len(near), second=costs[1] / costs[0] if costs[0] > 0 else float("nan"))
    return out


def add_to_rows(rows, study, summary):
    """Give each :func:`regime_map.regime_table` row its ``predicted_immersion`` (NaN where there is none)."""
    predicted = predicted_immersions(study, summary)
    for row in rows:
        row["predicted_immersion"] = predicted.get((row["aspect"], row["feet"], row["gamma"]), float("nan"))
    return rows
