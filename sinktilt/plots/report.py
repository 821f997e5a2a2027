"""The study report: ``DIR/report.md`` and ``DIR/report.html``.

Written from the store alone (``study.nc``, ``summary.nc`` and the figures
already in ``DIR/figures``): this study beside the paper's values, the
thresholds, a summary table, sink vs tilt by seeds (immersion, folded tilt,
the fractions of seeds that tilt and topple, the regimes), whether the
rotations still change at the end of the runs, the figures, what failed, and
the provenance.
The runs counted, listed as failed and described in the provenance are the
sweep's, over the whole study: a cell with status 'absent' is no run
(:func:`sinktilt.plots.data.design_runs`).  The tables, like the figures, show one
variant of a study that varies more than intruder, Γ and seed, and say which.
The same store gives the same bytes (no generation time, fixed ordering and
number formats).
"""

import json
import os
from collections import OrderedDict

import numpy as np

from results_schema import states
from results_schema.atomic import write_text
from results_schema.study_folder import Study
from sinktilt.analysis import final as fin
from sinktilt.analysis import regime as reg

from . import FIGURES, data, figure_files, prediction_section, start_fit_section
from .aggregate import mean_and_spread
from .compare import DASH, compare, fmt
from .markdown_html import to_html
from .phase import REGIME_MARKERS


#: Provenance keys shown in the report, with their headings.
_PROVENANCE_KEYS = OrderedDict([
    ("yade_version", "YADE version"),
    ("git_commit", "git commit"),
    ("script_sha256", "SHA-256 of yade_scripts/shake.py"),
    ("host", "host"),
])
#: Summary variables whose criterion attributes are listed.
_CRITERIA_VARS = ("final_depth", "final_immersion", "final_tilt", "final_tilt_folded", "regime",
                  "fraction_tilted", "fraction_toppled", "startup_end", "sink_after_startup", "sink_time", "tilt_time", "sink_time_cyclic", "tilt_time_cyclic",
                  "initial_sink_velocity", "final_rotation_rate", "fit_p0_a", "fit_p0_h0", "best_p", "start_fit_h_eq",
                  "p_scan_best", "included", "gamma_onset",
                  "gamma_immersion_onset", "gamma_onset_fit", "alpha", "gamma_plateau", "gamma_tilt_onset",
                  "gamma_tilt_plateau")
_CRITERIA_ATTRS = ("criterion", "method", "rule", "comment", "description")


def _cell(text):
    """Text safe inside a Markdown table cell."""
    return str(text).replace("|", "\\|").replace("\n", " ")


def _table(header, rows):
    lines = ["| " + " | ".join(_cell(h) for h in header) + " |",
             "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return lines


def _json_list(text):
    """A JSON list attribute as a list of str ([] if absent or not JSON)."""
    if text is None:
        return []
    if isinstance(text, (list, tuple, np.ndarray)):
        return [str(t) for t in text]
    try:
        value = json.loads(str(text))
    except ValueError:
        return [t for t in str(text).replace(",", " ").split() if t]
    if isinstance(value, list):
        return [v if isinstance(v, str) else _describe_run(v) for v in value]
    return [str(value)]


def _describe_run(entry):
    """One excluded-run record (dict) as text: id, coordinates, reason."""
    if not isinstance(entry, dict):
        return json.dumps(entry, sort_keys=True)
    coords = ", ".join("%s %s" % (k, entry[k]) for k in sorted(entry)
                       if k not in ("run_id", "reason", "status"))
    text = str(entry.get("run_id", "?"))
    if coords:
        text += " (%s)" % coords
    if entry.get("reason"):
        text += ": %s" % entry["reason"]
    return text


def _runs(study):
    """Every run of the sweep in the study, done or not (absent cells are no runs).

    Returns
    -------
    list of tuple
        (intruder, gamma, seed, status, run_id, provenance dict, where), in
        the order intruder (No-ring first), gamma, seed, then the other run
        dimensions; ``where`` is the value of those (the ``variant`` label,
        or an older study's other parameters), '' when there are none.
    """
    status = data.get(study, "status")
    run_id = data.get(study, "run_id")
    prov = data.get(study, "provenance")
    cells = status if status is not None else study["depth"].isel(time=0, drop=True)
    extra = [d for d in cells.dims if d not in ("intruder", "gamma", "seed")]
    order = ("intruder", "gamma", "seed") + tuple(extra)
    design = data.design_runs(study).transpose(*order).values if status is not None else None

    def values(da):
        return None if da is None else da.transpose(*order).values

    status_v, id_v, prov_v = values(status), values(run_id), values(prov)
    labels = [str(v) for v in study["intruder"].values]
    gammas = data.gammas(study)
    out = []
    for intr in data.intruders(study):
        i = labels.index(intr)
        for idx in np.ndindex(*cells.transpose(*order).shape[1:]):
            cell = (i,) + idx
            if design is not None and not design[cell]:
                continue
            where = ", ".join(str(study[d].values[j]) if d in study.coords else str(j)
                              for d, j in zip(extra, idx[2:]))
            out.append((intr, float(gammas[idx[0]]), study["seed"].values[idx[1]].item(),
                        str(status_v[cell]) if status_v is not None else str(states.OK),
                        str(id_v[cell]) if id_v is not None else "",
                        data.provenance_record(prov_v[cell]) if prov_v is not None else {}, where))
    return out


def _spread_text(mean, spread, digits=3):
    if not np.isfinite(mean):
        return DASH
    if np.isfinite(spread):
        return "%s ± %s" % (fmt(mean, digits), fmt(spread, 2))
    return fmt(mean, digits)


# --------------------------------------------------------------- sections
def _header(study, summary, out_dir, runs):
    """The title, the count of the sweep's runs by status (``runs``: :func:`_runs`), the sweep."""
    counts = OrderedDict()
    for run in runs:
        counts[run[3]] = counts.get(run[3], 0) + 1
    status = ", ".join("%d %s" % (n, s) for s, n in sorted(counts.items()))
    title = str(study.attrs.get("title", "")) or "sinktilt study"
    lines = ["# sinktilt report: %s" % title, "",
             # no path: a copy of the store elsewhere gives the same report
             "Preset `%s`, schema version %s, made by model version %s; %d runs (%s)."
             % (study.attrs.get("preset", "?"), study.attrs.get("schema_version", "?"),
                # studies collected before the attribute existed were all made by model 1
                study.attrs.get("model_version", 1), len(runs), status or "none"), "",
             "Everything below is regenerated from `study.nc`, `summary.nc` and `snapshots/` by "
             "`python run.py figures --out DIR` and `python run.py report --out DIR`.", ""]
    note = study.attrs.get(data.EXTRA_DIMS_NOTE)
    if note:
        lines += ["**The study varies more than intruder, Γ and seed; the figures and tables show only %s.**"
                  % note, ""]
    lines += _sweep_lines(study.attrs.get("sweep", ""))
    return lines


def _sweep_lines(sweep):
    """The study's sweep attribute as a few readable lines."""
    if not sweep:
        return []
    try:
        spec = json.loads(str(sweep))
    except ValueError:
        spec = None
    if not isinstance(spec, dict):
        return ["Sweep: `%s`" % str(sweep).replace("`", "'"), ""]
    lines = []
    if spec.get("name") or spec.get("title"):
        lines.append("- Sweep `%s` (%s): %s" % (spec.get("name", "?"), spec.get("kind", "?"), spec.get("title", "")))
    if spec.get("source"):
        lines.append("- Defined in `%s`" % os.path.basename(str(spec["source"])))
    inner = spec.get("spec") if isinstance(spec.get("spec"), dict) else spec
    base = inner.get("base")
    if isinstance(base, dict) and base:
        lines.append("- Set for every run: %s" % ", ".join("%s = %s" % (k, json.dumps(base[k], sort_keys=True))
                                                           for k in sorted(base)))
    for product in inner.get("product", []) or []:
        if isinstance(product, dict):
            lines.append("- Product of: %s" % "; ".join("%s in %s" % (k, json.dumps(v)) for k, v in product.items()))
    if inner.get("runs"):
        lines.append("- Plus %d explicit runs" % len(inner["runs"]))
    if not lines:
        lines.append("Sweep: `%s`" % json.dumps(spec, sort_keys=True))
    return lines + [""]


def _comparison(study, summary):
    rows = [(r["quantity"], r["this"], r["paper"], r["difference"], r["source"], r["note"] or "")
            for r in compare(study, summary)]
    return (["## This study beside the paper", "",
             "The paper's values are in `sinktilt/plots/paper_values.py` (from `physics.md`). Its experiments "
             "use a 3D bed of 140 µm beads and 44 mm cylinders, its DEM a quasi-2D slab of 4 mm spheres; "
             "this study's bed and intruder are in *Provenance* below. Differences are this study minus "
             "the paper (for a range: the distance outside it).", ""]
            + _table(("quantity", "this study", "paper", "difference", "paper's source", "note"), rows) + [""])


def _thresholds(summary):
    names = data.intruders(summary)
    rows = []
    alpha_units = data.display(0.0, data.units_of(data.get(summary, "alpha"), "m"))[1]
    for intr in names:
        notes = []
        cells = [data.intruder_name(intr)]
        for var in ("gamma_onset", "gamma_onset_fit", "alpha", "gamma_plateau", "gamma_tilt_onset",
                    "gamma_tilt_plateau"):
            value = data.scalar(summary, var, intr)
            spread = data.scalar(summary, var + "_spread", intr)
            if not np.isfinite(spread):
                spread = data.scalar(summary, var + "_err", intr)
            if var == "alpha":
                units = data.units_of(data.get(summary, "alpha"), "m")
                value, _ = data.display(value, units)
                spread, _ = data.display(spread, units)
            cells.append(_spread_text(value, spread))
            reason = data.text(summary, var + "_reason", intr)
            if var == "gamma_onset_fit" and not reason:
                reason = data.text(summary, "alpha_reason", intr)
            if reason and reason != "nan" and not np.isfinite(value):
                notes.append("%s: %s" % (var, reason))
            elif data.get(summary, var) is None:
                notes.append("%s: not in summary.nc" % var)
        cells.append("; ".join(notes))
        rows.append(cells)
    return (["## Thresholds found by the analysis", "",
             "± is the spread of the per-seed estimates (for the Eq. 1 fit: its 1-sigma error). "
             "The rules are in *Criteria of the analysis* below.", ""]
            + _table(("intruder", "sinking onset Γ*", "Eq. 1 onset Γ*", "Eq. 1 slope α [%s]" % alpha_units,
                      "depth plateau Γ", "tilt onset Γ", "tilt saturation Γ", "notes"), rows) + [""])


def _summary_table(study, summary):
    rows = []
    ok = data.ok_runs(study)
    design = data.design_runs(study)
    amplitude = data.get(study, "amplitude")
    for intr in data.intruders(summary):
        height = data.intruder_height(study, intr)
        depth, depth_s = mean_and_spread(summary, "final_depth", intr)
        tilt, tilt_s = mean_and_spread(summary, "final_tilt", intr)
        sink, sink_s = mean_and_spread(summary, "sink_time", intr)
        ttime, ttime_s = mean_and_spread(summary, "tilt_time", intr)
        nan = np.full(data.gammas(summary).shape, np.nan)
        depth, depth_s, tilt, tilt_s, sink, sink_s, ttime, ttime_s = [
            v if v is not None else nan for v in (depth, depth_s, tilt, tilt_s, sink, sink_s, ttime, ttime_s)]
        for j, g in enumerate(data.gammas(summary)):
            n_ok = int(ok.sel(intruder=intr, gamma=g).sum()) if intr in data.intruders(study) else 0
            n_all = int(design.sel(intruder=intr, gamma=g).sum()) if intr in data.intruders(study) else 0
            dh = depth[j] / height if height else float("nan")
            amp = DASH
            if amplitude is not None and "gamma" in amplitude.dims:
                amp = fmt(1e3 * float(amplitude.sel(gamma=g).values))
            rows.append((data.intruder_name(intr), fmt(g), amp, "%d/%d" % (n_ok, n_all),
                         _spread_text(1e3 * depth[j], 1e3 * depth_s[j]), fmt(dh, 2),
                         _spread_text(tilt[j], tilt_s[j]), _spread_text(sink[j], sink_s[j]),
                         _spread_text(ttime[j], ttime_s[j])))
    return (["## Summary per intruder and Γ", "",
             "Mean ± spread across the seeds the analysis included; θ_f is the raw tilt of the axis (the "
             "folded tilt and the regimes are in *Sink vs tilt by seeds* below).", ""]
            + _table(("intruder", "Γ", "A [mm]", "runs ok", "Δh [mm]", "Δh/H", "raw θ_f [°]", "sink time [s]",
                      "tilt time [s]"), rows) + [""])


#: Summary variables of the sink-vs-tilt table.
_SEED_TABLE_VARS = ("n_seeds", "final_immersion_mean", "final_immersion_ci95", "final_tilt_folded_mean",
                    "final_tilt_folded_ci95", "fraction_tilted", "fraction_tilted_lo", "fraction_tilted_hi",
                    "fraction_toppled", "fraction_toppled_lo", "fraction_toppled_hi", "regime")


def _ci_text(mean, ci, scale=1.0):
    """``mean ± ci95`` (the half-width), or the mean alone with one seed."""
    return _spread_text(scale * mean, scale * ci)


def _fraction_text(frac, lo, hi):
    if not np.isfinite(frac):
        return DASH
    return "%s [%s, %s]" % (fmt(frac, 2), fmt(lo, 2), fmt(hi, 2))


def _regime_counts(summary, intr, g):
    """The regimes of the seeds of one (intruder, Γ), as counts in the rule's order."""
    values = [str(v) for v in np.atleast_1d(summary["regime"].sel(intruder=intr, gamma=g).values)]
    counts = ["%d %s" % (reg.count(values, None, r)[0], r) for r in REGIME_MARKERS if r in values]
    return ", ".join(counts) or DASH


def _seed_table(summary):
    absent = [n for n in _SEED_TABLE_VARS if data.get(summary, n) is None]
    lines = ["## Sink vs tilt by seeds", ""]
    if absent:
        return lines + ["`summary.nc` lacks %s (made by an older analysis: rerun `python run.py analyze --out DIR`)."
                        % ", ".join("`%s`" % n for n in absent), ""]
    rows = []
    for intr in data.intruders(summary):
        def at(name, g):
            return float(summary[name].sel(intruder=intr, gamma=g).values)

        for g in data.gammas(summary):
            rows.append((data.intruder_name(intr), fmt(g), "%d" % at("n_seeds", g),
                         _ci_text(at("final_immersion_mean", g), at("final_immersion_ci95", g), 1e3),
                         _ci_text(at("final_tilt_folded_mean", g), at("final_tilt_folded_ci95", g)),
                         _fraction_text(at("fraction_tilted", g), at("fraction_tilted_lo", g),
                                        at("fraction_tilted_hi", g)),
                         _fraction_text(at("fraction_toppled", g), at("fraction_toppled_lo", g),
                                        at("fraction_toppled_hi", g)),
                         _regime_counts(summary, intr, g)))
    rule = str(summary["regime"].attrs.get("criterion", "")) or "not recorded in summary.nc"
    return (lines + ["Immersion: depth of the intruder's lowest point below the local bed surface; folded tilt: "
                     "from the nearest face-down orientation. ± is the 95 % confidence half-width of the mean "
                     "over the included seeds; fractions of seeds with their 95 % Wilson interval [lo, hi]; "
                     "'tilted' counts the seeds that tilt or topple.", "",
                     "Regime rule: %s." % rule.rstrip("."), ""]
            + _table(("intruder", "Γ", "n seeds", "immersion [mm]", "folded θ_f [°]", "fraction tilted [95 %]",
                      "fraction toppled [95 %]", "regimes of the seeds"), rows) + [""])


def _rotation_window(summary):
    """The window (s) the summary's ``final_rotation_rate`` was taken over: its analysis option, else the default."""
    try:
        options = json.loads(str(summary.attrs.get("analysis_options", "{}")))
    except ValueError:
        options = {}
    return float(options.get("rotation_rate_window", fin.ROTATION_RATE_WINDOW)) if isinstance(options, dict) \
        else fin.ROTATION_RATE_WINDOW


def _still_turning(summary):
    """Whether the rotations still change at the end of the runs: |final_rotation_rate| per intruder and Γ.

    Run-length (issue 26, test 2) found no run length up to 10 s at which
    the rotations have stopped, so every study says, from its own runs, how
    fast they still turn when its records end.  A cell is still turning when
    its seeds' median |rate| is :data:`sinktilt.analysis.final.STOPPED_ROTATION_RATE`
    or more.
    """
    lines = ["## Are the rotations still changing at the end?", ""]
    rates = data.get(summary, "final_rotation_rate")
    if rates is None:
        return lines + ["`summary.nc` lacks `final_rotation_rate` (made by an older analysis: rerun "
                        "`python run.py analyze --out DIR`).", ""]
    window, stop = _rotation_window(summary), fin.STOPPED_ROTATION_RATE
    reasons = data.get(summary, "final_rotation_rate_reason")
    rows, turning, judged, why = [], 0, 0, []
    for intr in data.intruders(summary):
        for g in data.gammas(summary):
            values = np.abs(np.atleast_1d(rates.sel(intruder=intr, gamma=g).values).astype(float))
            finite = values[np.isfinite(values)]
            if not finite.size:
                said = [] if reasons is None else np.atleast_1d(reasons.sel(intruder=intr, gamma=g).values)
                why += [r for r in dict.fromkeys(str(r) for r in said) if r and r not in why]
                rows.append((data.intruder_name(intr), fmt(g), "0", DASH, DASH, "no rate"))
                continue
            median = float(np.median(finite))
            judged += 1
            turning += median >= stop
            rows.append((data.intruder_name(intr), fmt(g), "%d" % finite.size, fmt(median, 3),
                         "%s–%s" % (fmt(finite.min(), 2), fmt(finite.max(), 2)),
                         "still turning" if median >= stop else "stopped by this measure"))
    lines += ["The rate is `final_rotation_rate`: the Theil–Sen slope of the cycle means of the rotation since "
              "the start of the shaking over the last %g s of each run (*Criteria of the analysis* below). "
              "%g °/s is the run-length campaign's pre-registered \"stopped\" threshold "
              "(`validation/run-length/hypotheses.md`); that campaign found no run length up to 10 s at which "
              "the rotations have stopped (`validation/run-length/claims.txt`, `docs/validation.md`)."
              % (window, stop), ""]
    end = data.get(summary, "record_end")
    # a default study's 2 s runs are no longer than the window: its rate is then the whole run's, the start's
    # fast turning (and the ramp) included, which the reader must be told
    if judged and end is not None and np.isfinite(end.values).any() and float(np.nanmax(end.values)) <= window + 1e-6:
        lines += ["These runs last %s s, so the window is the whole record, the start of the shaking included."
                  % fmt(float(np.nanmax(end.values)), 3), ""]
    if not judged:
        lines += ["No rate: %s." % ("; ".join(why) or "no run was analysed"), ""]
    elif turning:
        lines += ["**Still turning at the end: the rotations have not stopped** (median |rate| ≥ %g °/s over the "
                  "last %g s in %d of the %d intruder and Γ cells)." % (stop, window, turning, judged), ""]
    else:
        lines += ["**Stopped by this measure**: every intruder and Γ has a seed median |rate| below %g °/s over "
                  "the last %g s (a median below the threshold, not run-length's test that shows it)."
                  % (stop, window), ""]
    return lines + _table(("intruder", "Γ", "seeds", "median |rate| [°/s]", "range [°/s]", "at the end"), rows) \
        + [""]


def _regime_map(whole, whole_summary):
    """The regime map over every shape and Γ of the store (docs/regime.md), with the model's fit."""
    from .regime_map import MODEL_NAMES, foundation_label, map_and_model, model_text
    if any(n not in whole_summary for n in ("regime", "fraction_tilted", "final_immersion")) or \
            "provenance" not in whole:
        return []
    rows, models, width, member = map_and_model(whole, whole_summary)
    if not rows:
        return []
    lines = ["## The regime map", "",
             "Every shape (aspect ratio H/W and foundation) and Γ of the study, over all its variants. "
             "The regime of a run: %s. A cell's regime is its seeds' majority: topples if more than half "
             "toppled, else tilts if more than half tilted (tilts or topples), else sinks upright or at rest, "
             "whichever more seeds did." % str(whole_summary["regime"].attrs.get("criterion", "")), "",
             "A shape's own overturn angle is atan(W / 2 z_c); *past it* counts the seeds whose rotation "
             "went beyond it (the rule's topple threshold is 45° for every shape). The times are medians over "
             "the seeds, a seed that never settled (sink) or never turned 10° (tilt) counted as censored, "
             "and no median where fewer than half crossed. A seed may turn past 10° and come back, so the "
             "time to 10° can exist where most seeds end upright. The models' input is the seeds' mean depth "
             "of the base's middle at the cell's median time to 10° (the final one where most seeds never "
             "turned 10°), averaged over one period.", ""]
    body = []
    waiting = sum(r["seeds"] == 0 for r in rows)
    for r in rows:
        judged = r["seeds"]
        if not judged:  # a campaign in progress: the cell has no judged run yet
            continue
        body.append((
            "%g" % r["aspect"], foundation_label(r["feet"], int(round(width / member))), "%g" % r["gamma"],
            "%d" % judged, _fraction_text(r["fraction_tilted"], r["fraction_tilted_lo"], r["fraction_tilted_hi"])
            if judged else DASH,
            "%d/%d" % (r["toppled"], judged), "%d/%d (%.0f°)" % (r["past_overturn"], judged, r["overturn_angle"]),
            r["regime"] or DASH, fmt(1e3 * r["final_immersion"], 3), fmt(1e3 * r["onset_immersion"], 3),
            fmt(r["sink_time_median"], 3), fmt(r["tilt_passage_median"], 3),
            fmt(r["floor_clearance"] / member, 2)))
    lines += _table(("H/W", "foundation", "Γ", "seeds", "fraction tilted [95 %]", "toppled (45°)",
                     "past its overturn angle", "regime (majority)", "immersion [mm]", "models' input [mm]",
                     "sink time [s]", "time to 10° [s]", "closest to the floor [grains]"), body) + [""]
    if waiting:
        lines += ["%d of the %d cells (shape and Γ) have no judged run yet and are left out of the table."
                  % (waiting, len(rows)), ""]
    if not models:
        lines += ["No model boundary: the summary has no sliding threshold `gamma_slide`, or the study no judged "
                  "H/W = 1 shape to fit the models on.", ""]
    else:
        lines += ["Two models of the boundary (`sinktilt/analysis/tilt_onset.py`, docs/regime.md), each with one parameter "
                  "fitted on the H/W = 1 shapes and tested on the others; right means the model's regime agrees "
                  "with the majority of a cell's seeds on tilted or not and on toppled or not. Their input is the depth "
                  "that decided the turn (the table's models' input); a toppled body's final immersion is that of "
                  "a body on its side:", ""]
        lines += ["- %s: %s." % (MODEL_NAMES[name], model_text(models[name])) for name in sorted(models)] + [""]
    return lines


def _figures(out_dir):
    from .animation import NAME as ANIMATION, PATH as MOVIE, TITLE as MOVIE_TITLE
    from .style import read_not_drawn
    lines = ["## Figures", ""]
    not_drawn = read_not_drawn(out_dir)
    for name, (title, _) in FIGURES.items():
        png, pdf = figure_files(name)
        lines += _shown(out_dir, not_drawn, name, title, png, ["[PDF](%s)" % pdf, ""])
    return lines + _shown(out_dir, not_drawn, ANIMATION, MOVIE_TITLE, MOVIE, [])


def _shown(out_dir, not_drawn, name, title, image, links):
    """The report's lines of one figure or the animation: the image (and ``links``), or why it is not there."""
    lines = ["### %s" % title, ""]
    if name in not_drawn:
        return lines + ["Not drawn: %s." % not_drawn[name].rstrip("."), ""]
    if os.path.exists(os.path.join(out_dir, image)):
        return lines + ["![%s](%s)" % (title, image), ""] + links
    return lines + ["Not generated: `%s` is missing (run `python run.py figures --out DIR`)." % image, ""]


def _failures(study, summary, runs):
    lines = ["## What failed", ""]
    bad = [r for r in runs if r[3] != states.OK]
    if bad:
        # the other run dimensions (variant) get a column when the study has them
        extra = [d for d in study["status"].dims if d not in ("intruder", "gamma", "seed")] \
            if data.get(study, "status") is not None else []
        rows = []
        for intr, g, s, status, rid, prov, where in bad:
            log = prov.get("log") or prov.get("log_path") or DASH
            tail = prov.get("log_tail") or prov.get("last_log_lines") or ""
            if isinstance(tail, list):
                tail = " / ".join(str(t) for t in tail[-3:])
            rows.append((rid or DASH, data.intruder_name(intr), fmt(g), s) + ((where,) if extra else ())
                        + (status, prov.get("exit_status", DASH), log, str(tail)[:200]))
        lines += ["%d of %d runs did not complete:" % (len(bad), len(runs)), ""]
        lines += _table(("run id", "intruder", "Γ", "seed") + ((", ".join(extra),) if extra else ())
                        + ("status", "exit status", "log", "last log lines"), rows) + [""]
    else:
        lines += ["Every run of the study completed (status ok).", ""]
    for attr, what in (("failed_runs", "Failed runs recorded by the collector"),
                       ("missing_runs", "Missing runs recorded by the collector")):
        listed = _json_list(study.attrs.get(attr))
        lines += ["- %s: %s" % (what, ", ".join("`%s`" % r for r in listed) if listed else "none")]
    excluded = _json_list(summary.attrs.get("excluded_runs"))
    if excluded:
        lines += ["- Left out by the analysis (`excluded_runs`): %s" % r for r in excluded]
    else:
        lines += ["- Left out by the analysis (`excluded_runs`): none"]
    lines += [""]
    return lines


def _parameters(runs):
    """Parameters common to all runs and those that vary (from the provenance)."""
    values = OrderedDict()
    for run in runs:
        params = run[5].get("parameters", {})
        if isinstance(params, str):
            try:
                params = json.loads(params)
            except ValueError:
                params = {}
        if not isinstance(params, dict):
            continue
        for key in sorted(params):
            text = json.dumps(params[key], sort_keys=True)
            values.setdefault(key, [])
            if text not in values[key]:
                values[key].append(text)
    common = [(k, v[0]) for k, v in values.items() if len(v) == 1]
    varied = [(k, ", ".join(sorted(v, key=_sort_key))) for k, v in values.items() if len(v) > 1]
    return common, varied


def _sort_key(text):
    try:
        return (0, float(json.loads(text)), text)
    except (TypeError, ValueError):
        return (1, 0.0, text)


def _provenance(study, runs):
    lines = ["## Provenance", ""]
    rows = []
    for key, heading in _PROVENANCE_KEYS.items():
        seen = []
        for run in runs:
            value = run[5].get(key)
            if value not in (None, "") and str(value) not in seen:
                seen.append(str(value))
        rows.append((heading, ", ".join("`%s`" % v for v in sorted(seen)) if seen else "not recorded"))
    wall = data.get(study, "wall_time")
    if wall is not None:
        total = float(np.nansum(np.asarray(wall.values, dtype=float)))
        rows.append(("total wall time of the runs [s]", fmt(total, 4)))
    for attr in ("preset", "schema_version", "model_version"):
        if attr in study.attrs:
            rows.append(("study %s" % attr, "`%s`" % study.attrs[attr]))
    lines += _table(("item", "value"), rows) + [""]
    common, varied = _parameters(runs)
    if common or varied:
        lines += ["### Run parameters", "", "Common to every run:", ""]
        lines += _table(("parameter", "value"), common) + [""]
        if varied:
            lines += ["Varied across the runs:", ""] + _table(("parameter", "values"), varied) + [""]
    else:
        lines += ["No run parameters were recorded in the provenance.", ""]
    return lines


def _criteria(summary):
    rows = []
    for var in _CRITERIA_VARS:
        da = data.get(summary, var)
        if da is None:
            continue
        for attr in _CRITERIA_ATTRS:
            if attr in da.attrs:
                rows.append((var, str(da.attrs[attr])))
    for key in sorted(summary.attrs):
        if key in ("excluded_runs", "schema_version"):
            continue
        rows.append(("summary attribute `%s`" % key, str(summary.attrs[key])))
    if not rows:
        return []
    return ["## Criteria of the analysis", ""] + _table(("quantity", "criterion"), rows) + [""]


def render(out_dir):
    """The report's Markdown text for a store (without writing it).

    Parameters
    ----------
    out_dir : str

    Returns
    -------
    str
    """
    # the runs are counted, listed and described over the whole study; the tables and figures
    # show one variant (sinktilt.plots.data.first_of_extra_dims)
    whole, whole_summary = data.load_full_store(out_dir)
    study, summary = data.first_of_extra_dims(whole), data.first_of_extra_dims(whole_summary)
    runs = _runs(whole)
    lines = []
    lines += _header(study, summary, out_dir, runs)
    lines += _comparison(study, summary)
    lines += _thresholds(summary)
    lines += _summary_table(study, summary)
    lines += _seed_table(summary)
    lines += _still_turning(summary)
    lines += start_fit_section.lines(summary, _table)
    lines += _regime_map(whole, whole_summary)
    lines += prediction_section.lines(whole, whole_summary, _table)
    lines += _figures(out_dir)
    lines += _failures(whole, whole_summary, runs)
    lines += _provenance(whole, runs)
    lines += _criteria(summary)
    return "\n".join(lines).rstrip() + "\n"


def _write(path, text):
    write_text(path, text)


def write_report(out_dir):
    """Write ``DIR/report.md`` and ``DIR/report.html`` from the store.

    Parameters
    ----------
    out_dir : str
        The store directory (``study.nc``, ``summary.nc``; figures from
        ``DIR/figures`` if made).

    Returns
    -------
    str
        Path of ``report.md`` (``report.html`` is beside it).

    Raises
    ------
    sinktilt.plots.data.MissingInputError
        If ``study.nc`` or ``summary.nc`` is absent.
    """
    markdown = render(out_dir)
    folder = Study(out_dir)
    _write(folder.report_md_path, markdown)
    _write(folder.report_html_path, to_html(markdown, title="sinktilt report"))
    return folder.report_md_path
