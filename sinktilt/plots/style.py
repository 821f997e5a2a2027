"""Shared look and byte-reproducible saving of every figure.

Every figure module makes its figure with :func:`subplots` and draws it
inside :func:`style`; whoever saves it goes through :func:`save`, which
applies :func:`style` again while writing.  So the same store gives the same
PNG and PDF bytes twice: fixed rcParams (fonts, sizes, hash salt), no
software or date metadata, and no dependence on the caller's matplotlib
configuration.

Nothing here imports :mod:`matplotlib.pyplot` or selects a backend: the
figures are plain :class:`matplotlib.figure.Figure` objects, attached to no
GUI and to no pyplot figure manager (so they need no closing), and
``Figure.savefig`` picks the canvas of the file format itself (Agg for PNG,
the PDF backend for PDF).
"""

import contextlib
import os
import textwrap

import matplotlib
from matplotlib.figure import Figure

from results_schema.atomic import read_json_dict
from results_schema import shapes
from results_schema.study_folder import FAILED_FILE, FIGURE_DIR, NOT_DRAWN_FILE, Study  # noqa: F401  (FIGURE_DIR: the figures' folder)

#: One colour per intruder, used by every figure so they read together (the shape table's).
INTRUDER_COLORS = dict((s.name, s.colour) for s in shapes.SHAPE_LIST if s.body)
#: Marker per intruder (the shape table's).
INTRUDER_MARKERS = dict((s.name, s.marker) for s in shapes.SHAPE_LIST if s.body)
#: Colour map of the shaking strength Gamma.
GAMMA_CMAP = "viridis"
#: up to this many Γ values get a colour each and a stepped colour bar; more, a continuous one
GAMMA_STEPS_MAX = 9


def gamma_colours(gammas):
    """(norm, cmap, ticks) that colour by Γ: ``cmap(norm(g))``, and a colour bar with ``ticks``.

    A study of a few Γ values gets one colour a value and a colour bar in
    steps, ticked at the values (a continuous bar would show shades no run
    has); many values, or one, a continuous map (``ticks`` None).
    """
    import numpy as np
    from matplotlib import colors
    values = np.unique(np.asarray(gammas, dtype=float))
    values = values[np.isfinite(values)]
    base = matplotlib.colormaps[GAMMA_CMAP]
    if values.size < 2:
        g = float(values[0]) if values.size else 0.0
        return colors.Normalize(g - 0.5, g + 0.5), base, None
    if values.size > GAMMA_STEPS_MAX:
        return colors.Normalize(float(values[0]), float(values[-1])), base, None
    middles = (values[1:] + values[:-1]) / 2.0
    edges = np.r_[values[0] - (middles[0] - values[0]), middles, values[-1] + (values[-1] - middles[-1])]
    cmap = colors.ListedColormap(base(np.linspace(0.0, 1.0, values.size)), name="gamma_steps")
    return colors.BoundaryNorm(edges, values.size), cmap, [float(v) for v in values]


def gamma_colorbar(fig, gammas, label, **kwargs):
    """A colour bar of Γ for ``gammas`` (:func:`gamma_colours`), drawn on ``fig``; returns it."""
    from matplotlib import cm
    norm, cmap, ticks = gamma_colours(gammas)
    bar = fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), **kwargs)
    if ticks is not None:
        bar.set_ticks(ticks, labels=["%g" % t for t in ticks])
    bar.set_label(label)
    return bar

# Starting from matplotlib's defaults (not the user's matplotlibrc) and fixing
# what changes the bytes: the svg hash salt, the PDF/PS font type and the
# resolution.
_RC = {
    "svg.hashsalt": "sinktilt",
    "svg.fonttype": "path",
    "pdf.fonttype": 3,
    "pdf.compression": 6,
    "font.family": "DejaVu Sans",
    "font.size": 9.0,
    "axes.titlesize": 9.5,
    "axes.labelsize": 9.0,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "savefig.bbox": "standard",
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.2,
    "errorbar.capsize": 2.5,
    "image.cmap": GAMMA_CMAP,
    "path.simplify": False,
}

_PNG_METADATA = {"Software": None}
_PDF_METADATA = {"CreationDate": None, "Producer": None, "Creator": None}


@contextlib.contextmanager
def style():
    """Context in which figures are drawn with the project's fixed rcParams.

    Most rcParams are read when an artist is created, so a figure must be
    drawn inside this context; the ones read when a file is written
    (``savefig.dpi``, ``pdf.fonttype``, ``svg.hashsalt``, ...) are applied
    again by :func:`save`.  Contexts nest; on leaving, the caller's rcParams
    are back.

    Yields
    ------
    None
    """
    with matplotlib.rc_context():
        matplotlib.rcdefaults()
        matplotlib.rcParams.update(_RC)
        yield


def subplots(nrows=1, ncols=1, *, sharex=False, sharey=False, squeeze=True, width_ratios=None,
             height_ratios=None, subplot_kw=None, gridspec_kw=None, **fig_kw):
    """A new figure and a grid of axes, like ``pyplot.subplots`` but without pyplot.

    Call it inside :func:`style`: the figure takes its size, resolution and
    colours from the rcParams of the moment.

    Parameters
    ----------
    nrows, ncols : int
        Shape of the grid of axes.
    sharex, sharey, squeeze, width_ratios, height_ratios, subplot_kw, gridspec_kw
        As for :meth:`matplotlib.figure.Figure.subplots`.
    **fig_kw
        Passed to :class:`matplotlib.figure.Figure` (``figsize``,
        ``layout``, ...).

    Returns
    -------
    fig : matplotlib.figure.Figure
        Attached to no pyplot manager: save it with :func:`save` (or
        ``fig.savefig``); it needs no closing.
    axes : matplotlib.axes.Axes or numpy.ndarray of them
        As ``pyplot.subplots`` returns them.
    """
    fig = Figure(**fig_kw)
    axes = fig.subplots(nrows, ncols, sharex=sharex, sharey=sharey, squeeze=squeeze, width_ratios=width_ratios,
                        height_ratios=height_ratios, subplot_kw=subplot_kw, gridspec_kw=gridspec_kw)
    return fig, axes


def figure_dir(out_dir):
    """Return (and create) ``out_dir/figures``."""
    path = Study(out_dir).figures_dir
    os.makedirs(path, exist_ok=True)
    return path


def save(fig, out_dir, name):
    """Write ``fig`` as PNG and PDF into ``out_dir/figures``.

    The files are written with the project's rcParams (inside :func:`style`,
    whatever the caller's are), each under a temporary name first and then
    renamed, so a half-written file never carries the figure's name.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    out_dir : str
        The store directory.
    name : str
        File name without extension, e.g. ``"fig07_final_values"``.

    Returns
    -------
    list of str
        The PNG and PDF paths.
    """
    folder = figure_dir(out_dir)
    paths = []
    png_metadata = dict(_PNG_METADATA)
    notes = getattr(fig, NOTES_ATTR, [])
    if notes:
        # what the figure says is missing, machine-readable too (PNG tEXt)
        png_metadata["Description"] = "missing data: " + "; ".join(notes)
    with style():
        # savefig.*, pdf.* and svg.* rcParams are read now, not when drawing
        for ext, metadata in (("png", png_metadata), ("pdf", _PDF_METADATA)):
            path = os.path.join(folder, "%s.%s" % (name, ext))
            tmp = path + ".tmp"
            # the format is given explicitly because of the .tmp suffix; the
            # rename keeps a half-written figure from ever carrying the real name
            try:
                fig.savefig(tmp, format=ext, metadata=metadata)
                os.replace(tmp, path)
            except BaseException:
                if os.path.exists(tmp):
                    os.remove(tmp)
                raise
            paths.append(path)
    return paths


#: Attribute of a figure listing its missing-data notices (see save()).
NOTES_ATTR = "_sinktilt_missing"


def missing_notes(path):
    """The missing-data notices stored in a figure's PNG ('' if none)."""
    from PIL import Image
    with Image.open(path) as img:
        return img.info.get("Description", "")


def note_missing(ax, message):
    """Say on an axes that its data are missing, instead of leaving it blank.

    The message is also stored in the PNG's ``Description`` text chunk.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    message : str
        What is missing, in the user's names.
    """
    notes = getattr(ax.figure, NOTES_ATTR, [])
    notes.append(message)
    setattr(ax.figure, NOTES_ATTR, notes)
    # wrapped by hand: matplotlib's wrap=True depends on the renderer size
    lines = []
    for paragraph in message.split("\n"):
        lines.extend(textwrap.wrap(paragraph, 55) or [""])
    ax.text(0.5, 0.5, "\n".join(lines), transform=ax.transAxes, ha="center", va="center",
            fontsize=8, color="0.35",
            bbox=dict(boxstyle="round", facecolor="0.96", edgecolor="0.6"))


def notice_figure(title, message):
    """A one-panel figure that only says what is missing, unsaved.

    What a figure function returns when it cannot draw its figure; the
    message is also stored in the PNG's ``Description`` when saved.

    Parameters
    ----------
    title : str
        The figure's usual title.
    message : str
        What is missing and why the figure could not be drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    with style():
        fig, ax = subplots(figsize=(6.0, 3.0))
        ax.set_axis_off()
        ax.set_title(title)
        note_missing(ax, message)
    # a figure that only says it cannot be drawn: make_figures lists it as not drawn instead of saving it
    setattr(fig, NOTICE_ATTR, message)
    return fig


#: Attribute of a :func:`notice_figure`: the reason it holds nothing else.
NOTICE_ATTR = "_sinktilt_not_drawn"


def not_drawn_reason(fig):
    """Why ``fig`` is only a notice (:func:`notice_figure`), or '' for a figure with data."""
    return getattr(fig, NOTICE_ATTR, "")


def not_drawn_path(out_dir):
    """``DIR/figures/not_drawn.json``: the figures a store's data cannot give, with why."""
    return os.path.join(Study(out_dir).figures_dir, NOT_DRAWN_FILE)


def failed_path(out_dir):
    """``DIR/figures/failed.json``: the figures whose drawing raised in the last ``make_figures``, with why."""
    return os.path.join(Study(out_dir).figures_dir, FAILED_FILE)


def read_failed(out_dir):
    """{figure name: the error} of the last ``make_figures`` ({} if none failed)."""
    return read_json_dict(failed_path(out_dir))


def read_not_drawn(out_dir):
    """{figure name: why it was not drawn} of the last ``make_figures`` ({} if none)."""
    return read_json_dict(not_drawn_path(out_dir))


def missing_figure(out_dir, name, title, message):
    """Save the :func:`notice_figure` of ``title`` and ``message``; return its paths.

    Parameters
    ----------
    out_dir : str
        The store directory.
    name : str
        File name without extension.
    title : str
        The figure's usual title.
    message : str
        What is missing and why the figure could not be drawn.

    Returns
    -------
    list of str
        The PNG and PDF paths.
    """
    return save(notice_figure(title, message), out_dir, name)
