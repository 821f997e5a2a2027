"""Per-Γ means and spreads across seeds of the summary's per-run values."""

import numpy as np

from . import data


def mean_and_spread(summary, name, intruder):
    """Per-Γ mean and spread of a per-run summary variable for one intruder.

    Uses the summary's ``<name>_mean`` and ``<name>_spread`` when present,
    else computes them over the included seeds (spread: standard deviation).

    Returns
    -------
    mean, spread : numpy.ndarray or None
        Over the summary's gamma, in stored units; None if neither the
        aggregate nor the per-run variable exists.
    """
    mean = data.get(summary, name + "_mean")
    spread = data.get(summary, name + "_spread")
    runs = data.run_values(summary, name, intruder)
    if mean is not None and intruder in data.intruders(summary):
        m = np.asarray(mean.sel(intruder=intruder).values, dtype=float)
    elif runs is not None:
        m = _nanmean(np.asarray(runs.values, dtype=float))
    else:
        return None, None
    if spread is not None and intruder in data.intruders(summary):
        s = np.asarray(spread.sel(intruder=intruder).values, dtype=float)
    elif runs is not None:
        s = _nanstd(np.asarray(runs.values, dtype=float))
    else:
        s = np.full_like(m, np.nan)
    return m, s


def _nanmean(values):
    count = np.isfinite(values).sum(axis=-1)
    total = np.where(np.isfinite(values), values, 0.0).sum(axis=-1)
    return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def _nanstd(values):
    mean = _nanmean(values)[..., None]
    dev = np.where(np.isfinite(values), (values - mean) ** 2, 0.0)
    count = np.isfinite(values).sum(axis=-1)
    return np.where(count > 1, np.sqrt(dev.sum(axis=-1) / np.maximum(count - 1, 1)), np.nan)


#: the measures that cannot go below a value (a tilt or a rotation, below 0 degree): their intervals stop there
LOWER_BOUNDS = {"final_tilt_folded": 0.0, "final_tilt": 0.0, "final_rotation_folded": 0.0, "max_rotation": 0.0,
                "max_tilt_raw": 0.0}


def error_bars(name, mean, ci):
    """``yerr`` (2, n) of a mean ± its 95 % half-width, the lower arm cut at ``name``'s bound.

    A symmetric interval of a folded tilt near 0 would reach below 0, which
    the measure cannot; the interval is drawn as far as the bound.  A NaN
    half-width draws no bar.
    """
    mean, ci = np.asarray(mean, float), np.asarray(ci, float)
    ci = np.where(np.isfinite(ci), ci, 0.0)
    lower = ci
    if name in LOWER_BOUNDS:
        lower = np.clip(np.minimum(ci, mean - LOWER_BOUNDS[name]), 0.0, None)
        lower = np.where(np.isfinite(lower), lower, 0.0)
    return np.vstack([lower, ci])


def mean_and_ci95(summary, name, intruder):
    """Per-Γ seed mean and 95 % confidence half-width of a per-run summary variable.

    Returns
    -------
    mean, ci95 : numpy.ndarray or None
        From the summary's ``<name>_mean`` and ``<name>_ci95``, in stored
        units; None if the summary lacks either or the intruder.
    """
    mean = data.get(summary, name + "_mean")
    ci = data.get(summary, name + "_ci95")
    if mean is None or ci is None or intruder not in data.intruders(summary):
        return None, None
    return (np.asarray(mean.sel(intruder=intruder).values, dtype=float),
            np.asarray(ci.sel(intruder=intruder).values, dtype=float))
