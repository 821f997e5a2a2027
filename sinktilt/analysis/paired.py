"""Tests whose unit is the seed: paired ranks, paired counts, times to an event, and Holm.

Runs that share a seed share its bed (and, per intruder, its settled
intruder), so they are not independent.  A campaign that changes one thing
on the same beds compares the two arms seed by seed:

- :func:`wilcoxon_seeds`: a measure's paired differences over seeds
  (scipy's exact signed-rank test, and the Hodges-Lehmann estimate);
- :func:`mcnemar_pairs`: a yes/no outcome on paired (seed, Gamma) runs
  (statsmodels' exact McNemar test: a binomial test on the discordant pairs);
- :func:`kaplan_meier` and :func:`logrank`: times to tilt or topple,
  censored at the run's end (statsmodels; the log-rank stratified by seed);
- :func:`mann_whitney` and :func:`fisher`: two arms that share no bed
  (another geometry deposits its own), a measure's seed values (scipy's
  exact U, with the Hodges-Lehmann shift and Lehmann's exact interval) and
  a yes/no outcome (Fisher's exact test);
- :func:`ordered_trend`, :func:`theil_sen` and :func:`page_trend`: a measure
  across three or more ordered arms (a D/d, a friction): the
  Jonckheere-Terpstra test as Kendall's tau_b with a permutation p for arms
  that share no bed, the Theil-Sen slope, and Page's test for arms that
  share each seed's bed (the seed a block);
- :func:`holm`: a family of p values adjusted together.

Each is checked against a textbook example in tests/test_paired_statistics.py.
"""

import collections

import numpy as np
from scipy import stats
from statsmodels.duration.survfunc import SurvfuncRight, survdiff
from statsmodels.stats.contingency_tables import mcnemar
from statsmodels.stats.multitest import multipletests


class WilcoxonResult(object):
    """A paired signed-rank test over seeds.

    Attributes
    ----------
    n : int
        Seeds with both values finite.
    nonzero : int
        Of them, those with a nonzero difference: the ones the signed-rank
        test ranks (scipy's ``zero_method="wilcox"`` drops the others).
    median : float
        Median of the paired differences.
    hodges_lehmann : float
        Median of the Walsh averages (d_i + d_j) / 2, i <= j: the estimate
        the signed-rank test goes with.
    statistic, pvalue : float
        scipy's statistic and p value (NaN with fewer than 2 pairs or all
        differences zero).
    """

    def __init__(self, n, median, hodges_lehmann, statistic, pvalue, nonzero=None):
        self.n, self.median, self.hodges_lehmann = n, median, hodges_lehmann
        self.statistic, self.pvalue = statistic, pvalue
        self.nonzero = n if nonzero is None else nonzero


def hodges_lehmann(differences):
    """Median of the Walsh averages of ``differences`` (NaN if empty)."""
    d = np.asarray(differences, float)
    if not d.size:
        return float("nan")
    i, j = np.triu_indices(d.size)
    return float(np.median((d[i] + d[j]) / 2.0))


def wilcoxon_seeds(first, second, alternative="two-sided"):
    """Signed-rank test of ``first - second`` over seeds (pairs with a NaN are left out).

    Parameters
    ----------
    first, second : array_like
        One value per seed, in the same seed order.
    alternative : {'two-sided', 'greater', 'less'}
        'greater': ``first`` tends to exceed ``second``.

    Returns
    -------
    WilcoxonResult
    """
    a, b = np.asarray(first, float), np.asarray(second, float)
    keep = np.isfinite(a) & np.isfinite(b)
    d = a[keep] - b[keep]
    n = int(d.size)
    median = float(np.median(d)) if n else float("nan")
    nonzero = int(np.count_nonzero(d))
    if n < 2 or not nonzero:
        return WilcoxonResult(n, median, hodges_lehmann(d), float("nan"), float("nan"), nonzero)
    # exact over the 2^n sign patterns: the seeds are few.  scipy's "exact" table assumes no zero and no
    # tied |difference|; with either, the permutation method enumerates every sign pattern (2^9 = 512 for
    # 9 seeds, below its default 9999 resamples), where the normal approximation would be anti-conservative
    # (a p below the exact minimum 1/2^n)
    ties_or_zeros = np.any(d == 0) or np.unique(np.abs(d)).size < n
    # (one batch of 2^10 evaluates every pattern of up to 10 seeds at once: the same p, a third of the time)
    method = stats.PermutationMethod(batch=1024) if ties_or_zeros else "exact"
    res = stats.wilcoxon(d, alternative=alternative, method=method)
    return WilcoxonResult(n, median, hodges_lehmann(d), float(res.statistic), float(res.pvalue), nonzero)


class McNemarResult(object):
    """An exact McNemar test on paired yes/no outcomes.

    Attributes
    ----------
    n : int
        Pairs with both outcomes known.
    first_only, second_only : int
        Discordant pairs: yes in the first arm only, in the second only.
    both, neither : int
        Concordant pairs.
    pvalue : float
        Two-sided exact p (NaN with no discordant pair: nothing to test).
    """

    def __init__(self, n, first_only, second_only, both, neither, pvalue):
        self.n, self.first_only, self.second_only = n, first_only, second_only
        self.both, self.neither, self.pvalue = both, neither, pvalue


def mcnemar_pairs(first, second):
    """Exact McNemar test of two paired yes/no outcomes (NaN entries, unknown, are left out).

    Parameters
    ----------
    first, second : array_like of float or bool
        One outcome per pair (1/True yes, 0/False no, NaN unknown).

    Returns
    -------
    McNemarResult
    """
    a, b = np.asarray(first, float).ravel(), np.asarray(second, float).ravel()
    keep = np.isfinite(a) & np.isfinite(b)
    a, b = a[keep] > 0.5, b[keep] > 0.5
    table = np.array([[np.sum(a & b), np.sum(a & ~b)], [np.sum(~a & b), np.sum(~a & ~b)]])
    discordant = table[0, 1] + table[1, 0]
    p = float(mcnemar(table, exact=True).pvalue) if discordant else float("nan")
    return McNemarResult(int(keep.sum()), int(table[0, 1]), int(table[1, 0]), int(table[0, 0]),
                         int(table[1, 1]), p)


# ------------------------------------------------------------------------ two independent arms of seeds
MannWhitney = collections.namedtuple("MannWhitney", "n_first n_second statistic pvalue shift low high confidence")


def u_distribution(m, n):
    """The exact null distribution of the Mann-Whitney U of samples of ``m`` and ``n`` without ties.

    Returns
    -------
    ndarray of int
        The number of the C(m + n, m) orderings giving each U = 0 .. m n
        (by the recursion f(m, n; u) = f(m - 1, n; u - n) + f(m, n - 1; u)).
    """
    table = {}

    def f(a, b):
        if (a, b) not in table:
            if a == 0 or b == 0:
                table[(a, b)] = np.ones(1, dtype=object)
            else:
                out = np.zeros(a * b + 1, dtype=object)
                drop_a, drop_b = f(a - 1, b), f(a, b - 1)
                out[b:b + drop_a.size] += drop_a
                out[:drop_b.size] += drop_b
                table[(a, b)] = out
        return table[(a, b)]
    return np.array(f(m, n), dtype=object)


def mann_whitney(first, second, alternative, level=0.95):
    """The exact Mann-Whitney U test of ``first`` against ``second`` with the Hodges-Lehmann shift.

    Parameters
    ----------
    first, second : array_like
        One value per seed of each arm (NaN left out); independent samples.
    alternative : {'less', 'greater', 'two-sided'}
        'less': ``first`` tends to be smaller (``scipy.stats.mannwhitneyu``, method "exact").
    level : float
        The confidence the Hodges-Lehmann interval aims at (two-sided).

    Returns
    -------
    MannWhitney
        The sample sizes, scipy's U of ``first`` and p (NaN if either arm
        is empty); the Hodges-Lehmann shift, the median of every difference
        first - second; and its two-sided ``level`` interval from the exact U
        distribution (Lehmann's: the k-th smallest and largest differences,
        k the largest with P(U <= k - 1) <= (1 - level) / 2; unbounded when even
        k = 1 is not), with the confidence it attains.
    """
    a, b = (np.asarray(v, float) for v in (first, second))
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if not a.size or not b.size:
        return MannWhitney(a.size, b.size, np.nan, np.nan, np.nan, np.nan, np.nan, np.nan)
    res = stats.mannwhitneyu(a, b, alternative=alternative, method="exact")
    differences = np.sort((a[:, None] - b[None, :]).ravel())
    counts = u_distribution(a.size, b.size)
    cdf = np.cumsum(counts) / float(sum(counts))
    k = int(np.sum(cdf <= (1.0 - level) / 2.0))  # P(U <= k - 1) <= alpha/2 for U = 0 .. k - 1
    if k == 0:
        low, high, confidence = -np.inf, np.inf, 1.0
    else:
        low, high, confidence = differences[k - 1], differences[-k], 1.0 - 2.0 * float(cdf[k - 1])
    return MannWhitney(a.size, b.size, float(res.statistic), float(res.pvalue), float(np.median(differences)),
                       float(low), float(high), confidence)


Fisher = collections.namedtuple("Fisher", "yes_first n_first yes_second n_second pvalue")


def fisher(first, second, alternative):
    """Fisher's exact test of a yes/no outcome in two independent arms (NaN entries, unknown, left out).

    ``alternative`` 'greater': the first arm has the outcome more often
    (``scipy.stats.fisher_exact`` on [[yes, no] first, [yes, no] second]).
    The p is NaN if either arm is empty.
    """
    a, b = (np.asarray(v, float) for v in (first, second))
    a, b = a[np.isfinite(a)] > 0.5, b[np.isfinite(b)] > 0.5
    p = np.nan
    if a.size and b.size:
        p = float(stats.fisher_exact([[a.sum(), a.size - a.sum()], [b.sum(), b.size - b.sum()]],
                                     alternative=alternative)[1])
    return Fisher(int(a.sum()), a.size, int(b.sum()), b.size, p)


def format_p(p):
    """A p value as the claims print it: two significant figures, exponent form below 0.001, 'n/a' for NaN."""
    return "n/a" if not np.isfinite(p) else ("%.2g" % p if p >= 1e-3 else "%.1e" % p)


def holm(pvalues, missing="drop"):
    """Holm-adjusted p values of a family.

    Parameters
    ----------
    pvalues : array_like of float
        The family's p values; NaN where a test gave none.
    missing : {"drop", "one"}
        What a NaN is: ``"drop"`` leaves it NaN and out of the family (it
        does not count in the Holm factors); ``"one"`` counts it as p = 1,
        so the family keeps its pre-registered size: a test without a p (no
        discordant pair, no nonzero difference) is no evidence, and must
        not make the others' correction milder.

    Returns
    -------
    ndarray
        The adjusted p values, the shape of ``pvalues``.
    """
    if missing not in ("drop", "one"):
        raise ValueError("missing must be 'drop' or 'one', not %r" % (missing,))
    p = np.asarray(pvalues, float)
    if missing == "one":
        p = np.where(np.isfinite(p), p, 1.0)
    out = np.full(p.shape, np.nan)
    ok = np.isfinite(p)
    if ok.any():
        out[ok] = multipletests(p[ok], method="holm")[1]
    return out


def event_times(passage_time, end_time):
    """(time, observed) of an event: its passage time, else censored at the run's end.

    Parameters
    ----------
    passage_time : array_like
        When the event happened (s), NaN where it did not.
    end_time : array_like or float
        The runs' last record (s), where those without the event are censored.
    """
    t = np.asarray(passage_time, float).ravel()
    end = np.broadcast_to(np.asarray(end_time, float), np.asarray(passage_time).shape).ravel()
    observed = np.isfinite(t)
    return np.where(observed, t, end), observed.astype(int)


def kaplan_meier(time, observed):
    """Kaplan-Meier estimate: (event times, survival just after each), two ndarrays."""
    fit = SurvfuncRight(np.asarray(time, float), np.asarray(observed, int))
    return np.asarray(fit.surv_times, float), np.asarray(fit.surv_prob, float)


def logrank(time, observed, group, strata=None):
    """Log-rank test of two groups' times to an event, stratified if ``strata`` is given: (chi2, p).

    NaN when no event happened at all, or when the statistic has no
    variance (every stratum's events tied across the two groups at the same
    times: statsmodels then meets a singular matrix).
    """
    time, observed = np.asarray(time, float), np.asarray(observed, int)
    if not observed.any():
        return float("nan"), float("nan")
    kwargs = {} if strata is None else {"strata": np.asarray(strata)}
    try:
        chi2, p = survdiff(time, observed, np.asarray(group), **kwargs)
    except np.linalg.LinAlgError:
        return float("nan"), float("nan")
    return float(chi2), float(p)


# ------------------------------------------------------------------------ a trend across ordered arms
Trend = collections.namedtuple("Trend", "sizes tau jt pvalue")


def _tau_b_batched(scores, values):
    """Kendall's tau_b of fixed ``scores`` (1-D) against each row of ``values`` (..., n), ties in either counted.

    What :func:`ordered_trend` hands to ``scipy.stats.permutation_test`` as a vectorised statistic: a
    permutation moves the values between the arms but keeps the ties of both, so only the numerator
    changes; a test checks it against ``scipy.stats.kendalltau`` on data with ties.
    """
    scores = np.asarray(scores, float)
    i, j = np.triu_indices(scores.size, k=1)
    sx = np.sign(scores[j] - scores[i])
    sy = np.sign(values[..., j] - values[..., i])
    concordant = np.sum(sx * sy, axis=-1)
    untied_x = np.count_nonzero(sx)
    untied_y = np.count_nonzero(sy, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return concordant / np.sqrt(untied_x * untied_y)


def ordered_trend(groups, alternative, n_resamples=100000, rng=26):
    """The Jonckheere-Terpstra trend test of arms in their order, as Kendall's tau_b with a permutation p.

    Parameters
    ----------
    groups : sequence of array_like
        One array of seed values per arm, in the arms' order (e.g. D/d 10,
        14, 20); NaN left out.  The arms share no bed: the p permutes the
        values over the arms (``scipy.stats.permutation_test``,
        ``permutation_type="independent"``).
    alternative : {'less', 'greater', 'two-sided'}
        'less': the values fall along the order (tau_b < 0).
    n_resamples : int
        Random assignments; every one if there are fewer distinct ones.
    rng : int
        The permutations' seed, so that a claims file is reproduced.

    Returns
    -------
    Trend
        ``sizes`` (values per arm), ``tau`` (Kendall's tau_b between the arm's
        index and the value, ``scipy.stats.kendalltau``), ``jt`` (the
        Jonckheere-Terpstra J: the sum over arm pairs a < b of the
        Mann-Whitney U of b over a, a tie counting 1/2) and ``pvalue``; tau,
        J and p NaN with fewer than two arms holding values, and J and p NaN
        when every value is the same.
    """
    samples = [np.asarray(g, float)[np.isfinite(np.asarray(g, float))] for g in groups]
    sizes = tuple(int(s.size) for s in samples)
    filled = [s for s in samples if s.size]
    if len(filled) < 2:
        return Trend(sizes, np.nan, np.nan, np.nan)
    scores = np.concatenate([np.full(s.size, k, float) for k, s in enumerate(samples)])
    tau = float(stats.kendalltau(scores, np.concatenate(samples)).statistic)
    if not np.isfinite(tau):
        # every value alike: no order to test (every permutation would give NaN, which no p counts)
        return Trend(sizes, tau, np.nan, np.nan)
    jt = float(sum(stats.mannwhitneyu(samples[b], samples[a]).statistic
                   for a in range(len(samples)) for b in range(a + 1, len(samples))
                   if samples[a].size and samples[b].size))

    def statistic(*arms, axis=-1):
        return _tau_b_batched(scores, np.concatenate(arms, axis=axis))

    # an arm without values drops out; the others keep their places in the order (``scores``)
    res = stats.permutation_test(filled, statistic,
                                 permutation_type="independent", vectorized=True, n_resamples=n_resamples,
                                 batch=10000, alternative=alternative, rng=rng)
    return Trend(sizes, tau, jt, float(res.pvalue))


TheilSen = collections.namedtuple("TheilSen", "n slope low high")


def theil_sen(x, y, level=0.95):
    """The Theil-Sen slope of ``y`` on ``x`` with its ``level`` interval (``scipy.stats.theilslopes``; NaN pairs out).

    Returns
    -------
    TheilSen
        ``n`` points, the ``slope`` and its interval (NaN with fewer than
        two points or one x).
    """
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size < 2 or np.unique(x).size < 2:
        return TheilSen(int(x.size), np.nan, np.nan, np.nan)
    res = stats.theilslopes(y, x, alpha=level)
    return TheilSen(int(x.size), float(res.slope), float(res.low_slope), float(res.high_slope))


PageTrend = collections.namedtuple("PageTrend", "blocks statistic pvalue")


def page_trend(table):
    """Page's L test of an increasing trend across treatments within blocks (``scipy.stats.page_trend_test``).

    Parameters
    ----------
    table : array_like [block, treatment]
        A seed per row, the arms in their predicted increasing order as
        columns.  A seed missing any arm is left out (its block is
        incomplete).

    Returns
    -------
    PageTrend
        The complete ``blocks``, Page's L and its one-sided p (NaN with
        fewer than two complete blocks or three treatments, which scipy does
        not test).
    """
    t = np.asarray(table, float)
    t = t[np.all(np.isfinite(t), axis=1)]
    if t.shape[0] < 2 or t.shape[1] < 3:
        return PageTrend(int(t.shape[0]), np.nan, np.nan)
    res = stats.page_trend_test(t)
    return PageTrend(int(t.shape[0]), float(res.statistic), float(res.pvalue))
