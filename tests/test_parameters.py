"""The parameter table: defaults pinned, ids stable, every problem named."""

import pytest

from results_schema import parameters as P


def test_defaults_are_pinned():
    # If this fails you changed or added a default.  Changed one: bump
    # PARAMETERS_VERSION (old runs used the old physics under the same names)
    # and update the pin.  Only added a parameter whose default keeps the old
    # behaviour: update the pin; run ids do not change.
    assert P.defaults_fingerprint() == "d52383be4ebdb3a1"
    assert P.PARAMETERS_VERSION == 2


def test_id_hashes_only_what_differs_from_the_defaults():
    assert P.canonical_json(P.normalize({"gamma": 0.5, "seed": 2})) == '{"parameters_version":2,"seed":2}'
    assert P.run_id({"gamma": 0.5}) == P.run_id({})  # 0.5 is the default
    assert P.run_id({"gamma": 0.6}) != P.run_id({})


def test_paths_and_caches_are_not_in_the_id():
    assert P.run_id({"out": "x.h5", "bed_cache": "none", "vtk_dir": "v", "snapshots": False}) == P.run_id({})


def test_bed_key_ignores_shaking_and_intruder():
    a = P.normalize({"gamma": 0.1, "intruder": "ring", "duration": 3.0})
    b = P.normalize({"gamma": 1.2, "intruder": "noring"})
    assert P.bed_key(a) == P.bed_key(b)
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


def test_amplitude():
    assert P.shaking_amplitude(1.0, 5.0) == pytest.approx(9.94e-3, rel=1e-3)
