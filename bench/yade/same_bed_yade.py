"""Inside YADE: the YADE side of bench/liggghts_same_bed.py (export the bed, time its shaking).

    yade -j1 -n -x bench/yade/same_bed_yade.py export BED.json FULL.json NX NY PACKING.json
    yade -j1 -n -x bench/yade/same_bed_yade.py time PACKING.json WARM STEPS PROFILE [ORDER]

``export`` deposits BED.json's bare bed with the project's own code
(:func:`simulation.prepare_bed`: deposited by :func:`scene.deposit_grains`,
or loaded from the record's ``bed_cache``), copies it NX x NY times side by
side to fill FULL.json's box (as bench/yade/profile_shake3d.py's ``--tile``
does), builds that scene with the project's material, walls and shaking
engines, takes one step, and writes PACKING.json: every grain's centre,
radius and mass, and the contact constants of the real grain-grain and
grain-wall interactions YADE made (kn, cn, ks, cs over the pair's reduced
mass; they must be the same for every pair, and equal to
``liggghts_same_bed.yade_contact_constants``, or the export fails).

``time`` builds the scene from PACKING.json (the grains at rest, no contact
history: the state LIGGGHTS starts from too), starts the walls' shaking at
full amplitude (:func:`scene.start_shaking`, no ramp), runs WARM steps, then
times STEPS steps of :func:`scene.advance` (the run loop's ``O.step()``), CPU
time of this process, then runs PROFILE more steps with ``O.timingEnabled``
for each engine's share.  ORDER ``sorted`` appends the grains in a spatial
order (cells of two diameters, z then y then x) instead of the deposit's
(the physics is the same; the bodies' ids and the interactions' order are
not).  Prints one line ``SAMEBED {json}``.
"""

import json
import math
import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402
from yade.wrapper import Sphere, Wall  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
import simulation  # noqa: E402


def read_record(path):
    with open(path) as f:
        return parameters.normalize(json.load(f))


def build(record, grains):
    """The scene of ``record``'s box with ``grains`` [(x, y, z, r)] at rest; returns the wall ids."""
    O.reset()
    material = scene.make_material(record)
    walls = scene.make_walls(record, material)
    O.bodies.append([utils.sphere(Vector3(x, y, z), r, material=material) for x, y, z, r in grains])
    scene.make_shaking_engines(record)
    return walls


def spatial_order(grains, cell):
    """``grains`` sorted by the cell (of side ``cell``) they are in: z, then y, then x."""
    def key(g):
        return (int(g[2] // cell), int(g[1] // cell), int(g[0] // cell))
    return sorted(grains, key=key)


def pair_constants():
    """kn, cn, ks, cs over the reduced mass, for the real grain-grain and grain-wall interactions."""
    found = {"grain-grain": [], "grain-wall": []}
    for i in O.interactions:
        if not i.isReal:
            continue
        a, b = O.bodies[i.id1], O.bodies[i.id2]
        kind = "grain-wall" if isinstance(a.shape, Wall) or isinstance(b.shape, Wall) else "grain-grain"
        m1, m2 = a.state.mass, b.state.mass
        mr = m1 * m2 / (m1 + m2)
        p = i.phys
        found[kind].append((p.kn / mr, p.cn / mr, p.ks / mr, p.cs / mr, p.tangensOfFrictionAngle))
    out = {}
    for kind, rows in found.items():
        if not rows:
            raise SystemExit("same_bed_yade.py: no real %s interaction to read the constants from" % kind)
        cols = list(zip(*rows))
        out[kind] = {"count": len(rows)}
        for name, col in zip(("kn_per_mass", "cn_per_mass", "ks_per_mass", "cs_per_mass", "friction"), cols):
            out[kind][name] = sum(col) / len(col)
            out[kind][name + "_spread"] = (max(col) - min(col)) / abs(out[kind][name])
    return out


def export(bed_path, full_path, nx, ny, out_path):
    bed, full = read_record(bed_path), read_record(full_path)
    t0 = time.time()
    simulation.prepare_bed(bed, out_path + ".h5", simulation.Result())
    small = [(b.state.pos[0], b.state.pos[1], b.state.pos[2], b.shape.radius) for b in O.bodies
             if isinstance(b.shape, Sphere) and not b.isClumpMember]
    # a grain touching a wall of the small box is its radius from it, so copies side by side do not overlap
    grains = [(x + i * bed["box_x"], y + j * bed["box_y"], z, r)
              for i in range(nx) for j in range(ny) for x, y, z, r in small]
    build(full, grains)
    O.step()
    masses = [b.state.mass for b in O.bodies if isinstance(b.shape, Sphere)]
    data = {"record": dict(full), "bed_record": dict(bed), "tiles": [nx, ny], "grains": grains,
            "masses": masses, "dt": O.dt, "verlet_absolute": scene.engine("collider").verletDist,
            "constants": pair_constants(), "export_wall_time": time.time() - t0}
    with open(out_path, "w") as f:
        json.dump(data, f)
    print("SAMEBED " + json.dumps({"exported": out_path, "grains": len(grains), "small_bed": len(small),
                                   "constants": data["constants"]}))


def profile(steps):
    """Each engine's share of ``steps`` steps (yade.timing's wall time), and the collider's runs."""
    O.timingEnabled = True
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    collider = scene.engine("collider")
    runs = collider.numAction
    scene.advance(steps)
    total = float(sum(e.execTime for e in O.engines)) or 1.0
    shares = dict((e.label or e.__class__.__name__, e.execTime / total) for e in O.engines)
    O.timingEnabled = False
    return {"shares": shares, "steps": steps, "collider_runs": collider.numAction - runs,
            "us_per_step": 1e-3 * total / steps}


def census(walls):
    """Interactions: all, real, and the real grain-grain and grain-wall contacts."""
    wall_set = set(walls)
    real_gg = real_gw = 0
    for i in O.interactions:
        if i.isReal:
            if i.id1 in wall_set or i.id2 in wall_set:
                real_gw += 1
            else:
                real_gg += 1
    return {"interactions": len(O.interactions), "real": O.interactions.countReal(),
            "real_grain_grain": real_gg, "real_grain_wall": real_gw}


def observables(walls):
    """Kinetic energy (translational), the grains' mean x velocity and height (mass-weighted), the walls' x."""
    wall_set = set(walls)
    ke = vx = z = mass = 0.0
    for b in O.bodies:
        if b.id in wall_set:
            continue
        v = b.state.vel
        ke += 0.5 * b.state.mass * v.squaredNorm()
        vx += b.state.mass * v[0]
        mass += b.state.mass
        z += b.state.mass * b.state.pos[2]
    return {"kinetic_energy": ke, "vcm_x": vx / mass, "mean_z": z / mass, "wall_x": O.bodies[walls[0]].state.pos[0]}


def timed(packing_path, warm, steps, profile_steps, order):
    with open(packing_path) as f:
        data = json.load(f)
    record = parameters.normalize(data["record"])
    grains = [tuple(g) for g in data["grains"]]
    if order == "sorted":
        grains = spatial_order(grains, 2.0 * record["grain_diameter"])
    walls = build(record, grains)
    amplitude = scene.start_shaking(record, walls)
    scene.advance(warm)
    collider = scene.engine("collider")
    runs = collider.numAction
    c0, w0 = time.process_time(), time.time()
    scene.advance(steps)
    cpu, wall = time.process_time() - c0, time.time() - w0
    result = {"code": "yade", "order": order, "grains": len(grains), "warm": warm, "steps": steps,
              "cpu": cpu, "wall": wall, "collider_runs": collider.numAction - runs, "dt": O.dt,
              "amplitude": amplitude, "time": O.time}
    result.update(census(walls))
    result.update(observables(walls))
    if profile_steps > 0:
        result["profile"] = profile(profile_steps)
    print("SAMEBED " + json.dumps(result))


if __name__ == "__main__":
    args = sys.argv[1:]
    if args and args[0] == "export" and len(args) == 6:
        export(args[1], args[2], int(args[3]), int(args[4]), args[5])
    elif args and args[0] == "time" and len(args) in (5, 6):
        timed(args[1], int(args[2]), int(args[3]), int(args[4]), args[5] if len(args) == 6 else "deposit")
    else:
        sys.exit(__doc__)
