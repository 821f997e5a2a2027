"""The box, the contact model, the engines and the deposited bed (runs inside YADE).

The contact model is chosen here, in one place:

- **Law**: linear spring-dashpot with Coulomb friction (YADE's ``ViscElMat``
  / ``Law2_ScGeom_ViscElPhys_Basic``).  It is linear, so it costs about what
  YADE's plain linear law does (the brief measured Hertz-Mindlin at 0.6x the
  speed), and unlike the plain linear law it dissipates through the contact
  itself: while shaking NewtonIntegrator damping is 0, as the paper's DEM.
- **Stiffness** from the binary collision time ``contact_time`` (0.25 ms for
  4 mm grains): with 1 ms the bed rang near the drive (the surface wobbled 28 %
  of the stroke at Gamma = 0.05 and slid from 0.15, validation/bare-bed); at
  0.25 ms a 25-grain slab moves with the box below its sliding threshold
  (validation/bare-bed-stiffness).  Stiffer is more faithful and
  proportionally slower (dt scales with contact_time).
- **Restitution** ``restitution`` = 0.5 normal and tangential (dry plastic
  beads), as the collision really integrates it: YADE clips the normal force
  at zero, so its own (tc, en) are chosen by :mod:`contact_law` to give the
  stated duration and restitution; friction μ = 0.3 for every contact (grains, intruder, walls).
- **Every pair gets the stated e and t_c.** YADE computes a contact's
  stiffness and damping from the two bodies' ``state.mass``; a wall has mass 0
  (YADE then takes the grain's mass twice, i.e. the grain-grain reduced mass
  m/2) and a clump member its own sphere's mass, so grain-wall and
  grain-intruder contacts got the stiffness of a grain-grain pair while
  their real reduced mass is about m: they lasted sqrt(2) t_c and restituted
  e = 0.63 instead of 0.5.  :func:`set_contact_masses` gives walls an
  "infinite" mass and clump members the clump's mass, so YADE's reduced mass
  is the real one (tests/yade_checks/check_collisions.py measures all three;
  check_smooth3d.py a grain on a smooth 3D intruder's polyhedra).
- **Smooth intruders**: boxes (plane) or convex polyhedra (3D) clumped
  together meet the grains through YADE's box-sphere and sphere-polyhedron
  functors (ScGeom, so the same law and material); neither has a contact
  with a wall.  A scene with a smooth intruder gives every body the whole
  Verlet distance (:func:`make_engines`).
- **Time step** ``timestep_fraction * contact_time`` while shaking;
  deposition and settling at ``PREPARATION_TIMESTEP_FRACTION`` (0.08, 12.5
  steps per collision), so that runs differing in the time step share their
  prepared state.

Geometries: ``3d`` (a box), ``3d_periodic_y`` (the same bed periodic along
y, no walls normal to y: :func:`make_periodic_box`), ``quasi2d`` (the
paper's slab, one grain thick between two walls normal to y) and ``plane`` (a
true 2D bed: every sphere and the intruder held in the x-z plane by
``blockedDOFs``, no slab faces).

Deposition and settling use NewtonIntegrator damping ``deposit_damping``
to come to rest fast; "at rest" means YADE's unbalancedForce below
``rest_unbalanced`` and no grain faster than ``rest_speed``.
"""

import math
import os
import time

import contact_law
from yade import O, utils, pack
from yade.wrapper import (ViscElMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Wall_Aabb,
                          Bo1_Box_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
                          Ig2_Box_Sphere_ScGeom,
                          Ip2_ViscElMat_ViscElMat_ViscElPhys, Law2_ScGeom_ViscElPhys_Basic,
                          NewtonIntegrator, HarmonicMotionEngine, MatchMaker, Sphere,
                          Wall)  # noqa: F401 (Wall: used by simulation)
from yade.minieigenHP import Vector3

try:  # the contact of a smooth 3D intruder's polyhedra (YADE built with CGAL)
    from yade.wrapper import Bo1_Polyhedra_Aabb, Ig2_Sphere_Polyhedra_ScGeom, Polyhedra
except ImportError:
    Bo1_Polyhedra_Aabb = Ig2_Sphere_Polyhedra_ScGeom = Polyhedra = None


#: Mass given to walls so that YADE's reduced mass of a grain-wall pair is the
#: grain's own (a wall is kinematic: its mass moves nothing).
WALL_MASS = 1.0e9
#: Degrees of freedom blocked in the plane geometry: no motion along y, no
#: rotation about x or z (YADE's blockedDOFs letters).
PLANE_BLOCKED = "yXZ"


class SettleError(RuntimeError):
    """The bed or the intruder did not come to rest within settle_max_time."""


def is_two_dimensional(record):
    """True for the one-grain-thick beds (the slab and the plane)."""
    from results_schema.parameters import TWO_D_GEOMETRIES
    return record["geometry"] in TWO_D_GEOMETRIES


def is_periodic_y(record):
    """True for the bed periodic along y (no walls normal to y)."""
    from results_schema.parameters import PERIODIC_Y
    return record["geometry"] == PERIODIC_Y


def box_width_y(record):
    """Width of the bed along y (m).

    box_y in 3D (the period along y in the bed periodic along y); the slab
    gap in quasi2d; in the plane, where nothing moves along y, the mean grain diameter: the thickness that turns areas into the
    volumes of the bulk density and of the intruder's envelope.
    """
    if record["geometry"] == "quasi2d":
        return record["slab_gap"] * record["grain_diameter"] * (1.0 + record["grain_spread"])
    if record["geometry"] == "plane":
        return record["grain_diameter"]
    return record["box_y"]


def set_contact_masses(wall_ids=(), clump_id=None, member_ids=()):
    """Make YADE's reduced mass of every new contact the physical one.

    Walls get :data:`WALL_MASS`; the members ``member_ids`` of clump
    ``clump_id`` get the clump's mass (a grain hitting the intruder meets the whole body).  Only
    contacts created afterwards are affected: YADE computes a contact's
    stiffness once, when it is created.  Call it after the clump's mass is
    final.
    """
    for i in wall_ids:
        O.bodies[i].state.mass = WALL_MASS
    for i in member_ids:
        O.bodies[i].state.mass = O.bodies[clump_id].state.mass


def viscel_material(record, friction, label):
    """A ViscElMat whose collisions last ``contact_time`` and restitute ``restitution``.

    YADE clips the normal force at zero, so its own (tc, en) are those of
    :func:`contact_law.yade_parameters`; the tangential restitution ``et`` is
    not clipped and is given as stated.
    """
    tc, en = contact_law.yade_parameters(record["contact_time"], record["restitution"])
    return ViscElMat(tc=tc, en=en, et=record["restitution"], frictionAngle=math.atan(friction),
                     density=record["grain_density"], label=label)


def make_material(record):
    """The one material of grains, intruder members and walls."""
    return O.materials.append(viscel_material(record, record["friction"], "grains"))


#: label of the intruder's own material (made only when intruder_friction differs from friction)
INTRUDER_MATERIAL = "intruder"


def intruder_friction(record):
    """The friction coefficient of the intruder's contacts (``friction`` unless ``intruder_friction`` >= 0)."""
    return record["friction"] if record["intruder_friction"] < 0 else record["intruder_friction"]


def make_intruder_material(record):
    """The material of the intruder's members: the grains' own, or one with ``intruder_friction``.

    A ViscElMat contact takes the smaller of its two materials' friction
    angles, which would cap the intruder's friction at the grains'; so a
    material of its own is paired with the grains' one by the Ip2 functor's
    ``frictAngle`` :class:`MatchMaker` (:func:`friction_matcher`), which
    sets that pair's angle to the intruder's, larger or smaller.  The walls
    share the grains' material, so an intruder-wall contact takes it too.
    Returns the material id; with a new material, rebuild the engines.
    """
    if intruder_friction(record) == record["friction"]:
        return 0  # the one material of the scene, as before the parameter existed
    return O.materials.append(viscel_material(record, intruder_friction(record), INTRUDER_MATERIAL))


def friction_matcher():
    """The Ip2 functor's friction MatchMaker for the intruder's material, or None if the scene has none."""
    ids = dict((m.label, m.id) for m in O.materials)
    if INTRUDER_MATERIAL not in ids:
        return None
    mine = ids[INTRUDER_MATERIAL]
    materials = list(O.materials)
    # every pair of the intruder's material takes its angle, other pairs the smaller of theirs; all are
    # listed, since the ViscElMat functor gives the MatchMaker no angles to fall back on
    matches = [(a.id, b.id, a.frictionAngle if a.id == mine else b.frictionAngle if b.id == mine
                else min(a.frictionAngle, b.frictionAngle))
               for k, a in enumerate(materials) for b in materials[k:]]
    return MatchMaker(matches=matches)


def make_walls(record, material):
    """Bottom and side walls (top open).  Returns the wall body ids.

    The two walls normal to y get their own material when
    ``y_wall_friction_factor`` is not 1 (at 1 the scene keeps its single
    material, as before the parameter existed).  A ViscElMat contact takes
    the smaller of its two materials' friction angles (checked in
    tests/yade_checks/check_walls.py), so the factor can only lower the
    grain-wall friction below the grains' own: above 1 it changes nothing.
    """
    if is_periodic_y(record):
        return make_periodic_box(record, material)
    ly = box_width_y(record)
    y_material = material
    factor = record["y_wall_friction_factor"]
    if factor != 1.0:
        y_material = O.materials.append(viscel_material(record, factor * record["friction"], "y_walls"))
    walls = [utils.wall(0.0, axis=2, sense=1, material=material),
             utils.wall(0.0, axis=0, sense=1, material=material),
             utils.wall(record["box_x"], axis=0, sense=-1, material=material)]
    if record["geometry"] != "plane":  # the plane holds its grains by blockedDOFs, not by faces
        walls += [utils.wall(0.0, axis=1, sense=1, material=y_material),
                  utils.wall(ly, axis=1, sense=-1, material=y_material)]
    ids = O.bodies.append(walls)
    set_contact_masses(wall_ids=ids)
    return ids


#: Half the extent (m) of the periodic bed's walls along the directions they span: "infinite" as a Wall is,
#: but finite, since YADE's periodic collider cannot sort infinite bounds.  A grain would have to drift this
#: far along y (its position is not wrapped) to walk off the floor.
PERIODIC_WALL_REACH = 100.0
#: Height (m) of the periodic cell: no grain comes near it, so none meets the floor's image from below.
PERIODIC_CELL_HEIGHT = 10.0


def make_periodic_box(record, material):
    """The floor and the two x walls of the bed periodic along y, in YADE's periodic cell.

    YADE's cell is periodic along all three axes; its y period is box_y, and
    along x and z it is made so large that nothing wraps there: the cell is
    box_x + 4 PERIODIC_FLOOR_OVERHANG long (the floor reaches one overhang
    beyond each x wall, so a body's nearest x image is at least two
    overhangs away) and PERIODIC_CELL_HEIGHT high.

    The walls are flat YADE Boxes, not Walls: a Wall's infinite bounds hang
    the periodic collider (tried: a tiny bed never finished its first
    steps).  A Box that spans the period needs the collider's
    ``allowBiggerThanPeriod`` (:func:`make_engines` sets it); its contacts
    then take the grain's own, unwrapped position, so the boxes reach
    PERIODIC_WALL_REACH along y and (the x walls) z.  The floor's x extent is
    finite and inside the cell on purpose: the collider's first sort runs
    along x, and a floor whose x bounds wrapped onto each other there would
    miss every grain already lying on it (tried: a grain resting on such a
    floor when the collider starts falls through it).

    Returns
    -------
    list of int
        The wall ids, the floor first (the recorder reads the walls' motion from it).
    """
    from results_schema.parameters import PERIODIC_FLOOR_OVERHANG
    O.periodic = True
    box_x, reach, overhang = record["box_x"], PERIODIC_WALL_REACH, PERIODIC_FLOOR_OVERHANG
    O.cell.setBox(Vector3(box_x + 4.0 * overhang, record["box_y"], PERIODIC_CELL_HEIGHT))
    thick = record["grain_diameter"]  # any thickness: a grain meets a Box's near face
    walls = [utils.box(center=(0.5 * box_x, 0.0, -0.5 * thick), extents=(0.5 * box_x + overhang, reach, 0.5 * thick),
                       fixed=True, material=material),
             utils.box(center=(-0.5 * thick, 0.0, 0.0), extents=(0.5 * thick, reach, reach), fixed=True,
                       material=material),
             utils.box(center=(box_x + 0.5 * thick, 0.0, 0.0), extents=(0.5 * thick, reach, reach), fixed=True,
                       material=material)]
    ids = O.bodies.append(walls)
    set_contact_masses(wall_ids=ids)
    return ids


def wall_ids():
    """Ids of the walls (Wall bodies, or the periodic bed's Boxes; a smooth intruder's boxes are clump members)."""
    from yade.wrapper import Box
    return [b.id for b in O.bodies if isinstance(b.shape, Wall) or
            (isinstance(b.shape, Box) and not b.isClumpMember)]


def wrap_y(y):
    """``y`` (m, a number or an array) wrapped into the periodic cell's [0, period); unchanged if not periodic.

    YADE never wraps a body's position: a grain that crossed the periodic
    boundary keeps counting y beyond it.
    """
    if not O.periodic:
        return y
    from results_schema.periodic import wrap
    return wrap(y, O.cell.size[1])


def make_engines(record, damping, verlet_distance=None, timestep_fraction=None):
    """The engine list and the time step; the shaker (HarmonicMotionEngine) is added by :func:`start_shaking`.

    ``verlet_distance`` is the collider's bound enlargement as a fraction of
    the smallest radius; ``timestep_fraction`` the time step as a fraction of
    the contact time.  Both default to the preparation's
    (:data:`results_schema.parameters.PREPARATION_VERLET_DISTANCE` and
    ``PREPARATION_TIMESTEP_FRACTION``); the shaking uses the record's.  The
    collider reruns whenever a particle has moved further than the Verlet
    distance, so no contact is missed at any value; but interactions are
    created in another order, so runs differ at round-off level (and then
    chaotically, as between seeds).
    """
    from results_schema import parameters
    if verlet_distance is None:
        verlet_distance = parameters.PREPARATION_VERLET_DISTANCE
    if timestep_fraction is None:
        timestep_fraction = parameters.PREPARATION_TIMESTEP_FRACTION
    # boxes (2D) and polyhedra (3D) are the members of a smooth intruder: they
    # meet grains, never walls (YADE has no wall-box functor, and its
    # wall-polyhedron one makes a PolyhedraGeom, which the ViscEl law does
    # not take); the watchdog stops a run whose smooth intruder reaches one
    bounders = [Bo1_Sphere_Aabb(), Bo1_Wall_Aabb(), Bo1_Box_Aabb()]
    geometries = [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()]
    if Polyhedra is not None:
        # one contact per grain and polyhedron, at the closest point of its surface (edges and corners too)
        bounders.append(Bo1_Polyhedra_Aabb())
        geometries.append(Ig2_Sphere_Polyhedra_ScGeom())
    collider = InsertionSortCollider(bounders, verletDist=-verlet_distance, label="collider")
    if has_smooth_members():
        # every body's bounds enlarged by the whole Verlet distance: by default YADE
        # enlarges each by how far its own centre has moved, i.e. not at all for a
        # box or polyhedron turning about its centre, whose corners then leave their
        # bounds (the intruder's trackers set the collider off: Intruder._carriers)
        collider.targetInterv = -1
    O.engines = [
        ForceResetter(),
        collider,
        InteractionLoop(geometries, [physics_functor()], [Law2_ScGeom_ViscElPhys_Basic()]),
        NewtonIntegrator(gravity=(0, 0, -record["gravity"]), damping=damping, label="newton"),
    ]
    O.dt = timestep_fraction * record["contact_time"]
    if is_periodic_y(record):
        # the periodic bed's walls span the y period (make_periodic_box)
        engine("collider").allowBiggerThanPeriod = True


def has_smooth_members():
    """Whether the scene holds a clump member that is not a sphere (a smooth intruder's boxes or polyhedra)."""
    for b in O.bodies:
        if b.isClumpMember and not isinstance(b.shape, Sphere):
            return True
    return False


def physics_functor():
    """The Ip2 functor: every pair's stiffness and damping from its materials, the intruder's friction matched."""
    matcher = friction_matcher()
    return Ip2_ViscElMat_ViscElMat_ViscElPhys() if matcher is None else \
        Ip2_ViscElMat_ViscElMat_ViscElPhys(frictAngle=matcher)


def make_shaking_engines(record):
    """The engines of the shaking (no damping, the record's Verlet distance and time step)."""
    make_engines(record, 0.0, record["verlet_distance"], record["timestep_fraction"])


def engine(label):
    """The engine of ``O.engines`` with this label ('collider', 'newton', 'shaker')."""
    for e in O.engines:
        if e.label == label:
            return e
    raise KeyError("no engine labelled %r" % label)


def advance(steps):
    """Run ``steps`` time steps in this thread.

    ``O.run(n, True)`` runs them in YADE's worker thread while this one
    waits, and the wait costs CPU: in chunks of a record interval (250
    steps) a step took 1.35-1.45x the CPU of one long ``O.run`` with two
    runs on the two cores, 1.04-1.19x on an idle machine
    (bench/plane_vs_slab.py).  ``O.step()`` in a loop was never dearer than
    one long ``O.run`` beyond the noise.
    """
    step = O.step
    for _ in range(steps):
        step()


def grain_ids():
    """Ids of the free spheres (bed grains), not walls, not clump members."""
    return [b.id for b in O.bodies if isinstance(b.shape, Sphere) and not b.isClumpMember
            and not b.isClump]


def max_speed(ids):
    """Largest speed among the bodies ``ids`` (m/s)."""
    best = 0.0
    for i in ids:
        v = O.bodies[i].state.vel.norm()
        if v > best:
            best = v
    return best


#: Wall seconds between two progress lines of a phase run to rest (a 3D bed deposits for half an hour
#: or more in silence otherwise); the environment variable overrides it (0: a line every chunk, for tests).
PROGRESS_ENV = "SINKTILT_PROGRESS_SECONDS"
PROGRESS_SECONDS = 60.0


def progress_interval():
    """Wall seconds between progress lines: ``$SINKTILT_PROGRESS_SECONDS``, else :data:`PROGRESS_SECONDS`."""
    try:
        return max(0.0, float(os.environ.get(PROGRESS_ENV, PROGRESS_SECONDS)))
    except ValueError:
        return PROGRESS_SECONDS


def run_until_rest(record, ids, what, chunk_time=0.02, min_time=0.05, intruder=None, report=None):
    """Run until at rest (see module docstring); return the simulated time it took.

    With ``intruder`` (an :class:`intruder.Intruder`), the intruder itself must
    also be at rest: its fastest point (centre speed plus angular speed
    times its reach) below ``rest_speed``.  The bed's criteria alone can call
    a slowly creeping or rocking intruder at rest.

    Parameters
    ----------
    report : callable, optional
        Called with a progress line (str) every :func:`progress_interval`
        wall seconds: the simulated time so far and how far each rest
        criterion still is from its threshold.  The criteria are read
        at every chunk anyway, so the line costs nothing of the physics.

    Raises
    ------
    SettleError
        If not at rest after ``settle_max_time`` simulated seconds.
    """
    t0 = O.time
    chunk = max(1, int(round(chunk_time / O.dt)))
    every = progress_interval()
    wall0 = last = time.time()
    steps0 = O.iter

    def state():
        rim = intruder.rim_speed() if intruder is not None else 0.0
        return utils.unbalancedForce(), max_speed(ids), rim

    while True:
        advance(chunk)
        elapsed = O.time - t0
        unbalanced, speed, rim = state()
        if elapsed >= min_time and unbalanced < record["rest_unbalanced"] \
                and speed < record["rest_speed"] and rim < record["rest_speed"]:
            return elapsed
        now = time.time()
        if report is not None and now - last >= every:
            last = now
            report("%s: %.2f s simulated (at most %g), unbalanced force %.3g (at rest below %g), fastest grain "
                   "%.3g m/s%s (below %g), %.0f steps/s"
                   % (what, elapsed, record["settle_max_time"], unbalanced, record["rest_unbalanced"], speed,
                      ", the intruder's fastest point %.3g m/s" % rim if intruder is not None else "",
                      record["rest_speed"], (O.iter - steps0) / max(now - wall0, 1e-9)))
        if elapsed > record["settle_max_time"]:
            raise SettleError("%s not at rest after %.2f s (unbalanced force %.3g, max speed %.3g m/s, "
                              "intruder's fastest point %.3g m/s); raise settle_max_time or "
                              "rest_unbalanced/rest_speed" % (what, elapsed, unbalanced, speed, rim))


def deposit_grains(record, material, report=None):
    """Drop a random loose cloud of grains under gravity until at rest.

    ``report`` takes the progress lines (:func:`run_until_rest`).

    Returns
    -------
    float
        Simulated deposition time (s).
    """
    d = record["grain_diameter"]
    s = record["grain_spread"]
    r_mean, r_max = d / 2.0, d / 2.0 * (1.0 + s)
    ly = box_width_y(record)
    height = _cloud_height(record)
    sp = pack.SpherePack()
    if is_two_dimensional(record):
        y_mid = ly / 2.0
        lo, hi = Vector3(r_max, y_mid, r_max), Vector3(record["box_x"] - r_max, y_mid, height)
    else:
        lo, hi = Vector3(r_max, r_max, r_max), Vector3(record["box_x"] - r_max, ly - r_max, height)
    placed = sp.makeCloud(lo, hi, rMean=r_mean, rRelFuzz=s, num=record["n_grains"], seed=record["seed"] + 1)
    if placed < record["n_grains"]:
        raise SettleError("could place only %d of n_grains = %d grains in the initial cloud"
                          % (placed, record["n_grains"]))
    ids = sp.toSimulation(material=material)
    if record["geometry"] == "plane":
        for i in ids:
            O.bodies[i].state.blockedDOFs = PLANE_BLOCKED
    return run_until_rest(record, grain_ids(), "bed deposition", min_time=0.2, report=report)


def _cloud_height(record):
    """Height of the region the loose cloud is drawn in (m).

    Random sequential addition jams near 0.3 (3D) and 0.5 (2D): draw at
    0.2 / 0.35 so makeCloud always places every grain.
    """
    d, s = record["grain_diameter"], record["grain_spread"]
    ly = box_width_y(record)
    if is_two_dimensional(record):
        area = record["n_grains"] * math.pi / 4.0 * d * d * (1.0 + s * s / 3.0)
        return area / (0.35 * record["box_x"]) + 2 * d
    volume = record["n_grains"] * math.pi / 6.0 * d ** 3 * (1.0 + s * s)
    return volume / (0.20 * record["box_x"] * ly) + 2 * d


def measure_bed(record, ids):
    """Surface height, bulk density and packing fraction of the bed at rest.

    The packing fraction is measured in a layer well inside the bed
    (:func:`density_layer`), where
    the floor and the rough free surface do not bias it; the effective
    surface height is then the grain volume spread over the box at that
    packing, i.e. the level a fluid of the same mass and density would fill.

    Returns
    -------
    dict
        surface_z (m), bulk_density (kg/m^3), packing_fraction.
    """
    d = record["grain_diameter"]
    ly = box_width_y(record)
    area = record["box_x"] * ly
    top = max(O.bodies[i].state.pos[2] + O.bodies[i].shape.radius for i in ids)
    z_lo, z_hi = density_layer(top, d)
    solid = 0.0
    grain_volume = 0.0
    for i in ids:
        b = O.bodies[i]
        r, z = b.shape.radius, b.state.pos[2]
        grain_volume += 4.0 / 3.0 * math.pi * r ** 3
        solid += _sphere_slab_volume(r, z, z_lo, z_hi)
    phi = solid / (area * (z_hi - z_lo))
    surface = grain_volume / (phi * area)
    return {"surface_z": surface, "packing_fraction": phi, "bulk_density": phi * record["grain_density"],
            "layer": (z_lo, z_hi)}


def density_layer(top, d):
    """The layer (z_lo, z_hi) the packing fraction is measured in.

    1.5 grains above the floor to 2.5 below the highest grain top; in a bed
    too shallow for that (under ~6 grains), its middle half.
    """
    z_lo, z_hi = 1.5 * d, top - 2.5 * d
    if z_hi - z_lo < 2 * d:
        z_lo, z_hi = 0.25 * top, 0.75 * top
    return z_lo, z_hi


def _sphere_slab_volume(r, z, z_lo, z_hi):
    """Volume of a sphere (radius r, centre height z) between z_lo and z_hi."""
    a, b = max(z_lo, z - r), min(z_hi, z + r)
    if b <= a:
        return 0.0

    def cap(u):  # volume of the sphere below height z + u, for -r <= u <= r
        return math.pi * (u * r * r - u ** 3 / 3.0 + 2.0 * r ** 3 / 3.0)

    return cap(b - z) - cap(a - z)


def local_surface(ids, x, y, half_width, half_depth):
    """Highest grain top (m) within the intruder's footprint around (x, y), across a periodic cell's y boundary."""
    from results_schema.periodic import nearest_image
    period = O.cell.size[1] if O.periodic else 0.0
    best = 0.0
    for i in ids:
        b = O.bodies[i]
        p, r = b.state.pos, b.shape.radius
        # the nearest image: a grain that crossed the boundary is still beside the intruder
        dy = nearest_image(p[1] - y, period)
        if abs(p[0] - x) <= half_width + r and abs(dy) <= half_depth + r:
            best = max(best, p[2] + r)
    return best


#: where a run started by hand caches its beds when told nothing (``bed_cache = "auto"``); a sweep
#: tells each run its study's beds/ (orchestrator.store owns that path)
USER_BED_CACHE = os.path.join("~", ".cache", "sinktilt", "beds")


def _cache_folder(record, out_path):
    """The folder of cached beds and settled states of this run ('' if caching is off).

    ``out_path`` is not looked at: the cache is where the record says
    (the orchestrator passes its study's beds/), or the user's cache.
    """
    cache = record["bed_cache"]
    if cache == "none":
        return ""
    if cache == "auto":
        return os.path.expanduser(USER_BED_CACHE)
    return cache


def bed_cache_path(record, out_path):
    """Where the deposited bed of this run is cached ('' if caching is off)."""
    cache = _cache_folder(record, out_path)
    if not cache:
        return ""
    from results_schema.layout import BED_CACHE_FILE
    from results_schema.parameters import bed_key
    return os.path.join(cache, BED_CACHE_FILE % bed_key(record))


def settled_cache_path(record, out_path):
    """Where the bed with this run's intruder settled on it is cached ('' if off, or no intruder)."""
    cache = _cache_folder(record, out_path)
    from results_schema.parameters import settle_key
    key = settle_key(record)
    if not cache or not key:
        return ""
    from results_schema.layout import SETTLED_CACHE_FILE
    return os.path.join(cache, SETTLED_CACHE_FILE % key)


def save_bed(path):
    """Save the whole scene atomically (another run may be reading the cache)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = "%s.tmp%d.yade.bz2" % (path[:-len(".yade.bz2")], os.getpid())
    O.save(tmp)
    os.replace(tmp, path)


def start_shaking(record, wall_ids):
    """Move the walls as x(t) = A sin(2 pi f (t - t0)), t0 = now; return A (m).

    HarmonicMotionEngine sets v = -A w sin(w t + fi) at the start of each
    step and NewtonIntegrator then moves the walls by v dt, so the phase is
    advanced by half a step: the displacement over a step is then exact to
    second order, and x(t) matches A sin(w (t - t0)) to O(dt^2).
    """
    from results_schema.parameters import shaking_amplitude
    amplitude = shaking_amplitude(record["gamma"], record["freq"], record["gravity"])
    omega = 2.0 * math.pi * record["freq"]
    phase = -math.pi / 2.0 - omega * O.time + omega * O.dt / 2.0
    for i in wall_ids:
        O.bodies[i].state.vel = Vector3(0, 0, 0)
    engine = HarmonicMotionEngine(A=Vector3(amplitude, 0, 0), f=Vector3(record["freq"], 0, 0),
                                  fi=Vector3(phase, 0, 0), ids=list(wall_ids), label="shaker")
    engines = O.engines
    engines.insert(len(engines) - 1, engine)  # before NewtonIntegrator
    O.engines = engines
    return amplitude
