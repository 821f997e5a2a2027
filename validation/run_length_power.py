"""The Gamma values and seeds of the run-length campaign, from base-roughness (issue 26, test 2).

Prints the numbers ``validation/run-length/hypotheses.md`` quotes::

    .venv/bin/python validation/run_length_power.py

**The Gamma values.** base-roughness's pre-registration says the later
tests use the two Gamma where the smooth base's intruders differ most; the
rule here is the two Gamma with the largest median over seeds of
R(Ring) - R(No-ring) on the smooth base (R = max_rotation, the largest
rotation since the start, raw, the same measure for both intruders).

**The seeds.** The campaign asks whether the rotation still grows late in a
10 s run.  Per run, the growth is the Theil-Sen slope (deg/s) of the
rotation's cycle means over the late window; a seed's value is its mean over
the two Gamma (the unit is the seed).  base-roughness's runs last 5 s, so
its only late window is 3-5 s (after the 1 s ramp and the fast sinking):
the spread over its seeds of that seed value, per intruder, stands in for
the campaign's 6-10 s window's.  A slope over a longer window is less noisy,
so the stand-in is conservative; it is used unscaled.  The power is a
one-sided one-sample t test's (statsmodels) at the smallest growth worth
finding, inflated by the Wilcoxon signed-rank test's asymptotic relative
efficiency 3 / pi.
"""

import math
import os
import sys

import numpy as np
import xarray as xr

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from results_schema.study_folder import Study  # noqa: E402
from rank_power import seeds_paired  # noqa: E402  (validation/, beside this script)
from run_length_claims import INTRUDERS, Runs  # noqa: E402  (validation/, beside this script)

BASE_ROUGHNESS = Study(os.path.join(HERE, "base-roughness"))
SMOOTH = "intruder_surface=smooth"
#: the late window of base-roughness's 5 s runs (s)
WINDOW = (3.0, 5.0)
#: the smallest late growth worth finding (deg/s): 8 degree over the campaign's 4 s late window, most
#: of the 10 degree tilt threshold; a body turning that fast at the end of a run has not settled
EFFECT_DEG_PER_S = 2.0
ALPHA, POWER = 0.05, 0.8
#: the issue's floor for test 2
MIN_SEEDS = 5
#: how many Gamma the campaign runs
N_GAMMAS = 2


def chosen_gammas(summary):
    """The :data:`N_GAMMAS` Gamma with the largest seed-median R(Ring) - R(No-ring) on the smooth base, sorted."""
    r = summary["max_rotation"].where(summary["included"] == 1).sel(variant=SMOOTH)
    contrast = (r.sel(intruder="ring") - r.sel(intruder="noring")).median("seed")
    order = np.argsort(-contrast.values)
    gammas = sorted(float(g) for g in contrast["gamma"].values[order[:N_GAMMAS]])
    return gammas, contrast


def seeds_needed(effect, spread):
    """Seeds for a one-sided one-sample Wilcoxon test to find ``effect`` with spread ``spread`` (t, rank)."""
    return seeds_paired(effect, spread, ALPHA, POWER)


#: draws of the simulated power (the exact Wilcoxon at alpha and at Holm's first step alpha / FAMILY)
DRAWS = 2000
#: the tests of the Holm family (hypotheses.md: L1n, L1r, L2n, L2r, L3, L4)
FAMILY = 6


def simulated_power(effect, spread, n, alpha, draws=DRAWS, seed=0):
    """The share of ``draws`` normal samples (mean ``effect``, sd ``spread``, ``n`` seeds) that a one-sided exact
    Wilcoxon signed-rank test (scipy) rejects at ``alpha``: the power where the asymptotic formula is rough."""
    from scipy.stats import wilcoxon
    rng = np.random.default_rng(seed)
    p = [wilcoxon(rng.normal(effect, spread, n), alternative="greater", method="exact").pvalue for _ in range(draws)]
    return float(np.mean(np.array(p) < alpha))


def main(argv=None):
    summary = xr.open_dataset(BASE_ROUGHNESS.summary_path)
    study = xr.open_dataset(BASE_ROUGHNESS.study_path)
    gammas, contrast = chosen_gammas(summary)
    print("base-roughness, smooth base, seed-median R(Ring) - R(No-ring) [deg]: %s"
          % ", ".join("Gamma %g: %+.1f" % (g, c) for g, c in zip(contrast["gamma"].values, contrast.values)))
    print("chosen Gamma (the %d largest): %s" % (N_GAMMAS, ", ".join("%g" % g for g in gammas)))
    # the campaign's own measure (run_length_claims.Runs: the Theil-Sen slope of the rotation's cycle
    # means), on base-roughness's smooth runs at the chosen Gamma
    cells = dict(variant=SMOOTH, gamma=gammas)
    runs = Runs(study.sel(**cells), summary.sel(**cells))
    slopes = np.nanmean(runs.slopes(runs.rotation, WINDOW)[..., runs.complete], axis=1)
    needed = [MIN_SEEDS]
    powers = []
    for i, intruder in enumerate(INTRUDERS):
        per_seed = slopes[i]
        sd = per_seed.std(ddof=1)
        n_t, n_w = seeds_needed(EFFECT_DEG_PER_S, sd)
        needed.append(int(math.ceil(n_w)))
        print("%-6s late slope %g-%g s, seed means over Gamma %s (%d seeds): %s; median %+.2f, sd %.2f deg/s"
              % (intruder, WINDOW[0], WINDOW[1], "/".join("%g" % g for g in gammas), per_seed.size,
                 " ".join("%+.2f" % v for v in per_seed), np.median(per_seed), sd))
        print("       a growth of %g deg/s (d = %.2f), one-sided alpha %g, power %g: paired t %.1f seeds, "
              "Wilcoxon %.1f seeds" % (EFFECT_DEG_PER_S, EFFECT_DEG_PER_S / sd, ALPHA, POWER, n_t, n_w))
        powers.append((intruder, EFFECT_DEG_PER_S / sd, sd))
    chosen = max(needed)
    print("seeds: %d (the larger of the issue's %d and the calculations')" % (chosen, MIN_SEEDS))
    print("the smallest one-sided exact Wilcoxon p with %d seeds: 1/2^%d = %.4f" % (chosen, chosen, 0.5 ** chosen))
    for intruder, d, sd in powers:
        print("%-6s simulated power of the exact Wilcoxon with %d seeds at d = %.2f (%d draws): %.2f at alpha %g, "
              "%.2f at Holm's first step alpha/%d"
              % (intruder, chosen, d, DRAWS, simulated_power(EFFECT_DEG_PER_S, sd, chosen, ALPHA), ALPHA,
                 simulated_power(EFFECT_DEG_PER_S, sd, chosen, ALPHA / FAMILY), FAMILY))
    return 0


if __name__ == "__main__":
    sys.exit(main())
