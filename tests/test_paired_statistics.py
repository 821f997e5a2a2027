"""sinktilt.analysis.paired against textbook examples (issue 26: each test checked against a worked example)."""

import numpy as np
import pytest
from scipy import stats

from sinktilt.analysis import paired

#: Darwin's Zea mays, as Fisher (The Design of Experiments, 1935) gave them: the height differences
#: (eighths of an inch) of 15 pairs of cross- and self-fertilised plants grown in the same pots
DARWIN = [6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75]


def test_wilcoxon_on_darwins_plants():
    # ranked by |d|, -48 is the 10th and -67 the 14th: T- = 10 + 14 = 24; two-sided exact p = 0.0413
    # (scipy's documentation works this example)
    res = paired.wilcoxon_seeds(DARWIN, np.zeros(len(DARWIN)))
    assert res.statistic == 24.0
    assert res.pvalue == pytest.approx(0.041259765625, abs=1e-12)
    greater = paired.wilcoxon_seeds(DARWIN, np.zeros(len(DARWIN)), alternative="greater")
    assert greater.pvalue == pytest.approx(0.041259765625 / 2, abs=1e-12)
    assert res.n == 15 and res.median == 24.0


def test_wilcoxon_with_ties_is_exact_over_every_sign_pattern():
    """Tied |differences| (9 seeds, all alike, all one way): p = 1/2^9 exactly, where the normal approximation
    gives a p below that floor; one of 9 against: 4/512 by counting the sign patterns with T+ >= 43."""
    res = paired.wilcoxon_seeds(np.full(9, -1.0), np.zeros(9), alternative="less")
    assert res.pvalue == pytest.approx(1.0 / 512, abs=1e-15)
    d = np.array([1.0, 1.0, 2.0, 3.0, -1.0, 4.0, 5.0, 6.0, 7.0])
    res = paired.wilcoxon_seeds(d, np.zeros(9), alternative="greater")
    assert res.statistic == 43.0 and res.pvalue == pytest.approx(4.0 / 512, abs=1e-15)


def test_wilcoxon_smallest_p_and_missing_pairs():
    # 8 seeds all one way: p = 1 / 2^8, the floor the pre-registration quotes
    res = paired.wilcoxon_seeds(np.arange(1.0, 9.0) + 10, np.full(8, 10.0) - 0.5, alternative="greater")
    assert res.pvalue == pytest.approx(1.0 / 256)
    # a seed with a missing run drops out of the pairs
    res = paired.wilcoxon_seeds([1.0, np.nan, 3.0, 4.0], [0.0, 0.0, 0.0, 0.0])
    assert res.n == 3


def test_hodges_lehmann_is_the_median_of_walsh_averages():
    # d = (1, 2, 9): Walsh averages 1, 1.5, 5, 2, 5.5, 9 -> median 3.5
    assert paired.hodges_lehmann([1.0, 2.0, 9.0]) == 3.5


def test_mcnemar_on_agrestis_approval_ratings():
    # Agresti, An Introduction to Categorical Data Analysis (2007), table 8.1: approval of the
    # president in two surveys of the same 1600 people; 150 approve then disapprove, 86 the reverse.
    # The exact test is the binomial test of 86 in 236 at 1/2 (z^2 = (86 - 150)^2 / 236 = 17.36)
    first = np.r_[np.ones(794 + 150), np.zeros(86 + 570)]
    second = np.r_[np.ones(794), np.zeros(150), np.ones(86), np.zeros(570)]
    res = paired.mcnemar_pairs(first, second)
    assert (res.both, res.first_only, res.second_only, res.neither) == (794, 150, 86, 570)
    from scipy.stats import binomtest
    assert res.pvalue == pytest.approx(binomtest(86, 236, 0.5).pvalue, rel=1e-9)
    assert res.pvalue < 1e-4
    # a small one by hand: 6 discordant pairs all one way, p = 2 / 2^6
    res = paired.mcnemar_pairs([1, 1, 1, 1, 1, 1, 0, 1], [0, 0, 0, 0, 0, 0, 0, 1])
    assert res.pvalue == pytest.approx(2.0 / 64)
    assert np.isnan(paired.mcnemar_pairs([1, 0], [1, 0]).pvalue)


def test_holm_by_hand():
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1: 0.02, 0.03, 0.06, 0.04 -> monotone 0.02, 0.03, 0.06, 0.06
    adjusted = paired.holm([0.01, 0.04, 0.03, 0.005, np.nan])
    assert adjusted[:4] == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert np.isnan(adjusted[4])


def test_holm_counts_a_missing_p_as_one_when_asked():
    # with NaN as p = 1 the family is five: 0.005, 0.01, 0.03, 0.04, 1 times 5, 4, 3, 2, 1
    adjusted = paired.holm([0.01, 0.04, 0.03, 0.005, np.nan], missing="one")
    assert adjusted == pytest.approx([0.04, 0.09, 0.09, 0.025, 1.0])
    assert paired.holm([0.01, np.nan], missing="one")[0] > paired.holm([0.01, np.nan])[0]
    with pytest.raises(ValueError, match="missing"):
        paired.holm([0.01], missing="zero")


def test_mann_whitney_interval_is_the_exact_one():
    """The U distribution is scipy's exact one (every U of 6 against 6 seeds); the Hodges-Lehmann interval of
    6 against 6 is the 6th smallest to the 6th largest difference (the textbook's two-sided 0.05 critical U of
    n1 = n2 = 6 is 5), at confidence 1 - 2 * 19/924; with 2 against 3 seeds it is unbounded."""
    counts = paired.u_distribution(6, 6)
    assert sum(counts) == 924 and list(counts[:6]) == [1, 1, 2, 3, 5, 7]
    cdf = np.cumsum(counts) / 924.0
    y = np.arange(6.0)
    for u in range(0, 37, 5):
        # x placed so that exactly u of the 36 pairs have x > y
        x = np.array([min(6, max(0, u - 6 * i)) - 0.5 for i in range(6)])
        assert stats.mannwhitneyu(x, y, alternative="less", method="exact").pvalue == pytest.approx(cdf[u])
    first, second = np.arange(6.0) * 1.1, np.arange(6.0) + 10.0
    res = paired.mann_whitney(first, second, "less")
    differences = np.sort((first[:, None] - second[None, :]).ravel())
    assert res.low == differences[5] and res.high == differences[-6]
    assert res.confidence == pytest.approx(1.0 - 2.0 * 19.0 / 924.0)
    assert res.shift == pytest.approx(np.median(differences))
    assert np.isinf(paired.mann_whitney([1.0, 2.0], [3.0, 4.0, 5.0], "less").low)


def test_fisher_leaves_unknown_outcomes_out():
    # 3 of 4 known against 0 of 3 (one NaN left out): the one-sided exact p is C(4,3) C(3,0) / C(7,3) = 4/35
    res = paired.fisher([1, 1, 1, 0, np.nan], [0, 0, 0], "greater")
    assert (res.yes_first, res.n_first, res.yes_second, res.n_second) == (3, 4, 0, 3)
    assert res.pvalue == pytest.approx(4.0 / 35.0)
    assert np.isnan(paired.fisher([np.nan], [1, 0], "greater").pvalue)


#: Freireich et al. (1963), the remission times (weeks) of leukaemia patients on 6-MP and on placebo,
#: as in Kleinbaum & Klein, Survival Analysis (2012), ch. 2: a time with "+" is censored
SIX_MP = [(6, 1), (6, 1), (6, 1), (7, 1), (10, 1), (13, 1), (16, 1), (22, 1), (23, 1), (6, 0), (9, 0), (10, 0),
          (11, 0), (17, 0), (19, 0), (20, 0), (25, 0), (32, 0), (32, 0), (34, 0), (35, 0)]
PLACEBO = [(t, 1) for t in (1, 1, 2, 2, 3, 4, 4, 5, 5, 8, 8, 8, 8, 11, 11, 12, 12, 15, 17, 22, 23)]


def test_kaplan_meier_of_the_6mp_group():
    t, s = paired.kaplan_meier([x[0] for x in SIX_MP], [x[1] for x in SIX_MP])
    # Kleinbaum & Klein, table 2.2: S = 0.857, 0.807, 0.753, 0.690, 0.627, 0.538, 0.448
    assert t.tolist() == [6, 7, 10, 13, 16, 22, 23]
    assert s == pytest.approx([0.857, 0.807, 0.753, 0.690, 0.627, 0.538, 0.448], abs=1e-3)


def test_logrank_of_6mp_against_placebo():
    both = SIX_MP + PLACEBO
    group = [0] * len(SIX_MP) + [1] * len(PLACEBO)
    chi2, p = paired.logrank([x[0] for x in both], [x[1] for x in both], group)
    # Kleinbaum & Klein, ch. 2: log-rank chi-square 16.79 (1 df), p = 0.0000
    assert chi2 == pytest.approx(16.79, abs=0.01)
    assert p == pytest.approx(4.17e-5, rel=0.01)
    # one stratum holding everything is the unstratified test
    assert paired.logrank([x[0] for x in both], [x[1] for x in both], group, strata=[0] * len(both))[0] \
        == pytest.approx(chi2)


def test_event_times_censor_at_the_end():
    t, seen = paired.event_times([1.5, np.nan, 0.2], 5.0)
    assert t.tolist() == [1.5, 5.0, 0.2] and seen.tolist() == [1, 0, 1]


def test_logrank_without_variance_is_nan():
    """Two groups with the same event times in every stratum: no variance, so NaN, not statsmodels' LinAlgError."""
    from sinktilt.analysis import paired
    time = np.array([1.0, 2.0, 1.0, 2.0])
    chi2, p = paired.logrank(time, np.ones(4), np.array([0, 0, 1, 1]), strata=np.array([0, 1, 0, 1]))
    assert np.isnan(chi2) and np.isnan(p)


#: Hollander and Wolfe, Nonparametric Statistical Methods, example 6.2 (the motivational effect of
#: knowledge of performance): three ordered groups of 6, no information < rough < accurate information
MOTIVATION = ([40, 35, 38, 43, 44, 41], [38, 40, 47, 44, 40, 42], [48, 40, 45, 43, 46, 44])


def test_ordered_trend_on_hollander_and_wolfes_motivation_example():
    res = paired.ordered_trend(MOTIVATION, "greater")
    # the book's J = 79; its normal approximation (mean 54, variance 153 without the tie correction)
    # gives z = 2.02, p = 0.022; the permutation p of 100 000 assignments lies within its Monte Carlo error
    assert res.jt == 79.0 and res.sizes == (6, 6, 6)
    z = (79.0 - 54.0) / np.sqrt(153.0)
    assert res.pvalue == pytest.approx(stats.norm.sf(z), abs=0.004)
    scores = np.repeat([0.0, 1.0, 2.0], 6)
    assert res.tau == pytest.approx(stats.kendalltau(scores, np.concatenate(MOTIVATION)).statistic, rel=1e-12)
    # the same data read the other way: the falling trend is not there
    assert paired.ordered_trend(MOTIVATION, "less").pvalue > 0.95
    # reproducible: the permutations are seeded
    assert paired.ordered_trend(MOTIVATION, "greater").pvalue == res.pvalue


def test_the_batched_tau_b_is_scipys_with_ties():
    rng = np.random.default_rng(3)
    scores = np.repeat([0.0, 1.0, 2.0], [4, 5, 3])
    values = rng.integers(0, 5, size=(20, scores.size)).astype(float)  # many ties
    batched = paired._tau_b_batched(scores, values)
    for row, tau in zip(values, batched):
        assert tau == pytest.approx(stats.kendalltau(scores, row).statistic, rel=1e-12)


def test_ordered_trend_leaves_missing_values_and_arms_out():
    res = paired.ordered_trend([[1.0, np.nan, 2.0], [], [5.0, 6.0, 7.0]], "greater", n_resamples=999)
    assert res.sizes == (2, 0, 3)
    # the two arms left are wholly separated: of the C(5, 2) = 10 assignments one is as extreme, p = 1/10
    assert res.pvalue == pytest.approx(0.1)
    assert np.isnan(paired.ordered_trend([[1.0], [np.nan]], "less").pvalue)
    # every value alike: nothing to order, no p (not a p of 0 from comparisons with NaN)
    assert np.isnan(paired.ordered_trend([[2.0, 2.0], [2.0, 2.0], [2.0]], "two-sided").pvalue)


def test_page_trend_on_hollander_and_wolfes_cotton_fibres():
    # Hollander and Wolfe example 7.2 (breaking strength of cotton fibres): 3 blocks, 5 potash levels in the
    # predicted order; within-block ranks (2 1 4 5 3), (2 1 3 5 4), (1 3 2 4 5) give rank sums
    # (5 5 9 14 12) and L = 1*5 + 2*5 + 3*9 + 4*14 + 5*12 = 158, of a possible 165
    cotton = [[7.46, 7.17, 7.76, 8.14, 7.63], [7.68, 7.57, 7.73, 8.15, 8.00], [7.21, 7.80, 7.74, 7.87, 7.93]]
    res = paired.page_trend(cotton)
    assert res.blocks == 3 and res.statistic == 158.0
    assert res.pvalue < 0.01
    # a block with a missing treatment is left out: the three complete ones remain
    assert paired.page_trend(cotton + [[1.0, np.nan, 2.0, 3.0, 4.0]]).blocks == 3


def test_theil_sen_is_the_median_pairwise_slope():
    # pairwise slopes of (1,1) (2,2) (3,2) (4,5): 1, 0.5, 1.333, 0, 1.5, 3 -> median (1 + 1.333) / 2
    res = paired.theil_sen([1.0, 2.0, 3.0, 4.0, np.nan], [1.0, 2.0, 2.0, 5.0, 9.0])
    assert res.n == 4 and res.slope == pytest.approx((1.0 + 4.0 / 3.0) / 2.0)
    assert res.low <= res.slope <= res.high
    assert np.isnan(paired.theil_sen([1.0, 1.0], [2.0, 3.0]).slope)


def test_wilcoxon_counts_the_nonzero_differences_it_ranks():
    # 5 pairs, one difference zero: scipy's signed-rank test ranks the other 4
    res = paired.wilcoxon_seeds([1.0, 2.0, 3.0, 4.0, 5.0], [1.0, 1.0, 1.0, 1.0, 1.0], alternative="greater")
    assert res.n == 5 and res.nonzero == 4
    assert res.pvalue == pytest.approx(1.0 / 16)  # all 4 one way: 1 / 2^4
