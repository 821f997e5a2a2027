"""sinktilt figures, regenerated from a store alone.

``make_figures(out_dir)`` reads only ``DIR/study.nc``, ``DIR/summary.nc``
and ``DIR/snapshots/`` and writes every figure, PNG and PDF, into
``DIR/figures/``; ``figures.report.write_report(out_dir)`` writes
``DIR/report.md`` and ``DIR/report.html``.  One module per figure; each
figure is a function ``(study, summary, out_dir) -> list of paths``.  A
figure whose data are missing says so on itself; one whose drawing fails
outright is replaced by a figure naming the error, so the stage goes on.
"""

import traceback
from collections import OrderedDict

from . import data, style

__all__ = ["make_figures", "FIGURES", "figure_files"]


def _registry():
    from .bed_slip import NAME as FB, TITLE as TB, plot_bed_slip
    from .final_values import NAME as F7, TITLE as T7, plot_final_values
    from .model_fits import NAME as F9, TITLE as T9, plot_model_fits
    from .phase import NAME as FP, TITLE as TP, plot_phase
    from .snapshots import figure_name, plot_snapshot
    from .tilt_model import NAME as F10, TITLE as T10, plot_tilt_model
    from .timeseries import NAME as F6, TITLE as T6, plot_time_series
    from .times import NAME as F8, TITLE as T8, plot_times

    def snapshot(intruder):
        return lambda study, summary, out_dir: plot_snapshot(study, summary, out_dir, intruder)

    # name -> (title, function), in the paper's order
    return OrderedDict([
        (figure_name("noring"), ("Fig. 4 - initial and final configuration, No-ring", snapshot("noring"))),
        (figure_name("ring"), ("Fig. 5 - initial and final configuration, Ring", snapshot("ring"))),
        (F6, (T6, plot_time_series)),
        (F7, (T7, plot_final_values)),
        (F8, (T8, plot_times)),
        (F9, (T9, plot_model_fits)),
        (F10, (T10, plot_tilt_model)),
        (FP, (TP, plot_phase)),
        (FB, (TB, plot_bed_slip)),
    ])


#: figure file name (no extension) -> (title, function(study, summary, out_dir))
FIGURES = _registry()


def figure_files(name):
    """The PNG and PDF file names (relative to the store) of a figure."""
    return ["%s/%s.png" % (style.FIGURE_DIR, name), "%s/%s.pdf" % (style.FIGURE_DIR, name)]


def make_figures(out_dir, strict=False):
    """Make every figure of a store.

    Parameters
    ----------
    out_dir : str
        The store directory (``study.nc``, ``summary.nc``, ``snapshots/``).
    strict : bool
        Raise the first error a figure function raises, instead of writing a
        figure that names it and going on (for tests).

    Returns
    -------
    list of str
        Paths of the PNG and PDF files written into ``out_dir/figures``.

    Raises
    ------
    figures.data.MissingInputError
        If ``study.nc`` or ``summary.nc`` is absent (the message names it).
    """
    study, summary = data.load_store(out_dir)
    paths = []
    for name, (title, func) in FIGURES.items():
        try:
            paths += func(study, summary, out_dir)
        except Exception as err:  # noqa: BLE001 -- one broken figure must not stop the others
            if strict:
                raise
            style.plt.close("all")  # the half-drawn figure
            last = traceback.extract_tb(err.__traceback__)[-1]
            with style.style():
                paths += style.missing_figure(
                    out_dir, name, title, "could not draw this figure: %s: %s (%s line %d)"
                    % (type(err).__name__, err, last.filename.rsplit("/", 1)[-1], last.lineno))
    return paths
