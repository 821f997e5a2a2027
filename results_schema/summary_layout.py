"""Names, units and shapes of the analysis summary ``DIR/summary.nc``.

Plain Python (no xarray), like :mod:`results_schema.layout`, whose
:class:`~results_schema.layout.Var` it uses.  ``sinktilt.analysis.pipeline`` writes
exactly these names; ``results_schema.validate`` checks them.

Three levels:

* per run, dims ``RUN`` (intruder, gamma, seed, and any other run dimension
  of the study): the values of one run (NaN for a run left out);
* per (intruder, gamma), across seeds: mean, spread (standard deviation) and
  95 % confidence half-width; the fractions of seeds that tilt or topple,
  with their 95 % Wilson score intervals;
* per intruder, across Gamma: the thresholds, each with a ``*_reason`` text
  ("" when found) and a ``*_spread`` across per-seed estimates.

A study with run dimensions beyond intruder, gamma and seed gives the
per-(intruder, gamma) and per-intruder variables those extra dimensions too,
after the listed ones.  Every variable carries ``units`` and ``long_name``; the
rule that defines it is in its ``criterion`` attribute where one applies.
"""

from collections import OrderedDict

from .layout import RUN, STUDY_COORDS, Var

#: Dims of the per-(intruder, gamma) statistics across seeds.
PER_GAMMA = ("intruder", "gamma")
#: Dims of the per-intruder thresholds across Gamma.
PER_INTRUDER = ("intruder",)

#: Coordinates of a summary: those of the study without time.
SUMMARY_COORDS = OrderedDict((name, v) for name, v in STUDY_COORDS.items() if name != "time")


def _run(units, long_name, dtype="float64", storage=None):
    return Var(units, long_name, dtype, (RUN,), storage=storage)


def _gam(units, long_name, dtype="float64", storage=None):
    return Var(units, long_name, dtype, PER_GAMMA, storage=storage)


#: How summary.nc stores the 0/1 flags and the counts (the analysis computes them as int64; reading widens
#: them back, results_schema.reading): a flag in one byte, a count of cycles or seeds in two (32767 at most)
FLAG, COUNT = "int8", "int16"


def _intr(units, long_name, dtype="float64"):
    return Var(units, long_name, dtype, PER_INTRUDER)


SUMMARY_VARS = OrderedDict([
    # ---------------------------------------------------------------- per run
    ("run_id", _run("", "stable id of the run's parameter record", "str")),
    ("status", _run("", "run status in the study ('ok', 'failed', 'missing'; 'absent': a cell not in the design)",
                    "str")),
    ("included", _run("1", "1 = analysed, 0 = left out", "int64", FLAG)),
    ("exclusion_reason", _run("", "why the run was left out ('' if analysed)", "str")),
    ("final_depth", _run("m", "final penetration depth (mean over the last whole cycles)")),
    ("final_depth_std", _run("m", "spread of the final depth (std of the averaged cycle means)")),
    ("final_immersion", _run("m", "final immersion of the intruder's lowest point below the local bed surface "
                                  "(mean over the last whole cycles; NaN if the study has no immersion)")),
    ("final_immersion_std", _run("m", "spread of the final immersion (std of the averaged cycle means)")),
    ("final_tilt", _run("degree", "final raw tilt of the axis from vertical (mean over the last whole cycles)")),
    ("final_tilt_std", _run("degree", "spread of the final raw tilt (std of the averaged cycle means)")),
    ("final_tilt_folded", _run("degree", "final folded tilt: from the nearest face-down orientation (mean over "
                                         "the last whole cycles)")),
    ("final_tilt_folded_std", _run("degree", "spread of the final folded tilt (std of the averaged cycle means)")),
    ("max_tilt_raw", _run("degree", "largest raw tilt over the record")),
    # not "initial_tilt", the parameter (the tilt the intruder is placed at): a study and its summary merge
    ("start_tilt", _run("degree", "raw tilt at the start of the shaking (a body that rests leaning)")),
    ("max_rotation", _run("degree", "largest rotation of the axis since the start of the shaking")),
    ("final_rotation_folded", _run("degree", "final rotation since the start of the shaking, folded (mean over "
                                             "the last whole cycles)")),
    ("tilt_passage_time", _run("s", "first time the rotation since the start reaches the tilt threshold "
                                    "(NaN: not by record_end)")),
    ("topple_passage_time", _run("s", "first time the rotation since the start reaches the topple threshold "
                                      "(NaN: not by record_end)")),
    ("record_end", _run("s", "time of the run's last recorded sample (where unreached passages are censored)")),
    ("floor_clearance", _run("m", "lowest height of the intruder's lowest point above the container's floor")),
    ("regime", _run("", "regime of the run: 'at rest', 'topples', 'tilts' or 'sinks upright' ('' if left out)",
                    "str")),
    ("final_cycles", _run("1", "number of whole cycles averaged for the final values", "int64", COUNT)),
    ("sink_time", _run("s", "sink time: cycle-mean depth stays within a band of the final depth")),
    ("tilt_time", _run("s", "tilt time: cycle-mean tilt stays within a band of the final tilt")),
    ("sink_time_cyclic", _run("s", "sink time, paper's criterion: onset of purely cyclic depth")),
    ("tilt_time_cyclic", _run("s", "tilt time, paper's criterion: onset of purely cyclic tilt")),
    ("depth_settled", _run("1", "1 if the depth is purely cyclic by the end of the record, else 0", "int64",
                          FLAG)),
    ("tilt_settled", _run("1", "1 if the tilt is purely cyclic by the end of the record, else 0", "int64",
                         FLAG)),
    ("initial_sink_velocity", _run("m/s", "initial sink velocity dh/dt at the start of shaking")),
    ("fast_sink_time", _run("s", "end of the fast-sink stage")),
    ("fast_sink_depth", _run("m", "depth at the end of the fast-sink stage")),
    ("creep_depth", _run("m", "depth gained in the slow creep (final minus fast-sink depth)")),
    ("creep_rate", _run("m/s", "mean sink rate during the slow creep")),
    ("startup_end", _run("s", "end of the start-up: the first shaking cycle (the settling transient)")),
    ("fit_start", _run("s", "where the Eq. 10/11 fits start: the later of the wall ramp's end and the first cycle")),
    ("sink_after_startup", _run("m", "final depth minus the depth at the end of the start-up")),
    ("immersion_after_startup", _run("m", "final immersion minus the immersion at the end of the start-up")),
    ("tilt_oscillation", _run("degree", "rocking: half the peak-to-peak tilt over the last cycles")),
    ("final_sink_rate", _run("m/s", "sink rate at the end of the record (slope of the last cycle means)")),
    ("final_rotation_rate", _run("degree/s", "rate of the rotation since the start at the end of the record "
                                             "(Theil-Sen slope of the cycle means over its last "
                                             "rotation_rate_window s, 2 s by default)")),
    ("final_rotation_rate_reason", _run("", "why final_rotation_rate is NaN ('' if found, or if the run is left "
                                            "out: see exclusion_reason)", "str")),
    ("fit_p0_a", _run("1/s", "Eq. 10 (p = 0) fit: a")),
    ("fit_p0_b", _run("m/s", "Eq. 10 (p = 0) fit: b")),
    ("fit_p0_a_err", _run("1/s", "Eq. 10 fit: 1-sigma error of a")),
    ("fit_p0_b_err", _run("m/s", "Eq. 10 fit: 1-sigma error of b")),
    ("fit_p0_rms", _run("m", "Eq. 10 fit: rms residual")),
    ("fit_p0_h0", _run("m", "Eq. 10 fit: offset h0, the fitted depth at fit_start")),
    ("fit_p1_a", _run("1/(m s)", "Eq. 11 (p = 1) fit: a")),
    ("fit_p1_b", _run("m/s", "Eq. 11 (p = 1) fit: b")),
    ("fit_p1_a_err", _run("1/(m s)", "Eq. 11 fit: 1-sigma error of a")),
    ("fit_p1_b_err", _run("m/s", "Eq. 11 fit: 1-sigma error of b")),
    ("fit_p1_rms", _run("m", "Eq. 11 fit: rms residual")),
    ("fit_p1_h0", _run("m", "Eq. 11 fit: offset h0, the fitted depth at fit_start")),
    ("best_p", _run("1", "density exponent p minimising Eq. 12 (paper's recipe)")),
    ("surface_slip_amplitude", _run("m", "amplitude of the bed surface's slip against the box, last cycles")),
    ("surface_slip_ratio", _run("1", "surface_slip_amplitude over the wall amplitude A = Gamma g / (2 pi f)^2")),
    ("best_p_sq_residual", _run("m^2", "sum of squared residuals of Eq. 12 at best_p")),
    # Eq. 10 and Eq. 12 from the start of the shaking on the shaking clock, to the topple
    # (sinktilt.analysis.sink_fit.fits_to_topple): best_p's recipe needs the initial slope, which a ramp from
    # rest makes zero
    ("start_fit_h_eq", _run("m", "Eq. 10 (p = 0) fitted from the start of the shaking to the topple: the "
                                 "equilibrium depth h_eq = b / a")),
    ("start_fit_rate", _run("1/s", "Eq. 10 fitted from the start: the rate b / h_eq at the full Gamma")),
    ("start_fit_b", _run("m/s", "Eq. 10 fitted from the start: b, the sink velocity at the full Gamma from h = 0")),
    ("start_fit_n", _run("1", "Eq. 10 fitted from the start: the ramp exponent n (fluidity ~ Gamma(t)**n "
                              "during the ramp; NaN without a ramp)")),
    ("start_fit_rms", _run("m", "Eq. 10 fitted from the start: rms residual of the cycle means")),
    ("start_fit_reason", _run("", "why the start_fit_* are NaN ('' if fitted, or if the run is left out)", "str")),
    ("p_scan_best", _run("1", "Eq. 12's p over 0, 0.1, ..., 1, each p fitted from the start of the shaking "
                              "to the topple: the p of the least squared residual")),
    ("p_scan_low", _run("1", "the smallest p of the 95 % profile interval of p_scan_best (the cycles counted "
                             "as an AR(1) series' effective number)")),
    ("p_scan_high", _run("1", "the largest p of the 95 % profile interval of p_scan_best")),
    ("p_scan_reason", _run("", "why p_scan_best is NaN, or why its interval is a point ('' otherwise, or if the "
                               "run is left out)", "str")),
    # ------------------------------------------------- per (intruder, gamma)
    ("n_seeds", _gam("1", "number of analysed seeds", "int64", COUNT)),
    ("final_depth_mean", _gam("m", "final depth, mean over seeds")),
    ("final_depth_spread", _gam("m", "final depth, standard deviation over seeds")),
    ("final_depth_ci95", _gam("m", "final depth, 95 % confidence half-width of the mean")),
    ("final_immersion_mean", _gam("m", "final immersion, mean over seeds")),
    ("final_immersion_spread", _gam("m", "final immersion, standard deviation over seeds")),
    ("final_immersion_ci95", _gam("m", "final immersion, 95 % confidence half-width of the mean")),
    ("final_tilt_mean", _gam("degree", "final raw tilt, mean over seeds")),
    ("final_tilt_spread", _gam("degree", "final raw tilt, standard deviation over seeds")),
    ("final_tilt_ci95", _gam("degree", "final raw tilt, 95 % confidence half-width of the mean")),
    ("final_tilt_folded_mean", _gam("degree", "final folded tilt, mean over seeds")),
    ("final_tilt_folded_spread", _gam("degree", "final folded tilt, standard deviation over seeds")),
    ("final_tilt_folded_ci95", _gam("degree", "final folded tilt, 95 % confidence half-width of the mean")),
    ("fraction_tilted", _gam("1", "fraction of the analysed seeds that tilt or topple")),
    ("fraction_tilted_lo", _gam("1", "fraction_tilted, lower end of the 95 % Wilson score interval")),
    ("fraction_tilted_hi", _gam("1", "fraction_tilted, upper end of the 95 % Wilson score interval")),
    ("fraction_toppled", _gam("1", "fraction of the analysed seeds that topple")),
    ("fraction_toppled_lo", _gam("1", "fraction_toppled, lower end of the 95 % Wilson score interval")),
    ("fraction_toppled_hi", _gam("1", "fraction_toppled, upper end of the 95 % Wilson score interval")),
    ("sink_time_mean", _gam("s", "sink time, mean over seeds")),
    ("sink_time_spread", _gam("s", "sink time, standard deviation over seeds")),
    ("tilt_time_mean", _gam("s", "tilt time, mean over seeds")),
    ("tilt_time_spread", _gam("s", "tilt time, standard deviation over seeds")),
    ("sink_time_cyclic_mean", _gam("s", "sink time (cyclic criterion), mean over seeds")),
    ("sink_time_cyclic_spread", _gam("s", "sink time (cyclic criterion), standard deviation over seeds")),
    ("tilt_time_cyclic_mean", _gam("s", "tilt time (cyclic criterion), mean over seeds")),
    ("tilt_time_cyclic_spread", _gam("s", "tilt time (cyclic criterion), standard deviation over seeds")),
    # ---------------------------------------------------------- per intruder
    ("depth_floor", _intr("m", "noise floor of the sinking for the sinking onset and the regimes")),
    ("tilt_floor", _intr("degree", "noise floor of the final folded tilt for the tilt onset")),
    ("gamma_onset", _intr("1", "sinking onset Gamma* (lowest Gamma from which the sinking after the start-up "
                               "stays above the depth floor)")),
    ("gamma_onset_spread", _intr("1", "sinking onset, standard deviation of per-seed estimates")),
    ("gamma_onset_reason", _intr("", "why gamma_onset is NaN ('' if found)", "str")),
    ("gamma_onset_fit", _intr("1", "Gamma* of the Eq. 1 fit h_f = alpha (Gamma - Gamma*)")),
    ("gamma_onset_fit_err", _intr("1", "1-sigma error of gamma_onset_fit")),
    ("alpha", _intr("m", "slope alpha of the Eq. 1 fit")),
    ("alpha_err", _intr("m", "1-sigma error of alpha")),
    ("alpha_reason", _intr("", "why the Eq. 1 fit is NaN ('' if fitted)", "str")),
    ("gamma_immersion_onset", _intr("1", "immersion onset (lowest Gamma from which the immersion gained after "
                                         "the start-up stays above the depth floor)")),
    ("gamma_immersion_onset_spread", _intr("1", "immersion onset, standard deviation of per-seed estimates")),
    ("gamma_immersion_onset_reason", _intr("", "why gamma_immersion_onset is NaN ('' if found)", "str")),
    ("gamma_plateau", _intr("1", "Gamma from which the final depth saturates")),
    ("gamma_plateau_spread", _intr("1", "plateau Gamma, standard deviation of per-seed estimates")),
    ("gamma_plateau_reason", _intr("", "why gamma_plateau is NaN ('' if found)", "str")),
    ("plateau_depth", _intr("m", "mean final depth over the plateau")),
    ("gamma_tilt_onset", _intr("1", "tilt onset Gamma (lowest Gamma from which the final folded tilt stays above "
                                    "the tilt floor)")),
    ("gamma_tilt_onset_spread", _intr("1", "tilt onset, standard deviation of per-seed estimates")),
    ("gamma_tilt_onset_reason", _intr("", "why gamma_tilt_onset is NaN ('' if found)", "str")),
    ("gamma_tilt_plateau", _intr("1", "Gamma from which the final folded tilt saturates")),
    ("gamma_tilt_plateau_spread", _intr("1", "tilt saturation Gamma, standard deviation of per-seed estimates")),
    ("gamma_tilt_plateau_reason", _intr("", "why gamma_tilt_plateau is NaN ('' if found)", "str")),
    ("gamma_slide", _intr("1", "lowest Gamma from which the bed surface slides against the box")),
    ("gamma_last_solid", _intr("1", "highest Gamma below gamma_slide at which the surface moves with the box")),
    ("gamma_slide_reason", _intr("", "why gamma_slide is NaN ('' if found)", "str")),
    ("plateau_tilt", _intr("degree", "mean final folded tilt over the tilt plateau")),
])

#: Root attributes every summary carries.
SUMMARY_ATTRS = OrderedDict([
    ("schema_version", Var("", "layout version (results_schema.layout.SCHEMA_VERSION)", "str")),
    ("title", Var("", "what the file is", "str")),
    ("study_schema_version", Var("", "schema_version of the analysed study", "str")),
    ("excluded_runs", Var("", "JSON list of the runs left out: run_id, run coordinates, status, reason", "str")),
    ("analysis_options", Var("", "JSON of the analysis parameters used", "str")),
])
