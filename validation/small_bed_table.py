#!/usr/bin/env python3
"""The calibrated small bed (issue 15): does a smaller bed keep the paper-size bed's physics?

Reads ``validation/small-bed/summary.nc`` (the campaign of
``validation/small-bed.toml``: three plane beds that differ only in size,
both intruders at Gamma 0.3 and 0.5, seeds 1-3, and the bare beds at Gamma
0.1-0.3).  It prints, for every bed:

- the bare bed's surface slip over the walls' amplitude at each Gamma and
  its sliding threshold ``gamma_slide`` (the lowest Gamma from which the
  ratio stays above 0.5), against the paper-size bed's;
- per intruder and Gamma: the final immersion (mm) and folded tilt
  (degree), mean +- the 95 % half-width over seeds, with the difference of
  the means from the paper-size bed's and whether it stays within the
  paper-size bed's seed spread (its standard deviation), the issue's test;
- the fraction of seeds that tilted, the most common regime, and Fisher's
  exact two-sided p against the paper-size bed's (weak with a few seeds:
  0/3 against 3/3 gives p = 0.1);
- the verdict: a bed is calibrated when its Gamma_s is the paper-size
  bed's to one step of the bare beds' grid, every cell's immersion and
  folded tilt stay within the spread, and no fraction tilted differs.

    .venv/bin/python validation/small_bed_table.py [DIR]
"""

import os
import sys
from collections import Counter

import numpy as np
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from results_schema.study_folder import Study  # noqa: E402
from convergence_table import analysed, difference, interval  # noqa: E402  (the validation scripts share their statistics)
from sinktilt.analysis.regime import TILTED, count as regime_count  # noqa: E402

#: the measures compared, their label and their display factor
MEASURES = (("final_immersion", "immersion [mm]", 1e3), ("final_tilt_folded", "folded tilt [deg]", 1.0))
#: the fractions tilted differ when Fisher's exact two-sided p is below this
ALPHA = 0.05


def beds(summary, study):
    """(label, variant) of every bed, the paper-size reference (the most grains) first.

    The label gives the bed's depth: the mean ``bed_surface_z`` of its runs.
    """
    out = []
    for v in summary.variant.values:
        n = int(summary["n_grains_parameter"].sel(variant=v))  # the study's n_grains is each run's recorded count
        box = float(summary["box_x"].sel(variant=v))
        depth = float(study["bed_surface_z"].sel(variant=v).mean())
        out.append((n, "%d grains, %.0f cm long, %.1f cm deep" % (n, box * 100, depth * 100), str(v)))
    return [(label, v) for _, label, v in sorted(out, reverse=True)]


def sliding(summary, variant):
    """(gamma_slide, [(Gamma, slip ratio)]) of a bed's bare runs."""
    bare = summary.sel(intruder="none", variant=variant)
    # a bare run has no depth, so it is not 'included'; its slip is measured all the same
    ratio = bare["surface_slip_ratio"].where(bare["status"] == "ok").mean("seed")
    points = [(float(g), float(r)) for g, r in zip(bare.gamma.values, ratio.values) if np.isfinite(r)]
    return float(bare["gamma_slide"]), points


def regimes(summary, variant, **cell):
    sel = summary.sel(variant=variant, **cell)
    return [str(r) for r, i in zip(sel["regime"].values, sel["included"].values) if i == 1 and str(r)]


def main(folder):
    summary = Study(folder).open_summary()
    study = Study(folder).open_study()
    every = beds(summary, study)
    (ref_label, ref), others = every[0], every[1:]
    print("beds: %s; the reference is the paper-size bed (%s)" % ("; ".join(l for l, _ in every), ref_label))
    ref_slide, _ = sliding(summary, ref)
    gammas = sorted(set(g for _, v in every for g, _ in sliding(summary, v)[1]))
    step = min(np.diff(gammas)) if len(gammas) > 1 else 0.0
    print("\n== bare beds: surface slip amplitude / wall amplitude at each Gamma, and Gamma_s")
    for label, v in every:
        slide, points = sliding(summary, v)
        print("  %-38s %s   Gamma_s = %s" % (label, "  ".join("%g: %.2f" % p for p in points),
                                             "%g" % slide if np.isfinite(slide) else "not reached"))
    verdict = dict((v, [abs(sliding(summary, v)[0] - ref_slide) <= step + 1e-9]) for _, v in others)
    cells = [(str(i), float(g)) for i in summary.intruder.values if str(i) != "none"
             for g in summary.gamma.values
             if (summary["status"].sel(intruder=i, gamma=g, variant=ref) == "ok").any()]
    for name, text, k in MEASURES:
        print("\n== %s: mean +- 95 %% half-width over seeds; difference from the paper-size bed (95 %% Welch), "
              "within its seed spread (std)?" % text)
        for intruder, gamma in cells:
            cell = dict(intruder=intruder, gamma=gamma)
            ref_values = k * analysed(summary, name, variant=ref, **cell)
            spread = float(np.nanstd(ref_values, ddof=1))
            print("  %s, Gamma = %g (paper-size seed spread %.2f)" % (intruder, gamma, spread))
            for label, v in every:
                values = k * analysed(summary, name, variant=v, **cell)
                mean, half, n = interval(values)
                line = "    %-38s %7.2f +- %5.2f (n=%d)" % (label, mean, half, n)
                if v != ref and n >= 2:
                    gap, gap_half = difference(ref_values, values)
                    within = abs(gap) <= spread
                    verdict[v].append(within)
                    line += "   %+7.2f +- %5.2f  %s" % (gap, gap_half, "within" if within else "OUTSIDE")
                print(line)
    print("\n== regimes of the seeds, fraction tilted, Fisher's exact p against the paper-size bed")
    for intruder, gamma in cells:
        cell = dict(intruder=intruder, gamma=gamma)
        ref_reg = regimes(summary, ref, **cell)
        ref_k = int(regime_count(ref_reg, None, TILTED)[0])
        print("  %s, Gamma = %g" % (intruder, gamma))
        for label, v in every:
            reg = regimes(summary, v, **cell)
            kt = int(regime_count(reg, None, TILTED)[0])
            common = Counter(reg).most_common(1)[0][0] if reg else ""
            line = "    %-38s tilted %d/%d  most common: %-13s" % (label, kt, len(reg), common)
            if v != ref and reg and ref_reg:
                p = stats.fisher_exact([[kt, len(reg) - kt], [ref_k, len(ref_reg) - ref_k]])[1]
                # with a few seeds only a large difference is detectable: the test is weak, and says so
                verdict[v].append(p >= ALPHA)
                line += "  p = %.2f, %s" % (p, "no difference found" if p >= ALPHA else "DIFFERS")
            print(line)
    print("\n== verdict (Gamma_s to one step of %g; every cell's immersion and folded tilt within the spread; no "
          "fraction tilted that differs at p < %g)" % (step, ALPHA))
    for label, v in others:
        print("  %-38s %s (%d of %d tests pass)" % (label, "calibrated" if all(verdict[v]) else "not calibrated",
                                                   sum(verdict[v]), len(verdict[v])))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "small-bed"))
