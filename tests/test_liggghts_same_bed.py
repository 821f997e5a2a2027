"""bench/liggghts_same_bed.py writes LIGGGHTS the contact law, time step and shaking YADE runs (no timing here).

Neither YADE nor LIGGGHTS is started: the benchmark's mapping is pure
Python, and these check the text it hands LIGGGHTS against the project's
parameters.  The speed itself is measured by the benchmark, in one run
(docs/performance.md section 14).
"""

import importlib.util
import math
import os
import re
import sys

import pytest

from results_schema import parameters

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(REPO, "bench", "liggghts_same_bed.py")


@pytest.fixture(scope="module")
def bench():
    saved = list(sys.path)
    spec = importlib.util.spec_from_file_location("liggghts_same_bed", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    finally:
        sys.path[:] = saved  # the script puts yade_scripts on the path for contact_law
    return module


@pytest.fixture(scope="module")
def record():
    return parameters.normalize({"geometry": "3d", "intruder": "none", "n_grains": 8000, "box_x": 0.112,
                                 "box_y": 0.08, "gamma": 0.6, "verlet_distance": 0.1, "ramp_cycles": 0.0})


def test_the_constants_are_yades_and_give_the_stated_collision(bench, record):
    c = bench.yade_contact_constants(record)
    # read off YADE 2023.02a's own interactions of scene.viscel_material (same_bed_yade.py export checks them
    # at every run to 1e-6)
    assert c["kn_per_mass"] == pytest.approx(1.17965e8, rel=1e-5)
    assert c["cn_per_mass"] == pytest.approx(5545.18, rel=1e-5)
    assert c["ks_per_mass"] == pytest.approx(3.30417e7, rel=1e-5)
    assert c["cs_per_mass"] == pytest.approx(1323.98, rel=1e-5)
    e, tc = bench.clipped_collision_of(c["kn_per_mass"], c["cn_per_mass"])
    assert e == pytest.approx(record["restitution"], rel=1e-9)
    assert tc == pytest.approx(record["contact_time"], rel=1e-9)


def _grains(record, n=400):
    """Grains of every size over the stated range, with the masses YADE gives them."""
    d, s = record["grain_diameter"], record["grain_spread"]
    radii = [0.5 * d * (1.0 - s + 2.0 * s * (k + 0.5) / n) for k in range(n)]
    masses = [record["grain_density"] * 4.0 / 3.0 * math.pi * r ** 3 for r in radii]
    return radii, masses


def _matrix(text, name):
    m = re.search(r"^fix m_%s all property/global %s peratomtypepair (\d+) (.*)$" % (name, name), text, re.M)
    n = int(m.group(1))
    values = [float(v) for v in m.group(2).split()]
    assert len(values) == n * n
    return [values[i * n:(i + 1) * n] for i in range(n)]


@pytest.mark.parametrize("variant", ["liggghts", "liggghts-unsorted", "liggghts-primitive"])
def test_the_input_carries_yades_kn_damping_dt_skin_and_shaking(bench, record, variant):
    n_types = 10
    radii, masses = _grains(record)
    types, classes = bench.size_classes(radii, masses, n_types, record)
    constants = bench.yade_contact_constants(record)
    matrices = bench.liggghts_matrices(constants, classes, n_types)
    dt = record["timestep_fraction"] * record["contact_time"]
    skin = 2.0 * record["verlet_distance"] * 0.5 * record["grain_diameter"] * (1.0 - record["grain_spread"])
    text = bench.liggghts_input(record, matrices, n_types, 100, 200, variant, dt, skin)

    assert re.search(r"^timestep (\S+)$", text, re.M).group(1) == "%.10g" % dt
    assert float(re.search(r"^neighbor (\S+) bin$", text, re.M).group(1)) == pytest.approx(skin, rel=1e-9)
    assert "pair_style gran model hooke/stiffness tangential history limitForce on tangential_damping on " \
           "absolute_damping off" in text
    kn, kt = _matrix(text, "kn"), _matrix(text, "kt")
    gn, gt, mu = _matrix(text, "gamman"), _matrix(text, "gammat"), _matrix(text, "coefficientFriction")
    wall = n_types  # 0-based index of the wall type
    for i in range(n_types):
        mi = classes[i + 1]["mean"]
        for j in range(n_types):
            mj = classes[j + 1]["mean"]
            mr = mi * mj / (mi + mj)
            assert kn[i][j] == pytest.approx(constants["kn_per_mass"] * mr, rel=1e-9)
            assert kt[i][j] == pytest.approx(constants["ks_per_mass"] * mr, rel=1e-9)
        # a wall's reduced mass is the grain's (YADE's walls have an "infinite" mass)
        assert kn[i][wall] == kn[wall][i] == pytest.approx(constants["kn_per_mass"] * mi, rel=1e-9)
    for row in gn:
        assert row == pytest.approx([constants["cn_per_mass"]] * (n_types + 1), rel=1e-9)
    for row in gt:
        assert row == pytest.approx([constants["cs_per_mass"]] * (n_types + 1), rel=1e-9)
    assert all(v == record["friction"] for row in mu for v in row)

    amplitude = parameters.shaking_amplitude(record["gamma"], record["freq"], record["gravity"])
    if variant == "liggghts-primitive":
        omega = 2.0 * math.pi * record["freq"]
        gx = re.search(r"^variable gx equal (\S+)\*sin\((\S+)\*step\)$", text, re.M)
        assert float(gx.group(1)) == pytest.approx(record["gamma"] * record["gravity"], rel=1e-9)
        assert float(gx.group(2)) == pytest.approx(omega * dt, rel=1e-9)
        assert len(re.findall(r"^fix wall\d all wall/gran .* primitive type 11 ", text, re.M)) == 5
        v = re.search(r"^velocity all set (\S+) 0.0 0.0 units box$", text, re.M)
        assert float(v.group(1)) == pytest.approx(-amplitude * omega, rel=1e-9)
    else:
        wiggle = re.search(r"^fix shake all move/mesh mesh box wiggle amplitude (\S+) 0.0 0.0 period (\S+)$",
                           text, re.M)
        assert float(wiggle.group(1)) == pytest.approx(amplitude, rel=1e-9)
        assert float(wiggle.group(2)) == pytest.approx(1.0 / record["freq"], rel=1e-9)
    assert ("atom_modify map array sort 0 0.0" in text) == (variant == "liggghts-unsorted")


def test_ten_classes_keep_every_pair_within_four_percent(bench, record):
    radii, masses = _grains(record)
    _, classes = bench.size_classes(radii, masses, 10, record)
    spread = bench.binning_error(bench.yade_contact_constants(record), classes, record)
    assert 0.96 * record["contact_time"] < spread["tc_min"] <= spread["tc_max"] < 1.04 * record["contact_time"]
    assert 0.96 * record["restitution"] < spread["e_min"] <= spread["e_max"] < 1.04 * record["restitution"]


def test_without_liggghts_it_says_how_to_install_it_and_fails(bench, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path))
    assert bench.find_liggghts() is None
    assert bench.main([]) == bench.EXIT_UNAVAILABLE == os.EX_UNAVAILABLE
    assert "apt-get install -y liggghts" in capsys.readouterr().err


def test_the_cpu_marks_and_the_log_are_read(bench, tmp_path):
    stat = tmp_path / "stat"
    ticks = os.sysconf("SC_CLK_TCK")
    stat.write_text("4242 (lig ggh) ts) S 1 2 3 4 5 6 7 8 9 10 %d %d 0 0 20 0 3\n" % (3 * ticks, ticks))
    assert bench.proc_cpu(str(stat)) == (4242, 4.0)
    log = """Loop time of 0.1 on 1 procs for 10 steps with 3 atoms
    Step    Atoms            kin           csum            zcm           vcmx
      20        3  0.5 8 0.01 0.2
Loop time of 0.224885 on 1 procs for 200 steps with 3 atoms, finish time x

Pair  time (%) = 0.115814 (51.4991)
Neigh time (%) = 0.0613397 (27.276)
Modfy time (%) = 0.0463215 (20.5979)
Fix walls wall/gran time (%) = 0.00985953 (4.38426)
Fix integrate nve/sphere time (%) = 0.0197251 (8.7712)
Total # of neighbors = 6199
Neighbor list builds = 11
Dangerous builds = 0
"""
    out = bench.parse_liggghts(log)
    assert out["wall"] == pytest.approx(0.224885)
    assert out["breakdown"]["Pair"] == pytest.approx(0.514991)
    assert out["fixes"] == pytest.approx({"wall/gran": 0.0438426, "nve/sphere": 0.087712})
    assert (out["neighbors"], out["neighbor_builds"], out["contacts"]) == (6199, 11, 4.0)
