"""The smooth 3D intruder (convex YADE polyhedra), run for real: its body, its contacts, tiny shaken runs.

Issue 26 asks for a smooth intruder in 3D as in the plane: exact flat
faces on which the smallest grain sinks by its contact overlap only (the
measurement is tests/yade_checks/check_base_sink.py, in test_shake.py), the
rough intruder's isodense mass, centre and inertia, contacts of the grains'
stiffness, restitution and friction, and runs that validate.
"""

import json
import os

import h5py
import numpy as np
import pytest

from results_schema import parameters
from results_schema.run_file import validate_run_file
from tests.tiny_beds import TINY_3D
from tests.yade_run import REPO, run_shake, run_yade

CHECK = os.path.join(REPO, "tests", "yade_checks", "check_smooth3d.py")
#: tolerances of the issue: restitution within 3 %, contact time within 5 % (test_startup_and_contacts.py)
E_TOL, TC_TOL = 0.03, 0.05


@pytest.fixture(scope="module")
def checked(tmp_path_factory):
    out = tmp_path_factory.mktemp("smooth3d") / "smooth3d.json"
    proc = run_yade(CHECK, [str(out)])
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    return json.loads(out.read_text())


def test_the_body_is_the_isodense_envelope_and_survives_a_save(checked):
    for body in checked["bodies"]:
        assert body["n_members"] == body["polyhedra"] == (1 if body["intruder"] == "noring" else 1 + body["sides"])
        # the prism, plus six point masses and eight trackers that are not members
        assert body["n_clump_members"] == body["n_members"] + 14
        assert body["mass"] == pytest.approx(body["target_mass"], rel=1e-12)
        assert body["com_offset"] < 1e-15  # YADE's centre of mass is the envelope's
        assert body["inertia_offdiag"] < 1e-12  # and its principal axes the envelope's
        assert body["lowest_point"] == pytest.approx(body["expected_lowest_point"], abs=1e-15)
        assert body["tilt"] == pytest.approx(body["tilt_built"], abs=1e-9)
        # the settled-state cache: a saved and loaded scene has the same body
        assert body["loaded_lowest_point"] == body["lowest_point"]
        assert body["loaded_x_extent"] == body["x_extent"]
        assert body["loaded_vertex_shift"] < 1e-15


def test_yade_turns_a_members_inertia_the_wrong_way(checked):
    """Why the mass rides on point masses: a clump's axes from a turned massive member come out turned back."""
    got = checked["member_inertia"]
    assert got["principal_axis_tilt"] == pytest.approx(-got["turned_by"], abs=1e-9)


def test_a_grain_on_the_rim_has_one_contact(checked):
    # two YADE Facets meeting at the edge would each make one: a doubled stiffness on every edge
    assert checked["rim"] == {"polyhedron": 1, "facets": 2}


def test_a_turning_corner_meets_a_waiting_grain_at_once(checked):
    got = checked["turning"]
    per_step = got["overlap_per_step"]
    # the project's engines see the contact within a step's motion of the corner
    assert all(o is not None and 0 < o <= per_step for o in got["project"]), got
    # the controls: YADE's per-body sweep sees it tens of steps late, and without the
    # trackers the collider never runs again: the corner goes through the grain
    assert max(got["default sweep"]) > 10 * per_step, got
    assert got["no trackers"] == [None] * len(got["angles"]), got


def test_contacts_have_the_reduced_mass_and_the_intruders_friction(checked):
    for key, friction in (("default", 0.3), ("intruder_friction_0.5", 0.5)):
        got = checked["contact"][key]
        assert got["kn"] == pytest.approx(got["expected_kn"], rel=1e-9), got
        assert got["friction"] == pytest.approx(friction, rel=1e-12), got
        assert got["normal"] == pytest.approx([0.0, 0.0, -1.0], abs=1e-12), got


def test_a_grain_hitting_the_top_face_restitutes_as_stated(checked):
    got = checked["collision"]
    e, tc = got["restitution_parameter"], got["contact_time_parameter"]
    assert np.mean(got["restitution"]) == pytest.approx(e, rel=E_TOL), got
    assert np.mean(got["contact_time"]) == pytest.approx(tc, rel=TC_TOL), got
    assert np.ptp(got["restitution"]) < 0.1 * e, got


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The tiny 3D bed shaken at Gamma = 0.3 for 0.2 s: the rough No-ring, the smooth No-ring and Ring."""
    tmp = tmp_path_factory.mktemp("shake3d")
    out = {}
    for name, extra in (("rough", {"intruder": "noring"}),
                        ("smooth", {"intruder": "noring", "intruder_surface": "smooth"}),
                        ("smooth_ring", {"intruder": "ring", "intruder_surface": "smooth"})):
        params = dict(TINY_3D, gamma=0.3, bed_cache=str(tmp / "beds"), **extra)
        path = tmp / (name + ".h5")
        proc = run_shake(params, path, tmp)
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
        out[name] = (path, params)
    return out


def test_smooth_3d_runs_validate_and_sit_on_the_bed(runs):
    with h5py.File(runs["rough"][0], "r") as h5:
        rough = dict(h5.attrs)
    d = parameters.DEFAULTS["grain_diameter"]
    for name in ("smooth", "smooth_ring"):
        path, params = runs[name]
        assert validate_run_file(str(path)) == []
        with h5py.File(path, "r") as h5:
            a = h5.attrs
            assert a["bed_key"] == rough["bed_key"] and a["settle_key"] != rough["settle_key"]
            # the same isodense mass as the rough No-ring (the Ring's foot adds its own volume)
            if name == "smooth":
                assert a["intruder_mass"] == pytest.approx(rough["intruder_mass"], rel=1e-12)
                assert a["n_intruder_members"] == 1
            assert abs(a["intruder_com_offset_z"]) < 1e-15
            assert h5["snapshots/initial/is_intruder"][()].sum() == 0  # polyhedra are not spheres
            series = h5["series"]
            assert series["intruder_contacts"][()].min() > 0  # the grains carry it all along
            # on the bed, not in it or above it, and not through the floor
            assert np.all(series["immersion"][()] > -0.5 * d) and np.all(series["immersion"][()] < d)
            assert np.all(series["base_z"][()] > 2 * d)
