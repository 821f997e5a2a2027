"""The bed periodic along y (issue 26), run for real on a tiny bed: deposited, settled, shaken.

One YADE process (tests/yade_checks/check_periodic_y.py) runs a tiny bed
with a No-ring through simulation.run, as shake.py does: deposited, saved
and loaded back from the bed cache, the intruder settled, saved and loaded
back, then shaken briefly; it writes the run file, and reads the scene
itself at every record.
"""

import json
import os

import h5py
import numpy as np
import pytest

from results_schema import parameters
from results_schema.run_file import validate_run_file
from tests.yade_run import REPO, run_yade

#: 300 grains in a 40 x 25 mm cell, a 10 mm No-ring of member spheres (the periodic bed has no smooth one:
#: parameters.WHY_NOT_SMOOTH), 1 ms contacts, shaken at Gamma 0.6 for 0.3 s (a one-cycle ramp)
TINY_PERIODIC = {
    "geometry": parameters.PERIODIC_Y, "intruder_surface": "rough", "n_grains": 300, "box_x": 0.04, "box_y": 0.025,
    "intruder_diameter": 0.01, "intruder_height": 0.01, "duration": 0.3, "contact_time": 0.001,
    "ramp_cycles": 1.0, "gamma": 0.6,
}


@pytest.fixture(scope="module")
def periodic(tmp_path_factory):
    """The run file and the check script's reading of the scene at every record."""
    tmp = tmp_path_factory.mktemp("periodic_y")
    params = dict(TINY_PERIODIC, bed_cache=str(tmp / "beds"))
    params_path, path, out = tmp / "params.json", tmp / "run.h5", tmp / "read.json"
    params_path.write_text(json.dumps(params))
    check = run_yade(os.path.join(REPO, "tests", "yade_checks", "check_periodic_y.py"),
                     [str(params_path), str(path), str(out)])
    assert check.returncode == 0, check.stdout[-3000:] + check.stderr[-3000:]
    return path, params, json.loads(out.read_text())


def test_the_run_file_validates_and_keeps_the_grains_in_the_cell(periodic):
    path, params, _ = periodic
    assert validate_run_file(str(path), expected_run_id=parameters.run_id(params)) == []
    with h5py.File(path, "r") as h5:
        assert json.loads(h5.attrs["parameters"])["geometry"] == parameters.PERIODIC_Y
        assert h5.attrs["n_grains"] == params["n_grains"]
        assert h5.attrs["bed_packing_fraction"] > 0.5  # a real bed was deposited
        y = h5["series/center_y"][()]
        assert np.all((y >= 0) & (y < params["box_y"]))  # the intruder's centre in the cell
        for stage in ("initial", "final"):
            snap = h5["snapshots"][stage]
            pos, member = snap["position"][()], snap["is_intruder"][()] == 1
            grains = pos[~member]
            # every grain's y wrapped into the cell; the intruder drawn whole, its members about its centre
            assert np.all((grains[:, 1] >= 0) & (grains[:, 1] < params["box_y"]))
            assert np.ptp(pos[member, 1]) < params["intruder_diameter"]


def test_the_cell_is_periodic_along_y_only(periodic):
    _, params, read = periodic
    assert read["periodic"] and read["walls"] == 3  # the floor and the two x walls
    assert read["cell_size"][1] == pytest.approx(params["box_y"])
    assert read["cell_size"][0] >= params["box_x"] + 4 * parameters.PERIODIC_FLOOR_OVERHANG
    rows = read["rows"]
    assert len(rows) > 10
    for row in rows:
        assert row["contacts_across_y"] > 0  # grains meet across the y boundary ...
        assert row["contacts_across_xz"] == 0  # ... and never across x or z


def test_grains_never_leave_the_box_along_x_and_wrap_along_y(periodic):
    _, params, read = periodic
    rows = read["rows"]
    for row in rows:
        # relative to the moving walls: between them at every record
        assert 0.0 < row["x_min"] and row["x_max"] < params["box_x"], row
        assert 0.0 <= row["snapshot_y_min"] and row["snapshot_y_max"] < params["box_y"], row
    # YADE does not wrap positions: some grain has crossed the boundary, the snapshots wrapped it back
    assert min(r["y_raw_min"] for r in rows) < 0.0 or max(r["y_raw_max"] for r in rows) >= params["box_y"]


def test_a_reloaded_bed_keeps_every_floor_contact_and_the_intruder(periodic):
    _, _, read = periodic
    # the run went on from the bed and the settled state it saved and loaded back, with a new collider each
    # time: that collider's first sort found every grain lying on the floor
    assert os.path.exists(read["bed_cache"]) and os.path.exists(read["settled_cache"])
    assert read["clumps"] == 1 and read["intruder_members"] > 10
    for row in read["rows"]:
        assert row["floor_overlaps_without_contact"] == 0, row
        assert row["floor_contacts"] > 10 and row["intruder_contacts"] > 0, row


def test_the_archived_bare_bed_periodic_along_y_slides_before_the_walled_box():
    """validation/periodic-y-bare-bed still says what docs/validation.md (section 7d) says (reads the archive)."""
    import sys
    sys.path.insert(0, os.path.join(REPO, "validation"))
    import periodic_y_slip
    data, _ = periodic_y_slip.curves()
    walled, periodic = data["3d"], data[parameters.PERIODIC_Y]
    assert walled["gamma_slide"] == pytest.approx(1.2) and periodic["gamma_slide"] == pytest.approx(1.0)
    assert np.all(periodic["ratio"][2:] > walled["ratio"][2:])  # more slip at every Gamma from 0.2 on
    with open(os.path.join(REPO, "docs", "validation.md"), encoding="utf-8") as f:
        docs = f.read()
    for c in (walled, periodic):
        assert "Γ ≈ %.2f |" % c["crossing"] in docs
        assert " | ".join("%.3f" % r for g, r in zip(c["gamma"], c["ratio"]) if g >= 0.2 and g != 0.25
                          and g != 0.3) in docs
    assert "%.3f against %.3f" % (periodic["packing"], walled["packing"]) in docs


def test_a_grain_across_the_boundary_meets_member_spheres_but_not_polyhedra(tmp_path):
    """Why the periodic bed refuses a smooth intruder (parameters.WHY_NOT_SMOOTH): YADE's sphere-polyhedron
    contact ignores the shift of the periodic cell.  If a YADE mends that, this fails: lift the refusal then."""
    out = tmp_path / "across.json"
    check = run_yade(os.path.join(REPO, "tests", "yade_checks", "check_periodic_polyhedron.py"), [str(out)])
    assert check.returncode == 0, check.stdout[-3000:] + check.stderr[-3000:]
    found = json.loads(out.read_text())
    for surface in ("rough", "smooth"):
        assert found[surface]["inside"]["contacts"] == 1 and found[surface]["inside"]["overlap"] > 0
    assert found["rough"]["one_period_on"] == found["rough"]["inside"]  # a sphere pair adds the shift
    assert found["smooth"]["one_period_on"]["contacts"] == 0  # a sphere-polyhedron pair does not
    with pytest.raises(parameters.ParameterError, match="ignores the periodic cell's shift"):
        parameters.normalize({"geometry": parameters.PERIODIC_Y, "intruder_surface": "smooth"})
