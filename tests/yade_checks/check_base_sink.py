"""YADE check: how deep the smallest grain sinks into an intruder's base.

Run as ``yade -n -x tests/yade_checks/check_base_sink.py OUT.json``.  For each
intruder surface ('rough', 'smooth') it builds the paper's 2D No-ring (a
40 mm square in the plane), holds it fixed, turns gravity upwards, and lays
the bed's smallest grain (d (1 - spread) / 2 radius) against the base, once
under a member's centre and once between two members.  When the grain is at
rest, its sink is how far its centre is above (towards the body) where it
would sit on a flat plane at the envelope's base: 0 for a flat face (less
its contact overlap, also written), about (R + r) - sqrt(R^2 + 2 R r) between
two member spheres of radius r.  Writes, per surface, the largest sink, the
overlap of the contact, and the smallest grain's diameter, as JSON.

Then the same in 3D, for the experiment's 44 mm cylinder (presets/paper3d):

- ``rough3d``: under a member's centre and in the hollow between four
  members of the base's square lattice, where a grain nests
  (R + r) - sqrt((R + r)^2 - 2 r^2) deep;
- ``smooth3d``: under the smooth No-ring's base (one polyhedron) near its
  centre, half-way out and near the rim;
- ``ring3d``: under the smooth Ring's foot (one block per side of the
  polygon), on the seam between two blocks and in the middle of one.

Each 3D entry also lists the number of contacts holding the grain.
"""

import json
import math
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, utils  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
from intruder import Intruder, shape_for  # noqa: E402

out = sys.argv[1]
result = {}
for surface in ("rough", "smooth"):
    sinks, overlaps = [], []
    for offset in (0.0, 0.5):  # under a member's centre, between two members (in member diameters)
        O.reset()
        record = parameters.normalize({"geometry": "plane", "n_grains": 2000, "box_x": 0.30,
                                       "intruder_diameter": 0.04, "intruder_height": 0.04,
                                       "grain_spread": 0.2, "intruder_surface": surface, "bed_cache": "none"})
        material = scene.make_material(record)
        centre = (0.15, 0.0, 0.10)
        intruder = Intruder(record, material, centre, bulk_density=600.0)
        clump = O.bodies[intruder.clump_id]
        clump.state.blockedDOFs = "xyzXYZ"
        base = centre[2] - record["intruder_height"] / 2.0
        member = record["grain_diameter"] * record["member_diameter_ratio"]
        r = record["grain_diameter"] * (1.0 - record["grain_spread"]) / 2.0
        # the members' centres along x: the square's 10 of them, centred
        x = centre[0] + (0.5 + offset) * member
        grain = O.bodies.append(utils.sphere((x, 0.0, base - r - 1e-4), r, material=material))
        O.bodies[grain].state.blockedDOFs = "xyXZ"  # it falls straight, held under its spot
        scene.make_engines(record, 0.3)
        O.engines[-1].gravity = (0.0, 0.0, record["gravity"])
        O.run(20000, True)
        z = O.bodies[grain].state.pos[2]
        sinks.append((z + r) - base)
        contact = [i for i in O.interactions.withBody(grain) if i.isReal]
        overlaps.append(max(i.geom.penetrationDepth for i in contact) if contact else float("nan"))
    result[surface] = {"sink": max(sinks), "overlap": max(overlaps), "grain_diameter": 2.0 * r,
                       "sinks": sinks}


def sink_3d(record, spots):
    """The smallest grain laid under the fixed 3D intruder at each (x, y) offset from its axis (m)."""
    sinks, overlaps, contacts = [], [], []
    for dx, dy in spots:
        O.reset()
        material = scene.make_material(record)
        centre = (0.15, 0.15, 0.15)
        intruder = Intruder(record, material, centre, bulk_density=600.0)
        O.bodies[intruder.clump_id].state.blockedDOFs = "xyzXYZ"
        base = intruder.lowest_point()
        r = record["grain_diameter"] * (1.0 - record["grain_spread"]) / 2.0
        grain = O.bodies.append(utils.sphere((centre[0] + dx, centre[1] + dy, base - r - 1e-4), r, material=material))
        O.bodies[grain].state.blockedDOFs = "xyXYZ"  # it rises straight, held under its spot
        scene.make_engines(record, 0.3)
        O.engines[-1].gravity = (0.0, 0.0, record["gravity"])
        O.run(20000, True)
        sinks.append(O.bodies[grain].state.pos[2] + r - base)
        real = [i for i in O.interactions.withBody(grain) if i.isReal]
        overlaps.append(max(i.geom.penetrationDepth for i in real) if real else float("nan"))
        contacts.append(len(real))
    return {"sink": max(sinks), "overlap": max(overlaps), "grain_diameter": 2.0 * r, "sinks": sinks,
            "overlaps": overlaps, "contacts": contacts}


PAPER3D = {"geometry": "3d", "n_grains": 90000, "box_x": 0.30, "box_y": 0.15, "intruder_diameter": 0.044,
           "intruder_height": 0.044, "grain_spread": 0.2, "bed_cache": "none"}
rough = parameters.normalize(dict(PAPER3D, intruder_surface="rough"))
member = rough["grain_diameter"] * rough["member_diameter_ratio"]
# the base's lattice has a member on the axis and one every member diameter (44 mm = 11 members)
result["rough3d"] = sink_3d(rough, [(0.0, 0.0), (member / 2.0, member / 2.0)])
# off the axis and off every diagonal of the face's triangulation by tens of um: a generic spot
smooth = parameters.normalize(dict(PAPER3D, intruder_surface="smooth"))
result["smooth3d"] = sink_3d(smooth, [(3.1e-5, 1.7e-5), (0.011, 0.0023), (0.019, -0.0041)])
ring = parameters.normalize(dict(PAPER3D, intruder_surface="smooth", intruder="ring"))
big_r = ring["intruder_diameter"] / 2.0
middle = big_r - ring["ring_thickness_ratio"] * ring["intruder_diameter"] / 2.0  # the middle of the foot
sides = len(shape_for(ring).polyhedra[0]) // 2
seam, block = 2.0 * math.pi * 3 / sides, 2.0 * math.pi * 3.5 / sides  # a polygon vertex's angle, a side's middle
result["ring3d"] = sink_3d(ring, [(middle * math.cos(seam), middle * math.sin(seam)),
                                  (middle * math.cos(block), middle * math.sin(block))])
with open(out, "w") as f:
    json.dump(result, f, indent=1)
