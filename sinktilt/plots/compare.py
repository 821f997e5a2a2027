"""This study's values beside the paper's (:mod:`sinktilt.plots.paper_values`).

Each entry of :data:`sinktilt.plots.paper_values.PAPER_VALUES` has a function here
that measures the same quantity in the study and summary.  A value that
cannot be measured (the sweep does not reach the Γ, the analysis found no
threshold) is reported as such with the reason, never guessed.
"""

import numpy as np

from results_schema.shapes import NORING, RING

from . import data
from .aggregate import mean_and_spread
from .paper_values import PAPER_VALUES

#: A study Γ counts as "the paper's Γ" when it is this close to it.
GAMMA_TOLERANCE = 0.15
DASH = "—"


def fmt(value, digits=3):
    """A number with ``digits`` significant digits, or a dash for NaN/None."""
    if value is None:
        return DASH
    try:
        value = float(value)
    except (TypeError, ValueError):
        return str(value)
    if not np.isfinite(value):
        return DASH
    return "%.*g" % (digits, value)


def _threshold(summary, name, intruder):
    value = data.scalar(summary, name, intruder)
    if np.isfinite(value):
        return value, ""
    reason = data.text(summary, name + "_reason", intruder)
    if data.get(summary, name) is None:
        reason = "summary.nc has no %s" % name
    return float("nan"), reason or "not found by the analysis"


def _means(summary, name, intruder):
    if intruder not in data.intruders(summary):
        return None
    mean, _ = mean_and_spread(summary, name, intruder)
    return mean


def _tilt_means(summary, intruder):
    """Seed-mean final folded tilt, and a note; the raw tilt for a summary without the folded one."""
    folded = _means(summary, "final_tilt_folded", intruder)
    if folded is not None:
        return folded, "folded"
    return _means(summary, "final_tilt", intruder), "raw tilt: summary.nc has no final_tilt_folded"


def _with(note, extra):
    return "; ".join(n for n in (note, extra) if n)


def _at_gamma(summary, values, target):
    """(Γ, value) at the study Γ nearest ``target`` with a finite value, and a note."""
    if values is None:
        return float("nan"), float("nan"), "no data"
    g = data.gammas(summary)
    finite = np.isfinite(values)
    if not finite.any():
        return float("nan"), float("nan"), "no finite value"
    idx = np.where(finite)[0][np.argmin(np.abs(g[finite] - target))]
    note = "at Γ = %s" % fmt(g[idx])
    if abs(g[idx] - target) > GAMMA_TOLERANCE:
        note += " (Γ = %s is not in the sweep)" % fmt(target)
    return float(g[idx]), float(values[idx]), note


def _difference(entry, value):
    if not np.isfinite(value):
        return DASH
    if entry.kind == "range":
        low = entry.low if entry.low is not None else -np.inf
        high = entry.high if entry.high is not None else np.inf
        if low <= value <= high:
            return "0 (inside)"
        return "%+.3g (outside)" % (value - low if value < low else value - high)
    return "%+.3g" % (value - entry.value)


def _row(entry, this, difference, note=""):
    units = {"degree": "°", "1": "", "": ""}.get(entry.units, " " + entry.units)
    return dict(key=entry.key, quantity=entry.quantity, this=this + (units if this != DASH and units else ""),
                paper=entry.paper, difference=difference, source=entry.source, note=note)


def _value_row(entry, value, note=""):
    return _row(entry, fmt(value), _difference(entry, value), note)


# ------------------------------------------------------------ the measures
def _onset_noring(study, summary, entry):
    value, reason = _threshold(summary, "gamma_onset", NORING)
    return _value_row(entry, value, reason)


def _plateau_noring(study, summary, entry):
    value, reason = _threshold(summary, "gamma_plateau", NORING)
    return _value_row(entry, value, reason)


def _plateau_ring(study, summary, entry):
    value, reason = _threshold(summary, "gamma_plateau", RING)
    if RING not in data.intruders(summary):
        return _row(entry, DASH, DASH, "no Ring runs")
    top = float(np.max(data.gammas(summary)))
    if np.isfinite(value):
        agrees = value > entry.low
        return _row(entry, "plateau at Γ = %s" % fmt(value), "agrees" if agrees else "differs",
                    "the paper sees none up to Γ = %s" % fmt(entry.low))
    return _row(entry, "none up to Γ = %s" % fmt(top), "agrees" if top <= entry.low else "agrees (wider range)",
                reason)


def _tilt_onset_ring(study, summary, entry):
    value, reason = _threshold(summary, "gamma_tilt_onset", RING)
    return _value_row(entry, value, reason)


def _tilt_plateau_ring(study, summary, entry):
    value, reason = _threshold(summary, "gamma_tilt_plateau", RING)
    return _value_row(entry, value, reason)


def _tilt_noring_max(study, summary, entry):
    tilt, kind = _tilt_means(summary, NORING)
    if tilt is None or not np.isfinite(tilt).any():
        return _value_row(entry, float("nan"), "no No-ring final tilt")
    idx = int(np.nanargmax(tilt))
    return _value_row(entry, float(tilt[idx]), _with("at Γ = %s" % fmt(data.gammas(summary)[idx]), kind))


def _tilt_ring_top(study, summary, entry):
    tilt, kind = _tilt_means(summary, RING)
    if tilt is None or not np.isfinite(tilt).any():
        return _value_row(entry, float("nan"), "no Ring final tilt")
    idx = int(np.where(np.isfinite(tilt))[0][-1])
    return _value_row(entry, float(tilt[idx]), _with("at Γ = %s" % fmt(data.gammas(summary)[idx]), kind))


def _tilt_noring_125(study, summary, entry):
    tilt, kind = _tilt_means(summary, NORING)
    _, value, note = _at_gamma(summary, tilt, 1.25)
    return _value_row(entry, value, _with(note, kind))


def _ring_tilt_1s(study, summary, entry):
    if RING not in data.intruders(study) or data.get(study, "tilt") is None:
        return _value_row(entry, float("nan"), "no Ring tilt series")
    ok = data.ok_runs(study).sel(intruder=RING)
    t = np.asarray(study["time"].values, dtype=float)
    if t.size == 0 or t.max() < 1.0 - 1e-9:
        return _value_row(entry, float("nan"), "the runs are shorter than 1 s")
    at = int(np.argmin(np.abs(t - 1.0)))
    # the tilt 1 s in, averaged over the completed seeds of each Γ
    values = study["tilt"].sel(intruder=RING).isel(time=at).where(ok)
    counts = np.isfinite(values.values).sum(axis=-1)
    means = np.where(counts > 0, np.nansum(values.values, axis=-1) / np.maximum(counts, 1), np.nan)
    g_study = data.gammas(study)
    # _at_gamma works on the summary's Γ; the study's are the same coordinate
    finite = np.isfinite(means)
    if not finite.any():
        return _value_row(entry, float("nan"), "no completed Ring run")
    idx = np.where(finite)[0][np.argmin(np.abs(g_study[finite] - 1.24))]
    note = "at Γ = %s, t = %s s" % (fmt(g_study[idx]), fmt(t[at]))
    if abs(g_study[idx] - 1.24) > GAMMA_TOLERANCE:
        note += " (Γ = 1.24 is not in the sweep)"
    return _value_row(entry, float(means[idx]), note)


def _noring_full_sink(study, summary, entry):
    height = data.intruder_height(study, NORING)
    depth = _means(summary, "final_depth", NORING)
    if height is None or depth is None:
        return _value_row(entry, float("nan"), "no No-ring depth or intruder height")
    _, value, note = _at_gamma(summary, depth / height, 1.24)
    return _value_row(entry, value, note + "; H = %s mm" % fmt(1e3 * height))


def _ring_sinks_less(study, summary, entry):
    if RING not in data.intruders(summary) or NORING not in data.intruders(summary):
        return _row(entry, DASH, DASH, "needs both intruders")
    ring, ring_s = mean_and_spread(summary, "final_depth", RING)
    noring, noring_s = mean_and_spread(summary, "final_depth", NORING)
    if ring is None or noring is None:
        return _row(entry, DASH, DASH, "needs the final depth of both intruders")
    g = data.gammas(summary)
    onset = np.nanmax([data.scalar(summary, "gamma_onset", n) for n in (NORING, RING)] + [-np.inf])
    use = np.isfinite(ring) & np.isfinite(noring) & (g >= (onset if np.isfinite(onset) else -np.inf))
    if not use.any():
        return _row(entry, DASH, DASH, "no Γ above the onset with both intruders")
    # a difference within the seeds' spread counts as equal, not as less
    margin = np.hypot(np.nan_to_num(ring_s), np.nan_to_num(noring_s))
    less = int(np.sum((ring < noring - margin)[use]))
    more = int(np.sum((ring > noring + margin)[use]))
    n = int(use.sum())
    verdict = "agrees" if less == n else ("partly" if less > more else "differs")
    where = "Γ ≥ %s (the larger onset)" % fmt(onset) if np.isfinite(onset) else "all Γ"
    return _row(entry, "less at %d, equal within the spread at %d, more at %d of %d Γ" % (less, n - less - more,
                                                                                       more, n),
                verdict, where)


def _rank(values):
    order = np.argsort(values, kind="mergesort")
    ranks = np.empty(len(values))
    ranks[order] = np.arange(len(values))
    return ranks


def _sink_time_grows(study, summary, entry):
    times = _means(summary, "sink_time", NORING)
    if times is None:
        return _row(entry, DASH, DASH, "no No-ring sink time")
    g = data.gammas(summary)
    onset = data.scalar(summary, "gamma_onset", NORING)
    use = np.isfinite(times) & (g >= (onset if np.isfinite(onset) else -np.inf))
    if use.sum() < 3:
        return _row(entry, DASH, DASH, "fewer than 3 Γ with a sink time above the onset")
    # Spearman rank correlation: monotone growth without assuming a shape
    rho = float(np.corrcoef(_rank(g[use]), _rank(times[use]))[0, 1])
    verdict = "agrees" if rho > 0.5 else ("differs" if rho < 0 else "unclear")
    return _row(entry, "rank correlation with Γ %s" % fmt(rho, 2), verdict,
                "over %d Γ ≥ onset; %s to %s s" % (int(use.sum()), fmt(np.nanmin(times[use])),
                                                    fmt(np.nanmax(times[use]))))


def _sink_over_tilt(study, summary, entry):
    sink = data.run_values(summary, "sink_time", RING)
    tilt = data.run_values(summary, "tilt_time", RING)
    if sink is None or tilt is None:
        return _value_row(entry, float("nan"), "no Ring sink or tilt time")
    s = np.asarray(sink.values, dtype=float).ravel()
    t = np.asarray(tilt.values, dtype=float).ravel()
    use = np.isfinite(s) & np.isfinite(t) & (t > 0)
    if not use.any():
        return _value_row(entry, float("nan"), "no Ring run with both times")
    return _value_row(entry, float(np.median(s[use] / t[use])), "median over %d runs" % int(use.sum()))


_MEASURES = {
    "onset_noring": _onset_noring,
    "plateau_noring": _plateau_noring,
    "plateau_ring": _plateau_ring,
    "tilt_onset_ring": _tilt_onset_ring,
    "tilt_plateau_ring": _tilt_plateau_ring,
    "tilt_noring_max": _tilt_noring_max,
    "tilt_ring_2d": _tilt_ring_top,
    "tilt_noring_2d": _tilt_noring_125,
    "ring_tilt_1s": _ring_tilt_1s,
    "noring_full_sink": _noring_full_sink,
    "ring_sinks_less": _ring_sinks_less,
    "noring_sink_time_grows": _sink_time_grows,
    "ring_sink_over_tilt_time": _sink_over_tilt,
}


def compare(study, summary):
    """This study's value of every paper value, with the difference.

    Parameters
    ----------
    study, summary : xarray.Dataset

    Returns
    -------
    list of dict
        One per :data:`PAPER_VALUES` entry, in order, with keys ``key``,
        ``quantity``, ``this``, ``paper``, ``difference``, ``source``,
        ``note`` (all text).
    """
    rows = []
    for key, entry in PAPER_VALUES.items():
        try:
            rows.append(_MEASURES[key](study, summary, entry))
        except (KeyError, ValueError, IndexError) as err:
            # one quantity the store cannot give must not sink the report
            rows.append(_row(entry, DASH, DASH, "could not be measured: %s" % err))
    return rows
