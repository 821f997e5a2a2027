"""Per-run values: final depth and tilt, sink and tilt times, the fast sink.

Every quantity is taken from whole-cycle means (:func:`sinktilt.analysis.cycles.cycle_means`),
so the oscillation at the shaking frequency neither biases a final value nor
triggers a time criterion.  Units follow the input: depth in m, tilt in
degree, time in s.

Criteria (the defaults are the module constants below):

final value
    Mean of the cycle means over the last ``n_cycles`` whole cycles (default
    5), never more than the last quarter of the record's cycles (at least 1);
    its spread is the standard deviation of those cycle means.
settle time (``sink_time``, ``tilt_time``)
    The first time after which the cycle-mean curve stays within a band
    around the final value: ``band = max(rel_band |final|, abs_band,
    noise_factor * noise)``, ``noise`` the scatter of one cycle mean
    (:func:`cycle_noise`).  The curve is the first sample followed by the
    cycle means at the cycle mid-times; the crossing of the band edge is
    interpolated linearly.
cyclic time (``sink_time_cyclic``, ``tilt_time_cyclic``; the paper's criterion)
    The onset of purely cyclic motion: the first cycle boundary after which
    the change of the cycle mean from one cycle to the next stays below
    ``tol = max(rel_tol |final|, abs_tol, noise_factor * sqrt(2) * noise)``
    per cycle; interpolated linearly between boundaries.
final rate (``final_sink_rate``)
    The least-squares slope of the last ``n_cycles`` cycle means (default
    10, never more than half the record's cycles): how fast the depth still
    changes when the record ends, i.e. whether the run was long enough.
final rotation rate (``final_rotation_rate``)
    The Theil-Sen slope of the rotation's cycle means over the last
    ``window`` s of whole cycles (default 2 s): whether the body still turns
    when the record ends, the run-length campaign's measure at T = the end
    (``validation/run-length/hypotheses.md``).
fast sink / slow creep
    The fast stage ends when the cycle-averaged sink rate first drops below
    ``fraction`` (default 0.1) of the initial sink velocity; its depth there is
    the fast-sink depth, the rest to the final depth is the creep.
"""

import numpy as np

from .cycles import MIN_TREND_CYCLES, cycle_means, initial_slope, window_slope

#: Cycles averaged for a final value.
FINAL_CYCLES = 5
#: Relative band around the final value for the settle time.
REL_BAND = 0.05
#: Absolute bands: depth (m) and tilt (degree).  Below these a change is
#: immaterial for an intruder of centimetres (depth) or degrees (tilt).
DEPTH_ABS_BAND = 5e-4
TILT_ABS_BAND = 1.0
#: Relative per-cycle change tolerance of the cyclic criterion.
REL_TOL = 0.01
#: Absolute per-cycle change tolerances: depth (m), tilt (degree).
DEPTH_ABS_TOL = 2e-4
TILT_ABS_TOL = 0.2
#: Multiple of the cycle-mean noise (:func:`cycle_noise`) that a band or a
#: tolerance never falls below.
NOISE_FACTOR = 3.0
#: Cycles over which the rate at the end of the record is fitted.
RATE_CYCLES = 10
#: Rate fraction (of the initial sink velocity) that ends the fast sink.
FAST_FRACTION = 0.1
#: The last stretch of a record (s) whose rotation trend is its final rotation rate: the window of the
#: run-length campaign's pre-registered trend test (validation/run-length/hypotheses.md, "The duration T")
ROTATION_RATE_WINDOW = 2.0
#: A rotation is still turning at this |rate| (deg/s) or more: run-length's pre-registered "stopped" threshold
#: (hypotheses.md: the seeds' |slope| shown below 1 deg/s), 2 deg over its 2 s window
STOPPED_ROTATION_RATE = 1.0


def final_value(t, y, freq, n_cycles=FINAL_CYCLES, max_fraction=0.25):
    """Final value of a series, averaged over the last whole shaking cycles.

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started.
    y : array_like
        Series (e.g. depth in m, tilt in degree).
    freq : float
        Shaking frequency (Hz).
    n_cycles : int
        Cycles to average (the last ones).
    max_fraction : float
        Never average more than this fraction of the whole cycles recorded
        (but at least one), so a short record is not averaged into its
        transient.

    Returns
    -------
    mean : float
        Mean of the last cycle means (units of y); NaN without a whole cycle.
    std : float
        Standard deviation of those cycle means (units of y; 0 for one cycle).
    n : int
        Number of cycles averaged.
    """
    _, m, _ = cycle_means(t, y, freq)
    finite = np.nonzero(np.isfinite(m))[0]
    if finite.size == 0:
        return float("nan"), float("nan"), 0
    n = int(max(1, min(n_cycles, np.floor(max_fraction * m.size))))
    last = m[finite[-1] - n + 1: finite[-1] + 1]
    last = last[np.isfinite(last)]
    std = float(np.std(last, ddof=1)) if last.size > 1 else 0.0
    return float(np.mean(last)), std, int(last.size)


def final_rate(t, y, freq, n_cycles=RATE_CYCLES, max_fraction=0.5):
    """Rate of change of a series at the end of the record, from cycle means.

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started.
    y : array_like
        The series (depth in m or tilt in degree).
    freq : float
        Shaking frequency (Hz).
    n_cycles : int
        Whole cycles at the end of the record to fit a line through.
    max_fraction : float
        Never more than this fraction of the record's cycles (at least 2),
        so a short record's fast stage does not enter the fit.

    Returns
    -------
    float
        Slope of the least-squares line through the last cycle means
        (units of ``y`` per second); NaN with fewer than 2 whole cycles.
    """
    tm, m, _ = cycle_means(t, y, freq)
    ok = np.isfinite(m)
    tm, m = tm[ok], m[ok]
    use = min(n_cycles, max(2, int(max_fraction * m.size)))
    if m.size < 2:
        return float("nan")
    tm, m = tm[-use:], m[-use:]
    return float(np.polyfit(tm, m, 1)[0])


def final_rotation_rate(t, rotation, freq, window=ROTATION_RATE_WINDOW):
    """How fast the rotation still changes at the end of the record (deg/s), or NaN and why.

    The Theil-Sen slope (:func:`sinktilt.analysis.cycles.window_slope`) of
    the cycle means of ``rotation`` whose cycle lies in the last ``window``
    s of whole cycles: ``end - window < t_mid < end``, ``end`` the end of the
    last whole cycle.  A record whose whole cycles are fewer than
    ``window`` s long gives NaN rather than a slope over a shorter stretch,
    which would be another measure (closer to the start's fast turning).

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started.
    rotation : array_like
        The rotation of the axis since the start (deg): unwrapped in the
        plane (:func:`sinktilt.analysis.lean.plane_rotation`), else
        :func:`results_schema.tilt.rotation_since_start`.
    freq : float
        Shaking frequency (Hz).
    window : float
        The last stretch fitted (s).

    Returns
    -------
    rate : float
        deg/s; signed (a body turning back is negative); NaN when undefined.
    reason : str
        Why ``rate`` is NaN; '' when it is not.
    """
    tm, m, _ = cycle_means(t, rotation, freq)
    if not tm.size:
        return float("nan"), "no whole shaking cycle"
    end = float(tm[-1] + 0.5 / freq)
    # the cycle ends are multiples of the period in floating point: 1.9 + 0.1 may fall just short of 2
    if end < window - 1e-6 / freq:
        return float("nan"), "the record's whole cycles span %g s, less than the %g s window" % (end, window)
    rate = window_slope(tm, m, (end - window, end))
    if not np.isfinite(rate):
        return rate, "fewer than %d cycles with a finite rotation in the last %g s" % (MIN_TREND_CYCLES, window)
    return rate, ""


def gain_after(t, y, t_from, final):
    """How much of ``final`` is gained after ``t_from``: ``final - y(t_from)``.

    Parameters
    ----------
    t, y : array_like
        Times (s) and the series (NaN samples skipped).
    t_from : float
        Time (s) from which the gain counts; y is interpolated linearly there.
    final : float
        The series' final value (:func:`final_value`).

    Returns
    -------
    float
        NaN if ``t_from`` is outside the record or ``final`` is NaN.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(t) & np.isfinite(y)
    if not np.isfinite(final) or ok.sum() < 2 or not (t[ok][0] <= t_from <= t[ok][-1]):
        return float("nan")
    return float(final - np.interp(t_from, t[ok], y[ok]))


def first_passage(t, y, level):
    """The first time (s) the series reaches ``level``, NaN if it never does (censored at the record's end).

    Parameters
    ----------
    t, y : array_like
        Times (s) and the series (NaN samples skipped).
    level : float
        The level to reach from below.

    Returns
    -------
    float
        Linearly interpolated between the last sample below and the first at
        or above; the first sample's time if it starts there.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(t) & np.isfinite(y)
    t, y = t[ok], y[ok]
    above = np.flatnonzero(y >= level)
    if not above.size:
        return float("nan")
    i = above[0]
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - y[i - 1]) / (y[i] - y[i - 1]) * (t[i] - t[i - 1]))


def cycle_noise(t, y, freq, fraction=0.5):
    """Scatter of one cycle mean about the smooth trend (units of y).

    Estimated from the second differences of the cycle means over the last
    ``fraction`` of the record, which a steady creep (linear in time) does not
    affect: ``1.4826 median(|d2 m|) / sqrt(6)`` (a robust standard deviation;
    a second difference of independent values has variance 6 sigma^2).

    Parameters
    ----------
    t, y : array_like
        Times (s) and series.
    freq : float
        Shaking frequency (Hz).
    fraction : float
        Tail of the record used.

    Returns
    -------
    float
        The noise; 0 with fewer than 3 cycle means in the tail.
    """
    _, m, _ = cycle_means(t, y, freq)
    m = m[np.isfinite(m)]
    m = m[int(np.floor((1.0 - fraction) * m.size)):]
    if m.size < 3:
        return 0.0
    return float(1.4826 * np.median(np.abs(np.diff(m, 2))) / np.sqrt(6.0))


def _curve(t, y, freq):
    """First sample, then the cycle means at mid-cycle: the smoothed curve."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    tm, m, _ = cycle_means(t, y, freq)
    ok = np.isfinite(m)
    tc, yc = tm[ok], m[ok]
    first = np.nonzero(np.isfinite(y))[0]
    if first.size and (tc.size == 0 or t[first[0]] < tc[0]):
        tc = np.concatenate([[t[first[0]]], tc])
        yc = np.concatenate([[y[first[0]]], yc])
    return tc, yc


def _last_exceedance_time(times, deviation, threshold):
    """Time after which ``deviation`` stays at or below ``threshold``.

    Between the last point above and the next one the crossing is
    interpolated linearly in log(deviation), which is exact for the
    exponential approach of the model curves (Eq. 10), and linearly when a
    deviation is not positive.  Returns times[0] if never above, NaN if
    above at the last point.
    """
    above = np.nonzero(deviation > threshold)[0]
    if above.size == 0:
        return float(times[0]) if times.size else float("nan")
    j = above[-1]
    if j == times.size - 1:
        return float("nan")
    d0, d1 = deviation[j], deviation[j + 1]
    if d1 > 0 and threshold > 0:
        frac = np.log(d0 / threshold) / np.log(d0 / d1)
    else:
        frac = (d0 - threshold) / (d0 - d1)
    return float(times[j] + frac * (times[j + 1] - times[j]))


def settle_time(t, y, freq, rel_band=REL_BAND, abs_band=DEPTH_ABS_BAND,
                noise_factor=NOISE_FACTOR, final=None, noise=None):
    """Time after which the cycle-averaged series stays within a band of its final value.

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started.
    y : array_like
        Series (depth in m or tilt in degree).
    freq : float
        Shaking frequency (Hz).
    rel_band : float
        Band as a fraction of ``|final|``.
    abs_band : float
        Smallest band (units of y).
    noise_factor : float
        The band is at least this multiple of ``noise``.
    final : float, optional
        Final value; default :func:`final_value`.
    noise : float, optional
        Scatter of one cycle mean; default :func:`cycle_noise`.

    Returns
    -------
    float
        The settle time (s); ``t[0]`` if the curve is within the band from the
        start, NaN if it is outside at the last cycle or has no whole cycle.
    """
    if final is None:
        final = final_value(t, y, freq)[0]
    if noise is None:
        noise = cycle_noise(t, y, freq)
    if not np.isfinite(final):
        return float("nan")
    noise = noise if np.isfinite(noise) else 0.0
    band = max(rel_band * abs(final), abs_band, noise_factor * noise)
    tc, yc = _curve(t, y, freq)
    return _last_exceedance_time(tc, np.abs(yc - final), band)


def cyclic_time(t, y, freq, rel_tol=REL_TOL, abs_tol=DEPTH_ABS_TOL,
                noise_factor=NOISE_FACTOR, final=None, noise=None):
    """The paper's criterion: onset of purely cyclic motion.

    The first cycle boundary after which ``|m[k+1] - m[k]|`` (the change of
    the cycle mean over one cycle) stays below
    ``max(rel_tol |final|, abs_tol, noise_factor sqrt(2) noise)``.

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started.
    y : array_like
        Series (depth in m or tilt in degree).
    freq : float
        Shaking frequency (Hz).
    rel_tol : float
        Tolerance per cycle as a fraction of ``|final|``.
    abs_tol : float
        Smallest tolerance per cycle (units of y).
    noise_factor : float
        The tolerance is at least this multiple of the scatter of a difference
        of two cycle means, ``sqrt(2) noise``.
    final : float, optional
        Final value; default :func:`final_value`.
    noise : float, optional
        Scatter of one cycle mean; default :func:`cycle_noise`.

    Returns
    -------
    float
        Time (s) of the boundary (interpolated) from which the motion is
        cyclic; the first boundary if cyclic throughout; NaN if the last
        change still exceeds the tolerance or fewer than two cycles exist.
    """
    if final is None:
        final = final_value(t, y, freq)[0]
    if noise is None:
        noise = cycle_noise(t, y, freq)
    if not np.isfinite(final):
        return float("nan")
    noise = noise if np.isfinite(noise) else 0.0
    tm, m, _ = cycle_means(t, y, freq)
    ok = np.isfinite(m)
    tm, m = tm[ok], m[ok]
    if m.size < 2:
        return float("nan")
    tol = max(rel_tol * abs(final), abs_tol, noise_factor * np.sqrt(2.0) * noise)
    boundaries = 0.5 * (tm[1:] + tm[:-1])
    return _last_exceedance_time(boundaries, np.abs(np.diff(m)), tol)


def initial_sink_velocity(t, h, freq):
    """Initial sink velocity dh/dt at the start of shaking (m/s).

    See :func:`sinktilt.analysis.cycles.initial_slope` (cubic through the first three
    cycle means, h(0) = 0).

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started.
    h : array_like
        Depth (m, positive down).
    freq : float
        Shaking frequency (Hz).

    Returns
    -------
    float
        Initial sink velocity (m/s); NaN without a whole cycle.
    """
    return initial_slope(t, h, freq=freq)


def fast_slow_split(t, h, freq, fraction=FAST_FRACTION, v0=None, final=None):
    """Split the sinking into the fast stage and the slow creep.

    The fast stage ends at the first cycle boundary (interpolated) where the
    cycle-averaged sink rate ``(m[k+1] - m[k]) f`` falls below
    ``fraction * v0``.

    Parameters
    ----------
    t : array_like
        Times (s) since shaking started.
    h : array_like
        Depth (m, positive down).
    freq : float
        Shaking frequency (Hz).
    fraction : float
        Rate fraction of the initial velocity that ends the fast stage.
    v0 : float, optional
        Initial sink velocity (m/s); default :func:`initial_sink_velocity`.
    final : float, optional
        Final depth (m); default :func:`final_value`.

    Returns
    -------
    dict
        ``fast_sink_time`` (s), ``fast_sink_depth`` (m, cycle-averaged depth at
        that time), ``creep_depth`` (m, final minus fast-sink depth) and
        ``creep_rate`` (m/s, creep depth over the time from the end of the fast
        stage to the middle of the final averaging window).  All NaN when
        the intruder does not sink (v0 <= 0 or final <= 0) or the rate never
        drops.
    """
    nan = float("nan")
    out = dict(fast_sink_time=nan, fast_sink_depth=nan, creep_depth=nan, creep_rate=nan)
    if v0 is None:
        v0 = initial_sink_velocity(t, h, freq)
    if final is None:
        final, _, n_final = final_value(t, h, freq)
    else:
        n_final = None
    if not (np.isfinite(v0) and v0 > 0 and np.isfinite(final) and final > 0):
        return out
    tm, m, _ = cycle_means(t, h, freq)
    ok = np.isfinite(m)
    tm, m = tm[ok], m[ok]
    if m.size < 2:
        return out
    rate = np.diff(m) * freq
    boundaries = 0.5 * (tm[1:] + tm[:-1])
    threshold = fraction * v0
    below = np.nonzero(rate < threshold)[0]
    if below.size == 0:
        return out
    j = below[0]
    if j == 0:
        t_fast = boundaries[0]
    else:
        r0, r1 = rate[j - 1], rate[j]
        # log-linear between boundaries: exact for an exponentially decaying rate
        if r1 > 0:
            frac = np.log(r0 / threshold) / np.log(r0 / r1)
        else:
            frac = (r0 - threshold) / (r0 - r1)
        t_fast = boundaries[j - 1] + frac * (boundaries[j] - boundaries[j - 1])
    tc, yc = _curve(t, h, freq)
    depth_fast = float(np.interp(t_fast, tc, yc))
    if n_final is None:
        _, _, n_final = final_value(t, h, freq)
    t_final = tm[-1] - 0.5 * (n_final - 1) / freq
    creep = final - depth_fast
    out.update(fast_sink_time=float(t_fast), fast_sink_depth=depth_fast, creep_depth=float(creep),
               creep_rate=float(creep / (t_final - t_fast)) if t_final > t_fast else nan)
    return out


def sink_time(t, h, freq, **kw):
    """Settle time of the depth (s): :func:`settle_time` with the depth band defaults."""
    kw.setdefault("abs_band", DEPTH_ABS_BAND)
    return settle_time(t, h, freq, **kw)


def tilt_time(t, theta, freq, **kw):
    """Settle time of the tilt (s): :func:`settle_time` with the tilt band defaults (degree)."""
    kw.setdefault("abs_band", TILT_ABS_BAND)
    return settle_time(t, theta, freq, **kw)


def sink_time_cyclic(t, h, freq, **kw):
    """Paper's cyclic-onset time of the depth (s): :func:`cyclic_time`, depth defaults."""
    kw.setdefault("abs_tol", DEPTH_ABS_TOL)
    return cyclic_time(t, h, freq, **kw)


def tilt_time_cyclic(t, theta, freq, **kw):
    """Paper's cyclic-onset time of the tilt (s): :func:`cyclic_time`, tilt defaults (degree)."""
    kw.setdefault("abs_tol", TILT_ABS_TOL)
    return cyclic_time(t, theta, freq, **kw)
