"""Bed calibration: does the surface slide against the box?

Panel (a): the surface layer's slip relative to the walls, ``surface_slip``,
against time for each Γ (first seed).  Panel (b): its amplitude over the last
cycles divided by the wall amplitude A, against Γ, with the sliding
threshold ``gamma_slide`` of the analysis.  Near 0 the bed moves with the box;
an elastic wobble of a soft bed gives a constant fraction; sliding makes the
fraction grow (see :mod:`sinktilt.analysis.fluidization`).
"""

import numpy as np

from . import data, style

NAME = "fig_bed_slip"
TITLE = "Bed calibration - surface slip against the box"


def draw_bed_slip(study, summary, store_dir):
    """Draw the surface slip series and its relative amplitude against Γ.

    Parameters
    ----------
    study : xarray.Dataset
        The study (``surface_slip``).
    summary : xarray.Dataset
        The summary (``surface_slip_ratio``, ``gamma_slide``).
    store_dir : str
        The store directory; not read (the common figure signature).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved (``sinktilt.plots.make_figures`` saves it).
    """
    with style.style():
        fig, (ax_t, ax_g) = style.subplots(1, 2, figsize=(9.0, 4.0), layout="constrained")
        fig.suptitle(TITLE)
        slip = data.get(study, "surface_slip")
        gammas = data.gammas(study)
        ax_t.set_xlabel(data.axis_label("time since shaking started t", "s"))
        ax_t.set_ylabel(data.axis_label("surface slip relative to the box", "mm"))
        ax_t.set_title("(a) surface slip, first seed")
        ax_g.set_xlabel(data.gamma_label(study))
        ax_g.set_ylabel("slip amplitude / wall amplitude A (dimensionless)")
        ax_g.set_title("(b) relative slip, last cycles")
        if slip is None or not np.isfinite(slip.values).any():
            style.note_missing(ax_t, "no surface_slip series in study.nc")
            style.note_missing(ax_g, "no surface_slip series in study.nc")
            return fig
        slip = data.first_of_extra_dims(slip)
        norm, cmap, _ = style.gamma_colours(gammas)
        intr = data.intruders(study)[0]
        first_seed = slip["seed"].values[0]
        for g in gammas:
            y = slip.sel(intruder=intr, gamma=g, seed=first_seed).values
            if np.isfinite(y).any():
                ax_t.plot(study["time"].values, 1e3 * y, color=cmap(norm(g)), lw=0.8)
        style.gamma_colorbar(fig, gammas, data.gamma_label(study), ax=ax_t)
        ratio_all = data.get(summary, "surface_slip_ratio")
        if ratio_all is None or not np.isfinite(ratio_all.values).any():
            style.note_missing(ax_g, "no surface_slip_ratio in summary.nc (rerun the analyze stage)")
            return fig
        ratio_all = data.first_of_extra_dims(ratio_all)
        for name in data.intruders(summary):
            ratio = ratio_all.sel(intruder=name).mean("seed")
            color = style.INTRUDER_COLORS.get(name, "k")
            ax_g.plot(ratio["gamma"].values, ratio.values, "o-", color=color,
                      label="%s" % data.intruder_name(name))
            g_slide = data.scalar(summary, "gamma_slide", name)
            if np.isfinite(g_slide):
                ax_g.axvline(g_slide, color=color, ls=":", lw=1.0)
                ax_g.text(g_slide, ax_g.get_ylim()[0], "  slides from Γ = %g" % g_slide, color=color,
                          fontsize=8, va="bottom")
        ax_g.axhline(0.5, color="0.5", ls="--", lw=0.8)
        ax_g.legend(loc="lower right", fontsize=8)
        return fig
