"""An animation of one run's bed and intruder, from the frames its run file keeps.

A run with ``frame_interval`` > 0 keeps every sphere's position at evenly
spaced times of the shaking (the run file's ``frames`` group,
:data:`results_schema.layout.FRAME_FIELDS`).  :func:`make_animation` draws
them as a GIF (matplotlib's Pillow writer: no program outside the venv),
``DIR/figures/animation.gif``, in the style of Figs. 4 and 5: the grains
coloured by their depth below the surface at the start, the intruder in red
(its member spheres, or, for a smooth intruder, its envelope placed by the
recorded centre and tilt, :mod:`sinktilt.plots.intruder_outline`), and the walls'
displacement and the tilt written on each frame.

The run shown is the one at the highest Γ with frames (No-ring first, then
the lowest seed): where sinking and tilting are strongest.  A store whose
runs keep no frames gets no animation, and the figures stage lists it in
``figures/not_drawn.json`` with that reason.  The GIF is rebuilt from the
run file, so campaigns do not commit it (``.gitignore``), as with the PDFs.
"""

import json
import os

import h5py
import numpy as np

from results_schema import layout
from results_schema.study_folder import Study

from . import data, intruder_outline, style

NAME = "animation"
TITLE = "Animation of one run: the bed and the intruder during the shaking"
#: the file, relative to the store
PATH = "%s/%s.gif" % (style.FIGURE_DIR, NAME)
#: frames per second of the GIF (the run's frames are frame_interval apart in simulated time)
FPS = 8
#: pixels per inch: a GIF of a few hundred pixels across, small enough to sit beside the PNGs
DPI = 90
NO_FRAMES = "no run file in runs/ keeps frames (set frame_interval > 0 for the run to animate)"


def runs_with_frames(store_dir):
    """(run id, parameters) of every run file of the store with a non-empty ``frames`` group, sorted by id."""
    found = []
    runs = Study(store_dir).runs_dir
    if not os.path.isdir(runs):
        return found
    for name in sorted(os.listdir(runs)):
        if not name.endswith(".h5"):
            continue
        try:
            with h5py.File(os.path.join(runs, name), "r") as h5:
                if "frames" in h5 and h5["frames"]["time"].shape[0] > 0:
                    found.append((name[:-3], json.loads(h5.attrs["parameters"])))
        except (OSError, KeyError, ValueError):
            continue  # an unreadable run file is the collector's to report, not the animation's
    return found


def choose_run(store_dir):
    """The run id to animate (highest Γ, No-ring first, lowest seed), or None."""
    found = runs_with_frames(store_dir)
    if not found:
        return None
    order = dict((name, i) for i, name in enumerate(data.INTRUDER_ORDER))
    found.sort(key=lambda f: (-float(f[1]["gamma"]), order.get(f[1]["intruder"], len(order)),
                              int(f[1]["seed"]), f[0]))
    return found[0][0]


def read_run(path):
    """The frames, the pose series and the parameters of one run file.

    Returns
    -------
    dict
        ``time``, ``position`` (frame, particle, xyz), ``radius``,
        ``is_intruder`` from the frames; ``series`` (time, center_x,
        center_y, center_z, tilt, tilt_azimuth, wall_x); ``params``.
    """
    with h5py.File(path, "r") as h5:
        out = dict((field, np.asarray(h5["frames"][field][()])) for field in layout.FRAME_FIELDS)
        out["series"] = dict((name, np.asarray(h5["series"][name][()], dtype=float))
                             for name in ("time", "center_x", "center_y", "center_z", "tilt", "tilt_azimuth",
                                          "wall_x"))
        out["params"] = json.loads(h5.attrs["parameters"])
    return out


def pose_at(series, t):
    """(centre x, centre z, tilt, azimuth) interpolated in the series at shaking time ``t``."""
    time = series["time"]
    # the azimuth jumps by 360 across its branch cut: take the nearest sample, not a mean of two
    i = int(np.argmin(np.abs(time - t)))
    return (float(np.interp(t, time, series["center_x"])), float(np.interp(t, time, series["center_z"])),
            float(np.interp(t, time, series["tilt"])), float(series["tilt_azimuth"][i]))


def draw_animation(run, out_path):
    """Draw the frames of ``run`` (:func:`read_run`) into a GIF at ``out_path``; return the number of frames."""
    import matplotlib
    from matplotlib import animation, colors
    from matplotlib.collections import EllipseCollection, PolyCollection
    from matplotlib.figure import Figure

    from .snapshots import BED_CMAP, INTRUDER_FILL, section, y_period

    params = run["params"]
    pos, radius = run["position"].astype(float), run["radius"]
    member = run["is_intruder"] > 0
    grains = ~member
    start = pos[0]
    # the section through the intruder, as Figs. 4 and 5 (the smooth one's plane from its recorded centre)
    y_mid = float(np.mean(start[member, 1])) if member.any() else float(run["series"]["center_y"][0])
    shown = section(start, radius, grains, params["geometry"], y_mid, y_period(params["geometry"], params["box_y"]))
    top = np.percentile(start[grains, 2] + radius[grains], 98)
    depth0 = (top - start[:, 2]) * 1e3
    cmap = matplotlib.colormaps[BED_CMAP]
    norm = colors.Normalize(vmin=0.0, vmax=max(float(depth0[shown].max()), 1e-6))
    every = pos[:, shown | member]
    r = radius[shown | member]
    xlim = (1e3 * np.min(every[..., 0] - r), 1e3 * np.max(every[..., 0] + r))
    zlim = (1e3 * np.min(every[..., 2] - r), 1e3 * np.max(every[..., 2] + r) + 0.1 * (xlim[1] - xlim[0]) / 3)
    aspect = (xlim[1] - xlim[0]) / max(zlim[1] - zlim[0], 1e-9)
    with style.style():
        fig = Figure(figsize=(6.4, 6.4 / aspect + 0.5), layout="constrained")
        ax = fig.add_subplot(1, 1, 1)
        ax.set_xlim(*xlim)
        ax.set_ylim(*zlim)
        ax.set_aspect("equal")
        ax.grid(False)
        ax.set_xlabel(data.axis_label("x (shaking direction)", "mm"))
        ax.set_ylabel(data.axis_label("z (up)", "mm"))
        bed = EllipseCollection(2e3 * radius[shown], 2e3 * radius[shown], np.zeros(shown.sum()), units="xy",
                                offsets=1e3 * start[shown][:, [0, 2]], offset_transform=ax.transData,
                                facecolors=cmap(norm(depth0[shown])), edgecolors="0.3", linewidths=0.2)
        ax.add_collection(bed)
        members = EllipseCollection(2e3 * radius[member], 2e3 * radius[member], np.zeros(member.sum()),
                                    units="xy", offsets=1e3 * start[member][:, [0, 2]] if member.any()
                                    else np.zeros((0, 2)), offset_transform=ax.transData,
                                    facecolors=INTRUDER_FILL, edgecolors="k", linewidths=0.25, zorder=3)
        ax.add_collection(members)
        # a smooth intruder has no member sphere: its envelope stands in
        envelope = PolyCollection([], facecolors=INTRUDER_FILL, edgecolors="k", linewidths=0.5, zorder=3)
        ax.add_collection(envelope)
        label = ax.text(0.01, 0.98, "", transform=ax.transAxes, va="top", ha="left", fontsize=7.5)
        ax.set_title("%s, Γ = %g, seed %d, %s base" % (data.intruder_name(params["intruder"]), params["gamma"],
                                                     params["seed"], params.get("intruder_surface", "rough")),
                     fontsize=8.5)

        def update(k):
            bed.set_offsets(1e3 * pos[k][shown][:, [0, 2]])
            if member.any():
                members.set_offsets(1e3 * pos[k][member][:, [0, 2]])
            cx, cz, tilt, azimuth = pose_at(run["series"], run["time"][k])
            if not member.any():
                envelope.set_verts([1e3 * p for p in intruder_outline.outline(params, (cx, cz), tilt, azimuth)])
            wall = np.interp(run["time"][k], run["series"]["time"], run["series"]["wall_x"])
            label.set_text("t = %.2f s   wall %+.1f mm   tilt %.1f°" % (run["time"][k], 1e3 * wall, tilt))
            return bed, members, envelope, label

        movie = animation.FuncAnimation(fig, update, frames=len(run["time"]), blit=False)
        tmp = out_path + ".tmp.gif"
        try:
            movie.save(tmp, writer=animation.PillowWriter(fps=FPS), dpi=DPI)
            os.replace(tmp, out_path)
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
    return len(run["time"])


def make_animation(store_dir):
    """Write ``DIR/figures/animation.gif`` from the chosen run's frames.

    Returns
    -------
    (str or None, str)
        The path written, or None and why not (:data:`NO_FRAMES`).
    """
    run_id = choose_run(store_dir)
    out = os.path.join(store_dir, PATH)
    if run_id is None:
        if os.path.exists(out):
            os.remove(out)  # a stale animation of a run file that is gone
        return None, NO_FRAMES
    style.figure_dir(store_dir)
    draw_animation(read_run(Study(store_dir).run_file(run_id)), out)
    return out, ""
