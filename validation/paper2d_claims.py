#!/usr/bin/env python3
"""The numbers behind the paper's claims, re-scored from ``validation/paper2d`` (issue 13).

It reads any campaign of both intruders over Gamma and seeds on model 3 the
same way (``validation/3d-wide`` too: docs/validation.md 7c).

Reads ``summary.nc`` and ``study.nc`` of the paper2d campaign (the plane,
2000 grains, both intruders, 8 Gamma values, 5 seeds) and prints, per
Gamma, every measure the claims table of docs/validation.md rests on: the
mean over seeds with its 95 % Student-t half-width (n counts the seeds done
so far, so that a campaign in progress reads too), the fractions of seeds
that tilted and toppled with their Wilson intervals, and the thresholds
with their spread across per-seed estimates.

- immersion [mm] and its gain after the start-up, in both intruders;
- the Ring minus the No-ring immersion, with Welch's 95 % half-width;
- folded tilt [deg], fractions tilted and toppled, Fisher's exact p of the
  Ring against the No-ring (the contrast the project exists for);
- the Ring's raw tilt 1 s after the start;
- sink times (No-ring), tilt times (Ring), the Ring's sink / tilt time;
- the final sink rate (has the depth settled?) and the Eq. 10 fit's rms.

    .venv/bin/python validation/paper2d_claims.py [DIR]
"""

import os
import sys

import numpy as np
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
from convergence_table import analysed, difference, interval  # noqa: E402
from regime_claims import ASPECT_ON_RECORD  # noqa: E402

from sinktilt.analysis.thresholds import count_table, stratified_exact_test, wilson_interval  # noqa: E402
from sinktilt.analysis.final import final_value  # noqa: E402
from results_schema.parameters import THREE_D_GEOMETRIES  # noqa: E402
from sinktilt.analysis.regime import TILT_DEG, TILTED, TOPPLE_DEG, TOPPLES, count as regime_count  # noqa: E402
from sinktilt.analysis.regime_map import base_depth  # noqa: E402
from sinktilt.plots.data import design_runs  # noqa: E402
from sinktilt.analysis.tilt_onset import cylinder_floating_margin  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

#: the toppled counts are pooled from this Gamma on, where both intruders tilt in every seed
POOLED_FROM = 0.4


def ok(summary, name, intruder, gamma):
    """The analysed seeds' values of ``name`` (the seeds not yet run left out)."""
    v = analysed(summary, name, intruder=intruder, gamma=gamma).astype(float)
    return v[np.isfinite(v)]


def text(values, k=1.0, digits=1):
    mean, half, n = interval(k * np.asarray(values, dtype=float))
    if n == 0:
        return "–"
    if n == 1:
        return "%.*f (n=1)" % (digits, mean)
    return "%.*f ± %.*f (n=%d)" % (digits, mean, digits, half, n)


def fraction(summary, intruder, gamma, which):
    sel = summary.sel(intruder=intruder, gamma=gamma)
    k, n = (int(v) for v in regime_count(sel["regime"].values, sel["included"].values, which))
    lo, hi = wilson_interval(k, n)[1:] if n else (np.nan, np.nan)
    return k, n, lo, hi


def main(folder):
    summary = Study(folder).open_summary()
    study = Study(folder).open_study()
    if "regime" not in summary:
        sys.exit("%s: its summary has no regimes (model %s); this script reads model 3's measures"
                 % (folder, summary.attrs.get("model_version", "1")))
    height = float(study["intruder_height"].max())
    print("%s: %d of %d runs analysed; H = %.0f mm; mean ± 95 %% half-width over the seeds done"
          % (os.path.basename(os.path.normpath(folder)), int(summary["included"].sum()),
             int(design_runs(study).sum()), height * 1e3))
    for name, label, k in (("final_immersion", "immersion [mm]", 1e3),
                           ("immersion_after_startup", "immersion gained after the start-up [mm]", 1e3),
                           ("final_tilt_folded", "folded tilt [deg]", 1.0),
                           ("final_sink_rate", "sink rate over the last cycles [mm/s]", 1e3),
                           ("sink_time", "sink time [s]", 1.0), ("tilt_time", "tilt time [s]", 1.0),
                           ("fit_p0_rms", "Eq. 10 fit rms [mm]", 1e3)):
        if name not in summary:
            continue
        print("\n== %s" % label)
        for g in summary.gamma.values:
            print("  Gamma %-5g No-ring %-24s Ring %s" % (g, text(ok(summary, name, "noring", g), k),
                                                        text(ok(summary, name, "ring", g), k)))
    for name, label, k in (("final_immersion", "immersion [mm]", 1e3),
                           ("immersion_after_startup", "immersion gained after the start-up", 1e3),
                           ("final_tilt_folded", "folded tilt [deg]", 1.0)):
        if name not in summary:
            continue
        print("\n== Ring minus No-ring %s (95 %% Welch)" % label)
        for g in summary.gamma.values:
            a, b = ok(summary, name, "noring", g), ok(summary, name, "ring", g)
            if a.size >= 2 and b.size >= 2:
                gap, half = difference(k * a, k * b)
                print("  Gamma %-5g %+6.1f ± %4.1f %s" % (g, gap, half, "(holds 0)" if abs(gap) <= half else ""))
    print("\n== runs whose depth settled (final_sink_rate below the rule), of the analysed")
    for g in summary.gamma.values:
        settled = [ok(summary, "depth_settled", i, g) for i in ("noring", "ring")]
        print("  Gamma %-5g No-ring %d/%d   Ring %d/%d" % (g, settled[0].sum(), settled[0].size,
                                                       settled[1].sum(), settled[1].size))
    print("\n== the Newtonian model: best p by Eq. 12 per seed, and Eq. 11 (p = 1) rms / Eq. 10 (p = 0) rms")
    for g in summary.gamma.values:
        cells = []
        for i in ("noring", "ring"):
            best = ok(summary, "best_p", i, g)
            # the ratio per seed before dropping the NaN, so that the two fits stay paired
            ratio = analysed(summary, "fit_p1_rms", intruder=i, gamma=g) / analysed(summary, "fit_p0_rms",
                                                                                 intruder=i, gamma=g)
            ratio = ratio[np.isfinite(ratio)]
            if not ratio.size:
                cells.append("%s –" % i)
                continue
            cells.append("%s p %s, rms ratio %.2f-%.2f" % (i, " ".join("%.1f" % v for v in best), ratio.min(), ratio.max()))
        print("  Gamma %-5g %s" % (g, "   ".join(cells)))
    print("\n== the contrast: seeds tilted (tilts or topples) and toppled, 95 % Wilson; Fisher p Ring vs No-ring, "
          "of each")
    for g in summary.gamma.values:
        nk, nn, nlo, nhi = fraction(summary, "noring", g, TILTED)
        rk, rn, rlo, rhi = fraction(summary, "ring", g, TILTED)
        nt = fraction(summary, "noring", g, TOPPLES)
        rt = fraction(summary, "ring", g, TOPPLES)
        p = stats.fisher_exact(count_table((rk, rn), (nk, nn)))[1] if nn and rn else np.nan
        q = stats.fisher_exact(count_table(rt[:2], nt[:2]))[1] if nn and rn else np.nan
        print("  Gamma %-5g No-ring tilted %d/%d [%.2f, %.2f] toppled %d/%d   Ring tilted %d/%d [%.2f, %.2f] "
              "toppled %d/%d   p = %.2f (tilted), %.2f (toppled)"
              % (g, nk, nn, nlo, nhi, nt[0], nt[1], rk, rn, rlo, rhi, rt[0], rt[1], p, q))
    strong = [g for g in summary.gamma.values if g >= POOLED_FROM]
    counts = [[sum(fraction(summary, i, g, TOPPLES)[j] for g in strong) for j in (0, 1)] for i in ("ring", "noring")]
    print("  toppled, pooled over Gamma >= %g: Ring %d/%d, No-ring %d/%d, Fisher p = %.1e"
          % (POOLED_FROM, counts[0][0], counts[0][1], counts[1][0], counts[1][1],
             stats.fisher_exact(count_table(*counts))[1]))
    for label, which in (("tilted", TILTED), ("toppled", TOPPLES)):
        tables = [count_table(fraction(summary, "ring", g, which)[:2], fraction(summary, "noring", g, which)[:2])
                  for g in strong]
        print("  %s within each Gamma >= %g (exact, stratified): Ring %d against %.1f expected, p = %.2g"
              % ((label, POOLED_FROM) + stratified_exact_test(tables)))
    print("\n== each seed's regime and largest raw rotation [deg]")
    for g in summary.gamma.values:
        cells = []
        for i in ("noring", "ring"):
            sel = summary.sel(intruder=i, gamma=g)
            cells.append(", ".join("%s %.0f" % (r, m) for r, m, n in zip(sel["regime"].values, sel["max_rotation"].values,
                                                                       sel["included"].values) if n == 1 and str(r)))
        print("  Gamma %-5g No-ring %-40s Ring %s" % (g, cells[0] or "–", cells[1] or "–"))
    base_middle_depths(study)
    if str(study["geometry"].values) in THREE_D_GEOMETRIES:
        floating_cylinder(study)
    print("\n== the Ring's raw tilt at t = 1 s [deg]")
    t = study["time"].values
    at = int(np.argmin(np.abs(t - 1.0)))
    for g in study.gamma.values:
        sel = study.sel(intruder="ring", gamma=g)
        values = sel["tilt"].isel(time=at).where(sel["status"] == "ok").values
        print("  Gamma %-5g %s" % (g, text(values[np.isfinite(values)])))
    print("\n== the Ring's sink time / tilt time (median over its runs, and the range)")
    for g in summary.gamma.values:
        s, th = (summary[n].sel(intruder="ring", gamma=g).values for n in ("sink_time", "tilt_time"))
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = s / th
        ratio = ratio[np.isfinite(ratio)]
        if ratio.size:
            print("  Gamma %-5g %.2f (%.2f-%.2f, n=%d)" % (g, np.median(ratio), ratio.min(), ratio.max(), ratio.size))
    print("\n== thresholds (the seed means' rule; spread over per-seed estimates)")
    for name in ("gamma_onset", "gamma_immersion_onset", "gamma_plateau", "gamma_tilt_onset", "gamma_tilt_plateau",
                 "gamma_slide"):
        if name in summary:
            cells = []
            for i in ("noring", "ring"):
                v = float(summary[name].sel(intruder=i))
                spread = float(summary[name + "_spread"].sel(intruder=i)) if name + "_spread" in summary else np.nan
                cells.append("%s %s%s" % (i, "%g" % v if np.isfinite(v) else "not found",
                                          " ± %.2g" % spread if np.isfinite(spread) else ""))
            print("  %-22s %s" % (name, "   ".join(cells)))


def base_middle(sel):
    """The depth series of the base's middle (:func:`sinktilt.analysis.regime_map.base_depth` at the raw tilt: the cylinder's own base)."""
    return base_depth(sel["immersion"].values, sel["tilt"].values, float(sel["intruder_diameter"]))


def base_middle_depths(study):
    """Each seed's final depth of the base's middle, the like-for-like depth of a leaning body.

    The stored immersion is the lowest point's: a body leaning θ gains
    (W/2) sin θ of it from the lean alone (14 mm for a 32 mm cylinder at
    60°), so the immersions of a leaning and an upright body do not compare.
    """
    print("\n== the base's middle's final depth [mm] (immersion less (W/2) sin(tilt), mean over the last cycles; "
          "seed by seed)")
    t = study["time"].values
    for g in study.gamma.values:
        cells = []
        for i in ("noring", "ring"):
            values = []
            for seed in study.seed.values:
                sel = study.sel(intruder=i, gamma=g, seed=seed)
                if str(sel["status"].values) == "ok":
                    values.append(1e3 * final_value(t, base_middle(sel), float(study["freq"].values))[0])
            cells.append(", ".join("%.1f" % v for v in values) or "–")
        print("  Gamma %-5g No-ring %-28s Ring %s" % (g, cells[0], cells[1]))


def floating_cylinder(study):
    """The No-ring's floating margin 8 s (1 - s) (H/D)^2 in 3D: where its turn was decided, where it toppled or ended.

    Per seed, s is the base's middle's depth (:func:`base_middle`) over H
    when the raw tilt first passed TILT_DEG, or at the end if it never did:
    the regime map's input (docs/regime.md), per seed rather than at the
    cell's median time; and again when it first passed TOPPLE_DEG
    (toppled), or at the end for the seeds that did not.  Against the map's
    margin M as fitted in the plane (regime_claims.ASPECT_ON_RECORD).
    """
    print("\n== the No-ring's floating margin as an upright cylinder, 8 s (1 - s) (H/D)^2 (the map's M, fitted in"
          "\n   the plane: %g), at s when the raw tilt from vertical first passed %g deg and %g deg (or at the end)"
          % (ASPECT_ON_RECORD["floating"], TILT_DEG, TOPPLE_DEG))
    for g in study.gamma.values:
        cells = []
        for seed in study.seed.values:
            sel = study.sel(intruder="noring", gamma=g, seed=seed)
            if str(sel["status"].values) != "ok":
                continue
            tilt = sel["tilt"].values
            height, diameter = float(sel["intruder_height"]), float(sel["intruder_diameter"])
            cell = []
            depths = base_middle(sel)
            times = [np.flatnonzero(tilt > angle) for angle in (TILT_DEG, TOPPLE_DEG)]
            times = [past[0] if past.size else tilt.size - 1 for past in times]
            for at in sorted(set(times)):
                depth = float(depths[at])
                cell.append("s %.2f at %.2f s: %.2f" % (depth / height, float(study["time"].values[at]),
                                                        cylinder_floating_margin(height, diameter, depth)))
            cells.append(" -> ".join(cell))
        print("  Gamma %-5g %s" % (g, "; ".join(cells) or "–"))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "paper2d"))
