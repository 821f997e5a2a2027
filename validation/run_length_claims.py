"""The run-length campaign's tests and numbers (issue 26, test 2; hypotheses.md).

::

    .venv/bin/python validation/run_length_claims.py validation/run-length
    .venv/bin/python validation/run_length_claims.py --runs-for-seeds 1,2,3

The first form prints every number of the pre-registration
(``validation/run-length/hypotheses.md``) from the study's ``study.nc`` and
``summary.nc``: the late slopes of the rotation and of the sinking, the
tests L1-L4 (one family, Holm), the plateaus, what 5 s missed, the
experiment's criterion, the duration by the stated trend test, and the
check of model 4 against base-roughness's smooth runs over their first 5 s
(a Wilcoxon test on R(5 s), and the largest series differences).  A seed
counts when all four of its runs are analysed; with fewer than the design's
9 seeds every line is headed INTERIM.

The rules for "stopped", the duration T, the plateau, L2's measure and L4's
direction are those of the referee's amendment (session 17), made before
any of the campaign's run files was read (hypotheses.md).

The second form prints the run ids of a part (comma-separated, for
``run.py sweep --runs``): the runs of those seeds still to do.
"""

import argparse
import collections
import functools
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from sinktilt.analysis import paired  # noqa: E402
from sinktilt.analysis.cycles import cycle_means, window_slope  # noqa: E402
from sinktilt.analysis.final import ROTATION_RATE_WINDOW, STOPPED_ROTATION_RATE  # noqa: E402
from sinktilt.analysis.lean import plane_rotation  # noqa: E402
from sinktilt.analysis.regime import TILT_DEG, TOPPLE_DEG  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402
from results_schema.tilt import rotation_since_start  # noqa: E402  (model 3's runs, the repeat check)

SWEEP = os.path.join(HERE, "run-length.toml")
STUDY = os.path.join(HERE, "run-length")
BASE_ROUGHNESS = os.path.join(HERE, "base-roughness")
#: the pre-registered design
DESIGN_SEEDS = 9
INTRUDERS = ("noring", "ring")
FREQ = 5.0  # the sweep keeps the default shaking frequency
#: the late window of the L tests (s)
LATE = (6.0, 10.0)
#: the window a trend at T looks back over (s), for the default study's duration: the pre-registered 2 s, which
#: every study's final_rotation_rate is taken over (the library owns it; a test pins it to hypotheses.md's)
TREND_WINDOW = ROTATION_RATE_WINDOW
#: stopped: the seeds' |slope| shown below this (deg/s), and each Gamma's seed median |slope| below it:
#: the pre-registered 1 deg/s, which every study's report quotes (pinned by a test as TREND_WINDOW is)
STOPPED_DEG_PER_S = STOPPED_ROTATION_RATE
#: the later tests' duration when no T qualifies (s): the campaign's own length
FALLBACK_T = 10.0
#: a late sinking slower than this (mm/s: 0.4 mm over the 4 s window, a tenth of a grain) is negligible
SINK_NEGLIGIBLE_MM_PER_S = 0.1
#: the plateau: the mean over the last PLATEAU_WINDOW s; the plateau time: within PLATEAU_BAND deg of it from then on
PLATEAU_WINDOW = 2.0
PLATEAU_BAND = 3.0
#: the time of the runs' first look (base-roughness's length)
FIVE_S = 5.0
ALPHA = 0.05


def load(study):
    """(study.nc, summary.nc) of ``study``, loaded."""
    import xarray as xr
    folder = Study(study)
    for path in (folder.study_path, folder.summary_path):
        if not os.path.exists(path):
            raise SystemExit("%s: no %s (run `run.py collect` and `run.py analyze` on it first)"
                             % (study, os.path.basename(path)))
    return xr.load_dataset(folder.study_path), xr.load_dataset(folder.summary_path)


_p = paired.format_p


class Runs(object):
    """Every run's series and measures as arrays [intruder, gamma, seed(, cycle)].

    Attributes
    ----------
    gammas, seeds : list
    t_cycle : ndarray
        Mid times of the whole cycles (s).
    rotation : ndarray [intruder, gamma, seed, cycle]
        Cycle means of the rotation since the start (deg), unwrapped in the
        shaking plane (:func:`sinktilt.analysis.lean.plane_rotation`).
    centre_depth_mm : ndarray [intruder, gamma, seed, cycle]
        Cycle means of the centre's depth below the current local surface,
        ``surface_z - center_z`` (mm): L2's measure of sinking.
    immersion_mm : ndarray [intruder, gamma, seed, cycle]
        Cycle means of the lowest point's immersion (mm), which a tilt also
        deepens: secondary.
    r_end, r_five : ndarray [intruder, gamma, seed]
        The largest rotation up to the end and up to 5 s (deg).
    complete : ndarray of int
        Indices of the seeds whose four runs are analysed.
    """

    def __init__(self, study, summary):
        self.gammas = [float(g) for g in study["gamma"].values]
        self.seeds = [int(s) for s in study["seed"].values]
        included = summary["included"].transpose("intruder", "gamma", "seed").sel(intruder=list(INTRUDERS)).values
        t = study["time"].values.astype(float)
        shape = (len(INTRUDERS), len(self.gammas), len(self.seeds))
        rotations, immersions, centres = [], [], []
        self.r_end = np.full(shape, np.nan)
        self.r_five = np.full(shape, np.nan)
        for idx in np.ndindex(*shape):
            cell = dict(intruder=INTRUDERS[idx[0]], gamma=self.gammas[idx[1]], seed=self.seeds[idx[2]])
            rotation = plane_rotation(study["tilt"].sel(**cell).values, study["tilt_azimuth"].sel(**cell).values)
            if included[idx] != 1:
                rotation = np.full_like(rotation, np.nan)
            tc, mean, _ = cycle_means(t, rotation, FREQ)
            _, imm, _ = cycle_means(t, study["immersion"].sel(**cell).values * 1e3, FREQ)
            centre = (study["surface_z"].sel(**cell).values - study["center_z"].sel(**cell).values) * 1e3
            _, cen, _ = cycle_means(t, centre, FREQ)
            rotations.append(mean)
            immersions.append(np.where(np.isfinite(mean), imm, np.nan))
            centres.append(np.where(np.isfinite(mean), cen, np.nan))
            if np.isfinite(rotation).any():
                self.r_end[idx] = np.nanmax(rotation)
                self.r_five[idx] = np.nanmax(np.where(t <= FIVE_S + 1e-9, rotation, np.nan))
        self.t_cycle = tc
        self.rotation = np.array(rotations).reshape(shape + (-1,))
        self.immersion_mm = np.array(immersions).reshape(shape + (-1,))
        self.centre_depth_mm = np.array(centres).reshape(shape + (-1,))
        self.complete = np.where(np.isfinite(self.r_end).all(axis=(0, 1)))[0]

    @functools.cached_property
    def late_rotation_slope(self):
        """The rotation's Theil-Sen slope over :data:`LATE` per run [intruder, gamma, seed] (deg/s): S_theta.

        Computed once: the claims, the plateau and the duration's fallback all use it.
        """
        return self.slopes(self.rotation, LATE)

    def slopes(self, series, window):
        """Theil-Sen slope per run of ``series`` [.., cycle] over the cycles inside ``window``, [intruder, gamma, seed].

        The rule of every study's ``final_rotation_rate``
        (:func:`sinktilt.analysis.cycles.window_slope`: the cycles whose mid
        time is inside the open window, NaN below 3 finite ones).
        """
        out = np.full(series.shape[:3], np.nan)
        for idx in np.ndindex(*out.shape):
            out[idx] = window_slope(self.t_cycle, series[idx], window)
        return out


def stopped(abs_slopes):
    """Whether one intruder's rotation is shown stopped: the rule of "steady" and of the duration T.

    Parameters
    ----------
    abs_slopes : ndarray [gamma, seed]
        Each run's |Theil-Sen slope| (deg/s) over the window, the complete seeds only.

    Returns
    -------
    (bool, WilcoxonResult, ndarray)
        Stopped if the seed values (mean over Gamma of |slope|) are shown
        below :data:`STOPPED_DEG_PER_S` (one-sided exact Wilcoxon, p < ALPHA)
        and each Gamma's seed median |slope| is below it; the test; the
        medians per Gamma.  The absolute slope, so that a rotation falling
        fast, or rising at one Gamma and falling at the other, is not
        stopped.
    """
    values = np.mean(abs_slopes, axis=0)
    test = paired.wilcoxon_seeds(values, np.full_like(values, STOPPED_DEG_PER_S), "less")
    medians = np.median(abs_slopes, axis=1) if abs_slopes.size else np.full(abs_slopes.shape[0], np.nan)
    shown = bool(np.isfinite(test.pvalue) and test.pvalue < ALPHA and np.all(medians < STOPPED_DEG_PER_S))
    return shown, test, medians


def plateau(runs):
    """(plateau level, plateau time) per run [intruder, gamma, seed].

    The level is θ's mean over the last :data:`PLATEAU_WINDOW` s; the time
    is the start of the first cycle from which θ's cycle means stay within
    :data:`PLATEAU_BAND` of it.  A run still moving at the end (late |S_θ|
    of :data:`STOPPED_DEG_PER_S` or more, rising or falling), or whose last
    cycle is outside the band, has no plateau: its time is inf (censored at
    the end), since a rotation that moves slowly enough stays inside any band
    around its own recent mean.
    """
    end = runs.t_cycle[-1] + 0.5 / FREQ
    last = runs.t_cycle > end - PLATEAU_WINDOW
    level = np.nanmean(runs.rotation[..., last], axis=-1)
    late = runs.late_rotation_slope
    when = np.full(level.shape, np.inf)
    for idx in np.ndindex(*level.shape):
        if not np.isfinite(level[idx]):
            when[idx] = np.nan
            continue
        if not abs(late[idx]) < STOPPED_DEG_PER_S:
            continue
        outside = np.where(np.abs(runs.rotation[idx] - level[idx]) > PLATEAU_BAND)[0]
        first = 0 if not outside.size else outside[-1] + 1
        if first >= runs.t_cycle.size:
            continue  # the last cycle itself is outside the band: censored
        when[idx] = runs.t_cycle[first] - 0.5 / FREQ
    return level, when


#: One test of the family; ``verdict(q)`` gives its verdict's text from the Holm-adjusted p, since each
#: hypothesis says what a significant p must also show (a direction, a size) to be "supported".
Test = collections.namedtuple("Test", "name pvalue detail verdict")


def plain_verdict(q):
    """Supported if the adjusted p is below :data:`ALPHA`."""
    return "supported" if q < ALPHA else "not shown"


def directed_verdict(shows, otherwise):
    """A verdict for which a significant p must also show ``shows`` (bool); ``otherwise`` says why not."""
    def verdict(q):
        if q < ALPHA and not shows:
            return "not shown" + otherwise
        return plain_verdict(q)
    return verdict


def turning_verdict(hodges_lehmann, abs_slopes):
    """L1's verdict: supported (said if slower than the stop), else whether the rotation is shown stopped.

    Parameters
    ----------
    hodges_lehmann : float
        The seed values' Hodges-Lehmann estimate of S_theta (deg/s).
    abs_slopes : ndarray [gamma, seed]
        The intruder's |S_theta| per run, for :func:`stopped`.
    """
    def verdict(q):
        if q < ALPHA:
            return "supported" + (" (growing slower than %g deg/s)" % STOPPED_DEG_PER_S
                                  if hodges_lehmann < STOPPED_DEG_PER_S else "")
        shown, test, medians = stopped(abs_slopes)
        why = "|S_theta| %s below %g deg/s: p = %s; Gamma medians %s" % (
            "shown" if shown else "not shown", STOPPED_DEG_PER_S, _p(test.pvalue),
            "/".join("%.2f" % v for v in medians))
        return "not shown" + (("; steady by %g s (%s)" % (LATE[0], why)) if shown
                              else "; not called steady (%s)" % why)
    return verdict


def _median(values, fmt):
    """The median of the finite values in ``fmt``, or 'n/a'."""
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    return fmt % np.median(values) if values.size else "n/a"


def regime_class(r):
    """0 upright, 1 tilted, 2 toppled (NaN kept) from the largest rotation."""
    return np.where(np.isfinite(r), np.where(r > TOPPLE_DEG, 2, np.where(r < TILT_DEG, 0, 1)), np.nan)


def duration_lines(runs, seeds):
    """The duration T by the pre-registered trend test (as amended before any read), as text.

    T is the smallest T whose window and every later one, up to the record's
    end, are :func:`stopped` for both intruders: a quiet spell followed by
    more turning sets no T, and the last window (8-10 s) must be stopped too.

    Parameters
    ----------
    runs : Runs
    seeds : array of int
        The complete seeds' indices.
    """
    lines = []
    end = int(round(runs.t_cycle[-1] + 0.5 / FREQ))
    verdicts = {}
    for T in range(3, end + 1):
        window = (T - TREND_WINDOW, float(T))
        magnitude = np.abs(runs.slopes(runs.rotation, window)[..., seeds])
        parts, both = [], True
        for i, intruder in enumerate(INTRUDERS):
            shown, test, medians = stopped(magnitude[i])
            both = both and shown
            seed_median = np.median(np.mean(magnitude[i], axis=0)) if magnitude[i].size else np.nan
            parts.append("%s |slope| seed median %.2f deg/s (Gamma medians %s), below %g: p = %s"
                         % (intruder, seed_median, "/".join("%.2f" % m for m in medians), STOPPED_DEG_PER_S,
                            _p(test.pvalue)))
        verdicts[T] = both
        lines.append("  T = %2d s (slope over %g-%g s): %s%s\n"
                     % (T, window[0], window[1], "; ".join(parts), " -> stopped" if both else ""))
    # the smallest T from which every later window is stopped too, and only if no rotation still grows at the end
    chosen = None
    for T in sorted(verdicts):
        if all(verdicts[later] for later in verdicts if later >= T):
            chosen = T
            break
    if chosen is not None:
        lines.append("  the duration by this rule: %d s (stopped at it and at every later T)\n" % chosen)
    else:
        late = np.abs(runs.late_rotation_slope[..., seeds])
        lines.append("  the duration by this rule: none within %d s (no T from which every later window is "
                     "stopped); the later tests run %g s, labelled \"not stopped: late median |S_theta| %s deg/s\"\n"
                     % (end, FALLBACK_T, ", ".join("%s %.2f" % (intruder, np.median(np.mean(late[i], axis=0)))
                                                   for i, intruder in enumerate(INTRUDERS))))
    return "".join(lines)


def repeat_lines(study, runs, base_roughness=BASE_ROUGHNESS):
    """Model 4 against model 3 over the first 5 s: R(5 s) paired by seed, and the largest series differences.

    The seeds compared are those complete in both studies; each seed's value
    is its mean over the Gamma of R(5 s), per intruder (hypotheses.md).
    """
    import xarray as xr
    path = Study(base_roughness).study_path
    if not os.path.exists(path):
        return "  base-roughness's study.nc is not here: not compared\n"
    other = xr.open_dataset(path)
    smooth = [str(v) for v in other["variant"].values].index("intruder_surface=smooth")
    other = other.isel(variant=smooth)
    n_t = other["time"].size
    same_time = np.array_equal(study["time"].values[:n_t], other["time"].values)
    names = ("depth", "tilt", "tilt_azimuth", "center_x", "center_z", "wall_x", "immersion", "kinetic_energy")
    worst = dict((name, 0.0) for name in names)
    r_other = np.full(runs.r_five.shape, np.nan)
    for i, intruder in enumerate(INTRUDERS):
        for j, gamma in enumerate(runs.gammas):
            for k, seed in enumerate(runs.seeds):
                if gamma not in other["gamma"].values or seed not in other["seed"].values \
                        or not np.isfinite(runs.r_five[i, j, k]):
                    continue
                b = other.sel(intruder=intruder, gamma=gamma, seed=seed)
                rotation = rotation_since_start(b["tilt"].values, b["tilt_azimuth"].values)
                if not np.isfinite(rotation).any():
                    continue
                r_other[i, j, k] = np.nanmax(rotation)
                a = study.sel(intruder=intruder, gamma=gamma, seed=seed)
                for name in [n for n in names if n in study and n in other]:
                    d = np.abs(a[name].values[:n_t] - b[name].values)
                    worst[name] = max(worst[name], float(np.nanmax(d)) if np.isfinite(d).any() else np.inf)
    both = np.where(np.isfinite(r_other).all(axis=(0, 1)) & np.isfinite(runs.r_five).all(axis=(0, 1)))[0]
    lines = ["  %d seeds in both (%s); times equal over 0-%g s: %s\n"
             % (both.size, ", ".join(str(runs.seeds[k]) for k in both), float(other["time"].values[-1]), same_time)]
    tests = [paired.wilcoxon_seeds(np.nanmean(runs.r_five[i][:, both], axis=0), np.nanmean(r_other[i][:, both], axis=0))
             for i in range(len(INTRUDERS))]
    adjusted = paired.holm([t.pvalue for t in tests])
    for intruder, t, q in zip(INTRUDERS, tests, adjusted):
        lines.append("  %-6s R(5 s), model 4 - model 3, seed means (two-sided Wilcoxon): median %+.1f deg, "
                     "p = %s, Holm %s%s\n" % (intruder, t.median, _p(t.pvalue), _p(q),
                                               " -> base-roughness's smooth arm is to be rerun on model 4"
                                               if np.isfinite(q) and q < ALPHA else ""))
    lines.append("  largest difference over 0-5 s: %s\n" % ", ".join("%s %.3g" % (k, v) for k, v in worst.items()))
    return "".join(lines)


def claims(study, summary):
    """Every number of the pre-registration as text."""
    runs = Runs(study, summary)
    seeds = runs.complete
    n = len(seeds)
    interim = n < DESIGN_SEEDS
    tag = " INTERIM" if interim else ""
    out = []
    say = out.append
    say("run-length (issue 26, test 2): %d of the design's %d seeds complete (seeds %s)%s\n"
        % (n, DESIGN_SEEDS, ", ".join(str(runs.seeds[s]) for s in seeds) or "none",
           ": INTERIM, the tests are confirmatory on all %d only" % DESIGN_SEEDS if interim else ""))
    slope = runs.late_rotation_slope[..., seeds]
    sink = runs.slopes(runs.centre_depth_mm, LATE)[..., seeds]
    lowest = runs.slopes(runs.immersion_mm, LATE)[..., seeds]
    r_end, r_five = runs.r_end[..., seeds], runs.r_five[..., seeds]
    say("per run and seed (columns), Gamma %s:\n" % ", ".join("%g" % g for g in runs.gammas))
    for i, intruder in enumerate(INTRUDERS):
        for j, gamma in enumerate(runs.gammas):
            say("  %-6s Gamma %-4g R(5 s)  %s\n" % (intruder, gamma, " ".join("%5.1f" % v for v in r_five[i, j])))
            say("  %-6s Gamma %-4g R(10 s) %s\n" % (intruder, gamma, " ".join("%5.1f" % v for v in r_end[i, j])))
            say("  %-6s Gamma %-4g S_theta %s deg/s\n" % (intruder, gamma, " ".join("%+5.1f" % v for v in slope[i, j])))
            say("  %-6s Gamma %-4g S_s    %s mm/s (the centre below the local surface)\n"
                % (intruder, gamma, " ".join("%+5.2f" % v for v in sink[i, j])))
            say("  %-6s Gamma %-4g lowest %s mm/s (the lowest point's immersion, secondary)\n"
                % (intruder, gamma, " ".join("%+5.2f" % v for v in lowest[i, j])))
    passed = int(np.sum(r_end > 135.0))
    if passed:
        say("  %d runs turned past 135 deg (the rotation is unwrapped in the plane, so a rolling body keeps "
            "counting)\n" % passed)
    seed_slope = np.nanmean(slope, axis=1) if n else np.zeros((len(INTRUDERS), 0))
    seed_sink = np.nanmean(sink, axis=1) if n else np.zeros((len(INTRUDERS), 0))
    tests = []
    for i, intruder in enumerate(INTRUDERS):
        w = paired.wilcoxon_seeds(seed_slope[i], np.zeros_like(seed_slope[i]), "greater")
        tests.append(Test("L1%s %s still turning over %g-%g s: S_theta > 0 (one-sided Wilcoxon)"
                      % (intruder[0], intruder, LATE[0], LATE[1]), w.pvalue,
                      "median %+.2f deg/s, Hodges-Lehmann %+.2f deg/s, n = %d" % (w.median, w.hodges_lehmann, w.n),
                      turning_verdict(w.hodges_lehmann, np.abs(slope[i]))))
    for i, intruder in enumerate(INTRUDERS):
        w = paired.wilcoxon_seeds(seed_sink[i], np.zeros_like(seed_sink[i]), "greater")
        tests.append(Test("L2%s %s still sinking over %g-%g s: S_s > 0 (one-sided Wilcoxon)"
                      % (intruder[0], intruder, LATE[0], LATE[1]), w.pvalue,
                      "median %+.3f mm/s, Hodges-Lehmann %+.3f mm/s" % (w.median, w.hodges_lehmann),
                      directed_verdict(w.hodges_lehmann >= SINK_NEGLIGIBLE_MM_PER_S,
                                       " (Hodges-Lehmann below %g mm/s: negligible)" % SINK_NEGLIGIBLE_MM_PER_S)))
    mean_r = np.nanmean(r_end, axis=1) if n else np.zeros((len(INTRUDERS), 0))
    w = paired.wilcoxon_seeds(mean_r[1], mean_r[0], "greater")
    tests.append(Test("L3 R(10 s) Ring - No-ring, seed means (one-sided Wilcoxon)", w.pvalue,
                      "median %+.1f deg, Hodges-Lehmann %+.1f deg" % (w.median, w.hodges_lehmann), plain_verdict))
    toppled = np.where(np.isfinite(r_end), r_end > TOPPLE_DEG, np.nan)
    m = paired.mcnemar_pairs(toppled[1].ravel(), toppled[0].ravel())
    tests.append(Test("L4 toppled at 10 s (R > %g), Ring vs No-ring, (seed, Gamma) pairs (exact McNemar)"
                      % TOPPLE_DEG, m.pvalue, "Ring only %d, No-ring only %d, both %d, neither %d"
                      % (m.first_only, m.second_only, m.both, m.neither),
                      directed_verdict(m.first_only > m.second_only,
                                       " (the discordant pairs favour the No-ring: refuted)")))
    # a test without a p is no evidence: p = 1, and the family stays six (the pre-registration)
    adjusted = paired.holm([t.pvalue for t in tests], missing="one")
    say("\nThe family (Holm over %d tests, alpha %g; a missing p counts as 1)%s:\n" % (len(tests), ALPHA, tag))
    for test, q in zip(tests, adjusted):
        say("  %s: p = %s, Holm %s -> %s; %s\n" % (test.name, _p(test.pvalue), _p(q), test.verdict(q), test.detail))
    per_seed = np.nansum(toppled[1], axis=0) - np.nansum(toppled[0], axis=0) if n else np.zeros(0)
    w = paired.wilcoxon_seeds(per_seed, np.zeros_like(per_seed), "greater")
    say("  secondary, L4 by seed: toppled Ring - No-ring per seed over the two Gamma %s; one-sided Wilcoxon "
        "p = %s\n" % ("[" + " ".join("%+d" % v for v in per_seed) + "]", _p(w.pvalue)))
    level, when = plateau(runs)
    say("\nWhere the rotation settles (plateau = mean over the last %g s; time = from when within %g deg of it; "
        "a run still moving at the end has none)%s:\n" % (PLATEAU_WINDOW, PLATEAU_BAND, tag))
    for i, intruder in enumerate(INTRUDERS):
        for j, gamma in enumerate(runs.gammas):
            lv, wt = level[i, j, seeds], when[i, j, seeds]
            settled = np.isfinite(wt)
            say("  %-6s Gamma %-4g: %d of %d settle, plateau median %s deg, time median %s s; the %d still moving "
                "end at a median %s deg\n"
                % (intruder, gamma, int(settled.sum()), n, _median(lv[settled], "%.1f"),
                   _median(wt[settled], "%.1f"), int((~settled).sum()), _median(lv[~settled], "%.1f")))
    say("\nWhat 5 s missed (secondary; class upright < %g, toppled > %g deg; R is a running maximum, so a run "
        "only gains class)%s:\n" % (TILT_DEG, TOPPLE_DEG, tag))
    c5, c10 = regime_class(r_five), regime_class(r_end)
    for i, intruder in enumerate(INTRUDERS):
        changed = int(np.nansum(c5[i] != c10[i]))
        say("  %-6s: %d of %d runs change class between 5 and 10 s: upright -> tilted %d, tilted -> toppled %d, "
            "upright -> toppled %d\n" % (intruder, changed, c5[i].size, int(np.sum((c5[i] == 0) & (c10[i] == 1))),
                                         int(np.sum((c5[i] == 1) & (c10[i] == 2))),
                                         int(np.sum((c5[i] == 0) & (c10[i] == 2)))))
    say("\nThe experiment's criterion (No-ring upright, R(10 s) < %g, in >= 8 of 9 seeds at each Gamma; refuted "
        "if two or more seeds pass %g at either Gamma):\n" % (TILT_DEG, TILT_DEG))
    refuted = False
    for j, gamma in enumerate(runs.gammas):
        values = r_end[0, j]
        refuted = refuted or int(np.sum(values >= TILT_DEG)) >= 2
        say("  Gamma %-4g: upright %d of %d (below 5 deg: %d)\n"
            % (gamma, int(np.sum(values < TILT_DEG)), values.size, int(np.sum(values < 5.0))))
    say("  -> %s%s\n" % ("refuted" if refuted else ("met" if n == DESIGN_SEEDS else "not refuted so far"), tag))
    say("\nThe duration (|slope| over [T - %g s, T] per run, seed means over Gamma; stopped = shown below %g deg/s, "
        "one-sided exact Wilcoxon, unadjusted, and each Gamma's seed median below it, for both intruders; T = the "
        "smallest T stopped at every later T too; else %g s)%s:\n"
        % (TREND_WINDOW, STOPPED_DEG_PER_S, FALLBACK_T, tag))
    say(duration_lines(runs, seeds))
    say("\nSecondary (labelled as such):\n")
    say(survival_lines(summary, seeds))
    say("\nModel 4 against model 3 (base-roughness's smooth runs, the same beds; the corner trackers the one "
        "change):\n")
    say(repeat_lines(study, runs))
    return "".join(out)


def survival_lines(summary, seeds):
    """Log-rank Ring against No-ring pooled over Gamma, stratified by seed, as text."""
    lines = []
    sel = dict(intruder=list(INTRUDERS))
    end = summary["record_end"].transpose("intruder", "gamma", "seed").sel(**sel).values[..., seeds]
    strata = np.broadcast_to(np.arange(len(seeds))[None, :], end.shape[1:]).ravel()
    for what in ("tilt", "topple"):
        passage = summary["%s_passage_time" % what].transpose("intruder", "gamma", "seed").sel(**sel).values
        passage = passage[..., seeds]
        t1, o1 = paired.event_times(passage[1], end[1])
        t2, o2 = paired.event_times(passage[0], end[0])
        chi2, p = paired.logrank(np.r_[t1, t2], np.r_[o1, o2], np.r_[np.zeros(t1.size), np.ones(t2.size)],
                                 strata=np.r_[strata, strata])
        lines.append("  log-rank, time to %s, Ring vs No-ring, stratified by seed: events %d vs %d of %d, p = %s\n"
                     % (what, o1.sum(), o2.sum(), o1.size, _p(p)))
    return "".join(lines)


def part_run_ids(seeds, study=STUDY):
    """Ids of the sweep's runs of ``seeds`` without a run file in ``study``."""
    from orchestrator.sweep_spec import load_sweep_file
    sweep = load_sweep_file(SWEEP)
    runs = Study(study).runs_dir
    return [r.run_id for r in sweep.records
            if r.params["seed"] in seeds and not os.path.exists(os.path.join(runs, r.run_id + ".h5"))]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", nargs="?", default=STUDY)
    parser.add_argument("--runs-for-seeds", help="print the ids still to run of these seeds (e.g. 1,2,3)")
    args = parser.parse_args(argv)
    if args.runs_for_seeds:
        seeds = [int(s) for s in args.runs_for_seeds.split(",")]
        print(",".join(part_run_ids(seeds, args.study)))
        return 0
    study, summary = load(args.study)
    sys.stdout.write(claims(study, summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
