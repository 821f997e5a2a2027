"""Figures of docs/validation.md that compare several stored studies.

    .venv/bin/python validation/make_figures.py

Reads only the archived studies under validation/ (summary.nc) and writes

- validation/fig_bed_stiffness.png: the bare bed's surface slip relative to
  the wall amplitude against Gamma, for each contact time;
- validation/fig_paper2d_variants.png: final depth and tilt against Gamma in
  paper2d-seeds (mean and seed spread) beside the stiff-contact and
  ramped variants, with the paper's values, and the depth gained after the
  first cycle (the sinking without the start-up drop).

A study not archived yet is left out of the figure (and said so).
"""

import os
import sys

import numpy as np
import xarray as xr

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from sinktilt.plots import style  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402


def slip_ratio_curves():
    """{contact_time (s): (gamma, slip/A)} from the bare-bed studies."""
    curves = {}
    for name in ("bare-bed", "bare-bed-stiffness"):
        folder = os.path.join(HERE, name)
        with xr.open_dataset(Study(folder).summary_path) as s:
            ratio = s["surface_slip_ratio"].mean("seed").squeeze("intruder", drop=True).load()
        if "contact_time" in ratio.dims:
            for tc in ratio["contact_time"].values:
                r = ratio.sel(contact_time=tc)
                curves[float(tc)] = (r["gamma"].values, r.values)
        else:
            curves[1e-3] = (ratio["gamma"].values, ratio.values)
    return curves


#: (study, label, line style) of the paper2d variants, if archived
VARIANTS = (("paper2d-seeds", "1 ms contacts, 3 seeds (mean ± s.d.)", "-"),
            ("paper2d-stiff", "0.25 ms contacts, seed 1", "--"),
            ("paper2d-ramp", "0.25 ms, ramped, settled undamped, seed 1", ":"))


def _summary(name):
    """The archived summary of ``name`` with the study's intruder_height added, or None."""
    path = Study(os.path.join(HERE, name)).summary_path
    if not os.path.exists(path):
        return None
    with xr.open_dataset(path) as s, xr.open_dataset(Study(os.path.join(HERE, name)).study_path) as st:
        s = s.load()
        s["intruder_height"] = st["intruder_height"].load()
    return s


def paper2d_variants():
    """Final depth / H and final tilt against Gamma for the archived paper2d variants."""
    with style.style():
        fig, (ax_d, ax_a, ax_t) = style.subplots(1, 3, figsize=(14.0, 4.4), layout="constrained")
        missing = []
        for name, label, ls in VARIANTS:
            s = _summary(name)
            if s is None:
                missing.append(name)
                continue
            for intr in s["intruder"].values:
                color = style.INTRUDER_COLORS.get(str(intr), "k")
                x = s.sel(intruder=intr)
                h = float(np.nanmedian(x["intruder_height"].values))
                g = x["gamma"].values
                for ax, var, scale in ((ax_d, "final_depth", 1.0 / h), (ax_a, "sink_after_first_cycle", 1.0 / h),
                                       (ax_t, "final_tilt", 1.0)):
                    per_seed = x[var] * scale
                    mean = per_seed.mean("seed").values
                    spread = np.nan_to_num(per_seed.std("seed", ddof=1).values) if x.sizes["seed"] > 1 \
                        else np.zeros_like(mean)
                    ax.errorbar(g, mean, yerr=spread, ls=ls, marker=style.INTRUDER_MARKERS.get(str(intr), "o"),
                                color=color, ms=4, capsize=2, lw=1.0,
                                label="%s, %s" % ("Ring" if intr == "ring" else "No-ring", label))
        ax_d.axvline(0.3, color="0.5", lw=0.8)
        ax_d.text(0.31, 0.02, "paper's onset Γ ≈ 0.3", color="0.4", fontsize=8, transform=ax_d.get_xaxis_transform())
        ax_d.set_ylabel("final depth / intruder height")
        ax_d.set_title("(a) final depth")
        ax_a.axvline(0.3, color="0.5", lw=0.8)
        ax_a.set_ylabel("depth gained after the first cycle / intruder height")
        ax_a.set_title("(b) sinking after the start-up drop")
        ax_t.axhspan(80, 90, color="#d62728", alpha=0.1)
        ax_t.text(0.02, 85, "paper's DEM, Ring 80–90°", color="#d62728", fontsize=8, va="center",
                  transform=ax_t.get_yaxis_transform())
        ax_t.plot([1.25], [25], "*", color="#1f77b4", ms=10, label="paper's DEM, No-ring at Γ = 1.25")
        ax_t.set_ylabel("final tilt (degree)")
        ax_t.set_title("(c) final tilt")
        for ax in (ax_d, ax_a, ax_t):
            ax.set_xlabel("Γ = A(2πf)²/g (dimensionless)")
        ax_t.legend(fontsize=6.5, loc="upper left")
        if missing:
            fig.suptitle("not archived yet: " + ", ".join(missing), fontsize=8)
        path = os.path.join(HERE, "fig_paper2d_variants.png")
        fig.savefig(path, metadata={"Software": None})
        print("wrote", path)


def main():
    bed_stiffness()
    paper2d_variants()


def bed_stiffness():
    """The bare bed's relative slip against Gamma for each contact time."""
    curves = slip_ratio_curves()
    with style.style():
        fig, ax = style.subplots(figsize=(5.5, 4.0), layout="constrained")
        for tc in sorted(curves, reverse=True):
            g, r = curves[tc]
            ok = np.isfinite(r)
            ax.plot(g[ok], r[ok], "o-", label="contact_time = %g ms" % (1e3 * tc))
        ax.axhline(0.5, color="0.5", ls="--", lw=0.8)
        ax.text(0.01, 0.52, "sliding criterion (slip > A/2)", color="0.4", fontsize=8,
                transform=ax.get_yaxis_transform())
        ax.set_xlabel("Γ = A(2πf)²/g (dimensionless)")
        ax.set_ylabel("surface slip amplitude / wall amplitude A")
        ax.set_title("Bare paper2d bed: stiffer contacts slide later")
        ax.legend(fontsize=8)
        path = os.path.join(HERE, "fig_bed_stiffness.png")
        fig.savefig(path, metadata={"Software": None})
        print("wrote", path)


if __name__ == "__main__":
    main()
