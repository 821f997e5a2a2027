"""YADE check: the friction of the intruder's contacts, for three intruder_friction values.

Run as ``yade -n -x tests/yade_checks/check_intruder_friction.py OUT.json``.
Builds the plane box, lays the paper's No-ring with one grain touching it,
another grain touching the first, and a third on the floor, runs two steps
and writes, per intruder_friction (-1, 0.1 and 0.5 with the grains' 0.3),
the tangent of the friction angle of the grain-intruder, grain-grain and
grain-floor contacts, and the number of materials, as JSON.
"""

import json
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, utils  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
from intruder import Intruder  # noqa: E402

out = sys.argv[1]
result = {}
for value in (-1.0, 0.1, 0.5):
    O.reset()
    record = parameters.normalize({"geometry": "plane", "n_grains": 2000, "box_x": 0.30, "intruder_diameter": 0.04,
                                   "intruder_height": 0.04, "intruder_friction": value, "bed_cache": "none"})
    grains_material = scene.make_material(record)
    scene.make_walls(record, grains_material)
    material = scene.make_intruder_material(record)
    r = record["grain_diameter"] / 2.0
    intruder = Intruder(record, material, (0.15, 0.0, 0.10), bulk_density=600.0)
    base = 0.10 - record["intruder_height"] / 2.0
    # one grain just under the base, one under that grain, one on the floor far away
    ids = O.bodies.append([utils.sphere((0.15 + r, 0.0, base - 0.999 * r), r, material=grains_material),
                           utils.sphere((0.15 + r, 0.0, base - 2.998 * r), r, material=grains_material),
                           utils.sphere((0.05, 0.0, 0.999 * r), r, material=grains_material)])
    scene.make_engines(record, 0.0)
    O.run(2, True)
    members = set(intruder.member_ids)
    kinds = {}
    for i in O.interactions:
        if not i.isReal:
            continue
        pair = set((i.id1, i.id2))
        kind = "intruder" if pair & members else ("grain" if pair <= set(ids) else "wall")
        kinds.setdefault(kind, []).append(i.phys.tangensOfFrictionAngle)
    kinds["materials"] = len(O.materials)
    result[str(value)] = kinds
with open(out, "w") as f:
    json.dump(result, f, indent=1)
