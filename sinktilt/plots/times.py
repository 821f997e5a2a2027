"""Fig. 8: sink times (No-ring) and tilt times (Ring) against Γ.

As in the paper, panel (a) is the No-ring sink time and panel (b) the Ring
tilt time (filled markers, mean ± spread across seeds).  The other intruder
is drawn in open markers for comparison (the paper notes that the Ring sink
time is about its tilt time), and crosses give the alternative criterion of
the analysis (onset of purely cyclic motion, ``*_cyclic``).
"""

import numpy as np

from results_schema.shapes import NORING, RING

from . import data, style
from .aggregate import mean_and_spread

NAME = "fig08_times"
TITLE = "Fig. 8 - sink and tilt times against Γ"

#: (variable, axis text, the intruder the paper shows, panel tag)
_PANELS = (("sink_time", "sink time", NORING, "(a)"), ("tilt_time", "tilt time", RING, "(b)"))


def draw_times(study, summary, store_dir):
    """Draw sink and tilt times against Γ.

    Parameters
    ----------
    study : xarray.Dataset
        The study (for the Γ label).
    summary : xarray.Dataset
        The analysis summary (``sink_time``, ``tilt_time``, their
        ``_mean``/``_spread`` and ``*_cyclic``).
    store_dir : str
        The store directory; not read (the common figure signature).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved (``sinktilt.plots.make_figures`` saves it).
    """
    with style.style():
        names = data.intruders(summary)
        fig, axes = style.subplots(1, 2, figsize=(9.0, 4.2), layout="constrained")
        legend = {}
        for ax, (var, text, main, tag) in zip(axes, _PANELS):
            units = data.units_of(data.get(summary, var), "s")
            ax.set_xlabel(data.gamma_label(study))
            ax.set_ylabel(data.axis_label(text, units))
            ax.set_title("%s %s, %s (filled)" % (tag, text, data.intruder_name(main)))
            plotted = False
            # the intruder the paper shows last, so it is drawn on top
            for intr in sorted(names, key=lambda n: n == main):
                g = data.gammas(summary)
                color = style.INTRUDER_COLORS.get(intr, "k")
                marker = style.INTRUDER_MARKERS.get(intr, "o")
                filled = intr == main
                mean, spread = mean_and_spread(summary, var, intr)
                if mean is not None and np.isfinite(mean).any():
                    plotted = True
                    h = ax.errorbar(g, mean, yerr=np.where(np.isfinite(spread), spread, 0.0), color=color,
                                    marker=marker, ms=5, lw=1.0 if filled else 0.7,
                                    ls="-" if filled else ":",
                                    mfc=color if filled else "white",
                                    label="%s %s" % (data.intruder_name(intr), text))
                    legend.setdefault(h.get_label(), h)
                cyc, _ = mean_and_spread(summary, var + "_cyclic", intr)
                if cyc is not None and np.isfinite(cyc).any():
                    plotted = True
                    h, = ax.plot(g, cyc, ls="none", marker="x", ms=5, color=color, alpha=0.8,
                                 label="%s, cyclic-motion criterion" % data.intruder_name(intr))
                    legend.setdefault(h.get_label(), h)
            if not plotted:
                style.note_missing(ax, "summary.nc has no finite '%s'" % var)
            else:
                # from zero, with room above the highest marker
                top = max(float(np.nanmax(line.get_ydata())) for line in ax.lines
                          if np.isfinite(np.asarray(line.get_ydata(), dtype=float)).any())
                top = top if top > 0 else 1.0
                # a little below zero, so runs with a zero time stay visible
                ax.set_ylim(-0.04 * top, 1.12 * top)
        if legend:
            # sorted by label: groups each intruder's entries, same in every store
            legend = dict(sorted(legend.items()))
            fig.legend(list(legend.values()), list(legend.keys()), loc="outside lower center",
                       ncol=min(4, len(legend)), frameon=False)
        fig.suptitle(TITLE)
        return fig
