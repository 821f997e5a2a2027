"""YADE check: the tilt of a clump rotated by a known angle is read back exactly.

Run as ``yade -n -x tests/yade_checks/check_tilt.py OUT.json``.  Builds each
intruder shape in an empty scene, rotates the clump by known angles about
several horizontal axes and writes the tilt the tracker reads, the
clump's own local-z tilt (which is NOT the cylinder axis) and the
envelope-vs-member centre of mass, as JSON.
"""

import json
import math
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O  # noqa: E402
from yade.minieigenHP import Quaternion, Vector3  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
from intruder import Intruder  # noqa: E402

out = sys.argv[1]
cases = []
for geometry, intruder in (("3d", "noring"), ("3d", "ring"), ("quasi2d", "noring"), ("quasi2d", "ring")):
    # rough: the members are spheres, whose tilt the check reads back (the slab has no smooth intruder)
    extra = {"geometry": geometry, "intruder": intruder, "intruder_surface": "rough"}
    if geometry == "quasi2d":
        extra.update({"n_grains": 2000, "box_x": 0.3, "intruder_diameter": 0.04, "intruder_height": 0.04,
                      "ring_height_ratio": 0.2, "ring_thickness_ratio": 0.2})
    record = parameters.normalize(extra)
    for angle, axis in ((0.0, (1, 0, 0)), (12.5, (0, 1, 0)), (30.0, (1, 0, 0)), (47.0, (1, 1, 0)), (85.0, (0, 1, 0))):
        O.reset()
        material = scene.make_material(record)
        intr = Intruder(record, material, (0.05, 0.05, 0.05), 600.0)
        clump = O.bodies[intr.clump_id]
        local_z_before = clump.state.ori * Vector3(0, 0, 1)
        q = Quaternion(Vector3(*axis).normalized(), math.radians(angle))
        clump.state.ori = q * clump.state.ori
        tilt, azimuth = intr.tilt()
        local_z = clump.state.ori * Vector3(0, 0, 1)
        cases.append({
            "geometry": geometry, "intruder": intruder, "angle": angle, "axis": axis, "tilt": tilt,
            "azimuth": azimuth, "local_z_tilt_at_build": math.degrees(math.acos(max(-1, min(1, local_z_before[2])))),
            "local_z_tilt": math.degrees(math.acos(max(-1, min(1, local_z[2])))),
            "mass": intr.mass, "target_mass": intr.target_mass, "volume": intr.shape.volume,
            "com_offset_z": float(intr.com_offset[2]), "inertia_offdiag": intr.inertia_offdiag,
        })
# a clump built tilted (parameter initial_tilt) reads back that tilt
for angle in (-20.0, 7.5, 60.0):
    O.reset()
    record = parameters.normalize({"initial_tilt": angle})
    intr = Intruder(record, scene.make_material(record), (0.05, 0.05, 0.05), 600.0)
    tilt, azimuth = intr.tilt()
    cases.append({"geometry": "3d", "intruder": "noring", "angle": abs(angle), "axis": "initial_tilt",
                  "tilt": tilt, "azimuth": azimuth})
with open(out, "w") as f:
    json.dump(cases, f)
