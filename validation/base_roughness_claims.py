"""The base-roughness campaign's tests and numbers (issue 26, test 1; hypotheses.md).

::

    .venv/bin/python validation/base_roughness_claims.py validation/base-roughness
    .venv/bin/python validation/base_roughness_claims.py --runs-for-seeds 1,2,3 [--surface smooth]

The first form prints every number of the pre-registration
(``validation/base-roughness/hypotheses.md``) from the study's
``summary.nc``: the runs' largest rotation R per surface, intruder, Γ and
seed, the tests H1-H5 (family A, Holm), the per-Γ view of H1 (family B,
Holm), the experiment's criterion, and the secondary numbers (log-rank
stratified by seed, Fisher on runs).  A seed counts when all 16 of its runs
are analysed; with fewer than the design's 8 seeds every line is headed
INTERIM (the tests are confirmatory on all 8 only).

The second form prints the run ids of a part (comma-separated, for
``run.py sweep --runs``): the runs of those seeds still to do.
"""

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from sinktilt.analysis import paired  # noqa: E402
from sinktilt.analysis.regime import EXPERIMENT_UPRIGHT_DEG, TILT_DEG, TOPPLE_DEG  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

SWEEP = os.path.join(HERE, "base-roughness.toml")
STUDY = os.path.join(HERE, "base-roughness")
#: the pre-registered design
DESIGN_SEEDS = 8
SURFACES = ("smooth", "rough")
INTRUDERS = ("noring", "ring")
#: the Gamma values of the experiment's criterion (upright in at least 7 of 8 seeds at each)
CRITERION_GAMMAS = (0.3, 0.5, 0.75)
ALPHA = 0.05


def load(study):
    """The study's summary.nc, loaded."""
    import xarray as xr
    path = Study(study).summary_path
    if not os.path.exists(path):
        raise SystemExit("%s: no summary.nc (run `run.py collect` and `run.py analyze` on it first)" % study)
    return xr.load_dataset(path)


def cube(summary, name):
    """``name`` as an array [surface, intruder, gamma, seed] (NaN where a run is not analysed)."""
    da = summary[name].where(summary["included"] == 1)
    if "variant" in da.dims:
        surface = [str(v) for v in summary["intruder_surface"].values]
        da = da.isel(variant=[surface.index(s) for s in SURFACES])
    else:  # a study of one surface: the other is missing
        da = da.expand_dims(variant=len(SURFACES)) * np.where(
            np.arange(len(SURFACES)) == 0, np.nan, 1.0)[:, None, None, None]
    return da.transpose("variant", "intruder", "gamma", "seed").sel(intruder=list(INTRUDERS)).values.astype(float)


def complete_seeds(summary):
    """Indices of the seeds whose every run (both surfaces, intruders, every Gamma) is analysed."""
    r = cube(summary, "max_rotation")
    return np.where(np.isfinite(r).all(axis=(0, 1, 2)))[0]


_p = paired.format_p


def claims(summary):
    """Every number of the pre-registration as text."""
    seeds = complete_seeds(summary)
    seed_values = summary["seed"].values[seeds]
    gammas = [float(g) for g in summary["gamma"].values]
    r = cube(summary, "max_rotation")[..., seeds]
    depth = cube(summary, "final_depth")[..., seeds] * 1e3
    n = len(seeds)
    interim = n < DESIGN_SEEDS
    out = []
    say = out.append
    say("base-roughness (issue 26, test 1): %d of the design's %d seeds complete (seeds %s)%s\n"
        % (n, DESIGN_SEEDS, ", ".join(str(int(s)) for s in seed_values) or "none",
           ": INTERIM, the tests are confirmatory on all 8 only" if interim else ""))
    say("R = largest rotation since the start of the shaking [deg], per seed:\n")
    for i, intruder in enumerate(INTRUDERS):
        for k, surface in enumerate(SURFACES):
            for j, gamma in enumerate(gammas):
                say("  %-6s %-6s Gamma %-4g: %s\n" % (intruder, surface, gamma,
                                                     " ".join("%5.1f" % v for v in r[k, i, j])))
    smooth, rough = 0, 1
    noring, ring = 0, 1
    mean_over_gamma = np.nanmean(r, axis=2) if n else np.zeros(r.shape[:2] + (0,))
    tests = []
    h1 = paired.wilcoxon_seeds(mean_over_gamma[rough, noring], mean_over_gamma[smooth, noring], "greater")
    tests.append(("H1 No-ring R, rough - smooth, seed means (one-sided Wilcoxon)", h1.pvalue,
                  "median %+.1f deg, Hodges-Lehmann %+.1f deg, n = %d" % (h1.median, h1.hodges_lehmann, h1.n)))
    upright = r < TILT_DEG
    h2 = paired.mcnemar_pairs(upright[smooth, noring].ravel(), upright[rough, noring].ravel())
    tests.append(("H2 No-ring upright (R < %g), smooth vs rough, (seed, Gamma) pairs (exact McNemar)" % TILT_DEG,
                  h2.pvalue, "upright on smooth only %d, on rough only %d, both %d, neither %d"
                  % (h2.first_only, h2.second_only, h2.both, h2.neither)))
    h3a = paired.wilcoxon_seeds(mean_over_gamma[smooth, ring], mean_over_gamma[smooth, noring], "greater")
    tests.append(("H3a smooth: Ring R - No-ring R, seed means (one-sided Wilcoxon)", h3a.pvalue,
                  "median %+.1f deg, Hodges-Lehmann %+.1f deg" % (h3a.median, h3a.hodges_lehmann)))
    toppled = np.where(np.isfinite(r), r > TOPPLE_DEG, np.nan)
    h3b = paired.mcnemar_pairs(toppled[smooth, ring].ravel(), toppled[smooth, noring].ravel())
    tests.append(("H3b smooth: toppled (R > %g), Ring vs No-ring, (seed, Gamma) pairs (exact McNemar)" % TOPPLE_DEG,
                  h3b.pvalue, "Ring only %d, No-ring only %d, both %d, neither %d"
                  % (h3b.first_only, h3b.second_only, h3b.both, h3b.neither)))
    h4 = paired.wilcoxon_seeds(mean_over_gamma[rough, ring], mean_over_gamma[smooth, ring])
    tests.append(("H4 Ring R, rough - smooth, seed means (two-sided Wilcoxon)", h4.pvalue,
                  "median %+.1f deg" % h4.median))
    depth_mean = np.nanmean(depth, axis=2) if n else np.zeros(depth.shape[:2] + (0,))
    h5 = paired.wilcoxon_seeds(depth_mean[rough, noring], depth_mean[smooth, noring])
    tests.append(("H5 No-ring final depth, rough - smooth, seed means (two-sided Wilcoxon)", h5.pvalue,
                  "median %+.2f mm (smooth %.1f, rough %.1f mm)"
                  % (h5.median, np.nanmean(depth_mean[smooth, noring]) if n else np.nan,
                     np.nanmean(depth_mean[rough, noring]) if n else np.nan)))
    adjusted = paired.holm([t[1] for t in tests])
    say("\nFamily A (Holm over %d tests, alpha %g)%s:\n" % (len(tests), ALPHA, " INTERIM" if interim else ""))
    for (name, p, detail), q in zip(tests, adjusted):
        verdict = "n/a" if not np.isfinite(q) else ("supported" if q < ALPHA else "not shown")
        say("  %s: p = %s, Holm %s -> %s; %s\n" % (name, _p(p), _p(q), verdict, detail))
    per_gamma = [paired.wilcoxon_seeds(r[rough, noring, j], r[smooth, noring, j], "greater")
                 for j in range(len(gammas))]
    adjusted = paired.holm([t.pvalue for t in per_gamma])
    say("\nFamily B, H1 per Gamma (one-sided Wilcoxon, Holm over %d)%s:\n"
        % (len(gammas), " INTERIM" if interim else ""))
    for gamma, t, q in zip(gammas, per_gamma, adjusted):
        say("  Gamma %-4g: median %+.1f deg, p = %s, Holm %s\n" % (gamma, t.median, _p(t.pvalue), _p(q)))
    say("\nThe experiment's criterion (smooth No-ring upright, R < %g, in >= 7 of 8 seeds at each of Gamma %s):\n"
        % (TILT_DEG, ", ".join("%g" % g for g in CRITERION_GAMMAS)))
    for gamma in [g for g in CRITERION_GAMMAS if g in gammas]:
        j = gammas.index(gamma)
        for k, surface in enumerate(SURFACES):
            values = r[k, noring, j]
            say("  Gamma %-4g %-6s: upright %d of %d (below the experiment's %g deg: %d)\n"
                % (gamma, surface, int(np.sum(values < TILT_DEG)), values.size, EXPERIMENT_UPRIGHT_DEG,
                   int(np.sum(values < EXPERIMENT_UPRIGHT_DEG))))
    say("\nSecondary (labelled as such):\n")
    say(survival_lines(summary, seeds, gammas))
    say(fisher_lines(toppled, upright, gammas))
    return "".join(out)


def survival_lines(summary, seeds, gammas):
    """Log-rank tests pooled over Gamma, stratified by seed (hypotheses.md), as text."""
    lines = []
    events = {"tilt": cube(summary, "tilt_passage_time")[..., seeds],
              "topple": cube(summary, "topple_passage_time")[..., seeds]}
    end = cube(summary, "record_end")[..., seeds]
    strata = np.broadcast_to(np.arange(len(seeds))[None, :], end.shape[2:]).ravel()
    for what, passage in events.items():
        arms = (("No-ring smooth vs rough", (0, 0), (1, 0)), ("Ring smooth vs rough", (0, 1), (1, 1)),
                ("smooth: Ring vs No-ring", (0, 1), (0, 0)))
        for label, a, b in arms:
            t1, o1 = paired.event_times(passage[a], end[a])
            t2, o2 = paired.event_times(passage[b], end[b])
            chi2, p = paired.logrank(np.r_[t1, t2], np.r_[o1, o2], np.r_[np.zeros(t1.size), np.ones(t2.size)],
                                     strata=np.r_[strata, strata])
            lines.append("  log-rank, time to %s, %s, stratified by seed: events %d vs %d of %d, "
                         "p = %s\n" % (what, label, o1.sum(), o2.sum(), o1.size, _p(p)))
    return "".join(lines)


def fisher_lines(toppled, upright, gammas):
    """Fisher's exact test on runs per Gamma (secondary: runs are not the unit), as text."""
    from scipy.stats import fisher_exact
    lines = []
    for j, gamma in enumerate(gammas):
        a, b = upright[0, 0, j], upright[1, 0, j]
        table = [[int(np.sum(a)), int(np.sum(~a))], [int(np.sum(b)), int(np.sum(~b))]]
        p_up = fisher_exact(table)[1] if a.size else np.nan
        ring_t, noring_t = toppled[0, 1, j], toppled[0, 0, j]
        table = [[int(np.nansum(ring_t)), int(np.sum(ring_t == 0))],
                 [int(np.nansum(noring_t)), int(np.sum(noring_t == 0))]]
        p_top = fisher_exact(table)[1] if ring_t.size else np.nan
        lines.append("  Fisher on runs, Gamma %-4g: No-ring upright smooth %d/%d vs rough %d/%d, p = %s; smooth "
                     "toppled Ring %d/%d vs No-ring %d/%d, p = %s\n"
                     % (gamma, np.sum(a), a.size, np.sum(b), b.size, _p(p_up), np.nansum(ring_t), ring_t.size,
                        np.nansum(noring_t), noring_t.size, _p(p_top)))
    return "".join(lines)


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
    summary = load(args.study)
    sys.stdout.write(claims(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
