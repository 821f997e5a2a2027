"""The floating model's margin M derived from the bed's yield, against the fitted one, on the regime map (issue 30).

::

    .venv/bin/python validation/yield_margin_claims.py [REGIME_DIR [PAPER2D_DIR]]

reads the regime map's archive (default ``validation/regime``) and
paper2d's (default ``validation/paper2d``; the output is kept as
``validation/yield-margin/claims.txt``) and prints, by
:mod:`sinktilt.analysis.yield_margin`, every margin asked at the tilt angle
of 10 degrees:

1. the inputs: the bed's Coulomb friction taken two ways, as its sliding
   onset Gamma_s (``gamma_slide``, Gamma_s = mu_eff) and as the contacts'
   friction, and the fitted M with its intervals (docs/regime.md);
2. where the bodies turn (:mod:`sinktilt.analysis.pivot`): the pivot's
   height over the centre's (0 at the lowest point, 1 at the centre), per
   archive and intruder, over the runs that turned 10 degrees;
3. per H/W = 1 cell (the cells M is fitted on), the models' input s, the
   instability about the base F, the sides' margin about the base at each
   friction, the share of the rigid base's moment the base must add, and
   the sides' margin in the floating model's own terms (with and without
   the sides' shear);
4. the derived margins against the fitted M, what the toppled share
   follows across those cells (Spearman, descriptive), and the angle up to
   which the sides alone would hold the median cell;
5. the balance about the base with the sides' yield (no parameter) scored
   as the fitted model is: right on tilted / toppled on H/W = 1 and on the
   other shapes, beside the fitted M and M = 1.
"""

import math
import os
import sys

import numpy as np
from scipy.stats import spearmanr

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from sinktilt.analysis import pivot, regime_map, tilt_onset, yield_margin  # noqa: E402
from sinktilt.plots.regime_map import foundation_label, gamma_slide_of, map_and_model  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

REGIME = os.path.join(HERE, "regime")
PAPER2D = os.path.join(HERE, "paper2d")


def contact_friction(study):
    """The contacts' friction of a study's runs: its one value, or an error that names what it found."""
    if "friction" not in study.variables:
        raise SystemExit("yield_margin_claims: the study records no 'friction'")
    return _one_value(study, "friction")


def _one_value(study, name):
    """The one value of ``name`` over a study's runs, or an error that names what it found."""
    values = sorted({float(v) for v in np.atleast_1d(study[name].values).ravel()})
    if len(values) != 1:
        raise SystemExit("yield_margin_claims: the study's runs have several %s (%s)" % (name, values))
    return values[0]


def pivots(study, summary):
    """{intruder: [pivot height over centre height]} of a study's analysed runs that have a pivot.

    Parameters
    ----------
    study, summary : xarray.Dataset
        A collected study and its analysis (``included`` picks the runs).

    Returns
    -------
    dict
    """
    freq = _one_value(study, "freq")
    dims = [d for d in study["depth"].dims if d != "time"]
    stacked, included = study.stack(run=dims), summary["included"].stack(run=dims)
    out = {}
    for i in range(stacked.sizes["run"]):
        run = stacked.isel(run=i)
        if not int(included.isel(run=i)):
            continue
        height, centre, reason = pivot.pivot_height(
            study["time"].values, freq, run["center_x"].values, run["center_z"].values, run["base_z"].values,
            run["tilt"].values, run["tilt_azimuth"].values)
        if not reason:
            out.setdefault(str(run["intruder"].values), []).append(height / centre)
    return out


def print_pivots(label, folder):
    """One line a intruder: the pivot heights' median, quartiles and how many lie below the lowest point."""
    study, summary = Study(folder).open_study(), Study(folder).open_summary()
    for intruder, values in sorted(pivots(study, summary).items()):
        q = np.percentile(values, [25, 50, 75])
        print("  %s %s: %d runs with a pivot (turned 10 degree, not too steadily); the pivot's height over the "
              "centre's: median %.2f, quartiles %.2f to %.2f; below the lowest point in %d"
              % (label, intruder, len(values), q[1], q[0], q[2], sum(v < 0 for v in values)))


def _score(cases, slide, predictor, value):
    """'tilted / toppled %' right of ``cases`` by ``predictor`` with ``value`` (:func:`tilt_onset.score`)."""
    _, tilted, toppled = tilt_onset.score(cases, value, slide, predictor=predictor)
    return "%3.0f / %3.0f %%" % (100 * tilted, 100 * toppled)


def main(folder, paper2d):
    """Print the claims of the regime map in ``folder`` and of paper2d in ``paper2d``."""
    study, summary = Study(folder).open_study(), Study(folder).open_summary()
    rows, models, width, member = map_and_model(study, summary)
    slide = gamma_slide_of(summary)
    frictions = (("mu = Gamma_s", slide), ("mu = contact friction", contact_friction(study)))
    fitted = models["floating"]
    theta = yield_margin.THETA
    print("yield margin on %s (issue 30): the floating model's M derived from the bed's yield, every margin asked at "
          "theta = %g degree" % (os.path.basename(os.path.abspath(folder)), math.degrees(theta)))
    print("1. inputs: Gamma_s %g; %s; fitted M %.2f [%.2f, %.2f], bootstrap [%.2f, %.2f] (input: %s)"
          % ((slide, "; ".join("%s %g (K_p %.2f, K_a %.2f)" % ((n, mu) + yield_margin.rankine(mu))
                               for n, mu in frictions), fitted["value"]) + tuple(fitted["interval"])
             + tuple(fitted["bootstrap"][:2]) + (fitted["depth"],)))
    print("2. where the bodies turn (0: about the lowest point, 1: about the centre)")
    print_pivots("paper2d", paper2d)
    print_pivots("regime", folder)
    judged, blocks, cases = regime_map.model_cases(rows, width, member)
    square = [(b, r) for b, r in zip(blocks, judged) if r["aspect"] == 1.0]
    first, mu0 = frictions[0]
    print("3. the H/W = 1 cells, about the base: s, F, the sides' margin (%s), the base's share needed (%s); the "
          "sides' margin in the floating model's terms (%s, without the sides' shear); toppled"
          % (", ".join(n for n, _ in frictions), first, first))
    floating_frame, bare, shares, margins = [], [], [], dict((n, []) for n, _ in frictions)
    unstable = [yield_margin.instability(b, r[regime_map.MODEL_DEPTH]) for b, r in square]
    for (b, r), f in zip(square, unstable):
        d = r[regime_map.MODEL_DEPTH]
        for n, mu in frictions:
            margins[n].append(yield_margin.base_margin(b, d, mu))
        shares.append(yield_margin.base_share_needed(b, d, mu0))
        floating_frame.append(yield_margin.floating_frame_margin(b, d, mu0))
        bare.append(yield_margin.floating_frame_margin(b, d, mu0, wall_friction=False))
        print("  %-26s Gamma %-5g s %.2f  F %.2f  sides %s  base share %.2f  floating terms %.2f, %.2f  toppled %d/%d"
              % (foundation_label(r["feet"]), r["gamma"], d / b.total_height, f,
                 " ".join("%.2f" % margins[n][-1] for n, _ in frictions), shares[-1], floating_frame[-1], bare[-1],
                 r["toppled"], r["seeds"]))
    print("4. the derived margins against the fitted M %.2f:" % fitted["value"])
    print("  in the floating model's terms (%s): median %.2f, range %.2f to %.2f; without the sides' shear median "
          "%.2f, range %.2f to %.2f" % (first, np.median(floating_frame), min(floating_frame), max(floating_frame),
                                        np.median(bare), min(bare), max(bare)))
    for n, _ in frictions:
        held = sum(f <= m for f, m in zip(unstable, margins[n]))
        print("  about the base (%s): F %.2f to %.2f against the sides' margin %.2f to %.2f; the sides hold %d of %d "
              "cells" % (n, min(unstable), max(unstable), min(margins[n]), max(margins[n]), held, len(square)))
    print("  the base's share of its rigid-ground moment needed (%s): median %.2f, range %.2f to %.2f"
          % (first, np.median(shares), min(shares), max(shares)))
    # what the toppled share follows across the cells (descriptive: the cells of a seed share its bed)
    toppled = [r["toppled"] / float(r["seeds"]) for _, r in square]
    gap = [f - m for f, m in zip(unstable, margins[first])]
    print("  the toppled share across the %d cells, Spearman (descriptive: the cells of a seed share its bed): "
          "with Gamma %s; with F minus the sides' margin %s; with the base's share needed %s"
          % ((len(square),) + tuple("%.2f (p %.1g)" % tuple(spearmanr(toppled, v)) for v in
                                    ([r["gamma"] for _, r in square], gap, shares))))
    s_median = float(np.median([r[regime_map.MODEL_DEPTH] / b.total_height for b, r in square]))
    flat = tilt_onset.Block(width, width, member=member)
    d_median = s_median * flat.total_height
    need = yield_margin.side_moment(flat, d_median, mu0) / ((yield_margin.overturning(flat)
                                                              - yield_margin.buoyant_righting(flat, d_median)))
    print("  the flat square at the median s %.2f: F %.2f; the sides (%s) alone hold it up to %.1f degree; they "
          "would need %.1f times their moment to hold it at %g degree"
          % (s_median, yield_margin.instability(flat, d_median), first, math.degrees(need),
             (yield_margin.instability(flat, d_median) - 1.0) / (yield_margin.base_margin(flat, d_median, mu0) - 1.0),
             math.degrees(theta)))
    rankine_passive = yield_margin.rankine(mu0)[0]
    print("  Coulomb's passive pressure with the sides' friction (delta = phi, %s) over Rankine's: %.2f; a square is "
          "unstable about its base (F > 1) up to s %.2f" % (first, yield_margin.coulomb_passive(mu0, mu0)
                                                          / rankine_passive, math.sqrt(5.0 / 6.0)))
    print("5. right on tilted / toppled, by the majority of seeds: H/W = 1 | the others")
    other = [c for c, r in zip(cases, judged) if r["aspect"] != 1.0]
    on_fit = [c for c, r in zip(cases, judged) if r["aspect"] == 1.0]
    lines = [("the floating model, M %.2f fitted on H/W = 1" % fitted["value"], tilt_onset.predict_floating,
              fitted["value"]),
             ("the floating model with M = 1 (at rest below Gamma_s)", tilt_onset.predict_floating, 1.0)]
    lines += [("about the base with the sides' yield, %s (no parameter)" % n, yield_margin.predict_about_base, mu)
              for n, mu in frictions]
    for name, predictor, value in lines:
        print("  %s | %s  %s" % (_score(on_fit, slide, predictor, value), _score(other, slide, predictor, value),
                                 name))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else REGIME, sys.argv[2] if len(sys.argv) > 2 else PAPER2D)
