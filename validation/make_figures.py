"""Figures of docs/validation.md that compare several stored studies.

    .venv/bin/python validation/make_figures.py

Reads only the archived studies under validation/ (study.nc, summary.nc) and
writes validation/fig_bed_stiffness.png: the bare bed's surface slip
relative to the wall amplitude against Gamma, for each contact time.
"""

import os
import sys

import numpy as np
import xarray as xr

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from figures import style  # noqa: E402


def slip_ratio_curves():
    """{contact_time (s): (gamma, slip/A)} from the bare-bed studies."""
    curves = {}
    for name in ("bare-bed", "bare-bed-stiffness"):
        folder = os.path.join(HERE, name)
        with xr.open_dataset(os.path.join(folder, "summary.nc")) as s:
            ratio = s["surface_slip_ratio"].mean("seed").squeeze("intruder", drop=True).load()
        if "contact_time" in ratio.dims:
            for tc in ratio["contact_time"].values:
                r = ratio.sel(contact_time=tc)
                curves[float(tc)] = (r["gamma"].values, r.values)
        else:
            curves[1e-3] = (ratio["gamma"].values, ratio.values)
    return curves


def main():
    curves = slip_ratio_curves()
    with style.style():
        fig, ax = style.plt.subplots(figsize=(5.5, 4.0), layout="constrained")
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
