"""Where a tilting body turns: the height of its pivot, measured from its own trajectory (issue 30).

A rigid body that turns by phi about a point P fixed in it, a distance l
below its centre along its axis, moves its centre sideways by
``l sin phi``: ``x_c = x_P + l sin phi``.  A body also drifts sideways in
the bed whether it turns or not (on the regime map, the bodies that never
turned still moved by a tenth of their centre's height), so the fit takes
a drift with it: the least squares of the centre's cycle-mean x on
``sin phi`` (the axis' x component) and on time, ``x_c = x_0 + l sin phi
+ v t``.  It stops where
the turn does, at the first cycle where the body's turn from its start
comes within a degree of its largest value, or passes the topple angle, so that a body that tilts
and then only drifts does not count its drift as turning.  The pivot sits
``h_c - l`` above the body's lowest point, ``h_c`` being the centre's
height above it at the start: a pivot at the base gives 0, one at the
bed's surface the immersion, one at the centre ``h_c``.

What it cannot tell: a turn about a point off the axis (the edge of the
base, say) from one about a point on it, and a drift that keeps pace with
the turn from a lower pivot; a turn at so steady a rate that it is a line
in time (|r| > :data:`MAX_CORRELATION`) gets no pivot, and a reason.  It
reads the turn in the x-z plane: a body of the plane, or a 3D body that
leans along the shaking.

It tests the axis :mod:`sinktilt.analysis.yield_margin` takes the moments about.
"""

import numpy as np

from .cycles import cycle_means
from .lean import unit_axis
from .regime import TILT_DEG, TOPPLE_DEG

#: the fewest cycle means the fit is taken over (three constants)
MIN_CYCLES = 4
#: a turn has ended where it first comes this close to its largest value (degree)
END_TOLERANCE_DEG = 1.0
#: above this correlation of the turn with time the fit cannot separate the pivot from the drift
MAX_CORRELATION = 0.99


def pivot_height(t, freq, center_x, center_z, base_z, tilt_deg, azimuth_deg):
    """The height of the pivot above the body's lowest point (m), over the body's turn (see the module).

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
        start, or whose turn ended (at its largest, or past
        :data:`sinktilt.analysis.regime.TOPPLE_DEG`) within
        :data:`MIN_CYCLES` cycles, or was too steady (:data:`MAX_CORRELATION`).
    """
    nan = float("nan")
    axis_x, _, axis_z = unit_axis(tilt_deg, azimuth_deg)
    lean = np.arctan2(axis_x, axis_z)                       # signed: positive leaning towards +x
    mid, lean_mean, _ = cycle_means(t, lean, freq)
    # the axis' x component is sin(lean) sample by sample: its cycle mean is what x_c's is linear in
    _, sine_mean, _ = cycle_means(t, axis_x, freq)
    _, x_mean, _ = cycle_means(t, center_x, freq)
    centre = np.asarray(center_z, float) - np.asarray(base_z, float)
    h_c = float(centre[np.flatnonzero(np.isfinite(centre))[0]]) if np.isfinite(centre).any() else nan
    ok = np.isfinite(lean_mean) & np.isfinite(x_mean) & np.isfinite(sine_mean)
    lean_mean, sine_mean, x_mean = lean_mean[ok], sine_mean[ok], x_mean[ok]
    if not lean_mean.size:
        return nan, h_c, "no whole cycle with a tilt and a centre"
    turned = np.abs(lean_mean - lean_mean[0])
    if not turned.max() >= np.radians(TILT_DEG):
        return nan, h_c, "never turned %g degree" % TILT_DEG
    # the turn ends where it first comes within END_TOLERANCE_DEG of its largest value (a body at rest
    # after its turn still rocks a little), or with the last whole cycle before it first passed the topple angle
    largest = np.flatnonzero(turned >= turned.max() - np.radians(END_TOLERANCE_DEG))
    end = int(largest[0]) + 1
    raw = np.abs(lean - lean[np.flatnonzero(np.isfinite(lean))[0]])
    past = np.flatnonzero(raw > np.radians(TOPPLE_DEG))
    if past.size:
        end = min(end, int(np.sum(mid[ok] + 0.5 / freq <= np.asarray(t, float)[past[0]] + 1e-9)))
    if end < MIN_CYCLES:
        return nan, h_c, "its turn ended (at its largest, or past %g degree) within %d cycles" % (TOPPLE_DEG,
                                                                                                   MIN_CYCLES)
    mid = mid[ok][:end]
    # a turn at a steady rate is a straight line in time: a pivot and a drift cannot be told apart then
    if abs(np.corrcoef(sine_mean[:end], mid)[0, 1]) > MAX_CORRELATION:
        return nan, h_c, "its turn was too steady to tell a pivot from a drift (sin lean against time: |r| > %g)" \
            % MAX_CORRELATION
    design = np.column_stack([np.ones(end), sine_mean[:end], mid])
    arm = float(np.linalg.lstsq(design, x_mean[:end], rcond=None)[0][1])
    return float(h_c - arm), h_c, ""
