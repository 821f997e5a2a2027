"""The default study's duration and Gamma values, from the archives (issue 26, "Then").

::

    .venv/bin/python validation/default_study_design.py > validation/quick/claims.txt

Issue 26 asks the default study (``make run``, preset ``quick``) to last until
the seeds' rotations stop growing, to span the sinking onset and the Gamma
where the two intruders differ most, and to stay within 15 min on 2 cores,
trading Gamma values or seeds for length.  Test 2 (``validation/run-length``)
found no duration within 10 s at which the rotations stop (by the
pre-registered trend test: the Theil-Sen slope of the cycle means over the
last 2 s against 1 deg/s), so no length meets the first rule; its
pre-registration asks the default study to say so, and how fast its
rotations still change, which its report does.  The length is therefore set
by a rule chosen after run-length was read (post hoc, not pre-registered),
which some T always meets:

- **duration**: the smallest whole second T by which every run of
  run-length (both intruders on the smooth base, Gamma 0.5 and 0.75, 9 seeds,
  10 s) is in the class by R (upright below 10 deg, tilted, toppled from
  45 deg) that it has at 10 s.  R is the largest rotation since the start, a
  running maximum, so a class can only go up; the passage times are the
  summary's ``tilt_passage_time`` and ``topple_passage_time``.  This class is
  not the summary's ``regime``, which classes "tilts" by the final folded
  angle and can still change after T (printed below);
- **the onset**: the Gamma on paper2d's grid below its sinking onset Gamma*
  (``gamma_onset``, the first Gamma whose descent passes the depth floor,
  both intruders), beneath the bed's sliding threshold;
- **the contrast**: the Gamma of base-roughness's smooth arm (5 s, 8 seeds)
  with the largest seed median of R(Ring) - R(No-ring);
- **the seeds**: the most seeds (of 1, 2, 3) whose ``make run`` fits
  15 min on the slowest machine it was measured on, its measured time
  scaled by the cost model's ratio of the two designs.  With the length and
  the two Gamma fixed by the rules above, the seeds are what is left to
  trade (the issue: "trade Gamma values or seeds for length").

T is measured on paper2d's 2000-grain bed at Gamma >= 0.5 and assumed, not
shown, for the default study's 1500-grain bed and for its Gamma below the
onset.

It prints the evidence for each, what the length leaves out (how far R still
grows after T in run-length, how many summary regimes change after T, and the
smooth-base runs at Gamma = 0.3, whose passages come later), and the cost of candidate designs relative to the 2 s design of
models 3-4 (at the speed factor of the machine that timed ``make run``, :func:`ratio_machine_factor`, so that
the output does not depend on the machine that prints it).  Last, what the archived default
study (``validation/quick``, as ``make run`` makes it) shows, per run: the
largest rotation R and its class, the pipeline's regime, the centre's descent
and the immersion, and whether the rotation still turns at the end (the
report's trend test).  ``tests/test_validation.py`` checks that the preset
runs the design this prints, and that the docs quote these numbers.
"""

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from orchestrator import cost as costs  # noqa: E402
from orchestrator.sweep_spec import sweep_from_dict  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402
from sinktilt.analysis.final import ROTATION_RATE_WINDOW, STOPPED_ROTATION_RATE  # noqa: E402
from sinktilt.analysis.regime import TILT_DEG, TOPPLE_DEG  # noqa: E402
from run_length_claims import regime_class  # noqa: E402  (validation/ is on the path: the script's own folder)

RUN_LENGTH = os.path.join(HERE, "run-length")
BASE_ROUGHNESS = os.path.join(HERE, "base-roughness")
PAPER2D = os.path.join(HERE, "paper2d")
DEFAULT_STUDY = os.path.join(HERE, "quick")
SMOOTH = "intruder_surface=smooth"
#: the classes by R, in the order a run can pass through them
CLASSES = ("upright", "tilted", "toppled")
#: the design the default study ran in models 3-4 (sessions 6-19): the baseline of the cost ratios
PREVIOUS = {"duration": 2.0, "gamma": [0.3, 0.4, 0.55], "seed": [1, 2, 3]}
#: the end-to-end limit on 2 cores the issue sets (min)
CAP_MINUTES = 15.0
#: ``make run`` from a clean clone, timed with /usr/bin/time: (where, minutes, the design it ran); the
#: sweep's own wall time is in each archive's journal (validation/quick-model3, validation/quick-2seeds)
MEASURED = (("session 19's machine", 14.1, PREVIOUS),
            ("session 20's machine", 29.2, {"duration": 5.0, "gamma": [0.1, 0.5], "seed": [1, 2]}))


def _summary(folder):
    return Study(folder).open_summary()


def class_at(tilt_passage, topple_passage, t):
    """Class index by R at time ``t`` (0 upright, 1 tilted, 2 toppled); NaN passages are not reached."""
    tilt = np.asarray(tilt_passage, float)
    topple = np.asarray(topple_passage, float)
    return np.where(topple <= t, 2, np.where(tilt <= t, 1, 0))


def changes_after(summary, t):
    """Runs whose class by R at ``t`` differs from their class at the record's end, per (intruder, gamma)."""
    tilt, topple, end = (summary[v] for v in ("tilt_passage_time", "topple_passage_time", "record_end"))
    late = class_at(tilt.values, topple.values, t) != class_at(tilt.values, topple.values, end.values)
    return tilt.copy(data=late).sum("seed")


def class_duration(summary=None):
    """(T, table): the smallest whole second after which no run of run-length changes class by R."""
    summary = _summary(RUN_LENGTH) if summary is None else summary
    end = float(summary["record_end"].min())
    table = {}
    for t in range(1, int(np.floor(end)) + 1):
        table[t] = changes_after(summary, float(t))
    duration = next(t for t in sorted(table) if int(table[t].sum()) == 0)
    return float(duration), table


def onset_gamma(summary=None):
    """(Gamma below the onset, Gamma*): paper2d's grid value just below its sinking onset (both intruders)."""
    summary = _summary(PAPER2D) if summary is None else summary
    onsets = {float(v) for v in summary["gamma_onset"].values}
    if len(onsets) != 1:
        raise SystemExit("paper2d's intruders have different onsets %s; the rule needs one" % sorted(onsets))
    onset = onsets.pop()
    below = [float(g) for g in summary.gamma.values if g < onset]
    return max(below), onset


def contrast_gamma(summary=None):
    """(Gamma, medians): base-roughness's smooth-arm Gamma with the largest seed median of R(Ring) - R(No-ring)."""
    summary = (_summary(BASE_ROUGHNESS) if summary is None else summary).sel(variant=SMOOTH)
    rotation = summary["max_rotation"]
    medians = (rotation.sel(intruder="ring") - rotation.sel(intruder="noring")).median("seed")
    return float(medians.gamma[int(medians.argmax("gamma"))]), medians


def predicted_minutes(candidate, measured=MEASURED):
    """[(where, predicted minutes)] of ``candidate``'s ``make run``: each measurement scaled by the cost ratio.

    The scaling is linear in the whole time, the set-up and the reports
    included, which grow less than the runs: it errs short for a cheaper
    design, by about the set-up's minute.
    """
    return [(where, minutes * relative_cost(candidate, base=ran)) for where, minutes, ran in measured]


def seeds_rule(duration, gammas, choices=(1, 2, 3), measured=MEASURED, cap=CAP_MINUTES):
    """The most seeds of ``choices`` whose predicted ``make run`` fits ``cap`` minutes on every measured machine.

    The fewest of them if none fits (and :func:`main` says so).
    """
    for n in sorted(choices, reverse=True):
        candidate = {"duration": duration, "gamma": gammas, "seed": list(range(1, n + 1))}
        if max(m for _, m in predicted_minutes(candidate, measured)) <= cap:
            return candidate["seed"]
    return list(range(1, min(choices) + 1))


def design():
    """The default study by the four rules: {'duration': T, 'gamma': [...], 'seed': [...]}."""
    duration, _ = class_duration()
    below, _ = onset_gamma()
    contrast, _ = contrast_gamma()
    gammas = sorted({below, contrast})
    return {"duration": duration, "gamma": gammas, "seed": seeds_rule(duration, gammas)}


#: the journal of the machine the cost ratios are taken on: the one that timed the present design's make run
#: (session 20's, validation/quick-2seeds), whose speed factor its sweep recorded.  The cost model's fixed start-up
#: per run makes a ratio of designs depend a little on the factor (0.51x at 2.2, 0.52x at 1), and the claims
#: must not depend on the machine that prints them.
RATIO_MACHINE_JOURNAL = os.path.join(HERE, "quick-2seeds", "journal.jsonl")


def ratio_machine_factor():
    """The speed factor the cost ratios are taken at: the last one :data:`RATIO_MACHINE_JOURNAL` records."""
    from orchestrator.journal import read_journal, sweep_factors
    factors = [factor for _, factor in sweep_factors(read_journal(RATIO_MACHINE_JOURNAL)) if factor]
    if not factors:
        raise SystemExit("default_study_design: %s records no machine factor" % RATIO_MACHINE_JOURNAL)
    return float(factors[-1])


def relative_cost(candidate, base=PREVIOUS):
    """Estimated core-seconds of ``candidate`` over those of ``base`` (both on the quick preset's bed), on the
    machine of :func:`ratio_machine_factor`."""
    from orchestrator.machine import FACTOR_ENV
    from orchestrator.presets import preset_path
    import tomllib

    def core_seconds(change):
        with open(preset_path("quick"), "rb") as f:
            data = tomllib.load(f)
        data["base"]["duration"] = change["duration"]
        data["product"]["gamma"] = list(change["gamma"])
        data["product"]["seed"] = list(change["seed"])
        sweep = sweep_from_dict(data, "default_study_design", "candidate")
        return costs.sweep_cost(sweep.records)["core_seconds"]

    before = os.environ.get(FACTOR_ENV)
    os.environ[FACTOR_ENV] = repr(ratio_machine_factor())
    try:
        return core_seconds(candidate) / core_seconds(base)
    finally:
        if before is None:
            del os.environ[FACTOR_ENV]
        else:
            os.environ[FACTOR_ENV] = before


def late_passages_at_low_gamma(t, gamma=0.3):
    """The smooth-base runs of base-roughness at ``gamma`` (5 s): per intruder, (runs, tilted after t - 2 s,
    toppled after t - 2 s, still upright by R at the record's end, the last passage)."""
    summary = _summary(BASE_ROUGHNESS).sel(variant=SMOOTH, gamma=gamma)
    rows = []
    for intruder in ("noring", "ring"):
        run = summary.sel(intruder=intruder)
        tilt, topple = run["tilt_passage_time"].values, run["topple_passage_time"].values
        late = t - 2.0
        rows.append((intruder, tilt.size, int(np.sum(tilt > late)), int(np.sum(topple > late)),
                     int(np.sum(~np.isfinite(tilt))), float(np.nanmax(np.concatenate([tilt, topple])))))
    return rows


def after_duration(duration):
    """run-length re-analysed as if it had stopped at ``duration``: (R gain to 10 s, summary regime changed)."""
    from sinktilt.analysis.pipeline import analyze_study
    full = _summary(RUN_LENGTH)
    cut = analyze_study(Study(RUN_LENGTH).open_study().sel(time=slice(None, duration)))
    gain = full["max_rotation"] - cut["max_rotation"]
    changed = gain.copy(data=cut["regime"].values != full["regime"].values)
    return gain, changed


def _class_name(rotation):
    """The class by R of a largest rotation (deg): run-length's own rule (``run_length_claims.regime_class``)."""
    return CLASSES[int(regime_class(rotation))]


def print_study(folder=DEFAULT_STUDY):
    """What the default study's archive shows, run by run, and the Ring - No-ring contrast by seed."""
    summary = _summary(folder)
    seeds = [int(s) for s in summary.seed.values]
    print("The archived default study (%s): model %s, %d seed%s, Gamma %s, %g s"
          % (os.path.relpath(folder, REPO), summary.attrs.get("model_version"), len(seeds),
             "" if len(seeds) == 1 else "s",
             [float(g) for g in summary.gamma.values], float(summary["record_end"].min())))
    print("   per run: R (largest rotation) and its class, the regime, the centre's descent, the immersion,")
    print("   and the rotation's rate over the last %g s (still turning: |rate| >= %g deg/s)"
          % (ROTATION_RATE_WINDOW, STOPPED_ROTATION_RATE))
    for intruder in summary.intruder.values:
        for gamma in summary.gamma.values:
            for seed in seeds:
                run = summary.sel(intruder=intruder, gamma=gamma, seed=seed)
                rotation, rate = float(run["max_rotation"]), float(run["final_rotation_rate"])
                print("   %-6s Gamma %-4g seed %d: R %5.1f deg (%s), %s, descent %.1f mm, immersion %.1f mm, "
                      "rate %+.2f deg/s (%s)"
                      % (intruder, float(gamma), seed, rotation, _class_name(rotation), str(run["regime"].values),
                         1e3 * float(run["final_depth"]), 1e3 * float(run["final_immersion"]), rate,
                         "still turning" if abs(rate) >= STOPPED_ROTATION_RATE else "stopped by this measure"))
    rotation = summary["max_rotation"]
    turning = int((np.abs(summary["final_rotation_rate"]) >= STOPPED_ROTATION_RATE).sum())
    print("   still turning at the end: %d of %d runs" % (turning, int(summary["final_rotation_rate"].notnull().sum())))
    for gamma in summary.gamma.values:
        difference = (rotation.sel(intruder="ring", gamma=gamma) - rotation.sel(intruder="noring", gamma=gamma))
        print("   Gamma %g: R(Ring) - R(No-ring) by seed: %s" % (float(gamma), ", ".join(
            "%+.1f deg" % float(d) for d in difference.values)))


def main(argv=None):
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    duration, table = class_duration()
    print("1. Duration: the smallest whole second after which no run of validation/run-length changes class by R")
    print("   (upright below %g deg, tilted, toppled from %g deg; 36 runs of 10 s on the smooth base)" % (TILT_DEG, TOPPLE_DEG))
    first = table[min(table)]
    for t, late in table.items():
        cells = ", ".join("%s %g: %d" % (i, g, int(late.sel(intruder=i, gamma=g)))
                          for i in first.intruder.values for g in first.gamma.values)
        print("   T = %2d s: %2d runs change class by R later (%s)" % (t, int(late.sum()), cells))
    summary = _summary(RUN_LENGTH)
    print("   the last passages: tilt %.2f s, topple %.2f s" % (float(summary["tilt_passage_time"].max()),
                                                            float(summary["topple_passage_time"].max())))
    print("   -> T = %g s" % duration)
    gain, changed = after_duration(duration)
    print("   What it leaves out (run-length re-analysed as if it had stopped at %g s):" % duration)
    for intruder in gain.intruder.values:
        for gamma in gain.gamma.values:
            cell = gain.sel(intruder=intruder, gamma=gamma)
            print("     %-6s Gamma %-4g: R still grows by a seed median %.1f deg (largest %.1f) to 10 s; the summary's "
                  "regime changes in %d of %d seeds" % (intruder, float(gamma), float(cell.median("seed")),
                                                        float(cell.max("seed")),
                                                        int(changed.sel(intruder=intruder, gamma=gamma).sum()),
                                                        cell.sizes["seed"]))
    print("   and on the smooth base at Gamma = 0.3 (base-roughness, 8 seeds, 5 s; after 5 s not measured):")
    for intruder, runs, tilted, toppled, upright, last in late_passages_at_low_gamma(duration):
        print("     %s: %d of %d runs pass 10 deg and %d pass 45 deg after %g s; %d still below 10 deg at 5 s; the "
              "last passage at %.2f s" % (intruder, tilted, runs, toppled, duration - 2.0, upright, last))
    below, onset = onset_gamma()
    print("2. The onset: paper2d's sinking onset Gamma* = %g (both intruders); the grid value below it: %g"
          % (onset, below))
    contrast, medians = contrast_gamma()
    print("3. The contrast: base-roughness smooth arm, seed median of R(Ring) - R(No-ring) over 5 s:")
    rotation = _summary(BASE_ROUGHNESS).sel(variant=SMOOTH)["max_rotation"]
    seeds = rotation.sel(intruder="ring") - rotation.sel(intruder="noring")
    for g, m in zip(medians.gamma.values, medians.values):
        cell = seeds.sel(gamma=g)
        print("   Gamma %-4g: %+.1f deg (seeds %+.1f to %+.1f)" % (float(g), float(m), float(cell.min()),
                                                                 float(cell.max())))
    print("   -> Gamma = %g" % contrast)
    chosen = design()
    print("4. The seeds: the most that fit %g min on 2 cores end to end on every machine `make run` was timed on"
          % CAP_MINUTES)
    for where, minutes, ran in MEASURED:
        print("   measured: %.1f min on %s (%g s, Gamma %s, %d seeds)" % (minutes, where, ran["duration"],
                                                                       ran["gamma"], len(ran["seed"])))
    print("   cost against the 2 s design of models 3-4 (Gamma %s, seeds %s; estimated core-seconds, the same "
          "machine), and the predicted make run (each measurement times the cost ratio):"
          % (PREVIOUS["gamma"], PREVIOUS["seed"]))
    for n in (1, 2, 3):
        candidate = dict(chosen, seed=list(range(1, n + 1)))
        print("   %d seed%s: %.2fx; %s" % (n, "" if n == 1 else "s", relative_cost(candidate), ", ".join(
            "%.1f min on %s" % (m, where) for where, m in predicted_minutes(candidate))))
    fits = max(m for _, m in predicted_minutes(chosen)) <= CAP_MINUTES
    print("   -> %d seed%s%s" % (len(chosen["seed"]), "" if len(chosen["seed"]) == 1 else "s",
                                "" if fits else " (none fits: the fewest)"))
    print("Design: duration %g s, Gamma %s, seeds %s" % (chosen["duration"], chosen["gamma"], chosen["seed"]))
    if os.path.exists(Study(DEFAULT_STUDY).summary_path):
        print_study()
    else:
        print("The default study is not archived (%s)" % os.path.relpath(DEFAULT_STUDY, REPO))
    return 0


if __name__ == "__main__":
    sys.exit(main())
