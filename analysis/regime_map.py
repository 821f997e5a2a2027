"""The regime map: per intruder shape and Gamma, the fraction of seeds that tilt, the regime, the immersion.

A shape is what the map varies (``docs/regime.md``): the aspect ratio H/W
and the feet under the base corners in whole members, (left, right); a
flat base has (0, 0).  :func:`regime_table` reads it from each run's own
parameters (the study's ``provenance``), so that it works whichever
parameters the sweep varied and however the study lays them out, and
gathers per shape and Gamma what the summary says: the fraction of seeds
that tilted (tilts or topples) with its Wilson interval, the most common
regime, the mean final immersion and the mean immersion at the tilt's
onset (:func:`onset_immersion`), the runs that turned past the shape's
own overturn angle (the regime's topple threshold is the brief's 45 degree
for every shape), the median times to sink and to tilt, the seeds that
never settled or never tilted counted as censored (:func:`censored_median`),
and how close to the container's floor the body came.
:func:`compare_with_model` fits the tilt-onset model
(:mod:`analysis.tilt_onset`) on part of the map and scores it on the rest.
"""

import json
from collections import Counter, OrderedDict

import numpy as np

from . import tilt_onset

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


def onset_immersion(time, immersion, tilt_passage_time):
    """The immersion (m) when the rotation first reached the tilt threshold; the final one if it never did.

    The models' input for a body that tilted (:mod:`analysis.tilt_onset`):
    its final immersion is measured after the body turned, and for one
    that toppled onto its side it is the depth of a different shape, so
    it cannot be the depth that decided the turn.  A body that never
    tilted is decided by its final immersion.

    Parameters
    ----------
    time, immersion : array
        The run's record (s, m); NaN past its end.
    tilt_passage_time : float
        First time the rotation reached the threshold (s); NaN if never.
    """
    t, z = np.asarray(time, float), np.asarray(immersion, float)
    ok = np.isfinite(t) & np.isfinite(z)
    if not ok.any():
        return float("nan")
    t, z = t[ok], z[ok]
    if np.isfinite(tilt_passage_time):
        return float(np.interp(tilt_passage_time, t, z))
    return float(z[-1])


def _member(params):
    """The diameter of the intruder's member spheres (m)."""
    return float(params["grain_diameter"]) * float(params.get("member_diameter_ratio", 1.0))


def shape_of(params):
    """(H/W, (left, right) feet in members) of one run's parameters; None for a bare bed."""
    if params.get("intruder") == "none":
        return None
    width, height = float(params["intruder_diameter"]), float(params["intruder_height"])
    aspect = round(height / width, 6)
    if params["intruder"] != "ring":
        return aspect, (0, 0)
    member = _member(params)
    left = max(1, int(round(float(params["ring_height_ratio"]) * height / member)))
    return aspect, (left, int(round(float(params.get("right_foot_ratio", 1.0)) * left)))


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


def regime_table(study, summary):
    """The map: one row (dict of :data:`COLUMNS`) per shape and Gamma, sorted.

    Parameters
    ----------
    study, summary : xarray.Dataset
        A collected study and its analysis (``fraction_tilted`` and its
        interval on the run dims without ``seed``, ``regime`` and
        ``final_immersion`` on the run dims).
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
        if "immersion" in study:
            onset = [onset_immersion(study["time"].values, study["immersion"].isel(w).values, t)
                     for w, t in zip(judged_cells, of_judged("tilt_passage_time"))]
        else:   # a study without the record (a hand-made one): the final immersion, the only one known
            onset = of_judged("final_immersion")
        width = float(params["intruder_diameter"])
        overturn = tilt_onset.Block(width, shape[0] * width, feet=shape[1], member=_member(params)).overturn_angle
        clearance = of_judged("floor_clearance")
        rows.append(OrderedDict([
            ("aspect", shape[0]), ("feet", shape[1]), ("gamma", gamma), ("seeds", len(judged)),
            ("tilted", sum(r in ("tilts", "topples") for r in judged)),
            ("toppled", sum(r == "topples" for r in judged)),
            ("fraction_tilted", float(frac)),
            ("fraction_tilted_lo", float(summary["fraction_tilted_lo"].isel(pick))),
            ("fraction_tilted_hi", float(summary["fraction_tilted_hi"].isel(pick))),
            ("regime", Counter(judged).most_common(1)[0][0] if judged else ""),
            ("final_immersion", float(np.nanmean(immersion)) if np.isfinite(immersion).any() else float("nan")),
            ("onset_immersion", float(np.nanmean(onset)) if np.isfinite(onset).any() else float("nan")),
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


#: the immersions a model can take as its input: a column of :func:`regime_table`
DEPTHS = ("final_immersion", "onset_immersion")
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

    Each row's immersion, the model's input (:mod:`analysis.tilt_onset`),
    is its seeds' mean ``depth``: by default the immersion at the tilt's
    onset (:func:`onset_immersion`), or the final immersion.

    Parameters
    ----------
    model : str
        A key of :data:`analysis.tilt_onset.MODELS`: "coulomb" (the
        paper's Coulomb and torque argument, parameter φ) or "floating"
        (floating stability with an empirical margin M).

    Returns
    -------
    dict
        ``model``, the ``depth`` it took, its parameter's ``symbol``, the
        fitted ``value``, its ``interval`` of values as likely and its
        ``bootstrap`` interval over the fitted cells
        (:func:`analysis.tilt_onset.bootstrap`); ``train`` and ``test`` (:func:`analysis.tilt_onset.score`:
        loss per case, share right on tilted, share right on toppled);
        ``predicted``: the model's regime per (aspect, feet, gamma).
    """
    predictor, grid, symbol = tilt_onset.MODELS[model]
    judged, shapes, cases = model_cases(rows, width, member, depth)
    fit = [c for c, r in zip(cases, judged) if train(r)]
    rest = [c for c, r in zip(cases, judged) if not train(r)]
    value, interval, _ = tilt_onset.fit(fit, gamma_slide, grid=grid, predictor=predictor, **kw)
    resampled = tilt_onset.bootstrap(fit, gamma_slide, grid=grid, predictor=predictor, **kw)
    predicted = OrderedDict(((r["aspect"], r["feet"], r["gamma"]),
                             predictor(b, r["gamma"], r[depth], value, gamma_slide, **kw))
                            for b, r in zip(shapes, judged))
    scored = dict(predictor=predictor, **kw)
    return {"model": model, "depth": depth, "symbol": symbol, "value": value, "interval": interval,
            "bootstrap": resampled, "train": tilt_onset.score(fit, value, gamma_slide, **scored),
            "test": tilt_onset.score(rest, value, gamma_slide, **scored), "predicted": predicted}
