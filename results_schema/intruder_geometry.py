"""Intruder geometry: member-sphere positions, envelope volume and inertia.

Pure Python + numpy (no YADE), so it can be checked on its own, and imported
by YADE's interpreter (``yade_scripts/intruder.py`` clumps it) and the
virtual environment (the tilt-onset model, the figures' outlines) alike.
Which builder and options a run's shape takes is
:func:`results_schema.shapes.body`; the builders here know bodies, not
shape names.  Coordinates are relative to the intruder's geometric centre
(the centre of the cylinder or square, the ring not counted), with the
intruder upright (axis along +z).

Shapes
------
- ``noring`` 3D: a flat-bottomed cylinder, diameter D, height H, made of a
  filled square lattice of member spheres (spacing = member diameter) whose
  outer surfaces touch the cylinder envelope.
- ``ring`` 3D: the same with a ring of member spheres under the bottom rim:
  the ring protrudes ``ring_height_ratio * H`` below the bottom and sits at
  the outer edge.
- quasi2d: a W x H square of members in a square arrangement, one layer thick
  (the paper's 10 x 10); ``ring`` adds two feet under the bottom corners,
  each ``round(ring_thickness_ratio*W/d)`` by ``round(ring_height_ratio*H/d)``
  members (the paper's 2 x 2 = 4 particles with ratios 0.2).  An
  asymmetric foundation (``right_foot_ratio`` < 1) makes the right foot
  that fraction of the left one's height, in whole members (0: one foot
  only, on the left, at -x).

Surfaces
--------
A ``rough`` intruder is the member spheres above: grains nest between
members as large as themselves, so its flat base grips the bed as a row of
small feet.  A ``smooth`` one is the same envelope with exact flat faces,
so a grain on them sinks by its contact overlap only:

- 2D: exact boxes, one for the square and one per foot;
- 3D: convex polyhedra (YADE ``Polyhedra``): the cylinder as one right
  prism on a regular polygon whose vertices lie on the cylinder (enough
  sides, :func:`polygon_sides`, that a flat side is at most
  :data:`SINK_TOLERANCE` of the smallest grain inside the round one), and
  the Ring's annular foot as one convex block per side of the polygon.
  One polyhedron gives a grain one contact wherever it touches it, edges
  and corners included; a mesh of YADE ``Facet`` triangles would give two
  on every edge (the base's rim, the seams of the flat faces), i.e. a
  doubled stiffness there.  Polyhedra carry no mass
  (:meth:`IntruderShape.mass_points` carries it).

Both surfaces have the same envelope, hence the same isodense mass, centre
of mass and inertia.
"""

import math

import numpy as np

#: A smooth 3D intruder's polygon is inside the round cylinder by at most this
#: fraction of the smallest grain diameter (the sinking allowed between two
#: members of a smooth base, issue 26)
SINK_TOLERANCE = 1.0 / 50.0
#: ... and has at least this many sides (a multiple of 4: vertices on +-x and
#: +-y, so the prism reaches the cylinder's extent along both)
MIN_SIDES = 24


class IntruderShape(object):
    """Member spheres and envelope of one intruder.

    Attributes
    ----------
    centers : ndarray (n, 3)
        Member centres relative to the geometric centre (m).
    radius : float
        Member radius (m).
    volume : float
        Envelope volume, ring included (m^3).
    com : ndarray (3,)
        Centre of mass of the uniform envelope, relative to the geometric centre (m).
    inertia : ndarray (3, 3)
        Inertia tensor of the uniform envelope per unit mass, about ``com``,
        in the upright frame (m^2; multiply by the mass).
    bottom : float
        Lowest point of the upright intruder, ring included, relative to the
        geometric centre (m, negative).
    boxes : ndarray (m, 2, 3)
        Box members: each row's centre and half-extents, in the upright frame
        (m); empty for an intruder made of spheres alone.
    polyhedra : list of ndarray (k, 3)
        Convex polyhedron members: each one's vertices, in the upright frame
        (m); empty but for a smooth 3D intruder.
    """

    def __init__(self, centers, radius, volume, com, inertia, bottom, boxes=(), polyhedra=()):
        self.centers = np.asarray(centers, dtype=float).reshape(-1, 3)
        self.radius = float(radius)
        self.volume = float(volume)
        self.com = np.asarray(com, dtype=float)
        self.inertia = np.asarray(inertia, dtype=float)
        self.bottom = float(bottom)
        self.boxes = np.asarray(boxes, dtype=float).reshape(-1, 2, 3)
        self.polyhedra = [np.asarray(v, dtype=float).reshape(-1, 3) for v in polyhedra]

    def vertices(self):
        """The vertices of every polyhedron member, upright frame (ndarray (k, 3), m)."""
        if not self.polyhedra:
            return np.zeros((0, 3))
        return np.concatenate(self.polyhedra)

    def mass_points(self):
        """Six points whose equal masses have the envelope's centre of mass and inertia (ndarray (6, 3), m).

        Two points on each principal axis of the envelope's inertia, at
        ``com +- sqrt(3 s_k)`` where ``s_k = (I_1 + I_2 + I_3) / 2 - I_k`` is
        the second moment of the mass along that axis (per unit mass): six
        masses ``m / 6`` there have the envelope's centre, second moments,
        hence inertia tensor, exactly.  YADE computes a clump's centre and
        principal axes from its members' masses, and polyhedra carry none
        (see :class:`intruder.Intruder`).
        """
        values, vectors = np.linalg.eigh(self.inertia)
        second = np.clip(values.sum() / 2.0 - values, 0.0, None)
        points = []
        for k in range(3):
            arm = math.sqrt(3.0 * second[k]) * vectors[:, k]
            points += [self.com + arm, self.com - arm]
        return np.array(points)

    def is_smooth(self):
        """Whether the members are flat-faced (boxes or polyhedra), not spheres."""
        return bool(len(self.boxes) or self.polyhedra)

    def hull_corners(self):
        """The 8 corners of the upright bounding box of a smooth intruder (ndarray (8, 3), m).

        Their convex hull holds every box corner and polyhedron vertex, so in any rigid motion no point of it moves further than
        the furthest of them (a displacement is affine in the position):
        see ``Intruder``'s trackers.
        """
        v = np.concatenate([self.vertices(), self.corners()])
        lo, hi = v.min(axis=0), v.max(axis=0)
        return np.array([(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])

    def corners(self):
        """The corners of every box member, upright frame (ndarray (8 m, 3), m)."""
        signs = np.array([(sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        return (self.boxes[:, None, 0, :] + signs[None, :, :] * self.boxes[:, None, 1, :]).reshape(-1, 3)

    def bounds(self, rot):
        """(lowest, highest) corner of the bounding box of the shape turned by ``rot`` (two ndarrays (3,), m).

        Spheres reach their radius beyond their centres whatever the turn;
        a box or a polyhedron reaches its furthest corner.
        """
        los, his = [], []
        if len(self.centers):
            pts = self.centers.dot(np.asarray(rot).T)
            los.append(pts.min(axis=0) - self.radius)
            his.append(pts.max(axis=0) + self.radius)
        for pts in (self.corners(), self.vertices()):
            if len(pts):
                pts = pts.dot(np.asarray(rot).T)
                los.append(pts.min(axis=0))
                his.append(pts.max(axis=0))
        return np.min(los, axis=0), np.max(his, axis=0)


def _box_inertia(lx, ly, lz):
    """Inertia per unit mass of a uniform box about its centre."""
    return np.diag([(ly ** 2 + lz ** 2) / 12.0, (lx ** 2 + lz ** 2) / 12.0, (lx ** 2 + ly ** 2) / 12.0])


def _shift(inertia_per_mass, offset):
    """Parallel-axis theorem: inertia per unit mass about a point at -offset."""
    offset = np.asarray(offset, dtype=float)
    return inertia_per_mass + (offset.dot(offset) * np.eye(3) - np.outer(offset, offset))


def _combine(parts):
    """Combine (volume, com, inertia_per_mass_about_own_com) parts of equal density."""
    volume = sum(p[0] for p in parts)
    com = sum(p[0] * np.asarray(p[1]) for p in parts) / volume
    inertia = np.zeros((3, 3))
    for v, c, i in parts:
        inertia += (v / volume) * _shift(i, np.asarray(c) - com)
    return volume, com, inertia


def _centered_steps(half_length, step):
    """Evenly spaced positions from -half_length to +half_length, spacing <= step.

    The outermost members then touch the envelope; neighbours overlap a
    little where the length is not a whole number of steps.
    """
    if half_length <= 1e-12:
        return np.array([0.0])
    n = int(math.ceil(2.0 * half_length / step - 1e-9)) + 1
    return np.linspace(-half_length, half_length, n)


def polygon_sides(radius, tolerance, minimum=MIN_SIDES):
    """The fewest sides (a multiple of 4, at least ``minimum``) of a polygon inscribed in a circle of ``radius``
    whose sides are at most ``tolerance`` inside the circle.

    A side's middle is ``radius (1 - cos(pi / n))`` inside the circle.
    """
    n = 4 * int(math.ceil(minimum / 4.0))
    while radius * (1.0 - math.cos(math.pi / n)) > tolerance:
        n += 4
    return n


def _circle(radius, z, sides):
    """The ``sides`` vertices at height z of the regular polygon inscribed in the circle of ``radius``, one on +x."""
    return [(radius * math.cos(2 * math.pi * k / sides), radius * math.sin(2 * math.pi * k / sides), z)
            for k in range(sides)]


def _smooth_cylinder(big_r, height, ring, ring_h, ring_t, sides):
    """The convex pieces of a smooth cylinder: the prism, and the ring's blocks (list of vertex lists)."""
    pieces = [_circle(big_r, -height / 2.0, sides) + _circle(big_r, height / 2.0, sides)]
    if ring:
        z0, z1 = -height / 2.0 - ring_h, -height / 2.0
        inner = big_r - ring_t
        if inner <= 1e-9 * big_r:  # the ring filled in: a solid foot, one convex prism
            pieces.append(_circle(big_r, z0, sides) + _circle(big_r, z1, sides))
        else:
            # an annulus is not convex: one block per side of the polygon, between the outer
            # and the inner polygon; the blocks' tops touch the prism's base
            outer_lo, outer_hi = _circle(big_r, z0, sides), _circle(big_r, z1, sides)
            inner_lo, inner_hi = _circle(inner, z0, sides), _circle(inner, z1, sides)
            for k in range(sides):
                j = (k + 1) % sides
                pieces.append([outer_lo[k], outer_lo[j], inner_lo[k], inner_lo[j],
                               outer_hi[k], outer_hi[j], inner_hi[k], inner_hi[j]])
    return pieces


def cylinder(diameter, height, member_radius, ring=False, ring_height_ratio=5.0 / 44.0,
             ring_thickness_ratio=3.0 / 44.0, smooth=False, sides=MIN_SIDES):
    """A 3D cylinder intruder (optionally with a foundation ring).

    Parameters
    ----------
    diameter, height : float
        Cylinder envelope (m), ring not counted.
    member_radius : float
        Radius of the member spheres (m).
    ring : bool
        Add the foundation ring.
    ring_height_ratio, ring_thickness_ratio : float
        Ring height / cylinder height and ring thickness / diameter.
    smooth : bool
        Make the envelope of convex polyhedra instead of member spheres:
        the cylinder a right prism on a regular polygon of ``sides`` sides
        inscribed in it, the ring (its exact height and thickness) one block
        per side between that polygon and the one inscribed in the ring's
        inner circle.
    sides : int
        Sides of the smooth intruder's polygon (:func:`polygon_sides`).

    Returns
    -------
    IntruderShape
    """
    r = member_radius
    big_r = diameter / 2.0
    parts = [(math.pi * big_r ** 2 * height, (0.0, 0.0, 0.0),
              np.diag([(3 * big_r ** 2 + height ** 2) / 12.0, (3 * big_r ** 2 + height ** 2) / 12.0,
                       big_r ** 2 / 2.0]))]
    bottom = -height / 2.0
    if ring:
        ring_h = ring_height_ratio * height
        ring_t = ring_thickness_ratio * diameter
        inner = big_r - ring_t
        z_ring = -height / 2.0 - ring_h / 2.0
        ring_volume = math.pi * (big_r ** 2 - inner ** 2) * ring_h
        ring_inertia = np.diag([(3 * (big_r ** 2 + inner ** 2) + ring_h ** 2) / 12.0] * 2
                               + [(big_r ** 2 + inner ** 2) / 2.0])
        parts.append((ring_volume, (0.0, 0.0, z_ring), ring_inertia))
        bottom = -height / 2.0 - ring_h
    volume, com, inertia = _combine(parts)
    if smooth:
        pieces = _smooth_cylinder(big_r, height, ring, ring_height_ratio * height, ring_thickness_ratio * diameter,
                                  sides)
        return IntruderShape([], r, volume, com, inertia, bottom, polyhedra=pieces)
    centers = _cylinder_members(big_r, height, r, ring_height_ratio * height if ring else None)
    return IntruderShape(centers, r, volume, com, inertia, bottom)


def _cylinder_members(big_r, height, r, ring_h=None):
    """The member-sphere centres of a rough cylinder (and of its ring, ``ring_h`` high, if given)."""
    step = 2.0 * r
    zs = _centered_steps(height / 2.0 - r, step)
    xs = _centered_steps(big_r - r, step)
    centers = []
    for z in zs:
        for x in xs:
            for y in xs:
                if math.hypot(x, y) <= big_r - r + 1e-12:
                    centers.append((x, y, z))
    # an outer ring of members on each layer makes the side smooth and round
    n_side = max(6, int(round(2 * math.pi * (big_r - r) / step)))
    for z in zs:
        for k in range(n_side):
            phi = 2 * math.pi * k / n_side
            point = ((big_r - r) * math.cos(phi), (big_r - r) * math.sin(phi), z)
            if min(math.dist(point, c) for c in centers) > 0.9 * r:
                centers.append(point)
    if ring_h is not None:
        # members of the ring: their bottoms at the ring's bottom, outer edge at the rim
        z_member = -height / 2.0 - ring_h + r
        n_ring = max(6, int(round(2 * math.pi * (big_r - r) / step)))
        for k in range(n_ring):
            phi = 2 * math.pi * (k + 0.5) / n_ring
            centers.append(((big_r - r) * math.cos(phi), (big_r - r) * math.sin(phi), z_member))
    return centers


def square(width, height, thickness, member_radius, ring=False, ring_height_ratio=0.2,
           ring_thickness_ratio=0.2, right_foot_ratio=1.0, smooth=False):
    """A quasi-2D square intruder in the x-z plane (the paper's 10 x 10 block).

    Parameters
    ----------
    width, height : float
        Envelope along x and z (m), feet not counted.
    thickness : float
        Slab gap along y (m); the envelope's depth for volume and inertia.
    member_radius : float
        Member sphere radius (m).
    ring : bool
        Add two feet under the bottom corners (the paper's Ring in 2D).
    ring_height_ratio, ring_thickness_ratio : float
        Foot height / intruder height and foot width / intruder width, each
        rounded to whole members (at least one).
    right_foot_ratio : float
        Height of the right foot (+x) / the left foot's, rounded to whole
        members; 1 gives the paper's symmetric feet, 0 one foot only.
    smooth : bool
        Make the envelope of exact boxes (one for the square, one per foot,
        each ``2 * member_radius`` thick along y) instead of member spheres.
        The feet keep the rough intruder's whole-member sizes, so both
        surfaces share one envelope.

    Returns
    -------
    IntruderShape
    """
    r = member_radius
    step = 2.0 * r
    nx = max(1, int(round(width / step)))
    nz = max(1, int(round(height / step)))
    xs = (np.arange(nx) - (nx - 1) / 2.0) * step
    zs = (np.arange(nz) - (nz - 1) / 2.0) * step
    centers = [] if smooth else [(x, 0.0, z) for z in zs for x in xs]
    # a box as thick as a member sphere along y: it meets the grains of a 2D
    # bed where the members would, and its volume is not the envelope's
    boxes = [((0.0, 0.0, 0.0), (width / 2.0, r, height / 2.0))] if smooth else []
    parts = [(width * thickness * height, (0.0, 0.0, 0.0), _box_inertia(width, thickness, height))]
    bottom = -height / 2.0
    if ring:
        fx = max(1, int(round(ring_thickness_ratio * width / step)))
        fz = max(1, int(round(ring_height_ratio * height / step)))
        foot_w = fx * step
        # the left foot sets the depth of the base; the right one may be shorter or absent
        for sign, rows in ((-1, fz), (1, int(round(right_foot_ratio * fz)))):
            if rows == 0:
                continue
            foot_h = rows * step
            cx = sign * (width / 2.0 - foot_w / 2.0)
            if smooth:
                boxes.append(((cx, 0.0, -height / 2.0 - foot_h / 2.0), (foot_w / 2.0, r, foot_h / 2.0)))
            else:
                for i in range(fx):
                    for j in range(rows):
                        x = sign * (width / 2.0 - r - i * step)
                        z = -height / 2.0 - r - j * step
                        centers.append((x, 0.0, z))
            parts.append((foot_w * thickness * foot_h, (cx, 0.0, -height / 2.0 - foot_h / 2.0),
                          _box_inertia(foot_w, thickness, foot_h)))
        bottom = -height / 2.0 - fz * step
    volume, com, inertia = _combine(parts)
    return IntruderShape(centers, r, volume, com, inertia, bottom, boxes=boxes)


def rotation_y(angle_deg):
    """Rotation matrix about +y by ``angle_deg`` degrees."""
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def tilt_and_azimuth(axis):
    """Tilt from vertical and azimuth (degrees) of a direction vector."""
    ax = np.asarray(axis, dtype=float)
    ax = ax / np.linalg.norm(ax)
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, ax[2]))))
    azimuth = math.degrees(math.atan2(ax[1], ax[0])) if math.hypot(ax[0], ax[1]) > 1e-12 else 0.0
    return tilt, azimuth
