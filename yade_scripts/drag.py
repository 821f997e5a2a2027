"""The bed-base friction: drag the settled intruder slowly across the bed at rest (issue 26).

The run's bed and settled intruder (from the bed cache, as a shaking run
would start), no shaking (Γ = 0): the intruder's rotation is blocked and
its x velocity held at ``--speed``, so it slides over the surface on its
base with its own weight (times ``--load``) pressing it down; z stays free.
Every record sums the contact forces on its members: the effective
friction of the base on the bed is mu_b = -F_x / F_z averaged after the
first ``--skip`` of the drag distance (the static build-up).  The grains'
motion is the physics; nothing is damped.

    yade -n -x yade_scripts/drag.py --params RUN.json --out DRAG.json [--speed 0.01] [--distance 0.008]
        [--load 1.0] [--skip 0.25]

RUN.json is a run's parameter record (results_schema/parameters.py; its
Γ and duration are not used).  DRAG.json gets the series (time, x, F_x,
F_z, the base's lowest point), mu_b over the window, its spread over the
window's records, and the run's keys.  Exit statuses as shake.py's.
"""

import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(sys.argv[0] if sys.argv and sys.argv[0].endswith(".py") else __file__))
REPO = os.path.dirname(HERE)
if HERE not in sys.path:
    sys.path.insert(0, HERE)
if REPO not in sys.path:
    sys.path.append(REPO)

from results_schema import parameters, shapes  # noqa: E402
from results_schema.exit_status import EXIT_BAD_INPUT, EXIT_SIMULATION_FAILED  # noqa: E402

#: records per drag
RECORDS = 200


def _options(argv):
    """(params path, out path, speed, distance, load, skip) from the command line; exits 2 on bad input."""
    values = {"--params": None, "--out": None, "--speed": "0.01", "--distance": "0.008", "--load": "1.0",
              "--skip": "0.25"}
    args = list(argv)
    while args:
        key = args.pop(0)
        if key not in values or not args:
            _fail("unknown or incomplete option %r (options: %s)" % (key, ", ".join(values)), EXIT_BAD_INPUT)
        values[key] = args.pop(0)
    if not values["--params"] or not values["--out"]:
        _fail("--params RUN.json and --out DRAG.json are required", EXIT_BAD_INPUT)
    try:
        numbers = [float(values[k]) for k in ("--speed", "--distance", "--load", "--skip")]
    except ValueError as err:
        _fail("a number was expected: %s" % err, EXIT_BAD_INPUT)
    speed, distance, load, skip = numbers
    if not (speed > 0 and distance > 0 and load > 0 and 0 <= skip < 1):
        _fail("need --speed > 0, --distance > 0, --load > 0 and 0 <= --skip < 1", EXIT_BAD_INPUT)
    return values["--params"], values["--out"], speed, distance, load, skip


def _fail(message, code):
    sys.stderr.write("drag.py: %s\n" % message)
    sys.stderr.flush()
    sys.exit(code)


def drag(record, out, speed, distance, load, skip):
    """Settle the run's intruder (or load it), drag it; return the result dict."""
    from yade import O
    from yade.minieigenHP import Vector3

    import scene
    import simulation
    result = simulation.Result()
    walls = simulation.prepare_bed(record, out, result)
    grains = scene.grain_ids()
    bed = scene.measure_bed(record, grains)
    intruder = simulation.prepare_intruder(record, out, bed, grains, result)
    # the shaking's engines, time step and Verlet distance, no damping, and no shaker: the walls stay
    scene.make_shaking_engines(record)
    clump = O.bodies[intruder.clump_id]
    clump.state.mass = clump.state.mass * load
    # x driven, z free; in the plane y is held as every grain is; no rotation
    clump.state.blockedDOFs = "xyXYZ" if record["geometry"] == "plane" else "xXYZ"
    clump.state.vel = Vector3(speed, 0.0, 0.0)
    clump.state.angVel = Vector3(0.0, 0.0, 0.0)
    steps = int(math.ceil(distance / speed / O.dt))
    every = max(1, steps // RECORDS)
    series = {"time": [], "x": [], "force_x": [], "force_z": [], "base_z": []}
    x0 = intruder.centre()[0]
    t0 = O.time
    done = 0
    while done < steps:
        scene.advance(every)
        done += every
        fx = fz = 0.0
        for i in intruder.member_ids:
            f = O.forces.f(i)
            fx, fz = fx + f[0], fz + f[2]
        series["time"].append(O.time - t0)
        series["x"].append(intruder.centre()[0] - x0)
        series["force_x"].append(fx)
        series["force_z"].append(fz)
        series["base_z"].append(intruder.lowest_point())
    del walls
    window = [k for k, x in enumerate(series["x"]) if x >= skip * distance]
    ratios = [-series["force_x"][k] / series["force_z"][k] for k in window if series["force_z"][k] > 0]
    mean_fx = sum(series["force_x"][k] for k in window) / len(window)
    mean_fz = sum(series["force_z"][k] for k in window) / len(window)
    mu = -mean_fx / mean_fz if mean_fz > 0 else float("nan")
    spread = (sum((r - mu) ** 2 for r in ratios) / max(1, len(ratios) - 1)) ** 0.5 if ratios else float("nan")
    weight = clump.state.mass * record["gravity"]
    return {"mu_b": mu, "mu_b_record_sd": spread, "mean_force_z_over_weight": mean_fz / weight,
            "records_in_window": len(window), "speed": speed, "distance": distance, "load": load, "skip": skip,
            "dt": O.dt, "steps": done, "bed_key": result.attrs["bed_key"], "settle_key": result.attrs["settle_key"],
            "run_id": parameters.run_id(record), "intruder": record["intruder"],
            "intruder_surface": record["intruder_surface"], "seed": record["seed"], "series": series}


def main(argv):
    params_path, out, speed, distance, load, skip = _options(argv)
    try:
        with open(params_path) as f:
            values = json.load(f)
        record = parameters.normalize(values, where=params_path)
    except (OSError, ValueError) as err:
        _fail(str(err), EXIT_BAD_INPUT)
    if not shapes.has_body(record["intruder"]):
        _fail("%s: a drag needs an intruder (intruder = %r)" % (params_path, record["intruder"]), EXIT_BAD_INPUT)
    import simulation
    try:
        result = drag(record, out, speed, distance, load, skip)
    except simulation.SimulationError as err:
        _fail(str(err), EXIT_SIMULATION_FAILED)
    tmp = "%s.tmp%d" % (out, os.getpid())
    with open(tmp, "w") as f:
        json.dump(result, f)
    os.replace(tmp, out)
    sys.stdout.write("drag.py: mu_b = %.3f (+- %.3f over the records), F_z / weight %.2f -> %s\n"
                     % (result["mu_b"], result["mu_b_record_sd"], result["mean_force_z_over_weight"], out))


if __name__ == "__main__":
    main(sys.argv[1:])
