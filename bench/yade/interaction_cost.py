"""Inside YADE: the CPU cost of one interaction a step, by kind, with the project's contact law.

    yade -j1 -n -x bench/yade/interaction_cost.py [STEPS] [REPEATS]

A shaking step is the InteractionLoop over every interaction the collider
made (docs/performance.md section 12): the real contacts, and the pairs
whose enlarged bounds overlap but whose surfaces do not touch, which the
geometry functor tests and rejects every step.  This times the loop on
fixed scenes with one kind of interaction each, all with the project's
material (``scene.viscel_material``) and engines, nothing moving (so
the collider never reruns and only the loop is timed):

- ``sphere-sphere real``: 4 mm spheres on a simple cubic lattice, each
  touching its six neighbours;
- ``sphere-sphere candidate``: the same lattice opened to 4.3 mm with the
  bounds enlarged to overlap: pairs tested and rejected;
- ``sphere-wall real``: a layer of spheres resting on the floor (a YADE Wall);
- ``sphere-polyhedron real``: spheres touching the base and the side of a
  smooth 3D No-ring (the project's prism, 36 sides for 32 mm on 4 mm
  grains) from outside;
- ``sphere-polyhedron candidate``: spheres in the corners of the prism's
  bounding box, not touching it.

Prints ``COST kind interactions us/interaction-step`` per repeat (CPU
time of the process), and the median.
"""

import math
import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

from results_schema import parameters  # noqa: E402
import intruder_geometry  # noqa: E402
import scene  # noqa: E402

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
RECORD = parameters.normalize({"geometry": "3d", "intruder_diameter": 0.032, "intruder_height": 0.032,
                               "box_x": 0.112, "box_y": 0.08, "n_grains": 8200,
                               "verlet_distance": 0.1})
R = 0.002


def fresh(verlet=0.1):
    O.reset()
    material = scene.make_material(RECORD)
    scene.make_engines(RECORD, 0.0, verlet, RECORD["timestep_fraction"])
    # no NewtonIntegrator: nothing moves, the collider never reruns, and a step is the loop (and the force
    # reset); without it the collider has no Verlet distance, so the spheres' bounds are enlarged instead
    O.engines = [e for e in O.engines if e.label != "newton"]
    collider = scene.engine("collider")
    collider.verletDist = 0.0
    for functor in collider.boundDispatcher.functors:
        if hasattr(functor, "aabbEnlargeFactor"):
            functor.aabbEnlargeFactor = 1.0 + verlet
    return material


def fixed(body):
    return body


def lattice(spacing, verlet):
    material = fresh(verlet)
    n = 12
    O.bodies.append([fixed(utils.sphere(Vector3(i * spacing, j * spacing, k * spacing), R, material=material))
                     for i in range(n) for j in range(n) for k in range(n)])


def floor_layer():
    material = fresh()
    O.bodies.append(utils.wall(0.0, axis=2, sense=1, material=material))
    n = 30
    # each sphere 1 um into the floor, 4.5 mm apart (bounds 4.4 mm wide): its only interaction is the wall
    O.bodies.append([fixed(utils.sphere(Vector3(i * 0.0045, j * 0.0045, R - 1e-6), R, material=material))
                     for i in range(n) for j in range(n)])


def prism(touching):
    from intruder import _polyhedron
    material = fresh()
    shape_sides = intruder_geometry.polygon_sides(0.016, intruder_geometry.SINK_TOLERANCE * 0.0032)
    big_r, h = 0.016, 0.032
    vertices = [(big_r * math.cos(2 * math.pi * k / shape_sides), big_r * math.sin(2 * math.pi * k / shape_sides), z)
                for z in (-h / 2.0, h / 2.0) for k in range(shape_sides)]
    poly = _polyhedron(vertices, material)
    poly.state.mass = 1.0
    poly.state.inertia = Vector3(1, 1, 1)
    fixed(poly)
    O.bodies.append(poly)
    spheres = []
    if touching:
        # on the base, 4.5 mm apart inside the polygon's inscribed circle, and on every other side at three
        # heights 8 mm apart (no two spheres' bounds overlap: the polyhedron is their one interaction)
        inner = big_r * math.cos(math.pi / shape_sides)
        for i in range(-3, 4):
            for j in range(-3, 4):
                x, y = i * 0.0045, j * 0.0045
                if math.hypot(x, y) < inner - R:
                    spheres.append((x, y, -h / 2.0 - R + 1e-6))
        for k in range(0, shape_sides, 2):
            a = 2 * math.pi * (k + 0.5) / shape_sides  # the middle of a side
            for z in (-0.008, 0.0, 0.008):
                spheres.append(((inner + R - 1e-6) * math.cos(a), (inner + R - 1e-6) * math.sin(a), z))
    else:
        # in the corners of the bounding box, clear of the prism, inside its bounds
        c = big_r - 0.6 * R
        for sx in (-1, 1):
            for sy in (-1, 1):
                for z in (-0.012, -0.004, 0.004, 0.012):
                    spheres.append((sx * c, sy * c, z))
    O.bodies.append([fixed(utils.sphere(Vector3(*p), R, material=material)) for p in spheres])


SCENES = [("sphere-sphere real", lambda: lattice(2 * R - 2e-6, 0.1), "Sphere-Sphere"),
          ("sphere-sphere candidate", lambda: lattice(0.0043, 0.2), "Sphere-Sphere"),
          ("sphere-wall real", floor_layer, "Sphere-Wall"),
          ("sphere-polyhedron real", lambda: prism(True), "Polyhedra-Sphere"),
          ("sphere-polyhedron candidate", lambda: prism(False), "Polyhedra-Sphere")]


def census(kind):
    n = real = 0
    for i in O.interactions.all(onlyReal=False):
        a, b = O.bodies[i.id1], O.bodies[i.id2]
        if "-".join(sorted((a.shape.__class__.__name__, b.shape.__class__.__name__))) == kind:
            n += 1
            real += int(i.isReal)
    return n, real


def other_kinds():
    kinds = {}
    for i in O.interactions.all(onlyReal=False):
        a, b = O.bodies[i.id1], O.bodies[i.id2]
        key = "-".join(sorted((a.shape.__class__.__name__, b.shape.__class__.__name__)))
        kinds[key] = kinds.get(key, 0) + 1
    return kinds


results = dict((name, []) for name, _, _ in SCENES)
for rep in range(repeats):
    for name, build, kind in SCENES:
        build()
        O.run(20, True)  # the collider's first sort, the interactions made
        n, real = census(kind)
        others = other_kinds()
        c0 = time.process_time()
        O.run(steps, True)
        cpu = (time.process_time() - c0) / steps
        per = 1e6 * cpu / max(1, n)
        results[name].append((per, cpu, n, real))
        print("COST repeat %d %-28s interactions %5d (real %5d, all kinds %s) %.3f ms/step %.3f us/interaction-step "
              "(bodies %d)" % (rep, name, n, real, others, 1e3 * cpu, per, len(O.bodies)))
        sys.stdout.flush()
# the lattice's real contacts come with candidate-only pairs (diagonal neighbours): their cost is the
# candidate scene's per pair, taken off
def median(values):
    v = sorted(values)
    return v[len(v) // 2]


for name, _, _ in SCENES:
    per = [r[0] for r in results[name]]
    print("COST median %-28s %.3f us/interaction-step (%s)" % (name, median(per), " ".join("%.3f" % x for x in per)))
candidate = median([r[0] for r in results["sphere-sphere candidate"]])
real = [1e6 * (cpu - 1e-6 * candidate * (n - nr)) / nr for _, cpu, n, nr in results["sphere-sphere real"]]
print("COST median %-28s %.3f us/interaction-step (%s), the lattice's candidate-only pairs taken off at %.3f us"
      % ("sphere-sphere real contact", median(real), " ".join("%.3f" % x for x in real), candidate))
