"""Benchmark: the cost of a shaking step in the plane against the slab, and of YADE's O.run chunks.

Runs ``bench/yade/profile_step.py`` inside YADE on the default study's bed
(sinktilt/presets/quick.toml, no intruder) in the two one-grain-thick geometries,
one after the other in this invocation, and prints for each: CPU
milliseconds per step (one long ``O.run``, ``O.run`` in record-interval
chunks, ``O.step()`` loops: the run script uses the last), interactions,
and core-seconds per simulated second; then the plane/slab ratio.

    .venv/bin/python bench/plane_vs_slab.py [--steps 3000]
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import tomllib

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROFILE = os.path.join(REPO, "bench", "yade", "profile_step.py")


def quick_bed():
    """The default study's base parameters."""
    with open(os.path.join(REPO, "sinktilt", "presets", "quick.toml"), "rb") as f:
        return dict(tomllib.load(f)["base"])


def profile(params, folder, steps):
    """Run the profile in YADE; return {variant: mean cpu ms/step} and the counts."""
    path = os.path.join(folder, "%s.json" % params["geometry"])
    with open(path, "w") as f:
        json.dump(params, f)
    proc = subprocess.run(["yade", "-j1", "-n", "-x", PROFILE, path, str(steps)], capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"), cwd=folder)
    if proc.returncode != 0:
        sys.exit("profile failed:\n" + proc.stderr[-2000:])
    out = {}
    for line in proc.stdout.splitlines():
        m = re.match(r"PROFILE (\w+)\s+cpu ms/step ([\d. ]+?)\s+wall", line)
        if m:
            values = [float(v) for v in m.group(2).split()]
            out[m.group(1)] = sum(values) / len(values)
        m = re.match(r"PROFILE particles=(\d+) interactions=(\d+) real=(\d+)", line)
        if m:
            out["particles"], out["interactions"], out["real"] = (int(g) for g in m.groups())
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000, help="steps per measurement")
    args = parser.parse_args()
    base = dict(quick_bed(), intruder="none")
    dt = 0.00025 * 0.08
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        for geometry in ("plane", "quasi2d"):
            params = dict(base, geometry=geometry, bed_cache=os.path.join(folder, "beds"))
            results[geometry] = profile(params, folder, args.steps)
    print("%-8s %9s %12s %8s %10s %10s %10s %14s" % ("geometry", "particles", "interactions", "real",
                                                     "one run", "O.run 250", "O.step", "core-s/sim-s"))
    for geometry, r in results.items():
        print("%-8s %9d %12d %8d %10.3f %10.3f %10.3f %14.1f" % (
            geometry, r["particles"], r["interactions"], r["real"], r["one_run"], r["chunked"], r["stepped"],
            r["stepped"] * 1e-3 / dt))
    plane, slab = results["plane"], results["quasi2d"]
    print("plane / slab cost per step (O.step): %.2f; O.run chunks / O.step: plane %.2f, slab %.2f"
          % (plane["stepped"] / slab["stepped"], plane["chunked"] / plane["stepped"],
             slab["chunked"] / slab["stepped"]))


if __name__ == "__main__":
    main()
