#!/usr/bin/env python3
"""The convergence study's table: immersion and folded tilt against the time step and the contact time.

Reads ``validation/convergence/summary.nc`` and ``study.nc`` (the campaign of
``validation/convergence.toml``: the quick bed, both intruders, Gamma 0.3 and
0.75, seeds 1-3, and seeds 4-10 at Gamma 0.3 for t_c/8 and t_c/25).  For each intruder and Gamma it prints, at every level
that has all its seeds:

- the final immersion (mm) and the final folded tilt (degree): mean over
  seeds and the 95 % confidence half-width (Student t, n - 1 degrees of
  freedom), and the fraction of seeds that tilted (regime tilts or topples);
- the difference of the means from the reference level (the finest time
  step done; the default contact time for the stiffness), on the seeds
  both levels have, with the 95 % half-width of that difference (Welch),
  and whether the interval holds 0;
- t_c/8 against t_c/25 at Gamma 0.3 over the ten seeds both have;
- the bed's own response, the surface slip amplitude over the walls'
  (self-averaging: a referee's test of convergence that the seeds' chaos
  does not blur);
- for each time step and seed, when its run parts from the reference's
  (same bed, same settled intruder, bit-identical start) and how far apart
  they are in the first 0.5 s: a dt bias shows early, chaos later;
- for the stiffness, the immersion at the start of the shaking: the beds
  differ there (stiffness is a bed parameter), the time steps do not.

    .venv/bin/python validation/convergence_table.py [DIR]
"""

import os
import sys

import numpy as np
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from results_schema.layout import ABSENT  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402
from sinktilt.analysis.regime import TILTED, count as regime_count  # noqa: E402

#: the default contact time (s) and time step fraction of model 3
CONTACT, FRACTION = 0.00025, 0.125
ROWS = (("final_immersion", "immersion [mm]", 1e3), ("final_tilt_folded", "folded tilt [deg]", 1.0),
        # self-averaging: the bed's own response, which chaos does not scatter as it does a tilt
        ("surface_slip_ratio", "surface slip amplitude / wall amplitude", 1.0))
#: the paired runs of a seed part when their immersions differ by this much (m)
PARTED = 0.001


def interval(values):
    """(mean, 95 % half-width, n) of the finite values."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size < 2:
        return (float(v.mean()) if v.size else np.nan), np.nan, v.size
    return float(v.mean()), float(stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size)), v.size


def analysed(summary, name, **cell):
    """The per-seed values of ``name`` in one cell of a summary, NaN where the run was not analysed."""
    sel = summary.sel(**cell)
    return sel[name].where(sel["included"] == 1).values


def difference(a, b):
    """(mean(b) - mean(a), its 95 % half-width by Welch's t) of two samples."""
    a, b = (np.asarray(x, dtype=float)[np.isfinite(x)] for x in (a, b))
    va, vb = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    dof = (va + vb) ** 2 / (va ** 2 / (a.size - 1) + vb ** 2 / (b.size - 1)) if va + vb > 0 else 1.0
    return float(b.mean() - a.mean()), float(stats.t.ppf(0.975, dof) * np.sqrt(va + vb))


def variant(ds, **values):
    """The ``variant`` label whose parameter coordinates equal ``values`` (None if none)."""
    hit = np.ones(ds.sizes["variant"], dtype=bool)
    for name, value in values.items():
        hit &= np.isclose(ds[name].values.astype(float), value, rtol=1e-9, atol=0.0)
    return str(ds["variant"].values[np.flatnonzero(hit)[0]]) if hit.any() else None


def levels(summary):
    """(label, variant) of every level: the time steps finest first, then the stiffness."""
    out = []
    for f in sorted(set(float(f) for f in summary.timestep_fraction.values)):
        v = variant(summary, contact_time=CONTACT, timestep_fraction=f)
        if v is not None:
            out.append(("dt = t_c/%g" % (1.0 / f), v))
    for c in sorted(set(float(c) for c in summary.contact_time.values)):
        v = variant(summary, contact_time=c, timestep_fraction=FRACTION)
        if c != CONTACT and v is not None:
            out.append(("t_c = %g ms (dt = t_c/8)" % (c * 1e3), v))
    return out


def designed(status):
    """Which of a cell's statuses are runs of the design (done or not): every one but the absent."""
    return np.asarray(status) != ABSENT


def complete(summary, levels_, **cell):
    """The levels whose every designed seed of ``cell`` (intruder, gamma) is done.

    A level may have more seeds than another (the ten at Gamma 0.3): the
    seeds the design does not have are "absent" and do not count.
    """
    out = []
    for label, v in levels_:
        status = summary.status.sel(variant=v, **cell).values
        runs = designed(status)
        if runs.any() and (status[runs] == "ok").all():
            out.append((label, v))
    return out


#: the ten-seed comparison (a referee's request, docs/regime.md): the default step against t_c/25 at Gamma 0.3
TEN_SEEDS = dict(gamma=0.3, fine=0.04)


def print_ten_seeds(summary):
    """t_c/8 against t_c/25 at Gamma 0.3 over every seed both have: immersion, folded tilt, fraction tilted."""
    default = variant(summary, contact_time=CONTACT, timestep_fraction=FRACTION)
    fine = variant(summary, contact_time=CONTACT, timestep_fraction=TEN_SEEDS["fine"])
    if default is None or fine is None or TEN_SEEDS["gamma"] not in summary.gamma.values:
        return
    print("\n== t_c/8 against t_c/25 at Gamma = %g, every seed both ran: mean +- 95 %% half-width; "
          "t_c/8 minus t_c/25 (95 %% Welch); seeds tilted and Fisher's exact p" % TEN_SEEDS["gamma"])
    for intruder in summary.intruder.values:
        cell = dict(intruder=intruder, gamma=TEN_SEEDS["gamma"])
        status = [summary.status.sel(variant=v, **cell).values for v in (default, fine)]
        both = (status[0] == "ok") & (status[1] == "ok")
        if both.sum() < 2:
            continue
        regimes = [[str(r) for r in summary["regime"].sel(variant=v, **cell).values[both]] for v in (default, fine)]
        tilted = [int(regime_count(rs, None, TILTED)[0]) for rs in regimes]
        n = int(both.sum())
        p = stats.fisher_exact([[tilted[0], n - tilted[0]], [tilted[1], n - tilted[1]]])[1]
        cells = []
        for name, k, unit in (("final_immersion", 1e3, "mm"), ("final_tilt_folded", 1.0, "deg")):
            a, b = (k * summary[name].sel(variant=v, **cell).values[both] for v in (fine, default))
            gap, half = difference(a, b)
            (ma, ha, _), (mb, hb, _) = interval(b), interval(a)
            cells.append("%s t_c/8 %.1f +- %.1f, t_c/25 %.1f +- %.1f, difference %+.1f +- %.1f %s%s"
                         % (name, ma, ha, mb, hb, gap, half, unit, " (holds 0)" if abs(gap) <= half else " DIFFERS"))
        print("  %-6s n=%d  %s;  tilted %d/%d against %d/%d, p = %.2f" % (intruder, n, ";  ".join(cells), tilted[0], n,
                                                                          tilted[1], n, p))


def main(folder):
    summary = Study(folder).open_summary()
    study = Study(folder).open_study()
    every = levels(summary)
    default = variant(summary, contact_time=CONTACT, timestep_fraction=FRACTION)
    print("levels: %s (a cell's reference: its finest time step done; the stiffness against t_c/8)"
          % ", ".join(l for l, _ in every))
    for name, text, k in ROWS:
        print("\n== %s: mean +- 95 %% half-width over seeds; difference from the reference (95 %% Welch)" % text)
        for intruder in summary.intruder.values:
            for gamma in summary.gamma.values:
                cell = dict(intruder=intruder, gamma=gamma)
                done = complete(summary, every, **cell)
                steps = [x for x in done if x[0].startswith("dt")]
                print("  %s, Gamma = %g" % (intruder, gamma))
                for label, v in done:
                    values = k * summary[name].sel(variant=v, **cell).values
                    mean, half, n = interval(values)
                    regimes = [str(r) for r in summary["regime"].sel(variant=v, **cell).values if str(r)]
                    tilted = int(regime_count(regimes, None, TILTED)[0])
                    if label.startswith("dt"):
                        family = steps[0] if steps else None
                    else:
                        family = next((x for x in steps if x[1] == default), None)
                    line = "    %-26s %6.2f +- %5.2f  (n=%d, tilted %d/%d)" % (label, mean, half, n, tilted,
                                                                              len(regimes))
                    if family is not None and family[1] != v:
                        ref = k * summary[name].sel(variant=family[1], **cell).values
                        # on the seeds both levels have: seeds 1-3 where one level has ten
                        common = np.isfinite(ref) & np.isfinite(values)
                        gap, gap_half = difference(ref[common], values[common])
                        line += "   vs %s: %+6.2f +- %5.2f %s" % (family[0], gap, gap_half,
                                                                 "(holds 0)" if abs(gap) <= gap_half else "DIFFERS")
                    print(line)
    print("\n== paired runs (same seed, bit-identical start): when the immersion of a time step first differs from "
          "the reference's by %g mm, and the largest difference in the first 0.5 s [mm]" % (PARTED * 1e3))
    for intruder in study.intruder.values:
        for gamma in study.gamma.values:
            cell = dict(intruder=intruder, gamma=gamma)
            steps = [x for x in complete(summary, every, **cell) if x[0].startswith("dt")]
            if len(steps) < 2:
                continue
            ref_series = study["immersion"].sel(variant=steps[0][1], **cell)
            for label, v in steps[1:]:
                series = study["immersion"].sel(variant=v, **cell)
                parts, early = [], []
                t = study.time.values
                for seed in study.seed.values:
                    both = [str(summary.status.sel(variant=x, seed=seed, **cell).values) for x in (v, steps[0][1])]
                    if both != ["ok", "ok"]:
                        continue
                    gap = np.abs(series.sel(seed=seed).values - ref_series.sel(seed=seed).values)
                    over = np.flatnonzero(np.isfinite(gap) & (gap > PARTED))
                    parts.append(t[over[0]] if over.size else np.nan)
                    window = np.isfinite(gap) & (t <= 0.5)
                    early.append(1e3 * gap[window].max() if window.any() else np.nan)
                print("  %-6s G=%-5g %s vs %s: parted at %s s; early max %s mm" % (
                    intruder, gamma, label, steps[0][0], ", ".join("%.2f" % p for p in parts),
                    ", ".join("%.3f" % e for e in early)))
    print_ten_seeds(summary)
    print("\n== immersion at the start of the shaking [mm] (mean over the seeds every level has; the beds differ "
          "with the stiffness)")
    shared = [seed for seed in study.seed.values
              if all((summary.status.sel(variant=v, seed=seed) == "ok").all() for _, v in every)]
    for label, v in every:
        start = 1e3 * study["immersion"].sel(variant=v, seed=shared).isel(time=0)
        print("  %-26s %s" % (label, "  ".join("%s %.2f" % (i, float(start.sel(intruder=i).mean()))
                                               for i in study.intruder.values)))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "convergence"))
