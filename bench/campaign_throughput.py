"""Benchmark: the throughput campaigns really had, against the cost model.

    .venv/bin/python bench/campaign_throughput.py results/NAME [results/OTHER ...]

For each study directory, reads every run file's attributes (``shake_steps``,
``n_grains + n_intruder_members``, ``shake_wall_time``, and
``shake_cpu_time`` where recorded) and prints the median particle-steps per
second of the shaking phase, and the ratio of the measured run wall time to
``orchestrator/cost.py``'s estimate for the same parameters.  A ratio above 1
means the presets' estimates are optimistic on this machine.  Without
arguments it reads every study under results/.

A campaign run in parts ran on several machines.  The estimate a run is set
against is the one for the machine it ran on: the cost model's, scaled by
the speed factor its sweep recorded in the study's journal (``machine_factor``
of the ``sweep_start`` before the run's ``start``); a run whose journal
does not record it gets no ratio ("-").  The rate is also given per unit of that
factor ("model frame"), beside the cost model's own rate there: the two are
what a recalibration of ``orchestrator/cost.py`` compares.
"""

import glob
import os
import sys

import h5py
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)

from orchestrator import cost  # noqa: E402
from rate_over_time import run_record  # noqa: E402  (a run file's record as the current code reads it)


def run_factors(folder):
    """run_id -> the speed factor of the machine that ran it last (the journal's), for every run started."""
    from orchestrator.journal import read_journal, run_factors as journal_run_factors
    return journal_run_factors(read_journal(os.path.join(folder, "journal.jsonl")))


def study_rows(folder):
    """Per run: (particle-steps per wall s, per CPU s or NaN, measured / estimated wall time, the rate per unit
    of the machine's factor, the cost model's rate per unit factor, geometry, contact time, Verlet distance)."""
    here = cost.machine_factor()
    factors = run_factors(folder)
    rows = []
    for path in sorted(glob.glob(os.path.join(folder, "runs", "*.h5"))):
        with h5py.File(path, "r") as h5:
            a = h5.attrs
            params = run_record(a)
            particles = int(a["n_grains"] + a["n_intruder_members"])
            work = float(a["shake_steps"]) * particles
            cpu = float(a["shake_cpu_time"]) if "shake_cpu_time" in a else float("nan")
            # the machine the run ran on; a journal from before the factor was recorded does not say
            factor = factors.get(os.path.basename(path)[:-len(".h5")], float("nan"))
            # the estimate on that machine: the model's work at its factor, and the fixed start-up
            estimate = (cost.run_cost(params) - cost.STARTUP) * here / factor + cost.STARTUP
            # the estimate without deposition, against the run's wall time without it
            rows.append((work / float(a["shake_wall_time"]), work / cpu,
                         float(a["wall_time"]) / estimate if a["bed_reused"] else float("nan"),
                         work / float(a["shake_wall_time"]) / factor, cost.throughput(params) / here,
                         params["geometry"], params["contact_time"], params.get("verlet_distance", 0.5)))
    return rows


def main(folders):
    print("%-28s %5s %13s %8s %7s %12s %12s %12s %14s %14s" % (
        "study", "runs", "geometry", "t_c [ms]", "verlet", "p-steps/s", "per CPU s", "wall / est.",
        "model frame", "cost model"))
    for folder in folders:
        rows = study_rows(folder)
        if not rows:
            continue
        keys = sorted(set(r[5:] for r in rows))
        for key in keys:
            sel = [r for r in rows if r[5:] == key]
            wall, cpu, ratio, frame, model = (np.array([r[i] for r in sel]) for i in range(5))
            print("%-28s %5d %13s %8g %7g %12.3g %12s %12s %14s %14.3g" % (
                os.path.basename(os.path.normpath(folder)), len(sel), key[0], 1e3 * key[1], key[2],
                np.median(wall), "%.3g" % np.nanmedian(cpu) if np.isfinite(cpu).any() else "-",
                "%.2f" % np.nanmedian(ratio) if np.isfinite(ratio).any() else "-",
                "%.3g" % np.nanmedian(frame) if np.isfinite(frame).any() else "-", np.median(model)))


if __name__ == "__main__":
    main(sys.argv[1:] or sorted(glob.glob(os.path.join(REPO, "results", "*", ""))))
