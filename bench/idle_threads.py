"""Benchmark: what a run gains from a second OpenMP thread on idle cores (``run.py sweep --threads-when-idle``).

The same short 3D shaking on 3d-wide's bed size, in YADE processes started
as the local executor starts a run it gives N threads: ``yade -jN`` in
:func:`orchestrator.runner.run_environment` (OMP_NUM_THREADS=N, idle threads
asleep).  Each process is ``bench/yade/profile_shake3d.py``: the bed of
validation/3d-wide.toml (8200 grains of 4 mm in 112 x 80 mm, 0.25 ms
contacts, its No-ring at Gamma 0.6, seed 1) tiled from TILES x TILES copies
of a small bed with the same grains per area (deposited once, first, and
cached), the intruder placed on it, shaken WARM simulated seconds at full
amplitude, then STEPS steps timed: in the ``-j1`` process on one thread (its
lever ``baseline``), in the ``-j2`` process on two (``threads``, every engine
on the process's two threads, as a ``-j2`` run's engines are).  The ``-j2``
process also times its engines on one thread (the script's reference),
printed beside it.  ``-j1`` and ``-j2`` alternate, REPEATS times, in this one
invocation; each prints wall and CPU seconds per step (the CPU time of the
whole process: both threads count), and each repeat the ratios.

    .venv/bin/python bench/idle_threads.py [--steps 200] [--repeats 3] [--tiles 3] [--warm 0.02]
        [--sweep validation/3d-wide.toml] [--beds DIR]

The defaults should take 4-5 minutes on 2 idle cores (estimated; a check
with 5 steps took 84 s on busy ones).  The figures mean
something on idle cores only: where other processes keep the cores busy,
the two threads get less than a core between them (docs/performance.md
12.3); the load average before and after is printed.  Exits 69 when
``yade`` is missing.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)
sys.path.insert(0, HERE)

from orchestrator.runner import run_environment  # noqa: E402
from orchestrator.sweep_spec import SweepError, load_sweep_file  # noqa: E402
from run_all import UNAVAILABLE  # noqa: E402
from shake_throughput import run as run_shake  # noqa: E402

PROFILE = os.path.join(HERE, "yade", "profile_shake3d.py")
#: profile_shake3d.py's line for one timed lever
_LEVER = re.compile(r"^LEVER repeat \d+ (\S+)\s+cpu ([0-9.]+) ms/step wall ([0-9.]+) ms/step")
#: the threads compared, and the lever of profile_shake3d.py that puts the engines on them
CONFIGURATIONS = ((1, "baseline"), (2, "threads"))


def the_run(sweep_path):
    """The sweep's No-ring at Gamma 0.6, seed 1 (3d-wide's contrast cell): its parameter record (dict)."""
    try:
        records = load_sweep_file(sweep_path, kind="sweep").records
    except SweepError as err:
        sys.exit("idle_threads.py: %s" % err)
    for record in records:
        p = record.params
        if p["intruder"] == "noring" and p["gamma"] == 0.6 and p["seed"] == 1:
            return dict(p)
    sys.exit("idle_threads.py: %s has no No-ring run at Gamma 0.6, seed 1" % sweep_path)


def shown(path):
    """``path`` inside the repository as a relative path, elsewhere as it is."""
    relative = os.path.relpath(os.path.abspath(path), REPO)
    return path if relative.startswith("..") else relative


def small_bed(record, tiles):
    """The bare bed whose ``tiles`` x ``tiles`` copies fill ``record``'s box, with the same grains per area."""
    return dict(record, intruder="none", box_x=record["box_x"] / tiles, box_y=record["box_y"] / tiles,
                n_grains=int(round(record["n_grains"] / float(tiles * tiles))))


def timed_process(threads, lever, wide_json, small_json, args):
    """One ``yade -jN`` process of profile_shake3d.py; returns {lever: (cpu s/step, wall s/step)} and its wall time."""
    command = ["yade", "-n", "-j%d" % threads, "-x", PROFILE, wide_json, str(args.steps), "1", lever,
               "--tile", small_json, "--warm", repr(args.warm), "--no-profile"]
    t0 = time.time()
    proc = subprocess.run(command, capture_output=True, text=True, cwd=REPO, env=run_environment(threads))
    timings = {}
    for line in proc.stdout.splitlines():
        match = _LEVER.match(line)
        if match:
            timings[match.group(1)] = (float(match.group(2)) / 1e3, float(match.group(3)) / 1e3)
    if proc.returncode != 0 or lever not in timings:
        sys.exit("idle_threads.py: %s failed (exit status %d):\n%s\n%s"
                 % (" ".join(command), proc.returncode, proc.stdout[-2000:], proc.stderr[-2000:]))
    return timings, time.time() - t0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="steps timed in each process (default 200)")
    parser.add_argument("--repeats", type=int, default=3, help="times -j1 and -j2 alternate (default 3)")
    parser.add_argument("--tiles", type=int, default=3,
                        help="the bed is tiled from TILES x TILES copies of a small deposited bed (default 3: 911 "
                             "grains in 37 x 27 mm, deposited in about a minute; at 4 the run script cannot place "
                             "the grains' initial cloud in the narrower box)")
    parser.add_argument("--warm", type=float, default=0.02,
                        help="simulated seconds of shaking before the timing (default 0.02)")
    parser.add_argument("--sweep", default=os.path.join(REPO, "validation", "3d-wide.toml"),
                        help="the sweep whose No-ring at Gamma 0.6, seed 1 is run (default validation/3d-wide.toml)")
    parser.add_argument("--beds", help="the bed cache to use and keep (default: a temporary folder)")
    args = parser.parse_args()
    if shutil.which("yade") is None:
        print("idle_threads.py: the 'yade' program is not on PATH (make setup installs it)")
        sys.exit(UNAVAILABLE)
    started = time.time()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as folder:
        beds = args.beds or os.path.join(folder, "beds")
        wide = dict(the_run(args.sweep), bed_cache=beds)
        small = small_bed(wide, args.tiles)
        paths = []
        for name, record in (("wide", wide), ("small", small)):
            paths.append(os.path.join(folder, name + ".json"))
            with open(paths[-1], "w") as f:
                json.dump(record, f)
        print("bed: %d x %d copies of %d grains in %.1f x %.1f mm (%s), the No-ring %g mm; load average %.2f"
              % (args.tiles, args.tiles, small["n_grains"], 1e3 * small["box_x"], 1e3 * small["box_y"],
                 shown(args.sweep), 1e3 * wide["intruder_diameter"], load))
        t0 = time.time()
        # deposited by the run script itself, as a sweep would, into the cache the profiles load it from
        run_shake(dict(small, duration=0.01, ramp_cycles=0), folder, "deposit")
        print("small bed deposited in %.0f s" % (time.time() - t0))
        sys.stdout.flush()
        speedups, costs = [], []
        for rep in range(args.repeats):
            per = {}
            for threads, lever in CONFIGURATIONS:
                timings, wall = timed_process(threads, lever, paths[0], paths[1], args)
                per[threads] = timings[lever]
                extra = ""
                if lever != "baseline":
                    extra = " (its engines on one thread: wall %.4g, CPU %.4g s/step)" % timings["baseline"][::-1]
                print("repeat %d  -j%d  wall %.4g s/step  CPU %.4g s/step%s  [process %.0f s]"
                      % (rep, threads, per[threads][1], per[threads][0], extra, wall))
                sys.stdout.flush()
            speedups.append(per[1][1] / per[2][1])
            costs.append(per[2][0] / per[1][0])
            print("repeat %d  wall speed-up -j1/-j2 %.3f  CPU -j2/-j1 %.3f" % (rep, speedups[-1], costs[-1]))
    print("wall speed-up of -j2, each repeat: %s (min %.3f, max %.3f)"
          % (" ".join("%.3f" % r for r in speedups), min(speedups), max(speedups)))
    print("CPU per step of -j2 against -j1, each repeat: %s (min %.3f, max %.3f)"
          % (" ".join("%.3f" % r for r in costs), min(costs), max(costs)))
    print("%.0f s in all; load average before %.2f, after %.2f (idle cores: below 0.5)"
          % (time.time() - started, load, os.getloadavg()[0]))


if __name__ == "__main__":
    main()
