"""From ``DIR/study.nc`` to ``DIR/summary.nc`` and ``DIR/summary.csv``.

``analyze_store(out_dir)`` is what ``python run.py analyze --out DIR`` calls.
The names written are those of :mod:`results_schema.summary_layout`; the
rules behind them are those of :mod:`analysis.final` and
:mod:`analysis.thresholds`, restated in each variable's ``criterion``
attribute with the values used.

Runs whose status is not ``'ok'``, whose depth is all NaN, or that hold no
whole shaking cycle are left out: their per-run values are NaN, ``included``
is 0, ``exclusion_reason`` says why, and the root attribute
``excluded_runs`` lists them (JSON).  The output depends only on the study
and the options (no timestamps, no paths), so rerunning gives the same file.
"""

import json
import os

import numpy as np

from results_schema import layout, summary_layout

from . import cycles
from . import final as fin
from . import fluidization
from . import model
from . import thresholds as thr

#: Analysis options and their defaults (stored in the summary as JSON).
DEFAULT_OPTIONS = dict(
    final_cycles=fin.FINAL_CYCLES,
    rel_band=fin.REL_BAND,
    depth_abs_band=fin.DEPTH_ABS_BAND,
    tilt_abs_band=fin.TILT_ABS_BAND,
    rel_tol=fin.REL_TOL,
    depth_abs_tol=fin.DEPTH_ABS_TOL,
    tilt_abs_tol=fin.TILT_ABS_TOL,
    noise_factor=fin.NOISE_FACTOR,
    fast_fraction=fin.FAST_FRACTION,
    onset_noise_factor=thr.ONSET_NOISE_FACTOR,
    depth_floor_fraction=thr.DEPTH_FLOOR_FRACTION,
    depth_floor_fallback=2e-3,
    tilt_floor=thr.TILT_FLOOR,
    slope_fraction=thr.SLOPE_FRACTION,
    plateau_min_points=thr.PLATEAU_MIN_POINTS,
    recipe_variant="slope",
    rate_cycles=fin.RATE_CYCLES,
    slip_cycles=3,
    slip_ratio=0.5,
    gravity=model.G,
)

STUDY_FILE = "study.nc"
SUMMARY_FILE = "summary.nc"
CSV_FILE = "summary.csv"


def _criteria(o):
    """The rule of each variable, with the option values used."""
    band = ("first time after which the whole-cycle means stay within max(%g |final|, %s, %g noise) "
            "of the final value (crossing interpolated log-linearly; noise = robust scatter of one cycle "
            "mean from second differences over the last half of the record)")
    cyc = ("paper's criterion, onset of purely cyclic motion: first cycle boundary after which the change "
           "of the cycle mean per cycle stays below max(%g |final|, %s, %g sqrt(2) noise)")
    onset = ("lowest Gamma from which the final %s of the seed-mean curve, and at every higher Gamma, "
             "exceeds the floor %s")
    plateau = ("first Gamma of the trailing run of flat steps of the seed-mean final %s, spanning >= %d "
               "Gammas above the onset, with no earlier value above its level by more than one flat step; "
               "a step is flat if |change| <= max(%g * steepest slope * dGamma, %g sqrt(2) noise), "
               "noise = max(median run spread, median standard error of the mean)")
    seeds = "standard deviation (ddof=1) of the same rule applied to each seed's curve alone"
    return dict(
        final_depth="mean of the last min(%d, quarter of the record) whole-cycle means of depth"
                    % o["final_cycles"],
        final_depth_std="std of the whole-cycle means averaged for final_depth",
        final_tilt="mean of the last min(%d, quarter of the record) whole-cycle means of tilt"
                   % o["final_cycles"],
        final_tilt_std="std of the whole-cycle means averaged for final_tilt",
        sink_time=band % (o["rel_band"], "%g m" % o["depth_abs_band"], o["noise_factor"]),
        tilt_time=band % (o["rel_band"], "%g degree" % o["tilt_abs_band"], o["noise_factor"]),
        sink_time_cyclic=cyc % (o["rel_tol"], "%g m" % o["depth_abs_tol"], o["noise_factor"]),
        tilt_time_cyclic=cyc % (o["rel_tol"], "%g degree" % o["tilt_abs_tol"], o["noise_factor"]),
        surface_slip_amplitude="half the peak-to-peak surface_slip over the last %d whole cycles, after "
                               "removing the drift between cycle means" % o["slip_cycles"],
        surface_slip_ratio="surface_slip_amplitude / amplitude, the run's wall amplitude",
        sink_after_first_cycle="final_depth minus the depth at the end of the first cycle (linear interpolation): "
                               "the sinking that is not the start-up drop (settling, the walls' first stroke)",
        tilt_oscillation="half the peak-to-peak tilt over the last %d whole cycles, after removing the drift "
                         "between cycle means (rocking; a steady lean gives ~0)" % o["slip_cycles"],
        final_sink_rate="slope of the least-squares line through the last min(%d, half the record) whole-cycle "
                        "means of depth" % o["rate_cycles"],
        gamma_slide="lowest Gamma from which the seed-mean surface_slip_ratio, and at every higher Gamma, "
                    "exceeds %g (the Coulomb threshold Gamma = mu_eff of the packing)"
                    % o["slip_ratio"],
        depth_settled="1 if sink_time_cyclic is defined: the cycle-mean depth changes by less than its "
                      "tolerance over every cycle from some boundary to the end; 0 if still moving at the end, "
                      "with fewer than 2 whole cycles, or left out",
        tilt_settled="as depth_settled, for the tilt (tilt_time_cyclic)",
        initial_sink_velocity="P'(0) of the cubic P (P(0) = 0) fitted to the means of the first 3 whole cycles "
                              "(degree = number of cycles for shorter records)",
        fast_sink_time="first cycle boundary where the cycle-averaged sink rate falls below %g "
                       "initial_sink_velocity (log-linear interpolation); NaN as fit_p0_a"
                       % o["fast_fraction"],
        fit_p0_a="least squares of Eq. 10 plus a sinusoid at freq; NaN when the run does not sink "
                 "beyond max(%g m, %g final_depth_std, %g noise)"
                 % (o["depth_abs_band"], o["noise_factor"], o["noise_factor"]),
        fit_p1_a="least squares of Eq. 11 plus a sinusoid at freq; NaN as fit_p0_a",
        best_p="Eq. 12 over p = 0, 0.1, ..., 1, Eq. 7 solved with variant '%s' (b = initial_sink_velocity, "
               "a = b / final_depth**(p+1))" % o["recipe_variant"] if o["recipe_variant"] == "slope" else
               "Eq. 12 over p = 0, 0.1, ..., 1, a and b interpolated linearly in p between the Eq. 10 "
               "and Eq. 11 fits",
        final_depth_spread="standard deviation (ddof=1) over the analysed seeds",
        final_depth_ci95="Student-t 95 % half-width of the mean over the analysed seeds",
        depth_floor="max(%g * median intruder_height (fallback %g m), %g * median final_depth_std)"
                    % (o["depth_floor_fraction"], o["depth_floor_fallback"], o["onset_noise_factor"]),
        tilt_floor="max(%g degree, %g * median final_tilt_std)" % (o["tilt_floor"], o["onset_noise_factor"]),
        gamma_onset=onset % ("depth", "depth_floor"),
        gamma_onset_spread=seeds,
        gamma_onset_fit="intercept of the least-squares line final_depth_mean = alpha (Gamma - Gamma*) "
                        "over gamma_onset <= Gamma < gamma_plateau (Eq. 1); NaN unless alpha > 0 and Gamma* "
                        "lies between one step below the last Gamma under the floor and gamma_onset",
        alpha="slope of the Eq. 1 line (see gamma_onset_fit)",
        gamma_plateau=plateau % ("depth", o["plateau_min_points"], o["slope_fraction"],
                                 o["onset_noise_factor"]),
        gamma_plateau_spread=seeds,
        gamma_tilt_onset=onset % ("tilt", "tilt_floor"),
        gamma_tilt_onset_spread=seeds,
        gamma_tilt_plateau=plateau % ("tilt", o["plateau_min_points"], o["slope_fraction"],
                                      o["onset_noise_factor"]),
        gamma_tilt_plateau_spread=seeds,
    )


def _trim(t, *series):
    """Cut the common time grid after the last finite depth sample."""
    finite = np.nonzero(np.isfinite(series[0]))[0]
    end = finite[-1] + 1 if finite.size else 0
    return (t[:end],) + tuple(s[:end] for s in series)


def analyze_run(t, depth, tilt, freq, options=None):
    """All per-run values of one run.

    Parameters
    ----------
    t : array_like
        Time since shaking started (s).
    depth : array_like
        Penetration depth (m, positive down).
    tilt : array_like
        Tilt from vertical (degree); may be all NaN.
    freq : float
        Shaking frequency (Hz).
    options : dict, optional
        Overrides of :data:`DEFAULT_OPTIONS`.

    Returns
    -------
    dict
        The per-run variables of :data:`results_schema.summary_layout.SUMMARY_VARS`
        (floats, NaN where undefined), keyed by their names.
    """
    o = dict(DEFAULT_OPTIONS, **(options or {}))
    t, depth, tilt = _trim(np.asarray(t, float), np.asarray(depth, float), np.asarray(tilt, float))
    nan = float("nan")
    r = {}
    fd, fd_std, n = fin.final_value(t, depth, freq, n_cycles=o["final_cycles"])
    ft, ft_std, _ = fin.final_value(t, tilt, freq, n_cycles=o["final_cycles"])
    r.update(final_depth=fd, final_depth_std=fd_std, final_tilt=ft, final_tilt_std=ft_std, final_cycles=n)
    common = dict(rel_band=o["rel_band"], noise_factor=o["noise_factor"])
    d_noise = fin.cycle_noise(t, depth, freq)
    t_noise = fin.cycle_noise(t, tilt, freq)
    r["sink_time"] = fin.sink_time(t, depth, freq, abs_band=o["depth_abs_band"], final=fd,
                                   noise=d_noise, **common)
    r["tilt_time"] = fin.tilt_time(t, tilt, freq, abs_band=o["tilt_abs_band"], final=ft,
                                   noise=t_noise, **common)
    cyc = dict(rel_tol=o["rel_tol"], noise_factor=o["noise_factor"])
    r["sink_time_cyclic"] = fin.sink_time_cyclic(t, depth, freq, abs_tol=o["depth_abs_tol"], final=fd,
                                                 noise=d_noise, **cyc)
    r["tilt_time_cyclic"] = fin.tilt_time_cyclic(t, tilt, freq, abs_tol=o["tilt_abs_tol"], final=ft,
                                                 noise=t_noise, **cyc)
    r["final_sink_rate"] = fin.final_rate(t, depth, freq, n_cycles=o["rate_cycles"])
    r["sink_after_first_cycle"] = fin.gain_after(t, depth, 1.0 / freq, fd)
    r["tilt_oscillation"] = cycles.oscillation_amplitude(t, tilt, freq, o["slip_cycles"])
    r["depth_settled"] = int(np.isfinite(r["sink_time_cyclic"]))
    r["tilt_settled"] = int(np.isfinite(r["tilt_time_cyclic"]))
    v0 = fin.initial_sink_velocity(t, depth, freq)
    r["initial_sink_velocity"] = v0
    # Fits and the fast/slow split only mean something for a run that sinks.
    sinks = bool(np.isfinite(fd) and fd > max(o["depth_abs_band"], o["noise_factor"] * fd_std,
                                               o["noise_factor"] * d_noise))
    if sinks:
        r.update(fin.fast_slow_split(t, depth, freq, fraction=o["fast_fraction"], v0=v0, final=fd))
    else:
        r.update(fast_sink_time=nan, fast_sink_depth=nan, creep_depth=nan, creep_rate=nan)
    for name, fit in (("p0", model.fit_p0), ("p1", model.fit_p1)):
        res = fit(t, depth, freq=freq) if sinks else model._nan_fit("does not sink")
        for key in ("a", "b", "a_err", "b_err", "rms"):
            r["fit_%s_%s" % (name, key)] = res[key]
    r["best_p"] = r["best_p_sq_residual"] = nan
    if sinks and np.isfinite(v0) and v0 > 0:
        rec = model.paper_recipe(t, depth, g=o["gravity"], variant=o["recipe_variant"], freq=freq,
                                 h_eq=fd, b=v0)
        r["best_p"] = rec["best_p"]
        if np.isfinite(rec["best_p"]):
            r["best_p_sq_residual"] = float(np.nanmin(rec["sq_residuals"]))
    return r


def _exclusion_reason(status, t, depth, freq):
    if status != "ok":
        return "status '%s'" % status
    if not np.any(np.isfinite(depth)):
        return "depth all NaN"
    finite = np.nonzero(np.isfinite(depth))[0]
    if (t[finite[-1]] - t[0]) * freq < 1.0 - 1e-6:
        return "record shorter than one shaking cycle"
    if not (np.isfinite(freq) and freq > 0):
        return "no valid shaking frequency"
    return ""


def _json_value(v):
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.floating, float)):
        return float(v)
    return str(v)


def _thresholds_1d(gamma, dmean, tmean, dspread_se, tspread_se, dnoise, tnoise, dfloor, tfloor, o):
    """Per-intruder thresholds from one seed-mean curve."""
    out = {}
    on, on_r = thr.gamma_onset(gamma, dmean, dfloor)
    p_noise = max(dnoise, dspread_se)
    pl, pl_lev, pl_r = thr.gamma_plateau(gamma, dmean, noise=p_noise, onset=on,
                                         slope_fraction=o["slope_fraction"],
                                         min_points=o["plateau_min_points"],
                                         noise_factor=o["onset_noise_factor"])
    fit = thr.fit_eq1(gamma, dmean, on, pl)
    ton, ton_r = thr.gamma_onset(gamma, tmean, tfloor)
    tpl, tpl_lev, tpl_r = thr.gamma_plateau(gamma, tmean, noise=max(tnoise, tspread_se), onset=ton,
                                            slope_fraction=o["slope_fraction"],
                                            min_points=o["plateau_min_points"],
                                            noise_factor=o["onset_noise_factor"])
    out.update(gamma_onset=on, gamma_onset_reason=on_r,
               gamma_onset_fit=fit["gamma_star"], gamma_onset_fit_err=fit["gamma_star_err"],
               alpha=fit["alpha"], alpha_err=fit["alpha_err"], alpha_reason=fit["reason"],
               gamma_plateau=pl, gamma_plateau_reason=pl_r, plateau_depth=pl_lev,
               gamma_tilt_onset=ton, gamma_tilt_onset_reason=ton_r,
               gamma_tilt_plateau=tpl, gamma_tilt_plateau_reason=tpl_r, plateau_tilt=tpl_lev)
    return out


def _median(values):
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(np.median(v)) if v.size else 0.0


def analyze_study(study, options=None):
    """Analyse a study dataset into a summary dataset.

    Parameters
    ----------
    study : xarray.Dataset
        A study (names of :mod:`results_schema.layout`): ``depth`` and ``tilt``
        on (intruder, gamma, seed, ..., time), ``freq``, ``status``, ``run_id``.
    options : dict, optional
        Overrides of :data:`DEFAULT_OPTIONS`.

    Returns
    -------
    xarray.Dataset
        The summary (names of :mod:`results_schema.summary_layout`).
    """
    import xarray as xr

    o = dict(DEFAULT_OPTIONS, **(options or {}))
    unknown = sorted(set(o) - set(DEFAULT_OPTIONS))
    if unknown:
        raise ValueError("unknown analysis options: %s" % ", ".join(unknown))
    for name in ("depth", "freq"):
        if name not in study.variables:
            raise ValueError("study has no '%s'" % name)
    depth = study["depth"]
    run_dims = tuple(d for d in depth.dims if d != "time")
    missing_dims = [d for d in layout.STUDY_RUN_DIMS if d not in run_dims]
    if missing_dims:
        raise ValueError("study depth lacks the run dimension(s) %s" % ", ".join(missing_dims))
    # the layout's order first, any extra sweep dimension after
    run_dims = tuple(layout.STUDY_RUN_DIMS) + tuple(d for d in run_dims if d not in layout.STUDY_RUN_DIMS)
    depth = depth.transpose(*(run_dims + ("time",)))
    template = depth.isel(time=0, drop=True)
    shape = template.shape

    def per_run(name, fill, dtype):
        if name in study.variables:
            return xr.broadcast(study[name], template)[0].transpose(*run_dims).values.astype(dtype)
        return np.full(shape, fill, dtype=dtype)

    tilt = (study["tilt"].transpose(*(run_dims + ("time",))).values if "tilt" in study.variables
            else np.full(depth.shape, np.nan))
    dvals = depth.values
    t = study["time"].values.astype(float)
    freq = per_run("freq", np.nan, float)
    status = per_run("status", "ok", object)
    run_id = per_run("run_id", "", object)
    height = per_run("intruder_height", np.nan, float)

    run_names = [n for n, v in summary_layout.SUMMARY_VARS.items() if v.dims == (layout.RUN,)]
    res = dict((n, np.full(shape, np.nan)) for n in run_names
               if summary_layout.SUMMARY_VARS[n].dtype == "float64")
    # per-run counts and flags: 0 for a run left out
    ints = dict((n, np.zeros(shape, dtype=np.int64)) for n in run_names
                if summary_layout.SUMMARY_VARS[n].dtype == "int64" and n != "included")
    included = np.zeros(shape, dtype=np.int64)
    reasons = np.empty(shape, dtype=object)
    excluded = []
    for idx in np.ndindex(*shape):
        reason = _exclusion_reason(str(status[idx]), t, dvals[idx], float(freq[idx]))
        reasons[idx] = reason
        if reason:
            entry = dict(run_id=str(run_id[idx]), status=str(status[idx]), reason=reason)
            for d, i in zip(run_dims, idx):
                entry[d] = _json_value(template[d].values[i])
            excluded.append(entry)
            continue
        included[idx] = 1
        r = analyze_run(t, dvals[idx], tilt[idx], float(freq[idx]), o)
        for n, v in r.items():
            (ints if n in ints else res)[n][idx] = v
    # the bed's own sliding is measured whether or not there is an intruder to analyse
    if "surface_slip" in study.variables:
        slip = study["surface_slip"].transpose(*(run_dims + ("time",))).values
        for idx in np.ndindex(*shape):
            if str(status[idx]) == "ok":
                res["surface_slip_amplitude"][idx] = fluidization.slip_amplitude(
                    t, slip[idx], float(freq[idx]), o["slip_cycles"])
        # relative to the run's own wall amplitude A = Gamma g / (2 pi f)^2
        with np.errstate(invalid="ignore", divide="ignore"):
            res["surface_slip_ratio"] = res["surface_slip_amplitude"] / per_run("amplitude", np.nan, float)

    coords = dict((d, template[d]) for d in run_dims)
    for name in summary_layout.SUMMARY_COORDS:
        if name in study.coords and name not in coords and name != "time":
            coords[name] = study.coords[name]
    out = xr.Dataset(coords=coords)

    def put(name, dims, values):
        v = summary_layout.SUMMARY_VARS[name]
        out[name] = (dims, values, v.attrs())

    put("run_id", run_dims, run_id.astype(str))
    put("status", run_dims, status.astype(str))
    put("included", run_dims, included)
    put("exclusion_reason", run_dims, reasons.astype(str))
    for n in run_names:
        if n in res or n in ints:
            put(n, run_dims, res[n] if n in res else ints[n])

    # ------------------------------------------------ across seeds
    seed_axis = run_dims.index("seed")
    gam_dims = tuple(d for d in run_dims if d != "seed")
    for name in ("final_depth", "final_tilt", "sink_time", "tilt_time", "sink_time_cyclic", "tilt_time_cyclic"):
        mean, spread, ci, n = thr.seed_statistics(res[name], axis=seed_axis)
        put(name + "_mean", gam_dims, mean)
        put(name + "_spread", gam_dims, spread)
        if name + "_ci95" in summary_layout.SUMMARY_VARS:
            put(name + "_ci95", gam_dims, ci)
        if name == "final_depth":
            put("n_seeds", gam_dims, n.astype(np.int64))

    # ------------------------------------------------ across Gamma
    gamma = template["gamma"].values.astype(float)
    intr_dims = tuple(d for d in gam_dims if d != "gamma")
    intr_shape = tuple(template.sizes[d] for d in intr_dims)
    g_axis = gam_dims.index("gamma")
    # move gamma last and seed last for easy slicing
    order_run = [run_dims.index(d) for d in intr_dims] + [run_dims.index("gamma"), seed_axis]
    runs_last = dict((n, np.transpose(res[n], order_run)) for n in ("final_depth", "final_tilt",
                                                                      "final_depth_std", "final_tilt_std"))
    height_l = np.transpose(height, order_run)
    incl_l = np.transpose(included, order_run)
    means = dict((n, np.moveaxis(out[n + "_mean"].values, g_axis, -1)) for n in ("final_depth", "final_tilt"))
    ses = {}
    for n in ("final_depth", "final_tilt"):
        sp = np.moveaxis(out[n + "_spread"].values, g_axis, -1)
        cnt = np.moveaxis(out["n_seeds"].values, g_axis, -1)
        with np.errstate(invalid="ignore", divide="ignore"):
            ses[n] = sp / np.sqrt(np.maximum(cnt, 1))
    float_names = ["depth_floor", "tilt_floor", "gamma_onset", "gamma_onset_spread", "gamma_onset_fit",
                   "gamma_onset_fit_err", "alpha", "alpha_err", "gamma_plateau", "gamma_plateau_spread",
                   "plateau_depth", "gamma_tilt_onset", "gamma_tilt_onset_spread", "gamma_tilt_plateau",
                   "gamma_tilt_plateau_spread", "plateau_tilt"]
    text_names = ["gamma_onset_reason", "alpha_reason", "gamma_plateau_reason", "gamma_tilt_onset_reason",
                  "gamma_tilt_plateau_reason"]
    iv = dict((n, np.full(intr_shape, np.nan)) for n in float_names)
    iv.update((n, np.full(intr_shape, "", dtype=object)) for n in text_names)
    for idx in np.ndindex(*intr_shape):
        inc = incl_l[idx] == 1
        h_med = _median(np.where(inc, height_l[idx], np.nan))
        abs_floor = o["depth_floor_fraction"] * h_med if h_med > 0 else o["depth_floor_fallback"]
        dnoise = _median(runs_last["final_depth_std"][idx])
        tnoise = _median(runs_last["final_tilt_std"][idx])
        dfloor = thr.noise_floor(abs_floor, [dnoise], o["onset_noise_factor"])
        tfloor = thr.noise_floor(o["tilt_floor"], [tnoise], o["onset_noise_factor"])
        iv["depth_floor"][idx] = dfloor
        iv["tilt_floor"][idx] = tfloor
        vals = _thresholds_1d(gamma, means["final_depth"][idx], means["final_tilt"][idx],
                              _median(ses["final_depth"][idx]), _median(ses["final_tilt"][idx]),
                              dnoise, tnoise, dfloor, tfloor, o)
        for n, v in vals.items():
            iv[n][idx] = v
        # the same rules on each seed alone, for the spread across seeds
        per_seed = dict(gamma_onset=[], gamma_plateau=[], gamma_tilt_onset=[], gamma_tilt_plateau=[])
        for s in range(runs_last["final_depth"][idx].shape[-1]):
            dcur = runs_last["final_depth"][idx][:, s]
            tcur = runs_last["final_tilt"][idx][:, s]
            if not np.any(np.isfinite(dcur)):
                continue
            sv = _thresholds_1d(gamma, dcur, tcur, 0.0, 0.0, dnoise, tnoise, dfloor, tfloor, o)
            for n in per_seed:
                per_seed[n].append(sv[n])
        for n, lst in per_seed.items():
            a = np.asarray(lst, dtype=float)
            a = a[np.isfinite(a)]
            iv[n + "_spread"][idx] = float(np.std(a, ddof=1)) if a.size > 1 else np.nan
    # the sliding threshold of the bed surface, on the seed-mean slip ratio
    slip_l = np.transpose(res["surface_slip_ratio"], order_run)
    for n in ("gamma_slide", "gamma_last_solid"):
        iv[n] = np.full(intr_shape, np.nan)
    iv["gamma_slide_reason"] = np.full(intr_shape, "", dtype=object)
    for idx in np.ndindex(*intr_shape):
        with np.errstate(invalid="ignore"):
            amp = np.nanmean(slip_l[idx], axis=-1) if np.isfinite(slip_l[idx]).any() else slip_l[idx][..., 0]
        found = fluidization.sliding_threshold(gamma, amp, o["slip_ratio"])
        iv["gamma_slide"][idx] = found["gamma_slide"]
        iv["gamma_last_solid"][idx] = found["gamma_last_solid"]
        iv["gamma_slide_reason"][idx] = "" if np.isfinite(found["gamma_slide"]) else found["reason"]
    float_names += ["gamma_slide", "gamma_last_solid"]
    text_names += ["gamma_slide_reason"]
    for n in float_names:
        put(n, intr_dims, iv[n])
    for n in text_names:
        put(n, intr_dims, iv[n].astype(str))

    # ------------------------------------------------ attributes
    crit = _criteria(o)
    for name, text in crit.items():
        if name in out:
            out[name].attrs["criterion"] = text
    for name in ("final_tilt_spread", "sink_time_spread", "tilt_time_spread", "sink_time_cyclic_spread",
                 "tilt_time_cyclic_spread"):
        out[name].attrs["criterion"] = crit["final_depth_spread"]
    out["final_tilt_ci95"].attrs["criterion"] = crit["final_depth_ci95"]
    for a, b in (("fit_p0_b", "fit_p0_a"), ("fit_p1_b", "fit_p1_a")):
        out[a].attrs["criterion"] = crit[b]
    out.attrs = dict(
        schema_version=layout.SCHEMA_VERSION,
        title="sinktilt analysis summary",
        study_schema_version=str(study.attrs.get("schema_version", "")),
        excluded_runs=json.dumps(excluded, sort_keys=True),
        analysis_options=json.dumps(o, sort_keys=True),
    )
    return out


def _atomic(path, write):
    tmp = "%s.tmp%d" % (path, os.getpid())
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_summary(summary, out_dir):
    """Write ``summary.nc`` (netCDF4) and ``summary.csv`` atomically.

    Parameters
    ----------
    summary : xarray.Dataset
        From :func:`analyze_study`.
    out_dir : str
        Store directory.

    Returns
    -------
    str
        Path of ``summary.nc``.

    Notes
    -----
    The CSV has one row per run (the run coordinates as the first columns) and
    every summary variable as a column, per-(intruder, gamma) and
    per-intruder values repeated on the rows they apply to.
    """
    nc_path = os.path.join(out_dir, SUMMARY_FILE)
    csv_path = os.path.join(out_dir, CSV_FILE)
    _atomic(nc_path, lambda p: summary.to_netcdf(p, engine="netcdf4"))
    # Broadcast scalars and per-level variables onto the run rows.
    run_dims = summary["final_depth"].dims
    table = summary.drop_vars([c for c in summary.coords if summary[c].dims == ()])
    df = table.to_dataframe().reorder_levels(list(run_dims)).sort_index()
    columns = [c for c in summary_layout.SUMMARY_VARS if c in df.columns]
    columns += [c for c in df.columns if c not in columns]
    _atomic(csv_path, lambda p: df[columns].to_csv(p, float_format="%.10g"))
    return nc_path


def analyze_store(out_dir, options=None):
    """Analyse ``out_dir/study.nc`` into ``out_dir/summary.nc`` and ``out_dir/summary.csv``.

    Parameters
    ----------
    out_dir : str
        Store directory holding ``study.nc``.
    options : dict, optional
        Overrides of :data:`DEFAULT_OPTIONS`.

    Returns
    -------
    str
        Path of the written ``summary.nc``.
    """
    import xarray as xr

    path = os.path.join(out_dir, STUDY_FILE)
    if not os.path.exists(path):
        raise FileNotFoundError("no study at %s (run `python run.py collect --out %s` first)" % (path, out_dir))
    with xr.open_dataset(path) as ds:
        study = ds.load()
    return write_summary(analyze_study(study, options), out_dir)
