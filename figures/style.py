"""Shared look and byte-reproducible saving of every figure.

Every figure module draws inside :func:`style` and saves through
:func:`save`, so that the same store gives the same PNG bytes twice: fixed
rcParams (fonts, sizes, hash salt), no software or date metadata, and no
dependence on the caller's matplotlib configuration.
"""

import contextlib
import os
import textwrap

import matplotlib

# Agg before pyplot: figures are made on headless machines and in tests.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

#: Sub-directory of the store that holds the figures.
FIGURE_DIR = "figures"

#: One colour per intruder, used by every figure so they read together.
INTRUDER_COLORS = {"noring": "#1f77b4", "ring": "#d62728"}
#: Marker per intruder.
INTRUDER_MARKERS = {"noring": "o", "ring": "s"}
#: Colour map of the shaking strength Gamma.
GAMMA_CMAP = "viridis"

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

    Yields
    ------
    None
    """
    with plt.rc_context():
        matplotlib.rcdefaults()
        matplotlib.rcParams.update(_RC)
        yield


def figure_dir(out_dir):
    """Return (and create) ``out_dir/figures``."""
    path = os.path.join(out_dir, FIGURE_DIR)
    os.makedirs(path, exist_ok=True)
    return path


def save(fig, out_dir, name):
    """Write ``fig`` as PNG and PDF into ``out_dir/figures`` and close it.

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
    for ext, metadata in (("png", png_metadata), ("pdf", _PDF_METADATA)):
        path = os.path.join(folder, "%s.%s" % (name, ext))
        tmp = path + ".tmp"
        # the format is given explicitly because of the .tmp suffix; the
        # rename keeps a half-written figure from ever carrying the real name
        fig.savefig(tmp, format=ext, metadata=metadata)
        os.replace(tmp, path)
        paths.append(path)
    plt.close(fig)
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


def missing_figure(out_dir, name, title, message):
    """A one-panel figure that only says what is missing; returns its paths.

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
    """
    fig, ax = plt.subplots(figsize=(6.0, 3.0))
    ax.set_axis_off()
    ax.set_title(title)
    note_missing(ax, message)
    return save(fig, out_dir, name)
