#!/usr/bin/env python3
"""Model 2 (dt = t_c / 12.5) against model 3 (t_c / 8) on the default study's beds, over the same first 2 s.

Both archives start from the same beds and settled intruders (bit for bit:
the time step changes after the preparation), so the only difference is the
shaking's time step.  Prints, per intruder and Gamma, the mean over seeds and
the seeds' standard deviation of the immersion, the centre's sinking and the
folded tilt, and each run's regime (docs/performance.md section 3).

    .venv/bin/python validation/compare_time_steps.py
"""

import os
import sys


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from sinktilt.analysis.pipeline import analyze_study  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

#: the common duration (s): model 2 shook 2.5 s, model 3 2.0 s
UNTIL = 2.0


def summary(name):
    """The archived study ``validation/NAME`` cut at UNTIL and analysed again."""
    ds = Study(os.path.join(HERE, name)).open_study()
    return analyze_study(ds.sel(time=ds.time[ds.time <= UNTIL + 1e-9]))


def main():
    old, new = summary("quick-model2"), summary("quick-1000")
    rows = (("final_immersion", "immersion [mm]", 1e3), ("final_depth", "dh [mm]", 1e3),
            ("final_tilt_folded", "folded tilt [deg]", 1.0))
    for name, label, k in rows:
        print("== %s: model 2 -> model 3 (mean +- sd over seeds; the gap against the larger sd)" % label)
        for intruder in old.intruder.values:
            for gamma in old.gamma.values:
                a = k * old[name].sel(intruder=intruder, gamma=gamma).values
                b = k * new[name].sel(intruder=intruder, gamma=gamma).values
                gap, spread = b.mean() - a.mean(), max(a.std(ddof=1), b.std(ddof=1))
                print("  %-6s G=%.2f  %5.1f +- %4.1f -> %5.1f +- %4.1f   gap %+5.1f %s"
                      % (intruder, gamma, a.mean(), a.std(ddof=1), b.mean(), b.std(ddof=1), gap,
                         "within" if abs(gap) <= spread else "OUTSIDE"))
    for intruder in old.intruder.values:
        for model, s in (("m2", old), ("m3", new)):
            print("%s %-6s regimes by Gamma: %s" % (model, intruder, [list(r) for r in s["regime"].sel(
                intruder=intruder).values]))


if __name__ == "__main__":
    main()
