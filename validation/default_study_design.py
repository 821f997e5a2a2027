"""The default study's duration and Gamma values, from the archives (issue 26, "Then").

::

    .venv/bin/python validation/default_study_design.py

Issue 26 asks the default study (``make run``, preset ``quick``) to last until
the seeds' rotations stop growing, to span the sinking onset and the Gamma
where the two intruders differ most, and to stay within 15 min on 2 cores,
trading Gamma values or seeds for length.  Test 2 (``validation/run-length``)
found no duration within 10 s at which the rotations stop (by the
pre-registered trend test: the Theil-Sen slope of the cycle means over the
last 2 s against 1 deg/s), so no length meets the first rule.  This script
applies the next rule that can be met, and the other two, to the archives:

- **duration**: the smallest whole second T by which every run of
  run-length (both intruders on the smooth base, Gamma 0.5 and 0.75, 9 seeds,
  10 s) is in the regime class by R (upright, tilted, toppled) that it has
  at 10 s.  R is a running maximum, so a class can only go up; the passage
  times are the summary's ``tilt_passage_time`` and ``topple_passage_time``;
- **the onset**: the Gamma on paper2d's grid below its sinking onset Gamma*
  (``gamma_onset``, both intruders);
- **the contrast**: the Gamma of base-roughness's smooth arm (5 s, 8 seeds)
  with the largest seed median of R(Ring) - R(No-ring).

It prints the evidence for each, what the rule leaves out (the later class
changes at Gamma = 0.3 on the smooth base, censored at 5 s, as a Kaplan-Meier
estimate), and the cost of candidate designs relative to the 2 s design of
models 3-4 (the machine factor cancels).  ``tests/test_validation.py`` checks
that the preset runs the design this prints.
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
from sinktilt.analysis import paired  # noqa: E402
from sinktilt.analysis.regime import TILT_DEG, TOPPLE_DEG  # noqa: E402

RUN_LENGTH = os.path.join(HERE, "run-length")
BASE_ROUGHNESS = os.path.join(HERE, "base-roughness")
PAPER2D = os.path.join(HERE, "paper2d")
SMOOTH = "intruder_surface=smooth"
#: the classes by R, in the order a run can pass through them
CLASSES = ("upright", "tilted", "toppled")
#: the design the default study ran in models 3-4 (sessions 6-19): the baseline of the cost ratios
PREVIOUS = {"duration": 2.0, "gamma": [0.3, 0.4, 0.55], "seed": [1, 2, 3]}


def _summary(folder):
    import xarray as xr
    return xr.open_dataset(os.path.join(folder, "summary.nc"))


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


def design():
    """The default study's duration and Gamma values by the three rules: {'duration': T, 'gamma': [...]}."""
    duration, _ = class_duration()
    below, _ = onset_gamma()
    contrast, _ = contrast_gamma()
    return {"duration": duration, "gamma": sorted({below, contrast})}


def relative_cost(candidate, base=PREVIOUS):
    """Estimated core-seconds of ``candidate`` over those of ``base`` (both on the quick preset's bed)."""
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

    return core_seconds(candidate) / core_seconds(base)


def _late_at_low_gamma(t):
    """Kaplan-Meier share of the smooth-base runs still upright by R at ``t`` (base-roughness, Gamma 0.3)."""
    summary = _summary(BASE_ROUGHNESS).sel(variant=SMOOTH, gamma=0.3)
    rows = []
    for intruder in ("noring", "ring"):
        run = summary.sel(intruder=intruder)
        time, observed = paired.event_times(run["tilt_passage_time"].values, run["record_end"].values)
        times, survival = paired.kaplan_meier(time, observed)
        still = survival[times <= t][-1] if np.any(times <= t) else 1.0
        last = float(np.nanmax(run["tilt_passage_time"].values))
        rows.append((intruder, int(observed.sum()), len(observed), float(still), last))
    return rows


def main(argv=None):
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    duration, table = class_duration()
    print("1. Duration: the smallest whole second after which no run of validation/run-length changes class by R")
    print("   (upright below %g deg, tilted, toppled from %g deg; 36 runs of 10 s on the smooth base)" % (TILT_DEG, TOPPLE_DEG))
    first = table[min(table)]
    for t, late in table.items():
        cells = ", ".join("%s %g: %d" % (i, g, int(late.sel(intruder=i, gamma=g)))
                          for i in first.intruder.values for g in first.gamma.values)
        print("   T = %2d s: %2d runs change class later (%s)" % (t, int(late.sum()), cells))
    summary = _summary(RUN_LENGTH)
    print("   the last passages: tilt %.2f s, topple %.2f s" % (float(summary["tilt_passage_time"].max()),
                                                            float(summary["topple_passage_time"].max())))
    print("   -> T = %g s" % duration)
    print("   What this leaves out, on the smooth base at Gamma = 0.3 (base-roughness, 8 seeds, censored at 5 s):")
    for intruder, events, runs, still, last in _late_at_low_gamma(duration):
        print("     %s: tilted in %d of %d runs, the last at %.2f s; Kaplan-Meier share still upright at %g s: %.2f"
              % (intruder, events, runs, last, duration, still))
    below, onset = onset_gamma()
    print("2. The onset: paper2d's sinking onset Gamma* = %g (both intruders); the grid value below it: %g"
          % (onset, below))
    contrast, medians = contrast_gamma()
    print("3. The contrast: base-roughness smooth arm, seed median of R(Ring) - R(No-ring) over 5 s:")
    print("   " + ", ".join("Gamma %g: %+.1f deg" % (float(g), float(m)) for g, m in zip(medians.gamma.values, medians.values)))
    print("   -> Gamma = %g" % contrast)
    chosen = design()
    print("Design: duration %g s, Gamma %s" % (chosen["duration"], chosen["gamma"]))
    print("Cost against the 2 s design of models 3-4 (Gamma %s, seeds %s; estimated core-seconds, the same machine):"
          % (PREVIOUS["gamma"], PREVIOUS["seed"]))
    for seeds in ([1, 2], [1, 2, 3]):
        candidate = dict(chosen, seed=seeds)
        print("   %d seeds: %.2fx" % (len(seeds), relative_cost(candidate)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
