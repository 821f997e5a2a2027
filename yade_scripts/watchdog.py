"""Stop a diverging run at once, saying why (plain Python and numpy: runs inside YADE, tested outside).

A run whose time step is too large, or whose contacts blow up, used to run
on until its timeout, checked only for a non-finite kinetic energy.  After
every record :meth:`Watchdog.check` looks at what the recorder already read
and returns the first reason to stop:

- a position that is not finite (grains or the intruder);
- the intruder out of the box: its centre beyond a side wall, below the
  floor, or above the ceiling: the bed's depth above its surface, plus four
  times the height a grain launched at the walls' peak speed would reach;
- a smooth intruder (boxes or polyhedra, which have no contact with YADE's
  walls) reaching a wall: its surface beyond a side wall or the floor (in
  3D the walls normal to y too), where a rough one would have been stopped;
- a grain out of the box: beyond a side wall or below the floor by more
  than a grain diameter, or above the ceiling (in 3D the walls normal to y
  are not checked: the energy bound catches such a divergence);
- the kinetic energy of the bed above :data:`ENERGY_FACTOR` times the
  energy the drive can give it: the whole bed moving with the walls at
  their peak speed, plus its weight over one grain diameter (which bounds
  the Gamma = 0 case).
"""

import math

import numpy as np

from results_schema import parameters

#: kinetic energy bound, in units of the drive's energy (see the module docstring)
ENERGY_FACTOR = 100.0


class Watchdog(object):
    """The bounds of one run.

    Parameters
    ----------
    record : dict
        The run's parameter record.
    bed_surface_z : float
        The bed's surface before the intruder was placed (m).
    bed_mass : float
        Total mass of the grains (kg).
    amplitude : float
        The walls' amplitude A (m).
    """

    def __init__(self, record, bed_surface_z, bed_mass, amplitude):
        d = record["grain_diameter"]
        self.margin = d
        self.box_x = record["box_x"]
        peak_speed = amplitude * 2.0 * math.pi * record["freq"]
        self.ceiling = 2.0 * bed_surface_z + 4.0 * peak_speed ** 2 / (2.0 * record["gravity"])
        drive = 0.5 * bed_mass * peak_speed ** 2 + bed_mass * record["gravity"] * d
        self.energy_bound = ENERGY_FACTOR * drive
        # the walls normal to y (the walled 3D box): a smooth intruder must stay between them too
        self.box_y = record["box_y"] if record["geometry"] == parameters.WALLED_3D else None

    def check(self, wall_x, grains_xz, intruder_xz, kinetic_energy, intruder_bounds=None):
        """The first reason to stop, or '' if the run looks sane.

        Parameters
        ----------
        wall_x : float
            Displacement of the walls from their start (m).
        grains_xz : ndarray (n, 2)
            The grains' x and z (m).
        intruder_xz : sequence of 2 float or None
            The intruder's centre (x, z) (m), None for a bare bed.
        kinetic_energy : float
            The bed's kinetic energy (J).
        intruder_bounds : (sequence of 3 float, sequence of 3 float), optional
            The lowest and highest corner of the bounding box of a smooth
            intruder's surface (m), which must not reach a wall; None for an
            intruder that has contacts with the walls.
        """
        grains_xz = np.asarray(grains_xz, dtype=float)
        left, right = wall_x, wall_x + self.box_x
        if not np.all(np.isfinite(grains_xz)):
            return "a grain's position is not finite"
        if intruder_xz is not None:
            x, z = float(intruder_xz[0]), float(intruder_xz[1])
            if not (math.isfinite(x) and math.isfinite(z)):
                return "the intruder's position is not finite"
            if not (left <= x <= right and 0.0 <= z <= self.ceiling):
                return ("the intruder left the box: centre at x = %.4g m, z = %.4g m (box x %.4g..%.4g m, "
                        "z 0..%.4g m)" % (x, z, left, right, self.ceiling))
        if intruder_bounds is not None:
            why = self._reached_wall(intruder_bounds, left, right)
            if why:
                return why
        if len(grains_xz):
            xs, zs = grains_xz[:, 0], grains_xz[:, 1]
            out = (xs < left - self.margin) | (xs > right + self.margin) | (zs < -self.margin) | \
                (zs > self.ceiling)
            if out.any():
                i = int(np.argmax(out))
                n = int(out.sum())
                return ("%d grain%s left the box (one at x = %.4g m, z = %.4g m; box x %.4g..%.4g m, "
                        "z 0..%.4g m)" % (n, "" if n == 1 else "s", xs[i], zs[i], left, right, self.ceiling))
        if not math.isfinite(kinetic_energy):
            return "the kinetic energy is not finite"
        if kinetic_energy > self.energy_bound:
            return ("the kinetic energy %.3g J is beyond %g x the drive's %.3g J"
                    % (kinetic_energy, ENERGY_FACTOR, self.energy_bound / ENERGY_FACTOR))
        return ""

    def _reached_wall(self, bounds, left, right):
        """Why a smooth intruder with this bounding box has reached a wall ('' if it has not)."""
        lo, hi = (np.asarray(b, dtype=float) for b in bounds)
        reached = []
        if lo[0] <= left or hi[0] >= right:
            reached.append("x %.4g..%.4g m (walls at %.4g and %.4g m)" % (lo[0], hi[0], left, right))
        if self.box_y is not None and (lo[1] <= 0.0 or hi[1] >= self.box_y):
            reached.append("y %.4g..%.4g m (walls at 0 and %.4g m)" % (lo[1], hi[1], self.box_y))
        if lo[2] <= 0.0:
            reached.append("lowest point z = %.4g m (floor at 0)" % lo[2])
        if not reached:
            return ""
        return ("the smooth intruder reached a wall, which its faces cannot touch (YADE has no contact between "
                "a wall and a box or polyhedron): %s; widen the box or deepen the bed" % "; ".join(reached))
