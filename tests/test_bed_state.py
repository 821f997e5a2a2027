"""The bed-state measures of yade_scripts/bed_state.py on synthetic grains (no YADE needed)."""

import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "yade_scripts"))
import bed_state  # noqa: E402

D = 0.004
RECORD = {"grain_diameter": D, "box_x": 0.2, "intruder_diameter": 0.04}


def hexagonal(nx, nz, jitter=0.0, seed=0):
    """Grains of diameter D on a triangular lattice, optionally jittered."""
    rng = np.random.default_rng(seed)
    pts = []
    for j in range(nz):
        for i in range(nx):
            pts.append((D + i * D + (0.5 * D if j % 2 else 0.0), D / 2 + j * D * math.sqrt(3) / 2))
    xz = np.array(pts) + rng.normal(0, jitter, (len(pts), 2))
    return xz, np.full(len(pts), D / 2)


def test_psi6_is_one_on_a_crystal_and_low_on_a_random_packing():
    xz, r = hexagonal(40, 20)
    assert bed_state.psi6(xz, r, RECORD) == pytest.approx(1.0, abs=1e-9)
    xz, r = hexagonal(40, 20, jitter=0.2 * D, seed=3)
    disordered = bed_state.psi6(xz, r, RECORD)
    assert disordered < 0.85
    # the neighbour sweep finds the same pairs as a brute-force search
    a, b = bed_state.neighbour_pairs(xz, r)
    found = set(map(tuple, np.sort(np.stack([a, b], 1), axis=1)))
    dist = np.linalg.norm(xz[:, None, :] - xz[None, :, :], axis=-1)
    close = dist < bed_state.NEIGHBOUR_FACTOR * (r[:, None] + r[None, :])
    brute = set((i, j) for i, j in zip(*np.nonzero(np.triu(close, 1))))
    assert found == brute


def test_surface_beside_an_intruder_and_the_immersion():
    """A flat bed 60 mm high with a 10 mm bump under the intruder: the bump does not count."""
    xs = np.arange(D, 0.2 - D, D / 2)
    xz = np.array([(x, 0.06 - D / 2) for x in xs] + [(x, 0.07 - D / 2) for x in xs if 0.08 < x < 0.12])
    r = np.full(len(xz), D / 2)
    surface = bed_state.surface_beside(xz, r, 0.08, 0.12, RECORD)
    assert surface == pytest.approx(0.06)
    # an intruder whose base is at 52 mm is immersed 8 mm below the local surface
    assert surface - 0.052 == pytest.approx(0.008)
    # a tilted surface: the median column of both windows is the height at the intruder's centre
    slope = 0.1
    xz2 = np.array([(x, 0.06 + slope * (x - 0.1) - D / 2) for x in xs])
    assert bed_state.surface_beside(xz2, np.full(len(xz2), D / 2), 0.08, 0.12, RECORD) == \
        pytest.approx(0.06, abs=slope * D)
    # against a side wall one window is clipped away; with none left it is NaN
    assert np.isfinite(bed_state.surface_beside(xz, r, 0.0, 0.03, RECORD))
    assert math.isnan(bed_state.surface_beside(xz[:0], r[:0], 0.08, 0.12, RECORD))
