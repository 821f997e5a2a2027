"""sinktilt analysis: plain functions on numpy arrays and xarray datasets.

Modules
-------
cycles
    Whole-cycle means of a shaken series and its initial slope.
final
    Per-run values: final depth and tilt, sink and tilt times (band and the
    paper's cyclic criterion), initial sink velocity, fast sink / slow creep.
thresholds
    Across Gamma: sinking and tilt onsets, Eq. 1 fit, plateaus, seed statistics.
model
    The paper's Newtonian model: Eqs. 7, 10, 11, 13, fits, the p recipe (Eq. 12),
    the tilt family of Fig. 10.
pipeline
    ``analyze_store(DIR)``: ``DIR/study.nc`` -> ``DIR/summary.nc`` and ``DIR/summary.csv``.
"""
