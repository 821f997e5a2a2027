"""Kaplan-Meier curves of the time to tilt and the time to topple, per Γ.

The fraction of runs still below a rotation threshold against time: a row
for the tilt threshold (10°) and one for the topple threshold (45°) of
:mod:`sinktilt.analysis.regime`, a column per Γ, a curve per intruder (and, in a
study with variants, per variant: line styles).  A run that never reached
the threshold is censored at its last record (a tick on its curve).  Each
panel's title gives the log-rank p value stratified by seed (the runs of a
seed share its bed): of two variants for each intruder when the study has
two, else of the Ring against the No-ring.
"""

import numpy as np

from sinktilt.analysis import paired
from sinktilt.analysis.regime import TILT_DEG, TOPPLE_DEG
from results_schema import shapes

from . import data, style

NAME = "fig_survival"
TITLE = "Time to tilt and to topple: Kaplan-Meier, censored at the run's end"

#: (summary variable, threshold's name, degree)
EVENTS = (("tilt_passage_time", "tilt", TILT_DEG), ("topple_passage_time", "topple", TOPPLE_DEG))
#: line styles of the variants, in their order
VARIANT_STYLES = ("-", "--", ":", "-.")


def _variants(summary):
    """The variant labels ([None] for a study without variants)."""
    return [str(v) for v in summary["variant"].values] if "variant" in summary.dims else [None]


def _cell(summary, name, intruder, gamma, variant):
    """(values over seeds, seeds) of an analysed cell of ``name``."""
    sel = dict(intruder=intruder, gamma=gamma)
    if variant is not None:
        sel["variant"] = variant
    values = np.atleast_1d(summary[name].sel(sel).values).astype(float)
    included = np.atleast_1d(summary["included"].sel(sel).values).astype(bool)
    seeds = np.atleast_1d(summary["seed"].values)
    return values[included], seeds[included]


def curve_data(summary, event, intruder, gamma, variant):
    """(time, observed, seed) of the runs of one cell for one event."""
    passage, seeds = _cell(summary, event, intruder, gamma, variant)
    end, _ = _cell(summary, "record_end", intruder, gamma, variant)
    time, observed = paired.event_times(passage, end)
    return time, observed, seeds


def step_curve(time, observed, end):
    """(x, y) of the Kaplan-Meier step function from 0 to ``end``, for ``step(where='post')``."""
    if observed.any():
        times, surv = paired.kaplan_meier(time, observed)
    else:
        times, surv = np.array([]), np.array([])
    return np.r_[0.0, times, end], np.r_[1.0, surv, surv[-1] if surv.size else 1.0]


def _logrank_text(summary, event, gamma, intruders, variants):
    """The panel's log-rank comparison(s) as text."""
    parts = []
    if len(variants) == 2:
        pairs = [(i, [(i, v) for v in variants]) for i in intruders]
    elif len(intruders) == 2:
        pairs = [("", [(i, variants[0]) for i in intruders])]
    else:
        return ""
    for label, arms in pairs:
        arm_data = [curve_data(summary, event, intruder, gamma, variant) for intruder, variant in arms]
        times, seen, strata = (np.concatenate(column) for column in zip(*arm_data))
        groups = np.concatenate([np.full(t.size, k) for k, (t, _, _) in enumerate(arm_data)])
        _, p = paired.logrank(times, seen, groups, strata=strata)
        name = data.intruder_name(label) + " " if label else ""
        parts.append("%sp=%s" % (name, "n/a" if not np.isfinite(p) else "%.2g" % p))
    return ", ".join(parts)


def draw_survival(study, summary, store_dir):
    """Draw the Kaplan-Meier curves of the whole store (``study`` and ``summary`` are not used).

    Returns
    -------
    matplotlib.figure.Figure
    """
    _, full = data.load_full_store(store_dir)
    with style.style():
        needs = [n for n in ("tilt_passage_time", "topple_passage_time", "record_end", "included")
                 if data.get(full, n) is None]
        if needs:
            return style.notice_figure(TITLE, "summary.nc lacks %s (rerun `python run.py analyze`)"
                                       % ", ".join(needs))
        intruders = [i for i in data.intruders(full) if i != shapes.NONE]
        if not intruders:
            return style.notice_figure(TITLE, "the study has no intruder runs")
        gammas = data.gammas(full)
        variants = _variants(full)
        fig, axes = style.subplots(len(EVENTS), len(gammas), figsize=(max(6.0, 2.6 * len(gammas) + 0.8), 5.4),
                                   squeeze=False, sharex=True, sharey=True, layout="constrained")
        end = float(np.nanmax(full["record_end"].values))
        for row, (event, what, degree) in enumerate(EVENTS):
            for col, gamma in enumerate(gammas):
                ax = axes[row, col]
                for intruder in intruders:
                    for k, variant in enumerate(variants):
                        time, observed, _ = curve_data(full, event, intruder, gamma, variant)
                        if not time.size:
                            continue
                        x, y = step_curve(time, observed, end)
                        label = data.intruder_name(intruder) + ("" if variant is None else ", " + variant)
                        colour = style.INTRUDER_COLORS.get(intruder, "0.3")
                        ax.step(x, y, where="post", ls=VARIANT_STYLES[k % len(VARIANT_STYLES)], color=colour,
                                lw=1.2, label=label)
                        censored = time[observed == 0]
                        # a censored run's tick sits on the curve: the survival after the last event before it
                        at = y[np.searchsorted(x, censored, side="right") - 1]
                        ax.plot(censored, at, "|", color=colour, ms=7)
                ax.set_ylim(-0.03, 1.03)
                ax.set_xlim(0, end)
                ax.set_title("Γ = %g, %s %g°\nlog-rank %s" % (gamma, what, degree,
                                                            _logrank_text(full, event, gamma, intruders, variants)),
                             fontsize=7.5)
        for ax in axes[-1]:
            ax.set_xlabel(data.axis_label("time", "s"))
        for row, (_, what, degree) in enumerate(EVENTS):
            axes[row, 0].set_ylabel("fraction below %g°" % degree)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        if handles:
            fig.legend(handles, labels, loc="outside lower center", ncol=2, frameon=False,
                       fontsize=7)
        fig.suptitle(TITLE)
        return fig
