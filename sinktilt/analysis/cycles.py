"""Shaking-cycle bookkeeping: whole-cycle means, the initial slope and a trend over a window.

The walls oscillate at ``freq``; every recorded series carries that
oscillation.  Averaging over *whole* cycles removes it without a filter
choice, so final values and times are all taken from cycle means.
"""

import numpy as np
from scipy import stats

#: the fewest finite cycle means a Theil-Sen trend is fitted through (:func:`window_slope`)
MIN_TREND_CYCLES = 3

# Samples closer than this fraction of a cycle to a cycle boundary are put in
# the later cycle, so that t = k / f computed in floating point (0.19999...)
# does not land in the previous cycle.
_BOUNDARY_EPS = 1e-6


def _clean(t, y):
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1:
        raise ValueError("t and y must be 1-D arrays of the same length, got %s and %s"
                         % (t.shape, y.shape))
    return t, y


def cycle_index(t, freq, t0=0.0):
    """Index of the shaking cycle each sample belongs to.

    Parameters
    ----------
    t : array_like
        Times (s).
    freq : float
        Shaking frequency (Hz).
    t0 : float
        Start of cycle 0 (s), the start of shaking.

    Returns
    -------
    numpy.ndarray of int
        ``floor((t - t0) * freq)``; cycle k covers ``[t0 + k/f, t0 + (k+1)/f)``.
    """
    t = np.asarray(t, dtype=float)
    return np.floor((t - t0) * freq + _BOUNDARY_EPS).astype(int)


def n_whole_cycles(t, freq, t0=0.0):
    """Number of whole shaking cycles a record covers.

    Each sample stands for the interval up to the next one, so a cycle
    counts as covered when ``t[-1] + dt`` reaches its end (``dt`` the median
    sampling interval): a record of 0 .. 0.3968 s sampled every 4.96 ms holds
    two 5 Hz cycles.

    Parameters
    ----------
    t : array_like
        Times (s), increasing.
    freq : float
        Shaking frequency (Hz).
    t0 : float
        Start of the first cycle (s).

    Returns
    -------
    int
    """
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return 0
    dt = float(np.median(np.diff(t)))
    return max(0, int(np.floor((t[-1] + dt - t0) * freq + _BOUNDARY_EPS)))


def cycle_means(t, y, freq, t0=0.0, min_fraction=0.5):
    """Mean and standard deviation of ``y`` over each whole shaking cycle.

    The mean is the exact time average, over ``[t0 + k/f, t0 + (k+1)/f]``,
    of the piecewise-linear interpolant of the samples (trapezoids, with the
    cycle boundaries interpolated), so it cancels an oscillation at ``freq``
    even when the sampling interval does not divide the period.

    Parameters
    ----------
    t : array_like
        Times (s), increasing.
    y : array_like
        Series on ``t`` (any units); NaN samples are skipped (interpolated over).
    freq : float
        Shaking frequency (Hz).
    t0 : float
        Start of the first cycle (s).
    min_fraction : float
        A cycle whose finite samples are fewer than this fraction of the
        typical samples per cycle gets a NaN mean (too little data).

    Returns
    -------
    t_mid : numpy.ndarray
        Mid time of each whole cycle (s).
    mean : numpy.ndarray
        Cycle mean of ``y`` (units of ``y``).
    std : numpy.ndarray
        Sample standard deviation within the cycle (units of ``y``).

    Notes
    -----
    Only cycles the record covers (:func:`n_whole_cycles`) are returned: the
    last partial cycle is dropped.  A record shorter than one cycle gives
    empty arrays.
    """
    t, y = _clean(t, y)
    if not (freq > 0):
        raise ValueError("freq must be positive, got %r" % (freq,))
    empty = (np.empty(0), np.empty(0), np.empty(0))
    n_whole = n_whole_cycles(t, freq, t0)
    if n_whole <= 0:
        return empty
    period = 1.0 / freq
    k = cycle_index(t, freq, t0)
    keep = (k >= 0) & (k < n_whole)
    kk, yk = k[keep], y[keep]
    good = np.isfinite(yk)
    count_all = np.bincount(kk, minlength=n_whole).astype(float)
    count = np.bincount(kk[good], minlength=n_whole).astype(float)
    s1 = np.bincount(kk[good], weights=yk[good], minlength=n_whole)
    s2 = np.bincount(kk[good], weights=yk[good] ** 2, minlength=n_whole)
    expected = np.median(count_all[count_all > 0]) if np.any(count_all > 0) else 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        smean = s1 / count
        var = np.maximum(s2 / count - smean ** 2, 0.0) * count / np.maximum(count - 1, 1)
    finite = np.isfinite(y)
    mean = np.full(n_whole, np.nan)
    if np.count_nonzero(finite) >= 2:
        tf, yf = t[finite], y[finite]
        bounds = t0 + np.arange(n_whole + 1) * period
        tt = np.union1d(tf, bounds)
        yy = np.interp(tt, tf, yf)
        # the last cycle may end up to one sample interval after the last
        # sample: continue the last segment there rather than hold its value
        after = tt > tf[-1]
        if np.any(after):
            slope = (yf[-1] - yf[-2]) / (tf[-1] - tf[-2])
            yy[after] = yf[-1] + slope * (tt[after] - tf[-1])
        cum = np.concatenate([[0.0], np.cumsum(np.diff(tt) * 0.5 * (yy[1:] + yy[:-1]))])
        ib = np.searchsorted(tt, bounds)
        mean = (cum[ib[1:]] - cum[ib[:-1]]) / period
    bad = count < max(1.0, min_fraction * expected)
    mean[bad] = np.nan
    var[bad] = np.nan
    t_mid = t0 + (np.arange(n_whole) + 0.5) * period
    return t_mid, mean, np.sqrt(var)


def initial_slope(t, h, freq=None, n_cycles=3, degree=3, window=None):
    """Initial rate of change of a series, free of the shaking oscillation.

    The mean motion is modelled as a polynomial ``P(t) = c1 t + ... + cd t**d``
    with ``P(0) = 0`` (depth is 0 when shaking starts, by convention).  With
    ``freq`` given, P is fitted (least squares) to the means of the first
    ``n_cycles`` whole cycles (:func:`cycle_means`), each compared with the
    exact mean of P over the same cycle; whole-cycle means cancel the
    oscillation at ``freq`` and its harmonics.  The slope is ``c1 = P'(0)``.

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started (t[0] = 0 is the start).
    h : array_like
        Series (e.g. depth, m); NaN samples are ignored.
    freq : float, optional
        Shaking frequency (Hz).  Without it, P is fitted to the raw samples of
        the first ``window`` seconds (default 10 % of the record).
    n_cycles : int
        Number of whole cycles used when ``freq`` is given.  A record with
        fewer whole cycles than ``degree`` gets a polynomial of degree equal
        to its number of cycles (one cycle: the mean over the cycle / (T/2)).
    degree : int
        Degree of P.  The default 3 cycles and degree 3 determine P from the
        first three cycle means: unbiased to about 1 % for a saturating curve
        whose time constant is >= 3 cycles, and biased low (about 4 % at one
        cycle) for faster sinks, which cycle means cannot resolve.
    window : float, optional
        Length of the raw window (s) when ``freq`` is None.

    Returns
    -------
    float
        dh/dt at the start (units of h per second); NaN without a whole cycle
        (or, without ``freq``, with too few samples).
    """
    t, h = _clean(t, h)
    t_rel = t - t[0]
    powers = np.arange(1, degree + 1)
    if freq:
        _, cm, _ = cycle_means(t_rel, h, freq)
        period = 1.0 / freq
        kk = np.arange(min(n_cycles, cm.size))
        ok = np.isfinite(cm[kk])
        # exact cycle mean of t**j over [k T, (k+1) T]
        X = np.column_stack([((kk + 1.0) ** (j + 1) - kk ** (j + 1.0)) * period ** j / (j + 1.0)
                             for j in powers])[ok]
        y = cm[kk][ok]
        if y.size == 0:
            return float("nan")
        if y.size < degree:
            # a short record: as many coefficients as cycle means
            X = X[:, :y.size]
    else:
        if window is None:
            window = 0.1 * t_rel[-1]
        sel = (t_rel <= window * (1 + 1e-9)) & np.isfinite(h)
        X = np.column_stack([t_rel[sel] ** j for j in powers])
        y = h[sel]
        if y.size < degree + 2:
            return float("nan")
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    return float(coef[0])


def oscillation_amplitude(time, y, freq, n_cycles=3):
    """Half the peak-to-peak of a series over its last whole cycles, drift removed.

    Parameters
    ----------
    time : array (s)
    y : array
        The series (any units).
    freq : float
        Shaking frequency (Hz).
    n_cycles : int
        How many of the last whole cycles to use (fewer if the run is shorter).

    Returns
    -------
    float
        Amplitude (units of ``y``) after removing the drift between cycle
        means, NaN if the record has no whole cycle.
    """
    t = np.asarray(time, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(t) & np.isfinite(y)
    t, y = t[ok], y[ok]
    n = n_whole_cycles(t, freq)
    if n < 1:
        return float("nan")
    use = min(n_cycles, n)
    t_end = n / freq
    window = (t >= t_end - use / freq) & (t <= t_end)
    if window.sum() < 4:
        return float("nan")
    tw, yw = t[window], y[window]
    # the drift from one cycle mean to the next; a least-squares line would
    # also absorb part of the oscillation itself
    k = np.minimum(np.floor((tw - (t_end - use / freq)) * freq + 1e-9), use - 1)
    means = np.array([yw[k == j].mean() for j in range(use)])
    slope = (means[-1] - means[0]) / ((use - 1) / freq) if use > 1 else 0.0
    detrended = yw - slope * tw
    return 0.5 * float(detrended.max() - detrended.min())


def window_slope(t_mid, means, window, min_cycles=MIN_TREND_CYCLES):
    """Theil-Sen slope of the cycle means whose mid time lies inside ``window``.

    The trend of a series at the end of a run (``final_rotation_rate``); the
    run-length campaign's late slopes (``validation/run_length_claims.py``
    ``Runs.slopes``) are the same rule, and a test checks the two equal to the
    bit on its archive.  Theil-Sen (:func:`scipy.stats.theilslopes`),
    not least squares, because a body that rolls onto its next face jumps by
    tens of degrees within a cycle or two: the median of the pairwise slopes
    is not carried by that one jump.

    Parameters
    ----------
    t_mid : array_like
        Mid times of the cycles (s), as :func:`cycle_means` returns them.
    means : array_like
        The cycle means on ``t_mid``; NaN means are skipped.
    window : (float, float)
        The open interval of mid times (s) to fit: a cycle counts when
        ``window[0] < t_mid < window[1]``.  A mid time lies half a period
        from any cycle boundary, so a window on the boundaries never
        depends on rounding.
    min_cycles : int
        Fewer finite cycle means than this inside the window give NaN.

    Returns
    -------
    float
        The slope (units of ``means`` per second); NaN with fewer than
        ``min_cycles`` finite cycle means inside the window.
    """
    t_mid = np.asarray(t_mid, dtype=float)
    means = np.asarray(means, dtype=float)
    keep = (t_mid > window[0]) & (t_mid < window[1])
    x, y = t_mid[keep], means[keep]
    ok = np.isfinite(y)
    if ok.sum() < min_cycles:
        return float("nan")
    return float(stats.theilslopes(y[ok], x[ok])[0])
