"""YADE check: one binary collision of each pair type, its restitution and duration.

Run as ``yade -n -x tests/yade_checks/check_collisions.py OUT.json [PARAMS.json] [--unfixed] [--model1]``.

Without gravity, a grain hits (a) a grain coming the other way, (b) the
floor wall, (c) the top face of an intruder clump at rest.  Each is stepped
one time step at a time; the overlap's zero crossings (interpolated between
steps) give the contact duration, and the relative normal velocity of the
two contact points before and after gives the restitution.  The scene is
built by the project's own ``scene`` and ``intruder`` modules, so what is
measured is what the runs use.

``--unfixed`` undoes :func:`scene.set_contact_masses` (walls of mass 0,
clump members with their own sphere mass): YADE's reduced mass is then
wrong for walls and clumps, which is the fault this check guards against.
``--model1`` also gives YADE the stated (tc, en) directly, as model 1 did, so
that its clipped dashpot restitutes more than stated: the contacts of model 1.
Writes, per pair type, ``restitution``, ``contact_time``, and the record's
``restitution`` and ``contact_time`` for comparison.
"""

import json
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
import intruder as intruder_module  # noqa: E402

args = [a for a in sys.argv[1:] if not a.startswith("--")]
MODEL1 = "--model1" in sys.argv[1:]
UNFIXED = "--unfixed" in sys.argv[1:] or MODEL1
out = args[0]
overrides = {}
if len(args) > 1:
    with open(args[1]) as f:
        overrides = json.load(f)
SPEED = 0.2  # m/s, about the peak wall speed at Gamma = 0.6
#: impact phases: where in a time step the contact begins (fractions of a step)
PHASES = (0.125, 0.375, 0.625, 0.875)
GAP = [0.0]  # the initial gap (m), set per phase


def fresh_scene(record):
    """An empty scene with the project's material and engines, without gravity."""
    O.reset()
    material = scene.make_material(record)
    if MODEL1:
        O.materials[material].tc = record["contact_time"]
        O.materials[material].en = record["restitution"]
    scene.make_engines(record, 0.0)
    scene.engine("newton").gravity = Vector3(0, 0, 0)
    return material


def unfix():
    """Give walls mass 0 and clump members their sphere mass, as YADE does by itself."""
    for b in O.bodies:
        if isinstance(b.shape, scene.Wall):
            b.state.mass = 0.0
        elif b.isClumpMember:
            r = b.shape.radius
            b.state.mass = O.materials[b.material.id].density * 4.0 / 3.0 * 3.141592653589793 * r ** 3


def collide(overlap, normal_speed, pair, max_steps=20000):
    """Step until the contact has opened again; return (restitution, contact_time).

    ``overlap()`` is > 0 while the bodies touch; ``normal_speed()`` is the
    approach speed of the contact points (> 0 approaching); ``pair`` the two
    body ids in contact.  The contact time is how long the normal force
    acts: from the first overlap to the zero of kn overlap + cn speed (the
    force YADE clips at zero), both interpolated between steps.
    """
    v_in = normal_speed()
    previous, t_start, t_end, force_before = overlap(), None, None, None
    for _ in range(max_steps):
        O.run(1, True)
        now = overlap()
        if t_start is None and previous <= 0.0 < now:
            t_start = O.time - O.dt * now / (now - previous)
        if t_start is not None:
            i = O.interactions[pair[0], pair[1]]
            if i is None or i.phys is None:  # the overlap begins: YADE makes the contact at the next step
                previous = now
                continue
            force = i.phys.kn * now + i.phys.cn * normal_speed()
            if force_before is not None and force_before > 0.0 >= force:
                t_end = O.time - O.dt * (-force) / (force_before - force)
                break
            force_before = force
        previous = now
    if t_end is None:
        raise RuntimeError("the contact did not end")
    for _ in range(max_steps):  # fly apart: the speeds no longer change
        O.run(1, True)
        if overlap() < 0:
            break
    O.run(1, True)
    return -normal_speed() / v_in, t_end - t_start


def grain_grain(record):
    material = fresh_scene(record)
    r = record["grain_diameter"] / 2.0
    a, b = O.bodies.append([utils.sphere((0.1, 0.1, 0.1), r, material=material),
                            utils.sphere((0.1 + 2 * r + GAP[0], 0.1, 0.1), r, material=material)])
    O.bodies[a].state.vel = Vector3(SPEED / 2, 0, 0)
    O.bodies[b].state.vel = Vector3(-SPEED / 2, 0, 0)

    def overlap():
        return 2 * r - (O.bodies[b].state.pos - O.bodies[a].state.pos).norm()

    def speed():
        return O.bodies[a].state.vel[0] - O.bodies[b].state.vel[0]
    return collide(overlap, speed, (a, b))


def grain_wall(record):
    material = fresh_scene(record)
    walls = scene.make_walls(record, material)
    floor = walls[0]
    if UNFIXED:
        unfix()
    r = record["grain_diameter"] / 2.0
    g = O.bodies.append(utils.sphere((record["box_x"] / 2, scene.box_width_y(record) / 2, r + GAP[0]), r,
                                     material=material))
    O.bodies[g].state.vel = Vector3(0, 0, -SPEED)

    def overlap():
        return r - (O.bodies[g].state.pos[2] - O.bodies[floor].state.pos[2])

    def speed():
        return -O.bodies[g].state.vel[2]
    return collide(overlap, speed, (floor, g))


def grain_intruder(record):
    material = fresh_scene(record)
    shape = intruder_module.shape_for(record)
    centre = (0.1, scene.box_width_y(record) / 2, 0.1)
    intr = intruder_module.Intruder(record, material, centre, 600.0, shape=shape)
    if UNFIXED:
        unfix()
    # the member at the top of the face, nearest the centre line
    top = max(O.bodies[i].state.pos[2] for i in intr.member_ids)
    member = min((i for i in intr.member_ids if abs(O.bodies[i].state.pos[2] - top) < 1e-9),
                 key=lambda i: abs(O.bodies[i].state.pos[0] - centre[0]))
    r = record["grain_diameter"] / 2.0
    rm = shape.radius
    m_pos = O.bodies[member].state.pos
    g = O.bodies.append(utils.sphere((m_pos[0], m_pos[1], m_pos[2] + rm + r + GAP[0]), r, material=material))
    O.bodies[g].state.vel = Vector3(0, 0, -SPEED)
    clump = O.bodies[intr.clump_id]

    def overlap():
        return r + rm - (O.bodies[g].state.pos - O.bodies[member].state.pos).norm()

    def speed():
        contact = O.bodies[member].state.pos + Vector3(0, 0, rm)
        v_point = clump.state.vel + clump.state.angVel.cross(contact - clump.state.pos)
        return v_point[2] - O.bodies[g].state.vel[2]
    return collide(overlap, speed, (member, g))


record = parameters.normalize(dict({"geometry": "quasi2d", "intruder_surface": "rough", "n_grains": 2000,
                                    "box_x": 0.3, "intruder_diameter": 0.04, "intruder_height": 0.04}, **overrides))
result = {"unfixed": UNFIXED, "model1": MODEL1, "restitution_parameter": record["restitution"],
          "contact_time_parameter": record["contact_time"], "dt": None}
for name, case in (("grain_grain", grain_grain), ("grain_wall", grain_wall), ("grain_intruder", grain_intruder)):
    rows = []
    for phase in PHASES:
        dt = record["timestep_fraction"] * record["contact_time"]
        GAP[0] = (20.0 + phase) * dt * SPEED  # 20 steps of flight, then the contact starts `phase` into a step
        rows.append(case(record))
    result[name] = {"restitution": [e for e, _ in rows], "contact_time": [tc for _, tc in rows]}
    result["dt"] = O.dt
with open(out, "w") as f:
    json.dump(result, f, indent=1)
print(json.dumps(result))
