"""The folded tilt: a body's rotation measured from its nearest face-down orientation.

Plain Python and numpy, importable by YADE's interpreter and the virtual
environment alike.  The raw tilt (the study's ``tilt``, 0..180 degree) is the
angle of the intruder's axis from the vertical.  A body with a symmetry rests
on a face again after turning by its symmetry angle: a square (the quasi-2D
No-ring), or a cylinder of equal diameter and height seen edge-on (the 3D
No-ring), lies flat again after 90 degree.  Its tilt is therefore folded to
the nearest face-down orientation::

    m = tilt mod period
    folded = min(m, period - m)          (0 .. period / 2)

so a square that rolled onto its next face counts as upright (0), not as 90
degree tilted.  A flat-bottomed body whose height differs from its width (a
rectangle, H/W != 1; a cylinder with H != D) only lies on a face like the
one it started on after 180 degree: its period is 180 (the regime map's
bodies; a tall one that fell on its side is tilted by 90, not upright).
The Ring stands on its feet on one face only: no folding, its folded tilt
is its raw tilt.
"""

import numpy as np

from . import shapes

#: Fold period (degree) of each intruder shape, None for a body without a
#: rotational symmetry that puts another face down (no folding): read from
#: the shape table (:data:`results_schema.shapes.SHAPES`), where a new shape
#: states its own.
FOLD_PERIOD = dict((s.name, s.fold_period) for s in shapes.SHAPE_LIST)


#: A body's width and height are "equal" (the square's period) within this relative difference.
SQUARE_TOLERANCE = 1e-6


def fold_period(intruder, aspect=1.0):
    """The fold period (degree) of an intruder shape, None for no folding.

    Parameters
    ----------
    intruder : str
        The intruder label (a name of :data:`results_schema.shapes.SHAPES`).
    aspect : float
        Its height over its width (``intruder_height / intruder_diameter``):
        a 90 degree period (:data:`FOLD_PERIOD`) only holds for 1; any other
        aspect halves the symmetry (180).

    Returns
    -------
    float or None

    Raises
    ------
    results_schema.shapes.UnknownShape
        (a KeyError) For a shape :data:`FOLD_PERIOD` does not list: its
        symmetry must be stated, not guessed.
    """
    period = FOLD_PERIOD[shapes.shape(intruder).name]
    if period == 90.0 and abs(float(aspect) - 1.0) > SQUARE_TOLERANCE:
        return 180.0
    return period


def fold_tilt(tilt_deg, period):
    """Fold a tilt to the nearest face-down orientation.

    Parameters
    ----------
    tilt_deg : float or array_like
        Raw tilt (degree); NaN stays NaN.
    period : float or None
        Symmetry angle of the body (degree), e.g. 90 for a square; None: no
        symmetry, the tilt is returned unchanged.

    Returns
    -------
    float or numpy.ndarray
        ``min(m, period - m)`` with ``m = tilt mod period`` (0 .. period/2);
        a float for a scalar input.
    """
    tilt = np.asarray(tilt_deg, dtype=float)
    if period is None:
        folded = tilt.copy()
    else:
        m = np.mod(tilt, float(period))
        folded = np.minimum(m, float(period) - m)
    return float(folded) if folded.ndim == 0 else folded


def fold_intruder_tilt(tilt_deg, intruder, aspect=1.0):
    """:func:`fold_tilt` with the fold period of ``intruder`` of height/width ``aspect`` (:func:`fold_period`)."""
    return fold_tilt(tilt_deg, fold_period(intruder, aspect))


def axis_vector(tilt_deg, azimuth_deg):
    """Unit vectors (..., 3) of the intruder axis from its tilt and azimuth (degree)."""
    tilt = np.radians(np.asarray(tilt_deg, dtype=float))
    azimuth = np.radians(np.asarray(azimuth_deg, dtype=float))
    return np.stack([np.sin(tilt) * np.cos(azimuth), np.sin(tilt) * np.sin(azimuth), np.cos(tilt)], axis=-1)


def rotation_since_start(tilt_deg, azimuth_deg=None):
    """The angle (degree, 0..180) the intruder's axis has turned since the first recorded sample.

    The tilt from the vertical says how a body stands; the rotation since
    the start says how far the shaking turned it.  They differ for a body
    that rests leaning (a single foot leans about 14 degree before the
    shaking starts): its regime must come from what it gained.

    Parameters
    ----------
    tilt_deg : array_like
        Raw tilt series (degree, 0..180); the start is its first finite sample.
    azimuth_deg : array_like, optional
        Azimuth series (degree).  Without it (a study recorded before it was
        kept) the raw tilt itself is returned: the rotation from the vertical.

    Returns
    -------
    numpy.ndarray
        The angle between the axis at each sample and at the start; NaN where
        the tilt is NaN, all NaN if no sample is finite.
    """
    tilt = np.asarray(tilt_deg, dtype=float)
    if azimuth_deg is None:
        return tilt.copy()
    azimuth = np.asarray(azimuth_deg, dtype=float)
    finite = np.flatnonzero(np.isfinite(tilt) & np.isfinite(azimuth))
    if not finite.size:
        return np.full(tilt.shape, np.nan)
    axes = axis_vector(tilt, np.where(np.isfinite(azimuth), azimuth, 0.0))
    cosine = np.clip(axes @ axes[finite[0]], -1.0, 1.0)
    out = np.degrees(np.arccos(cosine))
    out[~np.isfinite(tilt)] = np.nan
    return out
