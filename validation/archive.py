"""Copy a finished study's small files into validation/NAME (not the raw runs).

    .venv/bin/python validation/archive.py [--runs] results/paper2d-lite [more stores...]

Keeps what regenerates the figures and the report (study.nc, summary.nc,
snapshots/) and what they produced (summary.csv, figures/, report.md,
report.html), plus the sweep and its journal (run wall times, for the
core-hours).  ``python run.py figures --out validation/NAME`` and
``python run.py report --out validation/NAME`` then work on the copy.
With ``--runs`` the run files (``runs/*.h5``, 0.1-0.5 MB each) are kept
too, not the deposited beds (they rebuild deterministically): the study can
then be collected and analysed again, and a sweep into the copy resumes
without running anything twice.
"""

import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from results_schema.study_folder import ARCHIVED  # noqa: E402

#: the files of a study an archive keeps (never snapshots/: rebuilt by `run.py collect` from the run files)
KEEP = ARCHIVED


def archive(store, runs=False):
    """Copy the files of ``store`` listed in KEEP (and its run files if ``runs``) into validation/<name>."""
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
    if runs:
        os.makedirs(os.path.join(target, "runs"), exist_ok=True)
        for name in sorted(os.listdir(os.path.join(store, "runs"))):
            if name.endswith(".h5"):
                shutil.copy2(os.path.join(store, "runs", name), os.path.join(target, "runs", name))
    return target


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--runs"]
    if not args:
        sys.exit(__doc__)
    for path in args:
        print("archived", archive(path, runs="--runs" in sys.argv[1:]))
