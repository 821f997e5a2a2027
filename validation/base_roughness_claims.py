"""The base-roughness campaign's tests and numbers (issue 26, test 1; hypotheses.md).

::

    .venv/bin/python validation/base_roughness_claims.py validation/base-roughness
    .venv/bin/python validation/base_roughness_claims.py --runs-for-seeds 1,2,3 [--surface smooth]

The second form prints the run ids of a part (comma-separated, for
``run.py sweep --runs``): the runs of those seeds still to do.
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

SWEEP = os.path.join(HERE, "base-roughness.toml")
STUDY = os.path.join(HERE, "base-roughness")


def part_run_ids(seeds, surface=None, study=STUDY):
    """Ids of the sweep's runs of ``seeds`` (and ``surface``, if given) without a run file in ``study``."""
    from orchestrator.sweep_spec import load_sweep_file
    sweep = load_sweep_file(SWEEP)
    runs = os.path.join(study, "runs")
    return [r.run_id for r in sweep.records
            if r.params["seed"] in seeds and (surface is None or r.params["intruder_surface"] == surface)
            and not os.path.exists(os.path.join(runs, r.run_id + ".h5"))]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", nargs="?", default=STUDY)
    parser.add_argument("--runs-for-seeds", help="print the ids still to run of these seeds (e.g. 1,2,3)")
    parser.add_argument("--surface", choices=("smooth", "rough"))
    args = parser.parse_args(argv)
    if args.runs_for_seeds:
        seeds = [int(s) for s in args.runs_for_seeds.split(",")]
        print(",".join(part_run_ids(seeds, args.surface, args.study)))
        return 0
    raise SystemExit("the claims are not written yet")


if __name__ == "__main__":
    sys.exit(main())
