"""Benchmark: how fast each archived run's shaking went, in the order the runs ran, against the cost model.

    .venv/bin/python bench/rate_over_time.py [--factor F] [--runs] [validation/NAME ...]

For each study folder it joins the journal (``journal.jsonl``: when each
run started and ended, and the sweep parts) with each run file's timing
attributes (``shake_steps``, ``shake_cpu_time``, ``shake_wall_time``,
``wall_time``, ``n_grains``, ``n_intruder_members``, ``bed_reused``,
``settle_reused``, ``model_version``, ``parameters``).  It reads no series
and no snapshot: nothing of what a campaign measures, so it may be run on a
pre-registered campaign before it ends.

Per sweep part (from one ``sweep_start`` to the next) it prints the runs,
their models, the median and range of the shaking's particle-steps per CPU
second (grains plus intruder members, as :mod:`orchestrator.cost` counts
them), the median ratio of CPU to wall time (below 1: the run did not have
a core to itself), and the runs' wall time summed against the cost model's
estimate of the same runs (:func:`orchestrator.cost.run_cost`, plus the
deposition and settling a run did itself) at the machine factor F
(default: the one the part's ``sweep_start`` entry recorded, which journals
do from session 18 on, else this boot's, as an estimate now would use).  The last column is the
probe speed that would have made the estimate exact: the machine factor the
runs really had, times ``orchestrator.machine.REFERENCE_PROBE_SPEED``.
``--runs`` prints every run too.  ``--eta`` replays, per part, the ETA a
sweep now prints as its runs end (:class:`orchestrator.progress.Progress`:
each run's share of the estimate, :func:`orchestrator.cost.run_shares`,
scaled by the ended runs' wall time over their shares) against the time the
part really had left, and the first estimate against the part's wall time.
Without folders it reads every study under validation/ that has a journal.
docs/performance.md section 13.
"""

import argparse
import glob
import json
import os
import sys

import h5py
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPO)

from orchestrator import cost, machine  # noqa: E402
from orchestrator.journal import read_journal, sweep_factors  # noqa: E402
from results_schema import parameters, states  # noqa: E402

#: the run-file attributes read (timing and counts only)
ATTRS = ("shake_steps", "shake_cpu_time", "shake_wall_time", "wall_time", "n_grains", "n_intruder_members",
         "bed_reused", "settle_reused", "model_version", "parameters")


def run_record(attrs):
    """The run's parameter record as the current code reads it (a model-3 record had no smooth default)."""
    params = json.loads(attrs["parameters"])
    if int(attrs["model_version"]) < 4:
        params.setdefault("intruder_surface", "rough")  # the default until model 4
    known = dict((k, v) for k, v in params.items() if k in parameters.PARAMETERS)
    return parameters.normalize(known)


def read_runs(folder):
    """The study's runs, each a dict of its journal times and timing attributes, in the order they started."""
    entries = read_journal(os.path.join(folder, "journal.jsonl"))
    parts = sweep_factors(entries)
    ends = dict((e["run_id"], e) for e in entries if e["event"] == "end" and e.get("outcome", states.OK) == states.OK)
    runs = []
    for path in glob.glob(os.path.join(folder, "runs", "*.h5")):
        with h5py.File(path, "r") as h5:
            a = dict((k, h5.attrs[k]) for k in ATTRS if k in h5.attrs)
        rid = os.path.basename(path)[:-3]
        if rid not in ends or "shake_cpu_time" not in a:
            continue
        e = ends[rid]
        start = e.get("start", e["time"])
        part = sum(1 for p, _ in parts if p <= start)
        try:
            record = run_record(a)
        except (parameters.ParameterError, KeyError, ValueError):
            continue  # a record the current parameters no longer take (models 1-2)
        particles = float(a["n_grains"]) + float(a["n_intruder_members"])
        runs.append(dict(id=rid, start=start, end=e["time"], part=part, model=int(a["model_version"]), record=record,
                         rate=float(a["shake_steps"]) * particles / float(a["shake_cpu_time"]),
                         busy=float(a["shake_cpu_time"]) / float(a["shake_wall_time"]),
                         wall=float(e.get("wall_time", a["wall_time"])), deposited=not int(a["bed_reused"]),
                         settled=not int(a.get("settle_reused", 1)) and int(a["n_intruder_members"]) > 0))
    return sorted(runs, key=lambda r: r["start"]), parts


def estimate(run, factor):
    """The cost model's core seconds for one run at machine factor ``factor``, its own preparation included."""
    os.environ[machine.FACTOR_ENV] = repr(factor)
    record = run["record"]
    kept = cost.SMOOTH_PLANE_SPEED
    if run["model"] < 4:
        cost.SMOOTH_PLANE_SPEED = 1.0  # a smooth intruder before model 4 had YADE's adaptive bounds
    try:
        seconds = cost.run_cost(record)
        if run["deposited"]:
            seconds += cost.deposit_cost(record)
        if run["settled"]:
            seconds += cost.settle_cost(record)
    finally:
        cost.SMOOTH_PLANE_SPEED = kept
    return seconds


def _seconds(iso):
    """Seconds since the epoch of a journal time ('2026-12-21T05:49:12.123+00:00')."""
    import datetime
    return datetime.datetime.fromisoformat(iso).timestamp()


class _Cached(object):
    """The beds and settled states a part found made: those none of its runs had to make itself."""

    def __init__(self, runs):
        made_beds = set(r["bed_key"] for r in runs if r["deposited"])
        made_settled = set(r["settle_key"] for r in runs if r["settled"])
        self._beds = set(r["bed_key"] for r in runs) - made_beds
        self._settled = set(r["settle_key"] for r in runs) - made_settled

    def has_bed(self, key):
        return key in self._beds

    def has_settled(self, key):
        return key in self._settled


def eta_replay(sel, factor):
    """What the progress's ETA said at each run's end in one part, against the time the part had left.

    The part's starts and ends, in the order of their journal times, drive a
    real :class:`orchestrator.progress.Progress` on a clock set to each
    event's time, with each run's share of the part's estimate: its
    remaining time is what a sweep run now would have printed.

    Returns
    -------
    list of (int, float, float)
        (runs ended, predicted seconds left, actual seconds left), at every end but the last.
    """
    import io
    from orchestrator.progress import Progress
    from orchestrator.records import make_record
    os.environ[machine.FACTOR_ENV] = repr(factor)
    records = [make_record(r["record"]) for r in sel]
    for r, rec in zip(sel, records):
        r["bed_key"], r["settle_key"] = rec.bed_key, rec.settle_key
    shares = cost.run_shares(records, cached=_Cached(sel))
    now = [0.0]
    progress = Progress(len(sel), stream=io.StringIO(), bar=False,
                        estimates=dict((r["id"], s) for r, s in zip(sel, shares)), clock=lambda: now[0])
    events = sorted([(_seconds(r["start"]), 0, r) for r in sel] + [(_seconds(r["end"]), 1, r) for r in sel],
                    key=lambda e: (e[0], e[1]))
    finish = max(t for t, _, _ in events)
    out = []
    for t, is_end, r in events:
        now[0] = t
        if not is_end:
            progress.started(r["id"])
            continue
        progress.finished(r["id"], "ok", r["wall"])
        remaining = progress.remaining_seconds()
        if remaining is not None:
            # to the second, as the progress line prints it
            out.append((len(out) + 1, float(int(round(max(0.0, remaining)))), finish - t))
    return out


def main(argv):
    parser = argparse.ArgumentParser(prog="rate_over_time.py", description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="*", help="study folders (default: every one under validation/ with a "
                        "journal)")
    parser.add_argument("--factor", type=float, help="the machine factor of the estimates (default: the one a "
                        "part's journal entry recorded, else this boot's)")
    parser.add_argument("--runs", action="store_true", help="print every run")
    parser.add_argument("--eta", action="store_true", help="replay the self-correcting ETA per part")
    args = parser.parse_args(argv)
    if not args.folders:
        args.folders = sorted(os.path.dirname(p) for p in glob.glob(os.path.join(REPO, "validation", "*",
                                                                               "journal.jsonl")))
    if args.factor:
        os.environ[machine.FACTOR_ENV] = repr(args.factor)
    default, how = machine.speed_factor()
    print("estimates at machine factor %.3g (%s; a probe speed of %.3g M particle-steps per CPU s) where a part's "
          "journal did not record its own" % (default, how, default * machine.REFERENCE_PROBE_SPEED / 1e6))
    print("%-16s %4s %-20s %4s %5s %-20s %6s %6s %8s %8s %6s %9s" % (
        "study", "part", "first start (UTC)", "runs", "model", "M p-steps/CPU s", "cpu/wl", "factor", "wall [s]",
        "est. [s]", "wall/e", "probe fit"))
    for folder in args.folders:
        runs, parts = read_runs(folder)
        name = os.path.basename(os.path.normpath(folder))
        for part in sorted(set(r["part"] for r in runs)):
            sel = [r for r in runs if r["part"] == part]
            recorded = parts[part - 1][1] if part >= 1 else None
            factor = args.factor or recorded or default
            for r in sel:
                r["estimate"] = estimate(r, factor)
            rates = np.array([r["rate"] for r in sel]) / 1e6
            wall, est = sum(r["wall"] for r in sel), sum(r["estimate"] for r in sel)
            models = "/".join(str(m) for m in sorted(set(r["model"] for r in sel)))
            print("%-16s %4d %-20s %4d %5s %4.2f (%4.2f-%4.2f)   %6.2f %6.2f %8.0f %8.0f %6.2f %7.2f M" % (
                name, part, sel[0]["start"][:19], len(sel), models, np.median(rates), rates.min(), rates.max(),
                np.median([r["busy"] for r in sel]), factor, wall, est, wall / est,
                factor * machine.REFERENCE_PROBE_SPEED * est / wall / 1e6))
            if args.eta and len(sel) > 1:
                said = eta_replay(sel, factor)
                print("    ETA at each end, predicted / actual time left: %s"
                      % ", ".join("[%d] %.0f/%.0f s = %.2f" % (k, p, a, p / a) for k, p, a in said if a > 0))
            if args.runs:
                for r in sel:
                    p = r["record"]
                    print("    %s %s %-6s %-6s G=%-4g seed %-2d model %d  %.3f M/CPU s  cpu/wall %.2f  wall %.0f s  "
                          "est. %.0f s" % (r["start"][:19], r["id"], p["intruder"], p["intruder_surface"], p["gamma"],
                                            p["seed"], r["model"], r["rate"] / 1e6, r["busy"], r["wall"],
                                            r["estimate"]))


if __name__ == "__main__":
    main(sys.argv[1:])
