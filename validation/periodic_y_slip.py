"""The bare bed's sliding threshold, walled or periodic along y (issue 26; docs/validation.md, section 7d).

::

    .venv/bin/python validation/periodic_y_slip.py

Reads the archived ``validation/periodic-y-bare-bed/summary.nc`` and
``study.nc`` and prints, per geometry, the relative surface slip
(``surface_slip_ratio``) at every Gamma, the analysis's ``gamma_slide`` (the
lowest Gamma from which the slip stays above half the wall amplitude), the
Gamma where the slip crosses A/2 by linear interpolation between the grid's
neighbours, and the bed's packing fraction and depth; it draws
``validation/fig_periodic_y_slip.png`` (the study's own fig_bed_slip shows
one variant only, the walled box).
"""

import os
import sys

import numpy as np
import xarray as xr

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

from sinktilt.analysis.pipeline import DEFAULT_OPTIONS  # noqa: E402
from sinktilt.plots import style  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

STUDY = os.path.join(HERE, "periodic-y-bare-bed")
FIGURE = os.path.join(HERE, "fig_periodic_y_slip.png")


def crossing(gamma, ratio, floor):
    """The Gamma where ``ratio`` first rises through ``floor`` for good, interpolated linearly (NaN if never)."""
    above = ratio > floor
    for i in range(len(gamma) - 1, 0, -1):
        if not above[i - 1] and above[i:].all():
            g0, g1, r0, r1 = gamma[i - 1], gamma[i], ratio[i - 1], ratio[i]
            return float(g0 + (floor - r0) * (g1 - g0) / (r1 - r0))
    return float("nan")


def curves(folder=STUDY):
    """{geometry: dict(gamma, ratio, gamma_slide, crossing, packing, surface)} of the archived study."""
    study = Study(folder)
    floor = DEFAULT_OPTIONS["slip_ratio"]
    out = {}
    with xr.open_dataset(study.summary_path) as s, xr.open_dataset(study.study_path) as st:
        ratio = s["surface_slip_ratio"].mean("seed").squeeze("intruder", drop=True).load()
        slide = s["gamma_slide"].squeeze().load()
        for k, variant in enumerate(ratio["variant"].values):
            geometry = str(variant).split("=", 1)[1]
            r = ratio.isel(variant=k)
            g = r["gamma"].values
            runs = st.isel(variant=k)
            out[geometry] = {"gamma": g, "ratio": r.values, "gamma_slide": float(slide.isel(variant=k)),
                             "crossing": crossing(g, r.values, floor),
                             "packing": float(np.nanmedian(runs["bed_packing_fraction"].values)),
                             "surface": float(np.nanmedian(runs["bed_surface_z"].values))}
    return out, floor


def main():
    data, floor = curves()
    for geometry, c in data.items():
        print("%s: packing fraction %.3f, bed %.1f mm deep; gamma_slide %g; slip crosses %g A at Gamma %.2f"
              % (geometry, c["packing"], 1e3 * c["surface"], c["gamma_slide"], floor, c["crossing"]))
        print("  " + "  ".join("%g: %.3f" % (g, r) for g, r in zip(c["gamma"], c["ratio"])))
    with style.style():
        fig, ax = style.subplots(figsize=(5.5, 4.0), layout="constrained")
        for geometry, c in data.items():
            ax.plot(c["gamma"], c["ratio"], "o-", label="%s (slides from Γ = %g)" % (geometry, c["gamma_slide"]))
        ax.axhline(floor, color="0.5", ls="--", lw=0.8)
        ax.text(0.01, floor + 0.02, "sliding criterion (slip > A/2)", color="0.4", fontsize=8,
                transform=ax.get_yaxis_transform())
        ax.set_xlabel("Γ = A(2πf)²/g (dimensionless)")
        ax.set_ylabel("surface slip amplitude / wall amplitude A")
        ax.set_title("Tiny bare 3D bed (500 grains): walls or periodic along y", fontsize=9)
        ax.legend(fontsize=8)
        fig.savefig(FIGURE, metadata={"Software": None})
    print("wrote", FIGURE)


if __name__ == "__main__":
    main()
