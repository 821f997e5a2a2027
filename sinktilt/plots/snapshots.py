"""Figs. 4 and 5: initial and final configuration of one run per intruder.

A cross-section in the x-z plane (x the shaking direction, z up) through the
intruder: for a 3D bed the grains whose centre lies within one mean grain
diameter of the intruder's mid-plane (|y − y_intruder| < d, across the
boundary of a bed periodic along y), for a quasi-2D slab all grains.
Grains are circles of their true radius, coloured by their
depth below the surface at the start of shaking -- the same colour in both
panels, so the final panel shows how the bed was stirred -- and the
intruder's member spheres are drawn on top in a solid colour.

The run shown per intruder is the one at the highest Γ with a snapshot
file (lowest seed among those), where sinking and tilting are strongest.
"""

import os

import matplotlib
import numpy as np
from matplotlib import cm, colors
from matplotlib.collections import EllipseCollection, PolyCollection

from results_schema.parameters import PERIODIC_Y, TWO_D_GEOMETRIES
from results_schema.periodic import nearest_image
from results_schema.shapes import NONE, NORING, RING

from . import data, intruder_outline, style

#: The paper's figure of each of its intruders (Fig. 4 is the No-ring, Fig. 5 the Ring): its number and file name.
PAPER_FIGURES = {NORING: ("4", "fig04_snapshot_noring"), RING: ("5", "fig05_snapshot_ring")}
INTRUDER_FILL = "#d62728"
BED_CMAP = "YlGnBu"


def figure_name(intruder):
    """File name (no extension) of the snapshot figure of an intruder."""
    return PAPER_FIGURES[intruder][1] if intruder in PAPER_FIGURES else "fig04_snapshot_%s" % intruder


def figure_title(intruder):
    """The snapshot figure's title: the paper's figure number (5 for a shape the paper did not show) and the label."""
    number = PAPER_FIGURES[intruder][0] if intruder in PAPER_FIGURES else "5"
    return "Fig. %s - initial and final configuration, %s" % (number, data.intruder_name(intruder))


def choose_snapshot(store_dir, study, intruder):
    """Path and attributes of the snapshot shown for ``intruder``, or None.

    Returns
    -------
    tuple or None
        ``(path, dataset)`` of the run at the highest Γ (lowest seed) with a
        snapshot file whose ``intruder`` attribute matches.
    """
    found = []
    for run_id, path in data.snapshot_paths(store_dir).items():
        snap = data.load_snapshot(path)
        if str(snap.attrs.get("intruder", "")) != intruder:
            continue
        found.append((-float(snap.attrs.get("gamma", np.nan)), int(snap.attrs.get("seed", 0)), run_id, path, snap))
    if not found:
        return None
    found.sort(key=lambda f: (np.nan_to_num(f[0], nan=np.inf), f[1], f[2]))
    return found[0][3], found[0][4]


def _surface(snap, study):
    """Bed surface height (m): the study's record of the run, else from the grains."""
    bed = data.get(study, "bed_surface_z")
    try:
        z = float(bed.sel(intruder=snap.attrs["intruder"], gamma=float(snap.attrs["gamma"]),
                          seed=int(snap.attrs["seed"])).values)
        if np.isfinite(z):
            return z
    except (AttributeError, KeyError, ValueError):
        pass
    pos, rad, present, member = particles(snap, "initial")
    grains = present & ~member
    # the top of the highest grains, robust to a few grains bouncing above
    return float(np.percentile(pos[grains, 2] + rad[grains], 98))


def _field(snap, name, which):
    """One snapshot's values of a field, whether or not it has a snapshot dim."""
    da = snap[name]
    if "snapshot" in da.dims:
        da = da.sel(snapshot=which)
    return np.asarray(da.values)


def particles(snap, which):
    """Positions, radii, and masks (present, intruder member) of one snapshot.

    The collector pads the shorter snapshot with NaN radii and
    ``is_intruder = -1``; those rows are not particles.
    """
    pos = np.asarray(_field(snap, "position", which), dtype=float)
    rad = np.asarray(_field(snap, "radius", which), dtype=float)
    flag = np.asarray(_field(snap, "is_intruder", which), dtype=float)
    present = np.isfinite(rad) & (rad > 0) & np.all(np.isfinite(pos), axis=1) & (flag >= 0)
    member = present & (flag > 0)
    return pos, rad, present, member


def _section(snap, which):
    """Masks and arrays of the grains and members shown in one snapshot."""
    pos, rad, present, member = particles(snap, which)
    grains = present & ~member
    y_mid = float(np.mean(pos[member, 1])) if member.any() else _pose(snap, which).get("center_y", np.nan)
    geometry = str(snap.attrs.get("geometry", "3d"))
    shown = section(pos, rad, grains, geometry, y_mid, y_period(geometry, snap.attrs.get("box_y")))
    return pos, rad, shown, member


def y_period(geometry, box_y):
    """The bed's period along y (m): ``box_y`` for the bed periodic along y, else None."""
    return float(box_y) if geometry == PERIODIC_Y and box_y is not None else None


def section(pos, rad, grains, geometry, y_mid, period=None):
    """The grains shown in the x-z cross-section: all of a 2D bed's (or with no intruder plane to cut at,
    ``y_mid`` NaN); of a 3D bed's, those within one grain diameter of the intruder's mid-plane ``y_mid``,
    across the boundary too where the bed repeats along y every ``period`` (m)."""
    if geometry in TWO_D_GEOMETRIES or not np.isfinite(y_mid):
        return grains
    d = 2.0 * float(np.median(rad[grains])) if grains.any() else 0.0
    # the nearest image: grains just across the periodic boundary are beside the intruder
    dy = nearest_image(pos[:, 1] - y_mid, period)
    return grains & (np.abs(dy) < d)


def _draw(ax, snap, which, depth0, norm, cmap):
    pos, rad, shown, member = _section(snap, which)
    depth0 = np.resize(depth0, shown.shape)
    for mask, face, edge, z in ((shown, cmap(norm(depth0[shown])), "0.3", 1), (member, INTRUDER_FILL, "k", 2)):
        if not mask.any():
            continue
        xy = np.column_stack([pos[mask, 0], pos[mask, 2]]) * 1e3
        coll = EllipseCollection(2e3 * rad[mask], 2e3 * rad[mask], np.zeros(mask.sum()), units="xy",
                                 offsets=xy, offset_transform=ax.transData, facecolors=face,
                                 edgecolors=edge, linewidths=0.25, zorder=z)
        ax.add_collection(coll)
    if not member.any():
        polygons = envelope(snap, which)
        if polygons:
            ax.add_collection(PolyCollection([1e3 * p for p in polygons], facecolors=INTRUDER_FILL, edgecolors="k",
                                             linewidths=0.5, zorder=2))
    return pos, rad


def _pose(snap, which):
    """The intruder's recorded pose at ``which`` (dict of center_x, center_y, ...), {} if the file has none."""
    try:
        names = str(snap.attrs["pose_names"]).split()
        return dict(zip(names, np.atleast_1d(snap.attrs["pose_%s" % which]).astype(float)))
    except (KeyError, ValueError):
        return {}


def envelope(snap, which):
    """The intruder's envelope outline at ``which`` (x-z polygons, m), for an intruder with no member sphere.

    Empty for a bare bed, or a snapshot file collected before it kept the
    intruder's pose and parameters.
    """
    import json
    pose = _pose(snap, which)
    try:
        params = json.loads(str(snap.attrs["parameters"]))
    except (KeyError, ValueError):
        return []
    if not pose or params.get("intruder", NONE) == NONE:
        return []
    return intruder_outline.outline(params, (pose["center_x"], pose["center_z"]), pose["tilt"],
                                    pose["tilt_azimuth"])


def draw_snapshot(study, summary, store_dir, intruder):
    """Draw the initial and final configuration of one run of ``intruder``.

    Parameters
    ----------
    study : xarray.Dataset
        The study (bed surface height of the run).
    summary : xarray.Dataset
        Unused; part of the common figure signature.
    store_dir : str
        The store directory; snapshots are read (only read) from
        ``store_dir/snapshots``.
    intruder : str
        a body of :data:`results_schema.shapes.BODIES` (the paper's: ``shapes.NORING``, ``shapes.RING``).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved (``sinktilt.plots.make_figures`` saves it as
        :func:`figure_name` of ``intruder``); a notice of what is missing if
        it cannot be drawn.
    """
    title = figure_title(intruder)
    with style.style():
        chosen = choose_snapshot(store_dir, study, intruder)
        if chosen is None:
            return style.notice_figure(title,
                                       # no path: the bytes must not depend on where the store is
                                       "no snapshot of a %s run in the store's snapshots/"
                                       % data.intruder_name(intruder))
        path, snap = chosen
        surface = _surface(snap, study)
        pos0, rad0, present0, member0 = particles(snap, "initial")
        pos1, rad1, present1, _ = particles(snap, "final")
        grains = present0 & ~member0
        # colour = depth at the start; particle i is the same body in both
        # snapshots, so the final panel shows where each layer went
        depth0 = (surface - pos0[:, 2]) * 1e3
        if not grains.any():
            return style.notice_figure(title, "snapshots/%s holds no bed grain" % os.path.basename(path))
        top = max(float(np.nanmax(depth0[grains])), 1e-6)
        norm = colors.Normalize(vmin=0.0, vmax=top)
        # grey for a grain absent from the initial snapshot (no start depth)
        cmap = matplotlib.colormaps[BED_CMAP].with_extremes(bad="0.75")
        every = np.concatenate([pos0[present0], pos1[present1]])
        r2 = np.concatenate([rad0[present0], rad1[present1]])
        xlim = (1e3 * np.min(every[:, 0] - r2), 1e3 * np.max(every[:, 0] + r2))
        zlim = (1e3 * np.min(every[:, 2] - r2), 1e3 * np.max(every[:, 2] + r2))
        # a smooth intruder's envelope is not among the particles: keep it inside the panels too
        corners = [c for which in ("initial", "final") if not member0.any() for c in envelope(snap, which)]
        if corners:
            corners = 1e3 * np.concatenate(corners)
            xlim = (min(xlim[0], corners[:, 0].min()), max(xlim[1], corners[:, 0].max()))
            zlim = (min(zlim[0], corners[:, 1].min()), max(zlim[1], corners[:, 1].max()))
        aspect = (xlim[1] - xlim[0]) / max(zlim[1] - zlim[0], 1e-9)
        stacked = aspect > 1.5
        fig, axes = style.subplots(2 if stacked else 1, 1 if stacked else 2, layout="constrained",
                                   figsize=(7.5, 2 * (6.3 / aspect + 0.8) + 0.6) if stacked
                                   else (9.0, 3.9 / aspect + 1.1))
        geometry = str(snap.attrs.get("geometry", "3d"))
        for ax, which, tag in zip(np.ravel(axes), ("initial", "final"), ("(a)", "(b)")):
            _draw(ax, snap, which, depth0, norm, cmap)
            ax.axhline(1e3 * surface, color="0.4", ls="--", lw=0.7)
            ax.text(xlim[1], 1e3 * surface, "surface before shaking ", ha="right", va="bottom", fontsize=6.5,
                    color="0.3")
            ax.set_xlim(*xlim)
            ax.set_ylim(*zlim)
            ax.set_aspect("equal")
            ax.grid(False)
            ax.set_xlabel(data.axis_label("x (shaking direction)", "mm"))
            ax.set_ylabel(data.axis_label("z (up)", "mm"))
            # the snapshot times are simulation times (deposition included);
            # what matters is how long the bed had been shaken
            shaken = float(snap.attrs.get("time_final", np.nan)) - float(snap.attrs.get("time_initial", np.nan))
            ax.set_title("%s start of shaking" % tag if which == "initial"
                         else "%s end of shaking, after %.2f s" % (tag, shaken), fontsize=8.5)
        bar = fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), ax=np.ravel(axes).tolist(),
                           shrink=0.8, pad=0.02)
        bar.set_label(data.axis_label("grain depth below the surface at the start", "mm"))
        section = {"quasi2d": "quasi-2D slab, all grains", "plane": "2D bed in the plane, all grains"}.get(
            geometry, "3D bed, grains with |y − y_intruder| < 1 grain diameter")
        gamma = float(snap.attrs.get("gamma", np.nan))
        amplitude = float(snap.attrs.get("amplitude", np.nan))
        # f from Gamma = A (2 pi f)^2 / g: the snapshot carries no frequency
        freq = np.sqrt(gamma * 9.81 / amplitude) / (2 * np.pi) if amplitude > 0 else float("nan")
        fig.suptitle("%s\nΓ = %g, A = %.2f mm, f = %.3g Hz, seed %s; %s; intruder in red"
                     % (title, gamma, 1e3 * amplitude, freq, snap.attrs.get("seed", "?"), section), fontsize=8.5)
        return fig

