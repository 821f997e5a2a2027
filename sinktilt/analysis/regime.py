"""The regime of one run: at rest, sinks upright, tilts, or topples.

One rule, applied in this order (thresholds below), on the rotation the
shaking gave the body (the angle its axis turned since the start of the
shaking, :func:`results_schema.tilt.rotation_since_start`), not on its tilt
from the vertical: a body that rests leaning (a single foot leans about
14 degree) and keeps that lean sinks upright.

1. **at rest** if the immersion gained after the start-up stays below the
   depth floor and the rotation never reaches :data:`TILT_DEG`;
2. **topples** if the largest rotation exceeds :data:`TOPPLE_DEG`: the body
   left its face (a square that rolled onto its next face has a folded
   rotation near 0, but it toppled);
3. **tilts** if the final folded rotation exceeds :data:`TILT_DEG`;
4. **sinks upright** otherwise.

For a body that starts upright (the paper's two intruders) the rotation is
its raw tilt and the folded rotation its folded tilt, to within the start's
tilt (at most about 1 degree).  The folding is that of
:mod:`results_schema.tilt`.  A run "tilted" (for the fraction of seeds that
tilt) is one that tilts or topples.

:data:`TOPPLE_DEG` is the brief's 45 degree for every shape.  A body's own
overturn angle, atan(W / 2 z_c) (63 degree for a flat H/W = 0.5 block, 45
for the square, 27 for H/W = 2), is the other measure;
:mod:`sinktilt.analysis.regime_map` reports the runs past it too.
"""

import numpy as np

#: Folded rotation (degree) above which a run tilts; the rotation a run at rest never reaches.
TILT_DEG = 10.0
#: Rotation since the start (degree) beyond which the body has left its face: it toppled.
TOPPLE_DEG = 45.0
#: The paper's experiment: its flat cylinder sinks "upright", within this many degrees of vertical; the
#: campaigns that ask why the DEM does not report it beside :data:`TILT_DEG`.
EXPERIMENT_UPRIGHT_DEG = 5.0
#: The regimes' names, as the summary's ``regime`` stores them: the only place they are spelled
#: (tests/test_one_owner.py); every other module compares with these.
AT_REST = "at rest"
TOPPLES = "topples"
TILTS = "tilts"
SINKS_UPRIGHT = "sinks upright"
#: The regimes, in the order of the rule.
REGIMES = (AT_REST, TOPPLES, TILTS, SINKS_UPRIGHT)
#: The regimes that count as tilted.
TILTED = (TOPPLES, TILTS)

#: The rule as text, for the ``criterion`` attribute and the report.
CRITERION = ("'at rest' if the immersion gained after the start-up (the centre's sinking after the start-up "
             "when the study records no immersion) < depth_floor and max_rotation < %g degree; else 'topples' "
             "if max_rotation > %g degree (the body left its face); else 'tilts' if final_rotation_folded > %g "
             "degree; else 'sinks upright'; the rotation is the angle the axis turned since the start of the "
             "shaking (the raw tilt for a study without tilt_azimuth); '' for a run left out or without a tilt"
             % (TILT_DEG, TOPPLE_DEG, TILT_DEG))


def count(regimes, included, which, axis=-1):
    """(runs in one of the regimes ``which``, runs judged) among ``regimes`` along ``axis`` -- the seeds.

    A run is judged when it is included (``included == 1``) and has a
    regime (not ``""``); the fractions of seeds that tilt or topple, the
    regime map's cells, the figures' counts and the claims all count
    through here.

    Parameters
    ----------
    regimes : array_like of str
    included : array_like of int or bool, or None
        The summary's ``included``, the shape of ``regimes``; None judges
        every run that has a regime (the analysis leaves the regime of a run
        it left out empty, so a list of a summary's regimes needs no mask).
    which : str or sequence of str
        A regime, or several (:data:`TILTED`).
    axis : int
        The axis counted over.

    Returns
    -------
    (k, n) : two ndarrays (ints for 1-D input)
    """
    regimes = np.asarray(regimes).astype(str)
    judged = regimes != ""
    if included is not None:
        judged &= np.asarray(included) == 1
    which = (which,) if isinstance(which, str) else tuple(which)
    return (judged & np.isin(regimes, which)).sum(axis=axis), judged.sum(axis=axis)


def regime(gain, depth_floor, max_rotation, final_rotation_folded):
    """The regime of one run by the rule of the module docstring.

    Parameters
    ----------
    gain : float
        Immersion gained after the start-up (m); NaN if unknown.
    depth_floor : float
        The depth floor (m) the gain must reach to count as sinking.
    max_rotation : float
        Largest rotation since the start over the record (degree).
    final_rotation_folded : float
        Final rotation since the start, folded (degree).

    Returns
    -------
    str
        One of :data:`REGIMES`, or ``""`` if the rotations are NaN, or if the run
        neither tilts nor topples and the gain is NaN (at rest and sinking
        upright cannot be told apart).
    """
    if not (np.isfinite(max_rotation) and np.isfinite(final_rotation_folded)):
        return ""
    if np.isfinite(gain) and gain < depth_floor and max_rotation < TILT_DEG:
        return AT_REST
    if max_rotation > TOPPLE_DEG:
        return TOPPLES
    if final_rotation_folded > TILT_DEG:
        return TILTS
    if not np.isfinite(gain):
        return ""
    return SINKS_UPRIGHT


def is_tilted(name):
    """True for a regime that counts as tilted (tilts or topples)."""
    return name in TILTED
