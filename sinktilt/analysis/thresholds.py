"""Thresholds across Gamma: sinking onset, Eq. 1 fit, plateau, tilt onset and saturation; seed statistics.

Plain functions on 1-D arrays over Gamma (one intruder; seed means or one
seed).  Each returns its value and a reason, which is "" when a value was
found and says why otherwise (the value is then NaN).

Rules (defaults below):

onset (``gamma_onset``, ``gamma_tilt_onset``)
    The lowest Gamma at which the final value, and the final value at every
    higher Gamma, stands above the floor ``max(abs_floor, noise_factor *
    noise)``; ``noise`` is the typical (median) spread of a run's final value.
    The depth floor defaults to 10 % of the intruder height (the paper calls 5
    mm of a 44 mm cylinder "no significant penetration"); the tilt floor to
    5 degree (the paper's bound for the No-ring's random tilt).
Eq. 1 fit (``gamma_onset_fit``, ``alpha``)
    Straight line ``dh = alpha (Gamma - Gamma*)`` by least squares over the
    rising points, onset <= Gamma < plateau (all above the onset when no
    plateau); needs at least 2 points, alpha > 0, and Gamma* between one step
    below the last Gamma under the floor and the onset (else NaN: the line
    does not describe where sinking starts).
plateau (``gamma_plateau``, ``gamma_tilt_plateau``)
    Judged by the cumulative change, not step by step (small steps can add
    up to a large rise): the plateau starts at the lowest Gamma, at or above
    the onset, from which the value never changes by more than the
    tolerance ``tol = max(rel_tol |v(Gamma)|, noise_factor * sqrt(2) * noise)``
    relative to its value there, ``|v(Gamma') - v(Gamma)| <= tol`` for every
    higher Gamma'; it must span at least ``min_points`` Gammas (default 3),
    and no lower Gamma above the onset may stand above its level by more
    than ``tol`` (the curve rises into it, it is not a dip after a peak);
    otherwise NaN with the reason.
seed fractions (``fraction_tilted``, ``fraction_toppled``)
    k of n seeds, with the 95 % Wilson score interval (:func:`wilson_interval`),
    which stays inside [0, 1] and is not empty at k = 0 or k = n.
stratified contrasts (``stratified_exact_test``)
    Two groups' event counts compared within strata (Gamma), exactly.
"""

import numpy as np

ONSET_NOISE_FACTOR = 3.0
#: Depth floor as a fraction of the intruder height.
DEPTH_FLOOR_FRACTION = 0.1
#: Tilt floor (degree).
TILT_FLOOR = 5.0
#: Relative tolerance of the plateau: the cumulative change a saturated value may still make.
PLATEAU_REL_TOL = 0.15
PLATEAU_MIN_POINTS = 3
#: Standard normal quantile of a two-sided 95 % interval.
Z95 = 1.959963984540054


def _sorted_finite(gamma, values):
    gamma = np.asarray(gamma, dtype=float)
    values = np.asarray(values, dtype=float)
    if gamma.shape != values.shape or gamma.ndim != 1:
        raise ValueError("gamma and values must be 1-D of the same length")
    ok = np.isfinite(gamma) & np.isfinite(values)
    order = np.argsort(gamma[ok], kind="stable")
    return gamma[ok][order], values[ok][order]


def noise_floor(abs_floor, spreads=None, noise_factor=ONSET_NOISE_FACTOR):
    """The floor a final value must exceed to count as sinking (or tilting).

    Parameters
    ----------
    abs_floor : float
        Smallest floor (m for depth, degree for tilt).
    spreads : array_like, optional
        Per-run spreads of the final value (same units); their median is the
        noise.
    noise_factor : float
        Multiple of the noise.

    Returns
    -------
    float
        ``max(abs_floor, noise_factor * median(spreads))``.
    """
    noise = 0.0
    if spreads is not None:
        s = np.asarray(spreads, dtype=float)
        s = s[np.isfinite(s)]
        if s.size:
            noise = float(np.median(s))
    return float(max(abs_floor, noise_factor * noise))


def gamma_onset(gamma, values, floor):
    """Onset Gamma: the lowest Gamma from which every final value exceeds ``floor``.

    Parameters
    ----------
    gamma : array_like
        Gamma values.
    values : array_like
        Final depth (m) or tilt (degree) at each Gamma; NaN entries are skipped.
    floor : float
        Noise floor (units of values), see :func:`noise_floor`.

    Returns
    -------
    onset : float
        The onset Gamma (a grid value), NaN if none.
    reason : str
        "" if found, else why not.
    """
    g, v = _sorted_finite(gamma, values)
    if g.size == 0:
        return float("nan"), "no finite value at any Gamma"
    above = np.abs(v) > floor
    if not above[-1]:
        return float("nan"), "no Gamma in range stays above the floor (%.4g)" % floor
    below = np.nonzero(~above)[0]
    if below.size == 0:
        return float("nan"), ("above the floor (%.4g) already at the lowest Gamma %.4g: "
                              "the onset lies below the range" % (floor, g[0]))
    return float(g[below[-1] + 1]), ""


def fit_eq1(gamma, values, onset, plateau=float("nan")):
    """Fit Eq. 1, ``h_f = alpha (Gamma - Gamma*)``, to the rising final depths.

    Parameters
    ----------
    gamma : array_like
        Gamma values.
    values : array_like
        Final depth (m).
    onset : float
        Onset Gamma (from :func:`gamma_onset`); points below it are left out.
    plateau : float
        Plateau Gamma; points at and above it are left out (NaN: none).

    Returns
    -------
    dict
        ``alpha`` (m per unit Gamma), ``alpha_err``, ``gamma_star`` (the
        intercept Gamma*), ``gamma_star_err``, ``n_points``, ``reason``
        ("" when fitted; see the module docstring for when it does not
        apply).  Errors are NaN with only 2 points.
    """
    nan = float("nan")
    out = dict(alpha=nan, alpha_err=nan, gamma_star=nan, gamma_star_err=nan, n_points=0, reason="")
    if not np.isfinite(onset):
        out["reason"] = "no onset in range"
        return out
    g, v = _sorted_finite(gamma, values)
    below = g[g < onset - 1e-12]
    sel = g >= onset - 1e-12
    if np.isfinite(plateau):
        sel &= g < plateau - 1e-12
    g, v = g[sel], v[sel]
    out["n_points"] = int(g.size)
    if g.size < 2:
        out["reason"] = "fewer than 2 points between onset and plateau"
        return out
    X = np.column_stack([g, np.ones_like(g)])
    coef, *_ = np.linalg.lstsq(X, v, rcond=None)
    alpha, c = coef
    if not alpha > 0:
        out["reason"] = "final depth does not rise with Gamma above the onset"
        return out
    gamma_star = float(-c / alpha)
    # Eq. 1 applies if its line meets zero where the data left the floor:
    # between one step below the last Gamma under the floor and the onset.
    if below.size:
        lo = below[-1] - (onset - below[-1])
        if not lo - 1e-9 <= gamma_star <= onset + 1e-9:
            out["reason"] = ("Eq. 1 does not describe the points: its line crosses zero at Gamma %.4g, outside "
                             "[%.4g, %.4g] where the final depth leaves the floor" % (gamma_star, lo, onset))
            return out
    out.update(alpha=float(alpha), gamma_star=gamma_star)
    if g.size > 2:
        resid = v - X @ coef
        s2 = float(resid @ resid) / (g.size - 2)
        cov = s2 * np.linalg.inv(X.T @ X)
        # Gamma* = -c / alpha: delta method
        grad = np.array([c / alpha ** 2, -1.0 / alpha])
        out["alpha_err"] = float(np.sqrt(cov[0, 0]))
        out["gamma_star_err"] = float(np.sqrt(max(grad @ cov @ grad, 0.0)))
    return out


def gamma_plateau(gamma, values, noise=0.0, onset=None, rel_tol=PLATEAU_REL_TOL,
                  min_points=PLATEAU_MIN_POINTS, noise_factor=ONSET_NOISE_FACTOR):
    """Gamma from which the final value saturates (the rule in the module docstring).

    Parameters
    ----------
    gamma : array_like
        Gamma values.
    values : array_like
        Final depth (m) or tilt (degree).
    noise : float
        Typical spread of one final value (same units).
    onset : float, optional
        Onset Gamma; the plateau must start at or above it, and without an
        onset (NaN) there is nothing to saturate.  None: not checked.
    rel_tol : float
        Cumulative change allowed beyond the plateau's first Gamma, as a
        fraction of the value there.
    min_points : int
        Gammas the plateau must span.
    noise_factor : float
        Changes within ``noise_factor * sqrt(2) * noise`` are always allowed.

    Returns
    -------
    plateau : float
        First Gamma of the plateau (a grid value), NaN if none.
    level : float
        Mean final value over the plateau (units of values), NaN if none.
    reason : str
        "" if found, else why not.
    """
    nan = float("nan")
    if onset is not None and not np.isfinite(onset):
        return nan, nan, "no onset in range, nothing saturates"
    g, v = _sorted_finite(gamma, values)
    if g.size < min_points:
        return nan, nan, "fewer than %d Gamma values" % min_points
    tol_noise = noise_factor * np.sqrt(2.0) * (noise if np.isfinite(noise) else 0.0)
    lowest = 0 if onset is None else int(np.searchsorted(g, onset - 1e-12))
    for i in range(lowest, g.size - min_points + 1):
        tol = max(rel_tol * abs(v[i]), tol_noise)
        if np.max(np.abs(v[i + 1:] - v[i])) > tol:
            continue
        if i == 0:
            return nan, nan, "flat over the whole range: saturated at or below the lowest Gamma"
        level = float(np.mean(v[i:]))
        # Saturation means rising into the plateau: a lower value standing
        # clearly above it makes the plateau a dip after a peak.
        higher = lowest + np.nonzero(v[lowest:i] > level + tol)[0]
        if higher.size:
            k = higher[np.argmax(v[higher])]
            return nan, nan, ("no saturation: the values from Gamma %.4g (level %.4g) lie below the value at "
                              "Gamma %.4g (%.4g)" % (g[i], level, g[k], v[k]))
        return float(g[i]), level, ""
    return nan, nan, ("range does not reach a plateau: from no Gamma at or above the onset do the last %d or more "
                      "values stay within max(%g of the value there, the noise allowance %.4g)"
                      % (min_points, rel_tol, tol_noise))


def wilson_interval(k, n, z=Z95):
    """Wilson score interval of a binomial fraction k / n.

    Parameters
    ----------
    k, n : int or array_like
        Successes and trials (n = 0 gives NaN).
    z : float
        Standard normal quantile (default: two-sided 95 %).

    Returns
    -------
    fraction, lo, hi : float or numpy.ndarray
        ``k / n`` and the interval ``(p + z^2/2n -/+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)``.
    """
    k = np.asarray(k, dtype=float)
    n = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.where(n > 0, k / n, np.nan)
        z2n = z * z / n
        centre = (p + z2n / 2.0) / (1.0 + z2n)
        half = z * np.sqrt(p * (1.0 - p) / n + z2n / (4.0 * n)) / (1.0 + z2n)
        # exact ends at k = 0 and k = n (the formula gives them up to rounding)
        lo = np.where(n > 0, np.where(k == 0, 0.0, np.clip(centre - half, 0.0, 1.0)), np.nan)
        hi = np.where(n > 0, np.where(k == n, 1.0, np.clip(centre + half, 0.0, 1.0)), np.nan)
    if p.ndim == 0:
        return float(p), float(lo), float(hi)
    return p, lo, hi


def count_table(first, second):
    """The 2 x 2 table ((k1, n1 - k1), (k2, n2 - k2)) of two groups' (events, trials) counts."""
    return ((first[0], first[1] - first[0]), (second[0], second[1] - second[0]))


def stratified_exact_test(tables, alternative="two-sided"):
    """Exact test of no association in 2 x 2 tables, conditional on each stratum's margins.

    The exact form of the Cochran-Mantel-Haenszel test (Mehta, Patel and
    Gray 1985): given every stratum's margins, the count ``a`` of each table
    is hypergeometric, so their total is the convolution of those
    distributions.  With one stratum it is Fisher's exact test.  Stratifying
    (by Gamma, say) compares the groups only within a stratum, so that a
    group tested more often where events are common does not look different
    for that alone.

    Parameters
    ----------
    tables : iterable of ((a, b), (c, d))
        One 2 x 2 table of counts per stratum: rows the two groups, columns
        (event, no event) (:func:`count_table`).  Empty tables are left
        out; with none, p = 1.
    alternative : {"two-sided", "greater", "less"}
        "greater": the first group has more events than the margins predict.
        "two-sided" sums every total no more likely than the observed one,
        as :func:`scipy.stats.fisher_exact` does.

    Returns
    -------
    observed, expected, p : float
        The total of ``a``, its mean under no association, and the p value.
    """
    from scipy.stats import hypergeom

    if alternative not in ("two-sided", "greater", "less"):
        raise ValueError("alternative must be 'two-sided', 'greater' or 'less', not %r" % (alternative,))
    distribution, lowest, observed, expected = np.ones(1), 0, 0, 0.0
    for (a, b), (c, d) in tables:
        if min(a, b, c, d) < 0:
            raise ValueError("a 2 x 2 table has a negative count: %r" % (((a, b), (c, d)),))
        first, events, total = a + b, a + c, a + b + c + d
        if not total:
            continue  # an empty stratum says nothing (and its hypergeometric is undefined)
        lo, hi = max(0, events - (c + d)), min(first, events)
        support = np.arange(lo, hi + 1)
        distribution = np.convolve(distribution, hypergeom.pmf(support, total, events, first))
        lowest, observed = lowest + lo, observed + a
        expected += first * events / total
    at = observed - lowest
    if alternative == "greater":
        p = distribution[at:].sum()
    elif alternative == "less":
        p = distribution[:at + 1].sum()
    else:
        # the relative tolerance scipy's fisher_exact uses for ties in probability
        p = distribution[distribution <= distribution[at] * (1 + 1e-7)].sum()
    return float(observed), float(expected), float(min(1.0, p))


def seed_statistics(values, axis=-1):
    """Mean, spread and 95 % confidence half-width across seeds.

    Parameters
    ----------
    values : array_like
        Values with seeds along ``axis``; NaN entries (excluded runs) are left out.
    axis : int
        The seed axis.

    Returns
    -------
    mean, spread, ci95 : numpy.ndarray
        Mean; sample standard deviation (ddof=1, NaN with fewer than 2
        values); Student-t 95 % half-width ``t(0.975, n-1) spread / sqrt(n)``.
    n : numpy.ndarray of int
        Number of finite values.
    """
    from scipy.stats import t as student_t

    v = np.asarray(values, dtype=float)
    n = np.sum(np.isfinite(v), axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        total = np.nansum(v, axis=axis)
        mean = np.where(n > 0, total / np.maximum(n, 1), np.nan)
        dev = np.where(np.isfinite(v), v - np.expand_dims(mean, axis), 0.0)
        var = np.sum(dev ** 2, axis=axis) / np.maximum(n - 1, 1)
        spread = np.where(n > 1, np.sqrt(var), np.nan)
        tq = student_t.ppf(0.975, np.maximum(n - 1, 1))
        ci = np.where(n > 1, tq * spread / np.sqrt(np.maximum(n, 1)), np.nan)
    return mean, spread, ci, n
