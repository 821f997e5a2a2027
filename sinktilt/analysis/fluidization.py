"""Where the bed starts to slide: the surface layer's slip against the box.

The Coulomb picture of a dry bed shaken sideways (Clement et al., PRE 97,
022905, 2018): the bed moves with the box as a solid while the peak inertial
force stays below the bulk friction, Gamma < mu_eff, and its surface layers
slide above that.  The run script records ``surface_slip``, the mean x
displacement of the top two grain layers relative to the walls; below the
threshold it is a micrometre-sized elastic wobble, above it a slip of a
sizeable fraction of the wall amplitude every cycle.  These functions turn it
into a slip amplitude per run and a sliding threshold across Gamma.

A soft DEM bed is not rigid below the threshold either: its first shear
resonance, f0 ~ c_s / (4 H) with c_s ~ 2 d / contact_time, sits near 10 Hz for
4 mm grains, 1 ms contacts and a 10 cm bed, so at 5 Hz the surface already
wobbles elastically by a fraction of the wall amplitude A that does not
depend on Gamma.  Sliding is what makes that fraction grow: the threshold is
therefore taken on the slip amplitude divided by A.
"""

import numpy as np

from . import cycles


def slip_amplitude(time, slip, freq, n_cycles=3):
    """Half the peak-to-peak surface slip over the last whole cycles (m).

    :func:`sinktilt.analysis.cycles.oscillation_amplitude` of ``surface_slip``.
    """
    return cycles.oscillation_amplitude(time, slip, freq, n_cycles)


def sliding_threshold(gamma, ratio, floor):
    """Lowest Gamma from which the relative slip stays above ``floor``.

    Parameters
    ----------
    gamma : array
        Shaking strengths, any order.
    ratio : array
        Slip amplitude / wall amplitude of each (seed-mean if several).
    floor : float
        The ratio that counts as sliding (0.5: the surface lags the box by
        half its stroke; an elastic bed far from resonance stays near 0).

    Returns
    -------
    dict
        ``gamma_slide`` (NaN if never), ``gamma_last_solid`` (the highest Gamma
        below it, NaN if none) and ``reason``.
    """
    g = np.asarray(gamma, dtype=float)
    a = np.asarray(ratio, dtype=float)
    ok = np.isfinite(g) & np.isfinite(a)
    g, a = g[ok], a[ok]
    order = np.argsort(g)
    g, a = g[order], a[order]
    above = a > floor
    if not above.any():
        return {"gamma_slide": float("nan"), "gamma_last_solid": float(g[-1]) if g.size else float("nan"),
                "reason": "the slip never exceeds %g of the wall amplitude" % floor}
    # the first index from which every higher Gamma also slides
    first = len(g)
    for i in range(len(g) - 1, -1, -1):
        if not above[i]:
            break
        first = i
    if first == len(g):
        return {"gamma_slide": float("nan"), "gamma_last_solid": float("nan"),
                "reason": "the highest Gamma does not slide"}
    last_solid = float(g[first - 1]) if first > 0 else float("nan")
    return {"gamma_slide": float(g[first]), "gamma_last_solid": last_solid,
            "reason": "slip above %g of the wall amplitude from this Gamma on" % floor}
