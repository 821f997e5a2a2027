"""Every seed's rotation against time: the regimes are fractions of seeds.

One panel per Γ, every completed run of both intruders drawn on it (the
intruder's colour, one line a seed), as the rotation of its axis since the
start of the shaking (:func:`results_schema.tilt.rotation_since_start`, the
angle the regimes judge).  A dashed line marks the topple threshold and a
dotted one the tilt threshold (:mod:`sinktilt.analysis.regime`); each panel's title
counts the seeds that toppled out of those analysed, from ``summary.nc``'s
``regime``.  Fig. 6 averages the seeds, and a mean of one toppled seed and
one upright one is a body at 45° that no run shows: this figure shows the
seeds themselves.
"""

import numpy as np
from matplotlib.lines import Line2D

from sinktilt.analysis.regime import TILT_DEG, TOPPLE_DEG, TOPPLES, count
from results_schema.tilt import rotation_since_start

from . import data, style

NAME = "fig_seed_rotations"
TITLE = "Each seed's rotation since the start, per Γ"

#: at most this many panels a row
_PANELS_PER_ROW = 4


def _toppled(summary, intruder, gamma):
    """(toppled, analysed) seeds of one cell, by the summary's regime ((0, 0) if it has none)."""
    regime = data.get(summary, "regime")
    if regime is None or intruder not in data.intruders(summary):
        return 0, 0
    names = np.atleast_1d(regime.sel(intruder=intruder, gamma=gamma).values)
    included = data.get(summary, "included")
    keep = np.ones(names.shape, int) if included is None else \
        np.atleast_1d(included.sel(intruder=intruder, gamma=gamma).values)
    k, n = count(names, keep, TOPPLES, axis=None)
    return int(k), int(n)


def draw_seed_rotations(study, summary, store_dir):
    """Draw each completed run's rotation since the start against time, one panel per Γ.

    Parameters
    ----------
    study : xarray.Dataset
        The collected study (``tilt``, optionally ``tilt_azimuth``, ``status``).
    summary : xarray.Dataset
        The analysis (``regime``, ``included``), for the panels' counts.
    store_dir : str
        Not read (the common figure signature).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved, or a notice of what is missing.
    """
    with style.style():
        names = data.intruders(study)
        tilt = data.get(study, "tilt")
        if not names or tilt is None:
            return style.notice_figure(TITLE, "study.nc has no tilt series or no intruder")
        azimuth = data.get(study, "tilt_azimuth")
        ok = data.ok_runs(study)
        g = data.gammas(study)
        ncols = min(len(g), _PANELS_PER_ROW)
        nrows = int(np.ceil(len(g) / float(ncols)))
        fig, axes = style.subplots(nrows, ncols, figsize=(2.9 * ncols + 0.4, 2.6 * nrows + 0.6), squeeze=False,
                                   sharex=True, sharey=True, layout="constrained")
        time = np.asarray(study["time"].values, dtype=float)
        for j, gamma in enumerate(g):
            ax = axes.flat[j]
            counts = []
            drawn = 0
            for intr in names:
                for seed in study["seed"].values:
                    where = dict(intruder=intr, gamma=gamma, seed=seed)
                    if not bool(ok.sel(where)):
                        continue
                    series = np.asarray(tilt.sel(where).values, dtype=float)
                    turn = rotation_since_start(series, None if azimuth is None else
                                                np.asarray(azimuth.sel(where).values, dtype=float))
                    ax.plot(time, turn, color=style.INTRUDER_COLORS.get(intr, "0.3"), lw=0.8, alpha=0.85)
                    drawn += 1
                toppled, judged = _toppled(summary, intr, gamma)
                counts.append("%s %d/%d" % (data.intruder_name(intr), toppled, judged))
            ax.axhline(TOPPLE_DEG, color="0.3", ls="--", lw=0.8)
            ax.axhline(TILT_DEG, color="0.5", ls=":", lw=0.8)
            ax.set_title("Γ = %g: toppled %s" % (gamma, ", ".join(counts)), fontsize=8.5)
            if drawn == 0:
                style.note_missing(ax, "no completed run")
        for ax in axes.flat[len(g):]:
            ax.set_visible(False)
        for ax in axes[:, 0]:
            ax.set_ylabel(data.axis_label("rotation since the start", "degree"))
        for k, ax in enumerate(axes.flat[:len(g)]):
            if k + ncols >= len(g):  # the lowest panel of its column
                ax.set_xlabel(data.axis_label("time since shaking started t",
                                              data.units_of(study["time"], "s")))
        handles = [Line2D([], [], color=style.INTRUDER_COLORS.get(i, "0.3"), label=data.intruder_name(i))
                   for i in names]
        handles += [Line2D([], [], color="0.3", ls="--", lw=0.8, label="topples: ever past %g°" % TOPPLE_DEG),
                    Line2D([], [], color="0.5", ls=":", lw=0.8, label="tilts: ends past %g° (folded)" % TILT_DEG)]
        fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), frameon=False)
        fig.suptitle(TITLE)
        return fig
