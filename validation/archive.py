"""Copy a finished study's small files into validation/NAME (not the raw runs).

    .venv/bin/python validation/archive.py results/paper2d-lite [more stores...]

Keeps what regenerates the figures and the report (study.nc, summary.nc,
snapshots/) and what they produced (summary.csv, figures/, report.md,
report.html), plus the sweep and its journal (run wall times, for the
core-hours).  ``python run.py figures --out validation/NAME`` and
``python run.py report --out validation/NAME`` then work on the copy.
"""

import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
KEEP = ("study.nc", "summary.nc", "summary.csv", "report.md", "report.html", "sweep.json", "journal.jsonl",
        "failures.json", "snapshots", "figures")


def archive(store):
    """Copy the files of ``store`` listed in KEEP into validation/<name of store>."""
    name = os.path.basename(os.path.normpath(store))
    target = os.path.join(HERE, name)
    os.makedirs(target, exist_ok=True)
    for item in KEEP:
        src = os.path.join(store, item)
        dst = os.path.join(target, item)
        if os.path.isdir(src):
            shutil.rmtree(dst, ignore_errors=True)
            shutil.copytree(src, dst)
        elif os.path.exists(src):
            shutil.copy2(src, dst)
    return target


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        print("archived", archive(path))
