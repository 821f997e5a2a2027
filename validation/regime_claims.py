#!/usr/bin/env python3
"""The numbers behind docs/regime.md's findings, from ``validation/regime`` (issue 14).

Reads ``study.nc`` and ``summary.nc`` of the regime campaign (3 aspect
ratios x 5 foundations x 5 Gamma, seeds 1-3) through the map's own table
(:func:`sinktilt.analysis.regime_map.regime_table`), so that it counts what the
report and the figure count, and prints:

- the map: per shape and Gamma the seeds tilted / toppled of those judged;
- the paper's contrast at H/W = 1: the flat base against each foundation,
  pooled over the Gamma from the bed's sliding onset up to below the
  strongest, with Fisher's exact p;
- per aspect ratio, toppled and tilted pooled over every foundation and
  Gamma >= the sliding onset, and by the feet's depth;
- the tall bodies below the sliding onset: sunk and toppled anyway, with
  the floating-stability diagnostic at the measured immersion, and the
  immersion gained below the onset per aspect ratio;
- the two models (:mod:`sinktilt.analysis.tilt_onset`: the Coulomb-torque model,
  phi, and the floating model, M): fitted on H/W = 1 and tested on the
  rest, then fitted with each aspect ratio left out in turn, the cells where
  each is wrong, and what rules without a parameter get right;
- the time to tilt 10 degree against the sink time, per foundation.

    .venv/bin/python validation/regime_claims.py [DIR]
"""

import math
import os
import sys

import numpy as np
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, HERE)
from convergence_table import interval  # noqa: E402

from sinktilt.analysis import regime_map, tilt_onset  # noqa: E402
from sinktilt.analysis.regime import AT_REST, SINKS_UPRIGHT, TILTS, TOPPLES, is_tilted  # noqa: E402
from sinktilt.analysis.regime_prediction import BASELINES  # noqa: E402
from sinktilt.analysis.thresholds import count_table, stratified_exact_test, wilson_interval  # noqa: E402
from sinktilt.plots.regime_map import MODEL_NAMES, foundation_label, gamma_slide_of, map_and_model, shares  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

#: the contrast at H/W = 1 is pooled over these Gamma: from the sliding onset, below the strongest
CONTRAST_GAMMA = (0.25, 0.35, 0.6)


def in_contrast(g):
    """Whether Gamma ``g`` is one of the pre-fixed pooling's (CONTRAST_GAMMA)."""
    return any(abs(g - c) < 1e-9 for c in CONTRAST_GAMMA)


def from_onset(g):
    """Whether Gamma ``g`` is at or above the sliding onset (the pooling chosen after seed 2)."""
    return g >= CONTRAST_GAMMA[0] - 1e-9


def load(folder):
    """(study, summary, rows, models, width, member) of the campaign in ``folder``."""
    study = Study(folder).open_study()
    summary = Study(folder).open_summary()
    rows, models, width, member = map_and_model(study, summary)
    return study, summary, rows, models, width, member


def pooled(rows, **where):
    """(tilted, toppled, seeds) summed over the rows whose fields match ``where`` (callables are tests)."""
    picked = [r for r in rows if all(v(r[k]) if callable(v) else r[k] == v for k, v in where.items())]
    return (sum(r["tilted"] for r in picked), sum(r["toppled"] for r in picked), sum(r["seeds"] for r in picked))


def wilson(k, n):
    """'k/n [lo, hi]' with the 95 % Wilson interval."""
    if not n:
        return "0/0"
    _, lo, hi = wilson_interval(k, n)
    return "%d/%d [%.2f, %.2f]" % (k, n, lo, hi)


def fisher(a, b):
    """Fisher's exact two-sided p of the counts a = (k, n) against b = (k, n)."""
    return stats.fisher_exact(count_table(a, b))[1]


def by_gamma(rows, gammas, which):
    """Fisher's test of the footed shapes against the flat base at H/W = 1, stratified by Gamma.

    Returns (observed, expected, p) of :func:`sinktilt.analysis.thresholds.stratified_exact_test`
    for ``which`` ("tilted" or "toppled"): within each Gamma the foundations
    are compared with the flat base only, so that pooling Gammas where the
    shapes were run in different proportions cannot make a contrast.
    """
    column = {"tilted": 0, "toppled": 1}[which]
    tables = []
    for g in gammas:
        at = lambda v, g=g: abs(v - g) < 1e-9  # noqa: E731
        footed = pooled(rows, aspect=1.0, feet=lambda f: f != (0, 0), gamma=at)
        flat = pooled(rows, aspect=1.0, feet=(0, 0), gamma=at)
        tables.append(count_table((footed[column], footed[2]), (flat[column], flat[2])))
    return stratified_exact_test(tables)


def shapes(rows):
    """The (aspect, feet) of the map, sorted."""
    return sorted(set((r["aspect"], r["feet"]) for r in rows))


def print_map(rows):
    gammas = sorted(set(r["gamma"] for r in rows))
    print("== the map: seeds tilted (tilts or topples) / toppled / judged, per Gamma %s" % ", ".join("%g" % g for g in gammas))
    by = dict(((r["aspect"], r["feet"], r["gamma"]), r) for r in rows)
    for aspect, feet in shapes(rows):
        cells = []
        for g in gammas:
            r = by.get((aspect, feet, g))
            cells.append("%d/%d/%d" % (r["tilted"], r["toppled"], r["seeds"]) if r else "-")
        print("  H/W %-4g %-26s %s" % (aspect, foundation_label(feet), "  ".join("%-7s" % c for c in cells)))


def print_contrast(rows):
    print("\n== H/W = 1: the flat base against each foundation, pooled over Gamma %s"
          % ", ".join("%g" % g for g in CONTRAST_GAMMA))
    flat = pooled(rows, aspect=1.0, feet=(0, 0), gamma=in_contrast)
    print("  flat base:   tilted %s, toppled %s" % (wilson(flat[0], flat[2]), wilson(flat[1], flat[2])))
    for aspect, feet in shapes(rows):
        if aspect != 1.0 or feet == (0, 0):
            continue
        c = pooled(rows, aspect=1.0, feet=feet, gamma=in_contrast)
        print("  %-26s tilted %s (Fisher p %.1e against the flat base), toppled %s (p %.1e)"
              % (foundation_label(feet), wilson(c[0], c[2]), fisher((c[0], c[2]), (flat[0], flat[2])),
                 wilson(c[1], c[2]), fisher((c[1], c[2]), (flat[1], flat[2]))))
    footed = pooled(rows, aspect=1.0, feet=lambda f: f != (0, 0), gamma=in_contrast)
    print("  every foundation pooled: tilted %s (p %.1e), toppled %s (p %.1e)"
          % (wilson(footed[0], footed[2]), fisher((footed[0], footed[2]), (flat[0], flat[2])),
             wilson(footed[1], footed[2]), fisher((footed[1], footed[2]), (flat[1], flat[2]))))
    # the pooling over every Gamma from the onset on, 1.2 included, was chosen after seed 2 (docs/regime.md)
    flat = pooled(rows, aspect=1.0, feet=(0, 0), gamma=from_onset)
    footed = pooled(rows, aspect=1.0, feet=lambda f: f != (0, 0), gamma=from_onset)
    print("  every Gamma >= %g pooled: flat base tilted %s, toppled %s; every foundation tilted %s (p %.1e), "
          "toppled %s (p %.1e)" % (CONTRAST_GAMMA[0], wilson(flat[0], flat[2]), wilson(flat[1], flat[2]),
                                   wilson(footed[0], footed[2]), fisher((footed[0], footed[2]), (flat[0], flat[2])),
                                   wilson(footed[1], footed[2]), fisher((footed[1], footed[2]), (flat[1], flat[2]))))


def print_stratified_contrast(study, summary, rows):
    """The H/W = 1 contrast within each Gamma (exact, stratified): every seed, then seed 3 alone."""
    print("\n== H/W = 1: every foundation against the flat base within each Gamma (exact test stratified by "
          "Gamma; observed footed count against its expectation)")
    for seeds, picked_rows in (("seeds %s" % ", ".join(str(int(s)) for s in study.seed.values), rows),
                               ("seed 3 alone", seeds_only(study, summary, {3}))):
        gammas = sorted(set(r["gamma"] for r in picked_rows if r["aspect"] == 1.0))
        for label, picked in (("Gamma %s" % ", ".join("%g" % g for g in CONTRAST_GAMMA),
                               [g for g in gammas if in_contrast(g)]),
                              ("every Gamma >= %g" % CONTRAST_GAMMA[0],
                               [g for g in gammas if from_onset(g)])):
            cells = ["%s %d against %.1f, p %.2g" % ((which,) + by_gamma(picked_rows, picked, which))
                     for which in ("tilted", "toppled")]
            print("  %s, %s: %s" % (seeds, label, "; ".join(cells)))


def print_by_aspect(rows, slide):
    print("\n== per aspect ratio, Gamma >= %g (the sliding onset): tilted, toppled" % slide)
    for aspect in sorted(set(r["aspect"] for r in rows)):
        for label, feet in (("flat base", lambda f: f == (0, 0)), ("two feet", lambda f: f[0] and f[0] == f[1]),
                            ("one foot", lambda f: f[0] and not f[1])):
            c = pooled(rows, aspect=aspect, feet=feet, gamma=lambda g: g >= slide - 1e-9)
            print("  H/W %-4g %-10s tilted %-22s toppled %s" % (aspect, label, wilson(c[0], c[2]), wilson(c[1], c[2])))
    print("  two feet, by depth (every aspect ratio, Gamma >= %g):" % slide)
    for depth in sorted(set(r["feet"][0] for r in rows if r["feet"][0] and r["feet"][0] == r["feet"][1])):
        for aspect in sorted(set(r["aspect"] for r in rows)):
            c = pooled(rows, aspect=aspect, feet=lambda f, d=depth: f == (d, d), gamma=lambda g: g >= slide - 1e-9)
            if c[2]:
                print("    %s (%d members) H/W %-4g tilted %-22s toppled %s"
                      % (foundation_label((depth, depth)), depth, aspect, wilson(c[0], c[2]), wilson(c[1], c[2])))


def print_below_onset(rows, slide, width, member):
    print("\n== below the sliding onset (Gamma < %g): immersion (final, at 10°), tilted, toppled; floating stability "
          "at the immersion at 10° (the final one where no seed turned 10°)" % slide)
    for r in rows:
        if r["gamma"] >= slide - 1e-9 or not r["seeds"]:
            continue
        block = tilt_onset.Block(width, r["aspect"] * width, feet=r["feet"], member=member)
        depth = r[regime_map.MODEL_DEPTH]
        unstable = tilt_onset.floating_unstable(block, depth) if math.isfinite(depth) else None
        print("  H/W %-4g %-26s Gamma %-5g immersion %5.1f mm, at 10° %5.1f mm (s = %.2f)  tilted %d/%d "
              "toppled %d/%d  floating %s"
              % (r["aspect"], foundation_label(r["feet"]), r["gamma"], 1e3 * r["final_immersion"], 1e3 * depth,
                 depth / block.total_height, r["tilted"], r["seeds"], r["toppled"], r["seeds"],
                 "unstable" if unstable else "stable"))


def gained_below_onset(study, summary, slide):
    """{H/W: [immersion gained after the start-up (m)]} of the judged runs below Γ_s, every foundation and seed."""
    gained = {}
    for where, params in regime_map.run_parameters(study):
        shape = regime_map.shape_of(params)
        if shape is None or float(params["gamma"]) >= slide - 1e-9 or not str(summary["regime"].isel(where).values):
            continue
        value = float(summary["immersion_after_startup"].isel(where).values)
        if math.isfinite(value):
            gained.setdefault(shape[0], []).append(value)
    return gained


def print_sinking_below_onset(study, summary, slide):
    """The immersion gained after the start-up below Γ_s, per aspect ratio over every foundation and seed."""
    print("\n== immersion gained after the start-up below Gamma_s = %g [mm], every foundation and seed "
          "(mean ± 95 %% half-width, range)" % slide)
    gained = gained_below_onset(study, summary, slide)
    for aspect in sorted(gained):
        v = 1e3 * np.array(gained[aspect])
        mean, half, n = interval(v)
        print("  H/W %-4g %5.1f ± %4.1f (n=%d, %.1f-%.1f)" % (aspect, mean, half, n, v.min(), v.max()))


def print_model(rows, model, slide, width, member, variant_rows=None):
    name = MODEL_NAMES[model["model"]]
    print("\n== the %s, Gamma_s = %g; input: the base's depth when most of a cell's seeds had tilted 10° (else the "
          "final one); right on tilted / toppled, by the majority of seeds" % (name, slide))
    print("  %s fitted on H/W = 1: %.2f [%.2f, %.2f], bootstrap over the seeds [%.2f, %.2f] (unbounded in %.0f %% of "
          "draws); right on %s of its cells, %s of the others"
          % ((model["symbol"], model["value"]) + tuple(model["interval"]) + tuple(model["bootstrap"][:2])
             + (100 * model["bootstrap"][2], shares(model["train"]), shares(model["test"]))))
    final = regime_map.compare_with_model(rows, slide, width=width, member=member, model=model["model"],
                                          depth="final_immersion")
    print("  with the final immersion as input instead: %s %.2f [%.2f, %.2f], bootstrap [%.2f, %.2f] (unbounded in "
          "%.0f %%); right on %s of H/W = 1, %s of the others"
          % ((final["symbol"], final["value"]) + tuple(final["interval"]) + tuple(final["bootstrap"][:2])
             + (100 * final["bootstrap"][2], shares(final["train"]), shares(final["test"]))))
    if variant_rows is not None:
        other = regime_map.compare_with_model(variant_rows, slide, width=width, member=member, model=model["model"])
        print("  with a cell most of whose seeds did not end tilted taken at the end (majority_only): %s %.2f "
              "[%.2f, %.2f], bootstrap [%.2f, %.2f]; right on %s of H/W = 1, %s of the others"
              % ((other["symbol"], other["value"]) + tuple(other["interval"]) + tuple(other["bootstrap"][:2])
                 + (shares(other["train"]), shares(other["test"]))))
    for aspect in sorted(set(r["aspect"] for r in rows)):
        held = regime_map.compare_with_model(rows, slide, width=width, member=member, model=model["model"],
                                             train=lambda r, a=aspect: r["aspect"] != a)
        print("  fitted without H/W = %g: %s %.2f [%.2f, %.2f]; right on %s of the fit, %s of H/W = %g"
              % (aspect, held["symbol"], held["value"], held["interval"][0], held["interval"][1],
                 shares(held["train"]), shares(held["test"]), aspect))
    wrong, agree, judged = [], 0, 0
    for r in rows:
        said = model["predicted"].get((r["aspect"], r["feet"], r["gamma"]))
        if said is None or not r["seeds"]:
            continue
        judged += 1
        agree += said == r["regime"]
        if (is_tilted(said) != (r["tilted"] > r["seeds"] / 2.0)
                or (said == TOPPLES) != (r["toppled"] > r["seeds"] / 2.0)):
            wrong.append((r, said))
    print("  its regime is the cell's (the majority of its seeds') in %d of %d cells; wrong on tilted or toppled in %d:"
          % (agree, judged, len(wrong)))
    for r, said in wrong:
        print("    H/W %-4g %-26s Gamma %-5g DEM %-13s (%d/%d tilted, %d toppled)  model %s"
              % (r["aspect"], foundation_label(r["feet"]), r["gamma"], r["regime"], r["tilted"], r["seeds"],
                 r["toppled"], said))


def print_baselines(rows, models, width, member, slide):
    """The share of cells where each rule, and each model, says tilted / toppled as the majority of seeds does."""
    depth = regime_map.MODEL_DEPTH
    judged = [r for r in rows if r["seeds"] and math.isfinite(r[depth])]
    tilted = np.array([r["tilted"] > r["seeds"] / 2.0 for r in judged])
    toppled = np.array([r["toppled"] > r["seeds"] / 2.0 for r in judged])
    shapes_ = regime_map.blocks(judged, width, member)
    guesses = []
    for key, model in sorted(models.items()):
        said = [model["predicted"][(r["aspect"], r["feet"], r["gamma"])] for r in judged]
        guesses.append(("the %s (%s fitted on H/W = 1)" % (MODEL_NAMES[key], model["symbol"]),
                        [is_tilted(s) for s in said], [s == TOPPLES for s in said]))
    for name, tilts, topples in BASELINES:
        cells = [(b, r["gamma"], r[depth], slide) for b, r in zip(shapes_, judged)]
        guesses.append((name, [bool(tilts(*c)) for c in cells], [bool(topples(*c)) for c in cells]))
    square = np.array([r["aspect"] == 1.0 for r in judged])
    print("  against rules without a parameter, right on tilted / toppled: H/W = 1 | the others | all")
    for name, tilt_guess, topple_guess in guesses:
        right = (np.array(tilt_guess) == tilted, np.array(topple_guess) == toppled)
        print("    %s | %s | %s  %s" % tuple(["%3.0f / %3.0f %%" % (100 * right[0][m].mean(), 100 * right[1][m].mean())
                                          for m in (square, ~square, np.ones_like(square))] + [name]))


def seeds_only(study, summary, seeds):
    """The map's rows of the runs of ``seeds`` alone (the per-run regimes and immersions, recounted)."""
    pick = dict(seed=[i for i, s in enumerate(study.seed.values) if int(s) in seeds])
    return regime_map.regime_table(study.isel(pick), summary.isel(pick))


#: The frozen tests: each model fitted on the H/W = 1 cells of some seeds with one input, and then scored on
#: later seeds' runs alone, with the values the fit gave when it was committed, before the later seeds were
#: collected: (seeds fitted on, seeds scored on, the models' input, {model: its parameter on record}).
#: The floating model's form was chosen after seed 1 (the input then was the final immersion); the base's
#: depth when most seeds had tilted became the input after seed 2, before seed 3 was collected.
FROZEN = (({1}, {2}, "final_immersion", {"coulomb": 0.79, "floating": 1.55}),
          ({1, 2}, {3}, regime_map.MODEL_DEPTH, {"coulomb": 0.64, "floating": 2.39}))


def print_frozen(study, summary, width, member, slide):
    """Each model fitted on the H/W = 1 cells of some seeds, frozen, and scored on later seeds' runs alone."""
    for fitted_on, scored_on, depth, on_record in FROZEN:
        first, later = seeds_only(study, summary, fitted_on), seeds_only(study, summary, scored_on)
        runs = sum(r["seeds"] for r in later)
        print("\n== fitted on seed%s %s (H/W = 1, input %s), frozen, scored on seed%s %s alone (%d runs judged of "
              "%d): right on tilted / toppled"
              % ("s" if len(fitted_on) > 1 else "", "+".join(map(str, sorted(fitted_on))), depth,
                 "s" if len(scored_on) > 1 else "", "+".join(map(str, sorted(scored_on))), runs,
                 len(later) * len(scored_on)))
        _, _, cases = regime_map.model_cases(later, width, member, depth)
        if not cases:
            print("  no judged run of the later seeds yet")
            continue
        square = [c for c in cases if abs(c[0].height - c[0].width) < 1e-12]
        others = [c for c in cases if abs(c[0].height - c[0].width) >= 1e-12]
        for key in sorted(tilt_onset.MODELS):
            fitted = regime_map.compare_with_model(first, slide, width=width, member=member, model=key, depth=depth)
            predictor = tilt_onset.MODELS[key][0]
            scores = [tilt_onset.score(c, on_record[key], slide, predictor=predictor) for c in (square, others)]
            print("  %-22s %s = %.2f on record (refitted now: %.2f [%.2f, %.2f]); on the later seeds: H/W = 1 %s "
                  "(%d cells), the others %s (%d cells)"
                  % (MODEL_NAMES[key], fitted["symbol"], on_record[key], fitted["value"], fitted["interval"][0],
                     fitted["interval"][1], shares(scores[0]), len(square), shares(scores[1]), len(others)))


def tilt_over_sink(study, summary):
    """{feet: [time to tilt 10° / sink time]} of the judged runs that did both."""
    groups = {}
    for where, params in regime_map.run_parameters(study):
        shape = regime_map.shape_of(params)
        if shape is None or not str(summary["regime"].isel(where).values):
            continue
        tilt = float(summary["tilt_passage_time"].isel(where).values)
        sink = float(summary["sink_time"].isel(where).values)
        if math.isfinite(tilt) and math.isfinite(sink):
            groups.setdefault(shape[1], []).append(tilt / sink)
    return groups


def print_passage_times(study, summary):
    print("\n== time to tilt 10 degree against the sink time, runs that tilted (median ratio, share tilting first)")
    groups = tilt_over_sink(study, summary)
    for feet in sorted(groups):
        ratio = np.array(groups[feet])
        print("  %-26s n %3d  median %.2f  tilted first %d/%d" % (foundation_label(feet), ratio.size, np.median(ratio),
                                                                  int((ratio < 1).sum()), ratio.size))


#: shapes off the map the models are asked about before they run (validation/regime-aspect.toml):
#: (H/W, feet in members), at the immersed fractions s of the envelope and the Gamma listed
UNSEEN_SHAPES = ((1.25, (0, 0)), (1.5, (0, 0)), (1.75, (0, 0)), (1.25, (2, 2)), (1.5, (2, 2)), (1.75, (2, 2)))
UNSEEN_FRACTIONS = (0.15, 0.2, 0.25, 0.3, 0.35)
UNSEEN_GAMMA = (0.35, 0.6)


def print_unseen(models, width, member, slide):
    """Each model's regime, as fitted on the map's squares, for the shapes between H/W = 1 and 2 the map lacks.

    The models take the measured immersion, so each says its regime at
    every immersed fraction s of the envelope, s the models' input over
    the envelope's height: the depth of the base's middle when most of a
    cell's seeds had tilted 10° (the final one if most never did,
    :func:`sinktilt.analysis.regime_map.onset_immersion`).  The range of s at which
    the body stays on its face is the prediction to check against the
    campaign's measured s.
    """
    print("\n== predictions for shapes off the map (validation/regime-aspect.toml), at immersed fraction s of the "
          "envelope and Gamma %s" % ", ".join("%g" % g for g in UNSEEN_GAMMA))
    print("  %-34s %-34s %s" % ("shape", "model", "  ".join("s=%-4g" % f for f in UNSEEN_FRACTIONS)))
    letter = {SINKS_UPRIGHT: "U", TILTS: "T", TOPPLES: "X", AT_REST: "R"}
    for aspect, feet in UNSEEN_SHAPES:
        block = tilt_onset.Block(width, aspect * width, feet=feet, member=member)
        for key in sorted(models):
            predictor = tilt_onset.MODELS[key][0]
            said = ["/".join(letter[predictor(block, g, f * block.total_height, models[key]["value"], slide)]
                             for g in UNSEEN_GAMMA) for f in UNSEEN_FRACTIONS]
            print("  H/W %-5g %-24s %-34s %s" % (aspect, foundation_label(feet), "%s (%s = %.2f)" % (
                MODEL_NAMES[key], models[key]["symbol"], models[key]["value"]), "  ".join("%-6s" % x for x in said)))
    print("  U sinks upright, T tilts, X topples (at each Gamma, /-separated)")


#: the models as the complete map fitted them (claims.txt, committed before validation/regime-aspect ran),
#: with the map's sliding onset: the predictions the aspect campaign scores
ASPECT_ON_RECORD = {"coulomb": 0.67, "floating": 1.73}
ASPECT_GAMMA_SLIDE = 0.25


def print_aspect(folder, width, member):
    """The campaign between H/W = 1 and 2 (validation/regime-aspect) against the models frozen on the map."""
    if not os.path.exists(Study(folder).study_path):
        return
    study = Study(folder).open_study()
    summary = Study(folder).open_summary()
    rows = regime_map.regime_table(study, summary)
    judged = sum(r["seeds"] for r in rows)
    print("\n== %s: %d runs judged; each model as fitted on the map (%s), Gamma_s = %g"
          % (os.path.basename(folder), judged, ", ".join("%s = %g" % (tilt_onset.MODELS[k][2], v)
                                                          for k, v in sorted(ASPECT_ON_RECORD.items())),
             ASPECT_GAMMA_SLIDE))
    judged_rows, shapes_, cases = regime_map.model_cases(rows, width, member)
    for r, block in zip(judged_rows, shapes_):
        depth = r[regime_map.MODEL_DEPTH]
        guesses = [tilt_onset.MODELS[k][0](block, r["gamma"], depth, v, ASPECT_GAMMA_SLIDE)
                   for k, v in sorted(ASPECT_ON_RECORD.items())]
        print("  H/W %-5g %-24s Gamma %-5g s = %.2f (final %.2f)  DEM %d/%d tilted, %d toppled (%s)  models: %s"
              % (r["aspect"], foundation_label(r["feet"]), r["gamma"], depth / block.total_height,
                 r["final_immersion"] / block.total_height, r["tilted"], r["seeds"], r["toppled"], r["regime"],
                 ", ".join("%s %s" % (MODEL_NAMES[k].split(" ")[0], g)
                           for k, g in zip(sorted(ASPECT_ON_RECORD), guesses))))
    for key, value in sorted(ASPECT_ON_RECORD.items()):
        score = tilt_onset.score(cases, value, ASPECT_GAMMA_SLIDE, predictor=tilt_onset.MODELS[key][0])
        print("  %-22s right on tilted / toppled in %s of %d cells" % (MODEL_NAMES[key], shares(score), len(cases)))


def main(folder):
    study, summary, rows, models, width, member = load(folder)
    slide = gamma_slide_of(summary)
    judged = sum(r["seeds"] for r in rows)
    print("regime: %d runs judged over %d shapes x %d Gamma; Gamma_s = %g; W = %.0f mm"
          % (judged, len(shapes(rows)), len(set(r["gamma"] for r in rows)), slide, 1e3 * width))
    print_map(rows)
    print_contrast(rows)
    print_stratified_contrast(study, summary, rows)
    print_by_aspect(rows, slide)
    print_below_onset(rows, slide, width, member)
    print_sinking_below_onset(study, summary, slide)
    variant_rows = regime_map.regime_table(study, summary, majority_only=True)
    for key in sorted(models):
        print_model(rows, models[key], slide, width, member, variant_rows)
    if models:
        print_baselines(rows, models, width, member, slide)
        print_frozen(study, summary, width, member, slide)
        print_unseen(models, width, member, slide)
    print_passage_times(study, summary)
    print_aspect(os.path.join(os.path.dirname(os.path.abspath(folder)), "regime-aspect"), width, member)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "regime"))
