"""Fig. 7: final depth, immersion, folded tilt and the fractions of seeds that tilt and topple, against Γ.

(a) Δh of the centre (filled markers) and the immersion of the lowest point
    below the local surface (open markers, dashed); (b) the final folded tilt;
    points are the means over seeds, error bars their 95 % confidence
    intervals (the summary's ``*_ci95``), small dots the single runs.  (c) The
    fraction of seeds that tilt (regime "tilts" or "topples"), error bars its
    95 % Wilson interval.  The intruder height is the dotted line of full
    submersion; the sinking onset Γ*, the plateau and the tilt onset and
    saturation found by the analysis are vertical lines, and the Eq. 1 fit
    α(Γ − Γ*) of the sinking after the start-up is drawn where the summary has it.
"""

import numpy as np
from matplotlib.lines import Line2D

from . import data, style
from .aggregate import error_bars, mean_and_ci95

NAME = "fig07_final_values"
TITLE = "Fig. 7 - final depth Δh, immersion, folded tilt and the fractions of seeds that tilt and topple against Γ"

#: (summary variable, legend text, line style) of the marked thresholds
_MARKS = {
    "final_depth": (("gamma_onset", "sinking onset Γ*", ":"), ("gamma_plateau", "depth plateau", "-.")),
    "final_tilt_folded": (("gamma_tilt_onset", "tilt onset", ":"), ("gamma_tilt_plateau", "tilt saturation", "-.")),
}
#: Per-run variables of panels (a) and (b): (variable, text, marker filled, line style)
_SERIES = {
    "(a)": (("final_depth", "Δh", True, "-"), ("final_immersion", "immersion", False, "--")),
    "(b)": (("final_tilt_folded", "folded tilt θ_f", True, "-"),),
}
_EQ1_LABEL = "Eq. 1 fit α(Γ − Γ*), sinking after the start-up"


def _step(g):
    """The smallest spacing of the Γ values (0.1 for a single one)."""
    return float(np.min(np.diff(np.unique(g)))) if np.unique(g).size > 1 else 0.1


def _offsets(names, g):
    """Small Γ offsets so the two intruders' error bars do not hide each other."""
    step = _step(g)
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


def _errorbar_series(ax, summary, var, text, filled, ls, intr, x):
    """One intruder's seed means with 95 % intervals and its single runs; False if absent."""
    mean, ci = mean_and_ci95(summary, var, intr)
    if mean is None or not np.isfinite(mean).any():
        return False
    color = style.INTRUDER_COLORS.get(intr, "k")
    stored = data.units_of(data.get(summary, var))
    m, _ = data.display(mean, stored)
    c, _ = data.display(ci, stored)
    ax.errorbar(x, m, yerr=error_bars(var, m, c), color=color, ls=ls,
                marker=style.INTRUDER_MARKERS.get(intr, "o"), ms=4.5, lw=1.0,
                mfc=color if filled else "white", label="%s, %s (mean ± 95 %%)" % (data.intruder_name(intr), text))
    runs = data.run_values(summary, var, intr)
    if runs is not None:
        r, _ = data.display(runs.transpose("gamma", ...).values, stored)
        xx = np.repeat(x[:, None], r.shape[1], axis=1) if r.ndim == 2 else x
        ax.plot(np.ravel(xx), np.ravel(r), ls="none", marker=".", ms=2.5, color=color, alpha=0.45)
    return True


def _values_panel(ax, study, summary, tag, names, g, offsets):
    """Panel (a) or (b); returns the extra legend handles."""
    series = _SERIES[tag]
    units = data.display(0.0, data.units_of(data.get(summary, series[0][0]),
                                            "m" if tag == "(a)" else "degree"))[1]
    text = " and ".join(s[1] for s in series)
    ax.set_ylabel(data.axis_label(text, units))
    ax.set_title("%s %s" % (tag, text))
    handles = []
    missing = []
    for var, label, filled, ls in series:
        drawn = [_errorbar_series(ax, summary, var, label, filled, ls, intr, g + offsets[intr]) for intr in names]
        if not any(drawn):
            missing.append(var)
    if len(missing) == len(series):
        style.note_missing(ax, "summary.nc has no %s with its _mean and _ci95" % " or ".join(missing) if names
                           else "summary.nc has no intruder")
        return handles
    if missing:
        ax.text(0.02, 0.98, "no %s in summary.nc" % ", ".join(missing), transform=ax.transAxes, va="top",
                fontsize=7, color="0.4")
    if tag == "(a)":
        fits = [_eq1_fit(ax, summary, intr, g, data.intruder_height(study, intr)) for intr in names]
        if any(f is not None for f in fits):
            handles.append(Line2D([], [], color="0.3", ls="--", lw=0.8, label=_EQ1_LABEL))
        heights = [h for h in (data.intruder_height(study, n) for n in names) if h is not None]
        if heights:
            ax.axhline(data.display(max(heights), "m")[0], color="0.4", ls=":", lw=0.8)
            handles.append(Line2D([], [], color="0.4", ls=":", lw=0.8, label="intruder height"))
    return handles + _mark_thresholds(ax, summary, series[0][0], names)


def _fraction_panel(ax, summary, names, g, offsets):
    """Panel (c): the fractions of seeds that tilt and that topple, with their Wilson intervals.

    The toppled fraction (raw rotation past 45°) is drawn dashed: where
    both intruders tilt in every seed, it is the one that still tells them
    apart (validation/paper2d).
    """
    ax.set_ylabel(data.axis_label("fraction of seeds", "1"))
    ax.set_title("(c) seeds that tilt (solid) and topple (dashed)")
    ax.set_ylim(-0.05, 1.05)
    frac, lo, hi = (data.get(summary, n) for n in ("fraction_tilted", "fraction_tilted_lo", "fraction_tilted_hi"))
    if frac is None or lo is None or hi is None or not names:
        style.note_missing(ax, "summary.nc has no fraction_tilted with its Wilson interval (_lo, _hi)")
        return
    toppled = [data.get(summary, n) for n in ("fraction_toppled", "fraction_toppled_lo", "fraction_toppled_hi")]
    for intr in names:
        color = style.INTRUDER_COLORS.get(intr, "k")
        marker = style.INTRUDER_MARKERS.get(intr, "o")
        f, a, b = (np.asarray(v.sel(intruder=intr).values, dtype=float) for v in (frac, lo, hi))
        ax.errorbar(g + offsets[intr], f, yerr=np.vstack([f - a, b - f]), color=color, lw=1.0, ms=4.5,
                    marker=marker, label="%s, fraction tilted (95 %% Wilson)" % data.intruder_name(intr))
        if all(v is not None for v in toppled):
            f, a, b = (np.asarray(v.sel(intruder=intr).values, dtype=float) for v in toppled)
            # shifted a little so that the two bars of one intruder do not overlap
            ax.errorbar(g + offsets[intr] + 0.03 * _step(g), f, yerr=np.vstack([f - a, b - f]), color=color, lw=1.0, ms=4.5,
                        marker=marker, mfc="white", ls="--", capsize=2,
                        label="%s, fraction toppled (past 45°)" % data.intruder_name(intr))


def draw_final_values(study, summary, store_dir):
    """Draw Fig. 7: final depth and immersion, folded tilt, and the fraction of seeds tilted, against Γ.

    Parameters
    ----------
    study : xarray.Dataset
        The study (intruder heights).
    summary : xarray.Dataset
        The analysis summary (``final_depth``, ``final_immersion``,
        ``final_tilt_folded`` with their ``_mean``/``_ci95``,
        ``fraction_tilted`` with ``_lo``/``_hi``, the thresholds, ``alpha``,
        ``gamma_onset_fit``).
    store_dir : str
        The store directory; not read (the common figure signature).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved (``sinktilt.plots.make_figures`` saves it).
    """
    with style.style():
        names = data.intruders(summary)
        fig, axes = style.subplots(1, 3, figsize=(13.0, 4.5), layout="constrained")
        g = data.gammas(summary) if names else np.array([])
        offsets = _offsets(names, g) if names else {}
        handles = []
        for ax in axes:
            ax.set_xlabel(data.gamma_label(summary if names else study))
        for ax, tag in zip(axes[:2], ("(a)", "(b)")):
            handles += _values_panel(ax, study, summary, tag, names, g, offsets)
        _fraction_panel(axes[2], summary, names, g, offsets)
        legend = {}
        for ax in axes:
            for h, label in zip(*ax.get_legend_handles_labels()):
                legend.setdefault(label, h)
        for h in handles:
            legend.setdefault(h.get_label(), h)
        if legend:
            # one legend below the panels: inside an axes it hides points
            fig.legend(list(legend.values()), list(legend.keys()), loc="outside lower center",
                       ncol=min(4, len(legend)), frameon=False)
        fig.suptitle(TITLE)
        return fig
