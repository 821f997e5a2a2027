"""The regime of one run: at rest, sinks upright, tilts, or topples.

One rule, applied in this order (thresholds below):

1. **at rest** if the immersion gained after the start-up stays below the
   depth floor and the raw tilt never reaches :data:`TILT_DEG`;
2. **topples** if the largest raw tilt exceeds :data:`TOPPLE_DEG`: the body
   left its face (a square that rolled onto its next face has a folded tilt
   near 0, but it toppled);
3. **tilts** if the final folded tilt exceeds :data:`TILT_DEG`;
4. **sinks upright** otherwise.

The folded tilt is that of :mod:`results_schema.tilt`.  A run "tilted" (for
the fraction of seeds that tilt) is one that tilts or topples.
"""

import numpy as np

#: Folded tilt (degree) above which a run tilts; the raw tilt a run at rest never reaches.
TILT_DEG = 10.0
#: Raw tilt (degree) beyond which the body has left its face: it toppled.
TOPPLE_DEG = 45.0
#: The regimes, in the order of the rule.
REGIMES = ("at rest", "topples", "tilts", "sinks upright")
#: The regimes that count as tilted.
TILTED = ("topples", "tilts")

#: The rule as text, for the ``criterion`` attribute and the report.
CRITERION = ("'at rest' if the immersion gained after the start-up (the centre's sinking after the start-up "
             "when the study records no immersion) < depth_floor and max_tilt_raw < %g degree; else 'topples' "
             "if max_tilt_raw > %g degree (the body left its face); else 'tilts' if final_tilt_folded > %g "
             "degree; else 'sinks upright'; '' for a run left out or without a tilt"
             % (TILT_DEG, TOPPLE_DEG, TILT_DEG))


def regime(gain, depth_floor, max_tilt_raw, final_tilt_folded):
    """The regime of one run by the rule of the module docstring.

    Parameters
    ----------
    gain : float
        Immersion gained after the start-up (m); NaN if unknown.
    depth_floor : float
        The depth floor (m) the gain must reach to count as sinking.
    max_tilt_raw : float
        Largest raw tilt over the record (degree).
    final_tilt_folded : float
        Final folded tilt (degree).

    Returns
    -------
    str
        One of :data:`REGIMES`, or ``""`` if the tilts are NaN, or if the run
        neither tilts nor topples and the gain is NaN (at rest and sinking
        upright cannot be told apart).
    """
    if not (np.isfinite(max_tilt_raw) and np.isfinite(final_tilt_folded)):
        return ""
    if np.isfinite(gain) and gain < depth_floor and max_tilt_raw < TILT_DEG:
        return "at rest"
    if max_tilt_raw > TOPPLE_DEG:
        return "topples"
    if final_tilt_folded > TILT_DEG:
        return "tilts"
    if not np.isfinite(gain):
        return ""
    return "sinks upright"


def is_tilted(name):
    """True for a regime that counts as tilted (tilts or topples)."""
    return name in TILTED
