"""YADE check: the bed periodic along y, deposited, settled and shaken, read at every record.

Run as ``yade -n -x tests/yade_checks/check_periodic_y.py PARAMS.json RUN.h5 OUT.json``.
Runs :func:`simulation.run` on the record of PARAMS.json (a tiny
``3d_periodic_y`` bed with an intruder, its ``bed_cache`` set: the deposited
bed and the settled state are saved and loaded back, with a new collider, as
every run that uses the cache does), writes the run file RUN.h5 as shake.py
does, and at the start of the shaking and at every record after it reads
the scene itself:

- the grains' x range (the walls' displacement taken off), their raw y range
  (YADE does not wrap positions: past the boundary it keeps counting) and
  the range of the y the snapshots write (wrapped into the cell);
- the real contacts that reach across the periodic boundary along y (cell
  distance 1 or -1) and along x or z (none should);
- the grains that overlap the floor without a contact with it (none should:
  a collider that missed them, as on a floor whose bounds wrap, lets them
  fall through);
- the intruder's raw centre-of-mass y and its contacts.

Writes these, with the cell's size and the wall ids, as JSON to OUT.json.
"""

import json
import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O  # noqa: E402

from results_schema import parameters  # noqa: E402
import output  # noqa: E402
import scene  # noqa: E402
import simulation  # noqa: E402


class SceneReader(object):
    """Reads the scene at every record of the shaking: the run's ``frames`` hook (simulation.shake)."""

    def __init__(self, record):
        self.record = record
        self.rows = []
        self.walls = None  # the scene is built (or loaded) by the run, before the shaking's first snapshot
        self.x0 = None

    def due(self, t):
        return True  # every record

    def write(self, t, snap):
        if self.walls is None:
            self.walls = scene.wall_ids()
            self.floor = self.walls[0]
        grains = scene.grain_ids()
        floor_x = O.bodies[self.floor].state.pos[0]
        if self.x0 is None:
            self.x0 = floor_x
        shift = floor_x - self.x0  # the walls' displacement: the box moves, the grains with it
        xs = [O.bodies[i].state.pos[0] - shift for i in grains]
        ys = [O.bodies[i].state.pos[1] for i in grains]
        members = snap["is_intruder"] == 1
        touching_floor = set(i for i in grains
                             if O.bodies[i].state.pos[2] - O.bodies[i].shape.radius < -1e-9)
        across = {"y": 0, "xz": 0}
        with_floor = set()
        for inter in O.interactions:
            if not inter.isReal:
                continue
            cell = inter.cellDist
            across["y"] += int(cell[1] != 0)
            across["xz"] += int(cell[0] != 0 or cell[2] != 0)
            if self.floor in (inter.id1, inter.id2):
                with_floor.add(inter.id2 if inter.id1 == self.floor else inter.id1)
        row = {"t": t, "x_min": min(xs), "x_max": max(xs), "y_raw_min": min(ys), "y_raw_max": max(ys),
               "snapshot_y_min": float(snap["position"][~members, 1].min()),
               "snapshot_y_max": float(snap["position"][~members, 1].max()),
               "contacts_across_y": across["y"], "contacts_across_xz": across["xz"],
               "floor_overlaps_without_contact": len(touching_floor - with_floor),
               "floor_contacts": len(with_floor)}
        for b in O.bodies:
            if b.isClump:  # the intruder: its centre of mass keeps its raw y too
                row["intruder_y_raw"] = b.state.pos[1]
                row["intruder_contacts"] = sum(len(O.interactions.withBody(i)) for i in b.shape.members.keys())
        self.rows.append(row)


params_path, run_path, out = sys.argv[1], sys.argv[2], sys.argv[3]
with open(params_path) as f:
    record = parameters.normalize(json.load(f))
started = time.time()
reader = SceneReader(record)
result = simulation.run(record, run_path, frames=(reader,))
output.write_run_file(run_path, record, result, script_dir=os.path.join(REPO, "yade_scripts"), repo_dir=REPO,
                      started=started)
clump = [b for b in O.bodies if b.isClump]
report = {
    "cell_size": [float(O.cell.size[k]) for k in range(3)], "periodic": bool(O.periodic),
    "walls": len(reader.walls), "rows": reader.rows, "clumps": len(clump),
    "intruder_members": len(clump[0].shape.members) if clump else 0,
    "bed_cache": scene.bed_cache_path(record, run_path), "settled_cache": scene.settled_cache_path(record, run_path),
}
with open(out, "w") as f:
    json.dump(report, f)
