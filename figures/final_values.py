"""Fig. 7: final depth Δh and final tilt θ_f against Γ, both intruders.

Points are the mean over seeds, error bars the spread across seeds (the
summary's ``*_spread``), small dots the single runs.  The intruder height
is the dashed line of full submersion; the sinking onset Γ*, the plateau
and the tilt onset and saturation found by the analysis are vertical lines,
and the Eq. 1 fit α(Γ − Γ*) is drawn where the summary has it.
"""

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.lines import Line2D

from . import data, style
from .aggregate import mean_and_spread

NAME = "fig07_final_values"
TITLE = "Fig. 7 - final depth Δh and final tilt θ_f against Γ"

#: (summary variable, legend text, line style) of the marked thresholds
_MARKS = {
    "final_depth": (("gamma_onset", "sinking onset Γ*", ":"), ("gamma_plateau", "depth plateau", "-.")),
    "final_tilt": (("gamma_tilt_onset", "tilt onset", ":"), ("gamma_tilt_plateau", "tilt saturation", "-.")),
}


def _offsets(names, g):
    """Small Γ offsets so the two intruders' error bars do not hide each other."""
    step = float(np.min(np.diff(np.unique(g)))) if np.unique(g).size > 1 else 0.1
    half = (len(names) - 1) / 2.0
    return dict((n, (i - half) * 0.08 * step) for i, n in enumerate(names))


def _mark_thresholds(ax, summary, var, names):
    handles = []
    for key, label, ls in _MARKS[var]:
        drawn = False
        for intr in names:
            value = data.scalar(summary, key, intr)
            if np.isfinite(value):
                ax.axvline(value, color=style.INTRUDER_COLORS.get(intr, "k"), ls=ls, lw=1.0, alpha=0.8)
                drawn = True
        if drawn:
            handles.append(Line2D([], [], color="0.3", ls=ls, lw=1.0, label=label))
    return handles


def _eq1_fit(ax, summary, intr, g, height):
    """Draw Δh = α(Γ − Γ*) (Eq. 1) from the fitted onset up to the intruder height."""
    alpha = data.scalar(summary, "alpha", intr)
    onset = data.scalar(summary, "gamma_onset_fit", intr)
    if not (np.isfinite(alpha) and np.isfinite(onset)) or alpha <= 0:
        return None
    top = float(np.max(g))
    if height is not None:
        top = min(top, onset + height / alpha)
    if top <= onset:
        return None
    x = np.linspace(onset, top, 50)
    y, _ = data.display(alpha * (x - onset), "m")
    return ax.plot(x, y, color=style.INTRUDER_COLORS.get(intr, "k"), lw=0.8, ls="--", alpha=0.6)[0]


def plot_final_values(study, summary, out_dir):
    """Draw final depth and final tilt against Γ with seed spreads and thresholds.

    Parameters
    ----------
    study : xarray.Dataset
        The study (intruder heights).
    summary : xarray.Dataset
        The analysis summary (``final_depth``, ``final_tilt``, their
        ``_mean``/``_spread``, ``gamma_onset``, ``gamma_plateau``,
        ``gamma_tilt_onset``, ``gamma_tilt_plateau``, ``alpha``,
        ``gamma_onset_fit``).
    out_dir : str
        The store directory.

    Returns
    -------
    list of str
        The PNG and PDF paths.
    """
    with style.style():
        names = data.intruders(summary)
        fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.3), layout="constrained")
        g = data.gammas(summary) if names else np.array([])
        offsets = _offsets(names, g) if names else {}
        legend = {}
        panels = (("final_depth", "final depth Δh", "(a)"), ("final_tilt", "final tilt θ_f", "(b)"))
        for ax, (var, text, tag) in zip(axes, panels):
            units = data.display(0.0, data.units_of(data.get(summary, var), "m" if var == "final_depth"
                                                   else "degree"))[1]
            ax.set_xlabel(data.gamma_label(summary if names else study))
            ax.set_ylabel(data.axis_label(text, units))
            ax.set_title("%s %s" % (tag, text))
            handles = []
            plotted = False
            for intr in names:
                mean, spread = mean_and_spread(summary, var, intr)
                if mean is None:
                    continue
                plotted = True
                color = style.INTRUDER_COLORS.get(intr, "k")
                stored = data.units_of(data.get(summary, var))
                m, _ = data.display(mean, stored)
                s, _ = data.display(spread, stored)
                x = g + offsets[intr]
                ax.errorbar(x, m, yerr=np.where(np.isfinite(s), s, 0.0), color=color,
                            marker=style.INTRUDER_MARKERS.get(intr, "o"), ms=4.5, lw=1.0,
                            label="%s (mean ± spread)" % data.intruder_name(intr))
                runs = data.run_values(summary, var, intr)
                if runs is not None:
                    r, _ = data.display(runs.transpose("gamma", ...).values, stored)
                    xx = np.repeat(x[:, None], r.shape[1], axis=1) if r.ndim == 2 else x
                    ax.plot(np.ravel(xx), np.ravel(r), ls="none", marker=".", ms=2.5, color=color, alpha=0.45)
                if var == "final_depth":
                    fit = _eq1_fit(ax, summary, intr, g, data.intruder_height(study, intr))
                    if fit is not None and not any(h.get_label() == "Eq. 1 fit α(Γ − Γ*)" for h in handles):
                        handles.append(Line2D([], [], color="0.3", ls="--", lw=0.8, label="Eq. 1 fit α(Γ − Γ*)"))
            if not plotted:
                style.note_missing(ax, "summary.nc has no '%s'" % var if names
                                   else "summary.nc has no intruder")
                continue
            if var == "final_depth":
                heights = [data.intruder_height(study, n) for n in names]
                heights = [h for h in heights if h is not None]
                if heights:
                    shown = data.display(max(heights), "m")[0]
                    ax.axhline(shown, color="0.4", ls="--", lw=0.8)
                    handles.append(Line2D([], [], color="0.4", ls="--", lw=0.8, label="intruder height"))
            handles += _mark_thresholds(ax, summary, var, names)
            existing, labels = ax.get_legend_handles_labels()
            for h, label in zip(existing + handles, labels + [h.get_label() for h in handles]):
                legend.setdefault(label, h)
        if legend:
            # one legend below both panels: inside an axes it hides points
            fig.legend(list(legend.values()), list(legend.keys()), loc="outside lower center",
                       ncol=min(4, len(legend)), frameon=False)
        fig.suptitle(TITLE)
        return style.save(fig, out_dir, NAME)
