"""The intruder as a YADE clump, and the tracker of its centre and tilt.

A clump's local axes are its principal axes of inertia, not the cylinder's
axis, so nothing here reads the clump's local z.  At creation we store the
intruder's axis and geometric centre in the clump's local frame; afterwards
``axis(t) = q(t) a_local`` and ``centre(t) = pos(t) + q(t) c_local``, i.e. both
follow the rotation since creation.

Mass and inertia are set explicitly (isodense by default): mass =
``density_ratio`` x the bed's measured bulk density x the envelope volume,
inertia that of the uniform envelope (:mod:`results_schema.intruder_geometry`),
expressed in the clump's principal frame.  The members (spheres, or the boxes or
polyhedra of a smooth intruder) keep the grain material, so their contacts
have the same stiffness as grain contacts.

A smooth intruder's clump also holds eight trackers, never in a contact,
whose motion makes the collider update the boxes' or polyhedra's bounds
when the body turns; a smooth 3D intruder's polyhedra carry no mass, and
six point masses, never in a contact either, give YADE its centre of mass
and principal axes (see :meth:`Intruder._carriers`).  Neither is one of
``member_ids``.
"""


import math

import numpy as np

from yade import O, utils
from yade.minieigenHP import Quaternion, Vector3
from yade.wrapper import Box, Sphere

from results_schema import intruder_geometry, shapes

try:
    from yade.wrapper import Polyhedra
except ImportError:  # a YADE built without CGAL has no polyhedra: only a smooth 3D intruder needs them
    Polyhedra = None


def shape_for(record):
    """The :class:`~results_schema.intruder_geometry.IntruderShape` of a parameter record.

    Its shape's envelope in the record's bed (:func:`results_schema.shapes.body`), as thick as the bed along y.
    """
    from scene import box_width_y
    return shapes.body(record, box_width_y(record))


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
        self.target_mass = record["density_ratio"] * bulk_density * self.shape.volume
        world = centre + self.shape.centers.dot(rot.T)
        members = [utils.sphere(_vec(p), self.shape.radius, material=material) for p in world]
        orientation = Quaternion(Vector3(0.0, 1.0, 0.0), math.radians(record["initial_tilt"]))
        for box_centre, half in self.shape.boxes:
            members.append(utils.box(center=_vec(centre + rot.dot(box_centre)), extents=_vec(half),
                                     orientation=orientation, material=material))
        for vertices in self.shape.polyhedra:
            members.append(_polyhedron(centre + vertices.dot(rot.T), material))
        carriers = self._carriers(centre, rot, material) if self.shape.is_smooth() else []
        self.clump_id, ids = O.bodies.appendClumped(members + carriers)
        self.member_ids = list(ids[:len(members)])  # the members that meet grains
        clump = O.bodies[self.clump_id]
        self._set_mass_and_inertia(clump, rot)
        import scene
        scene.set_contact_masses(clump_id=self.clump_id, member_ids=self.member_ids)
        # how far the clump's furthest member surface reaches from its centre of mass
        spheres = [O.bodies[i] for i in self.member_ids if isinstance(O.bodies[i].shape, Sphere)]
        self.reach = max([(b.state.pos - clump.state.pos).norm() + b.shape.radius for b in spheres]
                         + [(p - clump.state.pos).norm() for p in self._box_corners()]
                         + [float(np.linalg.norm(p - _arr(clump.state.pos))) for p in self._polyhedron_vertices()])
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

    def _carriers(self, centre, rot, material):
        """The trackers of a smooth clump, and the mass points of a clump of massless polyhedra (list of Body).

        YADE puts a clump at its members' centre of mass, along their
        principal axes of inertia, and asserts a positive mass (a clump of
        massless members aborts the process).  Polyhedra given their own
        mass would not do: YADE turns a non-spherical member's inertia the
        wrong way (checked in tests/yade_checks/check_smooth3d.py), so a
        clump built tilted would get principal axes tilted the other way.
        Six point masses
        (:meth:`intruder_geometry.IntruderShape.mass_points`, zero-size
        boxes without bounds: never in a contact) have the envelope's centre
        and inertia exactly, turned by their positions alone.

        The collider updates a body's bounds only when some body has moved
        further than its Verlet distance, and tracks positions alone: a box
        or a polyhedron turning about its own centre would reach past its
        stale bounds unseen (tests/yade_checks/check_smooth2d.py and
        check_smooth3d.py).  Eight trackers at the corners of the bounding
        box of the boxes or polyhedra (:meth:`intruder_geometry.IntruderShape.hull_corners`;
        zero-size boxes with bounds and mask 0, no mass: moved and tracked,
        never in a contact) move at least as far as any corner or vertex in
        any rigid motion, so they set the collider off first; the engines
        then give every body the whole Verlet distance
        (:func:`scene.make_engines`), so no corner has left its bounds.
        """
        out = []
        for p in (self.shape.mass_points() if self.shape.polyhedra else ()):
            b = utils.box(center=_vec(centre + rot.dot(p)), extents=Vector3(0.0, 0.0, 0.0), material=material)
            b.bounded = False
            b.state.mass = self.target_mass / 6.0
            b.state.inertia = Vector3(0.0, 0.0, 0.0)
            out.append(b)
        for p in self.shape.hull_corners():
            out.append(utils.box(center=_vec(centre + rot.dot(p)), extents=Vector3(0.0, 0.0, 0.0), material=material,
                                 mask=0))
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

    def _polyhedron_vertices(self):
        """The vertices of every polyhedron member, world frame (ndarray (k, 3), m; empty without polyhedra).

        From a table of the vertices in the clump's own frame, made once
        from the clump's record of its members (the same table after a
        saved state is loaded), turned by the clump's orientation: one
        matrix product, not a Python loop over hundreds of vertices at every
        record.
        """
        if getattr(self, "_local_vertices", None) is None:
            clump = O.bodies[self.clump_id]
            relative = clump.shape.members
            local = []
            for i in self.member_ids:
                b = O.bodies[i]
                if Polyhedra is not None and isinstance(b.shape, Polyhedra):
                    pos, ori = relative[i]
                    local.extend(_arr(pos + ori * v) for v in b.shape.v)
            self._local_vertices = np.array(local, dtype=float).reshape(-1, 3)
        if not len(self._local_vertices):
            return self._local_vertices
        st = O.bodies[self.clump_id].state
        rot = np.array(st.ori.toRotationMatrix(), dtype=float).reshape(3, 3)
        return _arr(st.pos) + self._local_vertices.dot(rot.T)

    def _span(self, axis):
        """(lowest, highest) coordinate along ``axis`` of the members' surfaces (m).

        A sphere reaches its radius beyond its centre whatever the turn; a
        box or a polyhedron reaches its furthest corner.
        """
        lo, hi = math.inf, -math.inf
        for i in self.member_ids:
            b = O.bodies[i]
            if isinstance(b.shape, Sphere):
                c, r = b.state.pos[axis], b.shape.radius
                lo, hi = min(lo, c - r), max(hi, c + r)
        for p in self._box_corners():
            lo, hi = min(lo, p[axis]), max(hi, p[axis])
        vertices = self._polyhedron_vertices()
        if len(vertices):
            lo, hi = min(lo, float(vertices[:, axis].min())), max(hi, float(vertices[:, axis].max()))
        return lo, hi

    def bounds(self):
        """(lowest, highest) corner of the bounding box of the members' surfaces (two ndarrays (3,), m)."""
        spans = [self._span(axis) for axis in range(3)]
        return np.array([s[0] for s in spans]), np.array([s[1] for s in spans])

    def meets_walls(self):
        """Whether every member has a contact with YADE's walls (spheres do; boxes and polyhedra do not)."""
        return all(isinstance(O.bodies[i].shape, Sphere) for i in self.member_ids)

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


def _polyhedron(vertices, material):
    """A massless convex polyhedron member with these world-frame vertices (see :meth:`Intruder._carriers`)."""
    if Polyhedra is None:
        raise RuntimeError("this YADE has no Polyhedra (it was built without CGAL): a smooth 3D intruder needs them")
    b = utils.polyhedron([_vec(v) for v in vertices], material=material)
    b.state.mass = 0.0
    b.state.inertia = Vector3(0.0, 0.0, 0.0)
    return b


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
