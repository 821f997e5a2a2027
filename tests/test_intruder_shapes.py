"""The intruders' shapes: envelope volume, centre of mass and inertia against a direct integration.

The regime map (aspect ratio H/W, feet of several heights, an uneven or a
single foot) rests on these: a body's weight and its moment about an edge
come from ``volume``, ``com`` and ``inertia``.  Each is compared with the
same quantities integrated numerically over the envelope (a fine grid over
the union of its boxes), and the members must fill that envelope.  The
smooth intruders (boxes in 2D, convex polyhedra in 3D) are the rough ones'
envelope: the same volume, centre, inertia and lowest point.
"""

import numpy as np
import pytest

from results_schema import intruder_geometry as G

D = 0.004            # member diameter (one grain)
THICK = 0.004        # the plane's unit depth


def envelope_boxes(width, height, ring, ring_height_ratio, ring_thickness_ratio, right_foot_ratio):
    """(x0, x1, z0, z1) boxes of the square's envelope, written out independently of the code under test."""
    boxes = [(-width / 2, width / 2, -height / 2, height / 2)]
    if ring:
        fx = max(1, round(ring_thickness_ratio * width / D))
        fz = max(1, round(ring_height_ratio * height / D))
        for sign, rows in ((-1, fz), (1, round(right_foot_ratio * fz))):
            if rows:
                x_out = sign * width / 2
                x_in = x_out - sign * fx * D
                boxes.append((min(x_out, x_in), max(x_out, x_in), -height / 2 - rows * D, -height / 2))
    return boxes


def integrate(boxes, cells=400):
    """Volume, centre and inertia per unit mass (about the centre) of a union of boxes, on a grid."""
    x0 = min(b[0] for b in boxes)
    x1 = max(b[1] for b in boxes)
    z0 = min(b[2] for b in boxes)
    z1 = max(b[3] for b in boxes)
    hx, hz = (x1 - x0) / cells, (z1 - z0) / cells
    x = x0 + (np.arange(cells) + 0.5) * hx
    z = z0 + (np.arange(cells) + 0.5) * hz
    X, Z = np.meshgrid(x, z, indexing="ij")
    inside = np.zeros(X.shape, bool)
    for a, b, c, d in boxes:
        inside |= (X >= a) & (X <= b) & (Z >= c) & (Z <= d)
    area = inside.sum() * hx * hz
    cx, cz = X[inside].mean(), Z[inside].mean()
    dx, dz = X[inside] - cx, Z[inside] - cz
    # uniform through the thickness: <y^2> = t^2 / 12
    iyy = np.mean(dx ** 2 + dz ** 2)
    ixx = np.mean(dz ** 2) + THICK ** 2 / 12
    izz = np.mean(dx ** 2) + THICK ** 2 / 12
    return area * THICK, np.array([cx, 0.0, cz]), np.diag([ixx, iyy, izz])


SHAPES = [
    # (H/W, ring, ring_height_ratio, right_foot_ratio): the regime map's shapes
    (1.0, False, 0.2, 1.0), (1.0, True, 0.2, 1.0), (0.5, True, 0.4, 1.0), (2.0, True, 0.05, 1.0),
    (1.0, True, 0.4, 1.0), (1.0, True, 0.2, 0.0), (1.0, True, 0.4, 0.5), (2.0, True, 0.1, 0.0),
]


@pytest.mark.parametrize("aspect, ring, ring_height_ratio, right_foot_ratio", SHAPES)
def test_volume_centre_and_inertia_match_the_envelope(aspect, ring, ring_height_ratio, right_foot_ratio):
    width = 10 * D
    height = aspect * width
    shape = G.square(width, height, THICK, D / 2, ring=ring, ring_height_ratio=ring_height_ratio,
                     ring_thickness_ratio=0.2, right_foot_ratio=right_foot_ratio)
    boxes = envelope_boxes(width, height, ring, ring_height_ratio, 0.2, right_foot_ratio)
    volume, com, inertia = integrate(boxes)
    assert shape.volume == pytest.approx(volume, rel=5e-3)
    assert shape.com == pytest.approx(com, abs=2e-3 * width)
    assert np.diag(shape.inertia) == pytest.approx(np.diag(inertia), rel=1e-2)
    # the members fill the envelope: one per member cell, none outside it
    exact = sum((b[1] - b[0]) * (b[3] - b[2]) for b in boxes) * THICK   # the boxes do not overlap
    assert len(shape.centers) * D * D * THICK == pytest.approx(exact, rel=1e-9)
    assert shape.volume == pytest.approx(exact, rel=1e-9)
    assert shape.bottom == pytest.approx(min(b[2] for b in boxes))
    assert (shape.centers[:, 2] - D / 2).min() == pytest.approx(shape.bottom)


def test_an_uneven_foundation_moves_the_centre_towards_the_deeper_foot():
    width = height = 10 * D
    sym = G.square(width, height, THICK, D / 2, ring=True, ring_height_ratio=0.2, ring_thickness_ratio=0.2)
    one = G.square(width, height, THICK, D / 2, ring=True, ring_height_ratio=0.2, ring_thickness_ratio=0.2,
                   right_foot_ratio=0.0)
    half = G.square(width, height, THICK, D / 2, ring=True, ring_height_ratio=0.4, ring_thickness_ratio=0.2,
                    right_foot_ratio=0.5)
    assert sym.com[0] == pytest.approx(0.0, abs=1e-12)
    assert one.com[0] < 0 and half.com[0] < 0
    # one foot of 2 x 2 members at x = -(W/2 - D): com_x = -4 D^2 (W/2 - D) / (W H + 4 D^2)
    assert one.com[0] == pytest.approx(-4 * D * D * (width / 2 - D) / (width * height + 4 * D * D), rel=1e-9)
    assert len(one.centers) == 100 + 4 and len(half.centers) == 100 + 8 + 4


def test_an_uneven_foot_is_refused_where_there_are_no_two_feet():
    from results_schema.parameters import ParameterError, normalize
    normalize(dict(geometry="plane", intruder="ring", right_foot_ratio=0.5, n_grains=1000, box_x=0.2,
                   intruder_diameter=0.04, intruder_height=0.04, grain_spread=0.2))
    for values in (dict(geometry="plane", intruder="noring"), dict(geometry="3d", intruder="ring")):
        with pytest.raises(ParameterError, match="right_foot_ratio"):
            normalize(dict(values, right_foot_ratio=0.5))


@pytest.mark.parametrize("aspect, ring, ring_height_ratio, right_foot_ratio", SHAPES)
def test_a_smooth_intruder_is_the_rough_ones_envelope_in_boxes(aspect, ring, ring_height_ratio, right_foot_ratio):
    width = 10 * D
    height = aspect * width
    kwargs = dict(ring=ring, ring_height_ratio=ring_height_ratio, ring_thickness_ratio=0.2,
                  right_foot_ratio=right_foot_ratio)
    rough = G.square(width, height, THICK, D / 2, **kwargs)
    smooth = G.square(width, height, THICK, D / 2, smooth=True, **kwargs)
    # the same isodense body: volume, centre of mass, inertia and lowest point
    assert smooth.volume == rough.volume
    assert smooth.com == pytest.approx(rough.com, abs=1e-15)
    assert smooth.inertia == pytest.approx(rough.inertia, rel=1e-12, abs=1e-18)
    assert smooth.bottom == rough.bottom
    # made of boxes alone, which tile the envelope without overlap (one member thick along y)
    assert len(smooth.centers) == 0 and len(smooth.boxes) == len(envelope_boxes(width, height, **kwargs))
    boxes = envelope_boxes(width, height, **kwargs)
    tiled = sum(8 * h[0] * h[1] * h[2] for _, h in smooth.boxes)
    assert tiled == pytest.approx(sum((b[1] - b[0]) * (b[3] - b[2]) for b in boxes) * D, rel=1e-12)
    lo, hi = smooth.bounds(np.eye(3))
    rough_lo, rough_hi = rough.bounds(np.eye(3))
    assert lo == pytest.approx(rough_lo, abs=1e-15) and hi == pytest.approx(rough_hi, abs=1e-15)


def test_a_turned_smooth_square_reaches_its_corners():
    shape = G.square(10 * D, 10 * D, THICK, D / 2, smooth=True)
    lo, hi = shape.bounds(G.rotation_y(45.0))
    # a square of side W turned by 45 degrees reaches W / sqrt 2 from its centre along x and z
    assert lo[0] == pytest.approx(-10 * D / np.sqrt(2)) and hi[2] == pytest.approx(10 * D / np.sqrt(2))
    assert hi[1] == pytest.approx(D / 2)


def test_a_smooth_surface_is_refused_in_the_slab_only():
    from results_schema.parameters import ParameterError, normalize
    with pytest.raises(ParameterError, match="intruder_surface.*'quasi2d'"):
        normalize(dict(geometry="quasi2d", intruder_surface="smooth"))
    normalize(dict(geometry="plane", intruder_surface="smooth", intruder="ring", n_grains=1000, box_x=0.2,
                   intruder_diameter=0.04, intruder_height=0.04))
    normalize(dict(geometry="3d", intruder_surface="smooth", intruder="ring"))
    with pytest.raises(ParameterError, match="intruder_surface"):
        normalize(dict(geometry="plane", intruder_surface="polished"))


# --- the smooth 3D intruder: convex polyhedra on the rough one's envelope ---

#: (diameter, height, ring, grain diameter, spread): the tests' tiny 3D bed, the default and the
#: experiment's cylinder (presets/paper3d), a flat one with a thick ring, one spread-free
CYLINDERS = [(0.012, 0.012, False, 0.004, 0.2), (0.012, 0.012, True, 0.004, 0.2), (0.016, 0.016, True, 0.004, 0.2),
             (0.044, 0.044, False, 0.004, 0.2), (0.044, 0.044, True, 0.004, 0.2), (0.03, 0.01, True, 0.002, 0.0)]


def smooth_cylinder(diameter, height, ring, d, spread, ring_thickness_ratio=3.0 / 44.0):
    """The smooth cylinder the run builds for these parameters (as intruder.shape_for does), and its sides."""
    sides = G.polygon_sides(diameter / 2.0, G.SINK_TOLERANCE * d * (1.0 - spread))
    return G.cylinder(diameter, height, d / 2.0, ring=ring, ring_thickness_ratio=ring_thickness_ratio,
                      smooth=True, sides=sides), sides


@pytest.mark.parametrize("diameter, height, ring, d, spread", CYLINDERS)
def test_a_smooth_cylinder_is_the_rough_ones_envelope_in_polyhedra(diameter, height, ring, d, spread):
    rough = G.cylinder(diameter, height, d / 2.0, ring=ring)
    smooth, sides = smooth_cylinder(diameter, height, ring, d, spread)
    # the same isodense body: volume, centre of mass, inertia and lowest point
    assert smooth.volume == rough.volume
    assert np.array_equal(smooth.com, rough.com) and np.array_equal(smooth.inertia, rough.inertia)
    assert smooth.bottom == rough.bottom
    assert len(smooth.centers) == 0 and len(smooth.boxes) == 0
    # the prism, and one block of the ring per side of the polygon
    assert len(smooth.polyhedra) == 1 + (sides if ring else 0)
    assert sides % 4 == 0 and sides >= G.MIN_SIDES
    big_r = diameter / 2.0
    # every vertex on the envelope: on the cylinder's (or the ring's inner) circle, on a face's plane
    v = smooth.vertices()
    radii = np.hypot(v[:, 0], v[:, 1])
    inner = big_r - 3.0 / 44.0 * diameter
    assert np.all(np.isclose(radii, big_r, rtol=1e-12) | (ring & np.isclose(radii, inner, rtol=1e-12)))
    faces = [-height / 2.0, height / 2.0] + ([smooth.bottom] if ring else [])
    assert np.all(np.any(np.isclose(v[:, 2][:, None], faces, rtol=0, atol=1e-15), axis=1))
    lo, hi = smooth.bounds(np.eye(3))
    assert lo == pytest.approx([-big_r, -big_r, smooth.bottom], abs=1e-15)
    assert hi == pytest.approx([big_r, big_r, height / 2.0], abs=1e-15)
    # round at the grain scale: a flat side is at most d_min / 50 inside the cylinder
    assert big_r * (1.0 - np.cos(np.pi / sides)) <= d * (1.0 - spread) / 50.0
    assert sides == G.MIN_SIDES or big_r * (1.0 - np.cos(np.pi / (sides - 4))) > d * (1.0 - spread) / 50.0


@pytest.mark.parametrize("diameter, height, ring, d, spread", CYLINDERS)
def test_the_polyhedra_fill_the_envelope_but_for_the_polygons_shortfall(diameter, height, ring, d, spread):
    from scipy.spatial import ConvexHull
    smooth, sides = smooth_cylinder(diameter, height, ring, d, spread)
    hulls = [ConvexHull(p) for p in smooth.polyhedra]
    # each piece is convex: all of its vertices are on its hull
    assert all(len(h.vertices) == len(p) for h, p in zip(hulls, smooth.polyhedra))
    # a regular polygon inscribed in a circle covers n sin(2 pi / n) / (2 pi) of its disc
    fill = sides * np.sin(2 * np.pi / sides) / (2 * np.pi)
    assert sum(h.volume for h in hulls) == pytest.approx(fill * smooth.volume, rel=1e-9)
    assert 1.0 - fill < 0.012  # under 1.2 % of the body's volume is outside the polyhedra


def test_the_experiments_cylinder_has_44_sides_and_the_tiny_beds_24():
    assert smooth_cylinder(0.044, 0.044, True, 0.004, 0.2)[1] == 44
    assert smooth_cylinder(0.012, 0.012, True, 0.004, 0.2)[1] == 24
    assert smooth_cylinder(0.016, 0.016, True, 0.004, 0.2)[1] == 28


@pytest.mark.parametrize("tilt", [0.0, 20.0, -65.0])
@pytest.mark.parametrize("ring", [False, True])
def test_six_equal_point_masses_have_the_envelopes_centre_and_inertia(tilt, ring):
    smooth, _ = smooth_cylinder(0.016, 0.016, ring, 0.004, 0.2)
    rot = G.rotation_y(tilt)
    points = smooth.mass_points().dot(rot.T)
    com = points.mean(axis=0)
    offsets = points - com
    inertia = sum(o.dot(o) * np.eye(3) - np.outer(o, o) for o in offsets) / len(points)
    assert com == pytest.approx(rot.dot(smooth.com), abs=1e-18)
    assert inertia == pytest.approx(rot.dot(smooth.inertia).dot(rot.T), rel=1e-12, abs=1e-20)


def _smooth(kind):
    """A smooth 3D cylinder or 2D square of the runs' sizes (the 2D Ring's right foot shorter: an uneven hull)."""
    if kind.startswith("cylinder"):
        return smooth_cylinder(0.016, 0.016, kind.endswith("ring"), 0.004, 0.2)[0]
    return G.square(0.02, 0.02, THICK, D / 2, ring=kind.endswith("ring"), right_foot_ratio=0.5, smooth=True)


@pytest.mark.parametrize("kind", ["cylinder", "cylinder ring", "square", "square ring"])
def test_the_trackers_hull_holds_every_vertex(kind):
    from scipy.spatial import Delaunay
    smooth = _smooth(kind)
    assert smooth.is_smooth() and not G.square(0.02, 0.02, THICK, D / 2).is_smooth()
    corners = smooth.hull_corners()
    assert len(corners) == 8
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    v = np.concatenate([smooth.vertices(), smooth.corners()])  # the polyhedra's vertices, the boxes' corners
    assert len(v) == (8 * len(smooth.boxes) if kind.startswith("square") else len(smooth.vertices()))
    assert lo == pytest.approx(v.min(axis=0), abs=1e-18) and hi == pytest.approx(v.max(axis=0), abs=1e-18)
    assert np.all(v >= lo - 1e-15) and np.all(v <= hi + 1e-15)
    # so, in any rigid motion, no vertex moves further than the furthest corner (a displacement is affine)
    rng = np.random.default_rng(3)
    hull = Delaunay(corners)
    assert np.all(hull.find_simplex(v, tol=1e-12) >= 0)
    for _ in range(20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(-0.5, 0.5)
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        turn = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k.dot(k)
        shift = rng.normal(scale=1e-3, size=3)

        def moved(p):
            return np.linalg.norm(p.dot(turn.T) + shift - p, axis=1)
        assert moved(v).max() <= moved(corners).max() * (1 + 1e-12)
