"""Study variables the collector adds to those of :mod:`results_schema.layout`.

Plain Python (no xarray).  These are not copied from a run file's series: the
folded tilt is derived at collection from the raw ``tilt`` and the run's
intruder (:mod:`results_schema.tilt`), and the per-run values come from run
attributes.  :func:`results_schema.validate.validate` checks a study against
these declarations as well as the layout's.
"""

from collections import OrderedDict

from .layout import RUN, Var

#: Series derived at collection: dims RUN + ('time',).
STUDY_DERIVED_SERIES = OrderedDict([
    ("tilt_folded", Var("degree", "tilt folded to the nearest face-down orientation (tilt mod the fold period "
                                  "of results_schema.tilt.FOLD_PERIOD, 0..period/2; the raw rotation is 'tilt')",
                        "float64", (RUN, "time"))),
])

#: One value per run, from the run file's root attributes: dims RUN.
STUDY_RUN_ATTR_VARS = OrderedDict([
    ("model_version", Var("1", "model version that made the run (results_schema.parameters.PARAMETERS_VERSION; "
                               "NaN for a run not done)", "float64", (RUN,))),
    ("ramp_time", Var("s", "time over which the wall amplitude grew from 0 to A at the start of shaking "
                           "(0: full amplitude from the first step)", "float64", (RUN,))),
])
