"""Inside YADE: where a 3D shaking step's time goes, and what each lever saves, in one invocation.

    yade -j1 -n -x bench/yade/profile_shake3d.py PARAMS.json [STEPS] [REPEATS] [LEVERS] [--tile SMALL.json [--sink M]]
        [--warm S] [--no-profile]

PARAMS.json is a run record (e.g. 3d-wide's Gamma = 0.6 No-ring, with
``bed_cache`` set); its bed and settled intruder are deposited and settled
on the first call and loaded from the cache after.  3d-wide's bed takes
hours of one core to deposit and settle on a shared machine, so ``--tile``
builds a bed of PARAMS's size from copies of a smaller cached bed (SMALL's,
whose box divides PARAMS's), with PARAMS's intruder placed on it
unsettled, or ``--sink M`` into it (docs/performance.md section 12).
The script then

1. shakes the state at full amplitude (no ramp) for :data:`WARM_TIME`
   simulated seconds (``--warm S``), so the profile is of a shaken bed, and
   keeps that state in memory (``O.saveTmp``);
2. (not with ``--no-profile``) profiles STEPS steps (default 1000) of the run's own engines with
   ``O.timingEnabled`` (YADE's table: wall time): each engine's share, how
   often the collider ran, the interactions by the two bodies' shapes
   (candidate-only and real), the CPU time per step and per interaction,
   and the recorder's and the watchdog's cost per record, as the run loop
   (:func:`simulation.shake`) calls them;
3. times each lever in LEVERS (comma-separated names of :data:`LEVERS`,
   default all) against the run's own engines, each from the same warm
   state, the configurations interleaved and repeated REPEATS times
   (default 3): CPU seconds per step of the whole process (so both threads
   count where a lever uses two) and wall seconds.  The thread levers need
   ``yade -j2``; the others are meant for ``-j1``, as the sweeps run.

Lines starting with ``PROFILE`` and ``LEVER`` are the results; the speed-ups
are ratios within this one invocation (the machine is shared).
"""

import json
import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O, timing  # noqa: E402
from yade.minieigenHP import Vector3  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
import simulation  # noqa: E402
import watchdog  # noqa: E402
from intruder import Intruder  # noqa: E402

#: simulated seconds of full-amplitude shaking before anything is timed
WARM_TIME = 0.04
#: steps run after loading a state before the timing starts (the collider's first full sort)
SETTLE_STEPS = 50


def say(tag, text):
    print("%s %s" % (tag, text))
    sys.stdout.flush()


def parse_arguments(argv):
    import argparse
    parser = argparse.ArgumentParser(prog="profile_shake3d.py", description=__doc__.splitlines()[0])
    parser.add_argument("params", help="the run record (JSON)")
    parser.add_argument("steps", nargs="?", type=int, default=1000, help="steps per timing (default 1000)")
    parser.add_argument("repeats", nargs="?", type=int, default=3, help="repeats of each lever (default 3)")
    parser.add_argument("levers", nargs="?", default="", help="comma-separated levers (default all)")
    parser.add_argument("--tile", metavar="SMALL.json",
                        help="build PARAMS's bed by tiling SMALL's cached bare bed (deposited first if not "
                             "cached) along x and y to fill PARAMS's box, and place PARAMS's intruder on it "
                             "unsettled: a bed of PARAMS's size for the profile, without its hour of deposition")
    parser.add_argument("--sink", type=float, default=0.0, metavar="M",
                        help="with --tile: put the intruder in the bed with its base M metres below the bed's "
                             "surface (the grains it would overlap removed), as far as the runs sink it, so the "
                             "profile counts the contacts of a sunk intruder")
    parser.add_argument("--warm", type=float, default=WARM_TIME, metavar="S",
                        help="simulated seconds of full-amplitude shaking before anything is timed (default %g)"
                             % WARM_TIME)
    parser.add_argument("--no-profile", action="store_true",
                        help="skip the profile (2.): time the levers only (bench/idle_threads.py)")
    return parser.parse_args(argv)


def sunk_intruder(record, bed, sink):
    """The intruder put into the bed, its base ``sink`` below the surface, the grains in its way removed."""
    from intruder import shape_for
    shape = shape_for(record)
    half_width = record["intruder_diameter"] / 2.0
    base = bed["surface_z"] - sink
    cx, cy = record["box_x"] / 2.0, scene.box_width_y(record) / 2.0
    removed = 0
    for i in scene.grain_ids():
        b = O.bodies[i]
        p, r = b.state.pos, b.shape.radius
        if ((p[0] - cx) ** 2 + (p[1] - cy) ** 2) ** 0.5 < half_width + r and p[2] + r > base:
            O.bodies.erase(i)
            removed += 1
    centre = (cx, cy, base - shape.bottom)  # shape.bottom: the base below the geometric centre (negative)
    placed = Intruder(record, scene.make_intruder_material(record), centre, bed["bulk_density"], shape=shape)
    scene.make_engines(record, record["deposit_damping"])  # the smooth intruder's collider
    say("PROFILE", "intruder sunk %.1f mm into the bed, %d grains in its way removed" % (1e3 * sink, removed))
    return placed


def tiled_bed(record, small):
    """PARAMS's box filled with copies of SMALL's deposited bed; returns (walls, grains, bed, intruder)."""
    from yade import utils
    from yade.wrapper import Sphere
    small_result = simulation.Result()
    simulation.prepare_bed(small, out, small_result)
    spheres = [(b.state.pos, b.shape.radius) for b in O.bodies if isinstance(b.shape, Sphere) and
               not b.isClumpMember]
    nx = int(round(record["box_x"] / small["box_x"]))
    ny = int(round(record["box_y"] / small["box_y"]))
    O.reset()
    material = scene.make_material(record)
    walls = scene.make_walls(record, material)
    # a grain touching a wall of the small box is its radius from it, so copies side by side do not overlap
    O.bodies.append([utils.sphere(Vector3(p[0] + i * small["box_x"], p[1] + j * small["box_y"], p[2]), r,
                                  material=material)
                     for i in range(nx) for j in range(ny) for p, r in spheres])
    scene.make_engines(record, record["deposit_damping"])
    grains = scene.grain_ids()
    bed = scene.measure_bed(record, grains)
    if record["intruder"] == "none":
        placed = None
    elif options.sink > 0:
        placed = sunk_intruder(record, bed, options.sink)
    else:
        placed = simulation.place_intruder(record, bed)
    grains = scene.grain_ids()  # without those the sunk intruder displaced
    say("PROFILE", "tiled bed: %d x %d copies of the %d grains of %s (%.3f x %.3f m), %d grains left in %.3f x %.3f m; "
        "intruder not settled" % (nx, ny, len(spheres), small_path, small["box_x"], small["box_y"],
                                           len(grains), record["box_x"], record["box_y"]))
    return walls, grains, bed, placed


options = parse_arguments(sys.argv[1:])
with open(options.params) as f:
    record = parameters.normalize(json.load(f))
steps, repeats = options.steps, options.repeats
chosen = options.levers.split(",") if options.levers else None

result = simulation.Result()
out = os.path.join(REPO, "bench", "profile3d.h5")  # names nothing: the record's bed_cache says where the cache is
if options.tile:
    small_path = options.tile
    with open(small_path) as f:
        small = parameters.normalize(json.load(f))
    walls, grains, bed, intruder = tiled_bed(record, small)
else:
    walls = simulation.prepare_bed(record, out, result)
    grains = scene.grain_ids()
    bed = scene.measure_bed(record, grains)
    result.attrs["bed_surface_z"] = bed["surface_z"]
    intruder = simulation.prepare_intruder(record, out, bed, grains, result) if record["intruder"] != "none" \
        else None
result.attrs["bed_surface_z"] = bed["surface_z"]
scene.make_shaking_engines(record)
amplitude = scene.start_shaking(record, walls)  # full amplitude: the profile is of the strong part of a run
t_warm = time.time()
scene.advance(int(round(options.warm / O.dt)))
say("PROFILE", "warm-up %.3f s simulated in %.0f s wall" % (options.warm, time.time() - t_warm))
O.saveTmp("warm")


def reload_warm():
    """The warm state again, with the run's engines as saved; returns the intruder tracker."""
    O.loadTmp("warm")
    return intruder  # ids and local frames are those of the saved scene


def interaction_census():
    """Counts of interactions by the pair of shape names, candidate (not real) and real."""
    counts = {}
    for i in O.interactions.all(onlyReal=False):
        a, b = O.bodies[i.id1], O.bodies[i.id2]
        key = "-".join(sorted((a.shape.__class__.__name__, b.shape.__class__.__name__)))
        c = counts.setdefault(key, [0, 0])
        c[1 if i.isReal else 0] += 1
    return counts


# --- 2. the profile ---------------------------------------------------------
def profile():
    """2.: each engine's share of STEPS steps of the run's own engines, the interactions, the recorder, the
    watchdog."""
    reload_warm()
    scene.advance(SETTLE_STEPS)
    collider = scene.engine("collider")
    runs0 = collider.numAction
    O.timingEnabled = True
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    c0, w0 = time.process_time(), time.time()
    scene.advance(steps)
    cpu_step = (time.process_time() - c0) / steps
    wall_step = (time.time() - w0) / steps
    timing.stats()
    total_ns = sum(e.execTime for e in O.engines)
    for e in O.engines:
        say("PROFILE", "engine %-32s %6.2f %%  %9.1f us/step  ran %d times" % (
            e.label or e.__class__.__name__, 100.0 * e.execTime / total_ns, 1e-3 * e.execTime / steps, e.execCount))
    O.timingEnabled = False
    n_inter, n_real = len(O.interactions), O.interactions.countReal()
    bodies = sum(1 for b in O.bodies if b is not None)  # the ids of erased grains are holes
    particles = len(grains) + (len(intruder.member_ids) if intruder else 0)
    say("PROFILE", "steps %d: cpu %.3f ms/step, wall %.3f ms/step, engines (timing) %.3f ms/step; collider ran %d "
        "times (every %.1f steps)" % (steps, 1e3 * cpu_step, 1e3 * wall_step, 1e-6 * total_ns / steps,
                                collider.numAction - runs0, steps / max(1, collider.numAction - runs0)))
    say("PROFILE", "bodies %d (grains %d, intruder members %d), interactions %d (real %d): %.2f per grain, %.2f real "
        "per grain; %.3f us per interaction a step; %.3f M particle-steps per CPU second"
        % (bodies, len(grains), particles - len(grains), n_inter, n_real, n_inter / float(len(grains)),
           n_real / float(len(grains)), 1e6 * cpu_step / n_inter, particles / cpu_step / 1e6))
    for key, (cand, real) in sorted(interaction_census().items()):
        say("PROFILE", "pairs %-22s candidate-only %7d real %7d" % (key, cand, real))

    # the recorder and the watchdog, as simulation.shake calls them after every record interval
    result.series = dict((name, []) for name in result.series)
    result.attrs["bed_surface_z"] = bed["surface_z"]
    recorder = simulation.Recorder(result, intruder, walls[0], O.time, intruder.centre()[2] if intruder else 0.0,
                                   simulation.surface_grains(record, result), record)
    bed_mass = sum(O.bodies[i].state.mass for i in recorder.grains)
    guard = watchdog.Watchdog(record, bed["surface_z"], bed_mass, amplitude)
    every = simulation.record_interval_steps(record)
    n_records = 20
    c0 = time.process_time()
    for _ in range(n_records):
        recorder.record()
    cpu_record = (time.process_time() - c0) / n_records
    c0 = time.process_time()
    for _ in range(n_records):
        s = result.series
        guard.check(s["wall_x"][-1], recorder.grains_xz,
                    (s["center_x"][-1], s["center_z"][-1]) if intruder else None, s["kinetic_energy"][-1],
                    intruder_bounds=intruder.bounds() if intruder and not intruder.meets_walls() else None)
    cpu_guard = (time.process_time() - c0) / n_records
    say("PROFILE", "record every %d steps: recorder %.2f ms, watchdog %.2f ms per record = %.2f %% of the steps "
        "between records" % (every, 1e3 * cpu_record, 1e3 * cpu_guard,
                             100.0 * (cpu_record + cpu_guard) / (every * cpu_step)))


if not options.no_profile:
    profile()


# --- 3. the levers ----------------------------------------------------------
# Each lever changes the warm state's engines (or how the steps are run) and
# may return the function that runs the steps; None: scene.advance.
def lever_baseline():
    """The run's engines as they are (one thread, the steps from Python's O.step loop)."""


def lever_threads():
    """Every engine on two OpenMP threads (the process runs with -j2)."""
    for e in O.engines:
        if hasattr(e, "ompThreads"):
            e.ompThreads = 2


def lever_orun():
    """The steps in one O.run(n, True) instead of scene.advance's O.step loop: the Python between steps."""
    return lambda n: O.run(n, True)


def lever_orun_threads():
    """Two OpenMP threads, the steps in one O.run(n, True) (YADE's own loop)."""
    lever_threads()
    return lever_orun()


def _verlet(fraction):
    def lever():
        scene.engine("collider").verletDist = -fraction
    lever.__doc__ = "the collider's Verlet distance %g of the smallest radius (the run's: %g)" % (
        fraction, record["verlet_distance"])
    return lever


def lever_masks():
    """Walls pair with grains only: each wall its own group bit, the grains all of them, the intruder's
    polyhedra the grains' first bit (wall-wall and wall-polyhedron pairs are never made)."""
    wall_bits = 0
    for k, i in enumerate(walls):
        O.bodies[i].groupMask = 2 << k
        wall_bits |= 2 << k
    members = set(intruder.member_ids) if intruder else set()
    for b in O.bodies:
        if b.id in members:
            b.groupMask = 1
        elif b.id not in walls and b.groupMask != 0 and not b.isClump:
            b.groupMask = 1 | wall_bits


LEVERS = {"baseline": lever_baseline, "threads": lever_threads, "orun": lever_orun, "orun_threads": lever_orun_threads,
          "verlet_0.05": _verlet(0.05), "verlet_0.2": _verlet(0.2), "masks": lever_masks}


def one_thread():
    for e in O.engines:
        if hasattr(e, "ompThreads"):
            e.ompThreads = 1


def timed(apply):
    reload_warm()
    one_thread()  # the reference is a -j1 run's; a lever may set more
    run = apply() or scene.advance
    scene.advance(SETTLE_STEPS)
    runs = scene.engine("collider").numAction
    c0, w0 = time.process_time(), time.time()
    run(steps)
    return ((time.process_time() - c0) / steps, (time.time() - w0) / steps,
            scene.engine("collider").numAction - runs, len(O.interactions))


names = [n for n in LEVERS if chosen is None or n in chosen or n == "baseline"]
for n in names:
    say("LEVER", "%-12s %s" % (n, " ".join(LEVERS[n].__doc__.split())))
cpu = dict((n, []) for n in names)
wall = dict((n, []) for n in names)
for rep in range(repeats):
    for n in names:
        c, w, runs, inter = timed(LEVERS[n])
        cpu[n].append(c)
        wall[n].append(w)
        say("LEVER", "repeat %d %-12s cpu %.3f ms/step wall %.3f ms/step collider runs %d interactions %d"
            % (rep, n, 1e3 * c, 1e3 * w, runs, inter))
for n in names:
    ratios = [b / c for b, c in zip(cpu["baseline"], cpu[n])]
    wratios = [b / c for b, c in zip(wall["baseline"], wall[n])]
    say("LEVER", "%-12s cpu speed-up %s (min %.3f max %.3f)   wall speed-up %s (min %.3f max %.3f)" % (
        n, " ".join("%.3f" % r for r in ratios), min(ratios), max(ratios), " ".join("%.3f" % r for r in wratios),
        min(wratios), max(wratios)))
