"""YADE check: does a grain meet an intruder across a periodic cell's boundary?

Run as ``yade -n -x tests/yade_checks/check_periodic_polyhedron.py OUT.json``.
Why the bed periodic along y has no smooth intruder
(``results_schema.parameters.WHY_NOT_SMOOTH``): in a periodic cell YADE does
not wrap positions, and the collider pairs two bodies across the boundary
with a shift of whole periods.  A sphere-sphere contact adds that shift; the
sphere-polyhedron one of YADE 2023.02 (Polyhedra_Ig2.cpp) does not.

One grain rests on the top of a 16 mm No-ring held still, gravity off, in a
cell periodic along y (40 mm).  The grain is placed twice at the same place
in the cell: once at its position, once a period further along y (where a
grain that has crossed the boundary is).  Writes, as JSON, per intruder
surface (``rough``: member spheres, ``smooth``: polyhedra) and placement
(``inside``, ``one_period_on``): the number of real contacts of the grain
and the largest overlap (m) after a few steps.
"""

import json
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, utils  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402
from yade.wrapper import Sphere  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
from intruder import Intruder  # noqa: E402

out = sys.argv[1]
PERIOD = 0.04  # m, the cell along y
CENTRE = (0.05, 0.02, 0.05)
#: the intruder is built as the walled box builds it; the cell is made periodic around it
BASE = {"geometry": "3d", "intruder_diameter": 0.016, "intruder_height": 0.016}


def grain_contacts(surface, shift_periods):
    """(real contacts, largest overlap) of a grain on the intruder's top, its y ``shift_periods`` periods on."""
    O.reset()
    O.periodic = True
    O.cell.setBox(Vector3(0.1, PERIOD, 0.1))
    record = parameters.normalize(dict(BASE, intruder_surface=surface))
    grains = scene.make_material(record)
    intr = Intruder(record, grains, CENTRE, bulk_density=600.0)
    scene.make_engines(record, 0.0)
    scene.engine("newton").gravity = Vector3(0, 0, 0)
    O.bodies[intr.clump_id].state.blockedDOFs = "xyzXYZ"
    r = record["grain_diameter"] / 2.0
    # above the highest member sphere (rough) or the top face's centre (smooth), overlapping by r / 10
    spheres = [O.bodies[i] for i in intr.member_ids if isinstance(O.bodies[i].shape, Sphere)]
    if spheres:
        top = max(spheres, key=lambda b: b.state.pos[2])
        x, y, z = top.state.pos[0], top.state.pos[1], top.state.pos[2] + top.shape.radius
    else:
        x, y, z = CENTRE[0] + 0.001, CENTRE[1] + 0.0007, intr._span(2)[1]
    g = O.bodies.append(utils.sphere((x, y + shift_periods * PERIOD, z + 0.9 * r), r, material=grains))
    O.bodies[g].state.blockedDOFs = "xyzXYZ"
    O.run(3, True)
    real = [i for i in O.interactions.withBody(g) if i.isReal]
    return len(real), max([i.geom.penetrationDepth for i in real] or [0.0])


result = {}
for surface in ("rough", "smooth"):
    result[surface] = {}
    for name, shift in (("inside", 0), ("one_period_on", 1)):
        count, overlap = grain_contacts(surface, shift)
        result[surface][name] = {"contacts": count, "overlap": overlap}
with open(out, "w") as f:
    json.dump(result, f, indent=1)
print(json.dumps(result))
