"""Seeds for the campaigns' rank tests, from the t test's power (statsmodels) and the rank test's efficiency.

The pre-registrations size their exact Wilcoxon and Mann-Whitney tests by
the one-sided t test that asks the same question, at the rank test's
asymptotic relative efficiency against it under normal data, 3 / pi: a
rank test needs 1 / (3 / pi) = 1.047 times the t test's seeds.  One owner
for that rule, used by every ``validation/*_power.py``.
"""

import math

from statsmodels.stats.power import TTestIndPower, TTestPower

#: the asymptotic relative efficiency of the Wilcoxon and Mann-Whitney tests against the t tests
ARE = 3.0 / math.pi


def seeds_paired(effect, spread, alpha, power):
    """(t, rank) seeds of a one-sided paired (one-sample) test to find ``effect`` at a paired ``spread``."""
    n_t = TTestPower().solve_power(effect_size=effect / spread, alpha=alpha, power=power, alternative="larger")
    return n_t, n_t / ARE


def seeds_unpaired(effect, spread, alpha, power):
    """(t, rank) seeds per arm of a one-sided two-sample test to find ``effect`` at an arm's ``spread``."""
    n_t = TTestIndPower().solve_power(effect_size=effect / spread, alpha=alpha, power=power, alternative="larger")
    return n_t, n_t / ARE


def unpaired_power(effect, spread, n, alpha):
    """Power of a one-sided Mann-Whitney U with ``n`` seeds per arm (the two-sample t test's at n x ARE)."""
    return TTestIndPower().power(effect_size=effect / spread, nobs1=n * ARE, alpha=alpha, ratio=1.0,
                                 alternative="larger")
