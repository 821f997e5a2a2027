"""The regime map: per intruder shape and Gamma, the fraction of seeds that tilt, the regime, the immersion.

A shape is what the map varies (``docs/regime.md``): the aspect ratio H/W
and the feet under the base corners in whole members, (left, right); a
flat base has (0, 0).  :func:`regime_table` reads it from each run's own
parameters (the study's ``provenance``), so that it works whichever
parameters the sweep varied and however the study lays them out, and
gathers per shape and Gamma what the summary says: the fraction of seeds
that tilted (tilts or topples) with its Wilson interval, the regime of
the majority of its seeds (:func:`cell_regime`), the mean final immersion
and the models' input, the depth of the base's middle when most seeds had
tilted (:func:`onset_immersion`), the runs that turned past the shape's
own overturn angle (the regime's topple threshold is the brief's 45 degree
for every shape), the median times to sink and to tilt, the seeds that
never settled or never tilted counted as censored (:func:`censored_median`),
and how close to the container's floor the body came.
:func:`compare_with_model` fits the tilt-onset model
(:mod:`sinktilt.analysis.tilt_onset`) on part of the map and scores it on the rest.
"""

import json
from collections import OrderedDict

import numpy as np

from results_schema import shapes

from . import tilt_onset
from .regime import AT_REST, REGIMES, SINKS_UPRIGHT, TILTED, TILTS, TOPPLES, count

#: columns of a :func:`regime_table` row
COLUMNS = ("aspect", "feet", "gamma", "seeds", "tilted", "toppled", "fraction_tilted", "fraction_tilted_lo",
           "fraction_tilted_hi", "regime", "final_immersion", "onset_immersion", "overturn_angle", "past_overturn",
           "sink_time_median", "tilt_passage_median", "floor_clearance")


def censored_median(times):
    """The median of first-passage times, NaN standing for a run that never crossed (censored later than all).

    The median is known once more than half the runs crossed: with the
    censored ones last, it is the middle value (the mean of the two middle
    ones for an even count), NaN if that is censored or there are no runs.
    """
    t = np.sort(np.where(np.isfinite(times), times, np.inf))
    if not t.size:
        return float("nan")
    middle = t[(t.size - 1) // 2:t.size // 2 + 1]
    return float(np.mean(middle)) if np.isfinite(middle).all() else float("nan")


def cell_regime(regimes):
    """A cell's regime by the majority of its judged seeds, in the order the models are scored.

    "topples" if more than half toppled; else "tilts" if more than half
    tilted (tilts or topples); else the more common of "sinks upright" and
    "at rest" among the others ("sinks upright" on a tie: some seed sank).
    A tie of tilted against not counts as not, as in the models' scores;
    "" for a cell without a judged seed.
    """
    regimes = list(regimes)
    n = count(regimes, None, REGIMES)[1]  # the judged seeds: those with a regime, whichever it is
    if not n:
        return ""
    toppled, tilted, at_rest, upright = (count(regimes, None, which)[0]
                                         for which in (TOPPLES, TILTED, AT_REST, SINKS_UPRIGHT))
    if toppled > n / 2.0:
        return TOPPLES
    if tilted > n / 2.0:
        return TILTS
    return AT_REST if at_rest > upright else SINKS_UPRIGHT


def base_depth(immersion, tilt_folded, width):
    """The depth (m) of the middle of a base tilted by ``tilt_folded`` (degree) whose lowest point is ``immersion`` deep.

    The store's immersion is that of the body's lowest point, a corner of
    a tilted base, (W / 2) sin θ below the base's middle (3.5 mm at 10°
    for W = 40 mm); the models' envelope is upright at the depth of the
    base's middle.
    """
    return immersion - 0.5 * width * np.sin(np.radians(np.clip(tilt_folded, 0.0, 90.0)))


def window_mean(time, values, at, period):
    """The mean of ``values`` over one shaking ``period`` centred on ``at`` (NaN samples left out).

    One value inside a cycle scatters by the cycle's own motion; the
    cycle's mean does not.
    """
    t, v = np.asarray(time, float), np.asarray(values, float)
    inside = np.isfinite(t) & np.isfinite(v) & (np.abs(t - at) <= 0.5 * period * (1 + 1e-9))
    return float(v[inside].mean()) if inside.any() else float("nan")


def onset_immersion(time, immersion, tilt_folded, final_immersion, final_tilt_folded, passage_times, tilted, width,
                    period, majority_only=False):
    """The models' input of one cell: its seeds' mean depth of the base's middle when most of them had tilted.

    A toppled body's final immersion is that of a body on its side, so it
    cannot be the depth that decided the turn.  Every seed of the cell is
    taken at one time, the cell's median time to tilt 10°
    (:func:`censored_median`, which a cell has when most of its seeds
    passed 10°), so that a seed's depth does not depend on its own
    outcome; a cell most of whose seeds never passed 10° is decided by its
    final immersion.  The depth is averaged over one shaking period and
    taken at the base's middle (:func:`base_depth`).

    This is the input committed before seed 3 of the map was collected
    (docs/regime.md).  A seed may pass 10° and come back: in 16 of the
    map's 75 cells most seeds passed 10° but did not end tilted, and those
    cells are taken at that time too.  ``majority_only`` takes them at
    the end instead (a cell most of whose seeds did not end tilted stood
    the whole record), the variant the docs compare.

    Parameters
    ----------
    time : array
        The study's time (s).
    immersion, tilt_folded : list of array
        Each seed's record (m, degree), NaN past its end.
    final_immersion, final_tilt_folded : array
        Each seed's final values (the summary's).
    passage_times : array
        Each seed's first time its rotation reached the tilt threshold (s), NaN if never.
    tilted : array of bool
        Whether each seed's regime is tilted (tilts or topples).
    majority_only : bool
        Take the passage time only where most seeds ended tilted.
    width : float
        The body's width W (m).
    period : float
        The shaking period (s).

    Returns
    -------
    float
        The mean over the seeds (m), NaN if none is known.
    """
    at = censored_median(passage_times)
    if majority_only and not np.sum(np.asarray(tilted, bool)) > 0.5 * len(tilted):
        at = float("nan")
    if np.isfinite(at):
        depths = [base_depth(window_mean(time, z, at, period), window_mean(time, th, at, period), width)
                  for z, th in zip(immersion, tilt_folded)]
    else:
        depths = list(base_depth(np.asarray(final_immersion, float), np.asarray(final_tilt_folded, float), width))
    depths = np.asarray(depths, float)
    return float(np.nanmean(depths)) if np.isfinite(depths).any() else float("nan")


def _member(params):
    """The diameter of the intruder's member spheres (m)."""
    return shapes.member_diameter(params)


def shape_of(params):
    """(H/W, (left, right) feet in members) of one run's parameters; None for a bare bed.

    The feet are the shape table's (:func:`results_schema.shapes.feet_members`): a shape it does not
    list is refused (:class:`results_schema.shapes.UnknownShape`), not counted as a flat block.
    """
    if not shapes.has_body(params["intruder"]):
        return None
    width, height = float(params["intruder_diameter"]), float(params["intruder_height"])
    return round(height / width, 6), shapes.feet_members(params)


def run_parameters(study):
    """(index dict over the run dims, parameters) of every run of the design.

    A provenance that records only some parameters (a hand-made store) is
    completed with the defaults of :mod:`results_schema.parameters`.
    """
    from results_schema.parameters import DEFAULTS
    prov = study["provenance"]
    for index in np.ndindex(*prov.shape):
        text = str(prov.values[index])
        if not text:
            continue
        params = dict(DEFAULTS)
        params.update(json.loads(text).get("parameters", {}))
        yield dict(zip(prov.dims, index)), params


def regime_table(study, summary, majority_only=False):
    """The map: one row (dict of :data:`COLUMNS`) per shape and Gamma, sorted.

    Parameters
    ----------
    study, summary : xarray.Dataset
        A collected study and its analysis (``fraction_tilted`` and its
        interval on the run dims without ``seed``, ``regime`` and
        ``final_immersion`` on the run dims).
    majority_only : bool
        The variant of the models' input :func:`onset_immersion` describes.
    """
    groups = OrderedDict()
    for where, params in run_parameters(study):
        shape = shape_of(params)
        if shape is None:
            continue
        per_gamma = dict((d, i) for d, i in where.items() if d != "seed")
        groups.setdefault((shape, float(params["gamma"])), []).append((where, per_gamma, params))
    rows = []
    for (shape, gamma), cells in sorted(groups.items()):
        where, per_gamma, params = cells[0]
        pick = dict((d, i) for d, i in per_gamma.items() if d in summary["fraction_tilted"].dims)
        frac = summary["fraction_tilted"].isel(pick)
        regimes = [str(summary["regime"].isel(w).values) for w, _, _ in cells]
        immersion = [float(summary["final_immersion"].isel(w).values) for w, _, _ in cells]
        judged = [r for r in regimes if r]
        judged_cells = [w for (w, _, _), r in zip(cells, regimes) if r]

        def of_judged(name):
            """The summary's per-run ``name`` of the judged seeds (NaN for a summary made before it existed)."""
            if name not in summary:
                return np.full(len(judged_cells), np.nan)
            return np.array([float(summary[name].isel(w).values) for w in judged_cells])
        width = float(params["intruder_diameter"])
        final_tilt = of_judged("final_tilt_folded")
        final_tilt = np.where(np.isfinite(final_tilt), final_tilt, 0.0)
        if "immersion" in study and "tilt_folded" in study:
            onset = onset_immersion(study["time"].values, [study["immersion"].isel(w).values for w in judged_cells],
                                    [study["tilt_folded"].isel(w).values for w in judged_cells],
                                    of_judged("final_immersion"), final_tilt, of_judged("tilt_passage_time"),
                                    [r in TILTED for r in judged], width, 1.0 / float(params["freq"]),
                                    majority_only=majority_only)
        else:   # a study without the records (a hand-made one): the final values, the only ones known
            onset = onset_immersion(None, [], [], of_judged("final_immersion"), final_tilt,
                                    np.full(len(judged_cells), np.nan), [False] * len(judged_cells), width, 1.0)
        overturn = tilt_onset.Block(width, shape[0] * width, feet=shape[1], member=_member(params)).overturn_angle
        clearance = of_judged("floor_clearance")
        rows.append(OrderedDict([
            ("aspect", shape[0]), ("feet", shape[1]), ("gamma", gamma), ("seeds", len(judged)),
            ("tilted", int(count(judged, None, TILTED)[0])),
            ("toppled", int(count(judged, None, TOPPLES)[0])),
            ("fraction_tilted", float(frac)),
            ("fraction_tilted_lo", float(summary["fraction_tilted_lo"].isel(pick))),
            ("fraction_tilted_hi", float(summary["fraction_tilted_hi"].isel(pick))),
            ("regime", cell_regime(judged)),
            ("final_immersion", float(np.nanmean(immersion)) if np.isfinite(immersion).any() else float("nan")),
            ("onset_immersion", onset),
            ("overturn_angle", overturn),
            ("past_overturn", int((of_judged("max_rotation") > overturn).sum())),
            # a run whose depth never settled is censored too; a summary without the times gives NaN
            ("sink_time_median", censored_median(of_judged("sink_time"))),
            ("tilt_passage_median", censored_median(of_judged("tilt_passage_time"))),
            # a body that reaches the floor no longer sinks into a fluid layer (docs/regime.md)
            ("floor_clearance", float(np.nanmin(clearance)) if np.isfinite(clearance).any() else float("nan")),
        ]))
    return rows


def blocks(rows, width, member):
    """The :class:`tilt_onset.Block` of each row's shape."""
    return [tilt_onset.Block(width, row["aspect"] * width, feet=row["feet"], member=member) for row in rows]


#: the immersions a model can take as its input: a column of :func:`regime_table` (predicted_immersion:
#: added by :func:`sinktilt.analysis.predicted_immersion.add_to_rows`)
DEPTHS = ("final_immersion", "onset_immersion", "predicted_immersion")
#: the models' input by default: the depth that decided the turn (:func:`onset_immersion`), not the final one
MODEL_DEPTH = "onset_immersion"


def model_cases(rows, width=0.04, member=0.004, depth=MODEL_DEPTH):
    """(rows judged, their :class:`tilt_onset.Block`, the cases :func:`tilt_onset.score` takes) of a map.

    A row is judged when it has a seed with a regime and a finite
    ``depth`` (one of :data:`DEPTHS`), the models' input.
    """
    if depth not in DEPTHS:
        raise ValueError("depth: %r is not one of %s" % (depth, ", ".join(DEPTHS)))
    judged = [r for r in rows if r["seeds"] > 0 and np.isfinite(r[depth])]
    shapes = blocks(judged, width, member)
    cases = [(b, r["gamma"], r[depth], r["seeds"], r["tilted"], r["toppled"])
             for b, r in zip(shapes, judged)]
    return judged, shapes, cases


def compare_with_model(rows, gamma_slide, width=0.04, member=0.004, train=lambda row: row["aspect"] == 1.0,
                       model="coulomb", depth=MODEL_DEPTH, **kw):
    """Fit a model's one parameter on the rows ``train`` selects and score it on the others.

    Each row's immersion, the model's input (:mod:`sinktilt.analysis.tilt_onset`),
    is its seeds' mean ``depth``: by default the depth of the base's middle
    when most seeds had tilted (:func:`onset_immersion`), or the final
    immersion.

    Parameters
    ----------
    model : str
        A key of :data:`sinktilt.analysis.tilt_onset.MODELS`: "coulomb" (the
        paper's Coulomb and torque argument, parameter φ) or "floating"
        (floating stability with an empirical margin M).

    Returns
    -------
    dict
        ``model``, the ``depth`` it took, its parameter's ``symbol``, the
        fitted ``value``, its ``interval`` of values as likely and its
        ``bootstrap`` interval over the fitted cells
        (:func:`sinktilt.analysis.tilt_onset.bootstrap`); ``train`` and ``test`` (:func:`sinktilt.analysis.tilt_onset.score`:
        loss per case, share right on tilted, share right on toppled);
        ``predicted``: the model's regime per (aspect, feet, gamma).

    Raises
    ------
    ValueError
        If ``train`` selects no judged row.
    """
    predictor, grid, symbol = tilt_onset.MODELS[model]
    judged, shapes, cases = model_cases(rows, width, member, depth)
    fit = [c for c, r in zip(cases, judged) if train(r)]
    rest = [c for c, r in zip(cases, judged) if not train(r)]
    if not fit:
        raise ValueError("compare_with_model: no judged row to fit %s on (train selects none)" % model)
    value, interval, _ = tilt_onset.fit(fit, gamma_slide, grid=grid, predictor=predictor, **kw)
    resampled = tilt_onset.bootstrap(fit, gamma_slide, grid=grid, predictor=predictor, **kw)
    predicted = OrderedDict(((r["aspect"], r["feet"], r["gamma"]),
                             predictor(b, r["gamma"], r[depth], value, gamma_slide, **kw))
                            for b, r in zip(shapes, judged))
    scored = dict(predictor=predictor, **kw)
    return {"model": model, "depth": depth, "symbol": symbol, "value": value, "interval": interval,
            "bootstrap": resampled, "train": tilt_onset.score(fit, value, gamma_slide, **scored),
            "test": tilt_onset.score(rest, value, gamma_slide, **scored), "predicted": predicted}
