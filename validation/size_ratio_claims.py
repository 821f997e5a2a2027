"""The size-ratio campaign's tests and numbers (issue 26, test 4; ``validation/size-ratio/hypotheses.md``).

::

    .venv/bin/python validation/size_ratio_claims.py [validation/size-ratio] [--figures DIR]
    .venv/bin/python validation/size_ratio_claims.py --runs-for-seeds 1,2
    .venv/bin/python validation/size_ratio_claims.py --copy-shared [--sources STUDY ...]

The first form prints every number the pre-registration names, from the
campaign's ``summary.nc``: per arm (D/d 10, 14, 20) the seed values of R
(the largest rotation, raw) and of the immersion; family A (D1, the
No-ring's trend in D/d; D2, the foundation at D/d 20) and family B (D1 per
Gamma, D3, D4n, D4r, D5), each under Holm; the secondary tests; the counts;
the log-rank tests; and the experiment's criterion per arm.  Whatever part
of the campaign is there is analysed; while any design run has no final
outcome (analysed, or stopped by the model's watchdog), every test is
headed INTERIM (descriptive).
``--figures DIR`` writes the Kaplan-Meier curves per intruder and arm
(``fig_size_ratio_survival.png``) and the seed values against D/d
(``fig_size_ratio_rotation.png``).

The second form prints the ids of a part's runs still to do (every arm of
those seeds, so that no arm is seen ahead of the others), comma-separated
for ``run.py sweep --runs``.  The third copies into the campaign the run
files of its runs that another study already holds (the D/d = 10 arm is
friction-yield's control arm, and its seeds 1-9 at T = 10 s are
run-length's own runs; the run id is the parameters' hash).

Where hypotheses.md leaves a point open, the script takes a reading and
says so in a comment "not fixed by the pre-registration".
"""

import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import arm_claims as C  # noqa: E402
from arm_claims import Test, f  # noqa: E402
from sinktilt.analysis import paired  # noqa: E402

SWEEP = os.path.join(HERE, "size-ratio.toml")
STUDY = os.path.join(HERE, "size-ratio")
#: where the shared runs come from (hypotheses.md, "Shared runs")
RUN_LENGTH = os.path.join(HERE, "run-length")
SHARED_SOURCES = (RUN_LENGTH, os.path.join(HERE, "friction-yield"))
#: the parameter that tells the arms apart
ARM_PARAMETERS = ("grain_diameter",)
#: the pre-registered design: 10 seeds per arm
DESIGN_SEEDS = 10
#: the experiment's picture: the No-ring upright in at least this many of the 10 seeds at each Gamma
CRITERION_UPRIGHT = 9
#: one colour per arm, D/d 10, 14, 20 (ColorBrewer's YlGnBu, dark for the finest bed)
COLOURS = ("#7fcdbb", "#1d91c0", "#0c2c84")
PERMUTATIONS = dict(n_resamples=100000, rng=26)


def design(sweep_path=SWEEP):
    """The campaign's :class:`arm_claims.Design`, with each arm's D/d (``ratios``) in the sweep's order."""
    d = C.Design(sweep_path, ARM_PARAMETERS)
    diameters = set(float(r.params["intruder_diameter"]) for r in d.records)
    if len(diameters) != 1:
        raise ValueError("%s: %d intruder diameters; D/d needs one" % (sweep_path, len(diameters)))
    body = diameters.pop()
    d.ratios = [int(round(body / a["grain_diameter"])) for a in d.arms]
    C.check_seeds(d, DESIGN_SEEDS)
    return d


def build_arms(summary, d):
    """The arms as :class:`sinktilt.analysis.arms.Arm` s, named "D/d = N", in the order of D/d."""
    order = np.argsort(d.ratios)
    return [d.arm(summary, "D/d = %d" % d.ratios[k], d.arms[k]) for k in order]


def _trend(arms, values, alternative, name):
    res = paired.ordered_trend(values, alternative, **PERMUTATIONS)
    return Test(name, res.pvalue, C.trend_detail(res, [a.name for a in arms])), res


def family_a(arms):
    """D1 and D2 (hypotheses.md, family A), unadjusted: a list of :class:`arm_claims.Test`."""
    noring = [a.seed_measure("max_rotation", "noring") for a in arms]
    d1, _ = _trend(arms, noring, "less", "D1 the No-ring's R falls with D/d (one-sided trend, tau < 0)")
    finest = arms[-1]
    res = paired.wilcoxon_seeds(finest.seed_measure("max_rotation", "ring"), noring[-1], "greater")
    d2 = Test("D2 the Ring turns further than the No-ring at %s (one-sided exact Wilcoxon, paired by seed)"
              % finest.name, res.pvalue, C.wilcoxon_detail(res))
    return [d1, d2]


def d1_estimates(arms, ratios):
    """The estimates D1 reports either way, as text lines: medians, the Hodges-Lehmann shift, the Theil-Sen slope."""
    noring = [a.seed_measure("max_rotation", "noring") for a in arms]
    lines = ["  D1 estimates (reported either way):"]
    for a, v in zip(arms, noring):
        lines.append("    %s No-ring R: %s" % (a.name, C.median_line(v)))
    shift = paired.mann_whitney(noring[-1], noring[0], "two-sided")
    lines.append("    Hodges-Lehmann shift %s minus %s: %s deg (median of %d pairwise differences)"
                 % (arms[-1].name, arms[0].name, f(shift.shift, "%+.1f"), shift.n_first * shift.n_second))
    x = np.concatenate([np.full(len(v), math.log2(r)) for v, r in zip(noring, sorted(ratios))])
    ts = paired.theil_sen(x, np.concatenate(noring))
    lines.append("    Theil-Sen slope on log2(D/d): %s deg per doubling, 95 %% interval (%s, %s), %d seeds"
                 % (f(ts.slope, "%+.1f"), f(ts.low, "%+.1f"), f(ts.high, "%+.1f"), ts.n))
    return lines


def family_b(arms, gammas):
    """D1 at each Gamma, D3, D4n, D4r and D5 (hypotheses.md, family B), unadjusted."""
    tests = []
    for gamma in gammas:
        # the complete seeds' runs at that Gamma (not fixed by the pre-registration, which says "at
        # Gamma 0.5 and at Gamma 0.75 alone": the same beds as D1, one run each)
        values = [a.at_gamma(a.runs("max_rotation", "noring"), gamma) for a in arms]
        tests.append(_trend(arms, values, "less", "D1 at Gamma %g alone: the No-ring's R falls with D/d "
                            "(one-sided trend)" % gamma)[0])
    tests.append(_trend(arms, [a.seed_measure("max_rotation", "ring") for a in arms], "two-sided",
                        "D3 D/d changes the Ring's R (two-sided trend)")[0])
    for intruder, label in (("noring", "D4n"), ("ring", "D4r")):
        values = [1e3 * a.seed_measure("final_immersion", intruder) for a in arms]
        test, res = _trend(arms, values, "two-sided", "%s D/d changes the %s's immersion (two-sided trend)"
                           % (label, C.INTRUDER_NAMES[intruder]))
        tests.append(Test(test.name, test.pvalue, test.detail + "; medians %s mm" % ", ".join(
            f(np.nanmedian(v) if np.isfinite(v).any() else np.nan) for v in values)))
    tests.append(d5(arms[-1]))
    return tests


def d5(finest):
    """D5: toppled, Ring against No-ring, over the finest arm's (seed, Gamma) pairs of complete seeds (McNemar)."""
    keep = finest.complete
    ring = C.toppled(finest.runs("max_rotation", "ring")[:, keep])
    noring = C.toppled(finest.runs("max_rotation", "noring")[:, keep])
    res = paired.mcnemar_pairs(ring, noring)
    name = "D5 the Ring topples more often than the No-ring at %s (exact McNemar, two-sided)" % finest.name
    detail = C.mcnemar_detail(res, "Ring", "No-ring", "toppled")
    if res.second_only > res.first_only:
        # hypotheses.md: refuted if the discordant pairs favour the No-ring, whatever the p
        detail += "; the discordant pairs favour the No-ring: refuted whatever the p"
    return Test(name, res.pvalue, detail)


def secondary(arms, gammas, duration):
    """The secondary tests (hypotheses.md), unadjusted."""
    tests = []
    noring = [a.seed_measure("max_rotation", "noring") for a in arms]
    for k in (1, 2):
        res = paired.mann_whitney(noring[k], noring[0], "less")
        tests.append(Test("No-ring R, %s < %s (one-sided exact Mann-Whitney)" % (arms[k].name, arms[0].name),
                          res.pvalue, C.mann_whitney_detail(res, arms[k].name, arms[0].name)))
    contrasts = [a.seed_measure("max_rotation", "ring") - a.seed_measure("max_rotation", "noring") for a in arms]
    for a in arms[:2]:
        res = paired.wilcoxon_seeds(a.seed_measure("max_rotation", "ring"), a.seed_measure("max_rotation", "noring"),
                                    "greater")
        tests.append(Test("the foundation's contrast at %s: Ring > No-ring (one-sided exact Wilcoxon)" % a.name,
                          res.pvalue, C.wilcoxon_detail(res)))
    tests.append(_trend(arms, contrasts, "two-sided", "the foundation's contrast R(Ring) - R(No-ring) across D/d "
                        "(two-sided trend)")[0])
    for gamma in gammas:
        values = [C.bed_slip(a, gamma) for a in arms]
        test, _ = _trend(arms, values, "two-sided", "the bed's surface slip ratio at Gamma %g across D/d "
                         "(two-sided trend)" % gamma)
        tests.append(Test(test.name, test.pvalue, test.detail + "; medians %s" % ", ".join(
            f(np.nanmedian(v) if np.isfinite(v).any() else np.nan, "%.2f") for v in values)))
    # D/d 20 against 10, both Gamma pooled, two-sided, every analysed run (not fixed by the pre-registration,
    # which says "Fisher's exact test on runs, D/d 20 against 10": these count runs, as the counts do)
    for intruder in C.INTRUDERS:
        for what, outcome in (("upright", C.upright), ("toppled", C.toppled)):
            first = outcome(arms[-1].runs("max_rotation", intruder))
            second = outcome(arms[0].runs("max_rotation", intruder))
            res = paired.fisher(first, second, "two-sided")
            tests.append(Test("%s %s, %s vs %s: Fisher on runs (runs, not seeds)" % (
                C.INTRUDER_NAMES[intruder], what, arms[-1].name, arms[0].name), res.pvalue,
                "%d of %d vs %d of %d runs" % (res.yes_first, res.n_first, res.yes_second, res.n_second)))
    for intruder in C.INTRUDERS:
        for event, what, deg in C.EVENTS:
            p, (e1, n1, e2, n2) = C.logrank_arms(arms[-1], arms[0], intruder, event, duration, stratified=False)
            tests.append(Test("%s time to %s (R past %g deg), %s vs %s: log-rank, unstratified (the arms share no "
                              "bed), censored at T" % (C.INTRUDER_NAMES[intruder], what, deg, arms[-1].name,
                                                       arms[0].name), p,
                              "events %d of %d vs %d of %d runs" % (e1, n1, e2, n2)))
    return tests


def run_length_line(d, run_length=RUN_LENGTH):
    """hypotheses.md: at T = 10 s the D/d = 10 arm's seeds 1-9 are run-length's runs, and their numbers are its."""
    coarse = d.arms[int(np.argmin(d.ratios))]
    ids = [r.run_id for r in d.records if r.run_id in set(d.arm_run_ids(coarse)) and r.params["seed"] <= 9]
    held = [i for i in ids if C.is_done(run_length, i)]
    return ("shared: %d of the D/d = 10 arm's %d runs of seeds 1-9 are run-length's own (the same run ids in %s), "
            "so their numbers are run-length's" % (len(held), len(ids), C.rel(run_length)))


def decision(q_d1, criterion_finest, interim):
    """What the result decides (hypotheses.md), as one line."""
    if interim:
        return "what the result decides: INTERIM (nothing is decided before every run of the %d seeds has a final " \
            "outcome)" % DESIGN_SEEDS
    if q_d1 < C.ALPHA and criterion_finest == "met":
        return ("what the result decides: D1 supported and the criterion met at D/d = 20: a D/d of 20 makes the "
                "flat body stand at this contact time; the follow-up at t_c proportional to d is pre-registered "
                "before any claim that D/d alone does it")
    if q_d1 < C.ALPHA:
        return ("what the result decides: D1 supported, the criterion not met at D/d = 20: a larger D/d lowers the "
                "tilt but 20 is not enough (no extrapolation to D/d ~ 300 is claimed)")
    return ("what the result decides: D1 refuted: D/d up to 20 is ruled out as the cause of a tilt of the size "
            "looked for (10 deg on the No-ring's seed value, at power 0.8), at this contact time")


def claims(summary, d, why_missing="", stopped=None):
    """Every number of the pre-registration as text."""
    arms = build_arms(summary, d)
    why = C.interim_reasons(arms, d, stopped or {})
    interim = bool(why)
    lines = C.claims_head("size-ratio (issue 26, test 4)", d, arms, summary, why_missing, why)
    lines += C.not_analysed_lines(arms, d, stopped)
    tests = family_a(arms)
    text, adjusted_a = C.holm_lines("family A", tests, lambda t, q: _verdict(t, q, interim))
    lines += text + d1_estimates(arms, d.ratios)
    text, _ = C.holm_lines("family B", family_b(arms, d.gammas), lambda t, q: _verdict(t, q, interim))
    lines += text
    lines += C.secondary_lines("secondary", secondary(arms, d.gammas, d.duration))
    lines += C.count_lines(arms, d.gammas)
    lines.append(run_length_line(d))
    lines.append("the experiment's picture: the No-ring upright (R < 10 deg) in at least %d of %d seeds at each "
                 "Gamma" % (CRITERION_UPRIGHT, DESIGN_SEEDS))
    states = []
    for a in arms:
        state, line = C.criterion_state(a, CRITERION_UPRIGHT, DESIGN_SEEDS, d.gammas, final=not interim)
        states.append(state)
        lines.append(line)
    lines.append(decision(adjusted_a[0], states[-1], interim))
    return "\n".join(lines) + "\n"


#: the tests hypotheses.md gives a refutation rule (D1 per Gamma "as D1"); D3 and D4 have none
REFUTABLE = ("D1", "D2", "D5")


def _verdict(test, q, interim):
    text = C.verdict(q, interim, DESIGN_SEEDS, refutable=test.name.startswith(REFUTABLE))
    if not interim and "refuted whatever the p" in test.detail:
        return "refuted (the discordant pairs favour the No-ring)"
    return text


def write_figures(out_dir, summary, d, stopped=None):
    """The two figures of the campaign into ``out_dir``; the paths written."""
    arms = build_arms(summary, d)
    return C.write_campaign_figures(out_dir, "size-ratio", arms, d, C.interim_reasons(arms, d, stopped or {}),
                                    sorted(d.ratios), "D/d (the intruder's width over the mean grain)", COLOURS,
                                    "D/d")


def main(argv=None):
    return C.main(argv, __doc__, STUDY, design, claims, write_figures, SHARED_SOURCES)


if __name__ == "__main__":
    sys.exit(main())
