"""YADE check: a corner of the smooth 2D intruder (YADE boxes) turning into a grain at rest.

Run as ``yade -n -x tests/yade_checks/check_smooth2d.py OUT.json``.

The smooth intruder of the plane is one YADE ``Box`` for the square and one
per foot, clumped.  It is held in place and turned about its centre of
mass at a topple rate ``omega`` (5 and 10 rad/s), nothing else moving, with
the shaking's engines (the default time step and Verlet distance).  A grain
(the bed's smallest), held at rest, waits in the path of one of the
body's corners, just ahead of where that corner is after the body has
turned by ``angle`` (plus a fraction of a step's turn, a different one per
angle): the ``bottom`` corner (the square's bottom-left one, or the Ring's
left foot's) or the ``top`` one (the square's top-left one: the Ring's is
on a box whose centre hardly moves).  For each variant and angle the check
writes the overlap and the normal force of the first contact YADE makes
(None: the corner went through the grain unseen):

- ``project``: the scene the project builds (:mod:`intruder`, :mod:`scene`);
- ``default sweep``: the same with YADE's default per-body sweep
  (``targetInterv = 100``: each body's bounds enlarged by its own motion);
- ``no trackers``: the same without the clump's non-member bodies (the
  trackers of ``Intruder._carriers``, if there are any) in the collider.

Per case it also writes ``per_step``, how far the corner moves in one time
step (``omega`` x its distance from the centre of mass x dt): a contact seen
in time has an overlap of at most that.  ``face`` is the reference: the same
grain coming at the corner's speed onto the middle of the fixed body's top
face, its overlap and normal force at first contact.
"""

import json
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, utils  # noqa: E402
from yade.minieigenHP import Quaternion, Vector3  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
from intruder import Intruder  # noqa: E402

out = sys.argv[1]
CENTRE = (0.05, 0.002, 0.05)
BASE = {"geometry": "plane", "intruder_surface": "smooth", "n_grains": 300, "box_x": 0.10,
        "intruder_diameter": 0.02, "intruder_height": 0.02}
OMEGAS = (5.0, 10.0)  # rad/s: a toppling intruder's rate
ANGLES = (0.3, 0.4, 0.5, 0.6, 0.7)  # rad: the corner then is well outside the upright body's bounds
VARIANTS = ("project", "default sweep", "no trackers")


def build(intruder):
    """A fresh scene with the fixed smooth intruder at CENTRE and the shaking's engines, no gravity."""
    O.reset()
    record = parameters.normalize(dict(BASE, intruder=intruder, bed_cache="none"))
    material = scene.make_material(record)
    intr = Intruder(record, material, CENTRE, bulk_density=600.0)
    clump = O.bodies[intr.clump_id]
    clump.state.blockedDOFs = "xyzXYZ"  # its motion is imposed
    r = record["grain_diameter"] * (1.0 - record["grain_spread"]) / 2.0
    return record, intr, clump, material, r


def engines(record, variant, intr):
    if variant == "no trackers":
        for i in O.bodies[intr.clump_id].shape.members.keys():
            if i not in intr.member_ids:
                O.bodies[i].bounded = False  # before any bound exists: the collider never sees them
    scene.make_shaking_engines(record)
    if variant == "default sweep":
        scene.engine("collider").targetInterv = 100  # YADE's default
    scene.engine("newton").gravity = Vector3(0, 0, 0)


def first_contact(g, steps):
    """Step until grain ``g`` has a real contact: (overlap, normal force), or (None, None)."""
    for _ in range(steps):
        O.step()
        real = [i for i in O.interactions.withBody(g) if i.isReal]
        if real:
            return (max(i.geom.penetrationDepth for i in real), max(i.phys.normalForce.norm() for i in real))
    return None, None


def corner_arm(intr, which):
    """The ``bottom``-left or ``top``-left corner of the boxes from the centre of mass, in the x-z plane."""
    pos = O.bodies[intr.clump_id].state.pos
    sign = 1.0 if which == "bottom" else -1.0
    corner = min(intr._box_corners(), key=lambda p: p[0] + sign * p[2])
    return Vector3(corner[0] - pos[0], 0.0, corner[2] - pos[2])


def turning(intruder, corner, variant, omega, angle):
    """(overlap, force) of the first contact of the turning corner with the waiting grain, and per_step."""
    record, intr, clump, material, r = build(intruder)
    engines(record, variant, intr)
    pos = clump.state.pos
    arm = Quaternion(Vector3(0, 1, 0), angle) * corner_arm(intr, corner)
    ahead = Vector3(0, 1, 0).cross(arm)  # the corner's direction of motion there
    ahead.normalize()
    target = pos + arm
    g = O.bodies.append(utils.sphere(target + ahead * r, r, material=material))
    O.bodies[g].state.blockedDOFs = "xyzXYZ"
    clump.state.angVel = Vector3(0, omega, 0)
    got = first_contact(g, int(1.5 * angle / omega / O.dt))
    return got, omega * arm.norm() * O.dt


def face(intruder, speed):
    """(overlap, force) of the first contact of the grain coming at ``speed`` onto the top face."""
    record, intr, clump, material, r = build(intruder)
    engines(record, "project", intr)
    top = intr._span(2)[1]
    g = O.bodies.append(utils.sphere((CENTRE[0] + 1e-4, CENTRE[1], top + r + 20.5 * O.dt * speed), r,
                                     material=material))
    O.bodies[g].state.blockedDOFs = "xyXYZ"
    O.bodies[g].state.vel = Vector3(0, 0, -speed)
    return first_contact(g, 100)


result = {}
DT = parameters.DEFAULTS["timestep_fraction"] * parameters.DEFAULTS["contact_time"]  # the shaking's
for intruder in ("noring", "ring"):
    for corner in ("bottom", "top"):
        for omega in OMEGAS:
            row = {"angles": [a + (k + 0.5) / len(ANGLES) * omega * DT for k, a in enumerate(ANGLES)]}
            for variant in VARIANTS:
                got = [turning(intruder, corner, variant, omega, a) for a in row["angles"]]
                row[variant] = {"overlap": [o for (o, _), _ in got], "force": [f for (_, f), _ in got]}
                row["per_step"] = got[0][1]
            intr = build(intruder)[1]
            row["trackers"] = len(O.bodies[intr.clump_id].shape.members) - len(intr.member_ids)
            speed = omega * corner_arm(intr, corner).norm()
            overlap, force = face(intruder, speed)
            row["face"] = {"speed": speed, "overlap": overlap, "force": force, "per_step": speed * O.dt}
            result["%s %s omega=%g" % (intruder, corner, omega)] = row

with open(out, "w") as f:
    json.dump(result, f, indent=1)
print(json.dumps(result, indent=1))
