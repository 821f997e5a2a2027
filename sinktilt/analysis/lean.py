"""The lean of an intruder: its axis averaged over whole shaking cycles.

In 3D a flat cylinder rocks in the shaking plane within every cycle (by
10-20 deg at Gamma 0.6 in ``validation/3d-wide``), so its largest rotation
R stays above a 10 deg threshold even when it never leans.  The mean of the
unit axis over a whole cycle cancels a symmetric rocking and keeps the
slow lean: L, the angle of that mean axis from vertical (issue 26, test 3,
``validation/side-walls/hypotheses.md``).

The cycle means are :func:`sinktilt.analysis.cycles.cycle_means` of the
axis' three components, the exact time averages of the sampled series.
"""

import math

import numpy as np
from scipy.stats import theilslopes

from sinktilt.analysis.cycles import cycle_means

#: slack on the cycles' ends (s), far below any record interval
_EDGE = 1e-9


def unit_axis(tilt_deg, azimuth_deg):
    """The unit axes with these tilts from vertical and azimuths (deg): (x, y, z) arrays."""
    t, a = np.radians(np.asarray(tilt_deg, float)), np.radians(np.asarray(azimuth_deg, float))
    return np.sin(t) * np.cos(a), np.sin(t) * np.sin(a), np.cos(t)


def lean(axis):
    """(angle from vertical, its x component, its y component) of an axis, deg.

    Parameters
    ----------
    axis : sequence of 3 floats
        An axis (x, y, z), of any length.

    Returns
    -------
    tuple of 3 floats
        The angle from vertical, and the axis' angles from vertical
        projected on the x-z plane (the shaking plane) and on the y-z plane
        (towards the y walls), signed, deg.
    """
    x, y, z = axis
    return (math.degrees(math.atan2(math.hypot(x, y), z)), math.degrees(math.atan2(x, z)),
            math.degrees(math.atan2(y, z)))


def cycle_leans(time, tilt_deg, azimuth_deg, freq):
    """The lean of the cycle-mean axis over every whole cycle of a record.

    Parameters
    ----------
    time : array_like
        Times since the shaking started (s).
    tilt_deg, azimuth_deg : array_like
        The axis' tilt from vertical and its azimuth (deg) on ``time``;
        NaN samples are skipped.
    freq : float
        Shaking frequency (Hz).

    Returns
    -------
    ends : numpy.ndarray
        End time of each whole cycle whose mean is defined (s).
    leans : list of tuple
        :func:`lean` of each such cycle's mean axis.
    """
    time = np.asarray(time, float)
    ok = np.isfinite(time) & np.isfinite(tilt_deg) & np.isfinite(azimuth_deg)
    time, tilt_deg, azimuth_deg = time[ok], np.asarray(tilt_deg, float)[ok], np.asarray(azimuth_deg, float)[ok]
    if time.size < 2:
        return np.array([]), []
    means = [cycle_means(time, component, freq)[:2] for component in unit_axis(tilt_deg, azimuth_deg)]
    mids = means[0][0]
    axes = np.column_stack([m for _, m in means])
    good = np.all(np.isfinite(axes), axis=1)
    return mids[good] + 0.5 / freq, [lean(a) for a in axes[good]]


def last_cycle_lean(time, tilt_deg, azimuth_deg, freq):
    """(L, L_x, L_y), deg: the :func:`lean` of the axis averaged over the record's last whole cycle (NaN without one)."""
    _, leans = cycle_leans(time, tilt_deg, azimuth_deg, freq)
    return leans[-1] if leans else (np.nan, np.nan, np.nan)


def lean_trend(time, tilt_deg, azimuth_deg, freq, window):
    """The Theil-Sen slope (deg/s) of the cycles' L whose cycle ends inside ``window`` (s, s); NaN below 3 cycles."""
    ends, leans = cycle_leans(time, tilt_deg, azimuth_deg, freq)
    inside = (ends > window[0] + _EDGE) & (ends <= window[1] + _EDGE)
    if inside.sum() < 3:
        return np.nan
    return float(theilslopes(np.array([v[0] for v in leans])[inside], ends[inside])[0])


def plane_rotation(tilt_deg, azimuth_deg):
    """The rotation since the start (deg) of a body turning in the x-z plane, unwrapped: it may pass 180.

    The axis' signed angle from vertical in the shaking plane,
    atan2(sin(tilt) cos(azimuth), cos(tilt)), is unwrapped over the record,
    so that a body rolling on past upside down keeps counting instead of
    seeming to turn back (the angle between two axes,
    :func:`results_schema.tilt.rotation_since_start`, stops at 180).

    Parameters
    ----------
    tilt_deg, azimuth_deg : array_like
        The axis' raw tilt from vertical (0-180) and its azimuth (0 or 180 in
        the plane), deg; NaN samples stay NaN.

    Returns
    -------
    numpy.ndarray
        |phi(t) - phi(start)|, deg, from the first finite sample; all NaN
        if none is finite.
    """
    x, _, z = unit_axis(tilt_deg, azimuth_deg)
    phi = np.degrees(np.arctan2(x, z))
    out = np.full(phi.shape, np.nan)
    ok = np.isfinite(phi)
    if ok.any():
        unwrapped = np.unwrap(phi[ok], period=360.0)
        out[ok] = np.abs(unwrapped - unwrapped[0])
    return out
