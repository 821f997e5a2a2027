"""Eq. 9 fitted from the start of the shaking, Eq. 12's p with an interval, and the sinking predictor (issue 30).

::

    .venv/bin/python validation/sink_prediction_claims.py [STUDY_DIR] [--variant NAME=VALUE ...]

reads a collected study on (intruder, gamma, seed, time) and its
``summary.nc`` (default ``validation/paper2d``; its output is kept as
``validation/sink-prediction/claims.txt``; a study with variants takes
the one that ``--variant`` names, e.g. ``validation/base-roughness
--variant intruder_surface=smooth``) and prints:

1. per intruder and Gamma, the seeds' median of Eq. 10 (p = 0) fitted from
   the start of the shaking on the shaking clock (:mod:`sinktilt.analysis.sink_fit`):
   h_eq, the rate b / h_eq, b, the ramp exponent n and the rms, with how many
   runs it fitted;
2. Eq. 12's p by the profile of the residuals, per run: how many runs have
   a p, its interval, and how many intervals hold the whole of [0, 1] (the
   paper's "indifferent to p"), leave out 1, or leave out 0; and why the
   others have none;
3. the predictor (:mod:`sinktilt.analysis.sink_predictor`), its constants on every
   Gamma, then held out one Gamma at a time: the predicted final depth
   against the seeds' (and their spread), the curve's rms against the
   seeds' own, and the baseline of interpolating the neighbours.

The paper gives no numbers for a and b (Fig. 9 shows its fits as curves
only), so the constants stand here without the paper's beside them.
"""

import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, REPO)

from sinktilt.analysis import sink_fit, sink_predictor  # noqa: E402
from sinktilt.analysis.arms import variant_index  # noqa: E402
from sinktilt.analysis.model import P_VALUES  # noqa: E402
from results_schema.study_folder import Study  # noqa: E402

STUDY = os.path.join(HERE, "paper2d")


def _median(values):
    values = np.asarray(values, float)
    return float(np.median(values[np.isfinite(values)])) if np.isfinite(values).any() else float("nan")


def run_fits(study, summary, intruder):
    """Per Gamma: a list of (Eq. 10 fit, p scan) of each included seed, cut at its topple."""
    t, freq = study["time"].values, float(study["freq"].values)
    out = {}
    for gamma in study["gamma"].values:
        rows = []
        for seed in study["seed"].values:
            at = dict(intruder=intruder, gamma=gamma, seed=seed)
            if not int(summary["included"].sel(at)):
                continue
            depth = study["depth"].sel(at).values
            ramp = float(study["ramp_time"].sel(at)) if "ramp_time" in study else 0.0
            rows.append(sink_fit.fits_to_topple(t, depth, freq, ramp, float(summary["topple_passage_time"].sel(at))))
        out[float(gamma)] = rows
    return out


def print_fits(intruder, fits):
    print("  %s: Eq. 10 from the start (median over the seeds fitted)" % intruder)
    print("    Gamma  fitted  h_eq/mm  rate/(1/s)  b/(mm/s)  n     rms/mm")
    for gamma, rows in fits.items():
        ok = [f for f, _ in rows if f["success"]]
        med = dict((k, _median([f[k] for f in ok])) for k in ("h_eq", "rate", "b", "n", "rms"))
        print("    %-5g  %d/%d     %6.1f   %6.2f      %6.1f    %4.2f  %5.2f"
              % (gamma, len(ok), len(rows), 1e3 * med["h_eq"], med["rate"], 1e3 * med["b"], med["n"],
                 1e3 * med["rms"]))


def _p_counts(scans):
    """(with a p, indifferent, p = 1 left out, p = 0 left out) of a list of scans."""
    have = [s for s in scans if np.isfinite(s["best_p"])]
    return (len(have), sum(bool(sink_fit.indifferent(s["p_lo"], s["p_hi"])) for s in have),
            sum(s["p_hi"] < 1.0 for s in have), sum(s["p_lo"] > 0.0 for s in have))


def print_p(intruder, fits):
    scans = [(g, s) for g, rows in fits.items() for _, s in rows]
    have = [(g, s) for g, s in scans if np.isfinite(s["best_p"])]
    top = max(fits)
    print("  %s: Eq. 12's p (grid %g..%g, %d values; 95 %% profile interval, cycles counted as an AR(1) "
          "series' effective number)" % (intruder, P_VALUES[0], P_VALUES[-1], P_VALUES.size))
    print("    runs with a p: %d of %d; best p = 0 in %d, = 1 in %d, between in %d; residuals' lag-1 "
          "autocorrelation: median %.2f, range %.2f to %.2f"
          % (len(have), len(scans), sum(s["best_p"] == 0.0 for _, s in have),
             sum(s["best_p"] == 1.0 for _, s in have), sum(0.0 < s["best_p"] < 1.0 for _, s in have),
             _median([s["lag1"] for _, s in have]), min(s["lag1"] for _, s in have),
             max(s["lag1"] for _, s in have)))
    # the paper: indifferent for Gamma <= 1, p = 0 best at its strongest shaking (1.24; here the top Gamma)
    for label, sel in (("Gamma <= 1", [s for g, s in scans if g <= 1.0]),
                       ("Gamma = %g" % top, [s for g, s in scans if g == top])):
        n, both, no_one, no_zero = _p_counts(sel)
        best_zero = sum(s["best_p"] == 0.0 for s in sel if np.isfinite(s["best_p"]))
        print("    %s: %d with a p; interval holds all of [0, 1] (indifferent) in %d, leaves out p = 1 in %d, "
              "p = 0 in %d; best p = 0 in %d" % (label, n, both, no_one, no_zero, best_zero))
    reasons = {}
    for _, s in scans:
        if not np.isfinite(s["best_p"]):
            key = s["reason"].split("(")[0].strip()
            reasons[key] = reasons.get(key, 0) + 1
    for reason, count in sorted(reasons.items()):
        print("    no p (%d): %s" % (count, reason))


def print_predictor(intruder, runs):
    every = sink_predictor.fit(runs)
    k = every["constants"]
    print("  %s: the predictor on every Gamma (%d runs): alpha %.1f mm per unit Gamma, Gamma* %.3f, h_max %.1f mm, "
          "c %.2f 1/s, n %.2f; rms %.2f mm"
          % (intruder, every["n_runs"], 1e3 * k["alpha"], k["gamma_star"], 1e3 * k["h_max"], k["c"], k["n"],
             1e3 * every["rms"]))
    rows = sink_predictor.leave_one_gamma_out(runs)
    print("    held out  standing/seeds  predicted/mm  measured/mm  sd/mm  error/mm  z      baseline error/mm  "
          "curve rms/mm  baseline curve rms/mm  seeds' scatter/mm")
    for r in rows:
        print("    %-5g%s    %d/%d             %6.1f        %6.1f       %4.1f   %+5.1f     %+5.1f  %+5.1f              "
              "%4.1f          %4.1f                   %4.1f"
              % (r["gamma"], " " if r["inside"] else "*", r["standing"], r["seeds"], 1e3 * r["predicted_final"],
                 1e3 * r["measured_final"], 1e3 * r["seed_sd"], 1e3 * r["error"], r["z"],
                 1e3 * r["baseline_error"], 1e3 * r["curve_rms"], 1e3 * r["baseline_curve_rms"],
                 1e3 * r["seed_scatter"]))
    print("    (* outside the trained Gamma: extrapolated; z = error / standard error of the standing seeds' mean)")
    for label, part in (("inside", [r for r in rows if r["inside"]]), ("at the ends", [r for r in rows if not r["inside"]])):
        judged = [r for r in part if np.isfinite(r["error"])]
        with_z = [r for r in judged if np.isfinite(r["z"])]
        print("    %s (%d Gamma): |z| <= 2 in %d of %d; final |error| below the baseline's in %d of %d (median %.1f "
              "against %.1f mm); curve rms below the baseline's in %d of %d (median %.1f against %.1f mm); curve rms "
              "over the seeds' scatter: median %.2f"
              % (label, len(part), sum(abs(r["z"]) <= 2 for r in with_z), len(with_z),
                 sum(abs(r["error"]) < abs(r["baseline_error"]) for r in judged), len(judged),
                 1e3 * _median([abs(r["error"]) for r in judged]), 1e3 * _median([abs(r["baseline_error"]) for r in judged]),
                 sum(r["curve_rms"] < r["baseline_curve_rms"] for r in part), len(part),
                 1e3 * _median([r["curve_rms"] for r in part]), 1e3 * _median([r["baseline_curve_rms"] for r in part]),
                 _median([r["curve_rms"] / r["seed_scatter"] for r in part if r["seed_scatter"] > 0])))


def _parameter_value(text):
    """NAME=VALUE of ``--variant``: (name, value), the value a number where it reads as one."""
    name, sep, value = text.partition("=")
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError("NAME=VALUE, e.g. intruder_surface=smooth (not %r)" % text)
    try:
        return name, float(value)
    except ValueError:
        return name, value


def one_variant(study, summary, where):
    """``study`` and ``summary`` at the variant whose parameters are ``where``; a message instead if none is.

    Returns
    -------
    (xarray.Dataset, xarray.Dataset, str)
        The two datasets (unchanged without a ``variant`` dimension and an empty ``where``), and "" or why not.
    """
    if "variant" not in summary.dims:
        return study, summary, ("the study has no variants; --variant names none" if where else "")
    if not where:
        return study, summary, ("the study has %d variants (%s): name one with --variant NAME=VALUE"
                                % (summary.sizes["variant"], ", ".join(str(v) for v in summary["variant"].values)))
    try:
        index = variant_index(summary, where)
    except ValueError as err:
        return study, summary, str(err)
    if index is None:
        return study, summary, "no variant of the study has %s" % ", ".join("%s=%s" % kv for kv in where.items())
    return study.isel(variant=index), summary.isel(variant=index), ""


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("study", nargs="?", default=STUDY, help="a collected study folder (default paper2d)")
    parser.add_argument("--variant", nargs="+", type=_parameter_value, default=[], metavar="NAME=VALUE",
                        help="the variant to read, by its parameters (a study with variants)")
    args = parser.parse_args(argv)
    folder = Study(args.study)
    study, summary = folder.open_study(), folder.open_summary()
    where = dict(args.variant)
    study, summary, why = one_variant(study, summary, where)
    if why:
        parser.error("--variant: " + why)
    name = os.path.basename(os.path.normpath(args.study)) + "".join(
        ", %s = %s" % (k, "%g" % v if isinstance(v, float) else v) for k, v in where.items())
    print("sink prediction on %s (issue 30): Eq. 9 from the start of the shaking (the ramp on the shaking clock), "
          "a toppled run cut at its topple" % name)
    intruders = [str(i) for i in study["intruder"].values]
    print("1. Eq. 10 (p = 0) from t = 0; the paper gives no numbers for a and b to set beside these")
    fits = dict((i, run_fits(study, summary, i)) for i in intruders)
    for i in intruders:
        print_fits(i, fits[i])
    print("2. Eq. 12 with every constant fitted per p")
    for i in intruders:
        print_p(i, fits[i])
    print("3. the predictor (phenomenological): h_eq = min(alpha (Gamma - Gamma*), h_max), rate c Gamma**n, "
          "Gamma(t) the ramp; final depth = the last %d cycles, toppled seeds left out; the baseline: the other "
          "Gamma's seed-mean curves, linear in Gamma" % sink_predictor.FINAL_CYCLES)
    for i in intruders:
        print_predictor(i, sink_predictor.runs_of(study, summary, i))
    return 0


if __name__ == "__main__":
    sys.exit(main())
