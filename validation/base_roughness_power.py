"""The seeds of the base-roughness campaign, from a power calculation on paper2d (issue 26, test 1).

Prints the numbers ``validation/base-roughness/hypotheses.md`` quotes::

    .venv/bin/python validation/base_roughness_power.py

The unit is the seed: each seed's measure is the mean over the campaign's
four Gamma values of a run's largest rotation since the start of the
shaking (``max_rotation``, raw, the same for both intruders).  The spread of
that seed mean over paper2d's 5 seeds (the rough base, model 3) stands in for
the smooth base's, whose runs do not exist yet; the paired difference of two
surfaces on the same bed has at most sqrt(2) times that spread (no
correlation between them through the bed; a positive one only shrinks it).
The power is a one-sided paired t test's (statsmodels), inflated by the
Wilcoxon signed-rank test's asymptotic relative efficiency 3 / pi, since the
campaign uses the rank test.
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

PAPER2D = Study(os.path.join(HERE, "paper2d")).summary_path
#: the campaign's Gamma values (validation/base-roughness.toml)
GAMMAS = (0.3, 0.5, 0.75, 1.0)
#: the smallest change of the No-ring's seed-mean largest rotation worth finding (degree): about a third
#: of the rough base's 32 degree, well short of the 27 degree down to the experiment's "below 5"
EFFECT_DEG = 10.0
ALPHA, POWER = 0.05, 0.8
#: the issue's floor for test 1
MIN_SEEDS = 8


def seed_means(summary, intruder):
    """Each seed's mean over :data:`GAMMAS` of max_rotation (degree), ndarray over seeds."""
    cell = summary["max_rotation"].sel(intruder=intruder, gamma=list(GAMMAS))
    return cell.mean("gamma").values


def seeds_needed(effect, spread):
    """Seeds for a one-sided one-sample Wilcoxon test to find ``effect`` with spread ``spread`` (t, rank)."""
    return seeds_paired(effect, spread, ALPHA, POWER)


def main(argv=None):
    summary = xr.open_dataset(PAPER2D)
    noring = seed_means(summary, "noring")
    ring = seed_means(summary, "ring")
    print("paper2d (rough base), seed means over Gamma %s of max_rotation [deg]:" % (GAMMAS,))
    print("  No-ring %s: mean %.1f, sd %.1f" % (np.round(noring, 1), noring.mean(), noring.std(ddof=1)))
    print("  Ring    %s: mean %.1f, sd %.1f" % (np.round(ring, 1), ring.mean(), ring.std(ddof=1)))
    paired = math.sqrt(2.0) * noring.std(ddof=1)
    n_t, n_w = seeds_needed(EFFECT_DEG, paired)
    print("H1 (smooth lowers the No-ring's rotation by %g deg; paired sd <= sqrt 2 x %.1f = %.1f deg, "
          "d_z = %.2f):" % (EFFECT_DEG, noring.std(ddof=1), paired, EFFECT_DEG / paired))
    print("  one-sided alpha %g, power %g: paired t %.1f seeds, Wilcoxon %.1f seeds" % (ALPHA, POWER, n_t, n_w))
    diff = ring - noring
    n_t3, n_w3 = seeds_needed(diff.mean(), diff.std(ddof=1))
    print("H3 (Ring above No-ring, as on the rough base: %.1f +- %.1f deg over seeds): paired t %.1f, "
          "Wilcoxon %.1f seeds" % (diff.mean(), diff.std(ddof=1), n_t3, n_w3))
    chosen = max(MIN_SEEDS, int(math.ceil(n_w)), int(math.ceil(n_w3)))
    print("seeds: %d (the larger of the issue's %d and the calculations')" % (chosen, MIN_SEEDS))
    print("the smallest one-sided exact Wilcoxon p with %d seeds: 1/2^%d = %.4f" % (chosen, chosen, 0.5 ** chosen))
    return 0


if __name__ == "__main__":
    sys.exit(main())
