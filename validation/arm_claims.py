"""What the claims scripts of the one-change campaigns share (issue 26, tests 4 and 5).

size-ratio (``validation/size_ratio_claims.py``) and friction-yield
(``validation/friction_yield_claims.py``) are sweeps of several products,
one per arm, on the design (intruder, Gamma, seed).  Both pre-registrations
take the same unit (the seed's bed: a seed's value is its mean over the
two Gamma, and it counts when all its runs in the arm are analysed), the
same measures, the same counts, Kaplan-Meier curves censored at the run's
end, interim labels until every seed is in, parts run by seed, and run
files shared with another campaign by copying.  This module is the one
owner of those; each script holds its own hypotheses and tests.

Imported by the scripts as a sibling (``validation/`` is their
``sys.path[0]``); it imports nothing the venv lacks.
"""

import argparse
import collections
import os
import shutil
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
if REPO not in sys.path:
    sys.path.insert(0, REPO)

from results_schema import shapes  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402
from sinktilt.analysis import paired  # noqa: E402
from results_schema.atomic import atomic_path  # noqa: E402
from results_schema.run_file import validate_run_file  # noqa: E402
from sinktilt.analysis.arms import Arm, same_value  # noqa: E402
from sinktilt.analysis.regime import EXPERIMENT_UPRIGHT_DEG, TILT_DEG, TOPPLE_DEG  # noqa: E402

ALPHA = 0.05
INTRUDERS = (shapes.NORING, shapes.RING)
#: the events of the Kaplan-Meier curves: (summary variable, name, R's threshold in deg)
EVENTS = (("tilt_passage_time", "tilt", TILT_DEG), ("topple_passage_time", "topple", TOPPLE_DEG))
INTRUDER_NAMES = dict((name, shapes.label(name)) for name in INTRUDERS)
TITLE_WIDTH = 100

_p = paired.format_p

#: one test: its name, unadjusted p and what its numbers are
Test = collections.namedtuple("Test", "name pvalue detail")


def f(value, fmt="%.1f"):
    """A number as the claims print it, 'n/a' for NaN."""
    return "n/a" if value is None or not np.isfinite(value) else fmt % value


def rel(path):
    """``path`` relative to the repository when inside it (the output stays the same on every checkout)."""
    path = os.path.abspath(path)
    return os.path.relpath(path, REPO) if path.startswith(REPO + os.sep) else path


# ------------------------------------------------------------------------------------------------ the design
class Design(object):
    """A campaign's design read from its sweep file: the arms' parameters, the Gamma, the seeds and T.

    Parameters
    ----------
    sweep_path : str
        The campaign's sweep file.
    arm_parameters : sequence of str
        The parameters whose values tell the arms apart (each product sets
        them; a product that leaves one at its default takes the default).

    Attributes
    ----------
    records : list of RunRecord
    arms : list of dict
        Each arm's ``{parameter: value}``, in the sweep's order of products.
    gammas, seeds : tuple
        Every Gamma and seed of the sweep (sorted).
    duration : float
        T, the runs' length (s): one value for every run.
    """

    def __init__(self, sweep_path, arm_parameters):
        from orchestrator.sweep_spec import load_sweep_file
        self.sweep_path = sweep_path
        self.records = load_sweep_file(sweep_path).records
        self.arm_parameters = tuple(arm_parameters)
        arms = collections.OrderedDict()
        for r in self.records:
            key = tuple(r.params[name] for name in self.arm_parameters)
            arms.setdefault(key, dict(zip(self.arm_parameters, key)))
        self.arms = list(arms.values())
        self.gammas = tuple(sorted(set(float(r.params["gamma"]) for r in self.records)))
        self.seeds = tuple(sorted(set(int(r.params["seed"]) for r in self.records)))
        durations = set(float(r.params["duration"]) for r in self.records)
        if len(durations) != 1:
            raise ValueError("%s: the runs have %d durations; the design has one T" % (sweep_path, len(durations)))
        self.duration = durations.pop()

    def params_of(self, run_id):
        """The parameters of the design's run ``run_id``."""
        return next(r.params for r in self.records if r.run_id == run_id)

    def arm_run_ids(self, where):
        """The ids of the design's runs of the arm ``where`` (every intruder, Gamma and seed)."""
        return [r.run_id for r in self.records if all(bool(same_value(r.params[k], v)[0]) for k, v in where.items())]

    def arm(self, summary, name, where):
        """The :class:`sinktilt.analysis.arms.Arm` of ``where`` in ``summary`` on this design's axes."""
        return Arm(summary, name, where, self.gammas, self.seeds, INTRUDERS)

    def part_run_ids(self, study, seeds, intruders=INTRUDERS, stopped=()):
        """Ids of the sweep's runs of ``seeds`` (every arm) without a run file in ``study``.

        The runs in ``stopped`` (:func:`watchdog_stops`) are left out: a run
        the model's watchdog stopped is a result of the model and is not
        rerun (both pre-registrations).
        """
        return [r.run_id for r in self.records
                if r.params["seed"] in seeds and r.params["intruder"] in intruders
                and not is_done(study, r.run_id) and r.run_id not in stopped]

    def shared_runs(self, study, sources):
        """(run_id, source folder) of the sweep's runs missing from ``study`` whose run file another study holds.

        The first of ``sources`` that has a valid run file of it gives it;
        the run id is the parameters' hash, so a file of the same id is the
        same run.
        """
        out = []
        for r in self.records:
            if is_done(study, r.run_id):
                continue
            for source in sources:
                if is_done(source, r.run_id):
                    out.append((r.run_id, source))
                    break
        return out


def check_seeds(design, design_seeds):
    """Raise ValueError unless the sweep file has the pre-registration's number of seeds (one count, two files)."""
    if len(design.seeds) != design_seeds:
        raise ValueError("%s has %d seeds; its hypotheses.md fixes %d"
                         % (rel(design.sweep_path), len(design.seeds), design_seeds))


def is_done(study, run_id):
    """Whether ``study`` holds a run file of ``run_id`` that validates: what "done" is to a sweep too."""
    return not validate_run_file(Study(study).run_file(run_id), expected_run_id=run_id)


def copy_shared(study, shared):
    """Copy the run file of each (run_id, source) of :meth:`Design.shared_runs` into ``study``; the paths written.

    The run file alone: its parameter file names the source's own paths (its
    ``out``, its bed cache), and a sweep writes a run's parameter file anew
    before it starts one.  Each copy is atomic (:func:`results_schema.atomic.atomic_path`).
    """
    here = Study(study)
    written = []
    for run_id, source in shared:
        with atomic_path(here.run_file(run_id)) as partial:
            shutil.copyfile(Study(source).run_file(run_id), partial)
        written.append(here.run_file(run_id))
    return written


def watchdog_stops(folders):
    """{run_id: the journal's message} of the runs whose last end, over all ``folders``, is the watchdog's.

    The watchdog's exit status (:data:`results_schema.exit_status.EXIT_DIVERGED`:
    a diverging step, or a smooth intruder reaching a wall) is a result of
    the model: such a run is not rerun, and its seed does not count in its
    arm.  A shared run is journalled only where it ran, so the campaigns it
    was copied from are read too; of a run's ends in several journals the
    latest decides (a later successful run is not a stop).
    """
    from orchestrator.journal import last_ends, read_journal
    from results_schema.exit_status import EXIT_DIVERGED
    latest = {}
    for folder in folders:
        for run_id, end in last_ends(read_journal(Study(folder).journal_path)).items():
            if run_id not in latest or str(end.get("time", "")) >= str(latest[run_id][0].get("time", "")):
                latest[run_id] = (end, folder)
    return dict((run_id, "%s (journalled in %s)" % (end.get("message", ""), rel(folder)))
                for run_id, (end, folder) in latest.items() if end.get("exit_status") == EXIT_DIVERGED)


def interim_reasons(arms, design, stopped):
    """Why the tests are INTERIM (a list of phrases; empty when every design run has a final outcome).

    A run's outcome is final when it is analysed, or when the watchdog
    stopped it (``stopped``, :func:`watchdog_stops`).  Not fixed by the
    pre-registrations, which say both "confirmatory only on all N seeds" and
    that a watchdog-stopped run's seed does not count in its arm: read
    together, the tests are confirmatory once every design run has run to a
    final outcome, on the seeds that count then, whose number is printed.
    A failed run, a timeout or a run not yet analysed keeps them INTERIM,
    since it is rerun.
    """
    pending = []
    for arm in arms:
        analysed = arm.analysed_ids()
        left = [i for i in design.arm_run_ids(arm.where) if i not in analysed and i not in stopped]
        if left:
            pending.append("%s %d" % (arm.name, len(left)))
    if not pending:
        return []
    return ["design runs without a final outcome yet (not run, not analysed, or to be rerun): %s"
            % ", ".join(pending)]


def load_summary(folder):
    """(summary.nc or None, why not): a campaign not yet run or analysed is no error for the claims."""
    import xarray as xr
    paths = Study(folder)
    if not os.path.isdir(paths.root):
        return None, "%s does not exist yet (no run of it has been made)" % rel(paths.root)
    if not os.path.exists(paths.summary_path):
        runs = len([n for n in os.listdir(paths.runs_dir) if n.endswith(".h5")]) if os.path.isdir(paths.runs_dir) \
            else 0
        return None, "%s has no summary.nc (%d run files; `run.py collect` and `run.py analyze` write it)" % (
            rel(paths.root), runs)
    return xr.load_dataset(paths.summary_path), ""


# ------------------------------------------------------------------------------------------------ the text
def holm_lines(title, tests, verdicts=None):
    """A family's tests with their raw and Holm-adjusted p (a missing p counts as 1), as text lines.

    ``verdicts``: a callable (test, Holm p) -> text, appended to each line.
    """
    adjusted = paired.holm([t.pvalue for t in tests], missing="one")
    lines = ["%s (Holm over %d)" % (title, len(tests))]
    for t, q in zip(tests, adjusted):
        lines.append("  %s: p = %s, Holm p = %s%s" % (t.name, _p(t.pvalue), _p(q),
                                                       (": " + verdicts(t, q)) if verdicts else ""))
        lines.append("    %s" % t.detail)
    return lines, adjusted


def secondary_lines(title, tests):
    """Secondary tests, unadjusted and labelled so, as text lines."""
    lines = ["%s (secondary, not adjusted)" % title]
    for t in tests:
        lines.append("  %s: p = %s" % (t.name, _p(t.pvalue)))
        lines.append("    %s" % t.detail)
    return lines


def verdict(q, interim, seeds, refutable=True):
    """A test's verdict from its Holm p: INTERIM while ``interim``, else supported, refuted or not shown.

    ``refutable``: the pre-registration states a refutation rule for the
    test (Holm p >= 0.05); for one without (D3, D4, F3-F6) a Holm p >= 0.05
    is "not shown", not "refuted".
    """
    if interim:
        return "INTERIM (descriptive; confirmatory once each run of the %d seeds has a final outcome)" % seeds
    if q < ALPHA:
        return "supported"
    if refutable:
        return "refuted by the pre-registered rule (Holm p >= %g)" % ALPHA
    return "not shown (Holm p >= %g; the pre-registration states no refutation rule for it)" % ALPHA


def wilcoxon_detail(res, unit="deg"):
    """A paired Wilcoxon's numbers: the seeds, those it ranks, the median difference and the Hodges-Lehmann estimate."""
    used = "" if res.nonzero == res.n else " (%d with a nonzero difference, which the test ranks)" % res.nonzero
    return "%d seeds paired%s, median difference %s %s, Hodges-Lehmann %s %s" % (
        res.n, used, f(res.median, "%+.1f"), unit, f(res.hodges_lehmann, "%+.1f"), unit)


def mann_whitney_detail(res, first, second, unit="deg", fmt="%+.1f"):
    """A Mann-Whitney result's numbers; ``fmt`` the shift's and the interval's (e.g. "%+.3f" for a ratio)."""
    interval = ("(%s, %s)" % (f(res.low, fmt), f(res.high, fmt)) if np.isfinite(res.low)
                else "n/a" if not (res.n_first and res.n_second) else "unbounded with these seeds")
    return "%s %d vs %s %d seeds, U = %s, Hodges-Lehmann shift %s%s, two-sided 95 %% interval %s" % (
        first, res.n_first, second, res.n_second, f(res.statistic, "%g"), f(res.shift, fmt),
        " " + unit if unit else "", interval)


def trend_detail(res, labels):
    """A trend test's numbers: the seeds per arm, Kendall's tau_b and the Jonckheere-Terpstra J."""
    return "seeds per arm %s (%s), Kendall tau_b %s, Jonckheere-Terpstra J %s" % (
        "/".join(str(n) for n in res.sizes), ", ".join(labels), f(res.tau, "%+.3f"), f(res.jt, "%g"))


def mcnemar_detail(res, first, second, what):
    """An exact McNemar's numbers: the (seed, Gamma) pairs, the discordant ones each way and the concordant ones."""
    return "%d (seed, Gamma) pairs: %s only %d, %s only %d, both %d, neither %d (%s)" % (
        res.n, first, res.first_only, second, res.second_only, res.both, res.neither, what)


def median_line(values):
    """The median and range of seed values, as text."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if not v.size:
        return "no complete seed"
    return "median %.1f (%.1f to %.1f, %d seeds)" % (np.median(v), v.min(), v.max(), v.size)


def arm_lines(arms, n_seeds):
    """Each arm's parameters and complete seeds, and its seed values of R, the immersion and the centre's depth.

    ``final_depth``, the centre's penetration, stands beside the immersion
    (the lowest point's), as both pre-registrations ask.
    """
    lines = []
    for a in arms:
        lines.append("%s (%s): %d complete seeds of %d%s" % (
            a.name, ", ".join("%s = %g" % kv for kv in a.where.items()), a.complete.sum(), n_seeds,
            "" if a.index is not None else " (no run of it analysed yet)"))
        for intruder in INTRUDERS:
            lines.append("  %-8s R (deg) %s; immersion (mm) %s; centre's depth (mm) %s" % (
                INTRUDER_NAMES[intruder], median_line(a.seed_measure("max_rotation", intruder)),
                median_line(1e3 * a.seed_measure("final_immersion", intruder)),
                median_line(1e3 * a.seed_measure("final_depth", intruder))))
    return lines


def count_lines(arms, gammas):
    """Upright (R below 10 and 5 deg) and toppled (R above 45) runs per arm, intruder and Gamma, as text lines.

    Every analysed run counts here, complete seed or not: these are counts of runs, not tests.
    """
    lines = ["counts of analysed runs: upright R < %g deg (R < %g deg), toppled R > %g deg"
             % (TILT_DEG, EXPERIMENT_UPRIGHT_DEG, TOPPLE_DEG)]
    for arm in arms:
        for intruder in INTRUDERS:
            r = arm.runs("max_rotation", intruder)
            cells = []
            for j, gamma in enumerate(gammas):
                v = r[j][np.isfinite(r[j])]
                cells.append("Gamma %g: %d (%d) upright, %d toppled of %d" % (
                    gamma, np.sum(v < TILT_DEG), np.sum(v < EXPERIMENT_UPRIGHT_DEG), np.sum(v > TOPPLE_DEG), v.size))
            lines.append("  %-16s %-8s %s" % (arm.name, INTRUDER_NAMES[intruder], "; ".join(cells)))
    return lines


def not_analysed_lines(arms, design=None, stopped=None):
    """The arm's design runs that the analysis left out, each with its reason, as text lines.

    A run the watchdog stopped (``stopped``) is given with the journal's
    message (the summary says only "failed"); the others with the
    summary's exclusion reason.
    """
    stopped = stopped or {}
    lines = []
    for arm in arms:
        for intruder, gamma, seed, run_id, why in arm.not_analysed():
            if run_id in stopped:
                continue
            lines.append("  %s %s Gamma %g seed %d (%s): %s" % (arm.name, INTRUDER_NAMES[intruder], gamma, seed,
                                                                run_id, why))
        if design is not None:
            analysed = arm.analysed_ids()
            for run_id in design.arm_run_ids(arm.where):
                if run_id in stopped and run_id not in analysed:
                    params = design.params_of(run_id)
                    lines.append("  %s %s Gamma %g seed %d (%s): the watchdog stopped it, not rerun, its seed does "
                                 "not count in the arm: %s" % (arm.name, INTRUDER_NAMES[params["intruder"]],
                                                                params["gamma"], params["seed"], run_id,
                                                                stopped[run_id]))
    return ["runs left out by the analysis:"] + (lines or ["  none"])


def bed_slip(arm, gamma):
    """Each complete seed's surface slip ratio at ``gamma`` (NaN for the others): the bed's sliding.

    The mean over the seed's intruders' runs at that Gamma (not fixed by the
    pre-registrations, which say "per arm and Gamma": the slip is the bed's,
    one value per bed and Gamma, and each intruder's run measures it).
    """
    return arm.at_gamma(np.mean([arm.runs("surface_slip_ratio", i) for i in INTRUDERS], axis=0), gamma)


def upright(values, threshold=TILT_DEG):
    """1 where R is below ``threshold``, 0 where not, NaN where there is no run."""
    v = np.asarray(values, float)
    return np.where(np.isfinite(v), v < threshold, np.nan)


def toppled(values):
    """1 where R passed :data:`TOPPLE_DEG`, 0 where not, NaN where there is no run."""
    v = np.asarray(values, float)
    return np.where(np.isfinite(v), v > TOPPLE_DEG, np.nan)


def criterion_state(arm, seeds_needed, design_seeds, gammas, final=False):
    """The experiment's picture in one arm: (state, its line); the No-ring upright (R < 10 deg) in enough seeds.

    Met when at least ``seeds_needed`` of the ``design_seeds`` are upright
    at every Gamma; refuted when ``design_seeds - seeds_needed + 1`` or more
    pass 10 deg at any Gamma.  The seeds that count in the arm only (not
    fixed by the pre-registrations, which say "in at least 9 of 10 seeds":
    the unit is the seed whose runs in the arm are all analysed, as in every
    test).  ``final``: every design run has its final outcome (not INTERIM),
    so that seeds a watchdog stop left out will not come: too few upright
    seeds is then "not met", not "open".
    """
    r = arm.runs("max_rotation", "noring")[:, arm.complete]
    past = [int(np.sum(r[j] >= TILT_DEG)) for j in range(len(gammas))]
    up = [int(np.sum(r[j] < TILT_DEG)) for j in range(len(gammas))]
    if max(past) >= design_seeds - seeds_needed + 1:
        state = "refuted"
    elif min(up) >= seeds_needed:
        state = "met"
    elif final:
        state = "not met: fewer than %d seeds upright at every Gamma" % seeds_needed
    else:
        state = "open (too few seeds yet)"
    return state, "  %-16s No-ring upright %s, past 10 deg %s (at Gamma %s; %d seeds that count): %s" % (
        arm.name, "/".join(map(str, up)), "/".join(map(str, past)), "/".join("%g" % g for g in gammas),
        int(arm.complete.sum()), state)


def claims_head(title, d, arms, summary, why_missing, why):
    """The first lines of a campaign's claims: what it is, why there is no summary, INTERIM, its arms and runs left out.

    Parameters
    ----------
    title : str
        The campaign, e.g. "size-ratio (issue 26, test 4)".
    d : Design
    arms : list of Arm
    summary : xarray.Dataset or None
    why_missing : str
        Why there is no summary.
    why : list of str
        :func:`interim_reasons`.
    """
    lines = ["%s: hypotheses.md's numbers, T = %g s, Gamma %s" % (title, d.duration,
                                                                  ", ".join("%g" % g for g in d.gammas))]
    if summary is None:
        lines.append("no summary: %s" % why_missing)
    if why:
        lines.append("INTERIM: %s; every test below is descriptive" % "; ".join(why))
    return lines + arm_lines(arms, len(d.seeds))


def write_campaign_figures(out_dir, campaign, arms, d, why, x, xlabel, colours, per):
    """A campaign's two figures into ``out_dir``: the Kaplan-Meier curves and the seed values; the paths written.

    Parameters
    ----------
    campaign : str
        Its name, which names the files (``fig_<campaign>_survival.png``,
        ``fig_<campaign>_rotation.png``, '-' as '_') and heads the titles.
    arms, d, why
        As for :func:`claims_head`.
    x, xlabel : sequence of float, str
        Where each arm's seed values stand, and what that axis is.
    colours : sequence of str
        One per arm.
    per : str
        What the arms are, in the titles ("D/d", "arm").
    """
    os.makedirs(out_dir, exist_ok=True)
    stem = "fig_%s_" % campaign.replace("-", "_")
    survival = title("%s: time to tilt and to topple per %s, Kaplan-Meier over the complete seeds' runs (both Γ), "
                     "censored at T = %g s" % (campaign, per, d.duration), why)
    rotation = title("%s: each seed's R (mean over Γ %s) per %s; bars the medians"
                     % (campaign, "/".join("%g" % g for g in d.gammas), per), why)
    return [save_png(draw_survival(arms, d.duration, survival, colours),
                     os.path.join(out_dir, stem + "survival.png"), survival),
            save_png(draw_seed_values(arms, list(x), xlabel, rotation, colours),
                     os.path.join(out_dir, stem + "rotation.png"), rotation)]


# ------------------------------------------------------------------------------------------------ survival
def survival_data(arm, intruder, event, duration, seeds=None):
    """(time, observed) of one arm's runs of ``intruder`` for ``event``, every Gamma pooled.

    A run without the event is censored at its last record (``record_end``,
    T for a whole run).  ``seeds`` (a boolean mask over the design's seeds)
    defaults to the arm's complete seeds (not fixed by the pre-registrations,
    which say "per intruder and arm": the seeds the tests count, so the
    curves and the tests show the same beds).
    """
    keep = arm.complete if seeds is None else np.asarray(seeds, bool)
    passage = arm.runs(event, intruder)[:, keep]
    end = arm.runs("record_end", intruder)[:, keep]
    end = np.where(np.isfinite(end), end, duration)
    return paired.event_times(passage, end)


def logrank_arms(first, second, intruder, event, duration, stratified):
    """The log-rank p of ``event`` for ``intruder``, ``first`` against ``second``, and the event counts.

    ``stratified``: the two arms share each seed's bed, so a seed is a
    stratum, and only the seeds complete in both count.
    """
    masks = (first.complete & second.complete,) * 2 if stratified else (first.complete, second.complete)
    t1, o1 = survival_data(first, intruder, event, duration, masks[0])
    t2, o2 = survival_data(second, intruder, event, duration, masks[1])
    counts = (int(o1.sum()), int(t1.size), int(o2.sum()), int(t2.size))
    if not (t1.size and t2.size):
        return np.nan, counts
    strata = None
    if stratified:
        # event_times flattens [gamma, seed] row by row: the seed index repeats once per Gamma
        seeds = np.flatnonzero(masks[0])
        strata = np.r_[np.tile(seeds, len(first.gammas)), np.tile(seeds, len(second.gammas))]
    _, p = paired.logrank(np.r_[t1, t2], np.r_[o1, o2], np.r_[np.zeros(t1.size), np.ones(t2.size)], strata=strata)
    return p, counts


def title(what, why):
    """A figure's title, headed INTERIM with ``why`` while it has any."""
    import textwrap
    what = textwrap.fill(what, TITLE_WIDTH)
    if not why:
        return what
    return "INTERIM: %s\n%s" % (what, textwrap.fill("(%s)" % "; ".join(why), TITLE_WIDTH))


def save_png(fig, path, fig_title):
    """Write ``fig`` as a PNG at ``path`` as the project's figures are written, close it, and return the path.

    No software version in the file (the bytes depend on the data alone);
    the title in its text chunk too, so that whether a figure is INTERIM can
    be read without its pixels.
    """
    import matplotlib.pyplot as plt
    fig.savefig(path, format="png", metadata={"Software": None, "Title": fig_title})
    plt.close(fig)
    return path


def draw_survival(arms, duration, fig_title, colours):
    """Kaplan-Meier curves of the time to tilt and to topple, a row per intruder, a curve per arm.

    Parameters
    ----------
    arms : list of Arm
    duration : float
        T (s): where the curves end and the runs without an event are censored.
    fig_title : str
        From :func:`title`.
    colours : list of str
        One per arm.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from sinktilt.plots import data, style
    from sinktilt.plots.survival import step_curve
    with style.style():
        fig, axes = style.subplots(len(INTRUDERS), len(EVENTS), figsize=(8.6, 6.4), sharex=True, sharey=True,
                                   squeeze=False, layout="constrained")
        for r, intruder in enumerate(INTRUDERS):
            for c, (event, what, deg) in enumerate(EVENTS):
                ax = axes[r, c]
                counts = []
                for arm, colour in zip(arms, colours):
                    t, o = survival_data(arm, intruder, event, duration)
                    counts.append("%s %d/%d" % (arm.name, o.sum(), t.size))
                    if not t.size:
                        continue
                    x, y = step_curve(t, o, duration)
                    ax.step(x, y, where="post", color=colour, lw=1.5, label=arm.name)
                    censored = t[o == 0]
                    if censored.size:
                        ax.plot(censored, y[np.searchsorted(x, censored, side="right") - 1], "|", color=colour,
                                ms=8, mew=1.3, clip_on=False)
                ax.set_title("%s, time to %s (R past %g°)\npast it: %s" % (INTRUDER_NAMES[intruder], what, deg,
                                                                          ", ".join(counts)), fontsize=8)
                ax.set_xlim(0.0, duration * 1.02)
                ax.set_ylim(-0.03, 1.03)
                if r == len(INTRUDERS) - 1:
                    ax.set_xlabel(data.axis_label("time since the shaking started", "s"))
        # one label for both rows: two would overlap between them
        fig.supylabel(data.axis_label("S(t): fraction of runs not yet past the threshold", "1"), fontsize=9)
        if axes[0, 0].get_legend_handles_labels()[0]:
            axes[0, 0].legend(fontsize=7.5, loc="lower left")
        fig.suptitle(fig_title, fontsize=9)
    return fig


def draw_seed_values(arms, x, xlabel, fig_title, colours, measure="max_rotation", ylabel="R, largest rotation"):
    """Each arm's seed values of ``measure`` (mean over the Gamma) per intruder, against the arms' ``x``.

    A point per complete seed (jittered sideways), the arm's median as a
    bar, the tilt and topple thresholds as lines.
    """
    from sinktilt.plots import data, style
    with style.style():
        fig, axes = style.subplots(1, len(INTRUDERS), figsize=(8.0, 3.8), sharey=True, squeeze=False,
                                   layout="constrained")
        rng = np.random.default_rng(0)
        for ax, intruder in zip(axes[0], INTRUDERS):
            for k, (arm, colour) in enumerate(zip(arms, colours)):
                v = arm.seed_measure(measure, intruder)
                v = v[np.isfinite(v)]
                xs = np.full(v.size, x[k]) + rng.uniform(-0.06, 0.06, v.size) * (max(x) - min(x) or 1.0)
                ax.plot(xs, v, "o", color=colour, ms=4, alpha=0.8)
                if v.size:
                    half = 0.09 * (max(x) - min(x) or 1.0)
                    ax.plot([x[k] - half, x[k] + half], [np.median(v)] * 2, "-", color="k", lw=1.6)
            for level in (TILT_DEG, TOPPLE_DEG):
                ax.axhline(level, color="0.6", lw=0.8, ls=":")
            ax.set_xticks(list(x))
            ax.set_xticklabels([a.name for a in arms], fontsize=8)
            ax.set_xlabel(xlabel)
            ax.set_title(INTRUDER_NAMES[intruder], fontsize=9)
        axes[0, 0].set_ylabel(data.axis_label("%s, seed mean over Γ" % ylabel, "deg"))
        fig.suptitle(fig_title, fontsize=9)
    return fig


# ------------------------------------------------------------------------------------------------ the command
def main(argv, doc, study, design, claims, write_figures, shared_sources):
    """The claims scripts' command line: the claims (and ``--figures``), ``--runs-for-seeds`` or ``--copy-shared``.

    Parameters
    ----------
    argv : list of str or None
    doc : str
        The script's docstring (its first line describes the command).
    study : str
        The campaign's folder, the default of the positional argument.
    design : callable
        () -> the script's :class:`Design`.
    claims : callable
        (summary or None, design, why it is missing, watchdog stops) -> the text.
    write_figures : callable
        (folder, summary, design, watchdog stops) -> the paths written.
    shared_sources : sequence of str
        The studies the campaign shares runs with (``--sources`` by default):
        where ``--copy-shared`` takes runs from, and whose journals say which
        shared runs the watchdog stopped.

    Returns
    -------
    int
        0; a bad argument ends the command with argparse's message and status 2.
    """
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("study", nargs="?", default=study)
    what = parser.add_mutually_exclusive_group()
    what.add_argument("--runs-for-seeds", metavar="SEEDS",
                      help="print the ids still to run of these seeds (e.g. 1,2), every arm")
    what.add_argument("--copy-shared", action="store_true",
                      help="copy in the run files of this campaign's runs that the --sources hold")
    what.add_argument("--figures", metavar="DIR", help="also write the campaign's figures into DIR")
    parser.add_argument("--sources", nargs="+", metavar="STUDY", default=list(shared_sources),
                        help="the studies it shares runs with (default: %s)"
                        % ", ".join(rel(s) for s in shared_sources))
    args = parser.parse_args(argv)
    if os.path.exists(args.study) and not os.path.isdir(args.study):
        parser.error("study: %s is a file, not a study folder" % args.study)
    for source in args.sources:
        if not os.path.isdir(source):
            parser.error("--sources: %s is not a study folder" % source)
    if args.figures and os.path.exists(args.figures) and not os.path.isdir(args.figures):
        parser.error("--figures: %s is a file, not a folder" % args.figures)
    d = design()
    stopped = watchdog_stops([args.study] + list(args.sources))
    if args.runs_for_seeds is not None:
        try:
            seeds = [int(s) for s in args.runs_for_seeds.split(",")]
        except ValueError:
            parser.error("--runs-for-seeds: comma-separated seed numbers, e.g. 1,2 (not %r)" % args.runs_for_seeds)
        unknown = sorted(set(seeds) - set(d.seeds))
        if unknown:
            parser.error("--runs-for-seeds: seed %s not in the design (seeds %s)"
                         % (", ".join(map(str, unknown)), ", ".join(map(str, d.seeds))))
        left = sorted(i for i in stopped if i in set(r.run_id for r in d.records if r.params["seed"] in seeds))
        if left:
            sys.stderr.write("left out: %d runs the watchdog stopped (not rerun, as pre-registered): %s\n"
                             % (len(left), ", ".join(left)))
        print(",".join(d.part_run_ids(args.study, seeds, stopped=stopped)))
        return 0
    if args.copy_shared:
        shared = d.shared_runs(args.study, args.sources)
        for path in copy_shared(args.study, shared):
            print("copied %s" % rel(path))
        print("%d shared runs copied from %s" % (len(shared), ", ".join(rel(s) for s in args.sources)))
        return 0
    summary, why = load_summary(args.study)
    sys.stdout.write(claims(summary, d, why, stopped))
    if args.figures:
        for path in write_figures(args.figures, summary, d, stopped):
            sys.stdout.write("figure: %s\n" % rel(path))
    return 0
