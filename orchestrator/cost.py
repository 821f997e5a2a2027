"""Estimated cost of runs in core-seconds, from the measured YADE throughput.

cost = particles x time steps / THROUGHPUT + STARTUP per run, where the steps
are the intruder's settling (SETTLE_TIME simulated) and the shaking
(``duration``), at dt = contact_time * timestep_fraction; each distinct bed
(one per bed key, i.e. per seed and geometry) adds the deposition
(DEPOSIT_TIME simulated) once, since later runs reuse the saved bed.
"""

import math

#: particle-steps per core-second, by geometry: 3D from ../shared/physics.md
#: (a bed of ~4300 spheres, one core, Debian YADE 2023.02a); quasi2d measured
#: here with yade_scripts/shake.py, shaking phase (shake_steps x particles /
#: shake_wall_time of the run file): 0.72e6 for 527 particles on a quiet
#: core, 0.45e6 for 325 (fixed costs per step weigh more in tiny beds).
THROUGHPUT = {"3d": 1.4e6, "quasi2d": 0.7e6}
#: seconds of one core to start YADE, build the scene and write the file
STARTUP = 2.0
#: simulated seconds to deposit a bed (measured 0.34-0.64 s in quasi2d beds)
DEPOSIT_TIME = 0.6
#: simulated seconds for the intruder to come to rest (measured 0.3-0.55 s)
SETTLE_TIME = 0.5


def time_step(params):
    """The simulation time step (s) of a parameter record."""
    return params["contact_time"] * params["timestep_fraction"]


def intruder_members(params):
    """Rough number of spheres in the intruder clump (0 for 'none')."""
    if params["intruder"] == "none":
        return 0
    member = params["grain_diameter"] * params["member_diameter_ratio"]
    across = max(params["intruder_diameter"] / member, 1.0)
    up = max(params["intruder_height"] / member, 1.0)
    if params["geometry"] == "quasi2d":
        return int(round(across * up))
    return int(round(math.pi / 4.0 * across * across * up))


def throughput(params):
    """Particle-steps per core-second for the geometry of ``params``."""
    return THROUGHPUT[params["geometry"]]


def run_cost(params):
    """Core-seconds of one run, deposition of its bed not counted."""
    particles = params["n_grains"] + intruder_members(params)
    steps = (SETTLE_TIME + params["duration"]) / time_step(params)
    return particles * steps / throughput(params) + STARTUP


def deposit_cost(params):
    """Core-seconds to deposit the bed of ``params`` once."""
    return params["n_grains"] * DEPOSIT_TIME / time_step(params) / throughput(params)


def sweep_cost(records):
    """Estimated cost of a list of :class:`~orchestrator.records.RunRecord`.

    Returns
    -------
    dict
        ``runs``, ``beds`` (distinct bed keys), ``core_seconds`` (total) and
        ``longest_run`` (core-seconds of the most expensive run, deposition
        included: the least wall time any number of cores can reach).
    """
    beds = {}
    total = 0.0
    longest = 0.0
    for record in records:
        cost = run_cost(record.params)
        total += cost
        if record.bed_key not in beds:
            beds[record.bed_key] = deposit_cost(record.params)
        longest = max(longest, cost + beds[record.bed_key])
    total += sum(beds.values())
    return {"runs": len(records), "beds": len(beds), "core_seconds": total, "longest_run": longest}


def wall_estimate(cost, jobs):
    """Wall seconds on ``jobs`` cores for a :func:`sweep_cost` result."""
    if not cost["runs"]:
        return 0.0
    return max(cost["core_seconds"] / max(1, min(jobs, cost["runs"])), cost["longest_run"])


def format_seconds(seconds):
    """'42 s', '3.5 min', '2.1 h' or '4.0 d'."""
    if seconds < 90:
        return "%.0f s" % seconds
    if seconds < 5400:
        return "%.1f min" % (seconds / 60.0)
    if seconds < 172800:
        return "%.1f h" % (seconds / 3600.0)
    return "%.1f d" % (seconds / 86400.0)
