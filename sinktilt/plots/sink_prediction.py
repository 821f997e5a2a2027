"""The sinking predicted at a Γ held out of the fit, over the measured depth of every seed.

A row per intruder, a column per Γ.  Thin lines are the seeds' cycle-mean
depths (:func:`sinktilt.analysis.sink_fit.depth_cycles`), each up to the time it
toppled (a cross marks where a seed's turn cut it); the thick dashed line
is :mod:`sinktilt.analysis.sink_predictor` fitted on the other Γ of the study and
run from that Γ and the walls' ramp alone.  Each panel's title gives the
predicted final depth's error against the mean of the seeds that did not
topple, and the spread of those seeds.
"""

import numpy as np

from sinktilt.analysis import sink_predictor
from results_schema import shapes

from . import data, style

NAME = "fig_sink_prediction"
TITLE = "Sinking predicted at each Γ from the other Γ (leave one Γ out), over the seeds' depth"

#: the fewest Γ a study needs: three to fit the predictor's five constants, one to hold out
MIN_GAMMAS = 4


def _panel_title(gamma, row):
    if not np.isfinite(row["error"]):
        return "Γ = %g: every seed toppled" % gamma
    z = "" if not np.isfinite(row["z"]) else ", z %+.1f" % row["z"]
    return "Γ = %g: error %+.1f mm%s (%d standing)" % (gamma, 1e3 * row["error"], z, row["standing"])


def draw_sink_prediction(study, summary, store_dir):
    """Draw the held-out predictions of a store's sinking (``store_dir`` is not used).

    Returns
    -------
    matplotlib.figure.Figure
    """
    with style.style():
        needs = [n for n in ("depth", "ramp_time") if data.get(study, n) is None]
        needs += [n for n in ("included", "topple_passage_time") if data.get(summary, n) is None]
        if needs:
            return style.notice_figure(TITLE, "the store lacks %s (rerun `python run.py collect` and `analyze`)"
                                       % ", ".join(needs))
        intruders = [i for i in data.intruders(summary) if i != shapes.NONE]
        gammas = data.gammas(summary)
        if not intruders or len(gammas) < MIN_GAMMAS:
            return style.notice_figure(TITLE, "the predictor needs an intruder and at least %d Γ (this study: %d)"
                                       % (MIN_GAMMAS, len(gammas)))
        fig, axes = style.subplots(len(intruders), len(gammas), squeeze=False, sharex=True, sharey=True,
                                   figsize=(max(6.0, 2.3 * len(gammas) + 0.8), 2.5 * len(intruders) + 0.6),
                                   layout="constrained")
        for r, intruder in enumerate(intruders):
            runs = sink_predictor.runs_of(study, summary, intruder)
            colour = style.INTRUDER_COLORS.get(intruder, "0.3")
            have = sorted(set(run.gamma for run in runs))
            rows = dict((row["gamma"], row) for row in sink_predictor.leave_one_gamma_out(runs)) \
                if len(have) >= MIN_GAMMAS else {}
            curves = sink_predictor.cell_curves(runs) if runs else {}
            for c, gamma in enumerate(gammas):
                ax = axes[r, c]
                held = [run for run in runs if run.gamma == float(gamma)]
                for run in held:
                    ax.plot(run.mid, 1e3 * run.mean, color=colour, lw=0.8, alpha=0.55)
                    if run.toppled:
                        ax.plot(run.mid[-1], 1e3 * run.mean[-1], "x", color=colour, ms=5)
                row = rows.get(float(gamma))
                if row is None or not held:
                    style.note_missing(ax, "too few Γ with runs to hold this one out")
                    continue
                longest = max(held, key=lambda run: run.mid.size)
                t = np.r_[0.0, longest.mid]
                ax.plot(t, 1e3 * sink_predictor.predict_depth(t, float(gamma), longest.ramp_time, row["constants"]),
                        "--", color="k", lw=1.6, label="predicted (fitted without this Γ)")
                others = dict((g, v) for g, v in curves.items() if g != float(gamma))
                base = sink_predictor.baseline_curve(others, float(gamma), curves[float(gamma)].shape[0])
                ax.plot((np.arange(base.size) + 0.5) / longest.freq, 1e3 * base, ":", color="0.35", lw=1.2,
                        label="baseline (the other Γ, interpolated)")
                ax.set_title(_panel_title(float(gamma), row), fontsize="small")
                if c == 0:
                    ax.set_ylabel("%s: depth h (mm)" % data.intruder_name(intruder))
                if r == len(intruders) - 1:
                    ax.set_xlabel("time since the shaking started (s)")
        axes[0, 0].legend(loc="lower right", fontsize="x-small")
        fig.suptitle(TITLE, fontsize="medium")
        return fig
