"""The regime map: Γ against the aspect ratio H/W, one panel per foundation (docs/regime.md).

Each cell of a panel is one shape and Γ: its colour the regime of the
majority of its seeds (:func:`sinktilt.analysis.regime_map.cell_regime`, on the
rule of :mod:`sinktilt.analysis.regime`), the number in it the
fraction of seeds that tilted (tilts or topples) with its 95 % Wilson
interval beneath.  The symbols in its corners are the regimes the two
models of :mod:`sinktilt.analysis.tilt_onset` predict from the cell's own immersion,
each with its one parameter fitted on the H/W = 1 shapes and tested on the
others (the legend gives the values, their intervals and the scores): the
Coulomb-torque model on the right, the floating model on the left.  Lines
along the cell edges draw their boundaries: solid black where the Coulomb
model passes from not tilted to tilted, gold dashes where it passes to
toppled, green dots where the floating model passes to toppled.

The map needs every variant of the study, not the first one the other
figures show, so it reads the store itself.  A study of one shape per
intruder still gets its map: the default study's two intruders as two
panels of one aspect ratio.
"""

import math
import textwrap

import numpy as np
from matplotlib.patches import Patch

from sinktilt.analysis import regime_map, tilt_onset
from sinktilt.analysis.regime import AT_REST, SINKS_UPRIGHT, TILTS, TOPPLES, is_tilted

from . import data, style

NAME = "fig_regime_map"
TITLE = "Regime map - sink upright, tilt or topple over Γ, aspect ratio and foundation"

#: the model's regime, written in a cell's corner
MODEL_SYMBOLS = {AT_REST: "o", SINKS_UPRIGHT: "|", TILTS: "/", TOPPLES: "X"}
#: colour of each regime
REGIME_COLORS = {AT_REST: "#d9d9d9", SINKS_UPRIGHT: "#9ecae1", TILTS: "#fd8d3c", TOPPLES: "#a50f15",
                 "": "white"}


def foundation_label(feet, width_members=10):
    """'no feet', 'feet 0.2 W', 'one foot 0.2 W', 'feet 0.4 / 0.2 W' from (left, right) members."""
    left, right = feet
    if not left:
        return "flat base (no feet)"
    if left == right:
        return "two feet %.2g W deep" % (left / float(width_members))
    if not right:
        return "one foot %.2g W deep" % (left / float(width_members))
    return "feet %.2g W and %.2g W deep" % (left / float(width_members), right / float(width_members))


def gamma_slide_of(summary):
    """The bed's sliding threshold: the lowest finite ``gamma_slide`` of the summary (NaN without one)."""
    value = data.get(summary, "gamma_slide")
    if value is not None:
        finite = np.asarray(value.values, dtype=float).ravel()
        finite = finite[np.isfinite(finite)]
        if finite.size:
            return float(finite.min())
    return float("nan")


def map_and_model(study, summary):
    """The map's rows and the models fitted on them, as the figure and the report show them.

    Parameters
    ----------
    study, summary : xarray.Dataset
        The whole store (every variant).

    Returns
    -------
    rows : list of dict
        :func:`sinktilt.analysis.regime_map.regime_table`.
    models : dict
        Per key of :data:`sinktilt.analysis.tilt_onset.MODELS` ("coulomb",
        "floating"), :func:`sinktilt.analysis.regime_map.compare_with_model`, its
        parameter fitted on H/W = 1; empty without a sliding threshold
        ``gamma_slide`` or without a judged H/W = 1 shape to fit on.
    width, member : float
        The intruder's width and its members' diameter (m).
    """
    rows = regime_map.regime_table(study, summary)
    width = largest_parameter(study, "intruder_diameter")
    member = largest_parameter(study, "grain_diameter")
    gamma_slide = gamma_slide_of(summary)
    models = {}
    # the models are fitted on the squares: a study without one (validation/regime-aspect) gets none
    if math.isfinite(gamma_slide) and any(r["aspect"] == 1.0 and r["seeds"] for r in rows):
        models = dict((name, regime_map.compare_with_model(rows, gamma_slide, width=width, member=member, model=name))
                      for name in tilt_onset.MODELS)
    return rows, models, width, member


def model_text(model):
    """'M = 2.4 [1.8, 2.5] (bootstrap over seeds 1.5-2.5), right on tilted / toppled 88 / 84 % of H/W = 1, ...'.

    The first interval holds the values as likely as the best, the
    bootstrap one the brackets refitted with each cell's seeds drawn again
    (:func:`sinktilt.analysis.tilt_onset.bootstrap`), and how often a draw left the
    parameter unbounded (its bracket reached the grid's edge).
    """
    lo, hi, edge = model["bootstrap"]
    unbounded = ", unbounded in %.0f %% of draws" % (100 * edge) if edge > 0.025 else ""
    text = "%s = %.2g [%.2g, %.2g] (bootstrap over seeds %.2g-%.2g%s), right on tilted / toppled %s of H/W = 1" % (
        model["symbol"], model["value"], model["interval"][0], model["interval"][1], lo, hi, unbounded,
        shares(model["train"]))
    if math.isfinite(model["test"][1]):
        return text + ", %s of the rest" % shares(model["test"])
    return text + " (no other aspect ratio to test on)"


def draw_regime_map(study, summary, store_dir):
    """Draw the regime map of the store (every variant; ``study`` and ``summary`` are not used).

    Returns
    -------
    matplotlib.figure.Figure
    """
    full_study, full_summary = data.load_full_store(store_dir)
    with style.style():
        needs = [n for n in ("regime", "fraction_tilted", "final_immersion") if data.get(full_summary, n) is None]
        if needs:
            return style.notice_figure(TITLE, "summary.nc lacks %s (rerun `python run.py analyze`)" % ", ".join(needs))
        rows, models, width, member = map_and_model(full_study, full_summary)
        if not rows:
            return style.notice_figure(TITLE, "the study has no intruder runs")
        feet = sorted(set(r["feet"] for r in rows))
        aspects = sorted(set(r["aspect"] for r in rows))
        gammas = sorted(set(r["gamma"] for r in rows))
        ncols = min(3, len(feet))
        nrows = int(math.ceil(len(feet) / float(ncols)))
        fig, axes = style.subplots(nrows, ncols, figsize=(3.6 * ncols + 0.6, 2.9 * nrows + 1.0), squeeze=False,
                                   sharex=True, sharey=True, layout="constrained")
        by_cell = dict(((r["feet"], r["aspect"], r["gamma"]), r) for r in rows)
        for ax, f in zip(axes.ravel(), feet):
            for j, a in enumerate(aspects):
                for i, g in enumerate(gammas):
                    row = by_cell.get((f, a, g))
                    colour = REGIME_COLORS.get(row["regime"] if row else "", "white")
                    ax.add_patch(_cell(i, j, colour, hatch=None if row else "//"))
                    if row and row["seeds"]:
                        ink = "white" if row["regime"] == TOPPLES else "black"
                        ax.text(i, j + 0.08, "%.2g" % row["fraction_tilted"], ha="center", va="center", fontsize=8,
                                color=ink)
                        ax.text(i, j - 0.25, "[%.2g, %.2g]" % (row["fraction_tilted_lo"], row["fraction_tilted_hi"]),
                                ha="center", va="center", fontsize=5.5, color=ink)
            for name, corner in CORNERS.items():
                if name not in models:
                    continue
                for j, a in enumerate(aspects):
                    for i, g in enumerate(gammas):
                        said = models[name]["predicted"].get((a, f, g))
                        if said:
                            row = by_cell.get((f, a, g))
                            ax.text(i + corner, j + 0.4, MODEL_SYMBOLS[said], ha="center", va="top", fontsize=7,
                                    fontweight="bold", color="white" if row and row["regime"] == TOPPLES else "black")
            for name, side, line in BOUNDARIES:
                if name in models:
                    _draw_boundary(ax, [[models[name]["predicted"].get((a, f, g)) for g in gammas] for a in aspects],
                                   side, line)
            ax.grid(False)
            ax.set_xlim(-0.5, len(gammas) - 0.5)
            ax.set_ylim(-0.5, len(aspects) - 0.5)
            ax.set_xticks(range(len(gammas)))
            ax.set_xticklabels(["%g" % g for g in gammas])
            ax.set_yticks(range(len(aspects)))
            ax.set_yticklabels(["%g" % a for a in aspects])
            ax.set_title(foundation_label(f, int(round(width / member))), fontsize=8.5)
        for ax in axes.ravel()[len(feet):]:
            ax.set_axis_off()
        for ax in axes[-1]:
            ax.set_xlabel(data.gamma_label(study))
        for ax in axes[:, 0]:
            ax.set_ylabel("aspect ratio H/W")
        handles = [Patch(facecolor=c, edgecolor="0.5", label=r) for r, c in REGIME_COLORS.items() if r]
        text = "number: fraction of seeds tilted [95 % Wilson interval]"
        if models:
            text += ("\ncorners: the models' regimes (%s), Coulomb-torque on the right, floating on the left; "
                     "black line: the Coulomb model's tilt boundary, gold dashes: its topple boundary, green dots: "
                     "the floating model's topple boundary"
                     % ", ".join("%s %s" % (v, k) for k, v in MODEL_SYMBOLS.items()))
            text += "".join("\n%s: %s" % (MODEL_NAMES[name], model_text(models[name])) for name in tilt_onset.MODELS)
        else:
            text += "; no model: no sliding threshold gamma_slide, or no judged H/W = 1 shape to fit on"
        fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), frameon=False,
                   title="\n".join(line for paragraph in text.split("\n")
                                     for line in textwrap.wrap(paragraph, 30 + 45 * ncols)), title_fontsize=7)
        fig.suptitle(TITLE)
        return fig


#: the models' names in the legend
MODEL_NAMES = {"coulomb": "Coulomb-torque model", "floating": "floating model"}
#: where each model's symbol sits in a cell (x offset from its centre)
CORNERS = {"coulomb": 0.36, "floating": -0.36}
#: the boundaries drawn: (model, which side of the boundary a regime is on, line style); later ones on top
BOUNDARIES = (
    ("coulomb", is_tilted, dict(color="black", lw=2.4, ls="-")),
    ("coulomb", lambda regime: regime == TOPPLES, dict(color="#ffd400", lw=2.0, ls=(0, (2.5, 1.5)))),
    ("floating", lambda regime: regime == TOPPLES, dict(color="#00c853", lw=2.6, ls=(0, (0.6, 1.2)))),
)


def _draw_boundary(ax, predicted, side, line):
    """Draw one boundary of a model along the cell edges where ``side`` of its regime changes.

    ``predicted[j][i]`` is the model's regime of the cell of aspect index j
    and Γ index i (None where the map has no judged cell: no edge there).
    """
    n_aspects, n_gammas = len(predicted), len(predicted[0]) if predicted else 0
    for j in range(n_aspects):
        for i in range(n_gammas):
            here = predicted[j][i]
            if here is None:
                continue
            right = predicted[j][i + 1] if i + 1 < n_gammas else None
            if right is not None and side(here) != side(right):
                ax.plot([i + 0.5, i + 0.5], [j - 0.5, j + 0.5], solid_capstyle="butt", zorder=4, **line)
            above = predicted[j + 1][i] if j + 1 < n_aspects else None
            if above is not None and side(here) != side(above):
                ax.plot([i - 0.5, i + 0.5], [j + 0.5, j + 0.5], solid_capstyle="butt", zorder=4, **line)


def shares(score):
    """'80 / 60 %': a score's shares right on tilted and on toppled (sinktilt.analysis.tilt_onset.score)."""
    return "%.0f / %.0f %%" % (100 * score[1], 100 * score[2])


def _cell(i, j, colour, hatch=None):
    from matplotlib.patches import Rectangle
    return Rectangle((i - 0.48, j - 0.48), 0.96, 0.96, facecolor=colour, edgecolor="0.5", lw=0.5, hatch=hatch)


def largest_parameter(study, name):
    """The largest value of a run parameter over the study's runs (from their provenance)."""
    values = [float(params[name]) for _, params in regime_map.run_parameters(study) if name in params]
    return max(values) if values else float("nan")
