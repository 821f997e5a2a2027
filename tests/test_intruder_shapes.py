"""The intruders' shapes: envelope volume, centre of mass and inertia against a direct integration.

The regime map (aspect ratio H/W, feet of several heights, an uneven or a
single foot) rests on these: a body's weight and its moment about an edge
come from ``volume``, ``com`` and ``inertia``.  Each is compared with the
same quantities integrated numerically over the envelope (a fine grid over
the union of its boxes), and the members must fill that envelope.
"""

import os
import sys

import numpy as np
import pytest

from .conftest import REPO

sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
import intruder_geometry as G  # noqa: E402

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


def test_a_smooth_surface_is_refused_outside_the_plane():
    from results_schema.parameters import ParameterError, normalize
    for geometry in ("quasi2d", "3d"):
        with pytest.raises(ParameterError, match="intruder_surface"):
            normalize(dict(geometry=geometry, intruder_surface="smooth"))
    with pytest.raises(ParameterError, match="intruder_surface"):
        normalize(dict(geometry="plane", intruder_surface="polished"))
