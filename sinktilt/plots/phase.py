"""Phase diagram: the sink or tilt regime of every run.

(a) The (Γ, intruder) plane: one marker per run (seeds side by side
    vertically), its shape the regime, its fill the final folded tilt and its
    size the final depth in intruder heights.  Failed or excluded runs are
    grey crosses.
(b) The same runs in the (Δh/H, folded θ_f) plane, coloured by Γ, with the
    tilt threshold.

The regime of each run is the summary's ``regime`` (the rule of
:mod:`sinktilt.analysis.regime`, stated in its ``criterion`` attribute); a summary
made before it existed gets a figure that says so.
"""

import matplotlib
import numpy as np
from matplotlib import cm, colors
from matplotlib.lines import Line2D

from sinktilt.analysis.regime import AT_REST, SINKS_UPRIGHT, TILT_DEG, TILTS, TOPPLES

from . import data, style

NAME = "fig_phase_diagram"
TITLE = "Phase diagram - sink or tilt regime of every run"

#: Marker of each regime of :data:`sinktilt.analysis.regime.REGIMES`.
REGIME_MARKERS = {AT_REST: "o", SINKS_UPRIGHT: "v", TILTS: "^", TOPPLES: "X"}
#: Summary variables the figure needs.
NEEDS = ("final_depth", "final_tilt_folded", "regime")


def run_table(study, summary):
    """Every run as (intruder, gamma, seed, Δh/H, folded θ_f, regime) rows (list of tuples)."""
    rows = []
    for intr in data.intruders(summary):
        depth, tilt = (data.run_values(summary, n, intr) for n in NEEDS[:2])
        # the analysis leaves the regime of a run it left out empty
        regimes = summary["regime"].sel(intruder=intr)
        height = data.intruder_height(study, intr)
        for g in data.gammas(summary):
            for s in summary["seed"].values:
                d = float(depth.sel(gamma=g, seed=s))
                dh = d / height if height else float("nan")
                name = str(regimes.sel(gamma=g, seed=s).values)
                rows.append((intr, float(g), s.item(), dh, float(tilt.sel(gamma=g, seed=s)), name))
    return rows


def draw_phase(study, summary, store_dir):
    """Draw the phase diagram of the study's runs.

    Parameters
    ----------
    study : xarray.Dataset
        The study (intruder heights).
    summary : xarray.Dataset
        The summary (``final_depth``, ``final_tilt_folded``, ``regime``, ``included``).
    store_dir : str
        The store directory; not read (the common figure signature).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved (``sinktilt.plots.make_figures`` saves it), or a
        notice of what is missing if it cannot be drawn.
    """
    with style.style():
        names = data.intruders(summary)
        absent = [n for n in NEEDS if data.get(summary, n) is None]
        if not names or absent:
            return style.notice_figure(TITLE,
                                       "summary.nc lacks %s (made by an older analysis: rerun `python run.py "
                                       "analyze`)" % ", ".join(absent) if absent else "summary.nc has no intruder")
        rows = run_table(study, summary)
        seeds = list(summary["seed"].values)
        fig, (ax, bx) = style.subplots(1, 2, figsize=(10.0, 4.4), layout="constrained",
                                       gridspec_kw={"width_ratios": [1.3, 1.0]})
        # room between (a)'s colour bar label and (b)'s axis label
        fig.get_layout_engine().set(wspace=0.1)
        tnorm = colors.Normalize(0.0, 90.0)
        tcmap = matplotlib.colormaps["magma_r"]
        g = data.gammas(summary)
        gnorm, gcmap, _ = style.gamma_colours(g)
        for intr, gamma, seed, dh, tilt, reg in rows:
            row = names.index(intr)
            y = row + (seeds.index(seed) - (len(seeds) - 1) / 2.0) * 0.6 / max(len(seeds), 1)
            if reg not in REGIME_MARKERS:
                ax.plot(gamma, y, marker="x", color="0.6", ms=6, ls="none")
                continue
            size = 5.0 + 9.0 * float(np.clip(dh, 0.0, 1.2))
            ax.plot(gamma, y, marker=REGIME_MARKERS[reg], ms=size, ls="none", mec="k", mew=0.5,
                    mfc=tcmap(tnorm(tilt)))
            bx.plot(dh, tilt, marker=style.INTRUDER_MARKERS.get(intr, "o"), ms=6, ls="none",
                    mec=style.INTRUDER_COLORS.get(intr, "k"), mew=1.0, mfc=gcmap(gnorm(gamma)))
        ax.set_yticks(range(len(names)))
        ax.set_yticklabels([data.intruder_name(n) for n in names])
        ax.set_ylim(-0.6, len(names) - 0.4)
        ax.set_ylabel("intruder (seeds side by side)")
        ax.set_xlabel(data.gamma_label(study))
        step = float(np.min(np.diff(g))) if g.size > 1 else 0.1
        margin = 0.6 * min(step, 0.15)  # a wide Γ step must not leave half the panel empty
        ax.set_xlim(float(g.min()) - margin, float(g.max()) + margin)
        ax.set_title("(a) regime (marker), folded θ_f (fill), Δh/H (size)")
        bar = fig.colorbar(cm.ScalarMappable(norm=tnorm, cmap=tcmap), ax=ax, pad=0.01, shrink=0.9)
        bar.set_label(data.axis_label("final folded tilt θ_f", "degree"))
        handles = [Line2D([], [], marker=m, ls="none", mec="k", mfc="w", ms=6, label=r)
                   for r, m in REGIME_MARKERS.items()]
        handles.append(Line2D([], [], marker="x", ls="none", color="0.6", ms=6, label="failed / excluded"))
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.17), ncol=3, frameon=False)
        bx.axhline(TILT_DEG, color="0.4", ls="--", lw=0.8)
        bx.axvline(1.0, color="0.6", ls="-", lw=0.6)
        bx.text(1.0, 0.5, "fully sunk ", transform=bx.get_xaxis_transform(), fontsize=6.5, va="center",
                ha="right", rotation=90, color="0.4")
        bx.set_xlabel(data.axis_label("final depth / intruder height Δh/H", "1"))
        bx.set_ylabel(data.axis_label("final folded tilt θ_f", "degree"))
        bx.set_title("(b) folded θ_f > %g°: tilts (rule: summary's regime criterion)" % TILT_DEG)
        style.gamma_colorbar(fig, g, data.gamma_label(study), ax=bx, pad=0.01, shrink=0.9)
        handles = [Line2D([], [], marker=style.INTRUDER_MARKERS.get(n, "o"), ls="none", mfc="w",
                          mec=style.INTRUDER_COLORS.get(n, "k"), ms=6, label=data.intruder_name(n)) for n in names]
        bx.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.17), ncol=len(handles),
                  frameon=False)
        fig.suptitle(TITLE)
        return fig
