"""YADE check: the smooth 3D intruder (convex polyhedra) as YADE 2023.02a builds and meets it.

Run as ``yade -n -x tests/yade_checks/check_smooth3d.py OUT.json``.  Writes,
as JSON:

- ``bodies``: per smooth intruder (No-ring and Ring, upright and built
  tilted): its polyhedra, the clump's mass against the isodense target,
  the offset of YADE's centre of mass from the envelope's, the off-diagonal
  inertia left in the clump's principal frame, the lowest point, x extent
  and tilt read back, the same after the scene is saved and loaded again
  (the settled-state cache), and how far a polyhedron vertex moved then;
- ``member_inertia``: the tilt of the principal axis YADE gives a clump
  whose one massive (non-spherical) member is turned by +30 degrees about y:
  -30 means YADE turns a member's inertia the wrong way (why the mass
  rides on point masses, ``Intruder._carriers``);
- ``rim``: the contacts of a grain touching the base's rim edge from
  outside: with the polyhedron, and with two YADE Facets meeting there;
- ``turning``: a grain waits where a corner of the base will be after the
  intruder has turned by 0.5 rad about its centre, nothing else moving:
  the overlap when YADE first sees the contact, with the project's engines
  (trackers and the whole Verlet distance for every body), with YADE's
  default per-body sweep, and without the trackers;
- ``contact``: a grain-polyhedron contact's stiffness against the one of a
  grain against a body of the clump's mass, and its friction with
  ``intruder_friction`` = 0.5;
- ``collision``: restitution and duration of a grain hitting the top face
  of the free intruder at rest (no gravity), for four impact phases.
"""

import json
import math
import os
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

import numpy as np  # noqa: E402
from yade import O, utils  # noqa: E402
from yade.minieigenHP import Quaternion, Vector3  # noqa: E402
from yade.wrapper import (Bo1_Facet_Aabb, Bo1_Sphere_Aabb, ForceResetter, Ig2_Facet_Sphere_ScGeom,  # noqa: E402
                          InsertionSortCollider, InteractionLoop, Ip2_ViscElMat_ViscElMat_ViscElPhys,
                          Law2_ScGeom_ViscElPhys_Basic, NewtonIntegrator)

from results_schema import parameters  # noqa: E402
import contact_law  # noqa: E402
import scene  # noqa: E402
from intruder import Intruder  # noqa: E402

out = sys.argv[1]
CENTRE = (0.05, 0.05, 0.05)
BASE = {"geometry": "3d", "intruder_surface": "smooth", "intruder_diameter": 0.016, "intruder_height": 0.016}
SPEED = 0.2  # m/s, about the peak wall speed at Gamma = 0.6
result = {}


def build(extra=None, friction=False):
    """A fresh scene with one smooth intruder at CENTRE; returns (record, intruder, grain material)."""
    O.reset()
    record = parameters.normalize(dict(BASE, **(extra or {})))
    grains = scene.make_material(record)
    material = scene.make_intruder_material(record) if friction else grains
    intr = Intruder(record, material, CENTRE, bulk_density=600.0)
    return record, intr, grains


def world_vertices(intr):
    """The intruder's polyhedron vertices, world frame, sorted (ndarray)."""
    v = intr._polyhedron_vertices()
    return v[np.lexsort(v.T[::-1])]


# --- the bodies, and a save and load ---
bodies = []
for intruder, tilt in (("noring", 0.0), ("ring", 0.0), ("ring", 20.0)):
    record, intr, _ = build({"intruder": intruder, "initial_tilt": tilt})
    clump = O.bodies[intr.clump_id]
    rot = np.array([[math.cos(math.radians(tilt)), 0, math.sin(math.radians(tilt))], [0, 1, 0],
                    [-math.sin(math.radians(tilt)), 0, math.cos(math.radians(tilt))]])
    expected_low = min((CENTRE + intr.shape.vertices().dot(rot.T))[:, 2])
    before = world_vertices(intr)
    row = {"intruder": intruder, "tilt_built": tilt, "n_members": len(intr.member_ids),
           "n_clump_members": len(clump.shape.members),
           "polyhedra": len(intr.shape.polyhedra), "sides": len(intr.shape.polyhedra[0]) // 2,
           "mass": clump.state.mass, "target_mass": intr.target_mass,
           "com_offset": float(np.abs(intr.com_offset).max()), "inertia_offdiag": intr.inertia_offdiag,
           "lowest_point": intr.lowest_point(), "expected_lowest_point": float(expected_low),
           "x_extent": list(intr.x_extent()), "tilt": intr.tilt()[0]}
    path = os.path.join(tempfile.mkdtemp(), "state.yade.bz2")
    state = intr.state()
    O.save(path)
    O.load(path)
    again = Intruder.from_state(record, state)
    row.update({"loaded_lowest_point": again.lowest_point(), "loaded_x_extent": list(again.x_extent()),
                "loaded_vertex_shift": float(np.abs(world_vertices(again) - before).max())})
    bodies.append(row)
result["bodies"] = bodies

# --- YADE's clump of one massive member turned by +30 degrees about y ---
O.reset()
material = O.materials.append(scene.viscel_material(parameters.normalize({}), 0.3, "grains"))
members = []
for k, offset in enumerate((-0.01, 0.01)):
    b = utils.box(center=(0.05 + offset, 0.05, 0.05), extents=(0, 0, 0), material=material)
    b.bounded = False
    b.state.mass = 1.0 if k == 0 else 1e-12
    b.state.inertia = Vector3(1.0, 2.0, 3.0)  # its own axis z: the largest moment
    b.state.ori = Quaternion(Vector3(0, 1, 0), math.radians(30.0))
    members.append(b)
cid, _ = O.bodies.appendClumped(members)
clump = O.bodies[cid]
axes = np.array(clump.state.ori.toRotationMatrix(), dtype=float).reshape(3, 3)
largest = axes[:, int(np.argmax([clump.state.inertia[i] for i in range(3)]))]
largest = largest * np.sign(largest[2])
result["member_inertia"] = {"turned_by": 30.0, "principal_axis_tilt": math.degrees(math.atan2(largest[0], largest[2]))}

# --- a grain on the base's rim edge, from outside and below ---
record, intr, grains = build()
scene.make_engines(record, 0.0)
O.bodies[intr.clump_id].state.blockedDOFs = "xyzXYZ"
r = record["grain_diameter"] * (1.0 - record["grain_spread"]) / 2.0
big_r, height = record["intruder_diameter"] / 2.0, record["intruder_height"]
sides = len(intr.shape.polyhedra[0]) // 2
half = math.pi / sides  # the middle of the first side
gap = r - 1e-6          # the grain's centre 1 um nearer the edge than its radius
edge = np.array([big_r * math.cos(half) * math.cos(half), big_r * math.cos(half) * math.sin(half), -height / 2.0])
out_dir = np.array([math.cos(half), math.sin(half), -1.0]) / math.sqrt(2.0)
g = O.bodies.append(utils.sphere(tuple(np.array(CENTRE) + edge + gap * out_dir), r, material=grains))
O.bodies[g].state.blockedDOFs = "xyzXYZ"
O.run(2, True)
rim = {"polyhedron": len([i for i in O.interactions.withBody(g) if i.isReal])}
O.reset()
material = O.materials.append(scene.viscel_material(record, 0.3, "grains"))
p0 = np.array(CENTRE) + np.array([big_r * math.cos(0), big_r * math.sin(0), -height / 2.0])
p1 = np.array(CENTRE) + np.array([big_r * math.cos(2 * half), big_r * math.sin(2 * half), -height / 2.0])
facets = [utils.facet([tuple(p0), tuple(p1), CENTRE[:2] + (CENTRE[2] - height / 2.0,)], material=material),
          utils.facet([tuple(p0), tuple(p1), tuple(p1 + np.array([0, 0, height]))], material=material)]
O.bodies.append(facets)
g = O.bodies.append(utils.sphere(tuple(np.array(CENTRE) + edge + gap * out_dir), r, material=material))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb()]),
             InteractionLoop([Ig2_Facet_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
                             [Law2_ScGeom_ViscElPhys_Basic()]),
             NewtonIntegrator(gravity=(0, 0, 0))]
O.dt = 1e-6
O.run(2, True)
rim["facets"] = len([i for i in O.interactions.withBody(g) if i.isReal])
result["rim"] = rim


# --- a corner turning into a waiting grain ---
def turning(variant, angle):
    """The overlap when YADE first sees a grain waiting where a base corner is after turning by ``angle``."""
    record, intr, grains = build()
    if variant == "no trackers":
        for i in O.bodies[intr.clump_id].shape.members.keys():
            if i not in intr.member_ids:
                O.bodies[i].bounded = False  # before any bound exists: the collider never sees them
    scene.make_engines(record, 0.0, verlet_distance=0.05)
    if variant == "default sweep":
        scene.engine("collider").targetInterv = 100  # YADE's default: each body's sweep from its own motion
    scene.engine("newton").gravity = Vector3(0, 0, 0)
    clump = O.bodies[intr.clump_id]
    clump.state.blockedDOFs = "xyzXYZ"
    omega = 2.0
    clump.state.angVel = Vector3(0, omega, 0)  # imposed: its DOFs are blocked
    corner = Vector3(-big_r, 0, -height / 2.0)  # it moves out along -x as the body turns about +y
    target = Vector3(*CENTRE) + Quaternion(Vector3(0, 1, 0), angle) * corner
    g = O.bodies.append(utils.sphere(target + Vector3(-r, 0, 0), r, material=grains))
    O.bodies[g].state.blockedDOFs = "xyzXYZ"
    for _ in range(int(1.5 * angle / omega / O.dt)):
        O.step()
        real = [i for i in O.interactions.withBody(g) if i.isReal]
        if real:
            return max(i.geom.penetrationDepth for i in real)
    return None  # the corner went through the grain unseen


ANGLES = (0.3, 0.4, 0.5, 0.6, 0.7)
# how far a corner (the furthest point from the centre) moves in one step
PER_STEP = 2.0 * math.hypot(big_r, height / 2.0) * parameters.PREPARATION_TIMESTEP_FRACTION * \
    parameters.DEFAULTS["contact_time"]
result["turning"] = {"angles": ANGLES, "overlap_per_step": PER_STEP}
for variant in ("project", "default sweep", "no trackers"):
    result["turning"][variant] = [turning(variant, a) for a in ANGLES]

# --- one contact's stiffness and friction ---
contact = {}
for friction in (False, True):
    record, intr, grains = build({"intruder_friction": 0.5} if friction else None, friction=friction)
    scene.make_engines(record, 0.0)
    O.bodies[intr.clump_id].state.blockedDOFs = "xyzXYZ"
    top = intr._span(2)[1]
    g = O.bodies.append(utils.sphere((CENTRE[0] + 0.001, CENTRE[1] + 0.0007, top + r - 1e-7), r, material=grains))
    O.bodies[g].state.blockedDOFs = "xyzXYZ"
    O.run(2, True)
    (i,) = [i for i in O.interactions.withBody(g) if i.isReal]
    m, big_m = O.bodies[g].state.mass, O.bodies[intr.clump_id].state.mass
    tc, en = contact_law.yade_parameters(record["contact_time"], record["restitution"])
    expected = (math.pi ** 2 + math.log(en) ** 2) / tc ** 2 * m * big_m / (m + big_m)
    key = "intruder_friction_0.5" if friction else "default"
    contact[key] = {"kn": i.phys.kn, "expected_kn": expected, "friction": i.phys.tangensOfFrictionAngle,
                    "normal": [i.geom.normal[k] for k in range(3)]}
result["contact"] = contact


# --- a grain hitting the top face ---
def collision(phase):
    record, intr, grains = build()
    scene.make_engines(record, 0.0)
    scene.engine("newton").gravity = Vector3(0, 0, 0)
    clump = O.bodies[intr.clump_id]
    top = intr._span(2)[1]
    gap = (20.0 + phase) * O.dt * SPEED
    # on the axis, but for 10-20 um off any diagonal of the face's triangulation: no torque to speak of
    g = O.bodies.append(utils.sphere((CENTRE[0] + 1e-5, CENTRE[1] + 2e-5, top + r + gap), r, material=grains))
    grain = O.bodies[g]
    grain.state.vel = Vector3(0, 0, -SPEED)

    def overlap():
        return r - (grain.state.pos[2] - intr._span(2)[1])

    def speed():  # approach speed of the contact points
        point = grain.state.pos - Vector3(0, 0, r)
        v_point = clump.state.vel + clump.state.angVel.cross(point - clump.state.pos)
        return v_point[2] - grain.state.vel[2]

    v_in, previous, t_start, t_end, before = speed(), overlap(), None, None, None
    for _ in range(20000):
        O.run(1, True)
        now = overlap()
        if t_start is None and previous <= 0.0 < now:
            t_start = O.time - O.dt * now / (now - previous)
        real = [i for i in O.interactions.withBody(g) if i.isReal]
        if t_start is not None and real:
            force = real[0].phys.kn * now + real[0].phys.cn * speed()
            if before is not None and before > 0.0 >= force:
                t_end = O.time - O.dt * (-force) / (before - force)
                break
            before = force
        previous = now
    for _ in range(20000):
        O.run(1, True)
        if overlap() < 0:
            break
    O.run(1, True)
    return -speed() / v_in, t_end - t_start, record


rows = [collision(phase) for phase in (0.125, 0.375, 0.625, 0.875)]
result["collision"] = {"restitution": [e for e, _, _ in rows], "contact_time": [t for _, t, _ in rows],
                       "restitution_parameter": rows[0][2]["restitution"],
                       "contact_time_parameter": rows[0][2]["contact_time"]}

with open(out, "w") as f:
    json.dump(result, f, indent=1)
print(json.dumps(result))
