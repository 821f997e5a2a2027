"""Benchmark: the throughput campaigns really had, against the cost model.

    .venv/bin/python bench/campaign_throughput.py results/NAME [results/OTHER ...]

For each study directory, reads every run file's attributes (``shake_steps``,
``n_grains + n_intruder_members``, ``shake_wall_time``, and
``shake_cpu_time`` where recorded) and prints the median particle-steps per
second of the shaking phase, and the ratio of the measured run wall time to
``orchestrator/cost.py``'s estimate for the same parameters.  A ratio above 1
means the presets' estimates are optimistic on this machine.  Without
arguments it reads every study under results/.
"""

import glob
import json
import os
import sys

import h5py
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)

from orchestrator import cost  # noqa: E402


def study_rows(folder):
    """Per run: (particle-steps per wall s, per CPU s or NaN, measured / estimated wall time)."""
    rows = []
    for path in sorted(glob.glob(os.path.join(folder, "runs", "*.h5"))):
        with h5py.File(path, "r") as h5:
            a = h5.attrs
            params = json.loads(a["parameters"])
            particles = int(a["n_grains"] + a["n_intruder_members"])
            work = float(a["shake_steps"]) * particles
            cpu = float(a["shake_cpu_time"]) if "shake_cpu_time" in a else float("nan")
            # the estimate without deposition, against the run's wall time without it
            rows.append((work / float(a["shake_wall_time"]), work / cpu,
                         (float(a["wall_time"])) / cost.run_cost(params) if a["bed_reused"] else float("nan"),
                         params["geometry"], params["contact_time"], params.get("verlet_distance", 0.5)))
    return rows


def main(folders):
    print("%-28s %5s %8s %8s %7s %12s %12s %12s" % ("study", "runs", "geometry", "t_c [ms]", "verlet",
                                                   "p-steps/s", "per CPU s", "wall / est."))
    for folder in folders:
        rows = study_rows(folder)
        if not rows:
            continue
        keys = sorted(set(r[3:] for r in rows))
        for key in keys:
            sel = [r for r in rows if r[3:] == key]
            wall, cpu, ratio = (np.array([r[i] for r in sel]) for i in range(3))
            print("%-28s %5d %8s %8g %7g %12.3g %12s %12s" % (
                os.path.basename(os.path.normpath(folder)), len(sel), key[0], 1e3 * key[1], key[2],
                np.median(wall), "%.3g" % np.nanmedian(cpu) if np.isfinite(cpu).any() else "-",
                "%.2f" % np.nanmedian(ratio) if np.isfinite(ratio).any() else "-"))


if __name__ == "__main__":
    main(sys.argv[1:] or sorted(glob.glob(os.path.join(REPO, "results", "*", ""))))
