"""The report's section on each cell's regime predicted from the inputs alone, against the measured one (issue 30).

The predictions are :mod:`sinktilt.analysis.regime_prediction`'s: the
immersion from the sinking predictor fitted on the shape's other Γ, and
the rules that take it.  The section says plainly when a study cannot be
predicted (too few Γ of a shape, no sliding onset), instead of leaving it
out.
"""

import math

from sinktilt.analysis import predicted_immersion, regime_map, regime_prediction

from .compare import DASH
from .regime_map import MODEL_NAMES, foundation_label, gamma_slide_of, largest_parameter

TITLE = "## The regime predicted from the inputs, against the measured one"


def _share(value):
    return DASH if not math.isfinite(value) else "%.0f %%" % (100.0 * value)


def lines(study, summary, table):
    """The section's Markdown lines for a whole store.

    Parameters
    ----------
    study, summary : xarray.Dataset
        The whole store (every variant).
    table : callable
        The report's table writer, ``table(header, rows) -> lines``.

    Returns
    -------
    list of str
        Empty for a store without a map (no run of a known shape).
    """
    if any(n not in summary for n in ("regime", "fraction_tilted", "final_immersion")) or "provenance" not in study:
        return []
    width = largest_parameter(study, "intruder_diameter")
    member = largest_parameter(study, "grain_diameter")
    slide = gamma_slide_of(summary)
    rows = regime_map.regime_table(study, summary)
    if not any(r["seeds"] for r in rows):
        return []
    out = [TITLE, ""]
    most = max(len({r["gamma"] for r in rows if (r["aspect"], r["feet"]) == (a, f)}) for a, f in
               {(r["aspect"], r["feet"]) for r in rows})
    if most < predicted_immersion.MIN_GAMMAS:
        return out + ["No prediction: the sinking predictor needs %d Γ of a shape (3 to fit its constants, one held "
                      "out at a time); this study has at most %d. A study over more Γ gets each cell's regime "
                      "predicted here from its shape, Γ, the walls' ramp and the settled start alone."
                      % (predicted_immersion.MIN_GAMMAS, most), ""]
    if not math.isfinite(slide):
        return out + ["No prediction: the summary has no sliding onset `gamma_slide`, which every rule takes.", ""]
    predicted_immersion.add_to_rows(rows, study, summary)
    cells, rules, fitted = regime_prediction.predict_cells(rows, slide, width, member)
    if not cells:
        return out + ["No prediction: no judged cell has a predicted immersion.", ""]
    out += ["Each cell's immersion s is predicted, not measured: the sinking predictor "
            "(`sinktilt/analysis/sink_predictor.py`) fitted on the shape's other Γ and run at this one from the "
            "walls' ramp, added to the immersion at the start of shaking "
            "(`sinktilt/analysis/predicted_immersion.py`). No rule sees the cell's own outcome. The floating "
            "diagnostic has no parameter: the body topples where it would float unstable at s "
            "(6 s (1 − s) (H/W)² > 1). The two models (docs/regime.md) have their one parameter fitted on the "
            "H/W = 1 cells fed the same predicted s, so on those cells they are fitted, not predicted. Measured: "
            "the majority of the cell's seeds. Γ_s = %g." % slide, ""]
    names = [regime_prediction.FLOATING_DIAGNOSTIC] + sorted(fitted)
    heads = ["floating diagnostic (no parameter)"] + ["%s (%s = %.2f)" % (MODEL_NAMES[k], fitted[k]["symbol"],
                                                                          fitted[k]["value"]) for k in sorted(fitted)]
    shapes = regime_map.blocks(cells, width, member)
    body = []
    for i, (r, b) in enumerate(zip(cells, shapes)):
        body.append(("%g" % r["aspect"], foundation_label(r["feet"], int(round(width / member))), "%g" % r["gamma"],
                     "%d" % r["seeds"], r["regime"] or DASH, "%.2f" % (r["predicted_immersion"] / b.total_height))
                    + tuple(rules[n][i] for n in names))
    out += table(("H/W", "foundation", "Γ", "seeds", "measured (majority)", "predicted s / H") + tuple(heads), body)
    out += ["", "Right on tilted (tilts or topples) and on toppled, against the cells' majority of seeds, over the "
            "%d cells with a prediction:" % len(cells), ""]
    score_rows = []
    for name in rules:
        tilted, toppled, n = regime_prediction.score(cells, rules[name])
        label = name if name not in MODEL_NAMES else "%s, %s = %.2f fitted on H/W = 1" % (
            MODEL_NAMES[name], fitted[name]["symbol"], fitted[name]["value"])
        score_rows.append((label, _share(tilted), _share(toppled)))
    out += table(("rule", "right on tilted", "right on toppled"), score_rows) + [""]
    return out
