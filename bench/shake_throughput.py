"""Benchmark: YADE throughput of the run script on the demo and the paper's quasi-2D bed.

Prints, per scene: particles, steps per second while shaking, particle-steps
per second, and wall seconds per simulated second (the number presets are
sized from).  Each scene runs twice: the first deposits and caches the bed,
the second reuses it; the setup-time ratio of the two is the saving of the
bed cache, measured in the same run.

    .venv/bin/python bench/shake_throughput.py [--duration 1.0]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import h5py

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHAKE = os.path.join(REPO, "yade_scripts", "shake.py")

SCENES = {
    "demo (3D, defaults)": {},
    "paper quasi-2D (2000 grains, 10x10 ring)": {
        "geometry": "quasi2d", "n_grains": 2000, "grain_spread": 0.01, "box_x": 0.30,
        "intruder_diameter": 0.04, "intruder_height": 0.04, "intruder": "ring",
        "ring_height_ratio": 0.2, "ring_thickness_ratio": 0.2, "gamma": 0.8},
}


def run(params, folder, name):
    """Run shake.py once; return the run file's attributes."""
    json_path = os.path.join(folder, name + ".json")
    out = os.path.join(folder, name + ".h5")
    with open(json_path, "w") as f:
        json.dump(params, f)
    proc = subprocess.run(["yade", "-j1", "-n", "-x", SHAKE, "--params", json_path, "--out", out],
                          capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if proc.returncode != 0:
        sys.exit("run failed:\n" + proc.stderr[-2000:])
    with h5py.File(out, "r") as h5:
        return dict(h5.attrs)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=1.0, help="simulated seconds of shaking per run")
    args = parser.parse_args()
    print("%-42s %9s %9s %12s %10s %14s" % ("scene", "particles", "steps/s", "p-steps/s", "wall/sim-s",
                                           "setup 2nd/1st"))
    with tempfile.TemporaryDirectory() as folder:
        for i, (scene, extra) in enumerate(SCENES.items()):
            params = dict(extra, duration=args.duration, bed_cache=os.path.join(folder, "beds"))
            first = run(params, folder, "s%d-first" % i)
            second = run(params, folder, "s%d-second" % i)
            particles = int(second["n_grains"] + second["n_intruder_members"])
            rate = second["shake_steps"] / second["shake_wall_time"]
            wall_per_sim = second["shake_wall_time"] / args.duration
            setup_ratio = ((second["wall_time"] - second["shake_wall_time"])
                           / (first["wall_time"] - first["shake_wall_time"]))
            print("%-42s %9d %9.0f %12.3g %10.1f %14.2f" % (scene, particles, rate, rate * particles,
                                                           wall_per_sim, setup_ratio))


if __name__ == "__main__":
    main()
