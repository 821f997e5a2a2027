"""Eq. 9 fitted from the start of the shaking, Eq. 12's p with an interval, and the sinking predictor (issue 30).

::

    .venv/bin/python validation/sink_prediction_claims.py [STUDY_DIR]

reads a collected study on (intruder, gamma, seed, time) and its
``summary.nc`` (default ``validation/paper2d``; its output is kept as
``validation/sink-prediction/claims.txt``) and prints:

1. per intruder and Gamma, the seeds' median of Eq. 10 (p = 0) fitted from
   the start of the shaking on the shaking clock (:mod:`analysis.sink_fit`):
   h_eq, the rate b / h_eq, b, the ramp exponent n and the rms, with how many
   runs it fitted;
2. Eq. 12's p by the profile of the residuals, per run: how many runs have
   a p, its interval, and how many intervals hold the whole of [0, 1] (the
   paper's "indifferent to p"), leave out 1, or leave out 0; and why the
   others have none;
3. the predictor (:mod:`analysis.sink_predictor`), its constants on every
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

from analysis import sink_fit, sink_predictor  # noqa: E402
from analysis.model import P_VALUES  # noqa: E402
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
            t_end = float(summary["topple_passage_time"].sel(at))
            rows.append((sink_fit.fit_from_start(t, depth, freq, ramp, p=0.0, t_end=t_end),
                         sink_fit.scan_p(t, depth, freq, ramp, t_end=t_end)))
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


def print_p(intruder, fits):
    scans = [(g, s) for g, rows in fits.items() for _, s in rows]
    have = [(g, s) for g, s in scans if np.isfinite(s["best_p"])]
    both = sum(s["at_edge"] == "both" for _, s in have)
    no_one = sum(s["p_hi"] < 1.0 for _, s in have)
    no_zero = sum(s["p_lo"] > 0.0 for _, s in have)
    print("  %s: Eq. 12's p (grid %g..%g, %d values; %g %% profile interval)"
          % (intruder, P_VALUES[0], P_VALUES[-1], P_VALUES.size, 95))
    print("    runs with a p: %d of %d; best p = 0 in %d, = 1 in %d, between in %d"
          % (len(have), len(scans), sum(s["best_p"] == 0.0 for _, s in have),
             sum(s["best_p"] == 1.0 for _, s in have), sum(0.0 < s["best_p"] < 1.0 for _, s in have)))
    print("    interval holds all of [0, 1] (indifferent): %d; leaves out p = 1: %d; leaves out p = 0: %d"
          % (both, no_one, no_zero))
    # the paper: indifferent for Gamma <= 1, p = 0 best at 1.24
    high = [s for g, s in have if g >= 1.0]
    print("    Gamma >= 1: %d with a p, indifferent %d, p = 1 left out %d, p = 0 left out %d"
          % (len(high), sum(s["at_edge"] == "both" for s in high), sum(s["p_hi"] < 1.0 for s in high),
             sum(s["p_lo"] > 0.0 for s in high)))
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
    print("    held out  seeds toppled  predicted/mm  measured/mm  sd/mm  error/mm  baseline error/mm  "
          "curve rms/mm  seeds' rms/mm")
    for r in rows:
        print("    %-8g  %d     %d        %6.1f        %6.1f       %4.1f   %+5.1f     %+5.1f              %4.1f"
              "          %4.1f"
              % (r["gamma"], r["seeds"], r["toppled"], 1e3 * r["predicted_final"], 1e3 * r["measured_final"],
                 1e3 * r["seed_sd"], 1e3 * r["error"], 1e3 * r["baseline_error"], 1e3 * r["curve_rms"],
                 1e3 * r["seed_rms"]))
    judged = [r for r in rows if np.isfinite(r["error"])]
    within = sum(abs(r["error"]) <= r["seed_sd"] for r in judged if np.isfinite(r["seed_sd"]))
    with_sd = sum(np.isfinite(r["seed_sd"]) for r in judged)
    better = sum(abs(r["error"]) < abs(r["baseline_error"]) for r in judged)
    ratio = [r["curve_rms"] / r["seed_rms"] for r in rows if r["seed_rms"] > 0]
    print("    |error| within one seed sd: %d of %d held-out Gamma; smaller than the baseline's: %d of %d; "
          "median |error| %.1f mm (baseline %.1f mm); curve rms / seeds' rms: median %.2f, range %.2f-%.2f"
          % (within, with_sd, better, len(judged), 1e3 * _median([abs(r["error"]) for r in judged]),
             1e3 * _median([abs(r["baseline_error"]) for r in judged]), _median(ratio), min(ratio), max(ratio)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("study", nargs="?", default=STUDY, help="a collected study folder (default paper2d)")
    args = parser.parse_args(argv)
    study = Study(args.study).open_study()
    summary = Study(args.study).open_summary()
    name = os.path.basename(os.path.normpath(args.study))
    print("sink prediction on %s (issue 30): Eq. 9 from the start of the shaking (the ramp on the shaking clock), "
          "a toppled run cut at its topple" % name)
    intruders = [str(i) for i in study["intruder"].values]
    print("1. Eq. 10 (p = 0) from t = 0; the paper gives no numbers for a and b to set beside these")
    fits = dict((i, run_fits(study, summary, i)) for i in intruders)
    for i in intruders:
        print_fits(i, fits[i])
    print("2. Eq. 12 with every constant fitted per p (the interval takes cycle means as independent: "
          "too narrow where the model misses the creep)")
    for i in intruders:
        print_p(i, fits[i])
    print("3. the predictor: h_eq = min(alpha (Gamma - Gamma*), h_max), rate c Gamma**n, Gamma(t) the ramp; "
          "final depth = the last %d cycles, toppled seeds left out" % sink_predictor.FINAL_CYCLES)
    for i in intruders:
        print_predictor(i, sink_predictor.runs_of(study, summary, i))
    return 0


if __name__ == "__main__":
    sys.exit(main())
