"""Fig. 9: h(t) of one No-ring run with the fits of Eqs. 10 and 11.

The inset shows Eq. 7 solved for several p by the paper's recipe for Eq. 12:
b the initial sink velocity, a(p) = b / h_eq^(p+1) with h_eq the final
depth.  (The paper's other construction, a and b interpolated linearly in p
between the two fits, mixes a's of different units, 1/s and 1/(m s), so its
curves depend on the length unit; it is not drawn.)  The best p of the
analysis (Eq. 12) is named in the inset.  The fitted a, b, the offset h0 and
the start of the fitted window (the end of the start-up), the initial
velocity and the final depth are read from ``summary.nc``, not refitted; a
summary made before the fits had an offset draws them from t = 0 with h0 = 0.
"""

import matplotlib
import numpy as np

from sinktilt.analysis import model
from results_schema.shapes import NORING

from . import data, style

NAME = "fig09_model_fits"
TITLE = "Fig. 9 - sinking depth with the fits of Eq. 10 (p = 0) and Eq. 11 (p = 1)"

#: p of the Eq. 7 curves in the inset
INSET_P = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)
_FIT_VARS = ("fit_p0_a", "fit_p0_b", "fit_p1_a", "fit_p1_b")


def choose_fit_run(study, summary, intruder=NORING):
    """The run shown with the model fits.

    Among the included runs of ``intruder`` with finite fits of both Eq. 10
    and Eq. 11, the one whose final depth is closest to half the intruder
    height: it sinks clearly but is not stopped by full submersion (ties go
    to the lower Γ, then the lower seed).

    Returns
    -------
    dict or None
        ``gamma``, ``seed``, the fitted ``a0, b0, a1, b1``, offsets ``h00, h01``
        (m) and the fits' start ``t0`` (s), ``best_p``, ``slope`` (initial sink
        velocity, m/s) and ``h_eq`` (final depth, m), or None if no run
        qualifies.
    """
    if intruder not in data.intruders(summary) or any(data.get(summary, v) is None for v in _FIT_VARS):
        return None
    fits = [np.asarray(data.run_values(summary, v, intruder).transpose("gamma", "seed").values, dtype=float)
            for v in _FIT_VARS]
    good = np.all([np.isfinite(f) & (f > 0) for f in fits], axis=0)
    if not good.any():
        return None
    depth = data.run_values(summary, "final_depth", intruder)
    height = data.intruder_height(study, intruder)
    if depth is not None and height:
        d = np.asarray(depth.transpose("gamma", "seed").values, dtype=float)
        cost = np.where(good & np.isfinite(d), np.abs(d - 0.5 * height), np.inf)
        if not np.isfinite(cost).any():
            cost = np.where(good, 0.0, np.inf)
    else:
        cost = np.where(good, 0.0, np.inf)
    j, k = np.unravel_index(int(np.argmin(cost)), cost.shape)  # first minimum: lowest gamma, seed
    def value(name):
        da = data.run_values(summary, name, intruder)
        return float(da.transpose("gamma", "seed").values[j, k]) if da is not None else float("nan")

    def zero_if_nan(name):
        v = value(name)
        return v if np.isfinite(v) else 0.0

    return dict(gamma=float(summary["gamma"].values[j]), seed=summary["seed"].values[k].item(),
                a0=fits[0][j, k], b0=fits[1][j, k], a1=fits[2][j, k], b1=fits[3][j, k],
                h00=zero_if_nan("fit_p0_h0"), h01=zero_if_nan("fit_p1_h0"), t0=zero_if_nan("startup_end"),
                best_p=value("best_p"), slope=value("initial_sink_velocity"), h_eq=value("final_depth"))


def draw_model_fits(study, summary, store_dir):
    """Draw one run's h(t) with the Eq. 10/11 fits and an Eq. 7 inset.

    Parameters
    ----------
    study : xarray.Dataset
        The study (``depth`` of the chosen run).
    summary : xarray.Dataset
        The summary (``fit_p0_a``, ``fit_p0_b``, ``fit_p1_a``, ``fit_p1_b``,
        ``best_p``, ``final_depth``).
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
            return style.notice_figure(
                TITLE, "no No-ring run with finite fits of Eq. 10 and Eq. 11 in summary.nc "
                "(needs fit_p0_a, fit_p0_b, fit_p1_a, fit_p1_b)")
        t = np.asarray(study["time"].values, dtype=float)
        depth = study["depth"].sel(intruder=NORING, gamma=run["gamma"], seed=run["seed"])
        h, units = data.display(depth.values, data.units_of(depth, "m"))
        fig, ax = style.subplots(figsize=(6.4, 5.0), layout="constrained")
        ax.plot(t, h, color="0.25", lw=0.9, label="DEM, No-ring, Γ = %g, seed %s" % (run["gamma"], run["seed"]))
        tt = np.linspace(0.0, float(t[-1]), 400)
        # the fits start at the end of the start-up, from their offset h0
        tf = np.linspace(run["t0"], float(t[-1]), 400)
        p0 = data.display(run["h00"] + model.h_p0(tf - run["t0"], run["a0"], run["b0"]), "m")[0]
        p1 = data.display(run["h01"] + model.h_p1(tf - run["t0"], run["a1"], run["b1"]), "m")[0]
        ax.plot(tf, p0, color="#ff7f0e", lw=1.6, ls="--",
                label="h0 + Eq. 10, p = 0: a = %.3g 1/s, b = %.3g mm/s, h0 = %.3g mm"
                % (run["a0"], 1e3 * run["b0"], 1e3 * run["h00"]))
        ax.plot(tf, p1, color="#2ca02c", lw=1.6, ls="-.",
                label="h0 + Eq. 11, p = 1: a = %.3g 1/(m s), b = %.3g mm/s, h0 = %.3g mm"
                % (run["a1"], 1e3 * run["b1"], 1e3 * run["h01"]))
        if run["t0"] > 0:
            ax.axvline(run["t0"], color="0.6", ls=":", lw=0.8, label="end of the start-up (fits start)")
        ax.set_xlabel(data.axis_label("time since shaking started t", data.units_of(study["time"], "s")))
        ax.set_ylabel(data.axis_label("penetration depth h", units))
        ax.set_title(TITLE, fontsize=8.5)
        ax.set_ylim(bottom=min(0.0, float(np.nanmin(h))) if np.isfinite(h).any() else 0.0)
        # below the axes: the rising curve crosses every corner inside it
        fig.legend(loc="outside lower center", ncol=1, frameon=False)
        _inset(ax, model, run, tt)
        return fig


def _inset(ax, model, run, t):
    """Eq. 7 for several p: b the initial slope, a(p) = b / h_eq**(p+1)."""
    # lower right: below the saturated curve, where the data leave room
    inset = ax.inset_axes([0.55, 0.1, 0.42, 0.42])
    cmap = matplotlib.colormaps["plasma"]
    b = run["slope"] if np.isfinite(run["slope"]) and run["slope"] > 0 else run["b0"]
    h_eq = run["h_eq"] if np.isfinite(run["h_eq"]) and run["h_eq"] > 0 else run["b0"] / run["a0"]
    for i, p in enumerate(INSET_P):
        a = b / h_eq ** (p + 1.0)
        try:
            h = model.solve_eq7(t, a, b, p)
        except (RuntimeError, ValueError):
            continue
        inset.plot(t, data.display(h, "m")[0], color=cmap(0.85 * i / max(len(INSET_P) - 1, 1)), lw=0.9,
                   label="p = %.1f" % p)
    best = run.get("best_p", float("nan"))
    inset.set_title("Eq. 7, a = b/h_eq^(p+1)" + ("; best p = %.1f" % best if np.isfinite(best) else ""),
                    fontsize=7)
    inset.set_xlabel("t [s]", fontsize=6.5, labelpad=1)
    inset.set_ylabel("h [mm]", fontsize=6.5, labelpad=1)
    inset.tick_params(labelsize=6)
    inset.legend(fontsize=5.5, ncol=2, loc="lower right", handlelength=1.2, columnspacing=0.8)
