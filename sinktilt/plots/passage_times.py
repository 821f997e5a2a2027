"""The time to tilt against the time to sink, run by run (docs/regime.md).

One panel per foundation, every run of the store: x its sink time (the
cycle-mean depth stays within a band of its final value), y the time its
rotation since the start first reached 10° (``tilt_passage_time``).  A run
that never settled or never reached 10° is censored: it is drawn at the end
of its record, as an open marker on the panel's top or right edge.  The
colour is Γ, the marker the aspect ratio.  Below the diagonal a body tilted
before it had sunk: the tilt is the sinking's way down, not an afterthought.
"""

import math

import numpy as np
from matplotlib.lines import Line2D

from sinktilt.analysis import regime_map

from . import data, style
from .regime_map import foundation_label, largest_parameter

NAME = "fig_passage_times"
TITLE = "Time to tilt 10° against the sink time, every run"

#: marker of each aspect ratio (others: 'D')
ASPECT_MARKERS = {0.5: "s", 1.0: "o", 2.0: "^"}


def _runs(study, summary):
    """Per run: (feet, aspect, gamma, sink_time, tilt_passage_time, record_end)."""
    out = []
    for where, params in regime_map.run_parameters(study):
        shape = regime_map.shape_of(params)
        if shape is None:
            continue
        cell = summary.isel(where)
        if int(cell["included"]) != 1:
            continue
        out.append((shape[1], shape[0], float(params["gamma"]), float(cell["sink_time"]),
                    float(cell["tilt_passage_time"]), float(cell["record_end"])))
    return out


def draw_passage_times(study, summary, store_dir):
    """Draw the time to tilt against the sink time of every run (the whole store).

    Returns
    -------
    matplotlib.figure.Figure
    """
    full_study, full_summary = data.load_full_store(store_dir)
    with style.style():
        needs = [n for n in ("tilt_passage_time", "sink_time", "record_end", "included")
                 if data.get(full_summary, n) is None]
        if needs or "provenance" not in full_study:
            return style.notice_figure(TITLE, "summary.nc lacks %s (rerun `python run.py analyze`)"
                                       % ", ".join(needs or ["provenance"]))
        runs = _runs(full_study, full_summary)
        if not runs:
            return style.notice_figure(TITLE, "the study has no analysed intruder runs")
        width = largest_parameter(full_study, "intruder_diameter")
        member = largest_parameter(full_study, "grain_diameter")
        feet = sorted(set(r[0] for r in runs))
        ncols = min(3, len(feet))
        nrows = int(math.ceil(len(feet) / float(ncols)))
        fig, axes = style.subplots(nrows, ncols, figsize=(3.6 * ncols + 0.8, 3.2 * nrows + 0.8), squeeze=False,
                                   sharex=True, sharey=True, layout="constrained")
        gammas = sorted(set(r[2] for r in runs))
        norm, cmap, _ = style.gamma_colours(gammas)
        end = max(r[5] for r in runs)
        for ax, f in zip(axes.ravel(), feet):
            for _, aspect, gamma, sink, tilt, record_end in (r for r in runs if r[0] == f):
                censored = not (np.isfinite(sink) and np.isfinite(tilt))
                x = sink if np.isfinite(sink) else record_end
                y = tilt if np.isfinite(tilt) else record_end
                colour = cmap(norm(gamma))
                ax.plot([x], [y], ASPECT_MARKERS.get(aspect, "D"), ms=5, mec=colour,
                        mfc="none" if censored else colour, mew=1.0)
            ax.plot([0, end], [0, end], color="0.6", lw=0.8, ls="--")
            ax.set_xlim(0, end * 1.04)
            ax.set_ylim(0, end * 1.04)
            ax.set_title(foundation_label(f, int(round(width / member))), fontsize=8.5)
        for ax in axes.ravel()[len(feet):]:
            ax.set_axis_off()
        for ax in axes[-1]:
            ax.set_xlabel(data.axis_label("sink time", "s"))
        for ax in axes[:, 0]:
            ax.set_ylabel(data.axis_label("time to tilt 10°", "s"))
        style.gamma_colorbar(fig, gammas, data.gamma_label(study), ax=axes.ravel().tolist())
        aspects = sorted(set(r[1] for r in runs))
        handles = [Line2D([], [], ls="none", marker=ASPECT_MARKERS.get(a, "D"), color="0.3", label="H/W = %g" % a)
                   for a in aspects]
        handles.append(Line2D([], [], ls="none", marker="o", mfc="none", color="0.3",
                              label="open: censored at the record's end"))
        fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), frameon=False, fontsize=7)
        fig.suptitle(TITLE)
        return fig
