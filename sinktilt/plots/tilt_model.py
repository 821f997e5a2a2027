"""Fig. 10: the tilt-modified model family.

Eq. 13 with D and S replaced by D/cos θ(t) and S/cos θ(t), θ(t) rising from
0 to θ_max over the Ring's measured tilt time, θ_max = 0 … π/3 in steps of
π/15 (``sinktilt.analysis.model.tilt_family``).  a and b are the p = 0 fit of the
run shown in Fig. 9 (from ``summary.nc``).  The paper's inset, the last three
seconds (or the last half, if the model settles sooner), is a side panel here.  Where the study has a Ring run at the same Γ,
Eq. 13 driven by that run's measured θ(t) is drawn too, with its measured
depth, over the recorded time.
"""

import matplotlib
import numpy as np
from matplotlib import cm, colors

from sinktilt.analysis import model
from results_schema.shapes import RING

from . import data, style
from .model_fits import choose_fit_run

NAME = "fig10_tilt_model"
TITLE = "Fig. 10 - Eq. 13 with D/cos θ(t) and S/cos θ(t), θ_max = 0 … π/3 in steps of π/15"

#: The paper's θ_max values (radians).
THETA_MAX = np.arange(6) * np.pi / 15
#: Tilt ramp duration (s) when the summary has no Ring tilt time.
DEFAULT_TILT_TIME = 1.0
#: Measured tilts are capped below 90° where 1/cos θ diverges.
_THETA_CAP = np.radians(85.0)


def ring_tilt_time(summary):
    """Median Ring tilt time (s) over included runs; NaN if there is none."""
    tt = data.run_values(summary, "tilt_time", RING)
    if tt is None:
        return float("nan")
    values = np.asarray(tt.values, dtype=float)
    values = values[np.isfinite(values) & (values > 0)]
    return float(np.median(values)) if values.size else float("nan")


def _measured_ring(study, gamma, seed):
    """Time, depth and tilt (rad) of the Ring run at ``gamma`` (seed, else first ok seed)."""
    if RING not in data.intruders(study) or gamma not in data.gammas(study):
        return None
    ok = data.ok_runs(study).sel(intruder=RING, gamma=gamma)
    seeds = [s.item() for s in study["seed"].values if bool(ok.sel(seed=s))]
    if not seeds:
        return None
    s = seed if seed in seeds else seeds[0]
    run = study.sel(intruder=RING, gamma=gamma, seed=s)
    t = np.asarray(study["time"].values, dtype=float)
    theta = np.asarray(run["tilt"].values, dtype=float)
    depth = np.asarray(run["depth"].values, dtype=float)
    keep = np.isfinite(theta) & np.isfinite(depth) & (t >= 0)
    if keep.sum() < 8:
        return None
    return s, t[keep], depth[keep], np.clip(np.radians(theta[keep]), 0.0, _THETA_CAP)


def draw_tilt_model(study, summary, store_dir):
    """Draw the Fig. 10 family of Eq. 13 solutions for θ_max = 0 … π/3.

    Parameters
    ----------
    study : xarray.Dataset
        The study (Ring tilt and depth series for the measured-θ curve).
    summary : xarray.Dataset
        The summary (p = 0 fits, ``tilt_time``).
    store_dir : str
        The store directory; not read (the common figure signature).

    Returns
    -------
    matplotlib.figure.Figure
        The figure, unsaved (``sinktilt.plots.make_figures`` saves it), or a
        notice of what is missing if it cannot be drawn.
    """
    with style.style():
        run = choose_fit_run(study, summary)
        if run is None:
            return style.notice_figure(TITLE,
                                       "no No-ring run with finite Eq. 10 fits in summary.nc (fit_p0_a, fit_p0_b)")
        a, b = run["a0"], run["b0"]
        tilt_time = ring_tilt_time(summary)
        tilt_note = "Ring median tilt time"
        if not np.isfinite(tilt_time):
            tilt_time, tilt_note = DEFAULT_TILT_TIME, "no Ring tilt time in summary.nc; default"
        duration = float(np.nanmax(study["time"].values))
        # long enough to settle: several relaxation times 1/a beyond the ramp
        t_end = max(duration, tilt_time + 6.0 / a)
        tail = min(3.0, 0.5 * t_end)
        t = np.linspace(0.0, t_end, 600)
        family = model.tilt_family(t, a, b, theta_max_values=THETA_MAX, tilt_time=tilt_time)
        # the paper's inset as a side panel: inside, it hid the measured curves
        fig, (ax, inset) = style.subplots(1, 2, figsize=(8.4, 4.8), layout="constrained",
                                          gridspec_kw={"width_ratios": [2.2, 1.0]})
        norm = colors.Normalize(vmin=0.0, vmax=float(np.degrees(THETA_MAX[-1])))
        cmap = matplotlib.colormaps["plasma_r"]
        last = t >= t_end - tail
        for theta_max in sorted(family):
            h = data.display(family[theta_max], "m")[0]
            color = cmap(0.1 + 0.8 * norm(np.degrees(theta_max)))
            ax.plot(t, h, color=color, lw=1.2)
            inset.plot(t[last], h[last], color=color, lw=1.0)
        measured = _measured_ring(study, run["gamma"], run["seed"])
        if measured is not None and hasattr(model, "solve_tilted"):
            seed, tm, depth, theta = measured
            try:
                h_model = model.solve_tilted(tm, a, b, theta)
            except (RuntimeError, ValueError):
                h_model = None
            if h_model is not None:
                ax.plot(tm, data.display(h_model, "m")[0], color="k", ls="--", lw=1.0,
                        label="Eq. 13 with the measured θ(t) of Ring, Γ = %g, seed %s" % (run["gamma"], seed))
                ax.plot(tm, data.display(depth, "m")[0], color="0.5", lw=0.7,
                        label="measured h(t) of that Ring run")
        ax.set_xlabel(data.axis_label("time since shaking started t", "s"))
        ax.set_ylabel(data.axis_label("penetration depth h", "mm"))
        ax.set_title("Eq. 13, a = %.3g 1/s, b = %.3g mm/s (No-ring Γ = %g, seed %s, p = 0 fit);\n"
                     "θ(t): half-cosine ramp over %.2f s (%s)"
                     % (a, 1e3 * b, run["gamma"], run["seed"], tilt_time, tilt_note), fontsize=8)
        inset.set_title("the model's last %.2g s (the paper's inset: last 3 s)" % tail, fontsize=8)
        inset.set_xlabel(data.axis_label("t", "s"))
        inset.set_ylabel(data.axis_label("h", "mm"))
        bar = fig.colorbar(cm.ScalarMappable(norm=norm, cmap=colors.ListedColormap(
            [cmap(0.1 + 0.8 * x) for x in np.linspace(0, 1, 256)])), ax=[ax, inset], pad=0.02)
        bar.set_label(data.axis_label("θ_max", "degree"))
        bar.set_ticks(np.degrees(THETA_MAX))
        if ax.get_legend_handles_labels()[0]:
            fig.legend(loc="outside lower center", frameon=False)
        fig.suptitle(TITLE, fontsize=8.5)
        return fig
