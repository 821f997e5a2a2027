"""YADE check: the friction of each wall contact, for two y-wall friction factors.

Run as ``yade -n -x tests/yade_checks/check_walls.py OUT.json``.  Builds the
quasi-2D box with one grain touching each wall, runs two steps and writes,
per factor, the tangent of the friction angle of every grain-wall contact
(keyed by the wall's axis) and of a grain-grain contact, as JSON.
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

out = sys.argv[1]
result = {}
for factor in (1.0, 0.0, 0.5):
    O.reset()
    record = parameters.normalize({"geometry": "quasi2d", "n_grains": 300, "box_x": 0.1, "intruder": "none",
                                   "y_wall_friction_factor": factor})
    material = scene.make_material(record)
    wall_ids = scene.make_walls(record, material)
    r = 0.5 * record["grain_diameter"]
    ly = scene.box_width_y(record)
    # one grain on the floor in the corner of the x = 0 wall and the y = 0
    # face, a second one beside it against the other face
    O.bodies.append([utils.sphere((0.99 * r, 0.99 * r, 0.99 * r), r, material=material),
                     utils.sphere((2.9 * r, ly - 0.99 * r, 0.99 * r), r, material=material)])
    scene.make_engines(record, 0.0)
    O.run(2, True)
    axes = dict((i, O.bodies[i].shape.axis) for i in wall_ids)
    friction = {"wall": {}, "grain": None}
    for i in O.interactions:
        if not i.isReal:
            continue
        mu = i.phys.tangensOfFrictionAngle
        if i.id1 in axes or i.id2 in axes:
            friction["wall"].setdefault(str(axes[i.id1 if i.id1 in axes else i.id2]), []).append(mu)
        else:
            friction["grain"] = mu
    friction["materials"] = len(O.materials)
    result[str(factor)] = friction
with open(out, "w") as f:
    json.dump(result, f)
