"""Inside YADE: what a plane shaking step costs under model 4's smooth intruder against model 3's rough one.

    yade -j1 -n -x bench/yade/profile_plane.py PARAMS.json [STEPS] [REPEATS] [VARIANTS]

PARAMS.json is a plane run record (e.g. validation/run-length.toml's base,
one intruder, one Gamma and seed) with ``bed_cache`` set to a scratch folder:
its bed is deposited there on the first call (or copied in beforehand), and
the record's intruder is settled on it twice, once with each
``intruder_surface`` (model 4's 'smooth' boxes with their corner trackers,
model 3's 'rough' member spheres), each cached after the first call.  Then,
for each surface, the settled state is shaken at full amplitude (no ramp)
for :data:`WARM_TIME` simulated seconds and kept in memory (``O.saveTmp``).

Each variant in VARIANTS (comma-separated names of :data:`VARIANTS`, default
all) is loaded from its surface's warm state into a YADE scene of its own,
with the run's own shaking engines (:func:`scene.make_shaking_engines`), one
collider setting changed or none, and runs :data:`ADAPT_STEPS` untimed steps
(the collider's per-body sweep lengths adapt).  Then every variant runs
STEPS (default 2000) timed steps, the variants alternating every
:data:`CHUNK` steps, so that all of them meet the same machine (a shared
machine's speed changes within seconds); REPEATS (default 3) times from the
warm states again.  Per variant it prints the CPU time per step of the
process, each engine's time per step (YADE's timing, ``O.timingEnabled``:
wall time of the engines), the collider runs, the interactions (all and
real) per grain, the mean enlargement of a grain's bounds beyond its radius
(the sweep length the collider gave it), and the particle-steps per CPU
second as the cost model counts them (grains plus intruder members).  Then
the recorder's and the watchdog's cost per record, as
:func:`simulation.shake` calls them, for each surface, and the machine-speed
probe's scene (yade_scripts/speed_probe.py) timed before and after.

Lines starting with ``PLANE`` are the results; ratios are within this one
invocation (the machine may be shared).  docs/performance.md section 13.
"""

import json
import os
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
sys.path.insert(0, REPO)

from yade import O  # noqa: E402
from yade.wrapper import InsertionSortCollider  # noqa: E402

from results_schema import parameters  # noqa: E402
import scene  # noqa: E402
import simulation  # noqa: E402
import watchdog  # noqa: E402

#: simulated seconds of full-amplitude shaking before anything is timed
WARM_TIME = 0.04
#: untimed steps of each variant before its timing (the adaptive sweep lengths settle in a few collider runs)
ADAPT_STEPS = 400

#: YADE's own targetInterv (100 in 2023.02a), which model 3's plane ran with
DEFAULT_INTERV = InsertionSortCollider().targetInterv
#: name -> (surface, collider targetInterv ("default": YADE's) or None for the run's own, Verlet distance or
#: None, what it is)
VARIANTS = {
    "smooth": ("smooth", None, None, "model 4 as it runs: smooth boxes, trackers, every bound the whole Verlet "
                                     "distance (targetInterv -1)"),
    "smooth_adaptive": ("smooth", "default", None, "the same intruder with YADE's default collider "
                                                   "(targetInterv %d: each bound enlarged by what its own body's "
                                                   "motion needs), as model 3's plane had (not safe for a turning "
                                                   "box: tests/yade_checks/check_smooth2d.py)" % DEFAULT_INTERV),
    "rough": ("rough", None, None, "model 3 as it ran: the rough member spheres, YADE's default collider"),
    "rough_full": ("rough", -1, None, "the rough intruder with every bound the whole Verlet distance"),
    "smooth_v0.2": ("smooth", None, 0.2, "model 4 at a Verlet distance of 0.2 (the run's 0.5)"),
    "smooth_v0.1": ("smooth", None, 0.1, "model 4 at a Verlet distance of 0.1"),
}


def say(text):
    print("PLANE %s" % text)
    sys.stdout.flush()


def parse_arguments(argv):
    import argparse
    parser = argparse.ArgumentParser(prog="profile_plane.py", description=__doc__.splitlines()[0])
    parser.add_argument("params", help="the run record (JSON), a plane bed with an intruder and bed_cache set")
    parser.add_argument("steps", nargs="?", type=int, default=2000, help="timed steps per variant (default 2000)")
    parser.add_argument("repeats", nargs="?", type=int, default=3, help="repeats of each variant (default 3)")
    parser.add_argument("variants", nargs="?", default="", help="comma-separated variants (default all)")
    return parser.parse_args(argv)


options = parse_arguments(sys.argv[1:])
with open(options.params) as f:
    base_record = parameters.normalize(json.load(f))
if base_record["geometry"] != "plane" or base_record["intruder"] == "none":
    raise SystemExit("profile_plane.py: PARAMS must be a plane record with an intruder")
chosen = options.variants.split(",") if options.variants else list(VARIANTS)
unknown = [n for n in chosen if n not in VARIANTS]
if unknown:
    raise SystemExit("profile_plane.py: unknown variants %s (known: %s)" % (unknown, ", ".join(VARIANTS)))
surfaces = sorted(set(VARIANTS[n][0] for n in chosen))
out = os.path.join(REPO, "bench", "profile_plane.h5")  # names nothing: the record's bed_cache is the cache



def probe(grains=None, steps=None):
    """The machine-speed probe's scene (yade_scripts/speed_probe.py) timed here: particle-steps per CPU second.

    With ``grains``, the same lattice scene with that many grains (as many columns as keep its 20 rows),
    timed over ``steps`` steps: a probe of a campaign bed's size.
    """
    import speed_probe
    kept = speed_probe.GRAINS, speed_probe.COLUMNS
    if grains:
        speed_probe.GRAINS, speed_probe.COLUMNS = grains, grains // 20
    try:
        O.reset()
        speed_probe.build()
        scene.advance(speed_probe.WARMUP)
        n = steps or speed_probe.STEPS
        c0 = time.process_time()
        scene.advance(n)
        rate = speed_probe.GRAINS * n / (time.process_time() - c0)
        O.reset()
    finally:
        speed_probe.GRAINS, speed_probe.COLUMNS = kept
    return rate


#: the size of the larger probe (the paper-size bed's grains) and its timed steps
BIG_PROBE, BIG_PROBE_STEPS = 2000, 2000
probe_before = probe()
big_before = probe(BIG_PROBE, BIG_PROBE_STEPS)
say("speed probe's scene (%d grains) before: %.3f M particle-steps/CPU s; the same lattice of %d grains: %.3f M" % (
    __import__("speed_probe").GRAINS, probe_before / 1e6, BIG_PROBE, big_before / 1e6))

# --- the warm states, one per surface ----------------------------------------
states = {}
for surface in surfaces:
    record = parameters.normalize(dict(base_record, intruder_surface=surface))
    result = simulation.Result()
    c0 = time.process_time()
    walls = simulation.prepare_bed(record, out, result)
    grains = scene.grain_ids()
    bed = scene.measure_bed(record, grains)
    result.attrs["bed_surface_z"] = bed["surface_z"]
    intruder = simulation.prepare_intruder(record, out, bed, grains, result)
    say("%s: bed %s, settled state %s (settled in %.2f s simulated; %.0f s CPU to here)" % (
        surface, "loaded" if result.attrs["bed_reused"] else "deposited", "loaded" if result.attrs["settle_reused"]
        else "settled", result.attrs["settle_time"], time.process_time() - c0))
    scene.make_shaking_engines(record)
    amplitude = scene.start_shaking(record, walls)
    c0 = time.process_time()
    scene.advance(int(round(WARM_TIME / O.dt)))
    say("%s: warm-up %.3f s simulated (%d steps) in %.1f s CPU; collider targetInterv %d, verletDist %g" % (
        surface, WARM_TIME, int(round(WARM_TIME / O.dt)), time.process_time() - c0,
        scene.engine("collider").targetInterv, scene.engine("collider").verletDist))
    O.saveTmp(surface)
    states[surface] = dict(record=record, walls=walls, grains=scene.grain_ids(), intruder=intruder, bed=bed,
                           amplitude=amplitude, surface_z=bed["surface_z"])


def bound_enlargement(grains):
    """Mean of (x extent of a grain's bounds - its diameter) / 2 over the grains (m): the sweep length given it."""
    total, n = 0.0, 0
    for i in grains:
        b = O.bodies[i]
        if b.bound is None:
            continue
        total += 0.5 * (b.bound.max[0] - b.bound.min[0]) - b.shape.radius
        n += 1
    return total / max(1, n)


#: timed steps of one variant before the next one runs (the variants alternate in chunks of this many steps)
CHUNK = 100


def load_variant(name):
    """Load the variant's warm state into the current scene and set its collider; return its measures (dict)."""
    surface, interv, verlet, _ = VARIANTS[name]
    O.loadTmp(surface)
    collider = scene.engine("collider")
    if interv is not None:
        collider.targetInterv = DEFAULT_INTERV if interv == "default" else interv
    if verlet is not None:
        collider.verletDist = -verlet
    scene.advance(ADAPT_STEPS)
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    return dict(cpu=0.0, steps=0, runs0=collider.numAction, inter=0, real=0, checks=0)


def finish_variant(name, m):
    """The measures of a variant whose scene is the current one, per step."""
    st = states[VARIANTS[name][0]]
    grains = st["grains"]
    steps = m["steps"]
    return dict(cpu=m["cpu"] / steps, runs=scene.engine("collider").numAction - m["runs0"],
                engines=dict((e.label or e.__class__.__name__, 1e-3 * e.execTime / steps) for e in O.engines),
                inter=m["inter"] / float(m["checks"]), real=m["real"] / float(m["checks"]), grains=len(grains),
                particles=len(grains) + len(st["intruder"].member_ids), sweep=bound_enlargement(grains))


def timed_repeat():
    """One repeat: every variant loaded into a scene of its own, then STEPS steps of each, alternating by CHUNK.

    The machine's speed changes within seconds when it is shared; alternating
    the variants every CHUNK steps gives each the same machine, which timing
    them one after the other did not (a variant's repeats then differed by up
    to 1.5x).
    """
    scenes = {}
    for k, name in enumerate(chosen):
        while k >= len(scene_ids):
            scene_ids.append(O.addScene())
        O.switchToScene(scene_ids[k])
        scenes[name] = (scene_ids[k], load_variant(name))
    O.timingEnabled = True
    done = 0
    while done < options.steps:
        n = min(CHUNK, options.steps - done)
        for name in chosen:
            sid, m = scenes[name]
            O.switchToScene(sid)
            c0 = time.process_time()
            scene.advance(n)
            m["cpu"] += time.process_time() - c0
            m["steps"] += n
            if (done // CHUNK) % 5 == 0:
                m["inter"] += len(O.interactions)
                m["real"] += O.interactions.countReal()
                m["checks"] += 1
        done += n
    O.timingEnabled = False
    out = {}
    for name in chosen:
        sid, m = scenes[name]
        O.switchToScene(sid)
        out[name] = finish_variant(name, m)
    O.switchToScene(scene_ids[0])
    return out


scene_ids = [O.thisScene]
for n in chosen:
    say("variant %-16s %s" % (n, VARIANTS[n][3]))
rows = dict((n, []) for n in chosen)
for rep in range(options.repeats):
    measured = timed_repeat()
    for n in chosen:
        m = measured[n]
        rows[n].append(m)
        say("repeat %d %-16s cpu %.3f ms/step  collider runs %d (every %.0f steps)  interactions %.0f (real %.0f)  "
            "bound enlargement %.3f mm  %.3f M particle-steps/CPU s" % (
                rep, n, 1e3 * m["cpu"], m["runs"], options.steps / max(1, m["runs"]), m["inter"], m["real"],
                1e3 * m["sweep"], m["particles"] / m["cpu"] / 1e6))


def median(values):
    v = sorted(values)
    k = len(v) // 2
    return v[k] if len(v) % 2 else 0.5 * (v[k - 1] + v[k])


say("summary (medians over %d repeats of %d steps; engines in us/step from YADE's timing)" % (
    options.repeats, options.steps))
reference = "rough" if "rough" in rows else chosen[0]
for n in chosen:
    ms = rows[n]
    cpu = median([m["cpu"] for m in ms])
    engines = {}
    for m in ms:
        for k, v in m["engines"].items():
            engines.setdefault(k, []).append(v)
    parts = "  ".join("%s %.0f" % (k, median(v)) for k, v in engines.items())
    ratios = [m["cpu"] / r["cpu"] for m, r in zip(ms, rows[reference])]
    say("%-16s cpu %.3f ms/step (x%s %s)  interactions/grain %.2f (real %.2f)  collider every %.0f steps  "
        "bound enlargement %.3f mm  %.3f M particle-steps/CPU s  [%s]" % (
            n, 1e3 * cpu, " ".join("%.2f" % r for r in ratios), reference,
            median([m["inter"] for m in ms]) / ms[0]["grains"], median([m["real"] for m in ms]) / ms[0]["grains"],
            options.steps / max(1.0, median([m["runs"] for m in ms])), 1e3 * median([m["sweep"] for m in ms]),
            ms[0]["particles"] / cpu / 1e6, parts))

# --- the recorder and the watchdog, per record, as simulation.shake calls them --------------------------
for surface in surfaces:
    st = states[surface]
    O.loadTmp(surface)
    record, intruder = st["record"], st["intruder"]
    result = simulation.Result()
    result.attrs["bed_surface_z"] = st["surface_z"]
    recorder = simulation.Recorder(result, intruder, st["walls"][0], O.time, intruder.centre()[2],
                                   simulation.surface_grains(record, result), record)
    bed_mass = sum(O.bodies[i].state.mass for i in recorder.grains)
    guard = watchdog.Watchdog(record, st["surface_z"], bed_mass, st["amplitude"])
    fenced = not intruder.meets_walls()
    n_records = 20
    c0 = time.process_time()
    for _ in range(n_records):
        recorder.record()
    cpu_record = (time.process_time() - c0) / n_records
    c0 = time.process_time()
    for _ in range(n_records):
        s = result.series
        guard.check(s["wall_x"][-1], recorder.grains_xz, (s["center_x"][-1], s["center_z"][-1]),
                    s["kinetic_energy"][-1], intruder_bounds=intruder.bounds() if fenced else None)
    cpu_guard = (time.process_time() - c0) / n_records
    every = simulation.record_interval_steps(record)
    step = median([m["cpu"] for n, ms in rows.items() if VARIANTS[n][0] == surface and VARIANTS[n][1] is None
                   and VARIANTS[n][2] is None for m in ms] or [float("nan")])
    say("%s: record every %d steps: recorder %.2f ms, watchdog %.2f ms per record = %.2f %% of the steps between "
        "records" % (surface, every, 1e3 * cpu_record, 1e3 * cpu_guard,
                     100.0 * (cpu_record + cpu_guard) / (every * step)))
probe_after = probe()
big_after = probe(BIG_PROBE, BIG_PROBE_STEPS)
bed_rate = [m["particles"] / m["cpu"] for m in rows.get("smooth", rows[chosen[0]])]
mean_probe, mean_big = 0.5 * (probe_before + probe_after), 0.5 * (big_before + big_after)
say("speed probe's scene after: %.3f M particle-steps/CPU s, the %d-grain lattice %.3f M; the paper-size bed (%s) "
    "ran at %.2f-%.2f of the probe's mean rate and %.2f-%.2f of the %d-grain lattice's" % (
        probe_after / 1e6, BIG_PROBE, big_after / 1e6, "smooth" if "smooth" in rows else chosen[0],
        min(bed_rate) / mean_probe, max(bed_rate) / mean_probe, min(bed_rate) / mean_big, max(bed_rate) / mean_big,
        BIG_PROBE))
