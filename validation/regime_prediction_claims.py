"""The regime models fed with a predicted immersion instead of a measured one (issue 30), on ``validation/regime``.

::

    .venv/bin/python validation/regime_prediction_claims.py [DIR]

(its output is kept as ``validation/regime-prediction/claims.txt``; it takes
a few minutes: 75 fits of the sinking predictor).  It prints:

1. per cell (shape and Γ) the DEM's regime and the three immersions a model
   can take, as fractions of the body's height: the depth when most seeds
   had tilted (the map's input, which depends on the outcome), the final
   one, and the predicted one (:mod:`sinktilt.analysis.predicted_immersion`: the
   sinking predictor fitted on the shape's other Γ);
2. each model (Coulomb-torque, phi; floating, M) fitted on H/W = 1 and scored
   on the other shapes, with each input;
3. the rules without a parameter, with the predicted immersion where they
   take one.

The predictions are frozen in the table of part 1: tests/test_validation.py
recomputes two shapes' predictions, and every score of parts 2 and 3 from
the table.

::

    .venv/bin/python validation/regime_prediction_claims.py --start-spread [DIR]

prints instead, per cell, how far the training Γ fix its prediction
(:func:`sinktilt.analysis.predicted_immersion.start_spread`): the range of
the predicted s / H over the fit's starts that end within 1 % of the best
cost, how many do, and the next start's cost over the best.  Where the range
is wide or one start alone is best, a rerun on another machine may print
another value in the table (docs/regime.md says which cells).
"""

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, HERE)

from sinktilt.analysis import predicted_immersion, regime_map  # noqa: E402
from sinktilt.analysis.regime_prediction import BASELINES  # noqa: E402
from sinktilt.plots.regime_map import MODEL_NAMES, gamma_slide_of, shares  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

STUDY = os.path.join(HERE, "regime")
#: the map's body width and member size (validation/regime: W = 40 mm, 4 mm grains)
WIDTH, MEMBER = 0.04, 0.004
#: the part-1 table's line format: aspect, feet, Gamma, regime, s/H onset, final, predicted
ROW = "  %-4g %-7s %-5g %-14s %5.2f %5.2f %5.2f"


def body_height(cell):
    """The total height (m) of the map's body of ``cell`` (a row, or any mapping with its aspect and feet)."""
    return regime_map.blocks([cell], WIDTH, MEMBER)[0].total_height


def feet_text(feet):
    return "%d,%d" % feet


def print_table(rows):
    print("1. per cell: the DEM's regime (majority of seeds) and s / H_tot at the tilt (onset), at the end (final), "
          "predicted")
    print("  H/W  feet    Gamma regime         onset final predicted")
    for r in rows:
        height = body_height(r)
        print(ROW % (r["aspect"], feet_text(r["feet"]), r["gamma"], r["regime"] or "-", r["onset_immersion"] / height,
                     r["final_immersion"] / height, r["predicted_immersion"] / height))


def print_scores(rows, slide):
    print("2. each model fitted on H/W = 1, scored on the others: right on tilted / toppled (majority of seeds)")
    for model in ("coulomb", "floating"):
        for depth in regime_map.DEPTHS:
            m = regime_map.compare_with_model(rows, slide, width=WIDTH, member=MEMBER, model=model, depth=depth)
            print("  %-34s input %-19s %s = %.2f [%.2f, %.2f]; H/W = 1: %s; the others: %s"
                  % (MODEL_NAMES[model], depth, m["symbol"], m["value"], m["interval"][0], m["interval"][1],
                     shares(m["train"]), shares(m["test"])))


def print_baselines(rows, slide):
    print("3. rules without a parameter (the floating diagnostic at each input): right on tilted / toppled, "
          "H/W = 1 | the others")
    for depth in regime_map.DEPTHS:
        judged = [r for r in rows if r["seeds"] and np.isfinite(r[depth])]
        tilted = np.array([r["tilted"] > r["seeds"] / 2.0 for r in judged])
        toppled = np.array([r["toppled"] > r["seeds"] / 2.0 for r in judged])
        square = np.array([r["aspect"] == 1.0 for r in judged])
        blocks = regime_map.blocks(judged, WIDTH, MEMBER)
        for name, tilts, topples in BASELINES:
            if "floating" not in name and depth != regime_map.DEPTHS[0]:
                continue  # the other rules take no immersion: once is enough
            guess_tilt = np.array([bool(tilts(b, r["gamma"], r[depth], slide)) for b, r in zip(blocks, judged)])
            guess_topple = np.array([bool(topples(b, r["gamma"], r[depth], slide)) for b, r in zip(blocks, judged)])
            cells = ["%3.0f / %3.0f %%" % (100 * np.mean(guess_tilt[m] == tilted[m]),
                                           100 * np.mean(guess_topple[m] == toppled[m])) for m in (square, ~square)]
            label = name + (" [input %s]" % depth if "floating" in name else "")
            print("  %s | %s  %s" % (cells[0], cells[1], label))


def rows_of(folder):
    """The map's rows with their predicted immersion, and the sliding onset."""
    folder = Study(folder)
    study, summary = folder.open_study(), folder.open_summary()
    rows = regime_map.regime_table(study, summary)
    predicted_immersion.add_to_rows(rows, study, summary)
    # frozen as the table prints them (s / H to 2 decimals): the scores follow from the table alone
    for r in rows:
        height = body_height(r)
        r["predicted_immersion"] = round(r["predicted_immersion"] / height, 2) * height
    return rows, gamma_slide_of(summary)


def print_start_spread(study_dir):
    """Per cell: the best prediction of s / H, its range over the starts within 1 % of the best cost, how many."""
    folder = Study(study_dir)
    study, summary = folder.open_study(), folder.open_summary()
    spread = predicted_immersion.start_spread(study, summary)
    print("the predicted s / H over the fit's starts within %g %% of the best cost (%s)"
          % (100 * predicted_immersion.NEAR_BEST, os.path.basename(os.path.normpath(study_dir))))
    print("  H/W  feet    Gamma  best   low  high  near  next/best")
    for (aspect, feet, gamma), row in spread.items():
        height = body_height(dict(aspect=aspect, feet=feet))
        print("  %-4g %-7s %-5g %5.2f %5.2f %5.2f  %4d  %9.3f" % (
            aspect, feet_text(feet), gamma, row["best"] / height, row["low"] / height, row["high"] / height,
            row["near"], row["second"]))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("study", nargs="?", default=STUDY)
    parser.add_argument("--start-spread", action="store_true",
                        help="print how far the training Gamma fix each prediction, instead of the claims")
    args = parser.parse_args(argv)
    if args.start_spread:
        print_start_spread(args.study)
        return 0
    rows, slide = rows_of(args.study)
    print("regime prediction on %s (issue 30): the models' input predicted from Gamma and the ramp, not measured; "
          "Gamma_s = %g" % (os.path.basename(os.path.normpath(args.study)), slide))
    print_table(rows)
    print_scores(rows, slide)
    print_baselines(rows, slide)
    return 0


if __name__ == "__main__":
    sys.exit(main())
