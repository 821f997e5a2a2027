"""Where a tilting body turns: the height of its pivot, measured from its own trajectory (issue 30).

A rigid body that turns by phi about a point P fixed in it, a distance l
below its centre along its axis, moves its centre sideways by
``l sin phi``: ``x_c = x_P + l sin phi``.  So the slope of the centre's x
over ``sin phi`` (cycle means, so that the walls' oscillation cancels;
Theil-Sen, so that a few jolts do not decide it), taken while the body
turns from upright to the topple angle, is l, and the pivot sits ``h_c - l``
above the body's lowest point, ``h_c`` being the centre's height above it
at the start.  A pivot at the base gives 0, one at the bed's surface the
immersion, one at the centre ``h_c``; a pivot below the base means the body
slides towards its lean as it turns.

It is what :mod:`sinktilt.analysis.yield_margin` takes the moments about.
"""

import numpy as np
from scipy.stats import theilslopes

from .cycles import cycle_means
from .lean import unit_axis
from .regime import TILT_DEG, TOPPLE_DEG

#: the fewest cycle means the slope is taken over
MIN_CYCLES = 4


def signed_lean(tilt_deg, azimuth_deg):
    """The axis' signed angle from vertical in the x-z plane (rad): positive leaning towards +x."""
    x, _, z = unit_axis(tilt_deg, azimuth_deg)
    return np.arctan2(x, z)


def pivot_height(t, freq, center_x, center_z, base_z, tilt_deg, azimuth_deg):
    """The height of the pivot above the body's lowest point (m), from the start to the topple angle.

    Parameters
    ----------
    t : array_like
        Time (s).
    freq : float
        Shaking frequency (Hz).
    center_x, center_z, base_z : array_like
        The centre's x and z and the lowest point's z (m).
    tilt_deg, azimuth_deg : array_like
        The axis' raw tilt and azimuth (degree).

    Returns
    -------
    (float, float, str)
        The pivot's height (m), the centre's height above the lowest point
        at the start (m), and why the first is NaN ("" if measured): a body
        that never turned :data:`sinktilt.analysis.regime.TILT_DEG` from its
        start, or turned past :data:`sinktilt.analysis.regime.TOPPLE_DEG`
        within :data:`MIN_CYCLES` cycles.
    """
    nan = float("nan")
    lean = signed_lean(tilt_deg, azimuth_deg)
    _, lean_mean, _ = cycle_means(t, lean, freq)
    _, x_mean, _ = cycle_means(t, center_x, freq)
    centre = np.asarray(center_z, float) - np.asarray(base_z, float)
    h_c = float(centre[np.flatnonzero(np.isfinite(centre))[0]]) if np.isfinite(centre).any() else nan
    ok = np.isfinite(lean_mean) & np.isfinite(x_mean)
    lean_mean, x_mean = lean_mean[ok], x_mean[ok]
    if not lean_mean.size:
        return nan, h_c, "no whole cycle with a tilt and a centre"
    turned = np.abs(lean_mean - lean_mean[0])
    if not turned.max() >= np.radians(TILT_DEG):
        return nan, h_c, "never turned %g degree" % TILT_DEG
    past = np.flatnonzero(turned > np.radians(TOPPLE_DEG))
    end = int(past[0]) if past.size else lean_mean.size
    if end < MIN_CYCLES:
        return nan, h_c, "turned past %g degree within %d cycles" % (TOPPLE_DEG, MIN_CYCLES)
    arm = theilslopes(x_mean[:end], np.sin(lean_mean[:end]))[0]
    return float(h_c - arm), h_c, ""
