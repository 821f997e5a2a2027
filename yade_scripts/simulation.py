"""The phases of one run inside YADE: bed, intruder, settling, shaking, records."""

import os
import sys
import time

import numpy as np

from yade import O, utils
from yade.minieigenHP import Vector3

import bed_state
import scene
import watchdog
from intruder import Intruder, placement_centre


class SimulationError(RuntimeError):
    """The run could not complete (did not settle, blew up)."""


class DivergedError(SimulationError):
    """The watchdog stopped a diverging run (:mod:`watchdog`)."""


class Result(object):
    """What a run produced: series (dict of lists), attrs (dict), snapshots (dict), frames (:class:`FrameStore` or None)."""

    def __init__(self):
        from results_schema.layout import RUN_SERIES
        self.series = dict((name, []) for name in RUN_SERIES)
        self.attrs = {}
        self.snapshots = {}
        self.frames = None


class FrameStore(object):
    """The frames a run file keeps (``frame_interval`` > 0): every sphere's position at evenly spaced times.

    The particles do not change during the shaking, so their radii and which
    belong to the intruder are kept once, from the first frame.  Has the
    ``due``/``write`` interface of :class:`paraview_output.ParaViewSeries`,
    so the shaking loop feeds both alike.

    Parameters
    ----------
    interval : float
        Seconds of shaking between frames (> 0).
    """

    def __init__(self, interval):
        self.interval = float(interval)
        self.times, self.positions = [], []
        self.radius = self.is_intruder = None
        self.next_time = 0.0

    def due(self, time):
        """Whether a frame is due at shaking time ``time`` (s)."""
        return not self.times or time >= self.next_time - 1e-9

    def write(self, time, frame):
        """Keep one frame (a :func:`snapshot`) taken at shaking time ``time``."""
        if self.times and abs(self.times[-1] - time) < 1e-12:
            return
        if self.radius is None:
            self.radius, self.is_intruder = frame["radius"], frame["is_intruder"]
        self.times.append(float(time))
        self.positions.append(frame["position"])
        while self.next_time <= time + 1e-9:
            self.next_time += self.interval


def _log(message):
    sys.stdout.write("shake.py: %s\n" % message)
    sys.stdout.flush()


def prepare_bed(record, out, result):
    """Deposit the bed, or load it from the cache; return its wall ids."""
    cache = scene.bed_cache_path(record, out)
    reused = bool(cache) and os.path.exists(cache)
    if reused:
        _log("reusing deposited bed %s" % cache)
        result.attrs["deposit_time"] = 0.0
    else:
        O.reset()
        material = scene.make_material(record)
        scene.make_walls(record, material)
        scene.make_engines(record, record["deposit_damping"])
        t0 = time.time()
        try:
            result.attrs["deposit_time"] = scene.deposit_grains(record, material, report=_log)
        except scene.SettleError as err:
            raise SimulationError(str(err))
        _log("deposited %d grains in %.2f s simulated (%.0f s wall)"
             % (record["n_grains"], result.attrs["deposit_time"], time.time() - t0))
        if cache:
            scene.save_bed(cache)
    if cache:
        # fresh and reused runs both continue from the saved state, so a run
        # does not depend on whether its bed was in the cache
        O.load(cache)
    # the preparation's engines and time step, whatever the run's (see
    # parameters.PREPARATION_TIMESTEP_FRACTION): they are not in the bed key
    scene.make_engines(record, record["deposit_damping"])
    result.attrs["bed_reused"] = int(reused)
    from results_schema.parameters import bed_key, settle_key
    result.attrs["bed_key"] = bed_key(record)
    result.attrs["settle_key"] = settle_key(record)
    return scene.wall_ids()


def place_intruder(record, bed):
    """Create the intruder above the local surface; return the Intruder."""
    grains = scene.grain_ids()

    def surface(x, y, hw, hd):
        return scene.local_surface(grains, x, y, hw, hd)

    from intruder import shape_for
    shape = shape_for(record)
    centre = placement_centre(record, shape, surface)
    material = scene.make_intruder_material(record)
    if material != 0:  # its friction is matched by the contact functor: rebuild the (preparation) engines
        scene.make_engines(record, record["deposit_damping"])
    intruder = Intruder(record, material, centre, bed["bulk_density"], shape=shape)
    if shape.is_smooth():  # the collider of a scene with a smooth intruder (scene.make_engines): rebuild
        scene.make_engines(record, record["deposit_damping"])
    return intruder


#: O.tags keys of a settled state: the intruder tracker's attributes, the settling time
_TAG_INTRUDER = "sinktilt_intruder"
_TAG_SETTLE_TIME = "sinktilt_settle_time"


def prepare_intruder(record, out, bed, grains, result):
    """Place the intruder and settle it, or load the settled state from the cache; return the Intruder.

    Runs that differ only in the shaking, the time step or the Verlet
    distance (``parameters.SETTLE_PARAMETERS``) share the settled state: the
    first one settles and saves it, the others load it.  Fresh and reused runs
    both continue from the saved state, as with the bed.

    Raises
    ------
    SimulationError
        If the intruder does not come to rest.
    """
    import json
    cache = scene.settled_cache_path(record, out)
    reused = bool(cache) and os.path.exists(cache)
    if reused:
        _log("reusing settled state %s" % cache)
    else:
        intruder = place_intruder(record, bed)
        settle_time = settle_intruder(record, intruder, grains)
        if cache:
            O.tags[_TAG_INTRUDER] = json.dumps(intruder.state())
            O.tags[_TAG_SETTLE_TIME] = repr(settle_time)
            scene.save_bed(cache)
        else:
            result.attrs.update({"settle_time": settle_time, "settle_reused": 0})
            return intruder
    O.load(cache)
    result.attrs.update({"settle_time": float(O.tags[_TAG_SETTLE_TIME]), "settle_reused": int(reused)})
    return Intruder.from_state(record, json.loads(O.tags[_TAG_INTRUDER]))


def settle_intruder(record, intruder, grains):
    """Let the placed intruder come to rest on the bed; return the simulated time it took (s).

    Laid down upright, as the experiment's "gently depositing the cylinder
    in the upright position": rotation is blocked while it settles onto the
    rough surface (else a small intruder rolls off the first bump); released,
    it may still rock onto a stable footing, so it settles a second time free
    before the shaking starts, and (``settle_undamped``) a third time without
    damping.  In the plane the intruder, like every grain, never leaves the
    x-z plane: its free state still blocks y and the rotations about x and z.
    """
    clump = O.bodies[intruder.clump_id]
    moving = grains + [intruder.clump_id]
    free = scene.PLANE_BLOCKED if record["geometry"] == "plane" else ""
    try:
        clump.state.blockedDOFs = "yXYZ" if free else "XYZ"  # upright: no rotation at all
        settle_time = scene.run_until_rest(record, moving, "intruder settling (upright)", intruder=intruder,
                                           report=_log)
        clump.state.blockedDOFs = free
        clump.state.angVel = Vector3(0, 0, 0)
        settle_time += scene.run_until_rest(record, moving, "intruder settling (free)", intruder=intruder,
                                            report=_log)
        if record["settle_undamped"]:
            # the damping can hold a creeping intruder that then drops in
            # the first cycle: settle once more as it will be shaken
            scene.engine("newton").damping = 0.0
            settle_time += scene.run_until_rest(record, moving, "intruder settling (undamped)",
                                                intruder=intruder, report=_log)
    except scene.SettleError as err:
        raise SimulationError(str(err))
    return settle_time


def snapshot(intruder):
    """Positions, radii, velocities of every sphere, and which belong to the intruder.

    In a periodic cell the positions are those in the cell, as in a walled
    box: each grain's y wrapped into [0, box_y) (YADE keeps counting y past
    the boundary), the intruder kept whole, moved by the periods that wrap its
    centre.
    """
    members = set(intruder.member_ids) if intruder else set()
    rows = [b for b in O.bodies if isinstance(b.shape, scene.Sphere)]
    position = np.array([[b.state.pos[0], b.state.pos[1], b.state.pos[2]] for b in rows])
    is_intruder = np.array([1 if b.id in members else 0 for b in rows], dtype=np.int64)
    if O.periodic and len(rows):
        shift = 0.0
        if intruder:
            y = intruder.centre()[1]
            shift = y - scene.wrap_y(y)
        position[:, 1] = np.where(is_intruder == 1, position[:, 1] - shift, scene.wrap_y(position[:, 1]))
    return {
        "position": position,
        "radius": np.array([b.shape.radius for b in rows]),
        "velocity": np.array([[b.state.vel[0], b.state.vel[1], b.state.vel[2]] for b in rows]),
        "is_intruder": is_intruder,
        "time": O.time,
    }


class Recorder(object):
    """Appends one row of the series (see results_schema.layout.RUN_SERIES)."""

    def __init__(self, result, intruder, wall_id, t0, z0, surface_ids, record):
        self.result, self.intruder, self.wall_id = result, intruder, wall_id
        self.t0, self.z0 = t0, z0
        self.params = record
        self.grains = scene.grain_ids()
        self.radii = np.array([O.bodies[i].shape.radius for i in self.grains])
        self.x0 = O.bodies[wall_id].state.pos[0]
        self.surface_ids = surface_ids
        self.surface_x0 = sum(O.bodies[i].state.pos[0] for i in surface_ids) / max(1, len(surface_ids))

    def surface_slip(self, wall_x):
        """How far the surface layer has slid along x relative to the box (m).

        Below the fluidization threshold the bed moves with the box and this
        stays near 0; above it the top layers lag and it oscillates (the
        Coulomb picture: sliding when Gamma exceeds the bulk friction).
        """
        if not self.surface_ids:
            return float("nan")
        mean_x = sum(O.bodies[i].state.pos[0] for i in self.surface_ids) / len(self.surface_ids)
        return mean_x - self.surface_x0 - wall_x

    def record(self):
        s = self.result.series
        s["time"].append(O.time - self.t0)
        wall_x = O.bodies[self.wall_id].state.pos[0] - self.x0
        s["wall_x"].append(wall_x)
        s["surface_slip"].append(self.surface_slip(wall_x))
        total_ke = utils.kineticEnergy()
        xz = bed_state.positions_xz(self.grains)
        self.grains_xz = xz  # for the watchdog
        s["psi6"].append(bed_state.psi6(xz, self.radii, self.params) if scene.is_two_dimensional(self.params)
                         else float("nan"))
        if self.intruder is None:
            for name in ("center_x", "center_y", "center_z", "depth", "tilt", "tilt_azimuth", "base_z",
                         "surface_z", "immersion"):
                s[name].append(float("nan"))
            s["intruder_contacts"].append(0)
            s["kinetic_energy"].append(total_ke)
            return
        lo, hi = self.intruder.x_extent()
        surface = bed_state.surface_beside(xz, self.radii, lo, hi, self.params)
        base = self.intruder.lowest_point()
        s["base_z"].append(base)
        s["surface_z"].append(surface)
        s["immersion"].append(surface - base)
        c = self.intruder.centre()
        tilt, azimuth = self.intruder.tilt()
        s["center_x"].append(c[0])
        s["center_y"].append(scene.wrap_y(c[1]))  # in the cell, as the snapshots (unchanged in a walled box)
        s["center_z"].append(c[2])
        s["depth"].append(self.z0 - c[2])
        s["tilt"].append(tilt)
        s["tilt_azimuth"].append(azimuth)
        s["intruder_contacts"].append(self.intruder.contacts())
        s["kinetic_energy"].append(total_ke - self.intruder.kinetic_energy())


def surface_grains(record, result):
    """Ids of the grains in the top two diameters of the bed, away from the side walls."""
    top = result.attrs["bed_surface_z"] - 2.0 * record["grain_diameter"]
    margin = 2.0 * record["grain_diameter"]
    ids = []
    for i in scene.grain_ids():
        p = O.bodies[i].state.pos
        if p[2] > top and margin < p[0] < record["box_x"] - margin:
            ids.append(i)
    return ids


def record_interval_steps(record):
    """Steps between records: ``record_every``, or 40 records per shaking cycle."""
    if record["record_every"] > 0:
        return record["record_every"]
    return max(1, int(round(1.0 / (40.0 * record["freq"] * O.dt))))


def shake(record, result, intruder, walls, frames=()):
    """Shake for ``duration`` seconds, recording every few steps.

    ``frames`` are the frame sinks (:class:`FrameStore`, ParaView series):
    each gets a :func:`snapshot` at the start, whenever it is due, and at
    the end.
    """
    newton = scene.engine("newton")
    newton.damping = 0.0  # no numerical damping while shaking: the contacts dissipate
    amplitude = scene.start_shaking(record, walls)
    result.attrs["amplitude"] = amplitude
    ramp_time = record["ramp_cycles"] / record["freq"]
    result.attrs["ramp_time"] = ramp_time
    shaker = scene.engine("shaker") if ramp_time > 0 else None
    collider = scene.engine("collider")
    collider_runs = collider.numAction
    t0 = O.time
    z0 = intruder.centre()[2] if intruder else 0.0
    recorder = Recorder(result, intruder, walls[0], t0, z0, surface_grains(record, result), record)
    bed_mass = sum(O.bodies[i].state.mass for i in recorder.grains)
    guard = watchdog.Watchdog(record, result.attrs["bed_surface_z"], bed_mass, amplitude)
    # a smooth intruder's boxes or polyhedra have no contact with the walls: the watchdog watches its extent
    fenced = intruder is not None and not intruder.meets_walls()
    every = record_interval_steps(record)
    total = int(round(record["duration"] / O.dt))
    done = 0
    recorder.record()
    _feed(frames, 0.0, intruder, True)
    started, last_log = time.time(), time.time()
    cpu_started = time.process_time()
    while done < total:
        n = min(every, total - done)
        if ramp_time > 0:
            # the amplitude at the middle of this stretch of steps: the walls'
            # speed then changes by about A / (ramp steps) at a time, instead
            # of jumping from 0 to A omega at the first step.  The displacement
            # lags a(t) sin(omega t) by up to A / (pi ramp_cycles) during the
            # ramp (the integral of a'(t) sin), and by nothing after a ramp of
            # whole cycles
            t_mid = O.time - t0 + 0.5 * n * O.dt
            shaker.A = Vector3(amplitude * min(1.0, t_mid / ramp_time), 0, 0)
        scene.advance(n)
        done += n
        recorder.record()
        series = result.series
        centre = (series["center_x"][-1], series["center_z"][-1]) if intruder else None
        why = guard.check(series["wall_x"][-1], recorder.grains_xz, centre, series["kinetic_energy"][-1],
                          intruder_bounds=intruder.bounds() if fenced else None)
        if why:
            raise DivergedError("diverged at t = %.3f s: %s" % (O.time - t0, why))
        _feed(frames, O.time - t0, intruder, done >= total)
        if time.time() - last_log > 10.0:
            last_log = time.time()
            rate = done / (last_log - started)
            _log("shaking t = %.2f / %.2f s, depth %.2f mm, tilt %.1f deg, %.0f steps/s, %.0f s left"
                 % (O.time - t0, record["duration"], 1e3 * result.series["depth"][-1] if intruder else 0.0,
                    result.series["tilt"][-1] if intruder else 0.0, rate, (total - done) / rate))
    result.attrs["shake_steps"] = done
    result.attrs["shake_wall_time"] = time.time() - started
    # what the time went on (results_schema.layout.RUN_COST_ATTRS)
    result.attrs["shake_cpu_time"] = time.process_time() - cpu_started
    result.attrs["shake_collider_runs"] = collider.numAction - collider_runs
    result.attrs["interactions"] = len(O.interactions)
    result.attrs["real_interactions"] = O.interactions.countReal()


def _feed(sinks, time, intruder, last):
    """Give one :func:`snapshot` to every sink due at shaking time ``time`` (all of them if ``last``)."""
    due = [sink for sink in sinks if last or sink.due(time)]
    if due:
        frame = snapshot(intruder)
        for sink in due:
            sink.write(time, frame)


def run(record, out, frames=()):
    """Run one experiment; return a :class:`Result`.

    ``frames``: more sinks handed the shaking's snapshots beside the run's own
    (its :class:`FrameStore` and ParaView series), each an object with ``due(t)``
    and ``write(t, snapshot)``; tests/yade_checks reads the scene with one.

    Raises
    ------
    SimulationError
    """
    result = Result()
    wall_started = time.time()
    walls = prepare_bed(record, out, result)  # resets or loads the scene
    grains = scene.grain_ids()
    bed = scene.measure_bed(record, grains)
    result.attrs.update({"bed_surface_z": bed["surface_z"], "bed_bulk_density": bed["bulk_density"],
                         "bed_packing_fraction": bed["packing_fraction"], "n_grains": len(grains),
                         "bed_density_layer_lo": bed["layer"][0], "bed_density_layer_hi": bed["layer"][1]})
    intruder = None
    from results_schema import shapes
    if shapes.has_body(record["intruder"]):
        intruder = prepare_intruder(record, out, bed, grains, result)
        tilt, _ = intruder.tilt()
        result.attrs.update({
            "intruder_mass": intruder.mass, "intruder_target_mass": intruder.target_mass,
            "intruder_volume": intruder.shape.volume, "n_intruder_members": len(intruder.member_ids),
            "intruder_start_z": intruder.centre()[2], "intruder_start_tilt": tilt,
            "intruder_com_offset_z": float(intruder.com_offset[2]),
            "intruder_inertia_offdiag": intruder.inertia_offdiag})
        _log("intruder (%d members, %.4g kg) settled in %.2f s; centre %.2f mm above the floor, tilt %.2f deg"
             % (len(intruder.member_ids), intruder.mass, result.attrs["settle_time"],
                1e3 * intruder.centre()[2], tilt))
    else:
        result.attrs.update({"settle_time": 0.0, "settle_reused": 0, "intruder_mass": 0.0,
                             "intruder_target_mass": 0.0, "intruder_volume": 0.0, "n_intruder_members": 0,
                             "intruder_start_z": float("nan"), "intruder_start_tilt": float("nan"),
                             "intruder_com_offset_z": 0.0})
    # from here on the run's own time step and Verlet distance, no damping
    scene.make_shaking_engines(record)
    result.attrs["dt"] = O.dt
    if record["snapshots"]:
        result.snapshots["initial"] = snapshot(intruder)
    if record["frame_interval"] > 0:
        result.frames = FrameStore(record["frame_interval"])
    sinks = [sink for sink in (result.frames, paraview_series(record), *frames) if sink is not None]
    shake(record, result, intruder, walls, sinks)
    if record["snapshots"]:
        result.snapshots["final"] = snapshot(intruder)
    result.attrs["steps"] = O.iter
    result.attrs["wall_time"] = time.time() - wall_started
    return result


def paraview_series(record):
    """The run's :class:`paraview_output.ParaViewSeries` if ``vtk_dir`` is set, else None."""
    if not record["vtk_dir"]:
        return None
    import paraview_output
    from results_schema.parameters import run_id
    return paraview_output.ParaViewSeries(record["vtk_dir"], run_id(record), record["vtk_interval"])
