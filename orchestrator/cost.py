"""Estimated cost of runs in core-seconds, from the measured YADE throughput.

cost = particles x time steps / THROUGHPUT + STARTUP per run, where the steps
are the intruder's settling (SETTLE_TIME simulated) and the shaking
(``duration``), at dt = contact_time * timestep_fraction; each distinct bed
(one per bed key, i.e. per seed and geometry) adds the deposition
(DEPOSIT_TIME simulated) once, since later runs reuse the saved bed.

The throughputs are those of the machine they were measured on; every one
is scaled by this machine's speed against it (:mod:`orchestrator.machine`,
a probe run once per boot), so that the estimates and the timeouts that
come from them hold on a faster laptop or a slower cluster node.
"""

import math

from results_schema import shapes
from results_schema.parameters import (PERIODIC_Y, PREPARATION_TIMESTEP_FRACTION, PREPARATION_VERLET_DISTANCE,
                                       THREE_D_GEOMETRIES, TWO_D_GEOMETRIES)

#: particle-steps per core-second, by geometry, at 1 ms contacts and YADE's
#: default Verlet distance (0.5): the median of shake_steps x particles /
#: shake_wall_time over the runs of a campaign, two runs at once on the 2
#: cores (bench/campaign_throughput.py): quasi2d 0.67e6 (validation
#: paper2d-lite, 2000 grains and a 10 x 10 intruder; tiny beds are slower,
#: 0.45e6 for 325 particles), 3d 0.49e6 (validation 3d-small, 2000 grains
#: +- 20 %).  ../shared/physics.md measured 1.4e6 on a 4300-sphere 3D bed
#: with another contact law and stiffness.
#: The plane: 0.67e6 at 0.25 ms contacts, the median of the default study's
#: runs that had the 2 cores to themselves (validation/quick-1000, 0.54-0.79e6;
#: alone, bench/yade/profile_step.py measures 0.95e6 without an intruder),
#: no contact-time correction.
THROUGHPUT = {"3d": 0.5e6, "quasi2d": 0.7e6, "plane": 0.52e6}
#: The bed periodic along y against the walled box, per particle-step: 0.82
#: against 0.74 us of CPU (3 runs of each, alternating, 0.5 s at Gamma 0.4 on
#: the 500-grain beds of validation/periodic-y-bare-bed, 0.25 ms contacts, a
#: nearly idle machine; 0.69-0.77 and 0.79-0.88 us).  YADE's periodic collider
#: wraps every bound and checks each overlap against the images, and the bed
#: keeps 6 % more candidate pairs (contacts across the boundary where the box
#: had walls).  Every 3D size and Verlet factor below applies to it as to the box.
PERIODIC_Y_SPEED = 0.90
THROUGHPUT[PERIODIC_Y] = PERIODIC_Y_SPEED * THROUGHPUT["3d"]
#: In the plane the rate falls with the bed's size:
#: rate = THROUGHPUT["plane"] x (particles / PLANE_REFERENCE_PARTICLES) ** PLANE_SIZE_EXPONENT.
#: The exponent is the least-squares slope of log CPU throughput against log
#: particles over the 27 shaking phases of validation/small-bed (session 6,
#: 650-2108 particles, one machine, one campaign): -0.34.  (The earlier
#: -0.53 came from paper2d's first two runs, with tests on the cores.)
PLANE_REFERENCE_PARTICLES = 1100
PLANE_SIZE_EXPONENT = -0.34
#: A smooth intruder in the plane (model 4: boxes and their corner trackers)
#: against the rough one the plane's rates were measured with (models 1-3),
#: per particle-step as :func:`particles` counts them.  A smooth intruder's
#: scene gives every body's bounds the whole Verlet distance (the collider's
#: targetInterv -1, yade_scripts/scene.py): 0.80 mm against the 0.42 mm YADE's
#: adaptive bounds gave a shaken grain, so 3.35 interactions per grain against
#: 2.61 (the same 1.46 real), in 2.7x fewer collider runs.  A step of the
#: paper-size bed cost 1.02-1.09x the rough intruder's (median 1.08; five
#: invocations of bench/yade/profile_plane.py, the configurations alternating
#: every 100 steps in scenes of their own; docs/performance.md section 13),
#: and the smooth intruder counts 1-3 particles where the rough one counts
#: 100-108: at 0.87 the paper-size bed's estimate (2001 particles against
#: 2100, with PLANE_SIZE_EXPONENT) is the measured 1.08x a step, and the
#: default study's (1501 against 1600) 1.06x.
SMOOTH_PLANE_SPEED = 0.87
#: Speed-up against the Verlet distance in 3D (bench/verlet_distance.py, the
#: same bed and Ring at Gamma 0.8, ratios from one invocation): fewer
#: candidate pairs down to 0.1, more collider runs below it.  The quasi-2D
#: slab showed no change beyond the noise, so it gets none.
VERLET_SPEEDUP_3D = ((0.02, 0.84), (0.05, 1.18), (0.1, 1.37), (0.2, 1.2), (0.5, 1.0))
#: The rate against the bed's size in 3D, interpolated in log particles and
#: clamped, one table for the deposition and the settling (at YADE's default
#: Verlet distance) and one for the shaking (at the run's).  3d-small and
#: 3d-large (2128 and 4260 particles, 1 ms contacts) ran at the same 0.5e6.
#: On session 9's machine (factor 2.7, two runs at once, YADE's O.iter read
#: over its TCP prompt), at 0.25 ms contacts: 16800 particles (D/d = 10)
#: deposited at 0.48e6 particle-steps per CPU second, 0.36 of
#: THROUGHPUT["3d"] x 2.7; 8200 grains (D/d = 8) deposited at 0.60e6 and
#: settled their intruders (8632 particles) at 0.55e6, 0.41.
PREPARATION_SIZE_FACTOR_3D = ((4260, 1.0), (8660, 0.41), (16800, 0.36))
#: The shaking of 3d-wide's first two runs (8632 particles, Verlet distance
#: 0.1, 0.25 ms contacts, two at once; bench/campaign_throughput.py
#: validation/3d-wide): 4.32e5 particle-steps per second, 0.23 of
#: THROUGHPUT["3d"] x 2.7 x VERLET_SPEEDUP_3D's 1.37 at 0.1 (a shaken bed
#: is slower per step than a settling one: its grains move, the collider
#: runs more often).  At 16800 not measured: scaled as the deposition fell
#: from 8660 to 16800 (0.36 / 0.41).  No factor for Γ: over the campaign's
#: first 12 runs the rate was 4.2-4.4e5 at Γ 0.3, 3.6-4.5e5 at 0.6 and
#: 4.0-4.1e5 at 1.2 (the spread is within a cell, not across Γ).
#: Model 4's side-walls (the same 8632 particles and Verlet distance, the rough No-ring, two at once) ran
#: slower per unit of the machine factor: 9.49e4 particle-steps per second over the factor its journal recorded
#: (the walled arm's median over 3 runs on two machines; the periodic arm's 8.82e4, 0.93 of it, where
#: PERIODIC_Y_SPEED says 0.90), against 0.234's 1.63e5 (bench/campaign_throughput.py validation/side-walls,
#: docs/performance.md section 13.5): 0.234 x 9.49 / 16.3 = 0.136.
SHAKE_3D_8632 = 0.136
SHAKE_SIZE_FACTOR_3D = ((4260, 1.0), (8632, SHAKE_3D_8632),
                        (16800, SHAKE_3D_8632 * PREPARATION_SIZE_FACTOR_3D[2][1] / PREPARATION_SIZE_FACTOR_3D[1][1]))
#: Speed-up per step against the contact time in quasi2d (bench/campaign_throughput.py
#: on validation bare-bed and bare-bed-stiffness: 0.76e6, 0.98e6 and 1.11e6
#: particle-steps/s at 1, 0.5 and 0.25 ms): stiffer contacts overlap less and
#: move less per step, so there are fewer candidate pairs and collider runs.
#: Not measured in 3D, where the estimate stays at the 1 ms rate (conservative).
CONTACT_SPEEDUP_QUASI2D = ((0.25e-3, 1.47), (0.5e-3, 1.3), (1e-3, 1.0))


def _interpolate_log(table, x):
    """Piecewise-linear interpolation of ``table`` ((x, y), ...) in log x, clamped at its ends."""
    xs = [math.log(a) for a, _ in table]
    ys = [b for _, b in table]
    v = min(max(math.log(x), xs[0]), xs[-1])
    for i in range(len(xs) - 1):
        if v <= xs[i + 1]:
            return ys[i] + (ys[i + 1] - ys[i]) * (v - xs[i]) / (xs[i + 1] - xs[i])
    return ys[-1]


#: seconds of one core to start YADE, build the scene and write the file
STARTUP = 2.0
#: simulated seconds to deposit a bed (measured 0.34-0.64 s in quasi2d beds)
DEPOSIT_TIME = 0.6
#: ... in 3D: the 16000 grains of validation/3d-wide.toml (a cloud 0.21 m
#: high) were not at rest after 1.05 s simulated (grains at 0.12 m/s), when
#: the attempt was stopped: a lower bound, rounded up (8200 grains took
#: 0.78 and 0.94 s)
DEPOSIT_TIME_3D = 1.2
#: simulated seconds for the intruder to come to rest: 0.3-0.55 s with the
#: damped settling of model 1; 0.32-0.76 s (mean 0.5) with model 2's undamped
#: last stage (validation/quick-1000)
SETTLE_TIME = 0.55
#: ... in 3D: 0.86 and 0.98 s (3d-wide's first two No-rings, 32 mm on 8200 grains)
SETTLE_TIME_3D = 1.0


def time_step(params):
    """The shaking's time step (s) of a parameter record."""
    return params["contact_time"] * params["timestep_fraction"]


def preparation_time_step(params):
    """The time step (s) of the deposition and the settling, whatever the run's."""
    return params["contact_time"] * PREPARATION_TIMESTEP_FRACTION


def intruder_members(params):
    """Rough number of members in the intruder clump (0 for the bare bed; a smooth intruder's boxes).

    A smooth shape counts its own ``smooth_members`` (:mod:`results_schema.shapes`: a box for the body
    and one for each foot), a rough one the member spheres of its body, feet not counted.
    """
    shape = shapes.shape(params["intruder"])
    if not shape.body:
        return 0
    if params["intruder_surface"] == "smooth":
        return shape.smooth_members
    member = params["grain_diameter"] * params["member_diameter_ratio"]
    across = max(params["intruder_diameter"] / member, 1.0)
    up = max(params["intruder_height"] / member, 1.0)
    if params["geometry"] in TWO_D_GEOMETRIES:
        return int(round(across * up))
    return int(round(math.pi / 4.0 * across * across * up))


def particles(params):
    """Grains and intruder members of a run: the particles every step moves."""
    return params["n_grains"] + intruder_members(params)


def machine_factor():
    """This machine's speed against the model's (:func:`orchestrator.machine.speed_factor`)."""
    from .machine import speed_factor
    return speed_factor()[0]


def throughput(params):
    """Particle-steps per core-second of the shaking of ``params`` (geometry, Verlet distance, contact time), here."""
    base = THROUGHPUT[params["geometry"]] * machine_factor()
    if params["geometry"] in THREE_D_GEOMETRIES:
        return (base * _interpolate_log(VERLET_SPEEDUP_3D, params.get("verlet_distance", 0.5))
                * _interpolate_log(SHAKE_SIZE_FACTOR_3D, particles(params)))
    if params["geometry"] == "plane":
        smooth = SMOOTH_PLANE_SPEED if intruder_members(params) and params["intruder_surface"] == "smooth" else 1.0
        return smooth * base * (particles(params) / float(PLANE_REFERENCE_PARTICLES)) ** PLANE_SIZE_EXPONENT
    return base * _interpolate_log(CONTACT_SPEEDUP_QUASI2D, params["contact_time"])


def preparation_throughput(params, settling):
    """Particle-steps per core-second of the deposition (``settling`` False) or the intruder's settling, here.

    The preparation runs at YADE's default Verlet distance, whatever the
    run's; in 3D its rate has its own measured size factor.  In 2D, as
    calibrated, the deposition runs at the geometry's plain rate and the
    settling at the shaking's.
    """
    base = THROUGHPUT[params["geometry"]] * machine_factor()
    if params["geometry"] in THREE_D_GEOMETRIES:
        moved = particles(params) if settling else params["n_grains"]
        return (base * _interpolate_log(VERLET_SPEEDUP_3D, PREPARATION_VERLET_DISTANCE)
                * _interpolate_log(PREPARATION_SIZE_FACTOR_3D, moved))
    return throughput(params) if settling else base


def run_cost(params):
    """Core-seconds of one run's shaking and start-up (deposition and settling not counted)."""
    return particles(params) * params["duration"] / time_step(params) / throughput(params) + STARTUP


def settle_cost(params):
    """Core-seconds to settle the intruder of ``params`` once (0 for a bare bed)."""
    if not shapes.has_body(params["intruder"]):
        return 0.0
    simulated = SETTLE_TIME_3D if params["geometry"] in THREE_D_GEOMETRIES else SETTLE_TIME
    return particles(params) * simulated / preparation_time_step(params) / preparation_throughput(params, True)


def deposit_cost(params):
    """Core-seconds to deposit the bed of ``params`` once."""
    simulated = DEPOSIT_TIME_3D if params["geometry"] in THREE_D_GEOMETRIES else DEPOSIT_TIME
    return params["n_grains"] * simulated / preparation_time_step(params) / preparation_throughput(params, False)


def _preparations(record):
    """The keys of what ``record``'s run needs prepared: its bed, and its settled intruder if it has one."""
    return [("bed", record.bed_key)] + ([("settled", record.settle_key)] if record.settle_key else [])


def _preparation_costs(records, cached=None):
    """Core-seconds of each bed and settled state the records need, 0 for those in the cache.

    Returns
    -------
    prepared : dict
        ``("bed", key)`` or ``("settled", key)`` -> core-seconds, in the
        order the records first need them.
    found : set
        The keys found in the cache.
    """
    make = {"bed": deposit_cost, "settled": settle_cost}
    has = {"bed": "has_bed", "settled": "has_settled"}
    prepared, found = {}, set()
    for record in records:
        for key in _preparations(record):
            if key in prepared:
                continue
            have = cached is not None and getattr(cached, has[key[0]])(key[1])
            prepared[key] = 0.0 if have else make[key[0]](record.params)
            if have:
                found.add(key)
    return prepared, found


def sweep_cost(records, cached=None):
    """Estimated cost of a list of :class:`~orchestrator.records.RunRecord`.

    Each distinct bed is deposited once and each distinct settled intruder
    settled once (later runs load them); those already in the bed cache
    cost nothing.

    Parameters
    ----------
    records : list of RunRecord
    cached : object with ``has_bed(key)`` and ``has_settled(key)``, optional
        The bed cache (:class:`~orchestrator.store.Store`); without it,
        every bed and settled state is to be made.

    Returns
    -------
    dict
        ``runs``, ``beds`` (distinct bed keys to deposit), ``settles``
        (distinct settle keys to settle), ``cached`` (distinct beds and
        settled states found in the cache), ``core_seconds`` (total) and
        ``longest_run`` (core-seconds of the most expensive run, its
        deposition and settling included: the least wall time any number of
        cores can reach).
    """
    prepared, found = _preparation_costs(records, cached)
    runs = [run_cost(record.params) for record in records]
    longest = max([cost + sum(prepared[k] for k in _preparations(record)) for record, cost in zip(records, runs)]
                  or [0.0])
    kinds = [kind for kind, _ in prepared]
    found_kinds = [kind for kind, _ in found]
    return {"runs": len(records), "beds": kinds.count("bed") - found_kinds.count("bed"),
            "settles": kinds.count("settled") - found_kinds.count("settled"), "cached": len(found),
            "core_seconds": sum(runs) + sum(prepared.values()), "longest_run": longest}


def run_shares(records, cached=None):
    """Each record's part of :func:`sweep_cost`'s core-seconds: its run, and what it prepares for the others.

    A bed (or a settled intruder) is made once, by the first of the records
    that use it in the order they run (:func:`orchestrator.sweep_runner.bed_interleaved`
    starts one run per prepared state first), and loaded by the others; so
    the first carries its whole cost and the others none.  The parts add
    up to ``sweep_cost(records, cached)["core_seconds"]``.  The progress's
    ETA scales them by the runs' measured wall times
    (:class:`orchestrator.progress.Progress`), so that a sweep's estimate
    corrects itself as its runs end.

    Parameters
    ----------
    records : list of RunRecord
        In the order the runs start.
    cached : object with ``has_bed(key)`` and ``has_settled(key)``, optional
        As for :func:`sweep_cost`.

    Returns
    -------
    list of float
        Core-seconds, in the order of ``records``.
    """
    prepared, _ = _preparation_costs(records, cached)
    shares = []
    for record in records:
        share = run_cost(record.params)
        for key in _preparations(record):
            share += prepared.pop(key, 0.0)  # the first user makes it; later ones find it made
        shares.append(share)
    return shares


#: A run's default timeout: this many times its estimate (deposition and
#: settling included, since any run may be the one that prepares) ...
TIMEOUT_FACTOR = 3.0
#: ... plus this many seconds (YADE's start, a loaded machine)
TIMEOUT_MARGIN = 60.0


def run_timeout(params):
    """The default timeout of one run (s): TIMEOUT_FACTOR x its whole estimate + TIMEOUT_MARGIN."""
    whole = run_cost(params) + deposit_cost(params) + settle_cost(params)
    return TIMEOUT_FACTOR * whole + TIMEOUT_MARGIN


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
