"""The parameter table: defaults pinned, ids stable, every problem named."""

import pytest

from results_schema import parameters as P


def test_defaults_are_pinned():
    # If this fails you changed or added a default.  Changed one: bump
    # PARAMETERS_VERSION (old runs used the old physics under the same names)
    # and update the pin.  Only added a parameter whose default keeps the old
    # behaviour: update the pin; run ids do not change.
    assert P.defaults_fingerprint() == "30465e6846e78868"  # model 4: intruder_surface 'smooth'
    assert P.PARAMETERS_VERSION == 4


def test_id_hashes_only_what_differs_from_the_defaults():
    assert P.canonical_json(P.normalize({"gamma": 0.5, "seed": 2})) == '{"parameters_version":4,"seed":2}'
    assert P.run_id({"gamma": 0.5}) == P.run_id({})  # 0.5 is the default
    assert P.run_id({"gamma": 0.6}) != P.run_id({})


def test_paths_and_caches_are_not_in_the_id():
    assert P.run_id({"out": "x.h5", "bed_cache": "none", "vtk_dir": "v", "snapshots": False}) == P.run_id({})


def test_bed_key_ignores_shaking_and_intruder():
    a = P.normalize({"gamma": 0.1, "intruder": "ring", "duration": 3.0})
    b = P.normalize({"gamma": 1.2, "intruder": "noring"})
    assert P.bed_key(a) == P.bed_key(b)
    # the time step and the Verlet distance start with the shaking: not in the bed
    assert P.bed_key(P.normalize({"timestep_fraction": 0.05, "verlet_distance": 0.2})) == P.bed_key(b)


def test_settle_key_is_the_bed_and_the_intruder_not_the_shaking():
    a = P.normalize({"gamma": 0.1, "duration": 3.0, "timestep_fraction": 0.05, "ramp_cycles": 2})
    b = P.normalize({"gamma": 1.2})
    assert P.settle_key(a) == P.settle_key(b) != ""
    for change in ({"intruder": "ring"}, {"seed": 2}, {"density_ratio": 2.0}, {"settle_undamped": 0}):
        assert P.settle_key(P.normalize(change)) != P.settle_key(b), change
    assert P.settle_key(P.normalize({"intruder": "none"})) == ""
    assert P.bed_key(P.normalize({"seed": 2})) != P.bed_key(b)


def test_every_problem_is_reported_at_once():
    with pytest.raises(P.ParameterError) as err:
        P.normalize({"gamma": "x", "intruder": "cube", "colour": 3, "seed": -1}, where="my.json")
    text = str(err.value)
    assert text.startswith("my.json: ")
    assert len(err.value.problems) == 4
    for word in ("'gamma'", "'intruder'", "'colour'", "'seed'"):
        assert word in text


def test_consistency_checks_name_the_parameter():
    with pytest.raises(P.ParameterError) as err:
        P.normalize({"box_x": 0.04})
    assert "'box_x'" in str(err.value) and "3 intruder widths" in str(err.value)


def test_the_bed_periodic_along_y_is_the_3d_box_without_its_y_walls():
    walled = P.normalize({})
    periodic = P.normalize({"geometry": P.PERIODIC_Y, "intruder_surface": "rough"})
    assert P.GEOMETRIES == ("3d", P.PERIODIC_Y, "quasi2d", "plane")
    assert P.PERIODIC_Y in P.THREE_D_GEOMETRIES and P.PERIODIC_Y not in P.TWO_D_GEOMETRIES
    assert P.estimated_bed_height(periodic) == P.estimated_bed_height(walled)
    # a bed of its own, and a run id of its own; the walled box's ids are unchanged by the new value
    assert P.bed_key(periodic) != P.bed_key(walled)
    rough = {"intruder_surface": "rough"}
    assert P.run_id(dict(rough, geometry=P.PERIODIC_Y)) != P.run_id(rough) == P.run_id(dict(rough, geometry="3d"))


@pytest.mark.parametrize("change, name, words, walled_ok", [
    ({"y_wall_friction_factor": 0.5}, "y_wall_friction_factor", "no walls normal to y", True),
    ({"box_y": 0.012, "intruder": "none"}, "box_y", "twice a grain's collision bounds", True),
    ({"box_y": 0.018}, "box_y", "wider than the intruder plus two grains", False),  # as in the box
    ({"gamma": 20.0, "freq": 1.0, "ramp_cycles": 0.0}, "gamma", "off the periodic cell's floor", True),
])
def test_the_bed_periodic_along_y_rejects_what_its_cell_cannot_hold(change, name, words, walled_ok):
    with pytest.raises(P.ParameterError) as err:
        P.normalize(dict(change, geometry=P.PERIODIC_Y, intruder_surface="rough"))
    assert len(err.value.problems) == 1 and "'%s'" % name in str(err.value) and words in str(err.value)
    if walled_ok:
        P.normalize(dict(change, geometry="3d", intruder_surface="rough"))


def test_amplitude():
    assert P.shaking_amplitude(1.0, 5.0) == pytest.approx(9.94e-3, rel=1e-3)


def test_intruder_friction_is_a_friction_or_the_contacts_own():
    assert P.normalize({"intruder_friction": 0.5})["intruder_friction"] == 0.5
    assert P.run_id({"intruder_friction": -1}) == P.run_id({})  # the default: the contact friction
    with pytest.raises(P.ParameterError, match="intruder_friction"):
        P.normalize({"intruder_friction": -0.2})
    with pytest.raises(P.ParameterError, match="intruder_friction"):
        P.normalize({"intruder_friction": -3})
