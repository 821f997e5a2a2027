"""Thresholds across Gamma: sinking onset, Eq. 1 fit, plateau, tilt onset and saturation.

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
    A step between neighbouring Gammas is flat when its change is at most
    ``max(slope_fraction * s_max * dGamma, noise_factor * sqrt(2) * noise)``,
    s_max being the steepest rise over the range.  The plateau starts at the
    first Gamma of the trailing run of flat steps, if that run spans at least
    ``min_points`` Gammas (default 3), lies above the onset, and no earlier
    value stands above its mean level by more than one flat step (the curve
    rises into it); otherwise NaN with the reason.
"""

import numpy as np

ONSET_NOISE_FACTOR = 3.0
#: Depth floor as a fraction of the intruder height.
DEPTH_FLOOR_FRACTION = 0.1
#: Tilt floor (degree).
TILT_FLOOR = 5.0
SLOPE_FRACTION = 0.2
PLATEAU_MIN_POINTS = 3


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


def gamma_plateau(gamma, values, noise=0.0, onset=None, slope_fraction=SLOPE_FRACTION,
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
        Onset Gamma; the plateau must start above it, and without an onset
        (NaN) there is nothing to saturate.  None: not checked.
    slope_fraction : float
        A step is flat when its slope is at most this fraction of the steepest.
    min_points : int
        Gammas the trailing flat run must span.
    noise_factor : float
        Changes within ``noise_factor * sqrt(2) * noise`` count as flat.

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
    dv = np.diff(v)
    dg = np.diff(g)
    s_max = float(np.max(dv / dg))
    if not s_max > 0:
        return nan, nan, "the final value does not rise with Gamma"
    tol_noise = noise_factor * np.sqrt(2.0) * (noise if np.isfinite(noise) else 0.0)
    flat = np.abs(dv) <= np.maximum(slope_fraction * s_max * dg, tol_noise)
    start = g.size - 1
    while start > 0 and flat[start - 1]:
        start -= 1
    n_flat = g.size - start
    if start == 0:
        return nan, nan, "flat over the whole range: saturated at or below the lowest Gamma"
    if n_flat < min_points:
        return nan, nan, ("range does not reach a plateau: flat over only %d Gamma value%s at the top "
                          "(need %d)" % (n_flat, "" if n_flat == 1 else "s", min_points))
    if onset is not None and g[start] < onset - 1e-12:
        return nan, nan, "flat stretch starts below the onset"
    level = float(np.mean(v[start:]))
    # Saturation means rising into the flat top: an earlier value standing
    # clearly above it makes the flat stretch a dip, not a plateau.
    tol_step = max(slope_fraction * s_max * (g[start] - g[start - 1]), tol_noise)
    higher = np.nonzero(v[:start] > level + tol_step)[0]
    if higher.size:
        k = higher[np.argmax(v[higher])]
        return nan, nan, ("no saturation: the flat stretch from Gamma %.4g (level %.4g) lies below the value "
                          "at Gamma %.4g (%.4g)" % (g[start], level, g[k], v[k]))
    return float(g[start]), level, ""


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
