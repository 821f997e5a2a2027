"""The report's section on Eq. 10 and Eq. 12 fitted from the start of the shaking, per intruder and Γ (issue 30).

It tabulates the summary's ``start_fit_*`` and ``p_scan_*`` values
(:func:`sinktilt.analysis.sink_fit.fits_to_topple`): the seeds' median of
each constant over the runs it fitted, and how many runs bound p.  The
paper gives no numbers for a and b (its Fig. 9 shows the fits as curves
only), so nothing stands beside them; the paper's own reading of p
("indifferent for Γ ≤ 1") is what the last columns test.
"""

import numpy as np

from sinktilt.analysis import sink_fit

from . import data
from .compare import DASH, fmt

TITLE = "## Eq. 10 and Eq. 12 fitted from the start of the shaking"

#: the summary variables the table reads
VARIABLES = ("start_fit_h_eq", "start_fit_rate", "start_fit_b", "start_fit_n", "start_fit_rms",
             "start_fit_reason", "p_scan_best", "p_scan_low", "p_scan_high", "included")


def _median(values, scale=1.0, digits=3):
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return fmt(scale * float(np.median(values)), digits) if values.size else DASH


def _p_text(best, low, high):
    """``k with a p; indifferent in m; p = 0 best in j`` over one cell's seeds."""
    have = np.isfinite(best)
    if not have.any():
        return DASH
    indifferent = int(np.sum(have & sink_fit.indifferent(low, high)))
    return "%d; %d; %d" % (int(have.sum()), indifferent, int(np.sum(have & (best == 0.0))))


def rows(summary):
    """One row a (intruder, Γ): the medians over the runs fitted, and the p counts.

    Parameters
    ----------
    summary : xarray.Dataset
        One variant's summary (:func:`sinktilt.plots.data.first_of_extra_dims`).

    Returns
    -------
    list of tuple
        (intruder, Γ, runs fitted / analysed, h_eq mm, rate 1/s, b mm/s, n,
        rms mm, the p counts), as text.
    """
    out = []
    for intr in data.intruders(summary):
        for g in data.gammas(summary):
            at = summary.sel(intruder=intr, gamma=g)
            analysed = int(np.sum(at["included"].values))
            value = dict((n, np.atleast_1d(at[n].values).astype(float))
                         for n in VARIABLES if n not in ("start_fit_reason", "included"))
            out.append((data.intruder_name(intr), fmt(g), "%d/%d" % (int(np.isfinite(value["start_fit_h_eq"]).sum()), analysed),
                        _median(value["start_fit_h_eq"], 1e3), _median(value["start_fit_rate"]), _median(value["start_fit_b"], 1e3),
                        _median(value["start_fit_n"], digits=2), _median(value["start_fit_rms"], 1e3, 2),
                        _p_text(value["p_scan_best"], value["p_scan_low"], value["p_scan_high"])))
    return out


def _reasons(summary):
    """The reasons a run has no fit, with their counts, over the analysed runs."""
    analysed = summary["included"].values.astype(bool)
    texts = [str(t).split(" (")[0] for t in np.asarray(summary["start_fit_reason"].values)[analysed] if str(t)]
    return ["- %d run%s: %s" % (texts.count(t), "" if texts.count(t) == 1 else "s", t) for t in sorted(set(texts))]


def lines(summary, table):
    """The section's Markdown lines.

    Parameters
    ----------
    summary : xarray.Dataset
        One variant's summary.
    table : callable
        The report's table writer, ``table(header, rows) -> lines``.

    Returns
    -------
    list of str
    """
    out = [TITLE, ""]
    absent = [n for n in VARIABLES if data.get(summary, n) is None]
    if absent:
        return out + ["Not in this summary (%s): it was analysed before `run.py analyze` kept these fits. "
                      "`run.py analyze --out DIR` adds them." % ", ".join(absent), ""]
    out += ["Eq. 10 (p = 0) fitted to the whole-cycle means from the start of the shaking, the walls' ramp on "
            "the shaking clock, a toppled run cut at its topple; the median over the runs fitted. The paper "
            "gives no numbers for a and b to set beside these. The last column counts, over the same runs, "
            "those with an Eq. 12 p (each p fitted the same way), those whose 95 % interval holds all of "
            "[0, 1] (the paper's \"indifferent to p\" for Γ ≤ 1), and those whose best p is 0.", ""]
    out += table(("intruder", "Γ", "fitted", "h_eq [mm]", "b/h_eq [1/s]", "b [mm/s]", "n", "rms [mm]",
                  "with a p; indifferent; best p = 0"), rows(summary))
    reasons = _reasons(summary)
    if reasons:
        out += ["", "Why the others have no fit:", ""] + reasons
    return out + [""]
