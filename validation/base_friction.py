"""The bed-base friction mu_b of the rough and the smooth No-ring, measured by a slow drag (issue 26).

On each seed's bed of the base-roughness campaign (paper2d's bed, at rest,
Γ = 0), the settled No-ring is dragged along x at 10 mm/s for 8 mm (two
grains) with its rotation blocked (``yade_scripts/drag.py``); mu_b is the
mean -F_x over the mean F_z of the contacts on its members after the first
quarter of the drag.  Both surfaces on the same bed: the difference is
paired by seed (exact Wilcoxon, :mod:`sinktilt.analysis.paired`).

::

    .venv/bin/python validation/base_friction.py [--seeds 1,2,3,4,5] [--jobs 2]

Each drag is written to ``validation/base-friction/drag-SURFACE-seedN.json``
and skipped when that file exists, so an interrupted measurement resumes;
the numbers go to stdout and ``validation/base-friction/claims.txt``.
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from sinktilt.analysis import paired  # noqa: E402

OUT = os.path.join(HERE, "base-friction")
#: the campaign whose beds (and settled intruders) the drags start from
BEDS = os.path.join(HERE, "base-roughness", "beds")
#: the campaign's bed and intruder (validation/base-roughness.toml's [base]), the No-ring
RECORD = {"geometry": "plane", "n_grains": 2000, "grain_diameter": 0.004, "grain_spread": 0.2, "box_x": 0.30,
          "intruder_diameter": 0.04, "intruder_height": 0.04, "ring_height_ratio": 0.2,
          "ring_thickness_ratio": 0.2, "intruder": "noring"}
SURFACES = ("rough", "smooth")
DRAG = {"--speed": "0.01", "--distance": "0.008", "--load": "1.0", "--skip": "0.25"}


def drag_path(surface, seed):
    """Where the drag of one surface on one seed's bed is written."""
    return os.path.join(OUT, "drag-%s-seed%d.json" % (surface, seed))


def run_drag(surface, seed):
    """Run one drag (unless its file exists); return its result dict."""
    path = drag_path(surface, seed)
    if not os.path.exists(path):
        record = dict(RECORD, intruder_surface=surface, seed=seed, bed_cache=BEDS)
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(record, f)
        args = ["yade", "-j1", "-n", "-x", os.path.join(REPO, "yade_scripts", "drag.py"), "--params", f.name,
                "--out", path]
        for key, value in DRAG.items():
            args += [key, value]
        proc = subprocess.run(args, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
        os.unlink(f.name)
        if proc.returncode != 0:
            raise RuntimeError("drag %s seed %d failed (exit %d): %s" % (surface, seed, proc.returncode,
                                                                         proc.stderr[-2000:]))
    with open(path) as f:
        return json.load(f)


def claims(results, seeds):
    """The measurement as text."""
    mu = dict((s, np.array([results[(s, k)]["mu_b"] for k in seeds])) for s in SURFACES)
    lines = ["bed-base friction mu_b of the No-ring dragged at %s m/s for %s m on base-roughness's beds at rest "
             "(contact friction 0.3), seeds %s:\n" % (DRAG["--speed"], DRAG["--distance"],
                                                       ", ".join(str(k) for k in seeds))]
    for s in SURFACES:
        lines.append("  %-6s: %s; mean %.3f, sd %.3f over seeds\n"
                     % (s, " ".join("%.3f" % v for v in mu[s]), mu[s].mean(), mu[s].std(ddof=1)))
    test = paired.wilcoxon_seeds(mu["rough"], mu["smooth"])
    lines.append("  rough - smooth: median %+.3f, Hodges-Lehmann %+.3f, two-sided exact Wilcoxon p = %.3g "
                 "(n = %d seeds)\n" % (test.median, test.hodges_lehmann, test.pvalue, test.n))
    return "".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="1,2,3,4,5")
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",")]
    os.makedirs(OUT, exist_ok=True)
    # seed by seed, so that two drags at a time share a bed rather than deposit two
    cells = [(s, k) for k in seeds for s in SURFACES]
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = dict((pool.submit(run_drag, *cell), cell) for cell in cells)
        for future in concurrent.futures.as_completed(futures):
            results[futures[future]] = future.result()
            sys.stderr.write("drag %s seed %d: mu_b %.3f\n" % (futures[future] + (results[futures[future]]["mu_b"],)))
    text = claims(results, seeds)
    with open(os.path.join(OUT, "claims.txt"), "w") as f:
        f.write(text)
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
