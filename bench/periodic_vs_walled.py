"""Benchmark: the bed periodic along y against the walled 3D box of the same grains, per simulated second.

The same bed (grains, box, Verlet distance, Gamma) in ``3d`` and in
``3d_periodic_y``, bare (YADE's sphere-polyhedron contact ignores the
periodic shift, so the smooth intruder has no periodic bed, and a bare bed
compares the beds alone).  Each geometry's bed is deposited once and cached;
then the shaking runs alternate between the two geometries, REPEATS times,
in this one invocation, and the CPU seconds of shaking per simulated second
(``shake_cpu_time`` / duration) are compared.

    .venv/bin/python bench/periodic_vs_walled.py [--grains 1000] [--box-x 0.04] [--box-y 0.028]
        [--duration 0.2] [--repeats 3] [--beds DIR]

The defaults are a bed of 3d-wide's depth small enough for ``make bench``;
docs/performance.md section 12 ran ``--grains 2000 --box-x 0.056 --box-y 0.04``.
"""

import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shake_throughput import run  # noqa: E402

GEOMETRIES = ("3d", "3d_periodic_y")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grains", type=int, default=1000)
    parser.add_argument("--box-x", type=float, default=0.04)
    parser.add_argument("--box-y", type=float, default=0.028)
    parser.add_argument("--duration", type=float, default=0.2, help="simulated seconds of shaking per run")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--beds", help="the bed cache to use (default: a temporary folder)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        beds = args.beds or os.path.join(folder, "beds")
        base = {"n_grains": args.grains, "box_x": args.box_x, "box_y": args.box_y, "intruder": "none",
                "verlet_distance": 0.1, "gamma": 0.6, "ramp_cycles": 0.5, "bed_cache": beds, "snapshots": False}
        for g in GEOMETRIES:  # deposit and cache each bed
            run(dict(base, geometry=g, duration=0.01, ramp_cycles=0), folder, "deposit-" + g)
        cost = dict((g, []) for g in GEOMETRIES)
        print("%-14s %7s %10s %12s %14s" % ("geometry", "repeat", "CPU s/s", "interactions", "collider runs"))
        for rep in range(args.repeats):
            for g in GEOMETRIES:
                attrs = run(dict(base, geometry=g, duration=args.duration), folder, "%s-%d" % (g, rep))
                cost[g].append(attrs["shake_cpu_time"] / args.duration)
                print("%-14s %7d %10.1f %12d %14d" % (g, rep, cost[g][-1], attrs["interactions"],
                                                      attrs["shake_collider_runs"]))
                sys.stdout.flush()
        ratios = [p / w for p, w in zip(cost["3d_periodic_y"], cost["3d"])]
        print("periodic / walled, CPU per simulated second, each repeat: %s (min %.3f, max %.3f)"
              % (" ".join("%.3f" % r for r in ratios), min(ratios), max(ratios)))


if __name__ == "__main__":
    main()
