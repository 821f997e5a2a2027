"""Eq. 9 fitted from the start of the shaking, on the shaking's own clock.

Eq. 9, ``h' + a h**(p+1) = b``, written for ``u = h / h_eq`` with the
equilibrium depth ``h_eq = (b / a)**(1 / (p + 1))``, reads::

    du/dt = lam * (1 - u**(p+1)),      lam = b / h_eq = a h_eq**p  (1/s)

What sets the constants in the paper's model (Eq. 8):
``h_eq = [(p + 1) m h_f**p / (rho_sl S)]**(1 / (p + 1))``.  At p = 0 that is
the isostatic depth ``m / (rho_sl S)``, which does not depend on Gamma (about
H for an isodense body, if rho_sl is the bed's bulk density); at p = 1 it
grows as the square root of the fluidized depth h_f, which Gamma sets
(Eq. 1).  ``b = m g / (D gamma)`` measures the bed's fluidity, and ``lam``
depends on h_f too where p > 0.  These fits do not assume either: they
measure h_eq, lam and b per run, and :mod:`sinktilt.analysis.sink_predictor` asks
how they go with Gamma.

The walls ramp their amplitude linearly over ``ramp_time``, so that
Gamma(t) = Gamma min(1, t / ramp_time).  The fits take the fluidity during
the ramp as a power of the shaking, ``lam(t) = lam (Gamma(t) / Gamma)**n``,
with h_eq fixed, so that u follows one curve ``U_p`` of the shaking clock
``tau(t) = integral of lam(t) dt``: ``U_0 = 1 - exp(-tau)`` (Eq. 10),
``U_1 = tanh(tau)`` (Eq. 11), and the solution of ``dU/dtau = 1 - U**(p+1)``
in between.  A layer that deepens during the ramp looks the same to these
data as a fluidity that grows (the predictor ramps h_eq instead and finds
n near 0), so n describes the ramp's shape and no more.  Without a ramp the
clock is ``lam t`` and the fits are Eq. 10 and 11 from t = 0 as the paper
fits them, with ``h(0) = 0`` (the depth's own origin) and no free offset.

The fits compare the model with whole-cycle means of the depth
(:func:`sinktilt.analysis.cycles.cycle_means`), one value per cycle, each against
the model's own mean over the cycle (:func:`cycle_average`): the cycle
mean cancels the walls' oscillation.  Successive cycle means are still
correlated where the model misses the creep (a lag-1 autocorrelation of
about 0.4 on paper2d), so the interval of p (:func:`scan_p`) counts the
cycles as the effective number of independent ones that an AR(1) process
with that autocorrelation has.

A body that toppled is not sinking: the caller passes ``t_end``, the time
it first turned past the topple angle, and the fit stops there.
"""

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares
from scipy.stats import chi2

from .cycles import cycle_means
from .model import P_VALUES

#: the bounds of the ramp exponent n (fluidity ~ Gamma**n): 0 is a fluidity the ramp does not change
N_BOUNDS = (0.0, 8.0)
#: the largest h_eq a fit may return, in units of the deepest cycle mean it saw
H_EQ_BOUND = 3.0
#: the fewest cycle means a fit takes (three free constants)
MIN_CYCLES = 6
#: the shaking clock's range over which U_p is tabulated; U_p(30) = 1 to 1e-13 for every p in [0, 1]
_TAU_MAX = 30.0
_TAU_TABLE = {}


def universal_curve(tau, p):
    """U_p(tau): the solution of ``dU/dtau = 1 - U**(p+1)`` from ``U(0) = 0``.

    Parameters
    ----------
    tau : array_like
        The shaking clock (dimensionless), >= 0.
    p : float
        The exponent of the density profile (Eq. 4), 0 <= p <= 1.

    Returns
    -------
    numpy.ndarray
        U on ``tau``, in [0, 1): ``1 - exp(-tau)`` for p = 0 (Eq. 10),
        ``tanh(tau)`` for p = 1 (Eq. 11), a tabulated solution otherwise.
    """
    tau = np.clip(np.asarray(tau, dtype=float), 0.0, None)
    p = float(p)
    if not 0.0 <= p <= 1.0:
        raise ValueError("p must be in [0, 1], got %r" % (p,))
    if p == 0.0:
        return -np.expm1(-tau)
    if p == 1.0:
        return np.tanh(tau)
    if p not in _TAU_TABLE:
        grid = np.concatenate([[0.0], np.geomspace(1e-6, _TAU_MAX, 4000)])
        sol = solve_ivp(lambda _, u: 1.0 - np.clip(u, 0.0, None) ** (p + 1.0), (0.0, _TAU_MAX), [0.0],
                        t_eval=grid, rtol=1e-10, atol=1e-12, method="LSODA")
        _TAU_TABLE[p] = (grid, np.clip(sol.y[0], 0.0, 1.0))
    grid, values = _TAU_TABLE[p]
    return np.interp(tau, grid, values)


def shaking_clock(t, ramp_time, n):
    """The integral of ``(Gamma(t) / Gamma)**n`` from the start of the shaking (s).

    Parameters
    ----------
    t : array_like
        Time since the shaking started (s), >= 0.
    ramp_time : float
        The walls' linear amplitude ramp (s); 0 (or NaN) for none.
    n : float
        The exponent of the fluidity's dependence on Gamma, >= 0.

    Returns
    -------
    numpy.ndarray
        ``t_r/(n+1) (t/t_r)**(n+1)`` during the ramp and ``t - t_r n/(n+1)``
        after it; ``t`` without a ramp.
    """
    t = np.clip(np.asarray(t, dtype=float), 0.0, None)
    if not (np.isfinite(ramp_time) and ramp_time > 0):
        return t
    tr = float(ramp_time)
    return np.where(t < tr, tr / (n + 1.0) * (t / tr) ** (n + 1.0), t - tr * n / (n + 1.0))


def model_depth(t, h_eq, rate, p, ramp_time, n):
    """Eq. 9's depth h(t) (m) on the shaking clock, from h(0) = 0.

    Parameters
    ----------
    t : array_like
        Time since the shaking started (s).
    h_eq : float
        The equilibrium depth (m).
    rate : float
        ``lam = b / h_eq`` at the full Gamma (1/s).
    p : float
        The density exponent, in [0, 1].
    ramp_time : float
        The amplitude ramp (s), 0 for none.
    n : float
        The ramp exponent of :func:`shaking_clock`.

    Returns
    -------
    numpy.ndarray
        h (m, positive down).
    """
    return h_eq * universal_curve(rate * shaking_clock(t, ramp_time, n), p)


#: Gauss-Legendre nodes and weights on [-1/2, 1/2]: a model's exact cycle mean to far below a micrometre
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(8)
_NODES, _WEIGHTS = 0.5 * _NODES, 0.5 * _WEIGHTS


def cycle_average(model, mid, freq):
    """The mean of ``model(t)`` over each cycle centred on ``mid``: what a cycle mean of the data is compared with.

    The value at a cycle's middle is not its mean where the curve bends
    (by 0.2 mm in the first cycles after the ramp of a fast sink).

    Parameters
    ----------
    model : callable
        ``model(t)`` on an array of times (s).
    mid : array_like
        The cycles' mid times (s).
    freq : float
        Shaking frequency (Hz).

    Returns
    -------
    numpy.ndarray
        One mean per cycle.
    """
    mid = np.asarray(mid, dtype=float)
    at = mid[:, None] + _NODES[None, :] / freq
    return np.asarray(model(at.ravel()), dtype=float).reshape(at.shape) @ _WEIGHTS


def depth_cycles(t, depth, freq, t_end=None):
    """(mid times, cycle means) of a depth record up to ``t_end``: what the fits compare with.

    Parameters
    ----------
    t, depth : array_like
        Time since the shaking started (s) and depth (m); NaN samples skipped.
    freq : float
        Shaking frequency (Hz).
    t_end : float, optional
        Leave out every cycle that ends after it (a toppled body's turn); NaN
        or None keeps the whole record.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The finite cycle means and their cycles' mid times.
    """
    mid, mean, _ = cycle_means(t, depth, freq)
    keep = np.isfinite(mean)
    if t_end is not None and np.isfinite(t_end):
        keep &= mid + 0.5 / freq <= t_end + 1e-9
    return mid[keep], mean[keep]


def _failed(reason, p):
    nan = float("nan")
    return dict(h_eq=nan, rate=nan, n=nan, a=nan, b=nan, p=float(p), rms=nan, ssr=nan, n_cycles=0,
                success=False, reason=reason)


def _a_b(h_eq, rate, p):
    b = rate * h_eq
    return b / h_eq ** (p + 1.0), b


def fit_from_start(t, depth, freq, ramp_time, p=0.0, t_end=None, n=None):
    """Fit Eq. 9 of exponent ``p`` to a run's depth from the start of the shaking.

    Parameters
    ----------
    t, depth : array_like
        Time since the shaking started (s) and depth (m, positive down).
    freq : float
        Shaking frequency (Hz).
    ramp_time : float
        The run's amplitude ramp (s), 0 or NaN for none.
    p : float
        The density exponent, in [0, 1]: 0 is Eq. 10, 1 is Eq. 11.
    t_end : float, optional
        The fit stops at the last whole cycle before it (see :func:`depth_cycles`).
    n : float, optional
        The ramp exponent; fitted within :data:`N_BOUNDS` when None and the
        run has a ramp, unused without one.

    Returns
    -------
    dict
        ``h_eq`` (m), ``rate`` (1/s), ``n``, and the paper's ``a``
        (m**-p s**-1) and ``b`` (m/s, the sink velocity at the full Gamma from
        h = 0), ``p``, ``rms`` (m) and ``ssr`` (m^2) over the ``n_cycles``
        cycle means, ``success`` and ``reason`` (empty on success; why not
        otherwise).
    """
    mid, mean = depth_cycles(t, depth, freq, t_end)
    if mid.size < MIN_CYCLES:
        return _failed("fewer than %d whole cycles before the end of the fit (%d)" % (MIN_CYCLES, mid.size), p)
    tail = mean[-max(2, mid.size // 10):]
    if not np.mean(tail) > max(3.0 * np.std(tail), 0.0) or np.mean(tail) <= 0:
        return _failed("no net sinking (the last cycles' mean does not stand out of their scatter)", p)
    ramped = bool(np.isfinite(ramp_time) and ramp_time > 0)
    free_n = ramped and n is None
    n_fixed = 0.0 if not ramped else n
    h_guess = 1.05 * float(np.max(mean))
    reached = np.flatnonzero(mean >= 0.632 * h_guess)
    t63 = mid[reached[0]] if reached.size else mid[-1]
    rate_guess = 1.0 / max(t63 - (0.5 * ramp_time if ramped else 0.0), 0.5 / freq)

    def unpack(x):
        return np.exp(x[0]), np.exp(x[1]), (x[2] if free_n else n_fixed)

    def residuals(x):
        h_eq, rate, nn = unpack(x)
        return cycle_average(lambda tt: model_depth(tt, h_eq, rate, p, ramp_time, nn), mid, freq) - mean

    x0 = [np.log(h_guess), np.log(rate_guess)] + ([1.0] if free_n else [])
    # a depth that has not begun to saturate has no h_eq: bound it, and say so when the fit sits on the bound
    h_bound = H_EQ_BOUND * float(np.max(mean))
    lower = [-np.inf, -np.inf] + ([N_BOUNDS[0]] if free_n else [])
    upper = [np.log(h_bound), np.inf] + ([N_BOUNDS[1]] if free_n else [])
    best = None
    # a second start from a slower rate: the ramp makes a slow rate and a steep n trade off
    for start in (x0, [x0[0], x0[1] - 1.0] + x0[2:]):
        try:
            res = least_squares(residuals, start, bounds=(lower, upper), x_scale="jac", max_nfev=4000)
        except (ValueError, FloatingPointError) as exc:
            return _failed("the fit failed: %s" % exc, p)
        if best is None or res.cost < best.cost:
            best = res
    h_eq, rate, nn = unpack(best.x)
    if h_eq >= 0.999 * h_bound:
        return _failed("the depth does not saturate before the end of the fit (h_eq reaches %g x the deepest "
                       "cycle mean)" % H_EQ_BOUND, p)
    r = residuals(best.x)
    a, b = _a_b(h_eq, rate, p)
    return dict(h_eq=float(h_eq), rate=float(rate), n=float(nn) if ramped else float("nan"), a=float(a), b=float(b),
                p=float(p), rms=float(np.sqrt(np.mean(r ** 2))), ssr=float(np.sum(r ** 2)), n_cycles=int(mid.size),
                residuals=r, success=bool(best.success), reason="" if best.success else str(best.message))


def effective_count(residuals):
    """The effective number of independent residuals of an AR(1) series: ``n (1 - r1) / (1 + r1)``.

    ``r1`` is the lag-1 autocorrelation of the residuals; a negative one
    counts as 0 (no fewer than n, and no more).

    Returns
    -------
    (float, float)
        The effective count (at least 2, at most n) and r1.
    """
    r = np.asarray(residuals, dtype=float)
    r = r - r.mean()
    denominator = float(np.sum(r ** 2))
    r1 = float(np.sum(r[1:] * r[:-1]) / denominator) if r.size > 2 and denominator > 0 else 0.0
    kept = min(max(r1, 0.0), 0.999)
    return float(min(max(r.size * (1.0 - kept) / (1.0 + kept), 2.0), r.size)), r1


def scan_p(t, depth, freq, ramp_time, p_values=P_VALUES, t_end=None, level=0.95):
    """Eq. 12 on the shaking clock: the best p, and the p's that fit as well, by the profile of the residuals.

    Each p gets its own best h_eq, rate and n (:func:`fit_from_start`),
    which is the paper's Eq. 12 with every constant fitted, not taken from
    the initial slope (a slope that a ramp starting from rest makes zero).

    Parameters
    ----------
    t, depth, freq, ramp_time, t_end
        As :func:`fit_from_start`.
    p_values : array_like
        The exponents to try, within [0, 1] (default the paper's 0, 0.1, ..., 1:
        :data:`sinktilt.analysis.model.P_VALUES`).
    level : float
        The confidence of the interval.

    Returns
    -------
    dict
        ``p`` (the grid), ``ssr`` (m^2 per p, NaN where the fit failed),
        ``fits`` (each p's :func:`fit_from_start`), ``best_p``, ``p_lo`` and ``p_hi`` (the ends of the grid's p whose
        ``n_eff ln(ssr / ssr_min)`` stays within the chi-square(1)
        quantile: the likelihood-ratio interval for normal residuals, with
        the cycles counted as ``n_eff`` independent ones,
        :func:`effective_count` of the best fit's residuals), ``at_edge``
        ("low", "high", "both" or "" where the interval reaches an end of the
        grid: the data do not bound p there), ``n_cycles``, ``n_eff``,
        ``lag1`` (the residuals' lag-1 autocorrelation), ``reason`` (why
        there is no p, else "") and ``caveat``.
    """
    p_values = np.asarray(p_values, dtype=float)
    fits = [fit_from_start(t, depth, freq, ramp_time, p=p, t_end=t_end) for p in p_values]
    ssr = np.array([f["ssr"] if f["success"] else np.nan for f in fits])
    nan = float("nan")
    out = dict(p=p_values, fits=fits, ssr=ssr, best_p=nan, p_lo=nan, p_hi=nan, at_edge="", n_cycles=0, n_eff=nan, lag1=nan,
               caveat="the cycles count as an AR(1) series' effective number; a correlation longer than one "
                      "cycle would still make the interval too narrow")
    if not np.isfinite(ssr).any():
        out["reason"] = fits[0]["reason"] or "no p could be fitted"
        return out
    i = int(np.nanargmin(ssr))
    n_cyc = fits[i]["n_cycles"]
    if not ssr[i] > 0:
        out.update(best_p=float(p_values[i]), p_lo=float(p_values[i]), p_hi=float(p_values[i]), n_cycles=n_cyc,
                   reason="an exact fit: no residual to bound p with")
        return out
    n_eff, lag1 = effective_count(fits[i]["residuals"])
    inside = np.isfinite(ssr) & (n_eff * np.log(ssr / ssr[i]) <= chi2.ppf(level, 1))
    lo, hi = p_values[inside].min(), p_values[inside].max()
    edge = ("low" if lo == p_values.min() else "") + ("high" if hi == p_values.max() else "")
    out.update(best_p=float(p_values[i]), p_lo=float(lo), p_hi=float(hi), n_cycles=n_cyc, n_eff=n_eff, lag1=lag1,
               at_edge="both" if edge == "lowhigh" else edge, reason="")
    return out


#: what the summary keeps of a run's fits from the start (:func:`summary_values`): its name, the fit's key
SUMMARY_START_FIT = (("start_fit_h_eq", "h_eq"), ("start_fit_rate", "rate"), ("start_fit_b", "b"),
                     ("start_fit_n", "n"), ("start_fit_rms", "rms"))
#: what the summary keeps of a run's p scan: its name, the scan's key
SUMMARY_P_SCAN = (("p_scan_best", "best_p"), ("p_scan_low", "p_lo"), ("p_scan_high", "p_hi"))


def fits_to_topple(t, depth, freq, ramp_time, topple_time):
    """Eq. 10 from the start of the shaking and Eq. 12's p scan of one run, both cut at its topple.

    What :func:`sinktilt.analysis.pipeline.analyze_run` keeps of a run
    (:func:`summary_values`) and what ``validation/sink_prediction_claims.py``
    counts: one rule for both.

    Parameters
    ----------
    t, depth, freq, ramp_time
        As :func:`fit_from_start`.
    topple_time : float
        When the body first turned past the topple angle (s); NaN for a body
        that did not: the fits take the whole record.

    Returns
    -------
    (dict, dict)
        :func:`fit_from_start` at p = 0 and :func:`scan_p`.
    """
    t_end = float(topple_time) if np.isfinite(topple_time) else None
    scan = scan_p(t, depth, freq, ramp_time, t_end=t_end)
    # the scan's grid holds p = 0: its fit there is Eq. 10's, made with the same arguments
    return scan["fits"][int(np.flatnonzero(scan["p"] == 0.0)[0])], scan


def summary_values(fit, scan):
    """The summary's per-run values of :func:`fits_to_topple`'s two results.

    Returns
    -------
    dict
        ``start_fit_h_eq`` (m), ``start_fit_rate`` (1/s), ``start_fit_b``
        (m/s), ``start_fit_n``, ``start_fit_rms`` (m), all NaN where the fit
        failed, with ``start_fit_reason`` ("" where it fitted); and
        ``p_scan_best``, ``p_scan_low``, ``p_scan_high`` (NaN where there is
        no p) with ``p_scan_reason`` ("" where there is one, or the caveat of
        an exact fit).
    """
    nan = float("nan")
    out = dict((name, float(fit[key]) if fit["success"] else nan) for name, key in SUMMARY_START_FIT)
    out["start_fit_reason"] = "" if fit["success"] else (fit["reason"] or "the fit did not converge")
    out.update((name, float(scan[key])) for name, key in SUMMARY_P_SCAN)
    out["p_scan_reason"] = scan.get("reason", "")
    return out


def indifferent(p_low, p_high, p_values=P_VALUES):
    """Whether a p interval holds the whole grid (the paper's "indifferent to p"): elementwise for arrays."""
    return (np.asarray(p_low) <= np.min(p_values)) & (np.asarray(p_high) >= np.max(p_values))

