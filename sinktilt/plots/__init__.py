"""sinktilt figures, regenerated from a store alone.

``make_figures(out_dir)`` reads only ``DIR/study.nc``, ``DIR/summary.nc``,
``DIR/snapshots/`` and, for the animation, the frames of ``DIR/runs/``
(:mod:`sinktilt.plots.animation`), and writes every figure, PNG and PDF,
and the animation's GIF into ``DIR/figures/``; ``sinktilt.plots.report.write_report(out_dir)`` writes
``DIR/report.md`` and ``DIR/report.html``.

One module per figure; each figure is a function ``(study, summary,
store_dir) -> matplotlib.figure.Figure`` that draws (with the project's
rcParams, :func:`sinktilt.plots.style.style`) and saves nothing: ``store_dir`` is
only read, by the snapshot figures.  :data:`FIGURES` maps each figure's
file name to its title and that function; :func:`make_figures` saves what
they return through :func:`sinktilt.plots.style.save`, and :func:`draw_figure`
returns one figure unsaved (for notebooks and scripts).  A figure whose
data are missing says so on itself; one whose drawing fails outright is
replaced, by :func:`make_figures`, by a figure naming the error, so the
stage goes on.

Importing this package imports no :mod:`matplotlib.pyplot` and selects no
backend: the figures are plain :class:`matplotlib.figure.Figure` objects,
which ``Figure.savefig`` writes with the canvas of the file's format.
"""

import logging
import os
import traceback
from collections import OrderedDict

from results_schema.shapes import NORING, RING

from . import data, style

__all__ = ["make_figures", "draw_figure", "figure_names", "FIGURES", "figure_files"]

#: debug messages (``run.py -v``): each figure drawn, not drawn and why, or failed
LOG = logging.getLogger("sinktilt")


def _registry():
    from .bed_slip import NAME as FB, TITLE as TB, draw_bed_slip
    from .final_values import NAME as F7, TITLE as T7, draw_final_values
    from .model_fits import NAME as F9, TITLE as T9, draw_model_fits
    from .passage_times import NAME as FT, TITLE as TT, draw_passage_times
    from .phase import NAME as FP, TITLE as TP, draw_phase
    from .regime_map import NAME as FR, TITLE as TR, draw_regime_map
    from .seed_rotations import NAME as FS, TITLE as TS, draw_seed_rotations
    from .sink_prediction import NAME as FH, TITLE as TH, draw_sink_prediction
    from .snapshots import draw_snapshot, figure_name, figure_title
    from .survival import NAME as FK, TITLE as TK, draw_survival
    from .tilt_model import NAME as F10, TITLE as T10, draw_tilt_model
    from .timeseries import NAME as F6, TITLE as T6, draw_time_series
    from .times import NAME as F8, TITLE as T8, draw_times
    from .variants import NAME as FV, TITLE as TV, draw_variants

    def snapshot(intruder):
        return lambda study, summary, store_dir: draw_snapshot(study, summary, store_dir, intruder)

    # name -> (title, function), in the paper's order
    return OrderedDict([
        (figure_name(NORING), (figure_title(NORING), snapshot(NORING))),
        (figure_name(RING), (figure_title(RING), snapshot(RING))),
        (F6, (T6, draw_time_series)),
        (FS, (TS, draw_seed_rotations)),
        (F7, (T7, draw_final_values)),
        (F8, (T8, draw_times)),
        (F9, (T9, draw_model_fits)),
        (FH, (TH, draw_sink_prediction)),
        (F10, (T10, draw_tilt_model)),
        (FP, (TP, draw_phase)),
        (FB, (TB, draw_bed_slip)),
        (FR, (TR, draw_regime_map)),
        (FT, (TT, draw_passage_times)),
        (FK, (TK, draw_survival)),
        (FV, (TV, draw_variants)),
    ])


#: figure file name (no extension) -> (title, function(study, summary, store_dir) -> Figure)
FIGURES = _registry()


def figure_names():
    """The names of the figures (file names without extension), in the paper's order.

    Returns
    -------
    list of str
    """
    return list(FIGURES)


def figure_files(name):
    """The PNG and PDF file names (relative to the store) of a figure."""
    return ["%s/%s.png" % (style.FIGURE_DIR, name), "%s/%s.pdf" % (style.FIGURE_DIR, name)]


def _function(name):
    try:
        return FIGURES[name][1]
    except KeyError:
        raise KeyError("unknown figure %r (known: %s)" % (name, ", ".join(FIGURES))) from None


def draw_figure(name, out_dir):
    """Draw one figure of a store and return it, unsaved.

    Nothing is written: not the figure, not ``out_dir/figures``.  A failing
    drawing raises (unlike in :func:`make_figures`).

    Parameters
    ----------
    name : str
        One of :func:`figure_names`, e.g. ``"fig07_final_values"``.
    out_dir : str
        The store directory (``study.nc``, ``summary.nc``, ``snapshots/``).

    Returns
    -------
    matplotlib.figure.Figure
        Attached to no pyplot manager; save it with ``fig.savefig`` (or,
        byte-reproducibly, ``sinktilt.plots.style.save(fig, out_dir, name)``).

    Raises
    ------
    KeyError
        If ``name`` is not a figure (the message lists the known ones).
    sinktilt.plots.data.MissingInputError
        If ``study.nc`` or ``summary.nc`` is absent (the message names it).
    """
    func = _function(name)
    study, summary = data.load_store(out_dir)
    return func(study, summary, out_dir)


def make_figures(out_dir, strict=False):
    """Draw and save every figure of a store.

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
    sinktilt.plots.data.MissingInputError
        If ``study.nc`` or ``summary.nc`` is absent (the message names it).
    """
    study, summary = data.load_store(out_dir)
    LOG.debug("figures: %d figures and the animation from %s", len(FIGURES), out_dir)
    paths, not_drawn, failed = [], OrderedDict(), OrderedDict()
    for name, (title, func) in FIGURES.items():
        try:
            fig = func(study, summary, out_dir)
            reason = style.not_drawn_reason(fig)
            if reason:
                # nothing to show: listed, not saved as a placeholder; an older drawing of it is stale
                not_drawn[name] = reason
                stale = [f for f in figure_files(name) if os.path.exists(os.path.join(out_dir, f))]
                for old in stale:
                    os.remove(os.path.join(out_dir, old))
                LOG.debug("figures: %s: not drawn: %s%s", name, reason,
                          "; removed the older %s" % ", ".join(stale) if stale else "")
                continue
            # saving renders the artists: an error there is the drawing's too
            paths += style.save(fig, out_dir, name)
            notes = getattr(fig, style.NOTES_ATTR, [])
            LOG.debug("figures: %s: drawn%s", name, " (panels missing data: %s)" % "; ".join(notes) if notes else "")
        except Exception as err:  # noqa: BLE001 -- one broken figure must not stop the others
            if strict:
                raise
            # the half-drawn figure belongs to no pyplot manager: nothing to close
            last = traceback.extract_tb(err.__traceback__)[-1]
            failed[name] = "could not draw this figure: %s: %s (%s line %d)" % (
                type(err).__name__, err, last.filename.rsplit("/", 1)[-1], last.lineno)
            LOG.debug("figures: %s: failed: %s", name, failed[name])
            paths += style.missing_figure(out_dir, name, title, failed[name])
    from .animation import NAME as ANIMATION, make_animation
    try:
        movie, reason = make_animation(out_dir)
        if movie:
            paths.append(movie)
            LOG.debug("figures: %s: drawn, %s", ANIMATION, movie)
        else:
            not_drawn[ANIMATION] = reason
            LOG.debug("figures: %s: not drawn: %s", ANIMATION, reason)
    except Exception as err:  # noqa: BLE001 -- as a figure: the stage goes on
        if strict:
            raise
        failed[ANIMATION] = "could not draw the animation: %s: %s" % (type(err).__name__, err)
        LOG.debug("figures: %s: failed: %s", ANIMATION, failed[ANIMATION])
    from results_schema.atomic import write_json
    style.figure_dir(out_dir)
    write_json(style.not_drawn_path(out_dir), not_drawn)
    write_json(style.failed_path(out_dir), failed)
    return paths
