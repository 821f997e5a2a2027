"""The variants of a study side by side: final immersion and folded tilt for each combination of the swept parameters.

A study that sweeps parameters beyond intruder, Γ and seed (a convergence
study's time steps, a calibration's bed sizes, the regime map's shapes)
has a ``variant`` dimension (``results_schema/layout.py``); the other
figures show one variant only (the one with the most runs, named in the
report).  This one shows them all: one column
per Γ, a row each for the final immersion and the final folded tilt, one
marker per intruder and variant at the seeds' mean with its 95 % confidence
interval (the summary's ``_mean`` and ``_ci95``).  The variants are the x
axis, labelled by the parameter values that set them apart.
"""

import numpy as np

from . import data, style
from .aggregate import error_bars

NAME = "fig_variants"
TITLE = "Variants - final immersion and folded tilt of each swept combination"

#: (summary variable, axis text, display units)
ROWS = (("final_immersion", "final immersion", "m"), ("final_tilt_folded", "final folded tilt θ_f", "degree"))
#: the study dimension of the swept combinations
VARIANT = "variant"


def draw_variants(study, summary, store_dir):
    """Draw every variant of the store (reads the whole store; ``study`` and ``summary`` are not used).

    Returns
    -------
    matplotlib.figure.Figure
    """
    full_study, full = data.load_full_store(store_dir)
    with style.style():
        if VARIANT not in full.dims:
            return style.notice_figure(TITLE, "this study sweeps nothing beyond intruder, Γ and seed: "
                                              "it has one variant")
        missing = [n + suffix for n, _, _ in ROWS for suffix in ("_mean", "_ci95") if data.get(full, n + suffix)
                   is None]
        if missing:
            return style.notice_figure(TITLE, "summary.nc lacks %s (rerun `python run.py analyze`)"
                                       % ", ".join(missing))
        labels = [str(v) for v in full[VARIANT].values]
        gammas = data.gammas(full)
        names = data.intruders(full)
        fig, axes = style.subplots(len(ROWS), len(gammas), figsize=(max(7.0, 1.0 + 1.1 * len(labels) * len(gammas)),
                                                                     6.4),
                                   squeeze=False, sharex=True, layout="constrained")
        x = np.arange(len(labels))
        width = 0.5 / max(len(names), 1)
        for row, (name, text, units) in enumerate(ROWS):
            factor, shown = data.display(1.0, units)
            factor = float(factor)
            for col, gamma in enumerate(gammas):
                ax = axes[row, col]
                for k, intr in enumerate(names):
                    mean = full[name + "_mean"].sel(intruder=intr, gamma=gamma).transpose(VARIANT).values
                    ci = full[name + "_ci95"].sel(intruder=intr, gamma=gamma).transpose(VARIANT).values
                    mean, ci = np.asarray(mean, float) * factor, np.asarray(ci, float) * factor
                    ok = np.isfinite(mean)
                    ax.errorbar(x[ok] + (k - (len(names) - 1) / 2.0) * width, mean[ok],
                                yerr=error_bars(name, mean[ok], ci[ok]), ls="none", capsize=2,
                                marker=style.INTRUDER_MARKERS.get(intr, "o"), ms=5,
                                color=style.INTRUDER_COLORS.get(intr, "k"), label=data.intruder_name(intr))
                if row == 0:
                    ax.set_title("Γ = %g" % gamma)
                if col == 0:
                    ax.set_ylabel(data.axis_label(text, shown))
                ax.set_xticks(x)
                # one parameter a line: the labels stay as wide as their longest value
                ax.set_xticklabels([label.replace(", ", "\n") for label in labels], fontsize=6)
        handles, texts = axes[0, 0].get_legend_handles_labels()
        if handles:
            fig.legend(handles, texts, loc="outside lower center", ncol=len(handles), frameon=False,
                       title="mean over seeds, bars: 95 % confidence interval", title_fontsize=7)
        fig.suptitle(TITLE)
        return fig
