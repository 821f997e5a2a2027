"""The seeds of the side-walls campaign, from 3d-wide's walled No-ring (issue 26, test 3).

Prints the numbers ``validation/side-walls/hypotheses.md`` quotes::

    .venv/bin/python validation/side_walls_power.py

The campaign compares the rough No-ring of 3d-wide (D/d = 8) in the walled
3D box with the same body in the bed periodic along y, at Gamma 0.3 and 0.6.
Different geometries do not share a bed, so the arms are independent
samples of seeds; a seed's value is its mean over the two Gamma of R (the
largest rotation since the start, raw), and the test is a one-sided
Mann-Whitney U over seeds.  The spread of that seed value in 3d-wide
(seeds 1-3, the ones with both Gamma) stands in for both arms'.  The power is
a one-sided two-sample t test's (statsmodels), inflated by the Mann-Whitney
test's asymptotic relative efficiency 3 / pi, at the effects listed.

The binary criterion (upright, R < 10 deg, at Gamma 0.6, where the walled
No-ring was upright in none of 3d-wide's 4 seeds) is a one-sided Fisher
exact test on seeds (one run per seed at that Gamma): the table gives the
smallest number of upright periodic seeds that is significant.
"""

import math
import os
import sys

import numpy as np
import xarray as xr
from scipy.stats import fisher_exact
from statsmodels.stats.power import TTestIndPower

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from results_schema.study_folder import Study  # noqa: E402

WALLED = Study(os.path.join(HERE, "3d-wide"))
GAMMAS = (0.3, 0.6)
#: the Gamma of the binary criterion: the walled box's sliding onset, where its No-ring tilted in every seed
CRITERION_GAMMA = 0.6
#: R below this is upright (analysis/regime.py's tilt threshold), deg
UPRIGHT_DEG = 10.0
#: the effects on the seed mean of R (deg) the power is printed for
EFFECTS_DEG = (10.0, 15.0, 20.0, 25.0)
ALPHA, POWER = 0.05, 0.8
#: the issue's floor for test 3, and what 3D runs cost here (docs/validation.md 7c)
SEEDS = 6


def walled_rotations():
    """3d-wide's No-ring R per seed and Gamma (deg): an xarray (gamma, seed), NaN where not run."""
    summary = xr.open_dataset(WALLED.summary_path)
    r = summary["max_rotation"].where(summary["included"] == 1).sel(intruder="noring", gamma=list(GAMMAS))
    return r.load()


def mann_whitney_power(effect, spread, n):
    """Power of a one-sided Mann-Whitney U with ``n`` seeds per arm (the t test's at n x 3/pi)."""
    return TTestIndPower().power(effect_size=effect / spread, nobs1=n * 3.0 / math.pi, alpha=ALPHA,
                                 ratio=1.0, alternative="larger")


def main(argv=None):
    r = walled_rotations()
    for g in GAMMAS:
        row = r.sel(gamma=g)
        print("walled No-ring R at Gamma %g [deg]: %s" % (g, ", ".join(
            "seed %d %.1f" % (int(s), v) for s, v in zip(row["seed"].values, row.values) if np.isfinite(v))))
    seed_means = r.mean("gamma", skipna=False).dropna("seed")
    sd = float(seed_means.std(ddof=1))
    print("seed means over Gamma %s (seeds %s): %s; sd %.1f deg"
          % ("/".join("%g" % g for g in GAMMAS), ",".join(str(int(s)) for s in seed_means["seed"].values),
             ", ".join("%.1f" % v for v in seed_means.values), sd))
    for effect in EFFECTS_DEG:
        n_t = TTestIndPower().solve_power(effect_size=effect / sd, alpha=ALPHA, power=POWER, alternative="larger")
        print("  a reduction of %g deg (d = %.2f): %.1f seeds per arm for power %g (Mann-Whitney); "
              "power with %d seeds: %.2f" % (effect, effect / sd, n_t / (3.0 / math.pi), POWER, SEEDS,
                                              mann_whitney_power(effect, sd, SEEDS)))
    at = r.sel(gamma=CRITERION_GAMMA).dropna("seed")
    upright = int((at < UPRIGHT_DEG).sum())
    print("walled No-ring upright (R < %g deg) at Gamma %g: %d of %d seeds"
          % (UPRIGHT_DEG, CRITERION_GAMMA, upright, at.size))
    walled_n = SEEDS  # the walled arm at the campaign's end: 3d-wide's seeds and the new ones
    for k in range(SEEDS + 1):
        # the walled arm's upright fraction as 3d-wide's (0 of 4), carried to its 6 seeds
        w_up = int(round(upright * walled_n / at.size))
        p = fisher_exact([[k, SEEDS - k], [w_up, walled_n - w_up]], alternative="greater")[1]
        print("  periodic upright %d of %d against walled %d of %d: one-sided Fisher p = %.4f"
              % (k, SEEDS, w_up, walled_n, p))
    print("seeds: %d per arm (the issue's floor; 3D costs, docs/validation.md 7c)" % SEEDS)
    print("the smallest one-sided exact Mann-Whitney p with %d against %d seeds: 1/C(%d,%d) = %.5f"
          % (SEEDS, SEEDS, 2 * SEEDS, SEEDS, 1.0 / math.comb(2 * SEEDS, SEEDS)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
