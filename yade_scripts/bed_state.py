"""The bed's state while shaken: its bond order and its surface beside the intruder.

Pure numpy on arrays of grain positions, so the functions can be checked
without YADE; :func:`positions_xz` is the one place that reads the scene.

- **Bond order psi6** (2D beds only): for each grain j, psi6_j =
  |sum_k exp(6 i theta_jk)| / n_j over its neighbours k (centres closer than
  :data:`NEIGHBOUR_FACTOR` times the sum of the two radii), theta_jk the
  angle of the bond in the x-z plane.  The bed's value is the mean of psi6_j
  over the grains with at least 2 neighbours that are more than
  :data:`EDGE_DIAMETERS` diameters from the floor and the side walls (which
  order the first layers by themselves).  A hexagonal crystal gives 1; a
  random 2D packing about 0.6-0.7.  A shaken 1 %-polydisperse slab rises
  towards 1: it crystallises, and compacts while it does.
- **Surface beside the intruder**: the bed's local surface height, from two
  windows one intruder half-width wide, one grain diameter away from either
  side of the intruder's current x extent.  Each window is cut in columns one
  grain diameter wide; a column's height is its highest grain top; the
  surface is the median column.  Windows that would reach the side walls are
  clipped; if both are empty the value is NaN.
"""

import math

import numpy as np

#: Neighbours for psi6: centre distance below this times the sum of the radii.
NEIGHBOUR_FACTOR = 1.2
#: Grains this many mean diameters from the floor or a side wall are left out of psi6.
EDGE_DIAMETERS = 1.5


def positions_xz(ids):
    """(n, 2) array of the x and z of the bodies ``ids`` (reads the YADE scene)."""
    from yade import O
    out = np.empty((len(ids), 2))
    for k, i in enumerate(ids):
        p = O.bodies[i].state.pos
        out[k, 0] = p[0]
        out[k, 1] = p[2]
    return out


def neighbour_pairs(xz, radii, factor=NEIGHBOUR_FACTOR):
    """Index arrays (a, b) of the pairs closer than ``factor`` (r_a + r_b).

    Sweeps the grains sorted by x, one offset at a time, until no pair at
    that offset can be close enough: O(n k) for k grains in a column.
    """
    order = np.argsort(xz[:, 0], kind="stable")
    x, z, r = xz[order, 0], xz[order, 1], radii[order]
    reach = factor * 2.0 * r.max()
    first, second = [], []
    n = len(x)
    for k in range(1, n):
        dx = x[k:] - x[:-k]
        if dx.min() > reach:
            break
        dz = z[k:] - z[:-k]
        close = dx * dx + dz * dz < (factor * (r[k:] + r[:-k])) ** 2
        idx = np.nonzero(close)[0]
        first.append(order[idx])
        second.append(order[idx + k])
    if not first:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    return np.concatenate(first), np.concatenate(second)


def psi6(xz, radii, record):
    """The bed's mean local bond order (see the module docstring); NaN if no grain counts."""
    n = len(xz)
    if n == 0:
        return float("nan")
    a, b = neighbour_pairs(xz, radii)
    angle = np.arctan2(xz[b, 1] - xz[a, 1], xz[b, 0] - xz[a, 0])
    bond = np.exp(6j * angle)  # exp(6i(theta + pi)) is the same: each bond counts for both grains
    total = np.bincount(a, weights=bond.real, minlength=n) + np.bincount(b, weights=bond.real, minlength=n) \
        + 1j * (np.bincount(a, weights=bond.imag, minlength=n) + np.bincount(b, weights=bond.imag, minlength=n))
    count = np.bincount(a, minlength=n) + np.bincount(b, minlength=n)
    edge = EDGE_DIAMETERS * record["grain_diameter"]
    inside = (count >= 2) & (xz[:, 1] > edge) & (xz[:, 0] > edge) & (xz[:, 0] < record["box_x"] - edge)
    if not inside.any():
        return float("nan")
    return float(np.mean(np.abs(total[inside]) / count[inside]))


def surface_beside(xz, radii, lo, hi, record):
    """Local surface height (m) beside an intruder spanning x from ``lo`` to ``hi``."""
    d = record["grain_diameter"]
    width = max(d, 0.5 * record["intruder_diameter"])
    windows = [(lo - d - width, lo - d), (hi + d, hi + d + width)]
    tops = xz[:, 1] + radii
    columns = []
    for left, right in windows:
        left, right = max(left, d), min(right, record["box_x"] - d)
        n_cols = int(math.floor((right - left) / d + 1e-9))
        for c in range(n_cols):
            inside = (xz[:, 0] >= left + c * d) & (xz[:, 0] < left + (c + 1) * d)
            if inside.any():
                columns.append(tops[inside].max())
    if not columns:
        return float("nan")
    return float(np.median(columns))
