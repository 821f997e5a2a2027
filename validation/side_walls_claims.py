"""The side-walls campaign's tests and numbers (issue 26, test 3; hypotheses.md).

::

    .venv/bin/python validation/side_walls_claims.py [validation/side-walls] [--walled-archive validation/3d-wide]
        [--figures DIR]
    .venv/bin/python validation/side_walls_claims.py --runs-for-seeds 1,2,3 --intruder noring

The first form prints every number of the pre-registration
(``validation/side-walls/hypotheses.md``, as amended in sessions 16 and 17)
from the campaign's ``study.nc`` and ``summary.nc`` and from 3d-wide's
archive: first the bit-identity check of the walled seed 1 at Gamma 0.6
(model 4) against 3d-wide's run of the same parameters (model 3), which
decides where the walled arm's seeds 1-4 come from; then per run the lean
L (the axis averaged over the last whole cycle, 2.8-3.0 s, with L_x and
L_y), R, the late trend of L, the immersion and the surface slip; the two
primary tests W1 (Mann-Whitney on the seed means of L) and W2 (Fisher on
upright by L at Gamma 0.6) under Holm over two; the secondary family
(Holm within it); the periodic Ring beside 3d-wide's walled one; the arms'
sliding thresholds and Gamma/Gamma_s with the follow-up rule; and the
experiment's criterion.  The campaign need not exist yet: whatever part is
there is analysed, and with fewer than the design's 6 complete seeds in
either arm, or the check not passed or failed, every test is headed
INTERIM (descriptive; the tests are confirmatory on all 6 seeds only).
``--figures DIR`` also writes the two figures hypotheses.md asks for, from
the same runs: the Kaplan-Meier curves per arm at Gamma 0.6
(``fig_side_walls_survival.png``) and L against Gamma/Gamma_s per arm
(``fig_side_walls_lean.png``), titled INTERIM when the text is.

The second form prints the run ids of a part (comma-separated, for
``run.py sweep --runs``): the runs of those seeds still to do, the check
first.  Part 1 (the check, then both arms' No-ring seeds 1-3 at both Gamma:
the check failed in session 20, so the walled arm is the campaign's own) is
``--runs-for-seeds 1,2,3 --intruder noring``.

Where hypotheses.md leaves a point open, the script takes the most
conservative reading and says so in a comment "not fixed by the
pre-registration".
"""

import argparse
import collections
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from arm_claims import toppled as _toppled, upright as _upright  # noqa: E402  (validation/ is sys.path[0])
from results_schema import parameters as P  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402
from sinktilt.analysis import paired  # noqa: E402
from sinktilt.analysis.lean import cycle_leans, lean_trend  # noqa: E402
from sinktilt.analysis.regime import EXPERIMENT_UPRIGHT_DEG, TILT_DEG, TOPPLE_DEG  # noqa: E402

SWEEP = os.path.join(HERE, "side-walls.toml")
STUDY = os.path.join(HERE, "side-walls")
#: the walled box's archive whose seeds 1-4 the walled arm reuses if the check passes
WALLED_ARCHIVE = os.path.join(HERE, "3d-wide")
WALLED, PERIODIC = P.WALLED_3D, P.PERIODIC_Y
ARMS = (("walled", WALLED), ("periodic", PERIODIC))
#: the pre-registered design: 6 seeds per arm, both at Gamma 0.3 and 0.6
DESIGN_SEEDS = 6
SEEDS = tuple(range(1, DESIGN_SEEDS + 1))
GAMMAS = (0.3, 0.6)
#: the Gamma of W2, W3 and the Kaplan-Meier curves: the walled box's sliding onset
CRITERION_GAMMA = 0.6
#: upright: L below this (deg, analysis/regime.py's tilt threshold); the experiment's own beside it
UPRIGHT_DEG = TILT_DEG
#: the run's length and its last whole cycle, over which L is taken (s)
DURATION = 3.0
#: the window of the late trend of L (s)
TREND_WINDOW = (2.0, 3.0)
#: the sliding threshold: the seed median of the surface slip ratio crossing this (the gamma_slide rule's 0.5)
SLIP_RATIO = 0.5
#: the follow-up runs if the arms' Gamma_s differ by more than this
FOLLOW_UP_DIFFERENCE = 0.05
#: the experiment's picture: the periodic No-ring upright in at least this many of 6 seeds at both Gamma
CRITERION_UPRIGHT = 5
#: the periodic Ring's seeds (secondary, Gamma 0.6 only)
RING_SEEDS = (1, 2, 3)
ALPHA = 0.05
#: 3d-wide's runs that are the walled arm's if the check passes: seeds 1-3 at both Gamma, seed 4 at 0.6
ARCHIVE_CELLS = frozenset([(0.3, 1), (0.3, 2), (0.3, 3), (0.6, 1), (0.6, 2), (0.6, 3), (0.6, 4)])
#: the walled seeds with no run of 3d-wide's: W1 on them alone is shown beside W1, descriptively
NEW_WALLED_SEEDS = tuple(s for s in SEEDS if all((g, s) not in ARCHIVE_CELLS for g in GAMMAS))
#: the check: the campaign's first run, model 4's walled No-ring of seed 1 at Gamma 0.6
CHECK_CELL = dict(geometry=WALLED, intruder="noring", gamma=0.6, seed=1)
#: the id parameters model 3's run files lack, and the value of each that is model 3's physics: a run
#: file of 3d-wide is "of the same parameters" only if every shared id parameter is equal and the
#: model-4 run has these (``intruder_friction`` -1 is the contact friction; model 3 had only 'rough');
#: not fixed by the pre-registration, which does not say how parameters added since model 3 count: any
#: other difference fails the check
MODEL3_EQUIVALENT = {"intruder_surface": "rough", "intruder_friction": -1.0}
#: the series the measures come from: the check cannot pass without them in both files
#: (not fixed by the pre-registration, which says "every series present in both"; without these a check
#: on the remaining series could pass on files that do not hold the measures at all)
CHECK_REQUIRED_SERIES = ("time", "tilt", "tilt_azimuth", "immersion", "surface_slip", "surface_z", "base_z")
#: the events of the log-rank tests and the Kaplan-Meier curves: (the :class:`Arm` field of the passage time,
#: its name, R's threshold in deg)
EVENTS = (("tilt_passage", "tilt", TILT_DEG), ("topple_passage", "topple", TOPPLE_DEG))


def load(folder):
    """(study.nc, summary.nc, message) of a study folder, loaded; (None, None, why) if it has none yet.

    A campaign not yet run, or run but not collected and analysed, is no
    error here: the claims say so and go on with what there is.
    """
    import xarray as xr
    if folder is None:
        return None, None, "not given"
    paths = Study(folder)
    if not os.path.isdir(paths.root):
        return None, None, "%s does not exist yet (no run of it has been made)" % _rel(paths.root)
    missing = [os.path.basename(p) for p in (paths.study_path, paths.summary_path) if not os.path.exists(p)]
    if missing:
        runs = len([n for n in os.listdir(paths.runs_dir) if n.endswith(".h5")]) if os.path.isdir(paths.runs_dir) \
            else 0
        return None, None, "%s has no %s (%d run files; `run.py collect` and `run.py analyze` write them)" % (
            _rel(paths.root), " or ".join(missing), runs)
    return xr.load_dataset(paths.study_path), xr.load_dataset(paths.summary_path), ""


def _rel(path):
    """``path`` relative to the repository when inside it (the output stays the same on every checkout)."""
    path = os.path.abspath(path)
    return os.path.relpath(path, REPO) if path.startswith(REPO + os.sep) else path


_p = paired.format_p


def _f(value, fmt="%.1f"):
    return "n/a" if not np.isfinite(value) else fmt % value


# ------------------------------------------------------------------------------------------------ the runs
class Source(object):
    """One study and its summary, read run by run: the campaign's own (variant ``geometry``) or 3d-wide's.

    Parameters
    ----------
    label : str
        How its runs are named in the output (e.g. "3d-wide, model 3").
    study, summary : xarray.Dataset or None
        None: a study not there yet, which has no runs.
    """

    def __init__(self, label, study, summary):
        self.label, self.study, self.summary = label, study, summary

    def _where(self, ds, geometry, intruder, gamma, seed):
        """The isel indexers of one run in ``ds``, or None if ``ds`` has no such run."""
        if ds is None:
            return None
        at = {}
        for dim, value in (("intruder", intruder), ("gamma", gamma), ("seed", seed)):
            values = ds[dim].values
            hit = np.where(np.isclose(values.astype(float), value))[0] if dim != "intruder" else \
                np.where(values.astype(str) == value)[0]
            if not hit.size:
                return None
            at[dim] = int(hit[0])
        geometries = np.atleast_1d(ds["geometry"].values).astype(str) if "geometry" in ds.coords else np.array([])
        if "variant" in ds.dims:
            hit = np.where(geometries == geometry)[0]
            if not hit.size:
                return None
            at["variant"] = int(hit[0])
        elif geometries.size != 1 or geometries[0] != geometry:
            return None
        return at

    def measures(self, geometry, intruder, gamma, seed):
        """Every measure of one analysed run as a dict (see :class:`Arm`), or None if no such run is analysed.

        ``immersion_m`` is the summary's own value (m), which the check compares bit for bit: a
        product in mm could round two neighbouring values to one.
        """
        where = self._where(self.summary, geometry, intruder, gamma, seed)
        if where is None or int(self.summary["included"].isel(**where)) != 1:
            return None
        at = self._where(self.study, geometry, intruder, gamma, seed)
        if at is None:
            return None
        run = self.study.isel(**at)
        cell = self.summary.isel(**where)
        t = self.study["time"].values.astype(float)
        freq = float(np.asarray(self.study["freq"].values, float).ravel()[0])
        tilt, azimuth = run["tilt"].values.astype(float), run["tilt_azimuth"].values.astype(float)
        ends, leans = cycle_leans(t, tilt, azimuth, freq)
        # L is the lean over the last whole cycle of the run, 2.8-3.0 s: a record that stops before its
        # last cycle has no L (not fixed by the pre-registration, which names both "the run's last full
        # cycle" and 2.8-3.0 s: the stricter reading, an earlier cycle is never taken for it)
        whole = bool(leans) and abs(ends[-1] - DURATION) < 0.25 / freq
        lean = leans[-1] if whole else (np.nan, np.nan, np.nan)
        immersion = run["immersion"].values.astype(float)
        first = np.flatnonzero(np.isfinite(immersion))
        return dict(lean=lean[0], lean_x=lean[1], lean_y=lean[2],
                    trend=lean_trend(t, tilt, azimuth, freq, TREND_WINDOW),
                    max_rotation=float(cell["max_rotation"]), immersion_mm=float(cell["final_immersion"]) * 1e3,
                    immersion_m=float(cell["final_immersion"]),
                    slip_ratio=float(cell["surface_slip_ratio"]),
                    tilt_passage=float(cell["tilt_passage_time"]), topple_passage=float(cell["topple_passage_time"]),
                    record_end=float(cell["record_end"]),
                    packing=float(run["bed_packing_fraction"]), mass_g=float(run["intruder_mass"]) * 1e3,
                    start_immersion_mm=float(immersion[first[0]]) * 1e3 if first.size else np.nan)


class Arm(object):
    """One arm's runs of one intruder as arrays [gamma, seed] over :data:`GAMMAS` and :data:`SEEDS`.

    Attributes
    ----------
    name : str
        "walled" or "periodic".
    lean, lean_x, lean_y : ndarray [gamma, seed]
        L and its components in the x-z and y-z planes (deg), NaN where no run is analysed.
    trend : ndarray
        The Theil-Sen slope of the cycles' L over :data:`TREND_WINDOW` (deg/s).
    max_rotation : ndarray
        R, the largest rotation since the start (deg, the summary's ``max_rotation``).
    immersion_mm, slip_ratio : ndarray
        The final immersion (mm) and the surface slip ratio (slip / A).
    tilt_passage, topple_passage, record_end : ndarray
        When R passed 10 and 45 deg (NaN if never), and the run's last record (s).
    packing, mass_g, start_immersion_mm : ndarray
        The bed's packing fraction, the body's mass (g) and its immersion when the shaking started (mm).
    source : ndarray of str
        Which study each run comes from.
    """

    FIELDS = ("lean", "lean_x", "lean_y", "trend", "max_rotation", "immersion_mm", "slip_ratio", "tilt_passage",
              "topple_passage", "record_end", "packing", "mass_g", "start_immersion_mm")

    def __init__(self, name, gammas=GAMMAS, seeds=SEEDS):
        self.name, self.gammas, self.seeds = name, tuple(gammas), tuple(seeds)
        shape = (len(self.gammas), len(self.seeds))
        for field in self.FIELDS:
            setattr(self, field, np.full(shape, np.nan))
        self.source = np.full(shape, "", dtype=object)

    def fill(self, source, geometry, intruder, cells=None):
        """Take the runs of ``cells`` ((gamma, seed) pairs; all if None) from ``source``; returns self."""
        for j, gamma in enumerate(self.gammas):
            for k, seed in enumerate(self.seeds):
                if cells is not None and (gamma, seed) not in cells:
                    continue
                found = source.measures(geometry, intruder, gamma, seed)
                if found is None:
                    continue
                for field in self.FIELDS:
                    getattr(self, field)[j, k] = found[field]
                self.source[j, k] = source.label
        return self

    def seeds_at(self, gamma):
        """Indices of the seeds with an L at ``gamma``."""
        return np.flatnonzero(np.isfinite(self.lean[self.gammas.index(gamma)]))

    @property
    def complete(self):
        """Indices of the seeds with an L at every Gamma: the seeds a seed mean exists for."""
        return np.flatnonzero(np.isfinite(self.lean).all(axis=0))

    def seed_means(self, values):
        """The seed values: the mean over the Gamma of ``values`` [gamma, seed], the complete seeds only."""
        return np.mean(values[:, self.complete], axis=0)

    def sources(self):
        """The studies the arm's runs come from, with their counts, as text."""
        counts = collections.Counter(s for s in self.source.ravel() if s)
        return ", ".join("%d from %s" % (n, label) for label, n in sorted(counts.items())) or "no runs"


# ------------------------------------------------------------------------------------------------ the tests
#: One test; ``detail`` says its numbers
Test = collections.namedtuple("Test", "name pvalue detail")


def _mw_detail(res, unit="deg"):
    interval = ("(%s, %s)" % (_f(res.low, "%+.1f"), _f(res.high, "%+.1f")) if np.isfinite(res.low)
                else "n/a" if not (res.n_first and res.n_second) else "unbounded with these seeds")
    return ("periodic %d vs walled %d seeds, U = %s, Hodges-Lehmann shift %s %s, two-sided 95 %% interval %s%s"
            % (res.n_first, res.n_second, _f(res.statistic, "%g"), _f(res.shift, "%+.1f"), unit, interval,
               " (attains %.3f)" % res.confidence if np.isfinite(res.low) else ""))


def _fisher_detail(res, what):
    return "%s: periodic %d of %d, walled %d of %d" % (what, res.yes_first, res.n_first, res.yes_second,
                                                        res.n_second)


def primary_tests(walled, periodic):
    """W1 and W2, the two primary tests (hypotheses.md), unadjusted: a list of :class:`Test`.

    W1: the seed means of L over Gamma 0.3 and 0.6, periodic < walled,
    one-sided exact Mann-Whitney.  W2: upright (L < 10 deg) at Gamma 0.6,
    periodic more often than walled, one-sided Fisher over seeds.
    """
    w1 = paired.mann_whitney(periodic.seed_means(periodic.lean), walled.seed_means(walled.lean), "less")
    # W2's seeds are those with a run at 0.6, complete or not (not fixed by the pre-registration, which
    # says "over seeds (one run each)"; on all 6 seeds the two readings are the same)
    j = GAMMAS.index(CRITERION_GAMMA)
    w2 = paired.fisher(_upright(periodic.lean[j]), _upright(walled.lean[j]), "greater")
    return [Test("W1 seed means of L, periodic < walled (one-sided exact Mann-Whitney)", w1.pvalue, _mw_detail(w1)),
            Test("W2 upright (L < %g deg) at Gamma %g, periodic more often (one-sided Fisher)"
                 % (UPRIGHT_DEG, CRITERION_GAMMA), w2.pvalue, _fisher_detail(w2, "upright"))]


def _logrank(walled, periodic, passage):
    """The log-rank test of the time for R to pass a threshold at Gamma 0.6, periodic against walled."""
    j = GAMMAS.index(CRITERION_GAMMA)
    times, observed, group = [], [], []
    for g, arm in enumerate((periodic, walled)):
        ok = np.isfinite(arm.lean[j])
        t, o = paired.event_times(getattr(arm, passage)[j][ok], arm.record_end[j][ok])
        times.append(t)
        observed.append(o)
        group.append(np.full(t.size, g))
    t, o, g = (np.concatenate(v) for v in (times, observed, group))
    if not (np.any(g == 0) and np.any(g == 1)):
        return np.nan, t, o, g
    return paired.logrank(t, o, g)[1], t, o, g


def survival_data(walled, periodic, passage):
    """Each arm's runs of the log-rank test of ``passage``, as the Kaplan-Meier curves take them.

    Parameters
    ----------
    walled, periodic : Arm
        The two No-ring arms.
    passage : str
        "tilt_passage" or "topple_passage": the :class:`Arm` field of the event.

    Returns
    -------
    dict
        {"walled": (time, observed), "periodic": (time, observed)}: the
        runs at Gamma 0.6 with an L, each event at its passage time and each
        run without it censored at its last record (:func:`_logrank`'s own
        arrays, so the curves, the text and the test count the same runs).
    """
    _, t, o, g = _logrank(walled, periodic, passage)
    # _logrank's group codes: periodic 0, walled 1
    return dict((name, (t[g == code], o[g == code])) for code, name in ((1, "walled"), (0, "periodic")))


def secondary_tests(walled, periodic):
    """The secondary family (hypotheses.md), unadjusted: a list of :class:`Test`.

    W3 (toppled at 0.6, one-sided Fisher), W1 at each Gamma alone, W4
    (|L_y|), the late trend of L and the immersion (two-sided), R (as
    W1), and the log-rank tests of the time to tilt and to topple at 0.6.
    """
    j = GAMMAS.index(CRITERION_GAMMA)
    w3 = paired.fisher(_toppled(periodic.max_rotation[j]), _toppled(walled.max_rotation[j]), "less")
    tests = [Test("W3 toppled (R > %g deg) at Gamma %g, periodic fewer (one-sided Fisher)"
                  % (TOPPLE_DEG, CRITERION_GAMMA), w3.pvalue, _fisher_detail(w3, "toppled"))]
    for i, gamma in enumerate(GAMMAS):
        res = paired.mann_whitney(periodic.lean[i], walled.lean[i], "less")
        tests.append(Test("W1 at Gamma %g alone: L, periodic < walled (one-sided exact Mann-Whitney)" % gamma,
                          res.pvalue, _mw_detail(res)))
    # a seed's |L_y| is the mean over the two Gamma of each run's |L_y| (not fixed by the pre-registration,
    # "|L_y|, seed means": the lean towards the walls in either direction, so a seed leaning to +y at one
    # Gamma and -y at the other is not counted upright)
    res = paired.mann_whitney(periodic.seed_means(np.abs(periodic.lean_y)), walled.seed_means(np.abs(walled.lean_y)),
                       "less")
    tests.append(Test("W4 seed means of |L_y|, periodic < walled (one-sided exact Mann-Whitney)", res.pvalue,
                      _mw_detail(res)))
    res = paired.mann_whitney(periodic.seed_means(periodic.trend), walled.seed_means(walled.trend), "two-sided")
    tests.append(Test("late trend of L over %g-%g s, seed means, periodic vs walled (two-sided exact Mann-Whitney)"
                      % TREND_WINDOW, res.pvalue, _mw_detail(res, "deg/s")))
    res = paired.mann_whitney(periodic.seed_means(periodic.immersion_mm), walled.seed_means(walled.immersion_mm),
                       "two-sided")
    tests.append(Test("immersion, seed means, periodic vs walled (two-sided exact Mann-Whitney)", res.pvalue,
                      _mw_detail(res, "mm")))
    res = paired.mann_whitney(periodic.seed_means(periodic.max_rotation), walled.seed_means(walled.max_rotation), "less")
    tests.append(Test("R seed means, periodic < walled (one-sided exact Mann-Whitney)", res.pvalue,
                      _mw_detail(res)))
    # the log-rank tests count in the family (not fixed by the pre-registration, which lists them among the
    # secondary items with "Holm within the secondary family": counted, the correction of the others is
    # the stricter)
    for passage, what, deg in EVENTS:
        p, t, o, g = _logrank(walled, periodic, passage)
        tests.append(Test("time to %s (R past %g deg) at Gamma %g, periodic vs walled (log-rank, censored at the "
                          "run's end)" % (what, deg, CRITERION_GAMMA), p,
                          "events periodic %d of %d, walled %d of %d"
                          % (o[g == 0].sum(), (g == 0).sum(), o[g == 1].sum(), (g == 1).sum())))
    return tests


def verdict(q, interim):
    """The text of a primary test's verdict from its Holm-adjusted p (hypotheses.md: refuted if Holm p >= 0.05)."""
    if interim:
        return "INTERIM (descriptive; confirmatory on all %d seeds only)" % DESIGN_SEEDS
    if q < ALPHA:
        return "supported"
    # hypotheses.md calls this both "refuted" (each hypothesis) and "not shown" (a null result at this power,
    # uninformative): not fixed by the pre-registration which word stands, so both are printed, neither
    # read as evidence of no effect
    return "refuted by the pre-registered rule (Holm p >= %g): not shown, at a power that could find only the " \
           "whole effect" % ALPHA


# ------------------------------------------------------------------------------------------------ the check
Check = collections.namedtuple("Check", "state lines")
CHECK_PENDING, CHECK_PASSED, CHECK_FAILED = "pending", "passed", "failed"


def _same_bytes(a, b):
    """Whether two arrays are equal bit for bit: dtype, shape and every byte (a NaN equals the same NaN)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and np.ascontiguousarray(a).tobytes() == \
        np.ascontiguousarray(b).tobytes()


def _datasets(h5, group):
    """The paths of every dataset under ``group`` of an open HDF5 file (an empty set without the group)."""
    import h5py
    found = set()
    if group in h5:
        h5[group].visititems(lambda name, obj: found.add(name) if isinstance(obj, h5py.Dataset) else None)
    return found


def compare_run_files(new_path, old_path):
    """Compare two run files bit for bit: their id parameters, every series and every snapshot.

    Parameters
    ----------
    new_path, old_path : str
        The model-4 run file of the check and 3d-wide's of the same parameters.

    Returns
    -------
    (bool, list of str)
        Whether they are the same run, and what was compared, what
        differed, and what is in one file only (named, with its reason;
        it does not fail the check unless it is a series the measures come
        from, :data:`CHECK_REQUIRED_SERIES`).
    """
    import h5py
    lines, same = [], True
    with h5py.File(new_path, "r") as new, h5py.File(old_path, "r") as old:
        a, b = (dict((k, v) for k, v in json.loads(f.attrs["parameters"]).items() if k in P.ID_PARAMETERS)
                for f in (new, old))
        differ = sorted(k for k in set(a) & set(b) if a[k] != b[k])
        added = dict((k, a[k]) for k in set(a) - set(b))
        wrong = sorted(k for k in added if k not in MODEL3_EQUIVALENT or added[k] != MODEL3_EQUIVALENT[k])
        if differ or wrong or set(b) - set(a):
            same = False
            lines.append("parameters not the same: %s" % "; ".join(
                ["%s %r vs %r" % (k, a[k], b[k]) for k in differ]
                + ["%s = %r only in the model-4 run" % (k, added[k]) for k in wrong]
                + ["%s only in 3d-wide's run" % k for k in sorted(set(b) - set(a))]))
        else:
            lines.append("id parameters the same (model 4 adds %s: model 3's physics)"
                         % ", ".join("%s = %r" % kv for kv in sorted(added.items())))
        compared, differed = [], []
        for group in ("series", "snapshots"):
            names_new, names_old = _datasets(new, group), _datasets(old, group)
            for name in sorted(names_new & names_old):
                compared.append("%s/%s" % (group, name))
                if not _same_bytes(new[group][name][()], old[group][name][()]):
                    differed.append("%s/%s" % (group, name))
            for name in sorted(names_new - names_old):
                lines.append("left out: %s/%s, only in the model-4 run file (model 3 did not record it)"
                             % (group, name))
            for name in sorted(names_old - names_new):
                lines.append("left out: %s/%s, only in 3d-wide's run file (model 4 no longer records it)"
                             % (group, name))
        for group in ("frames",):
            for f, which in ((new, "the model-4"), (old, "3d-wide's")):
                if group in f:
                    lines.append("left out: %s/, only frames of an animation, in %s run file" % (group, which))
        missing = [n for n in CHECK_REQUIRED_SERIES if "series/" + n not in compared]
        if missing:
            same = False
            lines.append("not in both files, so not compared: %s (the measures come from them)"
                         % ", ".join(missing))
        n_series = sum(c.startswith("series/") for c in compared)
        lines.append("compared bit for bit: %d series, %d snapshot arrays%s"
                     % (n_series, len(compared) - n_series,
                        "; all equal" if not differed else "; DIFFERENT: %s" % ", ".join(differed)))
        same = same and not differed
    return same, lines


#: the summary's values the check compares, with L (computed from each study's series)
CHECK_VALUES = (("R", "max_rotation"), ("L", "lean"), ("L_x", "lean_x"), ("L_y", "lean_y"),
                ("immersion", "immersion_m"), ("surface slip", "slip_ratio"))


def compare_measures(new, old):
    """Compare the check's R, L (with L_x, L_y), immersion and surface slip bit for bit: (bool, text)."""
    differed = [label for label, key in CHECK_VALUES if not _same_bytes(np.float64(new[key]), np.float64(old[key]))]
    text = ", ".join("%s %r vs %r" % (label, float(new[key]), float(old[key])) for label, key in CHECK_VALUES)
    return not differed, ("summary values %s: %s" % ("equal" if not differed else "DIFFERENT (%s)"
                                                     % ", ".join(differed), text))


def check_record(sweep_path=SWEEP):
    """The sweep's record of the check (model 4's walled No-ring, seed 1, Gamma 0.6)."""
    from orchestrator.sweep_spec import load_sweep_file
    found = [r for r in load_sweep_file(sweep_path).records
             if all(r.params[k] == v for k, v in CHECK_CELL.items())]
    return found[0]


def archive_run_id(walled_folder):
    """The run id of 3d-wide's run of the check's cell, from its sweep.json ('' if none)."""
    path = Study(walled_folder).sweep_path
    if not os.path.exists(path):
        return ""
    with open(path, encoding="utf-8") as f:
        records = json.load(f)["records"]
    cell = dict(CHECK_CELL)
    for r in records:
        if all(r["params"].get(k) == v for k, v in cell.items()):
            return r["run_id"]
    return ""


def run_check(study_folder, walled_folder, campaign, archive, record=None):
    """The bit-identity check of the walled seed 1 at Gamma 0.6: a :class:`Check`.

    Pending while the campaign's run of it has no run file, or is not yet
    analysed; passed if every series and snapshot in both run files, the
    id parameters, and the summary's R, L, immersion and surface slip are
    equal bit for bit; failed otherwise (or if 3d-wide's run is not there
    to compare with: its runs cannot then be shown to be reproduced).
    """
    record = check_record() if record is None else record
    new_path = Study(study_folder).run_file(record.run_id)
    lines = ["the check: model 4's walled No-ring, seed 1, Gamma 0.6 (run %s) against 3d-wide's" % record.run_id]
    if not os.path.exists(new_path):
        return Check(CHECK_PENDING, lines + ["not run yet: no %s" % _rel(new_path)])
    old_id = archive_run_id(walled_folder) if walled_folder else ""
    old_path = Study(walled_folder).run_file(old_id) if old_id else ""
    if not old_id or not os.path.exists(old_path):
        return Check(CHECK_FAILED, lines + ["3d-wide's run of the same cell is not there to compare with: "
                                            "failed (its runs are not shown to be reproduced)"])
    lines[0] += " (run %s)" % old_id
    same, found = compare_run_files(new_path, old_path)
    lines += found
    new = campaign.measures(**CHECK_CELL)
    old = archive.measures(**CHECK_CELL)
    if new is None:
        return Check(CHECK_PENDING if same else CHECK_FAILED,
                     lines + ["the campaign's summary has not analysed the run yet: the summary values not compared"])
    if old is None:
        return Check(CHECK_FAILED, lines + ["3d-wide's summary has no analysed run of the cell"])
    equal, text = compare_measures(new, old)
    lines.append(text)
    return Check(CHECK_PASSED if same and equal else CHECK_FAILED, lines)


# ------------------------------------------------------------------------------------------------ the claims
def build_arms(campaign, archive, check):
    """(walled No-ring, periodic No-ring, periodic Ring, 3d-wide's walled Ring) :class:`Arm` s.

    The walled No-ring takes 3d-wide's runs of :data:`ARCHIVE_CELLS` unless
    the check failed, and the campaign's walled runs elsewhere; if it
    failed, the campaign's walled runs only (3d-wide's numbers are not
    used).  While the check is pending, 3d-wide's runs stand in
    (provisionally; every test is then INTERIM: not fixed by the
    pre-registration, which says nothing of the time before the check;
    nothing read then is confirmatory).
    """
    walled = Arm("walled")
    if check.state == CHECK_FAILED:
        walled.fill(campaign, WALLED, "noring")
    else:
        walled.fill(archive, WALLED, "noring", ARCHIVE_CELLS)
        others = set((g, s) for g in GAMMAS for s in SEEDS) - ARCHIVE_CELLS
        walled.fill(campaign, WALLED, "noring", others)
    periodic = Arm("periodic").fill(campaign, PERIODIC, "noring")
    ring = Arm("periodic", gammas=(CRITERION_GAMMA,), seeds=RING_SEEDS).fill(campaign, PERIODIC, "ring")
    # beside it 3d-wide's walled Ring, named so, whatever the check (not fixed by the pre-registration:
    # it says "beside 3d-wide's walled Ring" and, for a failed check, "3d-wide's numbers are not used";
    # the Ring is descriptive only, and labelled model 3's)
    walled_ring = Arm("walled", gammas=(CRITERION_GAMMA,), seeds=(1, 2, 3, 4)).fill(archive, WALLED, "ring")
    return walled, periodic, ring, walled_ring


def interim_reasons(walled, periodic, check):
    """Why the results are INTERIM, as a list of phrases; empty when they are confirmatory.

    Confirmatory only with all 6 seeds complete in both arms and the check
    done (not fixed by the pre-registration for a run that fails for good:
    it then stays INTERIM, as run-length's claims do, rather than test
    fewer).
    """
    why = []
    if walled.complete.size < DESIGN_SEEDS or periodic.complete.size < DESIGN_SEEDS:
        why.append("fewer than the design's %d complete seeds" % DESIGN_SEEDS)
    if check.state == CHECK_PENDING:
        why.append("the check not done, so 3d-wide's runs stand in for the walled seeds 1-4 provisionally")
    return why


def gamma_slide(arm):
    """An arm's Gamma_s: where the seed median of the slip ratio crosses 0.5, on the line through Gamma 0.3, 0.6.

    Interpolated between them, or extrapolated by the same line if it does
    not cross; NaN if the medians are equal or missing.  The seeds are the
    arm's complete ones (not fixed by the pre-registration: the same seeds
    at both Gamma, so the line joins one set of beds).
    """
    seeds = arm.complete
    if not seeds.size:
        return np.nan, (np.nan, np.nan)
    m = np.median(arm.slip_ratio[:, seeds], axis=1)
    if not np.all(np.isfinite(m)) or m[1] == m[0]:
        return np.nan, tuple(m)
    g0, g1 = GAMMAS
    return float(g0 + (SLIP_RATIO - m[0]) * (g1 - g0) / (m[1] - m[0])), tuple(m)


def lean_medians(arm):
    """The seed median of L at each of :data:`GAMMAS`, over the arm's complete seeds (NaN without one).

    The complete seeds only, as :func:`gamma_slide` takes them, so the
    medians and Gamma_s that place them on one axis come from one set of
    beds.
    """
    return [float(np.median(arm.lean[j][arm.complete])) if arm.complete.size else np.nan
            for j in range(len(GAMMAS))]


def _row(values, fmt):
    return " ".join(("%6s" % "-") if not np.isfinite(v) else fmt % v for v in values)


def claims(campaign, archive, check):
    """Every number of the pre-registration as text.

    Parameters
    ----------
    campaign : Source
        The side-walls study (its ``study`` None while it has none).
    archive : Source
        3d-wide's archive, the walled arm's seeds 1-4 if the check passes.
    check : Check
        :func:`run_check`'s result.
    """
    walled, periodic, ring, walled_ring = build_arms(campaign, archive, check)
    out = []
    say = out.append
    n_w, n_p = walled.complete.size, periodic.complete.size
    why = interim_reasons(walled, periodic, check)
    interim = bool(why)
    tag = " INTERIM" if interim else ""
    say("side-walls (issue 26, test 3): complete seeds (L at Gamma %s) walled %d of %d (seeds %s), periodic %d of %d "
        "(seeds %s)%s\n" % (" and ".join("%g" % g for g in GAMMAS), n_w, DESIGN_SEEDS,
                            ",".join(str(SEEDS[k]) for k in walled.complete) or "none", n_p, DESIGN_SEEDS,
                            ",".join(str(SEEDS[k]) for k in periodic.complete) or "none",
                            ": INTERIM (%s); the tests are confirmatory on all %d seeds only" % ("; ".join(why),
                                                                                                 DESIGN_SEEDS)
                            if interim else ""))
    say("  campaign: %s\n" % (campaign.label if campaign.study is not None else "no study yet: " + campaign.label))
    say("  walled archive: %s\n" % (archive.label if archive.study is not None else "none: " + archive.label))
    say("\nThe bit-identity check (%s):\n" % check.state.upper())
    for line in check.lines:
        say("  %s\n" % line)
    say("  -> %s\n" % {CHECK_PENDING: "pending: the walled arm's seeds 1-4 are 3d-wide's provisionally",
                       CHECK_PASSED: "3d-wide's runs of seeds 1-3 (Gamma 0.3, 0.6) and 4 (Gamma 0.6) are the walled "
                                     "arm's",
                       CHECK_FAILED: "the walled arm is rerun on model 4 for all %d seeds; 3d-wide's numbers are not "
                                     "used" % DESIGN_SEEDS}[check.state])
    say("  walled No-ring: %s; periodic No-ring: %s; periodic Ring: %s\n"
        % (walled.sources(), periodic.sources(), ring.sources()))

    say("\nPer run (columns: seeds %s; '-' no run analysed)%s:\n" % (" ".join(str(s) for s in SEEDS), tag))
    for arm in (walled, periodic):
        for j, gamma in enumerate(GAMMAS):
            head = "  %-8s Gamma %-4g" % (arm.name, gamma)
            say("%s L       %s deg\n" % (head, _row(arm.lean[j], "%6.1f")))
            say("%s L_x     %s deg\n" % (head, _row(arm.lean_x[j], "%+6.1f")))
            say("%s L_y     %s deg\n" % (head, _row(arm.lean_y[j], "%+6.1f")))
            say("%s R       %s deg\n" % (head, _row(arm.max_rotation[j], "%6.1f")))
            say("%s trend   %s deg/s (L over %g-%g s)\n" % ((head, _row(arm.trend[j], "%+6.1f")) + TREND_WINDOW))
            say("%s immers. %s mm\n" % (head, _row(arm.immersion_mm[j], "%6.1f")))
            say("%s slip    %s (slip / A)\n" % (head, _row(arm.slip_ratio[j], "%6.2f")))
    say("\nThe arms beside the results (seed median, range; per run at both Gamma)%s:\n" % tag)
    for arm in (walled, periodic):
        for field, label, fmt in (("packing", "packing fraction", "%.3f"), ("mass_g", "body's mass (g)", "%.2f"),
                                  ("start_immersion_mm", "immersion at the start of shaking (mm)", "%.1f")):
            values = getattr(arm, field)
            values = values[np.isfinite(values)]
            say("  %-8s %s: %s\n" % (arm.name, label, "n/a" if not values.size else "%s (%s-%s), %d runs" % (
                fmt % np.median(values), fmt % values.min(), fmt % values.max(), values.size)))
    for arm in (walled, periodic):
        means = arm.seed_means(arm.lean)
        say("  %-8s seed means of L over Gamma %s: %s\n"
            % (arm.name, "/".join("%g" % g for g in GAMMAS),
               ", ".join("seed %d %.1f" % (SEEDS[k], v) for k, v in zip(arm.complete, means)) or "none"))

    primary = primary_tests(walled, periodic)
    # a test without a p (an arm still empty) is no evidence: p = 1, and the family stays two
    adjusted = primary_adjusted = paired.holm([t.pvalue for t in primary], missing="one")
    say("\nThe primary tests (Holm over %d, alpha %g: the smaller p below %g, the larger below %g; a missing p "
        "counts as 1)%s:\n" % (len(primary), ALPHA, ALPHA / len(primary), ALPHA, tag))
    for test, q in zip(primary, adjusted):
        say("  %s: p = %s, Holm %s -> %s; %s\n" % (test.name, _p(test.pvalue), _p(q), verdict(q, interim),
                                                   test.detail))
    if check.state != CHECK_FAILED:
        # with 3d-wide's runs in the walled arm, the runs that prompted the question are in it: W1 on the
        # new walled seeds alone beside it (a failed check makes every walled seed new)
        fresh = [k for k in walled.complete if SEEDS[k] in NEW_WALLED_SEEDS]
        res = paired.mann_whitney(periodic.seed_means(periodic.lean), np.mean(walled.lean[:, fresh], axis=0), "less")
        say("  beside W1, descriptively: the new walled seeds alone (%s; %d complete) against the periodic: p = %s; "
            "%s\n" % (",".join(str(s) for s in NEW_WALLED_SEEDS), len(fresh), _p(res.pvalue), _mw_detail(res)))
    j = GAMMAS.index(CRITERION_GAMMA)
    for arm in (walled, periodic):
        at = arm.lean[j][np.isfinite(arm.lean[j])]
        say("  %-8s at Gamma %g: upright (L < %g) %d of %d, below the experiment's %g deg %d\n"
            % (arm.name, CRITERION_GAMMA, UPRIGHT_DEG, int(np.sum(at < UPRIGHT_DEG)), at.size,
               EXPERIMENT_UPRIGHT_DEG, int(np.sum(at < EXPERIMENT_UPRIGHT_DEG))))

    secondary = secondary_tests(walled, periodic)
    adjusted = paired.holm([t.pvalue for t in secondary], missing="one")
    say("\nSecondary (labelled as such; Holm within the secondary family of %d, a missing p counts as 1)%s:\n"
        % (len(secondary), tag))
    for test, q in zip(secondary, adjusted):
        say("  %s: p = %s, Holm %s%s; %s\n" % (test.name, _p(test.pvalue), _p(q),
                                               "" if interim or not np.isfinite(q) else
                                               (" -> shown" if q < ALPHA else " -> not shown"), test.detail))
    for arm in (walled, periodic):
        trend = arm.seed_means(arm.trend)
        say("  late trend of L, %-8s seed means: median %s deg/s, range %s to %s (%d seeds)\n"
            % (arm.name, _f(np.median(trend) if trend.size else np.nan, "%+.1f"),
               _f(trend.min() if trend.size else np.nan, "%+.1f"), _f(trend.max() if trend.size else np.nan, "%+.1f"),
               trend.size))
    say("  Kaplan-Meier at Gamma %g (survival just after each event, censored at the run's end):\n" % CRITERION_GAMMA)
    for passage, what, _ in EVENTS:
        for name, (t, o) in survival_data(walled, periodic, passage).items():
            if not o.any():
                say("    %-6s %-8s: no event in %d runs\n" % (what, name, t.size))
                continue
            times, surv = paired.kaplan_meier(t, o)
            say("    %-6s %-8s: %s (%d runs)\n" % (what, name, ", ".join("%.2f at %.2f s" % (s, x) for x, s in
                                                                         zip(times, surv)), t.size))

    say("\nThe periodic Ring at Gamma %g (secondary, descriptive), beside 3d-wide's walled Ring (model 3)%s:\n"
        % (CRITERION_GAMMA, tag))
    for arm in (walled_ring, ring):
        ok = np.isfinite(arm.lean[0])
        if not ok.any():
            say("  %-8s Ring: no run analysed (seeds %s of the design)\n"
                % (arm.name, ",".join(str(s) for s in arm.seeds)))
            continue
        say("  %-8s Ring: L %s deg, R %s deg, toppled %d of %d (seeds %s)\n"
            % (arm.name, " ".join("%.1f" % v for v in arm.lean[0][ok]),
               " ".join("%.1f" % v for v in arm.max_rotation[0][ok]),
               int(np.sum(arm.max_rotation[0][ok] > TOPPLE_DEG)), int(ok.sum()),
               ",".join(str(s) for s, k in zip(arm.seeds, ok) if k)))
    up_ring = int(np.sum(ring.lean[0][np.isfinite(ring.lean[0])] < UPRIGHT_DEG))
    if ring.lean[0].size and np.isfinite(ring.lean[0]).all() and up_ring == ring.lean[0].size:
        say("  every periodic Ring upright: the reading of W1 changes (the bed, not the flat base)\n")

    say("\nAt the same Gamma/Gamma_s (descriptive; Gamma_s where the seed median of the slip ratio crosses %g, on "
        "the line through Gamma %s)%s:\n" % (SLIP_RATIO, " and ".join("%g" % g for g in GAMMAS), tag))
    slide = {}
    for arm in (walled, periodic):
        gs, medians = gamma_slide(arm)
        slide[arm.name] = gs
        medians_l = lean_medians(arm)
        say("  %-8s slip medians %s; Gamma_s %s; L seed medians %s at Gamma/Gamma_s %s\n"
            % (arm.name, "/".join(_f(m, "%.2f") for m in medians), _f(gs, "%.3f"),
               "/".join(_f(m) for m in medians_l), "/".join(_f(g / gs, "%.2f") for g in GAMMAS)))
    difference = slide["periodic"] - slide["walled"]
    if not np.isfinite(difference):
        say("  the follow-up rule: not decided (a Gamma_s missing)%s\n" % tag)
    elif abs(difference) > FOLLOW_UP_DIFFERENCE:
        say("  the follow-up rule: Gamma_s differ by %+.3f (more than %g): a follow-up of %d periodic seeds at "
            "Gamma = %g x %.3f / %.3f = %.3f runs after this campaign, exploratory%s\n"
            % (difference, FOLLOW_UP_DIFFERENCE, DESIGN_SEEDS, CRITERION_GAMMA, slide["periodic"], slide["walled"],
               CRITERION_GAMMA * slide["periodic"] / slide["walled"], tag))
    else:
        say("  the follow-up rule: Gamma_s differ by %+.3f (not more than %g): no follow-up%s\n"
            % (difference, FOLLOW_UP_DIFFERENCE, tag))

    say("\nThe experiment's picture (periodic No-ring upright, L < %g, in >= %d of %d seeds at each Gamma; refuted if "
        "two or more seeds pass %g at either Gamma):\n" % (UPRIGHT_DEG, CRITERION_UPRIGHT, DESIGN_SEEDS, UPRIGHT_DEG))
    refuted, met = False, n_p == DESIGN_SEEDS
    for j, gamma in enumerate(GAMMAS):
        values = periodic.lean[j][np.isfinite(periodic.lean[j])]
        # "pass 10 deg": L not below the threshold, the complement of upright (not fixed by the
        # pre-registration; L exactly 10 counts against the criterion, the stricter reading)
        refuted = refuted or int(np.sum(values >= UPRIGHT_DEG)) >= 2
        met = met and int(np.sum(values < UPRIGHT_DEG)) >= CRITERION_UPRIGHT
        say("  Gamma %-4g: upright %d of %d (below %g deg: %d)\n"
            % (gamma, int(np.sum(values < UPRIGHT_DEG)), values.size, EXPERIMENT_UPRIGHT_DEG,
               int(np.sum(values < EXPERIMENT_UPRIGHT_DEG))))
    criterion = "refuted" if refuted else ("met" if met else "not refuted so far")
    say("  -> %s%s\n" % (criterion, tag))

    say("\nWhat the result decides (hypotheses.md, by 3 s only):\n")
    if interim:
        say("  INTERIM: nothing decided (part 1 is descriptive only)\n")
    else:
        w1 = primary_adjusted[0] < ALPHA
        if w1 and criterion == "met":
            say("  W1 and the criterion hold: the side walls are why the DEM's flat base leans in 3D, by 3 s\n")
        elif w1:
            say("  W1 holds, the criterion does not: the walls add lean, and are not the whole cause; tests 4 and 5 "
                "decide the rest\n")
        else:
            say("  W1 not shown: the side walls are not shown to matter, at a power that could find only the whole "
                "effect; W1's interval says how large an effect is left\n")
        # W2 enters none of the three readings hypotheses.md lists (not fixed by the pre-registration): its
        # verdict stands above, beside them, and changes none
        say("  (W2's verdict is reported above; hypotheses.md ties none of these readings to it)\n")
    return "".join(out)


# ------------------------------------------------------------------------------------------------ the figures
#: the two figures hypotheses.md asks for, which ``--figures DIR`` writes (PNG only)
SURVIVAL_FIGURE, LEAN_FIGURE = "fig_side_walls_survival.png", "fig_side_walls_lean.png"
SURVIVAL_TITLE = ("the No-ring at Γ = %g: time to tilt and to topple per arm (Kaplan-Meier, censored at the run's end)"
                  % CRITERION_GAMMA)
LEAN_TITLE = "the No-ring: the lean L against Γ/Γ$_s$ per arm (points: runs; lines: seed medians)"
#: the titles' lines, in characters: the narrower figure's width at the title's size
TITLE_WIDTH = 100
#: one colour and marker per arm: the two ends of ColorBrewer's RdBu, apart in grey and to colour-blind readers
ARM_STYLE = {"walled": ("#b2182b", "s"), "periodic": ("#2166ac", "o")}


def survival_steps(time, observed, end=DURATION):
    """The Kaplan-Meier step function of one arm as the survival figure draws it, with its censoring ticks.

    The step function is :func:`sinktilt.plots.survival.step_curve`'s, the
    one of the normal study's figure (statsmodels' estimate).  It runs to
    :data:`DURATION`: every run in the curves has an L, so its record
    reaches the last cycle's end, 3.0 s.

    Parameters
    ----------
    time, observed : array_like
        One arm's runs from :func:`survival_data`.
    end : float
        Where the curve stops (s).

    Returns
    -------
    x, y : ndarray
        The curve from (0, 1) to ``end``, for ``step(where="post")``: S is
        ``y[i]`` from ``x[i]`` on.
    censored_x, censored_y : ndarray
        The censored runs' times and the survival there, where their ticks sit.
    """
    from sinktilt.plots.survival import step_curve
    time, observed = np.asarray(time, float), np.asarray(observed, int)
    x, y = step_curve(time, observed, end)
    censored = time[observed == 0]
    # a tick sits on the curve: the survival after every event up to and at its time
    return x, y, censored, y[np.searchsorted(x, censored, side="right") - 1]


def _title(what, why):
    """A figure's title: ``what``, headed INTERIM with :func:`interim_reasons`' ``why`` while it has any."""
    import textwrap
    what = textwrap.fill(what, TITLE_WIDTH)
    if not why:
        return what
    return "INTERIM: %s\n%s" % (what, textwrap.fill("(%s)" % "; ".join(why), TITLE_WIDTH))


def _provenance(walled, periodic):
    """The figure's last line: where each arm's runs come from (3d-wide's stand in while the check is pending)."""
    return "walled No-ring: %s; periodic No-ring: %s" % (walled.sources(), periodic.sources())


def _ramp_end(*sources):
    """The shaking's ramp (s), ramp_cycles / freq, from the first of ``sources`` that records it; None if none."""
    for source in sources:
        ds = source.study
        if ds is not None and "ramp_cycles" in ds.coords and "freq" in ds.coords:
            ramp = np.unique((ds["ramp_cycles"] / ds["freq"]).values)
            if ramp.size == 1:
                return float(ramp[0])
    return None


def draw_survival(walled, periodic, title, ramp_end=None):
    """The Kaplan-Meier curves of the time to tilt and to topple at Gamma 0.6, one per arm, beside each other.

    The runs, events and censoring are the log-rank tests' (:func:`survival_data`);
    each panel gives its log-rank p, unadjusted and Holm-adjusted in the
    secondary family, as the text prints them.

    Parameters
    ----------
    walled, periodic : Arm
        The two No-ring arms.
    title : str
        The figure's title (:func:`_title`).
    ramp_end : float or None
        The end of the shaking's ramp (s), shaded: Gamma is still rising
        before it, and a referee reads an early tilt against it.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from sinktilt.plots import data, style
    secondary = secondary_tests(walled, periodic)
    adjusted = dict(zip([t.name for t in secondary], paired.holm([t.pvalue for t in secondary], missing="one")))
    with style.style():
        fig, axes = style.subplots(1, len(EVENTS), figsize=(8.4, 4.8), sharey=True, layout="constrained")
        fig.get_layout_engine().set(wspace=0.05)  # the panels' 3.0 and 0.0 ticks apart
        for ax, (passage, what, deg) in zip(axes, EVENTS):
            if ramp_end:
                ax.axvspan(0.0, ramp_end, color="0.92", lw=0)
            runs = survival_data(walled, periodic, passage)
            for name, (t, o) in runs.items():
                if not t.size:
                    continue  # no curve: step_curve would draw S = 1 throughout for an arm without a run
                colour, _ = ARM_STYLE[name]
                x, y, cx, cy = survival_steps(t, o)
                ax.step(x, y, where="post", color=colour, lw=1.6)
                if cx.size:
                    # unclipped, for a tick at the panel's edge; an empty unclipped line would stretch the
                    # layout's bounding box to the figure's corner
                    ax.plot(cx, cy, "|", color=colour, ms=10, mew=1.6, clip_on=False)
            test = next(each for each in secondary if each.name.startswith("time to %s " % what))
            # the counts in the title, not a legend in the panel: a curve can pass anywhere in it
            ax.set_title("time to %s: R past %g°\npast it: %s\n%s"
                         % (what, deg, ", ".join("%s %d of %d" % (name, o.sum(), t.size)
                                                 for name, (t, o) in runs.items()),
                            "log-rank p = %s, Holm in the secondary family %s" % (_p(test.pvalue),
                                                                                  _p(adjusted[test.name]))
                            if np.isfinite(test.pvalue) else "log-rank: no p (an arm has no run, or no event)"))
            ax.set_xlim(0.0, DURATION * 1.02)
            ax.set_ylim(-0.03, 1.03)
            ax.set_xlabel(data.axis_label("time since the shaking started", "s"))
        # two short lines: a label longer than the panel would widen the layout's margins above and below it
        axes[0].set_ylabel(data.axis_label("S(t): fraction of runs not yet\npast R's threshold", "1"))
        seeds = dict((name, t.size) for name, (t, _) in survival_data(walled, periodic, EVENTS[0][0]).items())
        handles = [Line2D([], [], color=ARM_STYLE[name][0], lw=1.6,
                          label="%s: %d seeds at Γ %g%s" % (name, n, CRITERION_GAMMA, "" if n else ", no run yet"))
                   for name, n in seeds.items()]
        handles.append(Line2D([], [], color="0.3", marker="|", ls="none", ms=10, mew=1.6,
                              label="a run censored at its last record"))
        if ramp_end:
            handles.append(Patch(color="0.92", label="the ramp: Γ rising to %g over %g s" % (CRITERION_GAMMA,
                                                                                            ramp_end)))
        fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=7.5,
                   title=_provenance(walled, periodic), title_fontsize=7)
        fig.suptitle(title, fontsize=9.5)
    return fig


def _no_gamma_slide(arm):
    """Why :func:`gamma_slide` gives ``arm`` no Gamma_s, in words."""
    if not arm.complete.size:
        return "no seed has a run at both Γ yet"
    if not np.all(np.isfinite(gamma_slide(arm)[1])):
        return "a slip median is missing"
    return "its two slip medians are equal"


def draw_lean(walled, periodic, title):
    """The lean L against Gamma/Gamma_s: each run a point, the seed medians of each arm a line.

    Each arm on its own Gamma_s (:func:`gamma_slide`); an arm without one
    is not placed, and its legend entry says why.  The medians are
    :func:`lean_medians`' (the complete seeds); a run of a seed without a
    run at the other Gamma is drawn open: it is in no median.  The
    thresholds of upright (10 deg; the experiment's 5 deg) and Gamma_s itself
    are drawn, the lines a referee reads the points against (not fixed by
    the pre-registration, which asks for the medians only).

    Parameters
    ----------
    walled, periodic, title
        As for :func:`draw_survival`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from sinktilt.plots import data, style
    with style.style():
        fig, ax = style.subplots(figsize=(7.2, 5.0), layout="constrained")
        ax.axhline(UPRIGHT_DEG, ls="--", color="0.4", lw=0.9, label="upright: L < %g°" % UPRIGHT_DEG)
        ax.axhline(EXPERIMENT_UPRIGHT_DEG, ls=":", color="0.4", lw=0.9,
                   label="the experiment's upright: L < %g°" % EXPERIMENT_UPRIGHT_DEG)
        ax.axvline(1.0, ls="-.", color="0.6", lw=0.9, label="Γ = Γ$_s$, the bed's sliding onset")
        placed, spans = 0, [1.0]
        for arm in (walled, periodic):
            colour, marker = ARM_STYLE[arm.name]
            runs = np.isfinite(arm.lean)
            with_l = [s for k, s in enumerate(arm.seeds) if runs[:, k].any()]
            gs, _ = gamma_slide(arm)
            if not np.isfinite(gs):
                ax.plot([], [], marker, color=colour, mfc="none",
                        label="%s: %s; Γ$_s$ unknown (%s): not placed"
                              % (arm.name, "%d runs of %d seeds with an L" % (runs.sum(), len(with_l)) if with_l
                                 else "no run with an L yet", _no_gamma_slide(arm)))
                continue
            x = np.asarray(arm.gammas) / gs
            spans.extend(x)
            complete = np.isin(np.arange(len(arm.seeds)), arm.complete)
            for j, k in zip(*np.nonzero(runs)):
                ax.plot(x[j], arm.lean[j, k], marker, color=colour, ms=6, mfc=colour if complete[k] else "none")
                ax.annotate(str(arm.seeds[k]), (x[j], arm.lean[j, k]), xytext=(5, 0), textcoords="offset points",
                            fontsize=6, color=colour, va="center")
            for j, gamma in enumerate(arm.gammas):
                ax.annotate("Γ %g" % gamma, (x[j], 0.0), xycoords=ax.get_xaxis_transform(),
                            xytext=(0, 3 + 9 * placed), textcoords="offset points", ha="center", fontsize=6.5,
                            color=colour)
            open_runs = int(np.sum(runs[:, ~complete]))
            ax.plot([], [], marker, color=colour, ls="none",
                    label="%s runs: %d seeds%s" % (arm.name, len(with_l), "" if not open_runs else
                                                   " (open: %d run%s of a seed not run at both Γ, in no median)"
                                                   % (open_runs, "s" if open_runs > 1 else "")))
            crossing = "" if min(GAMMAS) <= gs <= max(GAMMAS) else ", extrapolated"
            ax.plot(x, lean_medians(arm), "-", color=colour, lw=1.6,
                    label="%s seed median over %d complete seeds; Γ$_s$ = %.3f%s"
                          % (arm.name, arm.complete.size, gs, crossing))
            placed += 1
        # room for the seed labels, and Gamma_s always in view
        pad = 0.12 * max(max(spans) - min(spans), 0.5)
        ax.set_xlim(min(spans) - pad, max(spans) + pad)
        ax.set_ylim(bottom=0.0)
        ax.set_xlabel(data.axis_label("Γ/Γ$_s$", "1") + "\nΓ$_s$: where the seed median of the surface slip "
                      "ratio crosses %g, on the line through Γ %s"
                      % (SLIP_RATIO, " and ".join("%g" % g for g in GAMMAS)))
        ax.set_ylabel(data.axis_label("L, the lean over the last cycle (%.1f-%.1f s)" % (DURATION - 0.2, DURATION),
                                      "degree"))
        ax.legend(loc="best", fontsize=7)
        fig.suptitle(title, fontsize=9.5)
        fig.supxlabel(_provenance(walled, periodic), fontsize=7, color="0.35")
    return fig


def write_figures(out_dir, campaign, archive, check):
    """Write :data:`SURVIVAL_FIGURE` and :data:`LEAN_FIGURE` into ``out_dir`` from whatever runs there are.

    Parameters
    ----------
    out_dir : str
        Created if it does not exist.
    campaign, archive, check
        As for :func:`claims`.

    Returns
    -------
    list of str
        The two PNG paths.
    """
    from sinktilt.plots import style
    os.makedirs(out_dir, exist_ok=True)
    walled, periodic = build_arms(campaign, archive, check)[:2]
    why = interim_reasons(walled, periodic, check)
    paths = []
    for name, draw, what, extra in ((SURVIVAL_FIGURE, draw_survival, SURVIVAL_TITLE,
                                     dict(ramp_end=_ramp_end(campaign, archive))),
                                    (LEAN_FIGURE, draw_lean, LEAN_TITLE, {})):
        title = _title(what, why)
        path = os.path.join(out_dir, name)
        with style.style():
            # as the project's figures: no software version in the file; the title in its text chunk too, so
            # that whether a figure is INTERIM can be read without its pixels
            draw(walled, periodic, title, **extra).savefig(path, format="png",
                                                           metadata={"Software": None, "Title": title})
        paths.append(path)
    return paths


def part_run_ids(seeds, intruders=("noring", "ring"), study=STUDY, sweep_path=SWEEP):
    """Ids of the sweep's runs of ``seeds`` (and ``intruders``) without a run file in ``study``, the check first.

    The walled reruns of seeds 1-4, which a failed check calls for, are not
    in the sweep file: this lists none of them.
    """
    from orchestrator.sweep_spec import load_sweep_file
    runs = Study(study).runs_dir
    records = [r for r in load_sweep_file(sweep_path).records
               if r.params["seed"] in seeds and r.params["intruder"] in intruders
               and not os.path.exists(os.path.join(runs, r.run_id + ".h5"))]
    # the campaign's first run is the check (hypotheses.md): it decides where the walled seeds come from
    records.sort(key=lambda r: not all(r.params[k] == v for k, v in CHECK_CELL.items()))
    return [r.run_id for r in records]


def load_sources(study_folder=STUDY, walled_folder=WALLED_ARCHIVE):
    """(campaign, archive, check): the two studies as :class:`Source` s and the bit-identity check's result.

    A study folder not there yet gives a Source without a study, which says why.
    """
    sources = []
    for folder in (study_folder, walled_folder):
        study, summary, why = load(folder)
        sources.append(Source(why or "%s (model %s)" % (_rel(folder), summary.attrs.get("model_version", "?")),
                              study, summary))
    campaign, archive = sources
    return campaign, archive, run_check(study_folder, walled_folder, campaign, archive)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", nargs="?", default=STUDY)
    parser.add_argument("--walled-archive", default=WALLED_ARCHIVE,
                        help="3d-wide's archive, the walled arm's seeds 1-4 if the check passes")
    parser.add_argument("--runs-for-seeds", help="print the ids still to run of these seeds (e.g. 1,2,3)")
    parser.add_argument("--intruder", choices=("noring", "ring"), help="with --runs-for-seeds: one intruder only")
    parser.add_argument("--figures", metavar="DIR", help="also write the Kaplan-Meier and the lean figures into DIR")
    args = parser.parse_args(argv)
    if args.runs_for_seeds:
        seeds = [int(s) for s in args.runs_for_seeds.split(",")]
        intruders = (args.intruder,) if args.intruder else ("noring", "ring")
        print(",".join(part_run_ids(seeds, intruders, args.study)))
        return 0
    campaign, archive, check = load_sources(args.study, args.walled_archive)
    sys.stdout.write(claims(campaign, archive, check))
    if args.figures:
        for path in write_figures(args.figures, campaign, archive, check):
            sys.stdout.write("figure: %s\n" % _rel(path))
    return 0


if __name__ == "__main__":
    sys.exit(main())
