"""The friction-yield campaign's tests and numbers (issue 26, test 5; ``validation/friction-yield/hypotheses.md``).

::

    .venv/bin/python validation/friction_yield_claims.py [validation/friction-yield] [--figures DIR]
    .venv/bin/python validation/friction_yield_claims.py --runs-for-seeds 1,2
    .venv/bin/python validation/friction_yield_claims.py --copy-shared [--sources STUDY ...]

The first form prints every number the pre-registration names, from the
campaign's ``summary.nc``: per arm (the control, the intruder's friction
mu_i 0.1 and 0.5, the bed's friction 0.5) the seed values of R (the
largest rotation, raw), of the immersion and of the depth; family A (F1,
the intruder's friction turns the No-ring; F2, the bed's friction holds it
straighter), family B (F1 and F2 at Gamma 0.75 alone and at Gamma 0.5
alone) and family C (F3, F4, F5n, F5r, F6n, F6r, F7), each under Holm; the
secondary tests; the counts; the experiment's criterion per arm; and what
the result decides.  Whatever part of the campaign is there is analysed;
while any design run has no final outcome (analysed, or stopped by the
model's watchdog), every test is headed INTERIM (descriptive).  ``--figures DIR`` writes the Kaplan-Meier
curves per intruder and arm (``fig_friction_yield_survival.png``) and the
seed values per arm (``fig_friction_yield_rotation.png``).

The second form prints the ids of a part's runs still to do (every arm of
those seeds, so that no arm is seen ahead of the others), comma-separated
for ``run.py sweep --runs``.  The third copies into the campaign the run
files of its runs that another study already holds (the control arm is
size-ratio's D/d = 10 arm, and its seeds 1-9 at T = 10 s are run-length's
own runs; the run id is the parameters' hash).

Which arms pair: the control and the two mu_i arms shake the same bed per
seed (``intruder_friction`` is not a bed parameter), so their comparisons
are paired by seed, and their yes/no outcomes by (seed, Gamma); the bed
arm deposits its own beds, so its comparison with the control is unpaired.

Where hypotheses.md leaves a point open, the script takes a reading and
says so in a comment "not fixed by the pre-registration".
"""

import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import arm_claims as C  # noqa: E402
from arm_claims import Test, f  # noqa: E402
from sinktilt.analysis import paired  # noqa: E402
from sinktilt.analysis.arms import same_value  # noqa: E402

SWEEP = os.path.join(HERE, "friction-yield.toml")
STUDY = os.path.join(HERE, "friction-yield")
#: where the shared runs come from (hypotheses.md, "The control arm")
SHARED_SOURCES = (os.path.join(HERE, "size-ratio"), os.path.join(HERE, "run-length"))
#: the parameters that tell the arms apart
ARM_PARAMETERS = ("friction", "intruder_friction")
#: the arms by (friction, intruder_friction), in the order the script prints them (hypotheses.md, "The arms")
ARM_NAMES = (((0.3, -1.0), "control"), ((0.3, 0.1), "mu_i 0.1"), ((0.3, 0.5), "mu_i 0.5"), ((0.5, 0.3), "bed 0.5"))
#: the pre-registered design: 11 seeds per arm
DESIGN_SEEDS = 11
#: the issue's one Gamma (hypotheses.md, "One Gamma or two"): family B takes it first
ISSUE_GAMMA = 0.75
#: the experiment's picture: the No-ring upright in at least this many of the 11 seeds at each Gamma
CRITERION_UPRIGHT = 10
#: one colour per arm: the control grey, the intruder's friction light to dark blue, the bed's red (RdBu)
COLOURS = ("#636363", "#92c5de", "#2166ac", "#d6604d")
#: what a test's detail says when its verdict does not follow from its p alone
WHATEVER_THE_P = "refuted whatever the p"
NOT_TESTABLE = "not testable"


def design(sweep_path=SWEEP):
    """The campaign's :class:`arm_claims.Design`, each arm named (``names``, in the sweep's order).

    Raises
    ------
    ValueError
        If the sweep's arms are not the four of hypotheses.md: an arm is
        never guessed.
    """
    d = C.Design(sweep_path, ARM_PARAMETERS)
    d.names = []
    for a in d.arms:
        named = [name for values, name in ARM_NAMES
                 if all(bool(same_value(a[p], v)[0]) for p, v in zip(ARM_PARAMETERS, values))]
        if not named:
            raise ValueError("%s: an arm %s that hypotheses.md does not have (%s)"
                             % (sweep_path, a, ", ".join(name for _, name in ARM_NAMES)))
        d.names.append(named[0])
    if sorted(d.names) != sorted(name for _, name in ARM_NAMES):
        raise ValueError("%s: arms %s, not hypotheses.md's %s" % (sweep_path, d.names, [n for _, n in ARM_NAMES]))
    C.check_seeds(d, DESIGN_SEEDS)
    return d


def build_arms(summary, d):
    """The arms as :class:`sinktilt.analysis.arms.Arm` s: control, mu_i 0.1, mu_i 0.5, bed 0.5 (that order)."""
    where = dict(zip(d.names, d.arms))
    return [d.arm(summary, name, where[name]) for _, name in ARM_NAMES]


def _mm(values):
    return 1e3 * np.asarray(values, float)


def _medians(arms, values, fmt="%.1f"):
    return ", ".join("%s %s" % (a.name, f(np.nanmedian(v) if np.isfinite(v).any() else np.nan, fmt))
                     for a, v in zip(arms, values))


# ------------------------------------------------------------------------------------------------ the tests
def intruder_friction_test(label, claim, low, high, values, alternative, unit="deg"):
    """A paired exact Wilcoxon of ``values(high) - values(low)`` over the seeds complete in both mu_i arms.

    Parameters
    ----------
    label, claim : str
        The test's name in hypotheses.md (``"F1"``) and what it says.
    low, high : Arm
        The mu_i 0.1 and mu_i 0.5 arms (the same beds: paired by seed position).
    values : callable
        Arm -> one value per design seed (NaN where the seed does not count).
    alternative : {'greater', 'two-sided'}
        'greater': mu_i 0.5's values exceed mu_i 0.1's.
    unit : str

    Returns
    -------
    Test
        Its detail holds the paired median and Hodges-Lehmann difference
        and, for a one-sided test, the two-sided p beside it, so that an
        effect the other way is seen.
    """
    first, second = values(high), values(low)
    res = paired.wilcoxon_seeds(first, second, alternative)
    sided = "one-sided" if alternative != "two-sided" else "two-sided"
    name = "%s: %s, %s - %s (%s exact Wilcoxon, paired by seed)" % (label, claim, high.name, low.name, sided)
    detail = C.wilcoxon_detail(res, unit)
    if alternative != "two-sided":
        detail += "; two-sided p = %s (secondary)" % paired.format_p(paired.wilcoxon_seeds(first, second, "two-sided").pvalue)
    detail += "; medians %s %s" % (_medians([high, low], [first, second]), unit)
    return Test(name, res.pvalue, detail)


def bed_friction_test(label, claim, control, bed, values, alternative, unit="deg"):
    """An unpaired exact Mann-Whitney of ``values(bed)`` against ``values(control)`` (other beds).

    ``alternative`` 'less': the bed arm's values are the smaller.  The
    detail holds the Hodges-Lehmann shift (bed minus control) with its
    two-sided interval and, for a one-sided test, the two-sided p.
    """
    first, second = values(bed), values(control)
    res = paired.mann_whitney(first, second, alternative)
    sided = "one-sided" if alternative != "two-sided" else "two-sided"
    name = "%s: %s, %s vs %s (%s exact Mann-Whitney, unpaired)" % (label, claim, bed.name, control.name, sided)
    detail = C.mann_whitney_detail(res, bed.name, control.name, unit)
    if alternative != "two-sided":
        detail += "; two-sided p = %s (secondary)" % paired.format_p(paired.mann_whitney(first, second, "two-sided").pvalue)
    detail += "; medians %s %s" % (_medians([bed, control], [first, second]), unit)
    return Test(name, res.pvalue, detail)


def _seed_r(intruder):
    return lambda arm: arm.seed_measure("max_rotation", intruder)


def _gamma_r(intruder, gamma):
    # the complete seeds' runs at that Gamma (not fixed by the pre-registration, which says "on the values at
    # Gamma = 0.75 alone, and at Gamma = 0.5 alone": the same beds as family A, one run each)
    return lambda arm: arm.at_gamma(arm.runs("max_rotation", intruder), gamma)


def f1(arms, values=_seed_r("noring"), where=""):
    control, low, high, bed = arms
    return intruder_friction_test("F1" + where, "a more frictional intruder turns more, No-ring R", low, high,
                                  values, "greater")


def f2(arms, values=_seed_r("noring"), where=""):
    control, low, high, bed = arms
    return bed_friction_test("F2" + where, "a bed of higher friction holds the No-ring straighter, R", control, bed,
                             values, "less")


def family_a(arms):
    """F1 and F2 (hypotheses.md, family A) on the seed values, unadjusted: a list of :class:`arm_claims.Test`."""
    return [f1(arms), f2(arms)]


def family_b(arms, gammas):
    """F1 and F2 on the values at the issue's one Gamma (0.75) alone, then at the other alone (family B)."""
    tests = []
    for gamma in sorted(gammas, key=lambda g: (not np.isclose(g, ISSUE_GAMMA), g)):
        where = " at Gamma %g alone" % gamma
        tests.append(f1(arms, _gamma_r("noring", gamma), where))
        tests.append(f2(arms, _gamma_r("noring", gamma), where))
    return tests


def family_c(arms):
    """F3, F4, F5n, F5r, F6n, F6r and F7 (hypotheses.md, family C), unadjusted."""
    control, low, high, bed = arms
    tests = [intruder_friction_test("F3", "the intruder's friction changes the Ring's R", low, high,
                                    _seed_r("ring"), "two-sided"),
             bed_friction_test("F4", "the bed's friction changes the Ring's R", control, bed, _seed_r("ring"),
                               "two-sided")]
    immersion = {i: (lambda arm, i=i: _mm(arm.seed_measure("final_immersion", i))) for i in C.INTRUDERS}
    for intruder, label in (("noring", "F5n"), ("ring", "F5r")):
        tests.append(intruder_friction_test(label, "the intruder's friction changes the %s's immersion"
                                            % C.INTRUDER_NAMES[intruder], low, high, immersion[intruder],
                                            "two-sided", "mm"))
    for intruder, label in (("noring", "F6n"), ("ring", "F6r")):
        tests.append(bed_friction_test(label, "the bed's friction changes the %s's immersion"
                                       % C.INTRUDER_NAMES[intruder], control, bed, immersion[intruder],
                                       "two-sided", "mm"))
    tests.append(f7(low, high))
    return tests


def f7(low, high):
    """F7: the No-ring upright (R < 10 deg) more often at mu_i 0.1 than at 0.5, exact McNemar over (seed, Gamma).

    The pairs are the (seed, Gamma) runs of the seeds complete in both
    arms (22 on all 11 seeds).  hypotheses.md: refuted if p >= 0.05 or if
    the discordant pairs favour mu_i 0.5, not testable with no discordant
    pair; the detail says which, for :func:`_verdict`.
    """
    # the seeds complete in both arms, both Gamma each (not fixed by the pre-registration, which says "over the
    # 22 (seed, Gamma) pairs": the seeds that count in both, as for F1)
    keep = low.complete & high.complete
    first = C.upright(low.runs("max_rotation", "noring")[:, keep])
    second = C.upright(high.runs("max_rotation", "noring")[:, keep])
    res = paired.mcnemar_pairs(first, second)
    name = ("F7: the No-ring is upright (R < %g deg) more often at %s than at %s (exact McNemar, two-sided, "
            "paired by seed and Gamma)" % (C.TILT_DEG, low.name, high.name))
    detail = C.mcnemar_detail(res, low.name, high.name, "upright")
    if not (res.first_only + res.second_only):
        detail += "; no discordant pair: %s, reported so" % NOT_TESTABLE
    elif res.second_only > res.first_only:
        detail += "; the discordant pairs favour %s: %s" % (high.name, WHATEVER_THE_P)
    return Test(name, res.pvalue, detail)


#: the tests hypotheses.md gives a refutation rule (family B's by reference to F1 and F2); F3-F6 have none
REFUTABLE = ("F1", "F2", "F7")


def _verdict(test, q, interim):
    text = C.verdict(q, interim, DESIGN_SEEDS, refutable=test.name.startswith(REFUTABLE))
    if interim:
        return text
    if NOT_TESTABLE in test.detail:
        return "not testable (no discordant pair)"
    if WHATEVER_THE_P in test.detail:
        return "refuted (the discordant pairs favour mu_i 0.5)"
    return text


def secondary(arms, gammas, duration):
    """The secondary tests (hypotheses.md), unadjusted: a list of :class:`arm_claims.Test`."""
    control, low, high, bed = arms
    tests = []
    trend = (low, control, high)
    for intruder in C.INTRUDERS:
        # the seed a block, the arms as columns in the predicted increasing order; a seed missing from any
        # of the three arms drops out (page_trend keeps complete blocks only)
        table = np.column_stack([a.seed_measure("max_rotation", intruder) for a in trend])
        res = paired.page_trend(table)
        tests.append(Test("Page's trend of the %s's R, %s (one-sided, the seed a block)" % (
            C.INTRUDER_NAMES[intruder], " < ".join(a.name for a in trend)), res.pvalue,
            "%d seeds complete in all three arms, L = %s; medians %s deg" % (
                res.blocks, f(res.statistic, "%g"), _medians(trend, table.T))))
    for a in arms:
        res = paired.wilcoxon_seeds(a.seed_measure("max_rotation", "ring"), a.seed_measure("max_rotation", "noring"),
                                    "greater")
        tests.append(Test("the foundation's contrast in %s: Ring > No-ring (one-sided exact Wilcoxon, paired by "
                          "seed)" % a.name, res.pvalue, C.wilcoxon_detail(res)))
    for a in arms:
        # the arm's complete seeds, both Gamma each (not fixed by the pre-registration, which says "over the 22
        # (seed, Gamma) pairs": the seeds that count in the arm)
        ring = C.toppled(a.runs("max_rotation", "ring")[:, a.complete])
        noring = C.toppled(a.runs("max_rotation", "noring")[:, a.complete])
        res = paired.mcnemar_pairs(ring, noring)
        tests.append(Test("toppled in %s, Ring vs No-ring (exact McNemar, two-sided, paired by seed and Gamma)"
                          % a.name, res.pvalue, C.mcnemar_detail(res, "Ring", "No-ring", "toppled")))
    for gamma in gammas:
        values = [C.bed_slip(a, gamma) for a in (bed, control)]
        res = paired.mann_whitney(values[0], values[1], "two-sided")
        tests.append(Test("the bed's surface slip ratio at Gamma %g, %s vs %s (two-sided exact Mann-Whitney, "
                          "unpaired)" % (gamma, bed.name, control.name), res.pvalue,
                          "%s; medians %s" % (C.mann_whitney_detail(res, bed.name, control.name, unit="", fmt="%+.3f"),
                                              _medians((bed, control), values, "%.3f"))))
    # the two comparisons of F1 and F2, two-sided, both Gamma pooled (not fixed by the pre-registration, which
    # names the test, "Fisher's exact test on runs", but no pair of arms)
    for first, second in ((high, low), (bed, control)):
        for intruder in C.INTRUDERS:
            for what, outcome in (("upright", C.upright), ("toppled", C.toppled)):
                # every analysed run, complete seed or not (not fixed by the pre-registration, which says "on
                # runs": these count runs, as the counts do)
                res = paired.fisher(outcome(first.runs("max_rotation", intruder)),
                                    outcome(second.runs("max_rotation", intruder)), "two-sided")
                tests.append(Test("%s %s, %s vs %s: Fisher on runs (runs, not seeds)" % (
                    C.INTRUDER_NAMES[intruder], what, first.name, second.name), res.pvalue,
                    "%d of %d vs %d of %d runs" % (res.yes_first, res.n_first, res.yes_second, res.n_second)))
    for first, second, stratified, how in ((high, low, True, "stratified by seed (the same beds)"),
                                           (bed, control, False, "unstratified (the arms share no bed)")):
        for intruder in C.INTRUDERS:
            for event, what, deg in C.EVENTS:
                p, (e1, n1, e2, n2) = C.logrank_arms(first, second, intruder, event, duration, stratified)
                tests.append(Test("%s time to %s (R past %g deg), %s vs %s: log-rank, %s, censored at T" % (
                    C.INTRUDER_NAMES[intruder], what, deg, first.name, second.name, how), p,
                    "events %d of %d vs %d of %d runs" % (e1, n1, e2, n2)))
    return tests


# ------------------------------------------------------------------------------------------------ the text
def decision(arms, q_f1, q_f2, criterion_low, interim):
    """What the result decides (hypotheses.md), as text lines.

    Parameters
    ----------
    arms : list of Arm
        From :func:`build_arms` (the estimates F1 and F2 report are read from them).
    q_f1, q_f2 : float
        Family A's Holm p of F1 and F2.
    criterion_low : str
        The experiment's criterion in the mu_i 0.1 arm: "met", "refuted" or "open ...".
    interim : bool
    """
    control, low, high, bed = arms
    head = "what the result decides: "
    if interim:
        return [head + "INTERIM (nothing is decided before every run of the %d seeds has a final outcome)"
                % DESIGN_SEEDS]
    noring = _seed_r("noring")
    lines = []
    if q_f1 < C.ALPHA:
        res = paired.wilcoxon_seeds(noring(high), noring(low), "two-sided")
        line = ("F1 supported: the intruder's grip on the grains turns it, the No-ring by a Hodges-Lehmann %s deg "
                "(%s - %s); the criterion at %s: %s" % (f(res.hodges_lehmann, "%+.1f"), high.name, low.name,
                                                        low.name, criterion_low))
        if criterion_low == "met":
            line += ("; the next question is what friction the experiment's printed cylinder has on polystyrene "
                     "beads, which this campaign does not measure")
        lines.append(head + line)
    if q_f2 < C.ALPHA:
        res = paired.mann_whitney(noring(bed), noring(control), "two-sided")
        lines.append(head + "F2 supported: a stronger bed at the same Gamma holds the flat body straighter, the "
                     "No-ring by a Hodges-Lehmann shift %s deg (%s - %s); whether by yield or by less fluidization "
                     "is not separated: the surface slip and the immersion (F6) are read beside it"
                     % (f(res.shift, "%+.1f"), bed.name, control.name))
    if not lines:
        lines.append(head + "F1 and F2 refuted: neither friction, over 0.1-0.5 for the intruder and 0.3-0.5 for the "
                     "bed, changes the No-ring's rotation by the effect looked for (10 deg, at power 0.8 for each)")
    return lines


def claims(summary, d, why_missing="", stopped=None):
    """Every number of the pre-registration as text.

    Parameters
    ----------
    summary : xarray.Dataset or None
        The campaign's ``summary.nc`` (None: nothing analysed yet).
    d : Design
        From :func:`design`.
    why_missing : str
        Why there is no summary (from :func:`arm_claims.load_summary`).
    stopped : dict, optional
        The runs the watchdog stopped (:func:`arm_claims.watchdog_stops`).

    Returns
    -------
    str
    """
    arms = build_arms(summary, d)
    why = C.interim_reasons(arms, d, stopped or {})
    interim = bool(why)
    verdicts = lambda t, q: _verdict(t, q, interim)  # noqa: E731
    lines = C.claims_head("friction-yield (issue 26, test 5)", d, arms, summary, why_missing, why)
    lines += C.not_analysed_lines(arms, d, stopped)
    text, adjusted_a = C.holm_lines("family A", family_a(arms), verdicts)
    lines += text
    text, _ = C.holm_lines("family B, the issue's one Gamma (%g) and the other" % ISSUE_GAMMA,
                           family_b(arms, d.gammas), verdicts)
    lines += text
    text, _ = C.holm_lines("family C", family_c(arms), verdicts)
    lines += text
    lines += C.secondary_lines("the secondary tests", secondary(arms, d.gammas, d.duration))
    lines += C.count_lines(arms, d.gammas)
    lines.append("the experiment's picture: the No-ring upright (R < %g deg) in at least %d of %d seeds at each "
                 "Gamma; refuted in an arm if %d or more pass %g deg at either" % (
                     C.TILT_DEG, CRITERION_UPRIGHT, DESIGN_SEEDS, DESIGN_SEEDS - CRITERION_UPRIGHT + 1, C.TILT_DEG))
    states = {}
    for a in arms:
        states[a.name], line = C.criterion_state(a, CRITERION_UPRIGHT, DESIGN_SEEDS, d.gammas, final=not interim)
        lines.append(line)
    lines += decision(arms, adjusted_a[0], adjusted_a[1], states[arms[1].name], interim)
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------------ figures
def write_figures(out_dir, summary, d, stopped=None):
    """The two figures of the campaign into ``out_dir``; the paths written."""
    arms = build_arms(summary, d)
    return C.write_campaign_figures(out_dir, "friction-yield", arms, d, C.interim_reasons(arms, d, stopped or {}),
                                    range(len(arms)), "arm (the friction changed)", COLOURS, "arm")


# ------------------------------------------------------------------------------------------------ the command
def main(argv=None):
    return C.main(argv, __doc__, STUDY, design, claims, write_figures, SHARED_SOURCES)


if __name__ == "__main__":
    sys.exit(main())
