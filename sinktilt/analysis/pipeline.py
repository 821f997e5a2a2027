"""From ``DIR/study.nc`` to ``DIR/summary.nc`` and ``DIR/summary.csv``.

``analyze_store(out_dir)`` is what ``python run.py analyze --out DIR`` calls.
The names written are those of :mod:`results_schema.summary_layout`; the
rules behind them are those of :mod:`sinktilt.analysis.final`,
:mod:`sinktilt.analysis.thresholds` and :mod:`sinktilt.analysis.regime`, restated in each
variable's ``criterion`` attribute with the values used.

A study collected before the immersion and the folded tilt were recorded
(schema 1) is analysed too: its folded tilt is computed from ``tilt`` and the
intruder (:mod:`results_schema.tilt`), its immersion is NaN, and its fits
start after one cycle (no ``ramp_time``).

The run dimensions are those of the study: intruder, gamma, seed, then
``variant`` (a study collected now, from a sweep that varies other
parameters) or each other varied parameter (an older study); the
per-(intruder, gamma) and per-intruder values get the same extra dimension.
The study's parameter coordinates (on ``variant``, or scalar) are copied, so
``summary.where(summary.timestep_fraction == 0.04)`` works as on the study.

Runs whose status is not ``'ok'``, whose depth is all NaN, or that hold no
whole shaking cycle are left out: their per-run values are NaN, ``included``
is 0, ``exclusion_reason`` says why, and the root attribute
``excluded_runs`` lists them (JSON).  A cell that is no run of the sweep
(status ``'absent'``, or in an older study ``'missing'`` without a run id:
:func:`results_schema.study_extras.is_design_run`) is left out the same
way, but it is no run, so ``excluded_runs`` does not list it.  The output
depends only on the study and the options (no timestamps, no paths), so
rerunning gives the same file.
"""

import json
import logging
import os

import numpy as np

from results_schema import cf, layout, netcdf, states, summary_layout
from results_schema.atomic import atomic_path
from results_schema.study_extras import is_design_run
from results_schema.study_folder import Study
from results_schema.tilt import fold_intruder_tilt, rotation_since_start

from . import cycles
from . import final as fin
from . import fluidization
from . import model
from . import regime as reg
from . import sink_fit
from . import thresholds as thr
from .lean import plane_rotation

#: debug messages (``run.py -v``): the options, the runs left out, the floors and thresholds found
LOG = logging.getLogger("sinktilt")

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
    plateau_rel_tol=thr.PLATEAU_REL_TOL,
    plateau_min_points=thr.PLATEAU_MIN_POINTS,
    recipe_variant="slope",
    rate_cycles=fin.RATE_CYCLES,
    rotation_rate_window=fin.ROTATION_RATE_WINDOW,
    slip_cycles=3,
    slip_ratio=0.5,
    gravity=model.G,
)



def _criteria(o):
    """The rule of each variable, with the option values used."""
    band = ("first time after which the whole-cycle means stay within max(%g |final|, %s, %g noise) "
            "of the final value (crossing interpolated log-linearly; noise = robust scatter of one cycle "
            "mean from second differences over the last half of the record)")
    cyc = ("paper's criterion, onset of purely cyclic motion: first cycle boundary after which the change "
           "of the cycle mean per cycle stays below max(%g |final|, %s, %g sqrt(2) noise)")
    onset = ("lowest Gamma from which the seed mean of %s, and at every higher Gamma, exceeds the floor %s")
    plateau = ("lowest Gamma v at or above the onset from which the seed-mean %s never changes by more than "
               "tol = max(%g |value at v|, %g sqrt(2) noise) cumulatively (|value(v') - value(v)| <= tol for "
               "every v' > v), spanning >= %d Gammas, with no lower Gamma above the onset standing above the "
               "plateau's mean by more than tol; noise = max(median run spread, median standard error of the "
               "mean)")
    final = "mean of the last min(%d, quarter of the record) whole-cycle means of %s"
    startup = ("one cycle 1/freq: the settling transient (the sinking during a smooth ramp is real, so it counts; "
               "model 1's impulsive start-up drop fell within the first cycle)")
    fit_from = "max(ramp_time of the run (0 if the study has none), one cycle 1/freq): the fits assume a constant Gamma"
    after = ("%s minus the %s at startup_end (linear interpolation): the %s that is not the start-up's "
             "(settling, the walls' first stroke or ramp)")
    seeds = "standard deviation (ddof=1) of the same rule applied to each seed's curve alone"
    return dict(
        final_depth=final % (o["final_cycles"], "depth"),
        final_depth_std="std of the whole-cycle means averaged for final_depth",
        final_immersion=final % (o["final_cycles"], "immersion (NaN when the study has no immersion)"),
        final_immersion_std="std of the whole-cycle means averaged for final_immersion",
        final_tilt=final % (o["final_cycles"], "the raw tilt"),
        final_tilt_std="std of the whole-cycle means averaged for final_tilt",
        final_tilt_folded=final % (o["final_cycles"], "tilt_folded (the study's, else the tilt folded by "
                                                      "results_schema.tilt.FOLD_PERIOD of the intruder)"),
        final_tilt_folded_std="std of the whole-cycle means averaged for final_tilt_folded",
        max_tilt_raw="maximum of the raw tilt over the record",
        start_tilt="the raw tilt at the first recorded sample (the start of the shaking)",
        max_rotation="maximum over the record of the angle between the axis and the axis at the start of the "
                     "shaking (from tilt and tilt_azimuth; the raw tilt for a study without tilt_azimuth)",
        final_rotation_folded=final % (o["final_cycles"], "the rotation since the start, folded as tilt_folded"),
        tilt_passage_time="first time the rotation since the start reaches %g degree (linear interpolation); "
                          "NaN if it never does: censored at record_end" % reg.TILT_DEG,
        topple_passage_time="first time the rotation since the start reaches %g degree (linear interpolation); "
                            "NaN if it never does: censored at record_end" % reg.TOPPLE_DEG,
        record_end="time of the run's last sample with a finite depth",
        floor_clearance="minimum over the record of base_z, the height of the intruder's lowest point above the "
                        "container's floor (NaN for a study without base_z)",
        regime=reg.CRITERION,
        fraction_tilted="k / n: n the included seeds with a regime, k those whose regime is 'tilts' or "
                        "'topples' (final folded rotation > %g degree or toppled)" % reg.TILT_DEG,
        fraction_tilted_lo="95 % Wilson score interval of k / n",
        fraction_toppled="k / n: n the included seeds with a regime, k those whose regime is 'topples' "
                         "(max_rotation > %g degree)" % reg.TOPPLE_DEG,
        startup_end=startup,
        fit_start=fit_from,
        sink_after_startup=after % ("final_depth", "depth", "sinking"),
        immersion_after_startup=after % ("final_immersion", "immersion", "immersion"),
        sink_time=band % (o["rel_band"], "%g m" % o["depth_abs_band"], o["noise_factor"]),
        tilt_time=band % (o["rel_band"], "%g degree" % o["tilt_abs_band"], o["noise_factor"]),
        sink_time_cyclic=cyc % (o["rel_tol"], "%g m" % o["depth_abs_tol"], o["noise_factor"]),
        tilt_time_cyclic=cyc % (o["rel_tol"], "%g degree" % o["tilt_abs_tol"], o["noise_factor"]),
        surface_slip_amplitude="half the peak-to-peak surface_slip over the last %d whole cycles, after "
                               "removing the drift between cycle means" % o["slip_cycles"],
        surface_slip_ratio="surface_slip_amplitude / amplitude, the run's wall amplitude",
        tilt_oscillation="half the peak-to-peak tilt over the last %d whole cycles, after removing the drift "
                         "between cycle means (rocking; a steady lean gives ~0)" % o["slip_cycles"],
        final_sink_rate="slope of the least-squares line through the last min(%d, half the record) whole-cycle "
                        "means of depth" % o["rate_cycles"],
        final_rotation_rate="Theil-Sen slope (scipy.stats.theilslopes) of the whole-cycle means of the rotation "
                            "since the start whose cycle lies in the last %g s of whole cycles (at least %d), "
                            "the rotation unwrapped in the shaking plane for a run in the plane (a body rolling "
                            "past 180 degree keeps counting), else the angle from the axis at the start; NaN, "
                            "with final_rotation_rate_reason, for a record shorter than the window"
                            % (o["rotation_rate_window"], cycles.MIN_TREND_CYCLES),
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
        fit_p0_a="least squares of h = h0 + Eq. 10 at t - fit_start, plus a sinusoid at freq, over "
                 "t >= fit_start (h0 free); NaN when sink_after_startup does not exceed "
                 "max(%g m, %g final_depth_std, %g noise)"
                 % (o["depth_abs_band"], o["noise_factor"], o["noise_factor"]),
        fit_p1_a="least squares of h = h0 + Eq. 11 at t - fit_start, plus a sinusoid at freq, over "
                 "t >= fit_start (h0 free); NaN as fit_p0_a",
        fit_p0_h0="the offset h0 of the fit_p0_a fit: its depth at fit_start",
        fit_p1_h0="the offset h0 of the fit_p1_a fit: its depth at fit_start",
        best_p="Eq. 12 over p = 0, 0.1, ..., 1, Eq. 7 solved with variant '%s' (b = initial_sink_velocity, "
               "a = b / final_depth**(p+1))" % o["recipe_variant"] if o["recipe_variant"] == "slope" else
               "Eq. 12 over p = 0, 0.1, ..., 1, a and b interpolated linearly in p between the Eq. 10 "
               "and Eq. 11 fits",
        start_fit_h_eq="least squares of Eq. 10 (h(0) = 0, h_eq and b / h_eq free, the fluidity ~ Gamma(t)**n during "
                       "the ramp with n free in [%g, %g]) to the whole-cycle means from the start of the shaking to "
                       "the last whole cycle before topple_passage_time, each against the model's own cycle mean "
                       "(sinktilt.analysis.sink_fit.fit_from_start); NaN with start_fit_reason when fewer than %d "
                       "cycles, no net sinking, h_eq would pass %g x the deepest cycle mean, or the least "
                       "squares did not converge"
                       % (sink_fit.N_BOUNDS[0], sink_fit.N_BOUNDS[1], sink_fit.MIN_CYCLES, sink_fit.H_EQ_BOUND),
        p_scan_best="Eq. 9 of each p = 0, 0.1, ..., 1 fitted as start_fit_h_eq; p_scan_low and p_scan_high bound "
                    "the p whose n_eff ln(ssr / ssr_min) stays within the chi-square(1) 95 % quantile, n_eff the "
                    "AR(1) effective number of the best fit's residuals (sinktilt.analysis.sink_fit.scan_p)",
        final_depth_spread="standard deviation (ddof=1) over the analysed seeds",
        final_depth_ci95="Student-t 95 % half-width of the mean over the analysed seeds",
        depth_floor="max(%g * median intruder_height (fallback %g m), %g * median final_depth_std)"
                    % (o["depth_floor_fraction"], o["depth_floor_fallback"], o["onset_noise_factor"]),
        tilt_floor="max(%g degree, %g * median final_tilt_folded_std)"
                   % (o["tilt_floor"], o["onset_noise_factor"]),
        gamma_onset=onset % ("sink_after_startup", "depth_floor"),
        gamma_onset_spread=seeds,
        gamma_immersion_onset=onset % ("immersion_after_startup", "depth_floor"),
        gamma_immersion_onset_spread=seeds,
        gamma_onset_fit="intercept of the least-squares line (seed mean of sink_after_startup) = alpha (Gamma - "
                        "Gamma*) over gamma_onset <= Gamma < gamma_plateau (Eq. 1); NaN unless alpha > 0 and "
                        "Gamma* lies between one step below the last Gamma under the floor and gamma_onset",
        alpha="slope of the Eq. 1 line (see gamma_onset_fit)",
        gamma_plateau=plateau % ("final depth", o["plateau_rel_tol"], o["onset_noise_factor"],
                                 o["plateau_min_points"]),
        gamma_plateau_spread=seeds,
        gamma_tilt_onset=onset % ("final_tilt_folded", "tilt_floor"),
        gamma_tilt_onset_spread=seeds,
        gamma_tilt_plateau=plateau % ("final folded tilt", o["plateau_rel_tol"], o["onset_noise_factor"],
                                      o["plateau_min_points"]),
        gamma_tilt_plateau_spread=seeds,
    )


def _trim(t, *series):
    """Cut the common time grid after the last finite depth sample."""
    finite = np.nonzero(np.isfinite(series[0]))[0]
    end = finite[-1] + 1 if finite.size else 0
    return (t[:end],) + tuple(s[:end] for s in series)


def startup_end(freq):
    """End of the start-up (s): the first cycle, the settling transient.

    Model 1's impulsive start dropped the intruder within the first cycle;
    model 2 ramps the walls smoothly, and what sinks during the ramp sinks
    under the shaking, so it counts.
    """
    return 1.0 / freq


def fit_start(ramp_time, freq):
    """Where the Eq. 10/11 fits start (s): the later of the ramp's end and the first cycle.

    Parameters
    ----------
    ramp_time : float
        The run's wall ramp (s); NaN (not recorded) counts as 0.
    freq : float
        Shaking frequency (Hz).

    Returns
    -------
    float
    """
    ramp = float(ramp_time) if np.isfinite(ramp_time) else 0.0
    return max(ramp, 1.0 / freq)


def _min_or_nan(y):
    y = np.asarray(y, dtype=float)
    return float(np.nanmin(y)) if np.isfinite(y).any() else float("nan")


def _max_or_nan(y):
    y = np.asarray(y, dtype=float)
    return float(np.nanmax(y)) if np.isfinite(y).any() else float("nan")


def analyze_run(t, depth, tilt, freq, options=None, tilt_folded=None, immersion=None, ramp_time=0.0,
                rotation=None, rotation_folded=None, turning=None):
    """All per-run values of one run (the regime apart: it needs the intruder's depth floor).

    Parameters
    ----------
    t : array_like
        Time since shaking started (s).
    depth : array_like
        Penetration depth (m, positive down).
    tilt : array_like
        Raw tilt from vertical (degree); may be all NaN.
    freq : float
        Shaking frequency (Hz).
    options : dict, optional
        Overrides of :data:`DEFAULT_OPTIONS`.
    tilt_folded : array_like, optional
        Folded tilt (degree); default the raw tilt (a body without symmetry).
    immersion : array_like, optional
        Immersion of the lowest point below the local surface (m); default NaN.
    ramp_time : float
        The run's wall ramp (s), for :func:`fit_start` and the fits from the
        start of the shaking (:func:`sinktilt.analysis.sink_fit.fits_to_topple`).
    rotation, rotation_folded : array_like, optional
        The angle the axis turned since the start (degree,
        :func:`results_schema.tilt.rotation_since_start`) and its fold;
        default the raw and the folded tilt (a body that starts upright).
        Without ``rotation_folded`` a given rotation is not folded.
    turning : array_like, optional
        The rotation whose rate at the end is ``final_rotation_rate``
        (degree): in the plane, unwrapped
        (:func:`sinktilt.analysis.lean.plane_rotation`); default
        ``rotation``.

    Returns
    -------
    dict
        The per-run variables of :data:`results_schema.summary_layout.SUMMARY_VARS`
        but ``regime``, keyed by their names: floats (NaN where undefined),
        and the texts of the ``*_reason`` variables ("" where there is none).
    """
    o = dict(DEFAULT_OPTIONS, **(options or {}))
    t = np.asarray(t, float)
    nan_series = np.full(t.shape, np.nan)
    tilt_folded = tilt if tilt_folded is None else tilt_folded
    if rotation is None:  # a body that starts upright: its tilt is its rotation
        rotation, rotation_folded = tilt, tilt_folded if rotation_folded is None else rotation_folded
    rotation_folded = rotation if rotation_folded is None else rotation_folded
    turning = rotation if turning is None else turning
    immersion = nan_series if immersion is None else immersion
    t, depth, tilt, tilt_folded, immersion, rotation, rotation_folded, turning = _trim(
        t, *(np.asarray(y, float) for y in (depth, tilt, tilt_folded, immersion, rotation, rotation_folded,
                                            turning)))
    nan = float("nan")
    r = {}
    fd, fd_std, n = fin.final_value(t, depth, freq, n_cycles=o["final_cycles"])
    ft, ft_std, _ = fin.final_value(t, tilt, freq, n_cycles=o["final_cycles"])
    ff, ff_std, _ = fin.final_value(t, tilt_folded, freq, n_cycles=o["final_cycles"])
    fi, fi_std, _ = fin.final_value(t, immersion, freq, n_cycles=o["final_cycles"])
    r.update(final_depth=fd, final_depth_std=fd_std, final_tilt=ft, final_tilt_std=ft_std, final_cycles=n,
             final_tilt_folded=ff, final_tilt_folded_std=ff_std, final_immersion=fi, final_immersion_std=fi_std,
             max_tilt_raw=_max_or_nan(tilt))
    fr, _, _ = fin.final_value(t, rotation_folded, freq, n_cycles=o["final_cycles"])
    finite_tilt = tilt[np.isfinite(tilt)]
    r.update(start_tilt=float(finite_tilt[0]) if finite_tilt.size else nan, max_rotation=_max_or_nan(rotation),
             final_rotation_folded=fr, record_end=float(t[-1]) if t.size else nan,
             tilt_passage_time=fin.first_passage(t, rotation, reg.TILT_DEG),
             topple_passage_time=fin.first_passage(t, rotation, reg.TOPPLE_DEG))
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
    r["final_rotation_rate"], r["final_rotation_rate_reason"] = fin.final_rotation_rate(
        t, turning, freq, window=o["rotation_rate_window"])
    t_up = startup_end(freq)
    r["startup_end"] = t_up
    r["fit_start"] = t_fit = fit_start(ramp_time, freq)
    r["sink_after_startup"] = fin.gain_after(t, depth, t_up, fd)
    r["immersion_after_startup"] = fin.gain_after(t, immersion, t_up, fi)
    r["tilt_oscillation"] = cycles.oscillation_amplitude(t, tilt, freq, o["slip_cycles"])
    r["depth_settled"] = int(np.isfinite(r["sink_time_cyclic"]))
    r["tilt_settled"] = int(np.isfinite(r["tilt_time_cyclic"]))
    v0 = fin.initial_sink_velocity(t, depth, freq)
    r["initial_sink_velocity"] = v0
    # Fits and the fast/slow split only mean something for a run that sinks
    # after the start-up (a start-up drop alone is not the model's sinking).
    sinks = bool(np.isfinite(r["sink_after_startup"])
                 and r["sink_after_startup"] > max(o["depth_abs_band"], o["noise_factor"] * fd_std,
                                                   o["noise_factor"] * d_noise))
    if sinks:
        r.update(fin.fast_slow_split(t, depth, freq, fraction=o["fast_fraction"], v0=v0, final=fd))
    else:
        r.update(fast_sink_time=nan, fast_sink_depth=nan, creep_depth=nan, creep_rate=nan)
    for name, fit in (("p0", model.fit_p0), ("p1", model.fit_p1)):
        res = fit(t, depth, freq=freq, t_start=t_fit) if sinks else model._nan_fit("does not sink")
        for key in ("a", "b", "a_err", "b_err", "rms", "h0"):
            r["fit_%s_%s" % (name, key)] = res[key]
    r["best_p"] = r["best_p_sq_residual"] = nan
    if sinks and np.isfinite(v0) and v0 > 0:
        rec = model.paper_recipe(t, depth, g=o["gravity"], variant=o["recipe_variant"], freq=freq,
                                 h_eq=fd, b=v0)
        r["best_p"] = rec["best_p"]
        if np.isfinite(rec["best_p"]):
            r["best_p_sq_residual"] = float(np.nanmin(rec["sq_residuals"]))
    # Eq. 10 and Eq. 12's p from the start of the shaking, to the topple (issue 30): the recipe above takes
    # b from the initial slope, which a ramp from rest makes zero; these fit every constant
    r.update(sink_fit.summary_values(*sink_fit.fits_to_topple(t, depth, freq, ramp_time,
                                                              r["topple_passage_time"])))
    return r


def _exclusion_reason(status, t, depth, freq):
    if status != states.OK:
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


def _thresholds_1d(gamma, curves, spread_se, noise, floors, o):
    """Per-intruder thresholds from one set of curves over Gamma (seed means, or one seed).

    ``curves`` has ``sink`` (sinking after the start-up), ``immersion``
    (immersion gained after the start-up), ``depth`` (final depth) and
    ``tilt`` (final folded tilt); ``spread_se`` and ``noise`` have ``depth``
    and ``tilt``; ``floors`` has ``depth`` and ``tilt``.
    """
    plateau = dict(rel_tol=o["plateau_rel_tol"], min_points=o["plateau_min_points"],
                   noise_factor=o["onset_noise_factor"])
    on, on_r = thr.gamma_onset(gamma, curves["sink"], floors["depth"])
    ion, ion_r = thr.gamma_onset(gamma, curves["immersion"], floors["depth"])
    pl, pl_lev, pl_r = thr.gamma_plateau(gamma, curves["depth"], noise=max(noise["depth"], spread_se["depth"]),
                                         onset=on, **plateau)
    fit = thr.fit_eq1(gamma, curves["sink"], on, pl)
    ton, ton_r = thr.gamma_onset(gamma, curves["tilt"], floors["tilt"])
    tpl, tpl_lev, tpl_r = thr.gamma_plateau(gamma, curves["tilt"], noise=max(noise["tilt"], spread_se["tilt"]),
                                            onset=ton, **plateau)
    return dict(gamma_onset=on, gamma_onset_reason=on_r,
                gamma_immersion_onset=ion, gamma_immersion_onset_reason=ion_r,
                gamma_onset_fit=fit["gamma_star"], gamma_onset_fit_err=fit["gamma_star_err"],
                alpha=fit["alpha"], alpha_err=fit["alpha_err"], alpha_reason=fit["reason"],
                gamma_plateau=pl, gamma_plateau_reason=pl_r, plateau_depth=pl_lev,
                gamma_tilt_onset=ton, gamma_tilt_onset_reason=ton_r,
                gamma_tilt_plateau=tpl, gamma_tilt_plateau_reason=tpl_r, plateau_tilt=tpl_lev)


def _median(values):
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(np.median(v)) if v.size else 0.0


def _series(study, name, run_dims, shape):
    """A study series on run_dims + ('time',), NaN if the study lacks it."""
    if name in study.variables:
        return study[name].transpose(*(run_dims + ("time",))).values.astype(float)
    return np.full(shape, np.nan)


def _folded_tilt(study, tilt, run_dims):
    """The study's tilt_folded, or (an older study) the raw tilt folded by intruder."""
    if "tilt_folded" in study.variables:
        return study["tilt_folded"].transpose(*(run_dims + ("time",))).values.astype(float)
    folded = np.empty_like(tilt)
    for i, intruder in enumerate(study["intruder"].values):
        folded[i] = fold_intruder_tilt(tilt[i], str(intruder))
    return folded


def _rotations(study, a):
    """The rotation since the start of every run, its fold by the run's intruder and aspect ratio, and the turning.

    The turning is the rotation whose rate at the end is ``final_rotation_rate``: in the plane
    (``geometry`` 'plane', whose intruder turns about y only) the signed in-plane angle unwrapped
    (:func:`sinktilt.analysis.lean.plane_rotation`), so that a body rolling past 180 degree keeps counting
    where the angle between two axes turns back; elsewhere, or without an azimuth, the rotation itself.
    """
    azimuth = _series(study, "tilt_azimuth", a.run_dims, a.depth.shape) if "tilt_azimuth" in study.variables \
        else None
    width = a.per_run("intruder_diameter", np.nan, float)
    geometry = a.per_run("geometry", "", object)
    rotation = np.full(a.depth.shape, np.nan)
    folded = np.full(a.depth.shape, np.nan)
    turning = np.full(a.depth.shape, np.nan)
    intruders = a.template["intruder"].values
    for idx in np.ndindex(*a.shape):
        rotation[idx] = rotation_since_start(a.tilt[idx], None if azimuth is None else azimuth[idx])
        with np.errstate(invalid="ignore", divide="ignore"):
            aspect = a.height[idx] / width[idx]
        aspect = aspect if np.isfinite(aspect) else 1.0  # an older study without the sizes: the square
        folded[idx] = fold_intruder_tilt(rotation[idx], str(intruders[idx[0]]), aspect)
        in_plane = azimuth is not None and str(geometry[idx]) == "plane"
        turning[idx] = plane_rotation(a.tilt[idx], azimuth[idx]) if in_plane else rotation[idx]
    return rotation, folded, turning


def _seed_fractions(regimes, included, seed_axis):
    """Fractions of the included seeds that tilt and that topple, with their Wilson intervals."""
    out = {}
    for name, which in (("fraction_tilted", reg.TILTED), ("fraction_toppled", reg.TOPPLES)):
        k, n = reg.count(regimes, included, which, axis=seed_axis)
        out[name], out[name + "_lo"], out[name + "_hi"] = thr.wilson_interval(k, n)
    return out


def analyze_study(study, options=None):
    """Analyse a study dataset into a summary dataset.

    Four steps, each a function of its own: every run on its own
    (:func:`_analyze_runs`), the noise floors and each run's regime
    (:func:`_floors`, :func:`_regimes`), the statistics across seeds
    (:func:`_across_seeds`) and the thresholds across Γ
    (:func:`_across_gamma`).

    Parameters
    ----------
    study : xarray.Dataset
        A study (names of :mod:`results_schema.layout`): ``depth`` and ``tilt``
        on (intruder, gamma, seed, ..., time), ``...`` being ``variant`` or an
        older study's other varied parameters; ``freq``, ``status``,
        ``run_id``; ``tilt_folded``, ``immersion`` and ``ramp_time`` where it
        has them.
    options : dict, optional
        Overrides of :data:`DEFAULT_OPTIONS`.

    Returns
    -------
    xarray.Dataset
        The summary (names of :mod:`results_schema.summary_layout`).
    """
    o = dict(DEFAULT_OPTIONS, **(options or {}))
    unknown = sorted(set(o) - set(DEFAULT_OPTIONS))
    if unknown:
        raise ValueError("unknown analysis options: %s" % ", ".join(unknown))
    a = _inputs(study)
    LOG.debug("analyze: %d runs on %s, %d time points to t = %.4g s; options: %s", int(np.prod(a.shape)),
              " x ".join("%d %s" % (n, d) for n, d in zip(a.shape, a.run_dims)), a.t.size,
              a.t[-1] if a.t.size else np.nan,
              ", ".join("%s=%s%s" % (k, v, "" if v == DEFAULT_OPTIONS[k] else " (default %s)" % DEFAULT_OPTIONS[k])
                        for k, v in sorted(o.items())))
    r = _analyze_runs(study, a, o)
    for entry in r.excluded:
        LOG.debug("analyze: run %s (%s): left out: %s", entry["run_id"],
                  " ".join("%s=%s" % (d, entry[d]) for d in a.run_dims), entry["reason"])
    out = _summary_frame(study, a)
    floors, noise, last = _floors(a, r, o)
    regimes = _regimes(a, r, floors)
    _put(out, "run_id", a.run_dims, a.run_id.astype(str))
    _put(out, "status", a.run_dims, a.status.astype(str))
    _put(out, "included", a.run_dims, r.included)
    _put(out, "exclusion_reason", a.run_dims, r.reasons.astype(str))
    for n in r.run_names:
        if n in r.texts:
            _put(out, n, a.run_dims, r.texts[n].astype(str))
        elif n in r.res or n in r.ints:
            _put(out, n, a.run_dims, r.res[n] if n in r.res else r.ints[n])
    _put(out, "regime", a.run_dims, regimes.astype(str))
    _across_seeds(out, a, r, regimes)
    _across_gamma(out, a, r, floors, noise, last, o)
    _attributes(out, study, o, r.excluded)
    if LOG.isEnabledFor(logging.DEBUG):
        _debug_thresholds(out, a.intr_dims)
    return out


#: the per-intruder values the debug log reports, with their units
_DEBUG_THRESHOLDS = (("depth_floor", "m"), ("tilt_floor", "deg"), ("gamma_onset", ""), ("gamma_tilt_onset", ""),
                     ("gamma_plateau", ""), ("gamma_slide", ""))


def _debug_thresholds(out, dims):
    """Log each intruder's (and variant's) floors and thresholds, with why one was not found."""
    for idx in np.ndindex(*tuple(out.sizes[d] for d in dims)):
        where = dict(zip(dims, idx))
        parts = []
        for name, units in _DEBUG_THRESHOLDS:
            value = float(out[name].isel(where))
            reason = str(out[name + "_reason"].isel(where).values) if name + "_reason" in out else ""
            parts.append("%s %.4g%s%s" % (name, value, " " + units if units else "",
                                           " (%s)" % reason if reason and not np.isfinite(value) else ""))
        label = " ".join("%s=%s" % (d, out[d].values[i]) for d, i in where.items())
        LOG.debug("analyze: %s: %s", label, "; ".join(parts))


class _Inputs(object):
    """The study's arrays on (run dims..., time), the run dims in the layout's order."""


def _inputs(study):
    """The arrays every step reads (:class:`_Inputs`)."""
    import xarray as xr

    for name in ("depth", "freq"):
        if name not in study.variables:
            raise ValueError("study has no '%s'" % name)
    a = _Inputs()
    depth = study["depth"]
    run_dims = tuple(d for d in depth.dims if d != "time")
    missing_dims = [d for d in layout.STUDY_RUN_DIMS if d not in run_dims]
    if missing_dims:
        raise ValueError("study depth lacks the run dimension(s) %s" % ", ".join(missing_dims))
    # the layout's order first, any extra sweep dimension after
    a.run_dims = tuple(layout.STUDY_RUN_DIMS) + tuple(d for d in run_dims if d not in layout.STUDY_RUN_DIMS)
    depth = depth.transpose(*(a.run_dims + ("time",)))
    a.template = depth.isel(time=0, drop=True)
    a.shape = a.template.shape

    def per_run(name, fill, dtype):
        if name in study.variables:
            return xr.broadcast(study[name], a.template)[0].transpose(*a.run_dims).values.astype(dtype)
        return np.full(a.shape, fill, dtype=dtype)

    a.per_run = per_run
    a.depth = depth.values
    a.tilt = _series(study, "tilt", a.run_dims, a.depth.shape)
    a.folded = _folded_tilt(study, a.tilt, a.run_dims)
    a.immersion = _series(study, "immersion", a.run_dims, a.depth.shape)
    a.base_z = _series(study, "base_z", a.run_dims, a.depth.shape)
    a.height = per_run("intruder_height", np.nan, float)
    a.rotation, a.rotation_folded, a.turning = _rotations(study, a)
    a.t = study["time"].values.astype(float)
    a.freq = per_run("freq", np.nan, float)
    a.status = per_run("status", states.OK, object)
    a.has_ids = "run_id" in study.variables
    a.run_id = per_run("run_id", "", object)
    a.ramp = per_run("ramp_time", 0.0, float)
    # the per-intruder dims (no gamma, no seed) and the order that puts gamma, then seed, last
    a.seed_axis = a.run_dims.index("seed")
    a.gam_dims = tuple(d for d in a.run_dims if d != "seed")
    a.intr_dims = tuple(d for d in a.gam_dims if d != "gamma")
    a.intr_shape = tuple(a.template.sizes[d] for d in a.intr_dims)
    a.order_run = [a.run_dims.index(d) for d in a.intr_dims] + [a.run_dims.index("gamma"), a.seed_axis]
    return a


#: the per-run values that :func:`analyze_study` puts by name; :func:`analyze_run` computes every other one
_PUT_BY_NAME = ("run_id", "status", "included", "exclusion_reason", "regime")


class _Runs(object):
    """Per-run results: ``res`` (float), ``ints``, ``texts``, ``included``, ``reasons``, ``excluded``, ``run_names``."""


def _analyze_runs(study, a, o):
    """Step 1: every run on its own (:func:`analyze_run`), and the bed's sliding."""
    r = _Runs()
    r.run_names = [n for n, v in summary_layout.SUMMARY_VARS.items() if v.dims == (layout.RUN,)]
    r.res = dict((n, np.full(a.shape, np.nan)) for n in r.run_names
                 if summary_layout.SUMMARY_VARS[n].dtype == "float64")
    # per-run counts and flags: 0 for a run left out
    r.ints = dict((n, np.zeros(a.shape, dtype=np.int64)) for n in r.run_names
                  if summary_layout.SUMMARY_VARS[n].dtype == "int64" and n not in _PUT_BY_NAME)
    r.texts = dict((n, np.full(a.shape, "", dtype=object)) for n in r.run_names
                   if summary_layout.SUMMARY_VARS[n].dtype == "str" and n not in _PUT_BY_NAME)
    r.included = np.zeros(a.shape, dtype=np.int64)
    r.reasons = np.empty(a.shape, dtype=object)
    r.excluded = []
    for idx in np.ndindex(*a.shape):
        reason = _exclusion_reason(str(a.status[idx]), a.t, a.depth[idx], float(a.freq[idx]))
        r.reasons[idx] = reason
        if reason and not is_design_run(a.status[idx], a.run_id[idx] if a.has_ids else None):
            continue  # no run of the sweep: nothing to list
        if reason:
            entry = dict(run_id=str(a.run_id[idx]), status=str(a.status[idx]), reason=reason)
            for d, i in zip(a.run_dims, idx):
                entry[d] = _json_value(a.template[d].values[i])
            r.excluded.append(entry)
            continue
        r.included[idx] = 1
        values = analyze_run(a.t, a.depth[idx], a.tilt[idx], float(a.freq[idx]), o, tilt_folded=a.folded[idx],
                             immersion=a.immersion[idx], ramp_time=float(a.ramp[idx]), rotation=a.rotation[idx],
                             rotation_folded=a.rotation_folded[idx], turning=a.turning[idx])
        for n, v in values.items():
            (r.ints if n in r.ints else r.texts if n in r.texts else r.res)[n][idx] = v
        r.res["floor_clearance"][idx] = _min_or_nan(a.base_z[idx])
    # the bed's own sliding is measured whether or not there is an intruder to analyse
    if "surface_slip" in study.variables:
        slip = study["surface_slip"].transpose(*(a.run_dims + ("time",))).values
        for idx in np.ndindex(*a.shape):
            if str(a.status[idx]) == states.OK:
                r.res["surface_slip_amplitude"][idx] = fluidization.slip_amplitude(
                    a.t, slip[idx], float(a.freq[idx]), o["slip_cycles"])
        # relative to the run's own wall amplitude A = Gamma g / (2 pi f)^2
        with np.errstate(invalid="ignore", divide="ignore"):
            r.res["surface_slip_ratio"] = r.res["surface_slip_amplitude"] / a.per_run("amplitude", np.nan, float)
    return r


def _summary_frame(study, a):
    """The summary dataset with its coordinates and nothing else yet."""
    import xarray as xr

    coords = dict((d, a.template[d]) for d in a.run_dims)
    for name in summary_layout.SUMMARY_COORDS:
        if name in study.coords and name not in coords and name != "time":
            coords[name] = study.coords[name]
    # the parameters: on variant, or scalar (a study collected with the variant layout)
    for name, coord in study.coords.items():
        if name not in coords and "time" not in coord.dims and set(coord.dims) <= set(a.run_dims):
            coords[name] = coord.variable
    return xr.Dataset(coords=coords)


def _put(out, name, dims, values):
    """Add a summary variable with its declared attributes."""
    out[name] = (dims, values, summary_layout.SUMMARY_VARS[name].attrs())


def _floors(a, r, o):
    """Step 2a: the depth and tilt noise floors of each intruder (and variant).

    Returns
    -------
    floors, noise : dict of ndarray on the per-intruder dims
    last : dict of per-run arrays with gamma, then seed, as the last axes
    """
    last = dict((n, np.transpose(r.res[n], a.order_run)) for n in (
        "final_depth", "final_tilt_folded", "final_depth_std", "final_tilt_folded_std",
        "sink_after_startup", "immersion_after_startup"))
    height_l = np.transpose(a.height, a.order_run)
    incl_l = np.transpose(r.included, a.order_run)
    floors = dict(depth=np.full(a.intr_shape, np.nan), tilt=np.full(a.intr_shape, np.nan))
    noise = dict(depth=np.zeros(a.intr_shape), tilt=np.zeros(a.intr_shape))
    for idx in np.ndindex(*a.intr_shape):
        h_med = _median(np.where(incl_l[idx] == 1, height_l[idx], np.nan))
        abs_floor = o["depth_floor_fraction"] * h_med if h_med > 0 else o["depth_floor_fallback"]
        noise["depth"][idx] = _median(last["final_depth_std"][idx])
        noise["tilt"][idx] = _median(last["final_tilt_folded_std"][idx])
        floors["depth"][idx] = thr.noise_floor(abs_floor, [noise["depth"][idx]], o["onset_noise_factor"])
        floors["tilt"][idx] = thr.noise_floor(o["tilt_floor"], [noise["tilt"][idx]], o["onset_noise_factor"])
    return floors, noise, last


def _regimes(a, r, floors):
    """Step 2b: the regime of each included run (:func:`sinktilt.analysis.regime.regime`)."""
    regimes = np.full(a.shape, "", dtype=object)
    # the centre's sinking stands in for the immersion where a run has none (older studies)
    gain = np.where(np.isfinite(r.res["immersion_after_startup"]), r.res["immersion_after_startup"],
                    r.res["sink_after_startup"])
    for idx in np.ndindex(*a.shape):
        if r.included[idx]:
            intr_idx = tuple(idx[a.run_dims.index(d)] for d in a.intr_dims)
            regimes[idx] = reg.regime(gain[idx], floors["depth"][intr_idx], r.res["max_rotation"][idx],
                                      r.res["final_rotation_folded"][idx])
    return regimes


def _across_seeds(out, a, r, regimes):
    """Step 3: means, spreads and intervals over seeds, and the fractions of seeds that tilt."""
    for name in ("final_depth", "final_immersion", "final_tilt", "final_tilt_folded", "sink_time", "tilt_time",
                 "sink_time_cyclic", "tilt_time_cyclic"):
        mean, spread, ci, n = thr.seed_statistics(r.res[name], axis=a.seed_axis)
        _put(out, name + "_mean", a.gam_dims, mean)
        _put(out, name + "_spread", a.gam_dims, spread)
        if name + "_ci95" in summary_layout.SUMMARY_VARS:
            _put(out, name + "_ci95", a.gam_dims, ci)
        if name == "final_depth":
            _put(out, "n_seeds", a.gam_dims, n.astype(np.int64))
    for name, values in _seed_fractions(regimes, r.included, a.seed_axis).items():
        _put(out, name, a.gam_dims, values)


def _across_gamma(out, a, r, floors, noise, last, o):
    """Step 4: onsets, plateaus and the Eq. 1 fit across Γ (seed means and each seed), and the sliding threshold."""
    gamma = a.template["gamma"].values.astype(float)
    g_axis = a.gam_dims.index("gamma")
    cnt = np.moveaxis(out["n_seeds"].values, g_axis, -1)
    means = dict((k, np.moveaxis(out[n + "_mean"].values, g_axis, -1))
                 for k, n in (("depth", "final_depth"), ("tilt", "final_tilt_folded")))
    for k, n in (("sink", "sink_after_startup"), ("immersion", "immersion_after_startup")):
        means[k] = np.moveaxis(thr.seed_statistics(r.res[n], axis=a.seed_axis)[0], g_axis, -1)
    ses = {}
    for k, n in (("depth", "final_depth"), ("tilt", "final_tilt_folded")):
        sp = np.moveaxis(out[n + "_spread"].values, g_axis, -1)
        with np.errstate(invalid="ignore", divide="ignore"):
            ses[k] = sp / np.sqrt(np.maximum(cnt, 1))
    seed_curves = dict(sink="sink_after_startup", immersion="immersion_after_startup", depth="final_depth",
                       tilt="final_tilt_folded")
    float_names = ["depth_floor", "tilt_floor", "gamma_onset", "gamma_onset_spread", "gamma_immersion_onset",
                   "gamma_immersion_onset_spread", "gamma_onset_fit", "gamma_onset_fit_err", "alpha", "alpha_err",
                   "gamma_plateau", "gamma_plateau_spread", "plateau_depth", "gamma_tilt_onset",
                   "gamma_tilt_onset_spread", "gamma_tilt_plateau", "gamma_tilt_plateau_spread", "plateau_tilt"]
    text_names = ["gamma_onset_reason", "gamma_immersion_onset_reason", "alpha_reason", "gamma_plateau_reason",
                  "gamma_tilt_onset_reason", "gamma_tilt_plateau_reason"]
    iv = dict((n, np.full(a.intr_shape, np.nan)) for n in float_names)
    iv.update((n, np.full(a.intr_shape, "", dtype=object)) for n in text_names)
    for idx in np.ndindex(*a.intr_shape):
        fl = dict((k, floors[k][idx]) for k in floors)
        nz = dict((k, noise[k][idx]) for k in noise)
        iv["depth_floor"][idx] = fl["depth"]
        iv["tilt_floor"][idx] = fl["tilt"]
        vals = _thresholds_1d(gamma, dict((k, means[k][idx]) for k in means),
                              dict((k, _median(ses[k][idx])) for k in ses), nz, fl, o)
        for n, v in vals.items():
            iv[n][idx] = v
        # the same rules on each seed alone, for the spread across seeds
        per_seed = dict((n, []) for n in ("gamma_onset", "gamma_immersion_onset", "gamma_plateau",
                                          "gamma_tilt_onset", "gamma_tilt_plateau"))
        for s in range(last["final_depth"][idx].shape[-1]):
            if not np.any(np.isfinite(last["final_depth"][idx][:, s])):
                continue
            curves = dict((k, last[n][idx][:, s]) for k, n in seed_curves.items())
            sv = _thresholds_1d(gamma, curves, dict(depth=0.0, tilt=0.0), nz, fl, o)
            for n in per_seed:
                per_seed[n].append(sv[n])
        for n, lst in per_seed.items():
            values = np.asarray(lst, dtype=float)
            values = values[np.isfinite(values)]
            iv[n + "_spread"][idx] = float(np.std(values, ddof=1)) if values.size > 1 else np.nan
    # the sliding threshold of the bed surface, on the seed-mean slip ratio
    slip_l = np.transpose(r.res["surface_slip_ratio"], a.order_run)
    for n in ("gamma_slide", "gamma_last_solid"):
        iv[n] = np.full(a.intr_shape, np.nan)
    iv["gamma_slide_reason"] = np.full(a.intr_shape, "", dtype=object)
    for idx in np.ndindex(*a.intr_shape):
        # the seed mean at each Gamma; NaN where no seed measured it (a Gamma the design does not hold)
        counted = np.isfinite(slip_l[idx]).sum(axis=-1)
        amp = np.where(counted > 0, np.nansum(slip_l[idx], axis=-1) / np.maximum(counted, 1), np.nan)
        found = fluidization.sliding_threshold(gamma, amp, o["slip_ratio"])
        iv["gamma_slide"][idx] = found["gamma_slide"]
        iv["gamma_last_solid"][idx] = found["gamma_last_solid"]
        iv["gamma_slide_reason"][idx] = "" if np.isfinite(found["gamma_slide"]) else found["reason"]
    float_names += ["gamma_slide", "gamma_last_solid"]
    text_names += ["gamma_slide_reason"]
    for n in float_names:
        _put(out, n, a.intr_dims, iv[n])
    for n in text_names:
        _put(out, n, a.intr_dims, iv[n].astype(str))


def _attributes(out, study, o, excluded):
    """The criteria of every variable and the summary's global attributes."""
    crit = _criteria(o)
    for name, text in crit.items():
        if name in out:
            out[name].attrs["criterion"] = text
    for name in ("final_immersion_spread", "final_tilt_spread", "final_tilt_folded_spread", "sink_time_spread",
                 "tilt_time_spread", "sink_time_cyclic_spread", "tilt_time_cyclic_spread"):
        out[name].attrs["criterion"] = crit["final_depth_spread"]
    for name in ("final_immersion_ci95", "final_tilt_ci95", "final_tilt_folded_ci95"):
        out[name].attrs["criterion"] = crit["final_depth_ci95"]
    shared = ((("fit_p0_b", "fit_p0_a"), ("fit_p1_b", "fit_p1_a"), ("fraction_tilted_hi", "fraction_tilted_lo"),
               ("fraction_toppled_lo", "fraction_tilted_lo"), ("fraction_toppled_hi", "fraction_tilted_lo"))
              + tuple((x, "start_fit_h_eq") for x in ("start_fit_rate", "start_fit_b", "start_fit_n", "start_fit_rms",
                                                      "start_fit_reason"))
              + tuple((x, "p_scan_best") for x in ("p_scan_low", "p_scan_high", "p_scan_reason")))
    for x, y in shared:
        out[x].attrs["criterion"] = crit[y]
    out.attrs = dict(
        schema_version=layout.SCHEMA_VERSION,
        title="sinktilt analysis summary",
        study_schema_version=str(study.attrs.get("schema_version", "")),
        # studies collected before the attribute existed were all made by model 1
        model_version=int(study.attrs.get("model_version", 1)),
        excluded_runs=json.dumps(excluded, sort_keys=True),
        analysis_options=json.dumps(o, sort_keys=True),
        # the study this was computed from: its collection fingerprint and title
        source_study_inputs_sha256=str(study.attrs.get("inputs_sha256", "")),
        source_study_title=str(study.attrs.get("title", "")),
    )
    out.attrs.update(cf.global_attrs("sinktilt.analysis.pipeline.analyze_study", str(study.attrs.get("history", "")),
                                     dated=False))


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
    folder = Study(out_dir)
    nc_path, csv_path = folder.summary_path, folder.summary_csv_path
    with atomic_path(nc_path) as tmp:
        # the flags and counts in their narrow storage types (results_schema.summary_layout FLAG, COUNT)
        netcdf.write_dataset(summary, tmp, declared=summary_layout.SUMMARY_VARS)
    # Broadcast scalars and per-level variables onto the run rows.
    run_dims = summary["final_depth"].dims
    table = summary.drop_vars([c for c in summary.coords if summary[c].dims == ()])
    df = table.to_dataframe().reorder_levels(list(run_dims)).sort_index()
    columns = [c for c in summary_layout.SUMMARY_VARS if c in df.columns]
    columns += [c for c in df.columns if c not in columns]
    with atomic_path(csv_path) as tmp:
        df[columns].to_csv(tmp, float_format="%.10g")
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
    folder = Study(out_dir)
    if not os.path.exists(folder.study_path):
        raise FileNotFoundError("no study at %s (run `python run.py collect --out %s` first)"
                                % (folder.study_path, out_dir))
    LOG.debug("analyze: reading %s", folder.study_path)
    return write_summary(analyze_study(folder.open_study(), options), out_dir)
