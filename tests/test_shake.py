"""The YADE run script, run for real on tiny beds."""

import json
import math
import os

import h5py
import numpy as np
import pytest

from results_schema import layout, parameters
from results_schema.run_file import validate_run_file
from tests.tiny_beds import TINY_2D, TINY_3D
from tests.yade_run import REPO, SHAKE, run_shake, run_yade


def _params(base, tmp_path, **kw):
    p = dict(base, bed_cache=str(tmp_path / "beds"))
    p.update(kw)
    return p


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Twelve tiny real runs: the smoke bed's ring at Gamma 0.5 (Verlet distance 0.5 and 0.05, unramped;
    ramped; the first again; half the time step) and 0 (settled with and without the last undamped
    stage; with one foot only), the smooth ring at 0 and 0.5, 3D noring at Gamma 0 and 0.3 (for the bed
    cache)."""
    tmp = tmp_path_factory.mktemp("shake")
    out = {}
    specs = {
        "ring_shaken": _params(TINY_2D, tmp, intruder="ring", gamma=0.5, ramp_cycles=0.0),
        "ring_still": _params(TINY_2D, tmp, intruder="ring", gamma=0.0, settle_undamped=0),
        "ring_shaken_tight": _params(TINY_2D, tmp, intruder="ring", gamma=0.5, ramp_cycles=0.0,
                                     verlet_distance=0.05),
        "ring_ramped": _params(TINY_2D, tmp, intruder="ring", gamma=0.5, ramp_cycles=1.0),
        "ring_still_undamped": _params(TINY_2D, tmp, intruder="ring", gamma=0.0),
        "ring_shaken_again": _params(TINY_2D, tmp, intruder="ring", gamma=0.5, ramp_cycles=0.0),
        "ring_shaken_fine_dt": _params(TINY_2D, tmp, intruder="ring", gamma=0.5, ramp_cycles=0.0,
                                       timestep_fraction=0.0625),
        "ring_one_foot": _params(TINY_2D, tmp, intruder="ring", gamma=0.0, right_foot_ratio=0.0),
        "ring_smooth_still": _params(TINY_2D, tmp, intruder="ring", gamma=0.0, intruder_surface="smooth"),
        "ring_smooth_shaken": _params(TINY_2D, tmp, intruder="ring", gamma=0.5, ramp_cycles=0.0,
                                      intruder_surface="smooth"),
        "cyl_first": _params(TINY_3D, tmp, intruder="noring", gamma=0.0),
        "cyl_second": _params(TINY_3D, tmp, intruder="noring", gamma=0.3),
    }
    for name, params in specs.items():  # in order: cyl_second finds cyl_first's bed
        path = tmp / (name + ".h5")
        proc = run_shake(params, path, tmp)
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
        out[name] = (path, params, proc)
    return out


def test_verlet_distance_trades_candidate_pairs_for_collider_runs(runs):
    attrs = {}
    for name in ("ring_shaken", "ring_shaken_tight"):
        with h5py.File(runs[name][0], "r") as h5:
            attrs[name] = dict((k, h5.attrs[k]) for k in layout.RUN_COST_ATTRS)
            assert 0 < attrs[name]["shake_cpu_time"] <= 1.05 * h5.attrs["shake_wall_time"]
    loose, tight = attrs["ring_shaken"], attrs["ring_shaken_tight"]
    assert tight["shake_collider_runs"] > 2 * loose["shake_collider_runs"] > 0
    # candidates per real contact: fewer with the tighter bounds
    assert (tight["interactions"] / tight["real_interactions"]
            < 0.8 * loose["interactions"] / loose["real_interactions"]), (loose, tight)


def test_runs_differing_in_the_shaking_share_the_settled_intruder(runs):
    names = ("ring_shaken", "ring_shaken_tight", "ring_ramped", "ring_still_undamped", "ring_shaken_again",
             "ring_shaken_fine_dt")
    attrs = {}
    for name in names:
        with h5py.File(runs[name][0], "r") as h5:
            attrs[name] = dict(h5.attrs)
    first = attrs["ring_shaken"]
    assert first["settle_reused"] == 0 and first["settle_key"] == parameters.settle_key(
        parameters.normalize(runs["ring_shaken"][1]))
    for name in names[1:]:
        a = attrs[name]
        assert a["settle_reused"] == 1 and a["settle_key"] == first["settle_key"], name
        assert "reusing settled state" in runs[name][2].stdout, name
        # the same start, whatever the shaking, the time step or the Verlet distance
        for key in ("intruder_start_z", "intruder_start_tilt", "settle_time", "intruder_mass"):
            assert a[key] == first[key], (name, key)
    # another settling makes another state
    with h5py.File(runs["ring_still"][0], "r") as h5:
        assert h5.attrs["settle_key"] != first["settle_key"] and h5.attrs["settle_reused"] == 0
    # the time step is the run's from the shaking on
    fine = attrs["ring_shaken_fine_dt"]
    assert fine["dt"] == pytest.approx(0.5 * first["dt"], rel=1e-12)
    assert fine["shake_steps"] == pytest.approx(2 * first["shake_steps"], abs=1)


def test_a_reused_settled_state_gives_the_same_run_bit_for_bit(runs):
    with h5py.File(runs["ring_shaken"][0], "r") as a, h5py.File(runs["ring_shaken_again"][0], "r") as b:
        assert a.attrs["settle_reused"] == 0 and b.attrs["settle_reused"] == 1
        for name in layout.RUN_SERIES:
            assert np.array_equal(a["series"][name][()], b["series"][name][()], equal_nan=True), name


def test_run_file_layout(runs):
    path, params, _ = runs["ring_shaken"]
    assert validate_run_file(str(path)) == []
    with h5py.File(path, "r") as h5:
        for name in layout.RUN_ATTRS:
            assert name in h5.attrs, name
        stored = json.loads(h5.attrs["parameters"])
        assert stored == dict(parameters.normalize(dict(params, out=str(path))))
        assert h5.attrs["run_id"] == parameters.run_id(params)
        assert h5.attrs["yade_version"].startswith("20")
        assert len(h5.attrs["script_sha256"]) == 64
        assert h5.attrs["exit_status"] == 0
        n = h5["series/time"].shape[0]
        # every round(1 / (40 f dt)) steps over 0.3 s (a shorter last interval), plus t = 0
        dt = h5.attrs["dt"]
        every = round(1.0 / (40 * 5.0 * dt))
        assert n == 1 + math.ceil(round(0.3 / dt) / every)
        for name, var in layout.RUN_SERIES.items():
            assert h5["series"][name].shape == (n,)
            assert h5["series"][name].attrs["units"] == var.units
        assert h5["series/time"][0] == 0.0
        assert h5["series/time"][-1] == pytest.approx(0.3, abs=1e-6)
        assert h5["series/depth"][0] == 0.0
        for stage in layout.SNAPSHOTS:
            snap = h5["snapshots"][stage]
            n_particles = snap["radius"].shape[0]
            assert snap["position"].shape == (n_particles, 3)
            assert snap["is_intruder"][()].sum() == h5.attrs["n_intruder_members"]
            assert n_particles == h5.attrs["n_grains"] + h5.attrs["n_intruder_members"]
        assert h5.attrs["n_grains"] == 300
        # the shaken ring moves: the recorded depth is not a constant
        assert np.ptp(h5["series/depth"][()]) > 1e-5


def test_wall_follows_sine(runs):
    path, params, _ = runs["ring_shaken"]
    with h5py.File(path, "r") as h5:
        t = h5["series/time"][()]
        wall = h5["series/wall_x"][()]
        amplitude = h5.attrs["amplitude"]
    assert amplitude == pytest.approx(0.5 * 9.81 / (2 * math.pi * 5.0) ** 2, rel=1e-12)
    expected = amplitude * np.sin(2 * math.pi * 5.0 * t)
    assert np.abs(wall - expected).max() < 0.01 * amplitude


def test_ramp_grows_the_wall_amplitude_from_zero(runs):
    path, params, _ = runs["ring_ramped"]
    with h5py.File(path, "r") as h5:
        t = h5["series/time"][()]
        wall = h5["series/wall_x"][()]
        amplitude = h5.attrs["amplitude"]
    omega = 2 * math.pi * 5.0
    # over the first cycle (0.2 s) the envelope is A t / 0.2 s; full amplitude after
    # (the walls' speed follows a(t) omega cos(omega t), so during the ramp the
    # displacement lags a(t) sin(omega t) by (A / 0.2 s)(1 - cos(omega t)) / omega,
    # at most A / pi, and by nothing from the end of the ramp, a whole cycle)
    envelope = amplitude * np.minimum(1.0, t / 0.2)
    lag = amplitude / 0.2 * (1 - np.cos(omega * np.minimum(t, 0.2))) / omega
    assert np.abs(wall - (envelope * np.sin(omega * t) - lag)).max() < 0.03 * amplitude
    # the walls start at a small fraction of the peak speed A omega, not at it
    start_speed = (wall[1] - wall[0]) / (t[1] - t[0])
    assert 0 < start_speed < 0.1 * amplitude * omega
    # the last half cycle reaches the full amplitude
    assert np.abs(wall[t > 0.2]).max() == pytest.approx(amplitude, rel=0.05)


def test_settled_undamped_the_intruder_does_not_drop_when_the_shaking_starts(runs):
    drops = {}
    for name in ("ring_still", "ring_still_undamped"):
        with h5py.File(runs[name][0], "r") as h5:
            drops[name] = float(np.abs(h5["series/depth"][()]).max())
            settle = float(h5.attrs["settle_time"])
        if name == "ring_still_undamped":
            assert settle > 0.1  # three settling stages of at least 0.05 s each
    assert drops["ring_still_undamped"] < 0.2e-3, drops
    assert drops["ring_still_undamped"] <= drops["ring_still"] + 1e-5, drops


@pytest.mark.parametrize("name", ["ring_still", "ring_smooth_still", "cyl_first"])
def test_gamma_zero_stays_put(runs, name):
    path, params, _ = runs[name]
    params = parameters.normalize(params)
    with h5py.File(path, "r") as h5:
        s = h5["series"]
        moved = np.sqrt((s["center_x"][()] - s["center_x"][0]) ** 2 + (s["center_y"][()] - s["center_y"][0]) ** 2
                        + (s["center_z"][()] - s["center_z"][0]) ** 2)
        tilt_change = np.abs(s["tilt"][()] - s["tilt"][0])
        wall = s["wall_x"][()]
    assert moved.max() < params["grain_diameter"]
    assert tilt_change.max() < 2.0
    assert np.abs(wall).max() == 0.0


def _packing_from_snapshot(h5, record):
    """Packing fraction of the bed at the start of shaking, recomputed from the stored particles.

    Uses the script's measuring layer (stored in the file) but integrates the
    spheres' cross-sections numerically, independently of the script.
    """
    snap = h5["snapshots/initial"]
    grains = snap["is_intruder"][()] == 0
    r = snap["radius"][()][grains]
    z = snap["position"][()][grains, 2]
    z_lo, z_hi = h5.attrs["bed_density_layer_lo"], h5.attrs["bed_density_layer_hi"]
    zz = np.linspace(z_lo, z_hi, 4001)
    dz = zz[1] - zz[0]
    solid = 0.0
    for ri, zi in zip(r, z):
        solid += (np.pi * np.clip(ri ** 2 - (zz - zi) ** 2, 0, None)).sum() * dz
    width = {"3d": record["box_y"], "plane": record["grain_diameter"],
             "quasi2d": record["slab_gap"] * record["grain_diameter"] * (1 + record["grain_spread"])}[record["geometry"]]
    return solid / (record["box_x"] * width * (z_hi - z_lo)), width


@pytest.mark.parametrize("name", ["ring_shaken", "ring_one_foot", "ring_smooth_shaken", "cyl_first"])
def test_isodense_mass(runs, name):
    path, params, _ = runs[name]
    record = parameters.normalize(params)
    with h5py.File(path, "r") as h5:
        phi, width = _packing_from_snapshot(h5, record)
        mass = h5.attrs["intruder_mass"]
        rho = h5.attrs["bed_bulk_density"]
        stored_phi = h5.attrs["bed_packing_fraction"]
    # the bed measured before the intruder was laid on it: it compacts a little since
    assert phi == pytest.approx(stored_phi, rel=0.03)
    assert rho == pytest.approx(stored_phi * record["grain_density"], rel=1e-9)
    assert 0.45 < phi < 0.65  # a loose-to-random packing
    if record["geometry"] == "3d":
        volume = math.pi * (record["intruder_diameter"] / 2) ** 2 * record["intruder_height"]
    else:  # the square plus two feet of whole members (the right one maybe shorter or absent), one slab thick
        d = record["grain_diameter"]
        wide = max(1, round(record["ring_thickness_ratio"] * record["intruder_diameter"] / d))
        left = max(1, round(record["ring_height_ratio"] * record["intruder_height"] / d))
        right = round(record["right_foot_ratio"] * left)
        volume = (record["intruder_diameter"] * record["intruder_height"] + wide * (left + right) * d * d) * width
    assert mass == pytest.approx(rho * volume, rel=0.01)


def test_tilt_read_back_after_known_rotation(tmp_path):
    out = tmp_path / "tilt.json"
    proc = run_yade(os.path.join(REPO, "tests", "yade_checks", "check_tilt.py"), [str(out)])
    assert proc.returncode == 0, proc.stderr[-3000:]
    cases = json.loads(out.read_text())
    assert len(cases) == 23
    for case in cases:
        assert case["tilt"] == pytest.approx(case["angle"], abs=0.1), case
    # the reason the tilt is tracked from the rotation: the clump's local z is not the cylinder axis
    assert any(abs(c.get("local_z_tilt_at_build", 0.0)) > 1.0 for c in cases)


def test_y_wall_friction_factor_sets_the_slab_faces_only(tmp_path):
    out = tmp_path / "walls.json"
    proc = run_yade(os.path.join(REPO, "tests", "yade_checks", "check_walls.py"), [str(out)])
    assert proc.returncode == 0, proc.stderr[-3000:]
    by_factor = json.loads(out.read_text())
    for factor, mu_faces in (("1.0", 0.3), ("0.0", 0.0), ("0.5", 0.15)):
        got = by_factor[factor]
        assert got["wall"]["1"] == pytest.approx([mu_faces, mu_faces]), got  # the two faces normal to y
        assert got["wall"]["0"] == pytest.approx([0.3]) and got["wall"]["2"] == pytest.approx([0.3, 0.3])
        assert got["grain"] == pytest.approx(0.3)
    assert by_factor["1.0"]["materials"] == 1  # the default scene is unchanged: one material


def test_bed_is_reused_and_faster(runs):
    first, _, _ = runs["cyl_first"]
    second, _, proc = runs["cyl_second"]
    with h5py.File(first, "r") as a, h5py.File(second, "r") as b:
        assert a.attrs["bed_reused"] == 0 and a.attrs["deposit_time"] > 0
        assert b.attrs["bed_reused"] == 1 and b.attrs["deposit_time"] == 0
        assert a.attrs["bed_key"] == b.attrs["bed_key"]
        setup_first = a.attrs["wall_time"] - a.attrs["shake_wall_time"]
        setup_second = b.attrs["wall_time"] - b.attrs["shake_wall_time"]
        assert a.attrs["bed_bulk_density"] == b.attrs["bed_bulk_density"]
    assert "reusing deposited bed" in proc.stdout
    assert setup_second < setup_first


BAD_INPUTS = [
    ({"gamma": -0.5}, "gamma", "-0.5"),
    ({"gamma": "strong"}, "gamma", "strong"),
    ({"intruder": "cube"}, "intruder", "cube"),
    ({"box_x": 0.05}, "box_x", "0.05"),  # < 3 intruder widths (0.02 m)
    ({"n_grains": 40}, "n_grains", "40"),  # bed shallower than the intruder
    ({"shaking_power": 3}, "shaking_power", "3"),
    ({"ramp_cycles": 2.0}, "ramp_cycles", "2.0"),  # 0.4 s of ramp in a 0.3 s run
]


@pytest.mark.parametrize("change,name,value", BAD_INPUTS)
def test_bad_input_stops_before_simulating(tmp_path, change, name, value):
    out = tmp_path / "bad.h5"
    proc = run_shake(dict(TINY_2D, **change), out, tmp_path)
    assert proc.returncode == 2
    assert "'%s'" % name in proc.stderr and value in proc.stderr, proc.stderr
    assert "deposited" not in proc.stdout
    assert not out.exists()
    assert os.listdir(tmp_path) == ["bad.h5.json"]


@pytest.mark.parametrize("out", ["/nonexistent-folder/run.h5", "/tmp"])
def test_unwritable_output_path(tmp_path, out):
    proc = run_shake(TINY_2D, out, tmp_path)
    assert proc.returncode == 2
    assert "'out'" in proc.stderr and repr(out) in proc.stderr, proc.stderr


def test_table_line_reads_parameters_and_rejects_unknown_names(tmp_path):
    good = tmp_path / "good.h5"
    keys = ["geometry", "n_grains", "grain_spread", "box_x", "intruder_diameter", "intruder_height", "duration",
            "ramp_cycles", "contact_time"]
    header = " ".join(keys + ["gamma", "intruder", "out", "bed_cache"])
    line = " ".join(repr(TINY_2D[k]) for k in keys) + " 0.0 'noring' '%s' '%s'" % (good, tmp_path / "beds")
    table = tmp_path / "jobs.table"
    table.write_text("%s\n%s\n" % (header, line))
    proc = run_yade(SHAKE, env={"YADE_BATCH": "%s:2" % table})
    assert proc.returncode == 0, proc.stderr[-3000:]
    with h5py.File(good, "r") as h5:
        assert json.loads(h5.attrs["parameters"])["n_grains"] == 300
    unknown = tmp_path / "unknown.table"
    unknown.write_text("foo gamma shaking\n1 0.2 3\n")
    bad = run_yade(SHAKE, env={"YADE_BATCH": "%s:2" % unknown})
    assert bad.returncode == 2
    assert "unknown parameter 'foo'" in bad.stderr and "unknown parameter 'shaking'" in bad.stderr


def test_bare_demo_runs(tmp_path):
    """``yade -n -x yade_scripts/shake.py`` alone: the documented demo (about a minute)."""
    proc = run_yade(SHAKE, cwd=str(tmp_path), env={"HOME": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr[-3000:]
    demo = tmp_path / "sinktilt_demo.h5"
    assert validate_run_file(str(demo)) == []
    with h5py.File(demo, "r") as h5:
        assert h5.attrs["run_id"] == parameters.run_id(parameters.DEMO)


def test_the_smallest_grain_sinks_into_a_rough_base_and_not_into_a_smooth_one(tmp_path):
    # issue 26: a smooth base lets the smallest grain sink at most d/50 between its members
    out = tmp_path / "sink.json"
    proc = run_yade(os.path.join(REPO, "tests", "yade_checks", "check_base_sink.py"), [str(out)])
    assert proc.returncode == 0, proc.stderr[-3000:]
    got = json.loads(out.read_text())
    d_min = got["smooth"]["grain_diameter"]
    assert got["smooth"]["sink"] <= d_min / 50.0
    # on the flat face the grain is held by its contact alone: the sink is the overlap
    assert got["smooth"]["sink"] == pytest.approx(got["smooth"]["overlap"], rel=1e-6)
    # between two 4 mm members a 3.2 mm grain sinks (R + r) - sqrt(R^2 + 2 R r) = 0.61 mm, d_min / 5
    big_r, r = d_min / 2.0, 0.002
    nested = (big_r + r) - ((big_r + r) ** 2 - r * r) ** 0.5
    assert got["rough"]["sink"] == pytest.approx(nested + got["rough"]["overlap"], rel=1e-3)
    assert got["rough"]["sink"] > 5 * d_min / 50.0
    # 3D, the experiment's 44 mm cylinder: the smooth No-ring's base is one polyhedron face, the
    # smooth Ring's foot one block per side; a grain there sinks by its overlap alone, anywhere
    for name in ("smooth3d", "ring3d"):
        assert got[name]["sink"] <= d_min / 50.0, got[name]
        assert got[name]["sinks"] == pytest.approx(got[name]["overlaps"], rel=1e-6), got[name]
    assert got["smooth3d"]["contacts"] == [1, 1, 1]  # one contact wherever it touches the face
    # on the seam between two of the foot's blocks it touches both, flush: half the overlap
    assert got["ring3d"]["contacts"] == [2, 1]
    assert got["ring3d"]["sinks"][0] == pytest.approx(got["ring3d"]["sinks"][1] / 2.0, rel=1e-3)
    # in the hollow between four 4 mm members of the rough base, (R + r) - sqrt((R + r)^2 - 2 r^2) = 1.37 mm
    nested = (big_r + r) - ((big_r + r) ** 2 - 2 * r * r) ** 0.5
    assert got["rough3d"]["contacts"] == [1, 4]
    assert got["rough3d"]["sinks"][1] == pytest.approx(nested + got["rough3d"]["overlaps"][1], rel=1e-3)


def test_a_smooth_intruder_is_three_boxes_on_the_same_bed(runs):
    """The smooth Ring: a box and two feet, not particles of the snapshot, settled on the rough one's bed."""
    with h5py.File(runs["ring_smooth_shaken"][0], "r") as smooth, h5py.File(runs["ring_shaken"][0], "r") as rough:
        assert smooth.attrs["n_intruder_members"] == 3
        assert rough.attrs["n_intruder_members"] > 3
        assert smooth.attrs["bed_key"] == rough.attrs["bed_key"]
        assert smooth.attrs["settle_key"] != rough.attrs["settle_key"]
        assert smooth.attrs["intruder_mass"] == pytest.approx(rough.attrs["intruder_mass"], rel=1e-12)
        assert smooth["snapshots/initial/is_intruder"][()].sum() == 0  # boxes have no radius to store
        assert smooth["series/intruder_contacts"][()].max() > 0  # the grains touch it
        # settled on the bed, not in it or above it: its lowest point within a grain of the local surface
        d = runs["ring_smooth_shaken"][1]["grain_diameter"]
        assert -0.5 * d < smooth["series/immersion"][0] < d


def test_intruder_friction_sets_the_intruders_contacts_only(tmp_path):
    # issue 26: the intruder-grain friction on its own, above or below the grains' 0.3
    out = tmp_path / "friction.json"
    proc = run_yade(os.path.join(REPO, "tests", "yade_checks", "check_intruder_friction.py"), [str(out)])
    assert proc.returncode == 0, proc.stderr[-3000:]
    by_value = json.loads(out.read_text())
    for value, mu_intruder in (("-1.0", 0.3), ("0.1", 0.1), ("0.5", 0.5)):
        got = by_value[value]
        assert got["intruder"] == pytest.approx([mu_intruder]), got
        assert got["grain"] == pytest.approx([0.3]) and got["wall"] == pytest.approx([0.3]), got
    assert by_value["-1.0"]["materials"] == 1  # the default scene is unchanged: one material


def test_a_slow_drag_measures_the_base_friction(tmp_path):
    # issue 26: the bed-base friction, a settled No-ring dragged over the tiny bed at rest
    results = {}
    for surface in ("rough", "smooth"):
        params = tmp_path / ("%s.json" % surface)
        params.write_text(json.dumps(dict(TINY_2D, intruder="noring", intruder_surface=surface,
                                          bed_cache=str(tmp_path / "beds"))))
        out = tmp_path / ("drag-%s.json" % surface)
        proc = run_yade(os.path.join(REPO, "yade_scripts", "drag.py"),
                        ["--params", str(params), "--out", str(out), "--distance", "0.004"])
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        results[surface] = json.loads(out.read_text())
    for got in results.values():
        assert got["series"]["x"][-1] == pytest.approx(0.004, rel=0.02)  # driven the whole distance
        assert got["mean_force_z_over_weight"] == pytest.approx(1.0, abs=0.1)  # the bed carries its weight
        assert 0.0 < got["mu_b"] < 1.0
    assert results["rough"]["bed_key"] == results["smooth"]["bed_key"]  # one bed, two bases
    proc = run_yade(os.path.join(REPO, "yade_scripts", "drag.py"), ["--params", str(tmp_path / "rough.json")])
    assert proc.returncode == 2 and "--out" in proc.stderr


def test_a_long_phase_to_rest_says_how_far_it_is_and_the_physics_does_not_notice(tmp_path):
    """With a progress line every chunk (SINKTILT_PROGRESS_SECONDS=0) the deposit and the settling say their
    simulated time and how far each rest criterion is; the run's series are those of the run without them,
    bit for bit (each run deposits its own bed)."""
    series = {}
    for name, env in (("quiet", None), ("talking", {"SINKTILT_PROGRESS_SECONDS": "0"})):
        params = dict(TINY_2D, bed_cache=str(tmp_path / name / "beds"), intruder="noring", gamma=0.3,
                      ramp_cycles=0.0)
        os.makedirs(str(tmp_path / name))
        path = tmp_path / name / "run.h5"
        proc = run_shake(params, path, tmp_path / name, env=env)
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
        lines = [line for line in proc.stdout.splitlines() if "unbalanced force" in line]
        if env is None:
            assert not lines  # the default interval (60 s of wall time) is longer than a tiny bed's deposit
        else:
            deposit = [line for line in lines if line.startswith("shake.py: bed deposition: ")]
            settle = [line for line in lines if line.startswith("shake.py: intruder settling (upright): ")]
            assert deposit and settle, lines[:5]
            assert "s simulated (at most" in deposit[0] and "(at rest below" in deposit[0]
            assert "the intruder's fastest point" in settle[0] and "the intruder's" not in deposit[0]
        with h5py.File(path, "r") as h5:
            series[name] = dict((k, h5["series"][k][()]) for k in h5["series"])
    for key, values in series["quiet"].items():
        assert np.array_equal(values, series["talking"][key], equal_nan=True), key
