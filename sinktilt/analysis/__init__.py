"""sinktilt analysis: plain functions on numpy arrays and xarray datasets.

Modules
-------
cycles
    Whole-cycle means of a shaken series and its initial slope.
final
    Per-run values: final depth and tilt, sink and tilt times (band and the
    paper's cyclic criterion), initial sink velocity, fast sink / slow creep.
thresholds
    Across Gamma: sinking and tilt onsets, Eq. 1 fit, plateaus (by the cumulative
    change), seed statistics, the Wilson interval of a fraction of seeds.
regime
    The regime of one run: at rest, sinks upright, tilts or topples.
model
    The paper's Newtonian model: Eqs. 7, 10, 11, 13, fits with a free offset after
    the start-up, the p recipe (Eq. 12), the tilt family of Fig. 10.
tilt_onset
    A Coulomb and torque model of the tilt onset Gamma_tilt(H/W, feet), one free
    parameter, fitted on part of the regime map and scored on the rest.
pipeline
    ``analyze_store(DIR)``: ``DIR/study.nc`` -> ``DIR/summary.nc`` and ``DIR/summary.csv``.
"""
