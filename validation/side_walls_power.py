"""The seeds of the side-walls campaign, from 3d-wide's walled No-ring (issue 26, test 3).

Prints the numbers ``validation/side-walls/hypotheses.md`` quotes::

    .venv/bin/python validation/side_walls_power.py

The campaign compares the rough No-ring of 3d-wide (D/d = 8) in the walled
3D box with the same body in the bed periodic along y, at Gamma 0.3 and 0.6.
Different geometries do not share a bed, so the arms are independent
samples of seeds; a seed's value is its mean over the two Gamma of L, and
the test is a one-sided Mann-Whitney U over seeds.

**L, the lean** (:func:`sinktilt.analysis.lean.last_cycle_lean`): the angle from vertical of the
intruder's axis averaged over the last full cycle of the run (raw, not
folded).  Not R, the largest rotation: in 3D the flat cylinder rocks in
the shaking plane within every cycle by 10-20 deg at Gamma 0.6, so R stays
above 10 deg even for a body that never leans (the campaign's referee,
session 16).  The cycle mean of the axis cancels a symmetric rocking.

The spread of the seed value in 3d-wide (seeds 1-3, the ones with both
Gamma) stands in for both arms'; from 3 seeds it is loose (its 95 %
interval is printed).  The power is a one-sided two-sample t test's
(statsmodels), inflated by the Mann-Whitney test's asymptotic relative
efficiency 3 / pi: an approximation, at the effects listed.

The binary test (upright, L < 10 deg, at Gamma 0.6) is a one-sided Fisher
exact test on seeds (one run per seed at that Gamma), conditional on the
margins, so valid whatever the walled arm's new seeds give: the table gives
p for each count of upright periodic seeds against each walled count.
"""

import math
import os
import sys

import numpy as np
import xarray as xr
from scipy.stats import chi2, fisher_exact

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from results_schema.study_folder import Study  # noqa: E402
from rank_power import seeds_unpaired, unpaired_power  # noqa: E402  (validation/, beside this script)
from sinktilt.analysis.lean import last_cycle_lean, lean_trend  # noqa: E402

WALLED = Study(os.path.join(HERE, "3d-wide"))
GAMMAS = (0.3, 0.6)
#: the Gamma of the binary test: the walled box's sliding onset, where its No-ring leaned most
CRITERION_GAMMA = 0.6
#: L below this is upright (analysis/regime.py's tilt threshold), deg
UPRIGHT_DEG = 10.0
#: the effects on the seed mean of L (deg) the power is printed for
EFFECTS_DEG = (5.0, 10.0, 15.0)
ALPHA, POWER = 0.05, 0.8
#: the issue's floor for test 3, and what 3D runs cost here (docs/validation.md 7c)
SEEDS = 6
#: the shaking frequency of 3d-wide and of this campaign (Hz)
FREQ = 5.0
#: the window of the late trend of L (s): the last second, after ten cycles at full amplitude
TREND_WINDOW = (2.0, 3.0)


def walled_leans():
    """3d-wide's No-ring per (gamma, seed) run: (L, L_x, L_y, trend of L) (deg, deg/s)."""
    study = xr.open_dataset(WALLED.study_path)
    summary = xr.open_dataset(WALLED.summary_path)
    out = {}
    for g in GAMMAS:
        for s in study["seed"].values:
            if int(summary["included"].sel(intruder="noring", gamma=g, seed=s)) != 1:
                continue
            run = study.sel(intruder="noring", gamma=g, seed=s)
            t, tilt, az = (run[v].values.astype(float) for v in ("time", "tilt", "tilt_azimuth"))
            if np.isfinite(tilt).any():
                out[(g, int(s))] = tuple(last_cycle_lean(t, tilt, az, FREQ)) + (lean_trend(t, tilt, az, FREQ, TREND_WINDOW),)
    return out


def main(argv=None):
    leans = walled_leans()
    for g in GAMMAS:
        seeds = sorted(s for (gg, s) in leans if gg == g)
        print("walled No-ring at Gamma %g, L (L_x, L_y) [deg], trend of L over %g-%g s [deg/s]: %s" % (
            g, TREND_WINDOW[0], TREND_WINDOW[1],
            "; ".join("seed %d %.1f (%+.1f, %+.1f), %+.1f" % ((s,) + leans[(g, s)]) for s in seeds)))
    both = sorted(s for s in {s for (_, s) in leans} if all((g, s) in leans for g in GAMMAS))
    seed_means = np.array([np.mean([leans[(g, s)][0] for g in GAMMAS]) for s in both])
    sd = float(seed_means.std(ddof=1))
    n = seed_means.size
    lo, hi = (sd * math.sqrt((n - 1) / chi2.ppf(q, n - 1)) for q in (0.975, 0.025))
    print("seed means of L over Gamma %s (seeds %s): %s; sd %.1f deg (95 %% interval %.0f-%.0f from %d seeds)"
          % ("/".join("%g" % g for g in GAMMAS), ",".join(str(s) for s in both),
             ", ".join("%.1f" % v for v in seed_means), sd, lo, hi, n))
    for effect in EFFECTS_DEG:
        _, n_rank = seeds_unpaired(effect, sd, ALPHA, POWER)
        print("  a reduction of %g deg (d = %.2f): %.1f seeds per arm for power %g (Mann-Whitney); "
              "power with %d seeds: %.2f" % (effect, effect / sd, n_rank, POWER, SEEDS,
                                              unpaired_power(effect, sd, SEEDS, ALPHA)))
    at = [leans[(CRITERION_GAMMA, s)][0] for s in sorted(s for (g, s) in leans if g == CRITERION_GAMMA)]
    upright = sum(v < UPRIGHT_DEG for v in at)
    print("walled No-ring upright (L < %g deg) at Gamma %g: %d of %d seeds"
          % (UPRIGHT_DEG, CRITERION_GAMMA, upright, len(at)))
    for walled_up in range(upright, upright + 3):
        row = ["%d: %.4f" % (k, fisher_exact([[k, SEEDS - k], [walled_up, SEEDS - walled_up]],
                                             alternative="greater")[1]) for k in range(SEEDS + 1)]
        print("  walled %d of %d upright; periodic upright k of %d, one-sided Fisher p: %s"
              % (walled_up, SEEDS, SEEDS, ", ".join(row)))
    print("Holm over the 2 primary tests: the smaller p must be below %.3f, the larger below %.3f"
          % (ALPHA / 2, ALPHA))
    print("seeds: %d per arm (the issue's floor; 3D costs, docs/validation.md 7c)" % SEEDS)
    print("the smallest one-sided exact Mann-Whitney p with %d against %d seeds: 1/C(%d,%d) = %.5f"
          % (SEEDS, SEEDS, 2 * SEEDS, SEEDS, 1.0 / math.comb(2 * SEEDS, SEEDS)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
