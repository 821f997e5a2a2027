"""The floating model's margin M derived from the bed's yield instead of fitted (issue 30).

The floating model (:func:`sinktilt.analysis.tilt_onset.predict_floating`)
topples a body where ``6 s (1 - s) (H / W)^2`` exceeds M.  That ratio is
the weight's overturning moment over the buoyancy's righting one for a body
floating free, turning about its centre of flotation, in a fluid that
carries all of its weight (a fluid of density rho / s for a body isodense
with the bed, rho the bed's bulk density).  M is fitted: it takes up what
the ratio leaves out.

Here the same balance is made for the bed as it is, about the middle of the
body's base: the point the DEM bodies turn about, as assumed here and
tested by :mod:`sinktilt.analysis.pivot` (which finds the pivot near the
base, or below it, in the plane's runs): an isodense rectangle W wide and H high (its envelope's total
height; a footed shape's envelope, as the floating model takes it), ``m =
rho W H`` per unit thickness, immersed to ``d = s H`` in a bed of density
rho, turned by a small theta about the middle of its base.

* The weight overturns it by ``m g (H / 2) theta``.
* The bed's buoyancy carries ``s m g`` and rights it by ``s m g (BM_d +
  d / 2) theta``, ``BM_d = W^2 / (12 d)`` the metacentric radius of the
  immersed part: ``m g (W^2 / (12 H) + s^2 H / 2) theta``.  Their ratio,
  :func:`instability` ``F = 6 (H/W)^2 / (1 + 6 s^2 (H/W)^2)``, exceeds 1
  for a square immersed less than ``sqrt(5/6) = 0.91`` of its height:
  without a moment from the bed's yield it topples.
* The rest of the weight, ``(1 - s) m g``, rests on the base.  On a bed at
  bearing failure (a body still sinking) it passes through the pivot and
  rights nothing; on rigid ground it rights up to ``(1 - s) m g W / 2``
  (:func:`rigid_base_moment`), the upper bound.
* **The immersed sides' yield** (:func:`side_moment`): turning, the body
  pushes one side into the bed (Rankine's passive pressure ``K_p rho g z``)
  and draws the other away (active, ``K_a rho g z``), ``K_p = 1 / K_a =
  (1 + sin phi) / (1 - sin phi)``, ``tan phi = mu`` the bed's Coulomb
  friction: ``(K_p - K_a) rho g d^3 / 6`` about the base.  The sides also
  slide along the grains by ``+- (W / 2) theta``, about a grain at 10
  degrees, so their friction (taken as the bed's, ``tan delta = mu``) is
  engaged on both and rights by ``mu (K_p + K_a) rho g (d^2 / 2) (W /
  2)``.  (Rankine's coefficients are a smooth wall's; with wall friction
  Coulomb's K_p is larger, :func:`coulomb_passive`, so this is the lower
  side.)

Yield moments are plastic: they do not vanish as theta goes to 0, so the
margin they give, ``M = 1 + T / (righting per radian x theta)``, depends on
the angle it is asked at.  Here theta is the regime rule's tilt angle, 10
degrees (:data:`THETA`), the rotation at which the map calls a body tilted.
At the map's immersions d is 2-3 grains deep, so a continuum earth
pressure there is an estimate of its order only.

:func:`predict_about_base` is the floating rule with F and the sides'
margin in place of the fitted ratio and M.  :func:`floating_frame_margin`
puts the same side moment in the floating model's own normalisation (over
``m g BM theta``, ``BM = W^2 / (12 s H)``), to set beside the fitted M.
"""

import math

from results_schema import shapes

from .regime import AT_REST, SINKS_UPRIGHT, TILT_DEG, TILTS, TOPPLES

#: the angle (rad) the margins are asked at: the regime rule's tilt threshold
THETA = math.radians(TILT_DEG)


def _envelope(block, depth):
    """(W, H, d, s) of the block's envelope immersed to ``depth`` (clipped to 0..H).

    Raises
    ------
    ValueError
        For an immersion that is not a number (NaN): no regime can be told
        without one.
    """
    if not math.isfinite(float(depth)):
        raise ValueError("depth: %r is not an immersion" % (depth,))
    h = block.total_height
    d = min(h, max(0.0, float(depth)))
    return block.width, h, d, d / h


#: the metacentric radius's divisor of a rectangle, BM = W^2 / (DIVISOR d): the shape table's
_DIVISOR = shapes.METACENTRIC_DIVISOR["rectangle"]


def rankine(mu):
    """(K_p, K_a) of a cohesionless bed of Coulomb friction ``mu`` (tan phi): (1, 1) without friction.

    Parameters
    ----------
    mu : float
        The friction coefficient, at least 0.

    Returns
    -------
    (float, float)
    """
    if not mu >= 0.0:
        raise ValueError("mu: %r is not a friction coefficient (>= 0)" % (mu,))
    sine = math.sin(math.atan(mu))
    passive = (1.0 + sine) / (1.0 - sine)
    return passive, 1.0 / passive


def coulomb_passive(mu, wall_friction):
    """Coulomb's passive coefficient's normal component for a vertical wall and a level bed, ``K_p cos delta``.

    ``K_p = cos^2 phi / (cos delta (1 - sqrt(sin(phi + delta) sin phi / cos delta))^2)``
    with ``tan phi = mu`` and ``tan delta = wall_friction``; Rankine's
    :func:`rankine` passive coefficient at ``wall_friction = 0``.
    """
    phi, delta = math.atan(mu), math.atan(wall_friction)
    root = math.sqrt(math.sin(phi + delta) * math.sin(phi) / math.cos(delta))
    return math.cos(phi) ** 2 / (math.cos(delta) * (1.0 - root) ** 2) * math.cos(delta)


def overturning(block):
    """The weight's overturning moment per radian about the base, over rho g: ``W H (H / 2)`` (m^3)."""
    return block.width * block.total_height * block.total_height / 2.0


def buoyant_righting(block, depth):
    """The bed's buoyancy's righting moment per radian about the base, over rho g: ``W H (W^2 / (12 H) + s^2 H / 2)``."""
    w, h, _, s = _envelope(block, depth)
    return w * h * (w * w / (_DIVISOR * h) + s * s * h / 2.0)


def instability(block, depth):
    """F = overturning over buoyant righting about the base: ``6 (H/W)^2 / (1 + 6 s^2 (H/W)^2)``; above 1 it tips."""
    return overturning(block) / buoyant_righting(block, depth)


def side_moment(block, depth, mu, wall_friction=True):
    """The immersed sides' yield moment about the base, over rho g (m^3 per unit thickness).

    Parameters
    ----------
    block : sinktilt.analysis.tilt_onset.Block
    depth : float
        The immersion (m).
    mu : float
        The bed's Coulomb friction, also taken for the sides' friction.
    wall_friction : bool
        Whether the sides' shear counts (``mu (K_p + K_a) d^2 W / 4``) beside
        the net lateral pressure (``(K_p - K_a) d^3 / 6``).

    Returns
    -------
    float
    """
    w, _, d, _ = _envelope(block, depth)
    passive, active = rankine(mu)
    lateral = (passive - active) * d ** 3 / 6.0
    shear = mu * (passive + active) * d * d / 2.0 * w / 2.0 if wall_friction else 0.0
    return lateral + shear


def rigid_base_moment(block, depth):
    """``(1 - s) W H (W / 2)``: the base's righting moment on rigid ground, over rho g (the upper bound)."""
    w, h, _, s = _envelope(block, depth)
    return (1.0 - s) * w * h * w / 2.0


def base_margin(block, depth, mu, theta=THETA, wall_friction=True):
    """``1 + T_sides / (buoyant_righting theta)``: the margin over F that the sides' yield gives, about the base."""
    return 1.0 + side_moment(block, depth, mu, wall_friction) / (buoyant_righting(block, depth) * theta)


def base_share_needed(block, depth, mu, theta=THETA, wall_friction=True):
    """The share of :func:`rigid_base_moment` the base must give, beside the sides, to hold the body at ``theta``.

    0 where the buoyancy and the sides hold it alone (always when fully
    immersed); above 1 where not even rigid ground would.
    """
    short = (overturning(block) - buoyant_righting(block, depth)) * theta - side_moment(block, depth, mu,
                                                                                        wall_friction)
    # fully immersed (where the base carries nothing) every body is stable on its buoyancy, F = 6k / (1 + 6k) < 1,
    # so nothing is short there and the division below never meets a base without load
    if short <= 0.0:
        return 0.0
    return short / rigid_base_moment(block, depth)


def floating_frame_margin(block, depth, mu, theta=THETA, wall_friction=True):
    """``1 + T_sides / (m g BM theta)``, ``BM = W^2 / (12 s H)``: the sides' margin in the floating model's terms.

    The ratio the fitted M is a margin on (:func:`sinktilt.analysis.tilt_onset.floating_margin`)
    compares moments of a fluid that carries the whole weight; this puts
    the sides' yield moment over that fluid's righting one, to be set beside
    the fitted M.  NaN for a body not immersed.
    """
    w, h, _, s = _envelope(block, depth)
    if s <= 0.0:
        return float("nan")
    return 1.0 + side_moment(block, depth, mu, wall_friction) / (w * h * w * w / (_DIVISOR * s * h) * theta)


def predict_about_base(block, gamma, depth, mu, gamma_slide, theta=THETA, wall_friction=True, **_):
    """The regime by the balance about the base with the sides' yield, and no parameter fitted.

    The floating rule (:func:`sinktilt.analysis.tilt_onset.predict_floating`:
    at rest below Γ_s; topples where unstable beyond the margin; else a
    footed body tilts and a flat one sinks upright) with :func:`instability`
    for its ratio and :func:`base_margin` for its margin; the base gives
    no moment (a bed at bearing failure).
    """
    if gamma < gamma_slide:
        return AT_REST
    if instability(block, depth) > base_margin(block, depth, mu, theta, wall_friction):
        return TOPPLES
    return TILTS if block.footed else SINKS_UPRIGHT
