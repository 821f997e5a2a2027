"""When does a body tilt or topple instead of sinking upright?  A Coulomb and torque model of the boundaries.

The paper's argument (../shared/physics.md), made a model of the 2D block of
the regime map as a referee's review of the first version asked
(docs/regime.md): width W, height H, feet h_l (left, the deeper) and h_r
deep under its corners, isodense, its centre of mass z_c above the bottom
of its base, immersed to a depth d below the surface (measured: the run's
final immersion).

1. **At rest below the sliding threshold.**  Below Γ_s (the bed's sliding
   onset; Coulomb: Γ_s = μ_eff) the bed moves with the walls: nothing
   sinks or tilts.
2. **A footed body tilts from Γ_s on** (no free parameter): once the layer
   slides, the load on its small footings exceeds their bearing capacity
   (two 0.2 W feet carry about 1/12 of a W-wide raft's), the loaded foot
   punches in and the body ratchets over.  A flat base spreads its load.
3. **Toppling: the drive against the restoring moment** about the base's
   downstream edge.  The fluid layer (density φ ρ_b, the one free
   parameter, 0 < φ <= 1) carries the share 1 - λ of the weight, λ = 1 - φ
   V_d / V (V_d the immersed volume), and pushes the immersed part along at
   its own acceleration Γ_f g = min(Γ, Γ_s) g at the buoyancy centre z_b;
   the base carries λ m g at the edge.  Moments about the edge::

       Γ m g z_c  >  λ m g W / 2 + (1 - λ) Γ_f m g z_b
       Γ_topple = [λ W / 2 + (1 - λ) Γ_f z_b] / z_c

   Friction at the base acts through the pivot (no moment).  A flat base
   passes on at most μ_b of the support: it slides under the body, and so
   cannot topple it, unless Γ_topple <= μ_b.
4. **A diagnostic without parameters**: an isodense block floating with
   immersed fraction s is unstable when (W / H_tot)^2 < 6 s (1 - s).

The **floating model** (:func:`predict_floating`) makes that diagnostic a
criterion, with its own one parameter instead of φ: above Γ_s a body
topples when 6 s (1 - s) (H_tot / W)^2 exceeds a margin M (M = 1 in a fluid
without yield); M is an empirical margin for what the free-floating
criterion leaves out (the base's support, the layer's yield, a footed
centre of mass above the envelope's middle).

The predicted regime (:func:`predict`) is then: at rest below Γ_s; topples
above Γ_topple (a flat base only if it grips); tilts if footed; else sinks
upright.  :func:`fit_phi` fits φ on part of a map (by the binomial
likelihood of the seeds' regimes) and :func:`score` tests it on the rest.
What it leaves out, and where it should fail: an uneven foundation's own
torque, the random walk of a tilt (a threshold, not a rate), a body whose
base reaches the floor, and the lift of the flow past a tall body.
"""

import math

import numpy as np

from results_schema import intruder_geometry, shapes

# the model predicts the regimes the DEM runs are judged by: one spelling, the regime module's
from .regime import AT_REST, SINKS_UPRIGHT, TILTED, TILTS, TOPPLES

#: φ values scanned by :func:`fit_phi`
PHI_GRID = np.round(np.arange(0.02, 1.0001, 0.01), 6)
#: margins of :func:`predict_floating` scanned by :func:`fit` (1: the free-floating criterion itself)
MARGIN_GRID = np.round(np.arange(1.0, 8.0001, 0.01), 6)


class Block(object):
    """The mechanical data of one 2D intruder shape (lengths in m, z from the bottom of its base).

    Parameters
    ----------
    width, height : float
        W and H (feet not counted).
    feet : (int, int)
        Depths of the left and right feet in members (0: none); the left
        one is the deeper (as the run script builds them).
    member : float
        Member diameter (the grain diameter).
    foot_width : int
        Width of a foot in members.
    """

    def __init__(self, width, height, feet=(0, 0), member=0.004, foot_width=2):
        self.width, self.height = float(width), float(height)
        left, right = int(feet[0]), int(feet[1])
        if right > left:
            left, right = right, left
        self.feet = (left, right)
        self.member = float(member)
        self.foot_width = foot_width * self.member
        ring = left > 0
        shape = intruder_geometry.square(
            self.width, self.height, self.member, self.member / 2.0, ring=ring,
            ring_height_ratio=(left * self.member / self.height) if ring else 0.2,
            ring_thickness_ratio=foot_width * self.member / self.width,
            right_foot_ratio=(right / float(left)) if ring else 1.0)
        self.volume = shape.volume / self.member          # per unit thickness (m^2)
        self.z_com = float(shape.com[2] - shape.bottom)
        self.base = left * self.member                    # the body's flat bottom above the feet's
        self.total_height = self.base + self.height

    @property
    def overturn_angle(self):
        """The rotation (degree) that brings its centre of mass over the edge of its base: atan(W / 2 z_c).

        63 degree for a flat H/W = 0.5 block, 45 for the square, 27 for H/W =
        2; the single foot is taken about the same edges (its centre of mass
        sits off the middle by less than a member).
        """
        return math.degrees(math.atan2(self.width / 2.0, self.z_com))

    @property
    def footed(self):
        """Whether it stands on feet."""
        return self.feet[0] > 0

    def boxes(self):
        """The envelope as (x0, x1, z0, z1) boxes, z from the bottom of the deepest foot."""
        w, fw, d = self.width, self.foot_width, self.member
        out = [(-w / 2, w / 2, self.base, self.base + self.height)]
        left, right = self.feet
        if left:
            out.append((-w / 2, -w / 2 + fw, self.base - left * d, self.base))
        if right:
            out.append((w / 2 - fw, w / 2, self.base - right * d, self.base))
        return out

    def immersed(self, depth):
        """(area, centroid height z_b) of the envelope below ``depth`` (per unit thickness)."""
        area, moment = 0.0, 0.0
        for x0, x1, z0, z1 in self.boxes():
            top = min(z1, depth)
            if top > z0:
                a = (x1 - x0) * (top - z0)
                area += a
                moment += a * 0.5 * (z0 + top)
        return area, (moment / area if area else 0.0)


def support_share(block, depth, phi):
    """λ = 1 - φ V_d / V: the share of the weight the base still carries (0..1)."""
    immersed, _ = block.immersed(depth)
    return float(np.clip(1.0 - phi * immersed / block.volume, 0.0, 1.0))


def gamma_topple(block, depth, phi, gamma_slide, gamma=None):
    """Γ_topple of ``block`` immersed to ``depth`` (m), with the fluid layer's density φ.

    ``gamma`` (default: above Γ_s) sets the fluid's acceleration min(Γ, Γ_s).
    """
    lam = support_share(block, depth, phi)
    _, z_b = block.immersed(depth)
    fluid = gamma_slide if gamma is None else min(gamma, gamma_slide)
    return (lam * block.width / 2.0 + (1.0 - lam) * fluid * z_b) / block.z_com


def floating_unstable(block, depth):
    """Whether the block, floating immersed to ``depth``, is unstable ((W/H)^2 < 6 s (1 - s)): its margin above 1."""
    return floating_margin(block, depth) > 1.0


def floating_margin(block, depth):
    """6 s (1 - s) (H_tot / W)^2 of the block immersed to ``depth``: above 1 it floats unstable.

    For a rectangle W wide and H_tot high floating immersed to s H_tot,
    this is (z_G - z_B) / BM: the height of its centre of mass above its
    centre of buoyancy over its metacentric radius BM = W^2 / (12 s H_tot).
    In a small rotation θ the first gives the weight an overturning
    moment m g (z_G - z_B) θ, the second the buoyancy a righting one
    m g BM θ.  Footed shapes are taken as their envelope's rectangle
    (:func:`results_schema.shapes.floating_margin` of a ``"rectangle"``).
    """
    return shapes.floating_margin("rectangle", block.total_height, block.width, depth)


def cylinder_floating_margin(height, diameter, depth):
    """8 s (1 - s) (H / D)^2: :func:`floating_margin` for an upright cylinder in 3D.

    The metacentric radius of a disc's cross-section, BM = (π D^4 / 64) /
    (π D^2 s H / 4) = D^2 / (16 s H), in place of the rectangle's
    W^2 / (12 s H): at the same H / W a cylinder's margin is 4/3 a
    rectangle's (H = D, half immersed: 2 against 1.5).  It carries the map's
    margin M, fitted in the plane, to the 3D campaign (docs/validation.md 7c).
    (:func:`results_schema.shapes.floating_margin` of a ``"disc"``.)
    """
    return shapes.floating_margin("disc", height, diameter, depth)


def predict_floating(block, gamma, depth, margin, gamma_slide, **_):
    """The regime by the floating model: the bed slid, and the block topples where it floats unstable by ``margin``.

    The second model of the map (docs/regime.md), the floating-stability
    diagnostic made a criterion with one free parameter: a body sunk into
    the sliding layer topples when :func:`floating_margin` exceeds
    ``margin``, an empirical margin over a fluid's neutral stability
    (margin = 1: the free-floating criterion, with the measured immersed
    fraction in place of the density ratio).  Below
    Γ_s it is at rest; else a footed body tilts (step 2 of :func:`predict`)
    and a flat one sinks upright.
    """
    if gamma < gamma_slide:
        return AT_REST
    if floating_margin(block, depth) > margin:
        return TOPPLES
    return TILTS if block.footed else SINKS_UPRIGHT


def predict(block, gamma, depth, phi, gamma_slide, mu_base=0.3):
    """The model's regime of ``block`` at ``gamma``, immersed to ``depth`` (one of the four)."""
    if gamma < gamma_slide:
        return AT_REST
    onset = gamma_topple(block, depth, phi, gamma_slide, gamma)
    if gamma >= onset and (block.footed or onset <= mu_base):
        return TOPPLES
    return TILTS if block.footed else SINKS_UPRIGHT


def _probabilities(regime):
    """The model's (P tilted, P toppled) of a predicted regime, kept off 0 and 1 for the likelihood."""
    eps = 0.02
    tilted = 1.0 - eps if regime in TILTED else eps
    toppled = 1.0 - eps if regime == TOPPLES else eps
    return tilted, toppled


def case_loss(case, value, gamma_slide, predictor=None, **kw):
    """(negative log-likelihood, right on tilted, right on toppled) of one case under the parameter ``value``.

    The case's seeds are binomial draws of the model's (P tilted, P
    toppled) of its predicted regime (:func:`_probabilities`).
    """
    block, gamma, depth, n, k_tilt, k_top = case
    regime = (predictor or predict)(block, gamma, depth, value, gamma_slide, **kw)
    logs = np.array(_log_probabilities(regime), dtype=float).reshape(4, 1, 1)
    loss = float(_losses(logs, np.array([n]), np.array([k_tilt]), np.array([k_top]))[0, 0])
    return (loss, (regime in TILTED) == (k_tilt > n / 2.0), (regime == TOPPLES) == (k_top > n / 2.0))


def _log_probabilities(regime):
    """(log P tilted, log P not, log P toppled, log P not) of a predicted regime (:func:`_probabilities`)."""
    p_tilt, p_top = _probabilities(regime)
    return math.log(p_tilt), math.log(1 - p_tilt), math.log(p_top), math.log(1 - p_top)


def score(cases, phi, gamma_slide, predictor=None, **kw):
    """How well φ predicts ``cases``: (negative log-likelihood per case, share right on tilted, share right on toppled).

    ``predictor`` is the model (default :func:`predict`; or
    :func:`predict_floating`, whose parameter is then its margin).

    A case is right on tilted when the model says tilts or topples exactly
    where most of its seeds tilted, and right on toppled when it says
    topples exactly where most of them toppled.  φ moves only the topple
    boundary (and a flat base's, through μ_b), so the second share is the
    one that tests it; the first is mostly the parameter-free step 2.

    Parameters
    ----------
    cases : list of (Block, gamma, depth, seeds, tilted, toppled)
        The DEM map: per shape and Γ the immersion (m) the model takes,
        the seeds judged, and how many tilted (tilts or topples) and
        toppled.
    """
    if not cases:
        return math.nan, math.nan, math.nan
    each = np.array([case_loss(c, phi, gamma_slide, predictor=predictor, **kw) for c in cases], dtype=float)
    return tuple(float(v) for v in each.mean(axis=0))


def log_probabilities(cases, gamma_slide, grid, predictor=None, **kw):
    """log P(tilted), log P(not), log P(toppled), log P(not) of each case at each value of ``grid``: (4, cases, grid)."""
    predictor = predictor or predict
    logs = [[_log_probabilities(predictor(b, g, d, value, gamma_slide, **kw)) for value in grid]
            for b, g, d, _, _, _ in cases]
    return np.array(logs, dtype=float).reshape(len(cases), len(grid), 4).transpose(2, 0, 1)


def _losses(logs, n, tilted, toppled):
    """The negative log-likelihoods of the counts (``n``, ``tilted``, ``toppled``: per case, or draws x cases)
    under :func:`log_probabilities` ``logs``: per case and value (cases, grid), or per draw and value."""
    if np.ndim(tilted) == 1:
        return -(tilted[:, None] * logs[0] + (n - tilted)[:, None] * logs[1]
                 + toppled[:, None] * logs[2] + (n - toppled)[:, None] * logs[3])
    return -(tilted @ logs[0] + (n - tilted) @ logs[1] + toppled @ logs[2] + (n - toppled) @ logs[3])


def loss_matrix(cases, gamma_slide, grid, predictor=None, **kw):
    """Each case's negative log-likelihood at each value of ``grid``: an array (cases, grid)."""
    counts = np.array([c[3:6] for c in cases], dtype=float).reshape(len(cases), 3)
    return _losses(log_probabilities(cases, gamma_slide, grid, predictor, **kw), counts[:, 0], counts[:, 1],
                   counts[:, 2])


def _best(losses, grid):
    """(value, interval, loss) of the lowest of ``losses`` over ``grid``: the middle of the interval of values as likely."""
    best = np.flatnonzero(losses <= losses.min() + 1e-9)
    pick = best[len(best) // 2]
    return float(grid[pick]), (float(grid[best[0]]), float(grid[best[-1]])), float(losses[pick])


def fit(cases, gamma_slide, grid=PHI_GRID, predictor=None, **kw):
    """A model's one parameter by maximum likelihood on ``cases``, with the interval of values as likely.

    Parameters
    ----------
    cases : list
        As :func:`score` takes them.
    grid : array
        The values scanned (:data:`PHI_GRID` for φ, :data:`MARGIN_GRID`
        for the floating margin).
    predictor : callable, optional
        The model (default :func:`predict`).

    Returns
    -------
    (float, (float, float), float)
        The value (the middle of the best interval), the interval, and the
        loss.  A step-function model only brackets its parameter: the
        interval is the answer, the middle a convention.
    """
    return _best(loss_matrix(cases, gamma_slide, grid, predictor=predictor, **kw).mean(axis=0), grid)


def bootstrap(cases, gamma_slide, grid=PHI_GRID, predictor=None, draws=1000, level=0.95, seed=0, **kw):
    """The parameter's bootstrap interval, the seeds of each cell drawn again.

    The interval of values as likely as the best (:func:`fit`) says how
    sharply the cells' majorities bracket the parameter; this one says how
    far the bracket would move with other seeds.  The cells are the
    design (shape and Γ), so they stay; each cell's seeds are drawn again
    with replacement from its own outcomes (toppled, tilted only, not
    tilted), and the parameter refitted.  A step model brackets the
    parameter in each draw too, so the interval spans the draws' brackets:
    from the lower percentile of their lower ends to the upper percentile
    of their upper ends.  A cell whose seeds all agree draws the same
    every time: with 2-3 seeds a cell the interval is a lower bound on the
    uncertainty.  Where a draw's bracket reaches the grid's edge, the
    interval does too: the parameter is not bounded on that side, and the
    edge is the grid's, not the data's.

    Returns
    -------
    (float, float, float)
        The ``level`` interval and the share of draws whose bracket reaches
        an edge of ``grid``.
    """
    if not cases:
        return math.nan, math.nan, math.nan
    logs = log_probabilities(cases, gamma_slide, grid, predictor, **kw)
    rng = np.random.default_rng(seed)
    n = np.array([c[3] for c in cases])
    outcomes = np.array([(c[5], c[4] - c[5], c[3] - c[4]) for c in cases], float) / np.maximum(n, 1)[:, None]
    drawn = np.array([rng.multinomial(k, p, size=draws) for k, p in zip(n, outcomes)])   # (cases, draws, 3)
    toppled, tilted = drawn[:, :, 0].T, drawn[:, :, 0].T + drawn[:, :, 1].T              # (draws, cases)
    losses = _losses(logs, n, tilted, toppled)
    ends = np.array([_best(loss, grid)[1] for loss in losses])
    tail = 100 * (1 - level) / 2
    edge = np.mean((ends[:, 0] <= grid[0]) | (ends[:, 1] >= grid[-1]))
    return (float(np.percentile(ends[:, 0], tail, method="inverted_cdf")),
            float(np.percentile(ends[:, 1], 100 - tail, method="inverted_cdf")), float(edge))


def fit_phi(cases, gamma_slide, grid=PHI_GRID, **kw):
    """φ of :func:`predict` by :func:`fit`: (φ, its interval, the loss)."""
    return fit(cases, gamma_slide, grid=grid, predictor=predict, **kw)


#: the map's models: name -> (predictor, the grid its one parameter is fitted on, the parameter's symbol)
MODELS = {
    "coulomb": (predict, PHI_GRID, "φ"),
    "floating": (predict_floating, MARGIN_GRID, "M"),
}
