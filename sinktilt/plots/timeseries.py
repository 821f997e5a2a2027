"""Figs. 6, 11 and 12: depth h(t) and tilt θ(t) for every Γ.

One column per intruder, depth on top and tilt below, Γ as a colour scale
with a colour bar.  Each curve is the mean over the seeds whose run
completed (the title says how many); the curve keeps the 5 Hz oscillation,
as the paper's figures do.
"""

import numpy as np

from . import data, style

NAME = "fig06_time_series"
TITLE = "Figs. 6, 11, 12 - penetration depth h(t) and tilt θ(t)"


def _seed_mean(series, ok):
    """Mean over the completed seeds of a (gamma, seed, time) series."""
    masked = series.where(ok)
    # an all-NaN slice is a Γ without a completed run: skip it, no warning
    count = masked.notnull().sum("seed")
    return masked.sum("seed", skipna=True).where(count > 0) / count.where(count > 0)


def draw_time_series(study, summary, store_dir):
    """Draw depth and tilt against time for each Γ, one column per intruder.

    Parameters
    ----------
    study : xarray.Dataset
        The collected study (``depth``, ``tilt``, ``status``).
    summary : xarray.Dataset
        Unused; part of the common figure signature.
    store_dir : str
        The store directory; not read (the common figure signature).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved (``sinktilt.plots.make_figures`` saves it), or a
        notice of what is missing if it cannot be drawn.
    """
    with style.style():
        names = data.intruders(study)
        if not names or data.get(study, "depth") is None:
            return style.notice_figure(TITLE, "study.nc has no depth series or no intruder")
        ok = data.ok_runs(study)
        g = data.gammas(study)
        norm, cmap, _ = style.gamma_colours(g)
        fig, axes = style.subplots(2, len(names), figsize=(3.6 * len(names) + 1.0, 5.6), squeeze=False,
                                   sharex=True, layout="constrained")
        time = np.asarray(study["time"].values, dtype=float)
        time_label = data.axis_label("time since shaking started t", data.units_of(study["time"], "s"))
        for col, intr in enumerate(names):
            ok_i = ok.sel(intruder=intr)
            n_seeds = data.seed_count(ok, intr)
            for row, (var, text) in enumerate((("depth", "penetration depth h"), ("tilt", "tilt θ"))):
                ax = axes[row, col]
                da = data.get(study, var)
                if da is None:
                    style.note_missing(ax, "no '%s' in study.nc" % var)
                    continue
                mean = _seed_mean(da.sel(intruder=intr), ok_i)
                drawn = 0
                for j, gamma in enumerate(g):
                    values, units = data.display(mean.isel(gamma=j).values, data.units_of(da))
                    if not np.isfinite(values).any():
                        continue
                    ax.plot(time, values, color=cmap(norm(gamma)), lw=0.9)
                    drawn += 1
                units = data.display(0.0, data.units_of(da))[1]
                ax.set_ylabel(data.axis_label(text, units))
                if row == 1:
                    ax.set_xlabel(time_label)
                if drawn == 0:
                    style.note_missing(ax, "no completed %s run" % data.intruder_name(intr))
                if var == "depth":
                    height = data.intruder_height(study, intr)
                    if height is not None and drawn:
                        shown = data.display(height, "m")[0]
                        ax.axhline(shown, color="0.4", ls="--", lw=0.8)
                        ax.text(0.01, shown, " intruder height", color="0.3", fontsize=7,
                                va="bottom", transform=ax.get_yaxis_transform())
                    ax.set_title("%s: mean of %d seed%s" % (data.intruder_name(intr), n_seeds,
                                                            "" if n_seeds == 1 else "s"))
        style.gamma_colorbar(fig, g, data.gamma_label(study), ax=axes.ravel().tolist(), shrink=0.9, pad=0.02)
        fig.suptitle(TITLE)
        return fig
