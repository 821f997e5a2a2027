"""Names, units and shapes of the raw run file and of the collected study.

Plain Python (no xarray), importable by YADE's interpreter: the YADE script
writes exactly these names, the collector reads them, the validator checks
them.  Each entry is ``name: Var(units, long_name, dtype, dims)``.

Raw run file ``DIR/runs/<run_id>.h5`` (written by ``yade_scripts/shake.py``)::

    /                attrs: RUN_ATTRS (provenance, bed measurements, ...)
                     attr 'parameters': JSON of the full parameter record
    /series/<name>   1-D, one value per record, RUN_SERIES
    /snapshots/initial, /snapshots/final    (if parameter snapshots is true)
                     SNAPSHOT_FIELDS, one row per particle; attr 'time'

Collected study ``DIR/study.nc`` (netCDF4): see STUDY_COORDS, STUDY_SERIES
(the RUN_SERIES on a common ``time`` grid) and STUDY_RUN_VARS.  Its run
dimensions (``RUN``)::

    intruder, gamma, seed     always, dense: every combination of their values
    variant                   only if the sweep varies other parameters

``variant`` (:data:`VARIANT`) lists the combinations of the other varied
parameters' values that occur among the sweep's runs, sorted, labelled
``"contact_time=0.000125, timestep_fraction=0.125"`` (:data:`VARIANT_COORD`);
each of those parameters is a coordinate on ``variant``, with units.  Every
other run parameter (``results_schema.parameters.ID_PARAMETERS``) is a
scalar coordinate, so ``ds.friction`` exists in every study and
``ds.where(ds.friction == 0.3)`` or ``ds.set_xindex("timestep_fraction")``
select by value.  A parameter whose name a study variable already has
(``n_grains``, ``intruder_height``, ``intruder_diameter``: the values
recorded per run) gets the coordinate ``<name>_parameter``
(:func:`results_schema.study_extras.parameter_coord_name`).

A cell of the run dimensions is a run of the design or not: its ``status``
(:data:`CELL_STATUSES`) is 'ok' (a valid run file), 'failed' (its last
attempt failed), 'missing' (in the design, not done yet: never started or
interrupted) or 'absent' (:data:`ABSENT`: no run of the design has these
coordinates; its ``run_id`` is '').  The ``missing_runs`` and
``failed_runs`` attributes, and every count of runs, are of design runs
only.  Studies collected so have the attribute ``study_layout =
"variant"`` (:data:`LAYOUT_ATTR`); older ones have no such attribute, each
other varied parameter as a dimension of its own (the full product of their
values) and 'missing' with an empty ``run_id`` where a cell is not in the
design.
"""

from collections import OrderedDict

from . import states

#: File names in the bed cache (a study's beds/): the deposited bed of a
#: ``parameters.bed_key``, and the bed with the intruder settled on it of a
#: ``parameters.settle_key``.  The run script writes them, the orchestrator
#: counts them as done in its estimates.
BED_CACHE_FILE = "bed-%s.yade.bz2"
SETTLED_CACHE_FILE = "settled-%s.yade.bz2"

#: Version of this layout, stored as the ``schema_version`` attribute of every
#: run file, study and summary.
SCHEMA_VERSION = "3"
#: Run-file schemas this code reads: 3 adds a SHA-256 to every series and
#: snapshot array (results_schema.run_file); 2 files (model 2 and the first
#: model-3 archive) have none and stay valid without
READABLE_RUN_SCHEMAS = ("2", "3")


class Var(object):
    """Declaration of one variable, coordinate or attribute.

    Parameters
    ----------
    units : str
        UDUNITS-style units ('1' for dimensionless numbers, '' for text).
    long_name : str
        Human-readable name, shown by ``ncdump -h`` and on plot axes.
    dtype : str
        numpy dtype name ('float64', 'int64', 'str', 'bool').
    dims : tuple of str
        Dimensions; ``RUN`` stands for the run dimensions of a study
        (intruder, gamma, seed, and ``variant`` if the sweep varies other
        parameters; in a study collected before ``variant``, each other
        varied parameter).
    cf : dict, optional
        CF attributes beyond units and long_name (axis, standard_name).
    storage : str, optional
        A narrower integer type a netCDF file stores the variable in (a
        0/1 flag in 'int8'), where ``dtype`` is what the code computes
        with: :func:`results_schema.reading.load_dataset` widens it back,
        so that no reader sums flags in 8 bits.  Default ``dtype``.
    """

    def __init__(self, units, long_name, dtype="float64", dims=(), cf=None, storage=None):
        self.units = units
        self.long_name = long_name
        self.dtype = dtype
        self.dims = tuple(dims)
        self.cf = dict(cf or {})
        self.storage = storage or dtype

    def stored(self, values, name="values"):
        """``values`` as a numpy array of the storage type, refused if an integer does not fit it.

        numpy's ``astype`` wraps an integer that does not fit (300 as int8
        is 44); a file must never hold such a value, so this raises instead.

        Parameters
        ----------
        values : array_like
        name : str
            The variable's name, for the message.

        Returns
        -------
        numpy.ndarray
            Text ('str') is returned as given.

        Raises
        ------
        ValueError
            If an integer value lies outside the storage type's range, or a
            value to be stored as an integer is not a whole number.
        """
        import numpy as np
        values = np.asarray(values)
        if self.storage == "str":
            return values
        dtype = np.dtype(self.storage)
        if dtype.kind in "iu" and values.size:
            if values.dtype.kind not in "biu" and not np.array_equal(values, np.round(values)):
                raise ValueError("%s: not whole numbers, cannot be stored as %s" % (name, dtype))
            info = np.iinfo(dtype)
            low, high = values.min(), values.max()
            if low < info.min or high > info.max:
                raise ValueError("%s: values from %s to %s do not fit its storage type %s (%d to %d; "
                                 "results_schema/layout.py)" % (name, low, high, dtype, info.min, info.max))
        return values.astype(dtype, copy=False)

    def attrs(self):
        """The netCDF attributes of the variable: units, long_name and any CF ones (axis, standard_name).

        Text has no units (CF 1.8 §3.1 gives units to quantities): a text
        variable, declared with units '', gets none.
        """
        out = {"long_name": self.long_name} if self.units == "" else {"units": self.units, "long_name": self.long_name}
        out.update(self.cf)
        return out


RUN = "RUN"

#: Time series recorded every ``record_every`` steps from the start of shaking.
RUN_SERIES = OrderedDict([
    ("time", Var("s", "time since shaking started")),
    ("depth", Var("m", "penetration depth h of the intruder's geometric centre (positive down)")),
    ("tilt", Var("degree", "raw tilt of the intruder axis from vertical (0-180, unfolded; see tilt_folded)")),
    ("tilt_azimuth", Var("degree", "azimuth of the tilted intruder axis, from +x towards +y")),
    ("center_x", Var("m", "x of the intruder's geometric centre")),
    ("center_y", Var("m", "y of the intruder's geometric centre")),
    ("center_z", Var("m", "z of the intruder's geometric centre")),
    ("wall_x", Var("m", "displacement of the box walls along x")),
    ("kinetic_energy", Var("J", "kinetic energy of the bed grains (translation and rotation)")),
    ("surface_slip", Var("m", "mean x displacement of the surface grains relative to the box walls")),
    ("intruder_contacts", Var("1", "number of contacts on the intruder", "int64")),
    ("base_z", Var("m", "z of the intruder's lowest point (its base, or the feet of a Ring)")),
    ("surface_z", Var("m", "local bed surface height beside the intruder (median column top of two windows "
                           "flanking it)")),
    ("immersion", Var("m", "penetration of the intruder's lowest point below the local bed surface "
                           "(surface_z - base_z)")),
    ("psi6", Var("1", "mean local hexatic bond order of the bed's grains (2D beds; NaN in 3D)")),
])

#: Root attributes of a run file.  Every run file also has 'parameters' (the
#: JSON text of the full parameter record).
RUN_ATTRS = OrderedDict([
    ("schema_version", Var("", "layout version of this file", "str")),
    ("run_id", Var("", "stable id of the parameter record", "str")),
    ("status", Var("", "'ok' for a completed run", "str")),
    ("exit_status", Var("1", "exit status of the simulation (0 = completed)", "int64")),
    ("yade_version", Var("", "YADE version", "str")),
    ("script_sha256", Var("", "SHA-256 of yade_scripts/shake.py", "str")),
    ("git_commit", Var("", "git commit of the repository ('' if unknown)", "str")),
    ("host", Var("", "host name", "str")),
    ("start_time", Var("", "wall-clock start, ISO 8601 UTC", "str")),
    ("end_time", Var("", "wall-clock end, ISO 8601 UTC", "str")),
    ("wall_time", Var("s", "wall time of the whole run")),
    ("shake_wall_time", Var("s", "wall time of the shaking phase")),
    ("steps", Var("1", "time steps of the whole run", "int64")),
    ("shake_steps", Var("1", "time steps while shaking", "int64")),
    ("dt", Var("s", "time step")),
    ("n_grains", Var("1", "bed grains", "int64")),
    ("n_intruder_members", Var("1", "intruder clump members that meet grains: spheres (rough), boxes or convex "
                                    "polyhedra (smooth); not a smooth clump's trackers or point masses", "int64")),
    ("amplitude", Var("m", "wall amplitude A = Gamma g / (2 pi f)^2")),
    ("bed_key", Var("", "key of the deposited bed", "str")),
    ("bed_reused", Var("1", "1 if the deposited bed came from the cache", "int64")),
    ("bed_surface_z", Var("m", "bed surface height before the intruder was placed")),
    ("bed_bulk_density", Var("kg/m^3", "bed bulk density (grain mass / bed volume)")),
    ("bed_packing_fraction", Var("1", "bed packing (solid) fraction")),
    ("bed_density_layer_lo", Var("m", "bottom of the layer the packing fraction is measured in")),
    ("bed_density_layer_hi", Var("m", "top of the layer the packing fraction is measured in")),
    ("deposit_time", Var("s", "simulated time to deposit the bed (0 if reused)")),
    ("settle_time", Var("s", "simulated time for the intruder to come to rest")),
    ("intruder_mass", Var("kg", "intruder mass")),
    ("intruder_target_mass", Var("kg", "density_ratio * bed bulk density * envelope volume")),
    ("intruder_volume", Var("m^3", "intruder envelope volume (quasi2d: width x height x slab gap)")),
    ("intruder_start_z", Var("m", "z of the geometric centre when shaking started")),
    ("intruder_start_tilt", Var("degree", "tilt when shaking started")),
    ("intruder_com_offset_z", Var("m", "members' centre of mass minus the uniform envelope's, along z")),
    ("model_version", Var("1", "model version (results_schema.parameters.PARAMETERS_VERSION) that made the run",
                          "int64")),
    ("ramp_time", Var("s", "time over which the wall amplitude grew from 0 to A at the start of shaking")),
])

#: Root attributes on what a run's time went on, written since the
#: ``verlet_distance`` parameter exists; not required, so older run files
#: stay valid (and are not rerun by a resume).
RUN_COST_ATTRS = OrderedDict([
    ("shake_cpu_time", Var("s", "CPU time of the shaking phase (process time: less sensitive than the wall "
                                "time to other processes on the same cores)")),
    ("shake_collider_runs", Var("1", "times the collider ran while shaking", "int64")),
    ("interactions", Var("1", "interactions at the end, candidates included (YADE's len(O.interactions))",
                         "int64")),
    ("real_interactions", Var("1", "interactions that are real contacts at the end", "int64")),
    ("settle_key", Var("", "key of the settled bed-and-intruder state the shaking started from ('' for a "
                           "bare bed; written since PARAMETERS_VERSION 3)", "str")),
    ("settle_reused", Var("1", "1 if the settled state came from the cache (then settle_time is that of the "
                               "run that settled it)", "int64")),
    # absent from the run files before `run.py sweep --threads-when-idle` existed: those ran single-threaded
    ("threads", Var("1", "OpenMP threads YADE ran with (O.numThreads, yade -jN); a run on more than one thread "
                         "is not bit-reproducible, its forces summed in another order (docs/performance.md 12.3)",
                    "int64")),
])

#: Per-particle arrays of a snapshot group.
SNAPSHOT_FIELDS = OrderedDict([
    ("position", Var("m", "particle centre", "float64", ("particle", "xyz"))),
    ("radius", Var("m", "particle radius", "float64", ("particle",))),
    ("velocity", Var("m/s", "particle velocity", "float64", ("particle", "xyz"))),
    # a flag: int8, as in the frames (it was int64 before the archive's diet; a reader gets either)
    ("is_intruder", Var("1", "1 for a member of the intruder clump", "int8", ("particle",))),
])
SNAPSHOTS = ("initial", "final")

#: Arrays of a run file's ``frames`` group (``frame_interval`` > 0): every
#: sphere's position at evenly spaced times of the shaking, for an animation
#: (sinktilt/plots/animation.py).  The positions are float32: 0.02 µm at 0.3 m, far
#: below a grain, at half the bytes; the particles are the same in every
#: frame, so their radii and membership are kept once.
FRAME_FIELDS = OrderedDict([
    ("time", Var("s", "time since shaking started", "float64", ("frame",))),
    ("position", Var("m", "particle centre", "float32", ("frame", "particle", "xyz"))),
    ("radius", Var("m", "particle radius", "float64", ("particle",))),
    ("is_intruder", Var("1", "1 for a member of the intruder clump", "int8", ("particle",))),
])

# ---------------------------------------------------------------- study.nc
#: Coordinates every study has.  ``intruder``, ``gamma`` and ``seed`` are
#: always dimensions; ``freq`` is a scalar coordinate, or on ``variant`` when
#: a sweep varies it (a dimension of its own in studies collected before
#: ``variant``); ``amplitude`` follows from gamma, freq and gravity: on
#: (gamma,), or (gamma, variant) when freq or gravity vary.  The other
#: parameters are coordinates too (see the module's docstring), declared by
#: results_schema.parameters rather than here.
STUDY_COORDS = OrderedDict([
    # a duration, not a CF time coordinate: CF 1.8 §4.4 gives a time coordinate (standard_name time or
    # axis T) units of "s since <a date>", and the shaking's start has no date (cfchecks: an error)
    ("time", Var("s", "time since shaking started", "float64", ("time",))),
    ("intruder", Var("", "intruder shape", "str", ("intruder",))),
    ("gamma", Var("1", "dimensionless shaking acceleration Gamma", "float64", ("gamma",))),
    ("seed", Var("1", "random seed of the bed", "int64", ("seed",))),
    ("freq", Var("Hz", "shaking frequency", "float64", ())),
    ("amplitude", Var("m", "wall amplitude", "float64", ("gamma",))),
])
#: The run dimensions every study has, in order; a sweep that varies other
#: parameters adds :data:`VARIANT` after these.
STUDY_RUN_DIMS = ("intruder", "gamma", "seed")

#: The dimension of the combinations of the other varied parameters' values
#: that the sweep has (absent when it varies none).
VARIANT = "variant"
#: Its index coordinate: one readable label per combination.
VARIANT_COORD = Var("", "combination of the values of the other parameters the sweep varies", "str", (VARIANT,))
#: ``status`` of a cell that is no run of the design, and every value of a study's ``status``
#: (:mod:`results_schema.states`, their one owner)
ABSENT, CELL_STATUSES = states.ABSENT, states.CELL_STATUSES
#: The study attribute naming the layout of a study collected with
#: :data:`VARIANT` (``study_layout = "variant"``); absent in older studies.
LAYOUT_ATTR = "study_layout"
LAYOUT_VARIANT = "variant"

#: The recorded series on the common time grid: dims RUN + ('time',).
STUDY_SERIES = OrderedDict(
    (name, Var(v.units, v.long_name, "float64", (RUN, "time")))
    for name, v in RUN_SERIES.items() if name != "time")

#: One value per run: dims RUN.
STUDY_RUN_VARS = OrderedDict([
    ("run_id", Var("", "stable id of the run's parameter record", "str", (RUN,))),
    ("status", Var("", "'ok', 'failed' or 'missing' (a run of the design: done, failed, not done yet) or 'absent' "
                       "(no run of the design has these coordinates)", "str", (RUN,))),
    ("recorded_duration", Var("s", "last recorded time of the run (NaN if none)", "float64", (RUN,))),
    ("wall_time", Var("s", "wall time of the run", "float64", (RUN,))),
    ("n_grains", Var("1", "bed grains", "float64", (RUN,))),
    ("bed_surface_z", Var("m", "bed surface height before the intruder was placed", "float64", (RUN,))),
    ("bed_bulk_density", Var("kg/m^3", "bed bulk density", "float64", (RUN,))),
    ("bed_packing_fraction", Var("1", "bed packing fraction", "float64", (RUN,))),
    ("intruder_mass", Var("kg", "intruder mass", "float64", (RUN,))),
    ("intruder_height", Var("m", "intruder height, ring not counted", "float64", (RUN,))),
    ("intruder_diameter", Var("m", "intruder diameter (quasi2d: width)", "float64", (RUN,))),
    ("provenance", Var("", "JSON: parameters, YADE version, script hash, commit, host, times, exit status",
                       "str", (RUN,))),
])

#: Attributes every study carries.
STUDY_ATTRS = ("schema_version", "title", "preset", "sweep", "failed_runs", "missing_runs")
