"""The intruder as a YADE clump, and the tracker of its centre and tilt.

A clump's local axes are its principal axes of inertia, not the cylinder's
axis, so nothing here reads the clump's local z.  At creation we store the
intruder's axis and geometric centre in the clump's local frame; afterwards
``axis(t) = q(t) a_local`` and ``centre(t) = pos(t) + q(t) c_local``, i.e. both
follow the rotation since creation.

Mass and inertia are set explicitly (isodense by default): mass =
``density_ratio`` x the bed's measured bulk density x the envelope volume,
inertia that of the uniform envelope (:mod:`intruder_geometry`), expressed in
the clump's principal frame.  The members (spheres, or the boxes of a smooth
intruder) keep the grain material, so their contacts have the same stiffness
as grain contacts.
"""


import math

import numpy as np

from yade import O, utils
from yade.minieigenHP import Quaternion, Vector3
from yade.wrapper import Box

import intruder_geometry


def shape_for(record):
    """The :class:`intruder_geometry.IntruderShape` of a parameter record."""
    member_r = record["grain_diameter"] * record["member_diameter_ratio"] / 2.0
    ring = record["intruder"] == "ring"
    from scene import box_width_y, is_two_dimensional
    if is_two_dimensional(record):
        return intruder_geometry.square(
            record["intruder_diameter"], record["intruder_height"], box_width_y(record), member_r, ring=ring,
            ring_height_ratio=record["ring_height_ratio"], ring_thickness_ratio=record["ring_thickness_ratio"],
            right_foot_ratio=record["right_foot_ratio"], smooth=record["intruder_surface"] == "smooth")
    return intruder_geometry.cylinder(
        record["intruder_diameter"], record["intruder_height"], member_r, ring=ring,
        ring_height_ratio=record["ring_height_ratio"], ring_thickness_ratio=record["ring_thickness_ratio"])


def _vec(a):
    return Vector3(float(a[0]), float(a[1]), float(a[2]))


def _arr(v):
    return np.array([v[0], v[1], v[2]], dtype=float)


class Intruder(object):
    """A clump intruder placed in the scene.

    Parameters
    ----------
    record : dict
        The run's parameter record.
    material : int
        Material id for the member spheres.
    centre : sequence of 3 float
        Where the geometric centre goes (m).
    bulk_density : float
        The bed's bulk density (kg/m^3), for the isodense mass.
    shape : intruder_geometry.IntruderShape, optional
        The shape if already built (:func:`shape_for` otherwise).
    """

    def __init__(self, record, material, centre, bulk_density, shape=None):
        self.shape = shape if shape is not None else shape_for(record)
        rot = intruder_geometry.rotation_y(record["initial_tilt"])
        centre = np.asarray(centre, dtype=float)
        world = centre + self.shape.centers.dot(rot.T)
        members = [utils.sphere(_vec(p), self.shape.radius, material=material) for p in world]
        orientation = Quaternion(Vector3(0.0, 1.0, 0.0), math.radians(record["initial_tilt"]))
        for box_centre, half in self.shape.boxes:
            members.append(utils.box(center=_vec(centre + rot.dot(box_centre)), extents=_vec(half),
                                     orientation=orientation, material=material))
        self.clump_id, self.member_ids = O.bodies.appendClumped(members)
        clump = O.bodies[self.clump_id]
        self.target_mass = record["density_ratio"] * bulk_density * self.shape.volume
        self._set_mass_and_inertia(clump, rot)
        import scene
        scene.set_contact_masses(clump_id=self.clump_id, member_ids=self.member_ids)
        # how far the clump's furthest member surface reaches from its centre of mass
        spheres = [O.bodies[i] for i in self.member_ids if not isinstance(O.bodies[i].shape, Box)]
        self.reach = max([(b.state.pos - clump.state.pos).norm() + b.shape.radius for b in spheres]
                         + [(p - clump.state.pos).norm() for p in self._box_corners()])
        q = clump.state.ori
        q_inv = q.conjugate()
        self.axis_local = q_inv * _vec(rot.dot([0.0, 0.0, 1.0]))
        self.centre_local = q_inv * (_vec(centre) - clump.state.pos)
        # the uniform envelope's centre of mass differs from the members' by this much
        self.com_offset = _arr(clump.state.pos) - (centre + rot.dot(self.shape.com))

    #: the attributes that :meth:`state` saves and :meth:`from_state` restores
    _STATE = ("clump_id", "member_ids", "target_mass", "reach", "axis_local", "centre_local", "com_offset",
              "inertia_offdiag")

    def state(self):
        """The tracker's own attributes as JSON-able values (the bodies are in the scene)."""
        out = {}
        for name in self._STATE:
            value = getattr(self, name)
            if isinstance(value, (Vector3, np.ndarray)):
                value = [float(value[0]), float(value[1]), float(value[2])]
            out[name] = value
        return out

    @classmethod
    def from_state(cls, record, state):
        """The tracker of an intruder already in the scene (a loaded settled state), from :meth:`state`."""
        self = cls.__new__(cls)
        self.shape = shape_for(record)
        self.clump_id = int(state["clump_id"])
        self.member_ids = [int(i) for i in state["member_ids"]]
        self.target_mass = float(state["target_mass"])
        self.reach = float(state["reach"])
        self.axis_local = _vec(state["axis_local"])
        self.centre_local = _vec(state["centre_local"])
        self.com_offset = np.array(state["com_offset"], dtype=float)
        self.inertia_offdiag = float(state["inertia_offdiag"])
        return self

    def _set_mass_and_inertia(self, clump, rot):
        """Uniform-body mass and inertia, in the clump's principal frame."""
        inertia_world = rot.dot(self.shape.inertia * self.target_mass).dot(rot.T)
        r_local = np.array(clump.state.ori.toRotationMatrix(), dtype=float).reshape(3, 3)
        local = r_local.T.dot(inertia_world).dot(r_local)
        clump.state.mass = self.target_mass
        clump.state.inertia = Vector3(float(local[0, 0]), float(local[1, 1]), float(local[2, 2]))
        # off-diagonal terms would mean the member lattice and the envelope
        # have different principal axes; they are zero by symmetry here
        self.inertia_offdiag = float(np.abs(local - np.diag(np.diag(local))).max() / max(np.diag(local)))

    @property
    def mass(self):
        """The clump's mass (kg)."""
        return O.bodies[self.clump_id].state.mass

    def centre(self):
        """Geometric centre (ring not counted) in world coordinates (ndarray, m)."""
        st = O.bodies[self.clump_id].state
        return _arr(st.pos + st.ori * self.centre_local)

    def axis(self):
        """The intruder's own axis in world coordinates (unit ndarray)."""
        return _arr(O.bodies[self.clump_id].state.ori * self.axis_local)

    def tilt(self):
        """(tilt from vertical, azimuth), degrees."""
        return intruder_geometry.tilt_and_azimuth(self.axis())

    def _box_corners(self):
        """The eight corners of every box member (Vector3, world)."""
        points = []
        for i in self.member_ids:
            b = O.bodies[i]
            if isinstance(b.shape, Box):
                e, q = b.shape.extents, b.state.ori
                points.extend(b.state.pos + q * Vector3(sx * e[0], sy * e[1], sz * e[2])
                              for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1))
        return points

    def _span(self, axis):
        """(lowest, highest) coordinate along ``axis`` of the members' surfaces (m).

        A sphere reaches its radius beyond its centre whatever the turn; a
        box reaches its furthest corner.
        """
        lo, hi = math.inf, -math.inf
        for i in self.member_ids:
            b = O.bodies[i]
            if not isinstance(b.shape, Box):
                c, r = b.state.pos[axis], b.shape.radius
                lo, hi = min(lo, c - r), max(hi, c + r)
        for p in self._box_corners():
            lo, hi = min(lo, p[axis]), max(hi, p[axis])
        return lo, hi

    def lowest_point(self):
        """Lowest member surface point, z (m): the base, or the feet of a Ring."""
        return self._span(2)[0]

    def x_extent(self):
        """(lowest, highest) x of the members' surfaces (m)."""
        return self._span(0)

    def rim_speed(self):
        """Upper bound of the speed of any point of the intruder (m/s)."""
        st = O.bodies[self.clump_id].state
        return st.vel.norm() + st.angVel.norm() * self.reach

    def contacts(self):
        """Number of real contacts on the intruder's members."""
        n = 0
        for i in self.member_ids:
            n += len(O.interactions.withBody(i))
        return n

    def kinetic_energy(self):
        """Translational plus rotational kinetic energy of the clump (J)."""
        st = O.bodies[self.clump_id].state
        # angular velocity in the principal frame, where the inertia is diagonal
        w = st.ori.conjugate() * st.angVel
        rot = 0.5 * (st.inertia[0] * w[0] ** 2 + st.inertia[1] * w[1] ** 2 + st.inertia[2] * w[2] ** 2)
        return 0.5 * st.mass * st.vel.squaredNorm() + rot

    def speed(self):
        """Speed of the clump's centre of mass (m/s)."""
        return O.bodies[self.clump_id].state.vel.norm()


def placement_centre(record, shape, surface_z_at):
    """Where to put the geometric centre: box centre, lowest point drop_height above the surface.

    Parameters
    ----------
    record : dict
    shape : intruder_geometry.IntruderShape
    surface_z_at : callable
        ``surface_z_at(x, y, half_width, half_depth)`` -> local surface height.
    """
    from scene import box_width_y
    x, y = record["box_x"] / 2.0, box_width_y(record) / 2.0
    rot = intruder_geometry.rotation_y(record["initial_tilt"])
    lo, hi = shape.bounds(rot)
    half_w = max(-lo[0], hi[0])
    half_d = max(-lo[1], hi[1])
    lowest = lo[2]
    surface = surface_z_at(x, y, half_w, half_d)
    return np.array([x, y, surface + record["drop_height"] - lowest])
