"""The seeds of the size-ratio campaign (issue 26, test 4: D/d = 10, 14, 20), from base-roughness's smooth runs.

Prints the numbers ``validation/size-ratio/hypotheses.md`` quotes::

    .venv/bin/python validation/size_ratio_power.py
    .venv/bin/python validation/size_ratio_power.py --no-monte-carlo   # all but the check's line

**The unit** is the seed's bed: a seed's value of a measure is its mean
over the campaign's two Gamma (run-length's, read from
``validation/run-length.toml``) of R, the largest rotation since the start
of the shaking (``max_rotation``, raw, the same for both intruders).  Runs
of different D/d do not share a bed (other grains, other counts: the seed
index draws another bed), so the D/d arms are independent samples of beds
and the trend test over them is unpaired.  The two intruders of one arm and
seed do share a bed, so the foundation's contrast within an arm is paired.

**The spread** is that of the seed values over base-roughness's 8 seeds on
the smooth base (model 3, 5 s), the design nearest to this one's D/d = 10
arm; the arms of smaller grains and the campaign's duration T may spread
differently (hypotheses.md says so).

**The primary test** (D1) is a one-sided Jonckheere-Terpstra trend of the
No-ring's seed values over the three arms, in a Holm family of two (D1,
D2); its power is computed at Holm's strictest level, alpha / 2.  For a
shift linear in ln(D/d) (the arms are equally spaced in it: 10, 14, 20 =
10 x 1.4^k), the least-squares slope over the three arms has the variance
of the two outer arms' difference alone (the middle arm sits at the mean
of ln D/d), so the trend's power is the two-sample power of the outer arms
(statsmodels' TTestIndPower), inflated by the rank tests' asymptotic
relative efficiency 3 / pi.  A Monte Carlo of the rank trend test itself
(scipy's Kendall tau between D/d and the seed values, the
Jonckheere-Terpstra statistic, on normal seed values of that spread)
checks the chosen number.
"""

import argparse
import math
import os
import sys
import tomllib

import numpy as np
import xarray as xr
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from results_schema.study_folder import Study  # noqa: E402
from rank_power import seeds_paired, seeds_unpaired  # noqa: E402  (validation/, beside this script)

BASE_ROUGHNESS = Study(os.path.join(HERE, "base-roughness"))
RUN_LENGTH_SWEEP = os.path.join(HERE, "run-length.toml")
SMOOTH = "intruder_surface=smooth"
#: the campaign's arms
SIZE_RATIOS = (10, 14, 20)
#: the smallest fall of the No-ring's seed value from D/d = 10 to 20 worth finding (degree): base-roughness's
#: 10 degree, a third of the smooth No-ring's 30 degree at these Gamma
EFFECT_DEG = 10.0
ALPHA, POWER = 0.05, 0.8
#: the Holm family of the primary test (D1, D2): its power is computed at alpha / FAMILY
FAMILY = 2
#: the issue's floor for tests 2, 4 and 5
MIN_SEEDS = 5
#: the Monte Carlo check
MC_REPS = 4000
MC_SEED = 26


def campaign_gammas():
    """The Gamma of run-length's sweep (the later tests run at the same two), sorted."""
    with open(RUN_LENGTH_SWEEP, "rb") as f:
        return sorted(float(g) for g in tomllib.load(f)["product"]["gamma"])


def seed_values(summary, intruder, gammas, variant=SMOOTH):
    """Each seed's mean over ``gammas`` of max_rotation (degree), ndarray over seeds."""
    r = summary["max_rotation"].where(summary["included"] == 1).sel(variant=variant, intruder=intruder)
    return r.sel(gamma=gammas).mean("gamma").values


def trend_power_mc(n, spread, effect, alpha, reps=MC_REPS, seed=MC_SEED):
    """Power of the one-sided rank trend (Kendall tau, D/d against the seed values) by Monte Carlo.

    The arms' means fall linearly in ln(D/d) by ``effect`` from the first
    arm to the last; the seed values are normal with sd ``spread``.
    """
    rng = np.random.default_rng(seed)
    x = np.log(np.array(SIZE_RATIOS, float))
    shift = -effect * (x - x[0]) / (x[-1] - x[0])
    labels = np.repeat(np.arange(len(SIZE_RATIOS)), n)
    hits = 0
    for _ in range(reps):
        values = rng.normal(0.0, spread, (len(SIZE_RATIOS), n)) + shift[:, None]
        hits += stats.kendalltau(labels, values.ravel(), alternative="less").pvalue < alpha
    return hits / float(reps)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-monte-carlo", action="store_true",
                        help="leave out the Monte Carlo check (its line only; the seeds do not depend on it)")
    args = parser.parse_args(argv)
    summary = xr.open_dataset(BASE_ROUGHNESS.summary_path)
    gammas = campaign_gammas()
    alpha = ALPHA / FAMILY
    noring = seed_values(summary, "noring", gammas)
    ring = seed_values(summary, "ring", gammas)
    label = "/".join("%g" % g for g in gammas)
    print("base-roughness, smooth base, seed values = mean over Gamma %s of R [deg], %d seeds:" % (label, noring.size))
    print("  No-ring %s: median %.1f, sd %.2f" % (" ".join("%.1f" % v for v in noring), np.median(noring),
                                                  noring.std(ddof=1)))
    print("  Ring    %s: median %.1f, sd %.2f" % (" ".join("%.1f" % v for v in ring), np.median(ring),
                                                  ring.std(ddof=1)))
    sd = noring.std(ddof=1)
    n_t, n_w = seeds_unpaired(EFFECT_DEG, sd, alpha, POWER)
    print("D1 (the No-ring's R falls with D/d, %g deg from D/d %d to %d, linear in ln D/d; unpaired arms, sd %.2f, "
          "d = %.2f):" % (EFFECT_DEG, SIZE_RATIOS[0], SIZE_RATIOS[-1], sd, EFFECT_DEG / sd))
    print("  one-sided alpha %g / %d = %.3g, power %g: two-sample t %.1f seeds per arm, rank trend (ARE 3/pi) %.1f"
          % (ALPHA, FAMILY, alpha, POWER, n_t, n_w))
    contrast = ring - noring
    n_t2, n_w2 = seeds_paired(contrast.mean(), contrast.std(ddof=1), alpha, POWER)
    print("D2 (Ring above No-ring at D/d %d, paired by seed; as on the smooth base at D/d %d: %.1f +- %.1f deg): "
          "paired t %.1f, Wilcoxon %.1f seeds" % (SIZE_RATIOS[-1], SIZE_RATIOS[0], contrast.mean(),
                                                  contrast.std(ddof=1), n_t2, n_w2))
    chosen = max(MIN_SEEDS, int(math.ceil(n_w)), int(math.ceil(n_w2)))
    print("seeds: %d per arm (the larger of the issue's %d and the calculations')" % (chosen, MIN_SEEDS))
    if not args.no_monte_carlo:
        mc = trend_power_mc(chosen, sd, EFFECT_DEG, alpha)
        print("check: the rank trend's power with %d seeds per arm, Monte Carlo (%d draws, normal seed values): %.2f"
              % (chosen, MC_REPS, mc))
    print("the smallest one-sided exact Wilcoxon p with %d seeds (D2): 1/2^%d = %.5f"
          % (chosen, chosen, 0.5 ** chosen))
    return 0


if __name__ == "__main__":
    sys.exit(main())
