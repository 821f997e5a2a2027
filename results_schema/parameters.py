"""The parameters of one run: names, defaults, units, checks and the run id.

This module is the single declaration of every run parameter.  It is plain
Python (standard library only) because two interpreters import it: YADE's
``/usr/bin/python3.11`` (``yade_scripts/shake.py`` passes :data:`DEFAULTS` to
``readParamsFromTable``) and the project's virtual environment (the
orchestrator validates sweeps and computes run ids with it).

A run is a parameter record.  Its id is a hash of the canonical,
type-normalised record, so ``1`` and ``1.0`` give the same id.  Only values
that differ from the defaults are hashed, with a version number that is
bumped whenever a default changes (see :func:`canonical_json`).
"""

import hashlib
import json
import math
from collections import OrderedDict

from . import shapes
from .errors import BadInput

#: The model version: bumped whenever a default or the meaning of a parameter
#: changes, so that every run id changes with the physics.  It is stored in
#: every run file, study and summary as ``model_version``.
#:
#: - 1: sessions 1-2 (impulsive start, damped settling, 1 ms contacts, the
#:   wrong reduced mass of grain-wall and grain-intruder contacts).
#: - 2: a 5-cycle ramp, an undamped last settling that the intruder itself
#:   must pass, 0.25 ms contacts, every pair's e and t_c as stated.
#: - 3: the shaking's time step t_c / 8 (``timestep_fraction`` 0.125, was
#:   0.08: the largest at which every pair's e and t_c stay within 10 % at
#:   every impact phase, docs/performance.md); deposition and settling at
#:   PREPARATION_TIMESTEP_FRACTION (0.08) whatever the run's time step, the
#:   settled intruder cached and shared by runs differing only in the shaking.
#: - 4: the intruder's faces smooth by default (``intruder_surface``
#:   'smooth': exact boxes in the plane, convex polyhedra in 3D; was the
#:   member spheres as large as the grains, 'rough', which stays a value),
#:   and a smooth intruder's turning corners seen by the collider (trackers
#:   at its corners; before, a box turning about its own centre could meet a
#:   grain late: tests/yade_checks/check_smooth2d.py).  Issue 26's test 1
#:   (validation/base-roughness) found no effect of the roughness on the
#:   tilt; the smooth base is the better picture of the paper's printed one.
PARAMETERS_VERSION = 4


class Param(object):
    """One run parameter.

    Parameters
    ----------
    name : str
        The name used in JSON files, yade-batch tables and sweeps.
    default : float, int, str or bool
        The default; its Python type is the parameter's type.
    units : str
        Units of the value ('' for dimensionless or text).
    doc : str
        One line saying what the parameter means.
    choices : tuple of str, optional
        Allowed values of a text parameter.
    minimum, maximum : float, optional
        Inclusive bounds of a numeric parameter.
    strict_minimum : bool
        If True the value must be strictly greater than ``minimum``.
    in_id : bool
        False for parameters that do not change the physics or the recorded
        series (paths, caches), which are left out of the run id.
    """

    def __init__(self, name, default, units, doc, choices=None, minimum=None,
                 maximum=None, strict_minimum=False, in_id=True):
        self.name = name
        self.default = default
        self.kind = type(default)
        self.units = units
        self.doc = doc
        self.choices = choices
        self.minimum = minimum
        self.maximum = maximum
        self.strict_minimum = strict_minimum
        self.in_id = in_id


#: The geometries, each name spelled here once.  The bed periodic along y
#: (issue 26) is the 3D box without its two walls normal to y: YADE's periodic
#: cell repeats it along y every box_y (yade_scripts/scene.py builds it).
PERIODIC_Y = "3d_periodic_y"
#: The 3D box with walls on all four sides: the only geometry with walls normal to y at 0 and box_y.
WALLED_3D = "3d"
#: The geometries of a 3D bed (a round intruder, volumes): the walled box and the bed periodic along y.
THREE_D_GEOMETRIES = (WALLED_3D, PERIODIC_Y)
#: The geometries one grain thick (the slab and the plane): square intruders, areas, psi6.
TWO_D_GEOMETRIES = ("quasi2d", "plane")
#: Every value of ``geometry``.
GEOMETRIES = THREE_D_GEOMETRIES + TWO_D_GEOMETRIES
#: In the bed periodic along y, how far (m) the floor reaches beyond each x wall.  YADE's cell is periodic
#: along x and z too; the scene makes it so long and high there that nothing meets an image across them,
#: and the walls' stroke must stay on the floor (:func:`consistency_problems`).
PERIODIC_FLOOR_OVERHANG = 1.0

_P = Param
#: Every parameter, in a stable order.  The physics defaults are the best
#: model known (PARAMETERS_VERSION); the sizes describe a small 3D bed.  The
#: bare demo (``yade -n -x yade_scripts/shake.py``) is :data:`DEMO`.
PARAMETER_LIST = [
    # --- bed ---
    _P("geometry", "3d", "", "bed geometry: '3d' box, '%s' the same bed periodic along y (no walls normal to "
       "y, the period box_y), 'quasi2d' one-grain slab between two walls, or 'plane' a true 2D bed (spheres held "
       "in the x-z plane by blockedDOFs, no slab walls)" % PERIODIC_Y, choices=GEOMETRIES),
    _P("n_grains", 1000, "", "number of bed grains", minimum=10, maximum=10000000),
    _P("grain_diameter", 0.004, "m", "mean grain diameter", minimum=0.0, strict_minimum=True),
    _P("grain_spread", 0.2, "", "grain diameters uniform in d*(1-spread) .. d*(1+spread)",
       minimum=0.0, maximum=0.9),
    _P("box_x", 0.06, "m", "inner box length along the shaking direction x", minimum=0.0, strict_minimum=True),
    _P("box_y", 0.03, "m", "inner box width along y (3d; the period along y in %s; quasi2d uses slab_gap)"
       % PERIODIC_Y,
       minimum=0.0, strict_minimum=True),
    _P("slab_gap", 1.05, "", "quasi2d: wall-to-wall gap in units of the largest grain diameter",
       minimum=1.0, maximum=1.9),
    _P("y_wall_friction_factor", 1.0, "", "friction of the two walls normal to y (quasi2d: the slab's faces) "
       "as a multiple of the contact friction (a contact takes the smaller of its two frictions, so at most 1 "
       "matters); 0 makes them frictionless; %s has no such walls (1 only)" % PERIODIC_Y,
       minimum=0.0, maximum=1.0),
    _P("grain_density", 1050.0, "kg/m^3", "grain material density", minimum=0.0, strict_minimum=True),
    _P("friction", 0.3, "", "contact friction coefficient mu (grains, walls, and the intruder unless "
       "intruder_friction says otherwise)", minimum=0.0),
    _P("intruder_friction", -1.0, "", "friction coefficient of the intruder's contacts with the grains (and the "
       "walls); -1: the contact friction 'friction'", minimum=-1.0),
    _P("restitution", 0.5, "", "normal coefficient of restitution of a binary contact (at least 0.14: YADE's "
       "clipped spring-dashpot cannot restitute less than exp(-2) = 0.135 however strong the damping; "
       "yade_scripts/contact_law.py)", minimum=0.14, maximum=1.0),
    _P("contact_time", 0.00025, "s", "duration of a binary grain-grain collision (sets the stiffness)",
       minimum=0.0, strict_minimum=True),
    _P("timestep_fraction", 0.125, "", "time step of the shaking as a fraction of contact_time (deposition and "
       "settling use PREPARATION_TIMESTEP_FRACTION); a dense bed diverges from about 0.6 (the run's watchdog "
       "stops it, exit status 4)",
       minimum=0.0, maximum=1.0, strict_minimum=True),
    _P("deposit_damping", 0.4, "", "NewtonIntegrator damping while depositing and settling (0 while shaking)",
       minimum=0.0, maximum=0.9),
    _P("rest_unbalanced", 0.01, "", "at rest when YADE's unbalancedForce is below this ...",
       minimum=0.0, strict_minimum=True),
    _P("rest_speed", 0.005, "m/s", "... and no grain moves faster than this", minimum=0.0, strict_minimum=True),
    _P("settle_undamped", 1, "", "1: after settling with deposit_damping, the intruder settles once more with "
       "no damping, as it will be shaken (the damping can hold a slowly creeping intruder that the rest "
       "criterion calls at rest; it then drops in the first cycle); 0: not", choices=(0, 1)),
    _P("settle_max_time", 4.0, "s", "give up (error) if deposition or settling takes longer than this",
       minimum=0.0, strict_minimum=True),
    _P("verlet_distance", 0.5, "", "collider's Verlet distance (how far particle bounds are enlarged) as a fraction "
       "of the smallest radius, from the intruder's settling on; smaller: fewer candidate contacts, more "
       "collider runs (0.5 is YADE's default; bench/verlet_distance.py)", minimum=0.0, maximum=2.0,
       strict_minimum=True),
    # --- intruder ---
    # the shapes are results_schema.shapes' table: their names, and their clauses of this description
    _P("intruder", shapes.NORING, "", shapes.parameter_doc(), choices=shapes.NAMES),
    _P("intruder_diameter", 0.016, "m", "cylinder diameter (quasi2d: square width)", minimum=0.0,
       strict_minimum=True),
    _P("intruder_height", 0.016, "m", "cylinder height, ring not counted", minimum=0.0, strict_minimum=True),
    _P("ring_height_ratio", 5.0 / 44.0, "", "ring height / intruder height (paper: 5/44)",
       minimum=0.0, maximum=1.0, strict_minimum=True),
    _P("ring_thickness_ratio", 3.0 / 44.0, "", "ring wall thickness / intruder diameter (paper: 3/44)",
       minimum=0.0, maximum=0.5, strict_minimum=True),
    _P("right_foot_ratio", 1.0, "", "2D %r only: height of the right foot (+x) / the left one's, in whole "
       "members; 1: the paper's symmetric feet, 0: one foot only (an asymmetric foundation)" % shapes.RING,
       minimum=0.0, maximum=1.0),
    _P("member_diameter_ratio", 1.0, "", "intruder member spheres' diameter / grain_diameter (a smooth "
       "intruder's feet keep the sizes in whole members this gives)", minimum=0.1, maximum=3.0),
    _P("intruder_surface", "smooth", "", "intruder's faces: 'smooth', the envelope with exact flat faces (the "
       "plane: YADE Box members; 3d: convex YADE Polyhedra, a prism on a polygon inscribed in the cylinder; not "
       "quasi2d, which needs 'rough'); 'rough', member spheres as large as the grains, which nest between them "
       "(models 1-3)",
       choices=("rough", "smooth")),
    _P("density_ratio", 1.0, "", "intruder mass / (bed bulk density * envelope volume); 1 = isodense",
       minimum=0.0, strict_minimum=True),
    _P("drop_height", 0.001, "m", "gap between the intruder's lowest point and the local surface at placement",
       minimum=0.0),
    _P("initial_tilt", 0.0, "degree", "intruder placed rotated by this angle about y", minimum=-90.0,
       maximum=90.0),
    # --- shaking ---
    _P("gamma", 0.5, "", "dimensionless peak acceleration Gamma = A (2 pi f)^2 / g", minimum=0.0, maximum=20.0),
    _P("freq", 5.0, "Hz", "shaking frequency f", minimum=0.0, strict_minimum=True),
    _P("duration", 1.0, "s", "shaking duration", minimum=0.0, strict_minimum=True),
    _P("ramp_cycles", 5.0, "", "cycles over which the wall amplitude grows linearly from 0 to A, counted in "
       "the duration (0: full amplitude from the first step, the walls starting at their peak speed)",
       minimum=0.0, maximum=1000.0),
    _P("gravity", 9.81, "m/s^2", "gravitational acceleration g", minimum=0.0, strict_minimum=True),
    _P("record_every", 0, "", "record the series every this many steps (0: 40 records per shaking cycle)",
       minimum=0),
    _P("seed", 1, "", "random seed of the bed (grain sizes and initial cloud)", minimum=0),
    # --- output (not part of the run id) ---
    _P("out", "", "", "output HDF5 path ('' : sinktilt_demo.h5 in the current directory)", in_id=False),
    _P("bed_cache", "auto", "", "directory of deposited beds and settled intruders to reuse (a sweep sets its "
       "study's beds/; 'auto': ~/.cache/sinktilt/beds; 'none': never reuse)", in_id=False),
    _P("snapshots", True, "", "store particle positions at the start and end of shaking", in_id=False),
    _P("vtk_dir", "", "", "if set, write ParaView files of the shaking there: VTK_DIR/<run_id>.pvd, a time series "
       "of VTK_DIR/<run_id>/frame_*.vtu (every sphere; yade_scripts/paraview_output.py); in a sweep, a relative "
       "VTK_DIR is taken in the study folder", in_id=False),
    _P("vtk_interval", 0.0, "s", "with vtk_dir: seconds of shaking between ParaView frames (0: only the start and "
       "the end)", minimum=0.0, in_id=False),
    _P("frame_interval", 0.0, "s", "seconds of shaking between the frames kept in the run file's 'frames' group "
       "(every sphere's position, for the animation of sinktilt/plots/animation.py); 0: none", minimum=0.0, in_id=False),
]
del _P

#: The geometries that have a smooth intruder (``intruder_surface = 'smooth'``)
SMOOTH_GEOMETRIES = ("plane", "3d")
#: Why each other geometry has none, as the refusal says it.
WHY_NOT_SMOOTH = {
    # a Box member has no contact with YADE's walls (no Ig2 functor): in the
    # slab its faces would pass through the slab's, a grain's width away
    "quasi2d": "the smooth members have no contact with the slab's walls",
    # YADE 2023.02's Ig2_Sphere_Polyhedra_ScGeom computes the contact from the
    # polyhedron's own position, not shifted by the period the collider paired
    # the two across (Polyhedra_Ig2.cpp ignores shift2): a grain that has
    # crossed the y boundary passes through the intruder
    PERIODIC_Y: "YADE's sphere-polyhedron contact ignores the periodic cell's shift, so a grain that has crossed "
                "the y boundary would pass through the intruder",
}

#: The bare demo's parameters on top of the defaults: the tests' tiny 2D bed
#: (300 grains in the plane, a 5 x 5 No-ring) shaken at Gamma = 0.5 for 1.2 s,
#: the first second of it the ramp: under a minute at the default contacts.
#: (A 3D bed of 1000 grains took 5 min at 0.25 ms contacts.)
DEMO = OrderedDict([("geometry", "plane"), ("n_grains", 300), ("box_x", 0.10), ("intruder_diameter", 0.02),
                    ("intruder_height", 0.02), ("duration", 1.2)])

#: name -> Param
PARAMETERS = OrderedDict((p.name, p) for p in PARAMETER_LIST)
#: name -> default, the form ``readParamsFromTable(**DEFAULTS)`` takes.
DEFAULTS = OrderedDict((p.name, p.default) for p in PARAMETER_LIST)
#: the parameters that make up a run id
ID_PARAMETERS = tuple(p.name for p in PARAMETER_LIST if p.in_id)


class ParameterError(BadInput, ValueError):
    """Bad run parameters; ``problems`` lists every one of them."""

    def __init__(self, problems, where=""):
        self.problems = list(problems)
        prefix = (where + ": ") if where else ""
        ValueError.__init__(self, prefix + "; ".join(self.problems))


def _coerce(param, value):
    """Return ``value`` as ``param``'s type, or raise ValueError with a reason."""
    kind = param.kind
    if kind is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, (int, float)) and value in (0, 1):
            return bool(value)
        if isinstance(value, str) and value.strip().lower() in ("true", "false", "1", "0", "yes", "no"):
            return value.strip().lower() in ("true", "1", "yes")
        raise ValueError("expected true or false")
    if kind is str:
        if not isinstance(value, str):
            raise ValueError("expected text")
        return value
    if isinstance(value, bool):
        raise ValueError("expected a number, got a boolean")
    if isinstance(value, str):
        text = value.strip()
        try:
            value = int(text) if kind is int else float(text)
        except ValueError:
            raise ValueError("expected a number")
    if not isinstance(value, (int, float)):
        raise ValueError("expected a number")
    if kind is int:
        if isinstance(value, float):
            if not value.is_integer():
                raise ValueError("expected a whole number")
        return int(value)
    value = float(value)
    if not math.isfinite(value):
        raise ValueError("expected a finite number")
    return value


def _check_range(param, value):
    """Return a reason string if ``value`` is outside ``param``'s bounds, else None."""
    if param.choices is not None and value not in param.choices:
        return "must be one of %s" % ", ".join(repr(c) for c in param.choices)
    if param.minimum is not None:
        if param.strict_minimum and not value > param.minimum:
            return "must be > %g" % param.minimum
        if not param.strict_minimum and value < param.minimum:
            return "must be >= %g" % param.minimum
    if param.maximum is not None and value > param.maximum:
        return "must be <= %g" % param.maximum
    return None


def normalize(values, where=""):
    """Return the full, type-normalised parameter record for ``values``.

    Parameters
    ----------
    values : mapping
        Any subset of the parameters (name -> value); values may be text, as
        in a yade-batch table.
    where : str
        Where the values came from (a file, a table line), put in front of
        the error message.

    Returns
    -------
    collections.OrderedDict
        Every parameter, in declaration order, defaults filled in.

    Raises
    ------
    ParameterError
        Listing every unknown name, bad type, out-of-range value and
        inconsistency at once, each naming the parameter and the value.
    """
    problems = []
    record = OrderedDict(DEFAULTS)
    for name, value in values.items():
        if name not in PARAMETERS:
            problems.append("unknown parameter %r (value %r)" % (name, value))
            continue
        param = PARAMETERS[name]
        try:
            coerced = _coerce(param, value)
        except ValueError as err:
            problems.append("parameter %r = %r: %s" % (name, value, err))
            continue
        reason = _check_range(param, coerced)
        if reason:
            problems.append("parameter %r = %r: %s" % (name, value, reason))
            continue
        record[name] = coerced
    if not problems:
        problems.extend(consistency_problems(record))
    if problems:
        raise ParameterError(problems, where)
    return record


def estimated_bed_height(record):
    """Rough bed height (m) before deposition, from the grain volume.

    Uses a packing fraction of 0.60 in 3D and an area fraction of 0.80 in the
    one-grain slab; the real height is measured after deposition.
    """
    d = record["grain_diameter"]
    s = record["grain_spread"]
    # mean of d^3 for d uniform in [d(1-s), d(1+s)]
    mean_d3 = d ** 3 * (1.0 + s * s)
    grain_volume = math.pi / 6.0 * mean_d3
    if record["geometry"] in TWO_D_GEOMETRIES:
        mean_d2 = d ** 2 * (1.0 + s * s / 3.0)
        return record["n_grains"] * math.pi / 4.0 * mean_d2 / (0.80 * record["box_x"])
    return record["n_grains"] * grain_volume / (0.60 * record["box_x"] * record["box_y"])


def consistency_problems(record):
    """Problems that involve several parameters at once (list of str)."""
    problems = []
    if record["ramp_cycles"] / record["freq"] > record["duration"]:
        problems.append(
            "parameter 'ramp_cycles' = %r: the ramp (%g s at %g Hz) is longer than the duration (%g s), "
            "so the walls never reach the amplitude of gamma"
            % (record["ramp_cycles"], record["ramp_cycles"] / record["freq"], record["freq"], record["duration"]))
    shape = shapes.shape(record["intruder"])
    if shape.body:
        width = record["intruder_diameter"]
        if record["box_x"] < 3.0 * width:
            problems.append(
                "parameter 'box_x' = %r: the box must be at least 3 intruder widths "
                "(3 * intruder_diameter = %g m) along the shaking direction" % (record["box_x"], 3 * width))
        if record["geometry"] in THREE_D_GEOMETRIES and record["box_y"] < width + 2 * record["grain_diameter"]:
            problems.append(
                "parameter 'box_y' = %r: the box must be wider than the intruder plus two grains (%g m)"
                % (record["box_y"], width + 2 * record["grain_diameter"]))
        height = estimated_bed_height(record)
        if height < record["intruder_height"]:
            problems.append(
                "parameter 'n_grains' = %r: the bed (about %.4g m deep) is shallower than the intruder "
                "(intruder_height = %g m)" % (record["n_grains"], height, record["intruder_height"]))
        if record["right_foot_ratio"] != 1.0 and (not shape.footed or record["geometry"] not in TWO_D_GEOMETRIES):
            problems.append(
                "parameter 'right_foot_ratio' = %r: only a 2D footed shape (%s) has two feet to make uneven "
                "(intruder %r, geometry %r)" % (record["right_foot_ratio"], _footed_names(), record["intruder"],
                                                record["geometry"]))
        if -1.0 < record["intruder_friction"] < 0.0:
            problems.append("parameter 'intruder_friction' = %r: a friction coefficient is >= 0 (-1: the contact "
                            "friction)" % record["intruder_friction"])
        if record["intruder_surface"] == "smooth" and record["geometry"] not in SMOOTH_GEOMETRIES:
            problems.append(
                "parameter 'intruder_surface' = 'smooth' (the default since model 4): built for geometries %s "
                "only (geometry %r: %s); set intruder_surface = 'rough' for it"
                % (" and ".join(repr(g) for g in SMOOTH_GEOMETRIES), record["geometry"],
                   WHY_NOT_SMOOTH[record["geometry"]]))
        members_across = width / (record["grain_diameter"] * record["member_diameter_ratio"])
        if members_across < 2.0:
            problems.append(
                "parameter 'intruder_diameter' = %r: narrower than two member spheres (%g m)"
                % (width, 2 * record["grain_diameter"] * record["member_diameter_ratio"]))
    if record["box_x"] < 4 * record["grain_diameter"]:
        problems.append("parameter 'box_x' = %r: narrower than 4 grains" % record["box_x"])
    if record["geometry"] == PERIODIC_Y:
        problems.extend(_periodic_y_problems(record))
    return problems


def _footed_names():
    """The footed shapes' names, quoted, for a message."""
    return ", ".join(repr(s.name) for s in shapes.SHAPE_LIST if s.footed)


def _periodic_y_problems(record):
    """The problems peculiar to the bed periodic along y (list of str)."""
    problems = []
    if record["y_wall_friction_factor"] != 1.0:
        problems.append("parameter 'y_wall_friction_factor' = %r: geometry %r has no walls normal to y"
                        % (record["y_wall_friction_factor"], PERIODIC_Y))
    # YADE's periodic collider gives a pair one image only: two grains whose bounds (the largest diameter
    # plus the Verlet distance on either side) add up to more than the period would miss a contact
    d, s = record["grain_diameter"], record["grain_spread"]
    verlet = max(record["verlet_distance"], PREPARATION_VERLET_DISTANCE) * 0.5 * d * (1.0 - s)
    bounds = d * (1.0 + s) + 2.0 * verlet
    if record["box_y"] <= 2.0 * bounds:
        problems.append("parameter 'box_y' = %r: the period along y must exceed twice a grain's collision "
                        "bounds (%g m: the largest diameter plus twice the Verlet distance)"
                        % (record["box_y"], 2.0 * bounds))
    reach = shaking_amplitude(record["gamma"], record["freq"], record["gravity"]) + d * (1.0 + s)
    if reach >= PERIODIC_FLOOR_OVERHANG:
        problems.append("parameter 'gamma' = %r: at %g Hz the walls' amplitude (%g m) takes the bed off the "
                        "periodic cell's floor, which reaches %g m beyond the walls"
                        % (record["gamma"], record["freq"], reach - d * (1.0 + s), PERIODIC_FLOOR_OVERHANG))
    return problems


def _canonical_value(value):
    # repr of a float is the shortest round-trip form, so 0.1 stays '0.1'
    # and 1 (normalised to 1.0 for a float parameter) hashes like 1.0.
    if isinstance(value, float):
        return repr(value)
    return value


def _changed(record, names):
    """The parameters among ``names`` whose value differs from the default, canonical."""
    return dict((name, _canonical_value(record[name])) for name in names if record[name] != DEFAULTS[name])


def canonical_json(record):
    """The canonical text a run id hashes.

    Only the id parameters that differ from their defaults go in (sorted), with
    :data:`PARAMETERS_VERSION`: adding a parameter whose default keeps the old
    behaviour leaves every id as it was, so stored runs stay valid.  Changing
    a default changes the physics of every run that relies on it: bump
    PARAMETERS_VERSION then (``tests/test_parameters.py`` pins the defaults to
    catch it).
    """
    data = _changed(record, ID_PARAMETERS)
    data["parameters_version"] = PARAMETERS_VERSION
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def defaults_fingerprint():
    """SHA-256 (16 hex digits) of every id parameter's default: pinned by a test."""
    data = dict((name, _canonical_value(DEFAULTS[name])) for name in ID_PARAMETERS)
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def run_id(values):
    """Stable id of a run: 16 hex digits of the SHA-256 of its canonical record.

    Parameters
    ----------
    values : mapping
        Any subset of the parameters; normalised first.

    Returns
    -------
    str
    """
    record = normalize(values)
    return hashlib.sha256(canonical_json(record).encode("utf-8")).hexdigest()[:16]


def shaking_amplitude(gamma, freq, gravity=9.81):
    """Wall amplitude A = Gamma g / (2 pi f)^2 (m)."""
    return gamma * gravity / (2.0 * math.pi * freq) ** 2


#: Time step of the preparation (deposition and settling) as a fraction of
#: contact_time.  A bed at rest has the same overlaps at any stable time step
#: (a static overlap is force / stiffness), so the run's own
#: ``timestep_fraction`` starts with the shaking: runs that differ only in it
#: share their bed and their settled intruder, and a convergence study changes
#: the time step alone.
PREPARATION_TIMESTEP_FRACTION = 0.08
#: The collider's Verlet distance while preparing (YADE's default); the run's
#: own ``verlet_distance`` starts with the shaking, for the same reason.
PREPARATION_VERLET_DISTANCE = 0.5

#: the parameters that fix a deposited bed: runs sharing them share the bed
BED_PARAMETERS = ("geometry", "n_grains", "grain_diameter", "grain_spread", "box_x", "box_y", "slab_gap",
                  "y_wall_friction_factor", "grain_density", "friction", "restitution", "contact_time",
                  "deposit_damping", "rest_unbalanced", "rest_speed", "gravity", "seed")
#: ... and with these, the intruder settled on it: runs sharing them (they may
#: differ in the shaking, the time step, the Verlet distance) start from the
#: same settled state
SETTLE_PARAMETERS = BED_PARAMETERS + ("intruder", "intruder_diameter", "intruder_height", "ring_height_ratio",
                                      "ring_thickness_ratio", "right_foot_ratio", "member_diameter_ratio",
                                      "intruder_surface", "intruder_friction", "density_ratio",
                                      "drop_height", "initial_tilt", "settle_undamped",
                                      # a run that would give up sooner settles for itself
                                      "settle_max_time")


def bed_key(record):
    """Stable key of the deposited bed a run starts from (16 hex digits).

    Hashes the bed parameters that differ from their defaults, as run ids do.
    """
    return _key(record, BED_PARAMETERS)


def settle_key(record):
    """Stable key of the settled bed-and-intruder state a run starts shaking from (16 hex digits).

    ``''`` for a bare bed (no intruder: the run shakes the bed itself).
    """
    if not shapes.has_body(record["intruder"]):
        return ""
    return _key(record, SETTLE_PARAMETERS)


def _key(record, names):
    """16 hex digits of the SHA-256 of the ``names`` that differ from their defaults, and the version."""
    data = _changed(record, names)
    data["parameters_version"] = PARAMETERS_VERSION
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
