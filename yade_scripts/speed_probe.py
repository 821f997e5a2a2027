"""Inside YADE: how fast this machine runs the project's contact law (the cost model's machine factor).

    yade -n -j1 -x yade_scripts/speed_probe.py OUT.json

A fixed scene, the same on every machine: a 2D plane bed of
:data:`GRAINS` grains of the default study's material (4 mm, 0.25 ms
contacts, the walls and engines of :mod:`scene`), laid on a loose lattice
and let fall and collide under gravity for :data:`WARMUP` steps, then timed
over :data:`STEPS` more, in CPU seconds of this process (so that sweeps
running beside it do not slow its answer).  It writes ``{"particle_steps_per_second": ...,
"steps": ..., "seconds": ..., "interactions": ...}`` to OUT.json
(atomically).  No random numbers, so the work is identical everywhere; it
takes about 3 s on one core of the project's machine, YADE's start
included.  :mod:`orchestrator.machine` runs it once per boot and scales
the cost model by its result.
"""

import json
import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.append(REPO)

from yade import O, utils  # noqa: E402

from results_schema import parameters, shapes  # noqa: E402
import scene  # noqa: E402

#: grains of the probe's bed, on a lattice COLUMNS wide
GRAINS, COLUMNS = 400, 20
#: steps before the timing (the lattice collapses into contacts) and timed
WARMUP, STEPS = 1500, 6000


def build():
    """The probe's bed: the default record's material, walls and shaking engines, grains on a lattice."""
    record = parameters.normalize(dict(intruder=shapes.NONE, geometry="plane", n_grains=GRAINS,
                                       box_x=COLUMNS * 0.0044 + 0.002))
    material = scene.make_material(record)
    scene.make_walls(record, material)
    d = record["grain_diameter"]
    for i in range(GRAINS):
        row, col = divmod(i, COLUMNS)
        # every other row shifted by half a pitch and every grain 10 % smaller or larger by its place
        x = 0.003 + col * 0.0044 + (0.0022 if row % 2 else 0.0)
        radius = 0.5 * d * (0.9 + 0.2 * ((i * 7) % 11) / 10.0)
        body = utils.sphere((x, 0.0, 0.003 + row * 0.0044), radius, material=material)
        body.state.blockedDOFs = scene.PLANE_BLOCKED
        O.bodies.append(body)
    scene.make_shaking_engines(record)


def main(out_path):
    build()
    scene.advance(WARMUP)
    # CPU time, not wall time: the probe may share the cores with running sweeps
    start = time.process_time()
    scene.advance(STEPS)
    seconds = time.process_time() - start
    result = {"particle_steps_per_second": GRAINS * STEPS / seconds, "steps": STEPS, "seconds": seconds,
              "grains": GRAINS, "interactions": len([i for i in O.interactions if i.isReal])}
    tmp = "%s.tmp%d" % (out_path, os.getpid())
    with open(tmp, "w") as f:
        json.dump(result, f, sort_keys=True)
    os.replace(tmp, out_path)


if __name__ == "__main__":
    main(sys.argv[1])
