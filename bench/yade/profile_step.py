"""Inside YADE: where a shaking step's time goes (``O.timingEnabled``, ``yade.timing.stats()``).

    yade -j1 -n -x bench/yade/profile_step.py PARAMS.json [STEPS]

Deposits (or loads from the cache) the bed of PARAMS.json, sets the run's
engines, starts the walls and runs STEPS steps (default 5000) in one
``O.run`` and again in chunks of the recorder's interval, so the Python
between chunks shows up as the difference.  Prints YADE's per-engine
timing table and the wall time per step of both.
"""

import json
import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, timing  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
import simulation  # noqa: E402

args = [a for a in sys.argv[1:]]
with open(args[0]) as f:
    record = parameters.normalize(dict(json.load(f), intruder="none"))
steps = int(args[1]) if len(args) > 1 else 5000
result = simulation.Result()
# the output path only names the bed cache folder (the record sets bed_cache)
walls = simulation.prepare_bed(record, os.path.join(REPO, "bench", "profile.h5"), result)
scene.engine("newton").damping = 0.0
scene.start_shaking(record, walls)
O.run(200, True)
O.timingEnabled = True
O.run(steps, True)
timing.stats()
O.timingEnabled = False
every = simulation.record_interval_steps(record)


def one_run():
    O.run(steps, True)


def chunked():
    done = 0
    while done < steps:
        O.run(every, True)
        done += every


def stepped():
    done = 0
    while done < steps:
        for _ in range(every):
            O.step()
        done += every


# alternate the variants, twice, so a slow patch of the machine hits all of them;
# CPU time of the process (all threads), not wall time
cpu = dict((f.__name__, []) for f in (one_run, chunked, stepped))
wall = dict((f.__name__, []) for f in (one_run, chunked, stepped))
for _ in range(2):
    for f in (one_run, chunked, stepped):
        c0, w0 = time.process_time(), time.time()
        f()
        cpu[f.__name__].append((time.process_time() - c0) / steps)
        wall[f.__name__].append((time.time() - w0) / steps)
print("PROFILE particles=%d interactions=%d real=%d every=%d" % (len(O.bodies), len(O.interactions),
                                                                 O.interactions.countReal(), every))
for name in cpu:
    print("PROFILE %-8s cpu ms/step %s   wall ms/step %s" % (name, " ".join("%.4f" % (1e3 * v) for v in cpu[name]),
                                                            " ".join("%.4f" % (1e3 * v) for v in wall[name])))
