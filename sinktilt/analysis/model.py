"""The paper's phenomenological Newtonian model of the sinking intruder.

Eq. 7 divided by D*gamma reads, with ``b = m g / (D gamma)`` and
``a = rho_sl S g / ((p + 1) h_f**p D gamma)``::

    (b / g) h'' + h' + a h**(p+1) = b                       (Eq. 7)

Without inertia (Eq. 9, ``h' + a h**(p+1) = b``) it has closed forms for
p = 0 (Eq. 10) and p = 1 (Eq. 11).  Units: t in s, h in m, b in m/s; a in
1/s for p = 0 and in 1/(m s) for p = 1 (in general m**-p s**-1).

The tilting intruder (Eq. 13 with D and S replaced by D/cos(theta(t)) and
S/cos(theta(t)))::

    (b / g) h'' + h' / cos(theta) + a h / cos(theta) = b

All functions take and return plain numpy arrays.
"""

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import curve_fit

from .cycles import initial_slope

#: Standard gravity (m/s^2), the paper's g.
G = 9.81

#: The paper's p grid: 0, 0.1, ..., 1.
P_VALUES = np.round(np.arange(0, 1.01, 0.1), 1)


# ------------------------------------------------------------- closed forms
def h_p0(t, a, b):
    """Eq. 10, p = 0: ``h(t) = (b/a) (1 - exp(-a t))``.

    Parameters
    ----------
    t : array_like
        Time since shaking started (s).
    a : float
        Rate (1/s).
    b : float
        Initial sink velocity (m/s).

    Returns
    -------
    numpy.ndarray
        Depth h (m, positive down).
    """
    t = np.asarray(t, dtype=float)
    return (b / a) * -np.expm1(-a * t)


def h_p1(t, a, b):
    """Eq. 11, p = 1: ``h(t) = sqrt(b/a) tanh(sqrt(a b) t)``.

    Parameters
    ----------
    t : array_like
        Time since shaking started (s).
    a : float
        Coefficient of h**2 (1/(m s)).
    b : float
        Initial sink velocity (m/s).

    Returns
    -------
    numpy.ndarray
        Depth h (m, positive down).
    """
    t = np.asarray(t, dtype=float)
    return np.sqrt(b / a) * np.tanh(np.sqrt(a * b) * t)


# --------------------------------------------------------------------- fits
def _nan_fit(message):
    nan = float("nan")
    return dict(a=nan, b=nan, a_err=nan, b_err=nan, rms=nan, h_eq=nan, h0=nan,
                success=False, message=message)


def _fit_saturating(t, h, shape, k_scale, to_ab, freq, t_start):
    """Least-squares fit of ``h = h0 + H * shape(k (t - t_start))`` for t >= t_start (+ a sinusoid at ``freq``).

    Fitting in (H, k) -- sinking and rate -- rather than (a, b) keeps the
    problem well conditioned; a, b and their errors follow by the delta method.
    The offset h0 is free: the start-up (the settling, the walls' first
    stroke or their ramp) leaves the intruder at a depth the model does not
    describe, and the model describes the sinking from there.
    """
    t = np.asarray(t, dtype=float)
    h = np.asarray(h, dtype=float)
    ok = np.isfinite(t) & np.isfinite(h) & (t >= t_start)
    t, h = t[ok], h[ok]
    if t.size < 8:
        return _nan_fit("fewer than 8 finite samples after t = %g s" % t_start)
    span = t[-1] - t[0]
    h_first = float(np.mean(h[t <= t[0] + 0.1 * span]))
    tail = h[t >= t[0] + 0.9 * span]
    H0 = float(np.mean(tail)) - h_first
    # with a free offset, sinking must stand out of the scatter of the record's end
    if not H0 > np.std(tail):
        return _nan_fit("no net sinking after t = %g s (beyond the scatter at the end)" % t_start)
    reached = np.nonzero(h - h_first >= 0.632 * H0)[0]
    t63 = t[reached[0]] - t[0] if reached.size else (t[-1] - t[0])
    k0 = k_scale / max(t63, np.median(np.diff(t)))

    if freq:
        w = 2 * np.pi * freq

        def model(tt, H, k, h0, cs, cc):
            return h0 + H * shape(k * (tt - t_start)) + cs * np.sin(w * tt) + cc * np.cos(w * tt)

        p0 = [H0, k0, h_first, 0.0, 0.0]
        lower = [0.0, 0.0, -np.inf, -np.inf, -np.inf]
    else:
        def model(tt, H, k, h0):
            return h0 + H * shape(k * (tt - t_start))

        p0 = [H0, k0, h_first]
        lower = [0.0, 0.0, -np.inf]
    try:
        popt, pcov = curve_fit(model, t, h, p0=p0, bounds=(lower, np.inf), maxfev=20000)
    except (RuntimeError, ValueError) as exc:
        return _nan_fit("fit did not converge: %s" % exc)
    H, k = popt[0], popt[1]
    resid = h - model(t, *popt)
    a, b, ga, gb = to_ab(H, k)
    cov = pcov[:2, :2]
    a_err = float(np.sqrt(max(ga @ cov @ ga, 0.0)))
    b_err = float(np.sqrt(max(gb @ cov @ gb, 0.0)))
    return dict(a=float(a), b=float(b), a_err=a_err, b_err=b_err,
                rms=float(np.sqrt(np.mean(resid ** 2))), h_eq=float(H), h0=float(popt[2]),
                success=bool(np.all(np.isfinite(popt))), message="")


def _ab_p0(H, k):
    # a = k, b = k H
    return k, k * H, np.array([0.0, 1.0]), np.array([k, H])


def _ab_p1(H, k):
    # a = k / H, b = k H
    return k / H, k * H, np.array([-k / H ** 2, 1.0 / H]), np.array([k, H])


def fit_p0(t, h, freq=None, t_start=0.0):
    """Least-squares fit of Eq. 10 (p = 0) with a free offset to a depth series.

    The model is ``h = h0 + h_p0(t - t_start, a, b)`` on ``t >= t_start``:
    Eq. 10 from the end of the start-up, starting at the depth h0.

    Parameters
    ----------
    t : array_like
        Time since shaking started (s).
    h : array_like
        Depth (m, positive down); NaN samples are ignored.
    freq : float, optional
        Shaking frequency (Hz).  When given, a sinusoid at ``freq`` is fitted
        alongside as a nuisance term.  Without it the fit is still nearly
        unbiased over many cycles, since a zero-mean oscillation is almost
        orthogonal to the smooth model.
    t_start : float
        Start of the fitted window (s): the end of the start-up; samples
        before it are left out.

    Returns
    -------
    dict
        ``a`` (1/s), ``b`` (m/s, the sink velocity at ``t_start``), their
        1-sigma errors ``a_err``, ``b_err`` (from the fit covariance scaled by
        the residual variance; residuals correlated by an unmodelled
        oscillation make them optimistic), ``rms`` (m, root mean square
        residual), ``h_eq`` = b/a (m, the sinking after ``t_start``), ``h0``
        (m, the offset), ``success`` and ``message``.  All NaN when the series
        does not sink after ``t_start``.
    """
    return _fit_saturating(t, h, lambda x: -np.expm1(-x), 1.0, _ab_p0, freq, t_start)


def fit_p1(t, h, freq=None, t_start=0.0):
    """Least-squares fit of Eq. 11 (p = 1) with a free offset to a depth series.

    The model is ``h = h0 + h_p1(t - t_start, a, b)`` on ``t >= t_start``.

    Parameters
    ----------
    t : array_like
        Time since shaking started (s).
    h : array_like
        Depth (m, positive down); NaN samples are ignored.
    freq : float, optional
        Shaking frequency (Hz); see :func:`fit_p0`.
    t_start : float
        Start of the fitted window (s); see :func:`fit_p0`.

    Returns
    -------
    dict
        ``a`` (1/(m s)), ``b`` (m/s), ``a_err``, ``b_err``, ``rms`` (m),
        ``h_eq`` = sqrt(b/a) (m), ``h0`` (m), ``success``, ``message``; see
        :func:`fit_p0`.
    """
    # tanh(x) = 0.632 at x = 0.745: the initial guess of the rate.
    return _fit_saturating(t, h, np.tanh, 0.745, _ab_p1, freq, t_start)


# ------------------------------------------------------------ Eq. 7 solvers
def _check_t(t):
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
        raise ValueError("t must be a non-empty 1-D array of finite times")
    if np.any(np.diff(t) < 0):
        raise ValueError("t must be increasing")
    if t[0] < 0:
        raise ValueError("t must start at or after 0 (the start of shaking)")
    return t


def _integrate(t, rhs, jac):
    """Integrate a second-order ODE from h(0) = h'(0) = 0 and sample it on t."""
    t_end = float(t[-1])
    if t_end == 0:
        return np.zeros_like(t)
    # The inertial time b/g (~ms) is far shorter than the sinking time (~s):
    # the system is stiff after the first milliseconds; LSODA switches to a
    # stiff method by itself and is the fastest of scipy's choices here.
    max_step = t_end / 20.0
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], method="LSODA", t_eval=t, jac=jac,
                    rtol=1e-6, atol=[1e-10, 1e-8], max_step=max_step)
    if not sol.success:
        raise RuntimeError("Eq. 7 integration failed: %s" % sol.message)
    return sol.y[0]


def solve_eq7(t, a, b, p, g=G):
    """Solve Eq. 7, ``(b/g) h'' + h' + a h**(p+1) = b``, from rest at h = 0.

    Parameters
    ----------
    t : array_like
        Increasing times (s), >= 0; the integration starts at t = 0.
    a : float
        Depth coefficient (m**-p s**-1), >= 0.
    b : float
        ``m g / (D gamma)`` (m/s), > 0: the terminal velocity without the
        depth term, i.e. the initial sink velocity once inertia has relaxed.
    p : float
        Exponent of the density profile (Eq. 4), 0 <= p <= 1.
    g : float
        Gravity (m/s^2).

    Returns
    -------
    numpy.ndarray
        h(t) (m) on ``t``.
    """
    t = _check_t(t)
    if not (b > 0 and a >= 0 and g > 0):
        raise ValueError("need b > 0, a >= 0, g > 0; got a=%r b=%r g=%r" % (a, b, g))
    q = p + 1.0
    g_over_b = g / b

    def rhs(_, y):
        h, v = y
        hp = np.sign(h) * abs(h) ** q
        return [v, g_over_b * (b - v - a * hp)]

    def jac(_, y):
        h = y[0]
        dhp = q * abs(h) ** p if h != 0 or p == 0 else 0.0
        return [[0.0, 1.0], [-g_over_b * a * dhp, -g_over_b]]

    return _integrate(t, rhs, jac)


def _theta_function(t, theta):
    if callable(theta):
        return theta
    theta = np.asarray(theta, dtype=float)
    if theta.shape != t.shape:
        raise ValueError("theta array must be given on t (shape %s), got %s" % (t.shape, theta.shape))
    if not np.all(np.isfinite(theta)):
        raise ValueError("theta array has non-finite values")
    return lambda s: np.interp(s, t, theta)


def solve_tilted(t, a, b, theta, g=G):
    """Solve Eq. 13 for a tilting intruder (p = 0, D and S scaled by 1/cos theta).

    ``(b/g) h'' + h' / cos(theta(t)) + a h / cos(theta(t)) = b`` from rest at
    h = 0, t = 0.

    Parameters
    ----------
    t : array_like
        Increasing times (s), >= 0.
    a : float
        Depth coefficient of the upright intruder (1/s).
    b : float
        ``m g / (D gamma)`` of the upright intruder (m/s).
    theta : callable or array_like
        Tilt from vertical (radians, < pi/2): a function of time ``theta(t)``
        or an array on ``t`` (interpolated linearly in between), e.g.
        ``numpy.deg2rad(ds.tilt.sel(...))`` for a run's measured tilt.
    g : float
        Gravity (m/s^2).

    Returns
    -------
    numpy.ndarray
        h(t) (m).  At constant theta it settles at ``(b/a) cos(theta)``.
    """
    t = _check_t(t)
    if not (b > 0 and a >= 0 and g > 0):
        raise ValueError("need b > 0, a >= 0, g > 0; got a=%r b=%r g=%r" % (a, b, g))
    theta_of = _theta_function(t, theta)
    g_over_b = g / b

    def rhs(s, y):
        h, v = y
        sec = 1.0 / np.cos(float(theta_of(s)))
        return [v, g_over_b * (b - sec * (v + a * h))]

    def jac(s, y):
        sec = 1.0 / np.cos(float(theta_of(s)))
        return [[0.0, 1.0], [-g_over_b * a * sec, -g_over_b * sec]]

    return _integrate(t, rhs, jac)


def smooth_ramp(t, theta_max, tilt_time):
    """Tilt rising smoothly from 0 to ``theta_max`` over ``tilt_time``.

    ``theta(t) = theta_max (1 - cos(pi t / tilt_time)) / 2`` for
    ``t < tilt_time``, ``theta_max`` after: a half-cosine ramp, with zero
    angular velocity at both ends.

    Parameters
    ----------
    t : float or array_like
        Time (s).
    theta_max : float
        Final tilt (radians).
    tilt_time : float
        Duration of the ramp (s), > 0.

    Returns
    -------
    float or numpy.ndarray
        theta(t) (radians).
    """
    s = np.clip(np.asarray(t, dtype=float) / tilt_time, 0.0, 1.0)
    return theta_max * 0.5 * (1.0 - np.cos(np.pi * s))


def tilt_family(t, a, b, theta_max_values=np.arange(0, np.pi / 3 + 1e-9, np.pi / 15),
                tilt_time=1.0, g=G):
    """The family of Fig. 10: Eq. 13 with tilt ramps to several theta_max.

    Parameters
    ----------
    t : array_like
        Increasing times (s), >= 0.
    a : float
        Depth coefficient (1/s), e.g. ``fit_p0(...)['a']``.
    b : float
        ``m g / (D gamma)`` (m/s), e.g. ``fit_p0(...)['b']``.
    theta_max_values : array_like
        Final tilts (radians); default 0 .. pi/3 in steps of pi/15 as Fig. 10.
    tilt_time : float
        Duration of the tilt ramp (s); the ramp is :func:`smooth_ramp`.
    g : float
        Gravity (m/s^2).

    Returns
    -------
    dict
        ``theta_max`` (float, radians) -> h(t) (m).  Larger theta_max gives a
        smaller final depth.
    """
    out = {}
    for theta_max in np.asarray(theta_max_values, dtype=float):
        tm = float(theta_max)
        out[tm] = solve_tilted(t, a, b, lambda s, tm=tm: smooth_ramp(s, tm, tilt_time), g=g)
    return out


# ----------------------------------------------------------- paper's recipe
def final_level(t, h, fraction=0.1):
    """Equilibrium depth h_eq: mean of the last ``fraction`` of the record (m)."""
    t = np.asarray(t, dtype=float)
    h = np.asarray(h, dtype=float)
    sel = (t >= t[0] + (1.0 - fraction) * (t[-1] - t[0])) & np.isfinite(h)
    return float(np.mean(h[sel])) if np.any(sel) else float("nan")


def paper_recipe(t, h, p_values=P_VALUES, g=G, variant="slope", freq=None,
                 h_eq=None, b=None):
    """The paper's choice of the density exponent p by Eq. 12.

    For each p, Eq. 7 is solved with a(p), b(p) and compared with the data by
    the sum of squared residuals (Eq. 12); the best p minimises it.

    Two ways of choosing a(p), b(p), both described in the paper:

    ``variant="slope"`` (default; the paper's route to Eq. 12)
        b = the initial slope of h (the same for all p; robust to the
        oscillation, see :func:`sinktilt.analysis.cycles.initial_slope`) and
        ``a(p) = b / h_eq**(p+1)``, h_eq the final depth.
    ``variant="interp"`` (the paper's route to the inset of Fig. 9)
        a and b from the fits of Eq. 10 (p = 0) and Eq. 11 (p = 1),
        interpolated linearly in p: ``a(p) = (1-p) a0 + p a1``, same for b.
        The interpolation mixes a's of different units (1/s and 1/(m s)) and is
        kept only because it is the paper's.

    Parameters
    ----------
    t : array_like
        Time since shaking started (s), >= 0.
    h : array_like
        Depth (m, positive down); NaN samples are ignored in the residuals.
    p_values : array_like
        Exponents to scan (default 0, 0.1, ..., 1).
    g : float
        Gravity (m/s^2).
    variant : {"slope", "interp"}
        How a(p), b(p) are chosen (see above).
    freq : float, optional
        Shaking frequency (Hz), passed to the slope estimate and the fits.
    h_eq : float, optional
        Final depth (m) for the "slope" variant; default the mean of the last
        10 % of the record (pass a cycle-averaged value when you have one).
    b : float, optional
        Initial slope (m/s) for the "slope" variant; default estimated.

    Returns
    -------
    dict
        ``p`` (n_p,), ``a`` (n_p,; m**-p s**-1), ``b`` (n_p,; m/s),
        ``curves`` (n_p, n_t; m: Eq. 7 solved on ``t``, NaN if it could not
        be), ``sq_residuals`` (n_p,; m^2, the sum of Eq. 12), ``best_p``
        (float, NaN if no curve), ``variant``, ``h_eq`` (m), ``b_slope`` (m/s).
    """
    t = np.asarray(t, dtype=float)
    h = np.asarray(h, dtype=float)
    p_values = np.asarray(p_values, dtype=float)
    if variant not in ("slope", "interp"):
        raise ValueError("variant must be 'slope' or 'interp', got %r" % (variant,))
    if h_eq is None:
        h_eq = final_level(t, h)
    if b is None:
        b = initial_slope(t, h, freq=freq)
    if variant == "slope":
        b_p = np.full(p_values.shape, b)
        with np.errstate(invalid="ignore", divide="ignore"):
            a_p = b / h_eq ** (p_values + 1.0) if h_eq > 0 else np.full(p_values.shape, np.nan)
    else:
        f0, f1 = fit_p0(t, h, freq=freq), fit_p1(t, h, freq=freq)
        a_p = (1.0 - p_values) * f0["a"] + p_values * f1["a"]
        b_p = (1.0 - p_values) * f0["b"] + p_values * f1["b"]
    curves = np.full((p_values.size, t.size), np.nan)
    sq = np.full(p_values.size, np.nan)
    ok = np.isfinite(h)
    for i, (p, a_i, b_i) in enumerate(zip(p_values, a_p, b_p)):
        if not (np.isfinite(a_i) and np.isfinite(b_i) and b_i > 0 and a_i >= 0):
            continue
        try:
            curves[i] = solve_eq7(t, a_i, b_i, p, g=g)
        except (RuntimeError, ValueError):
            continue
        sq[i] = float(np.sum((curves[i][ok] - h[ok]) ** 2))
    best = float(p_values[np.nanargmin(sq)]) if np.any(np.isfinite(sq)) else float("nan")
    return dict(p=p_values, a=np.asarray(a_p, dtype=float), b=np.asarray(b_p, dtype=float),
                curves=curves, sq_residuals=sq, best_p=best, variant=variant,
                h_eq=float(h_eq), b_slope=float(b))
