#!/usr/bin/env python3
"""Orchestrator overhead: study wall time against the runs' own wall times.

Runs ``python run.py sweep`` and ``collect`` for a preset into a fresh
directory and compares the study's wall time with the sum of the YADE runs'
wall times (from the journal: process start to end) divided by the runs in
parallel.  The difference is what the orchestrator costs: planning,
parameter files, process start, waiting for the slowest run, collection.
The in-script wall time the run files record (``wall_time`` attribute) is
shown too: the gap to the journal's figure is YADE's own start-up.

    python bench/orchestrator_overhead.py [--preset smoke] [--jobs 2] [--executor local] [--keep DIR]
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import h5py

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def timed(argv):
    """Run ``python run.py ARGV``; return (wall seconds, output)."""
    t0 = time.time()
    proc = subprocess.run([sys.executable, os.path.join(REPO, "run.py")] + argv, cwd=REPO,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode != 0:
        sys.exit("run.py %s failed (%d):\n%s" % (" ".join(argv), proc.returncode, proc.stdout))
    return time.time() - t0, proc.stdout


def main():
    """Measure and print the overhead."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--preset", default="smoke")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--executor", default="local", choices=("local", "yade-batch", "dask"))
    parser.add_argument("--keep", metavar="DIR", help="study directory to use and keep (default: a temporary one)")
    args = parser.parse_args()
    out = args.keep or tempfile.mkdtemp(prefix="sinktilt-bench-")
    if os.path.exists(os.path.join(out, "journal.jsonl")):
        sys.exit("%s already holds a study; give an empty --keep directory" % out)
    try:
        sweep_wall, _ = timed(["sweep", "--preset", args.preset, "--out", out, "--jobs", str(args.jobs),
                               "--executor", args.executor])
        collect_wall, _ = timed(["collect", "--out", out])
        with open(os.path.join(out, "journal.jsonl")) as handle:
            ends = [json.loads(line) for line in handle if '"event": "end"' in line]
        runs = [e for e in ends if e.get("outcome") == "ok"]
        process = sum(e["wall_time"] for e in runs)
        inside = 0.0
        for entry in runs:
            with h5py.File(os.path.join(out, "runs", entry["run_id"] + ".h5"), "r") as h5:
                inside += float(h5.attrs["wall_time"])
        parallel = min(args.jobs, len(runs)) or 1
        study = sweep_wall + collect_wall
        ideal = process / parallel
        print("preset %s: %d runs, %d jobs, executor %s, %s" % (args.preset, len(runs), args.jobs,
                                                              args.executor, out))
        print("  study wall time (sweep + collect)      %8.1f s  (sweep %.1f s, collect %.1f s)"
              % (study, sweep_wall, collect_wall))
        print("  sum of run wall times / %d jobs         %8.1f s  (sum %.1f s, journal: process start to end)"
              % (parallel, ideal, process))
        print("  orchestrator overhead                  %8.1f s  (%.1f %% of the study)"
              % (study - ideal, 100.0 * (study - ideal) / study if study else 0.0))
        print("  YADE start-up per run (journal - file)  %8.2f s  (file wall_time sum %.1f s)"
              % ((process - inside) / max(1, len(runs)), inside))
    finally:
        if not args.keep:
            shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main()
