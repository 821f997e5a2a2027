"""The Gamma and seeds of the friction-yield campaign (issue 26, test 5), from base-roughness's smooth runs.

Prints the numbers ``validation/friction-yield/hypotheses.md`` quotes::

    .venv/bin/python validation/friction_yield_power.py
    .venv/bin/python validation/friction_yield_power.py --no-monte-carlo   # all but the check's line

**The unit** is the seed's bed: a seed's value of a measure is its mean
over the campaign's two Gamma (run-length's, read from
``validation/run-length.toml``) of R, the largest rotation since the start
of the shaking (``max_rotation``, raw, the same for both intruders).

**The two primary tests**, a Holm family of two, each powered at Holm's
strictest level alpha / 2, one-sided:

- F1, the intruder's friction 0.5 against 0.1.  ``intruder_friction`` is
  not a bed parameter, so both arms shake the same bed of each seed: a
  paired test over seeds (statsmodels' TTestPower).  The spread of a paired
  difference is taken as sqrt 2 x the arm's: base-roughness changed the
  intruder alone on the same beds (its rough and smooth arms), and the
  seed values of the two arms correlated by -0.50 (No-ring) and +0.45
  (Ring) through the bed, no sign of a correlation either way; the No-ring's
  own measured paired spread is printed as a sensitivity.
- F2, the bed's friction 0.5 against 0.3.  ``friction`` is a bed parameter:
  each arm deposits its own beds, so the arms are independent samples of
  beds and the test is unpaired (TTestIndPower).

Both are inflated by the rank tests' asymptotic relative efficiency 3 / pi
(the campaign uses the exact Wilcoxon signed-rank and Mann-Whitney tests),
and a Monte Carlo of those two scipy tests on normal seed values of the
same spreads checks the chosen number.  The spread is that over
base-roughness's 8 seeds on the smooth base (model 3, 5 s); the campaign's
duration T may spread the values differently (hypotheses.md says so).

**One Gamma or two.**  The issue asks for one Gamma; run-length's
pre-registration committed the later tests to its two.  The script prints
the smooth No-ring's seed-median R at each (the one Gamma the issue's test
would take is the larger: the largest No-ring tilt) and what the same two
tests would need at that Gamma alone.
"""

import argparse
import math
import os
import sys

import numpy as np
import xarray as xr
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

import rank_power  # noqa: E402  (validation/, beside this script)
from size_ratio_power import BASE_ROUGHNESS, SMOOTH, campaign_gammas, seed_values  # noqa: E402  (beside it)

ROUGH = "intruder_surface=rough"
#: the smallest change of the No-ring's seed value worth finding (degree): base-roughness's 10 degree
EFFECT_DEG = 10.0
ALPHA, POWER = 0.05, 0.8
#: the Holm family of the primary tests (F1, F2): each is powered at alpha / FAMILY
FAMILY = 2
#: the issue's floor for tests 2, 4 and 5
MIN_SEEDS = 5
MC_REPS = 4000
MC_SEED = 26


def seeds_paired(effect, spread, alpha):
    """(t, rank) seeds of a one-sided paired test to find ``effect`` with a paired spread ``spread``."""
    return rank_power.seeds_paired(effect, spread, alpha, POWER)


def seeds_unpaired(effect, spread, alpha):
    """(t, rank) seeds per arm of a one-sided two-sample test to find ``effect`` with an arm's spread ``spread``."""
    return rank_power.seeds_unpaired(effect, spread, alpha, POWER)


def power_mc(n, paired_spread, arm_spread, effect, alpha, reps=MC_REPS, seed=MC_SEED):
    """Monte Carlo power of the exact one-sided Wilcoxon (F1) and exact Mann-Whitney (F2) tests with ``n`` seeds."""
    rng = np.random.default_rng(seed)
    hits_w = hits_u = 0
    for _ in range(reps):
        d = rng.normal(effect, paired_spread, n)
        hits_w += stats.wilcoxon(d, alternative="greater", method="exact").pvalue < alpha
        a, b = rng.normal(effect, arm_spread, n), rng.normal(0.0, arm_spread, n)
        hits_u += stats.mannwhitneyu(a, b, alternative="greater", method="exact").pvalue < alpha
    return hits_w / float(reps), hits_u / float(reps)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-monte-carlo", action="store_true",
                        help="leave out the Monte Carlo check (its line only; the seeds do not depend on it)")
    args = parser.parse_args(argv)
    summary = xr.open_dataset(BASE_ROUGHNESS.summary_path)
    gammas = campaign_gammas()
    alpha = ALPHA / FAMILY
    label = "/".join("%g" % g for g in gammas)
    r = summary["max_rotation"].where(summary["included"] == 1)
    medians = [float(r.sel(variant=SMOOTH, intruder="noring", gamma=g).median("seed")) for g in gammas]
    one = gammas[int(np.argmax(medians))]
    print("base-roughness, smooth No-ring, seed-median R [deg]: %s; the largest No-ring tilt at Gamma %g"
          % (", ".join("Gamma %g: %.1f" % (g, m) for g, m in zip(gammas, medians)), one))
    values = {}
    for intruder in ("noring", "ring"):
        smooth = seed_values(summary, intruder, gammas, SMOOTH)
        rough = seed_values(summary, intruder, gammas, ROUGH)
        values[intruder] = (smooth, rough)
        rho = stats.pearsonr(smooth, rough)[0]
        print("%-6s seed values over Gamma %s (%d seeds): smooth sd %.2f, rough sd %.2f; the two surfaces on the "
              "same beds: correlation %+.2f, paired sd %.2f (sqrt 2 x smooth sd %.2f)"
              % (intruder, label, smooth.size, smooth.std(ddof=1), rough.std(ddof=1), rho,
                 (rough - smooth).std(ddof=1), math.sqrt(2.0) * smooth.std(ddof=1)))
    sd = values["noring"][0].std(ddof=1)
    paired_sd = math.sqrt(2.0) * sd
    n_t1, n_w1 = seeds_paired(EFFECT_DEG, paired_sd, alpha)
    n_t2, n_w2 = seeds_unpaired(EFFECT_DEG, sd, alpha)
    print("one-sided alpha %g / %d = %.3g, power %g, a change of %g deg in the No-ring's seed value:"
          % (ALPHA, FAMILY, alpha, POWER, EFFECT_DEG))
    print("  F1 intruder friction 0.5 vs 0.1 (paired, sd %.2f, d_z = %.2f): paired t %.1f, Wilcoxon %.1f seeds"
          % (paired_sd, EFFECT_DEG / paired_sd, n_t1, n_w1))
    print("  F2 bed friction 0.5 vs 0.3 (unpaired, arm sd %.2f, d = %.2f): two-sample t %.1f, Mann-Whitney %.1f "
          "seeds per arm" % (sd, EFFECT_DEG / sd, n_t2, n_w2))
    measured = (values["noring"][1] - values["noring"][0]).std(ddof=1)
    print("  sensitivity: F1 with the No-ring's measured paired sd %.2f: Wilcoxon %.1f seeds (not used: the Ring's "
          "pairs correlate the other way)" % (measured, seeds_paired(EFFECT_DEG, measured, alpha)[1]))
    smooth_one = r.sel(variant=SMOOTH, intruder="noring", gamma=one).values
    sd_one = np.nanstd(smooth_one, ddof=1)
    w_one = seeds_paired(EFFECT_DEG, math.sqrt(2.0) * sd_one, alpha)[1]
    u_one = seeds_unpaired(EFFECT_DEG, sd_one, alpha)[1]
    print("  at Gamma %g alone (arm sd %.2f): F1 %.1f, F2 %.1f seeds" % (one, sd_one, w_one, u_one))
    chosen = max(MIN_SEEDS, int(math.ceil(n_w1)), int(math.ceil(n_w2)))
    print("seeds: %d per arm (the larger of the issue's %d and the calculations')" % (chosen, MIN_SEEDS))
    chosen_one = max(MIN_SEEDS, int(math.ceil(w_one)), int(math.ceil(u_one)))
    print("runs per arm and intruder: %d at both Gamma (%d seeds), against %d at Gamma %g alone (%d seeds)"
          % (chosen * len(gammas), chosen, chosen_one, one, chosen_one))
    if not args.no_monte_carlo:
        mc_w, mc_u = power_mc(chosen, paired_sd, sd, EFFECT_DEG, alpha)
        print("check, Monte Carlo (%d draws, normal seed values) with %d seeds: F1 exact Wilcoxon power %.2f, F2 exact "
              "Mann-Whitney power %.2f" % (MC_REPS, chosen, mc_w, mc_u))
    print("the smallest one-sided exact Wilcoxon p with %d seeds: 1/2^%d = %.5f" % (chosen, chosen, 0.5 ** chosen))
    return 0


if __name__ == "__main__":
    sys.exit(main())
