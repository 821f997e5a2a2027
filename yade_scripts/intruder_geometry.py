"""Intruder geometry: member-sphere positions, envelope volume and inertia.

Pure Python + numpy (no YADE), so it can be checked on its own.  Coordinates
are relative to the intruder's geometric centre (the centre of the cylinder
or square, the ring not counted), with the intruder upright (axis along +z).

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
small feet.  A ``smooth`` one (2D only) is the same envelope made of exact
boxes: one for the square and one per foot, so its faces are flat at any
scale (a grain on them sinks by its contact overlap only).  Both have the
same envelope, hence the same isodense mass, centre of mass and inertia.
"""

import math

import numpy as np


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
    """

    def __init__(self, centers, radius, volume, com, inertia, bottom, boxes=()):
        self.centers = np.asarray(centers, dtype=float).reshape(-1, 3)
        self.radius = float(radius)
        self.volume = float(volume)
        self.com = np.asarray(com, dtype=float)
        self.inertia = np.asarray(inertia, dtype=float)
        self.bottom = float(bottom)
        self.boxes = np.asarray(boxes, dtype=float).reshape(-1, 2, 3)

    def corners(self):
        """The corners of every box member, upright frame (ndarray (8 m, 3), m)."""
        signs = np.array([(sx, sy, sz) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        return (self.boxes[:, None, 0, :] + signs[None, :, :] * self.boxes[:, None, 1, :]).reshape(-1, 3)

    def bounds(self, rot):
        """(lowest, highest) corner of the bounding box of the shape turned by ``rot`` (two ndarrays (3,), m).

        Spheres reach their radius beyond their centres whatever the turn;
        a box reaches its furthest corner.
        """
        los, his = [], []
        if len(self.centers):
            pts = self.centers.dot(np.asarray(rot).T)
            los.append(pts.min(axis=0) - self.radius)
            his.append(pts.max(axis=0) + self.radius)
        if len(self.boxes):
            pts = self.corners().dot(np.asarray(rot).T)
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


def cylinder(diameter, height, member_radius, ring=False, ring_height_ratio=5.0 / 44.0,
             ring_thickness_ratio=3.0 / 44.0):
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

    Returns
    -------
    IntruderShape
    """
    r = member_radius
    big_r = diameter / 2.0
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
        # members of the ring: their bottoms at the ring's bottom, outer edge at the rim
        z_member = -height / 2.0 - ring_h + r
        n_ring = max(6, int(round(2 * math.pi * (big_r - r) / step)))
        for k in range(n_ring):
            phi = 2 * math.pi * (k + 0.5) / n_ring
            centers.append(((big_r - r) * math.cos(phi), (big_r - r) * math.sin(phi), z_member))
        bottom = -height / 2.0 - ring_h
    volume, com, inertia = _combine(parts)
    return IntruderShape(centers, r, volume, com, inertia, bottom)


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
        Add two feet under the bottom corners (the paper's "ring" in 2D).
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
