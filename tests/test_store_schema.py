"""Collection into study.nc and its validation, on run files written with h5py.

These run files follow results_schema.layout but come from
``tests/conftest.py:write_fake_run`` (straight-line series, so the common
time grid has exact answers); the real YADE runs are in
test_orchestrator_e2e.py.
"""

import json
import os

import h5py
import netCDF4
import numpy as np
import pytest
import xarray as xr

from orchestrator.collect import collect
from orchestrator.journal import Journal
from orchestrator.store import Store
from orchestrator.sweep_spec import load_sweep_file
from results_schema import layout
from results_schema.parameters import shaking_amplitude
from results_schema.tilt import fold_intruder_tilt
from results_schema.validate import declarations, validate

from .tiny_beds import base_toml, smoke_base

BASE = base_toml(seed=None)


def make_sweep(tmp_path, product, name="s"):
    path = tmp_path / (name + ".toml")
    path.write_text(BASE + "\n[product]\n" + product)
    return load_sweep_file(str(path))


def fake_store(tmp_path, fake_run, sweep, skip=(), intervals=None, durations=None):
    store = Store(str(tmp_path / "store"))
    store.ensure_dirs()
    ids = {}
    for i, record in enumerate(sweep.records):
        if i in skip:
            continue
        kw = {}
        if intervals:
            kw["record_interval"] = intervals[i]
        if durations:
            kw["duration"] = durations[i]
        rid, _ = fake_run(store.runs_dir, dict(record.params), depth_rate=0.01 * (i + 1), **kw)
        assert rid == record.run_id
        ids[i] = rid
    return store, ids


def test_collect_labels_statuses_and_units(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'intruder = ["noring", "ring"]\ngamma = [0.2, 0.6]\nseed = [1, 2]\n')
    assert len(sweep.records) == 8
    # run 3 never ran; run 5 failed (journal says so)
    store, ids = fake_store(tmp_path, fake_run, sweep, skip=(3, 5))
    failed_id = sweep.records[5].run_id
    Journal(store.journal_path).write("end", run_id=failed_id, outcome="failed", exit_status=3,
                                      message="exit status 3", log="x.log", log_tail=["boom"])
    path = collect(store, sweep, say=lambda s: None)
    with xr.open_dataset(path) as ds:
        assert validate(ds) == []
        assert list(ds["depth"].dims) == ["intruder", "gamma", "seed", "time"]
        assert list(ds["intruder"].values) == ["noring", "ring"]
        assert np.allclose(ds["gamma"], [0.2, 0.6]) and list(ds["seed"].values) == [1, 2]
        for name in ds.variables:
            # a quantity has units; text has none (CF 1.8 section 3.1)
            text = ds[name].dtype.kind in "OUS"
            assert ("units" in ds[name].attrs) != text and ds[name].attrs.get("long_name"), name
        assert ds["depth"].attrs["units"] == "m" and ds["tilt"].attrs["units"] == "degree"
        assert ds["time"].attrs["units"] == "s"
        # selection by label gives that run's series against time
        for i, record in enumerate(sweep.records):
            p = record.params
            one = ds.sel(intruder=p["intruder"], gamma=p["gamma"], seed=p["seed"])
            if i in ids:
                assert str(one["status"].values) == "ok" and str(one["run_id"].values) == record.run_id
                assert np.allclose(one["depth"].values, 0.01 * (i + 1) * ds["time"].values)
                prov = json.loads(str(one["provenance"].values))
                assert prov["parameters"]["gamma"] == p["gamma"] and prov["attributes"]["yade_version"]
            else:
                assert bool(one["depth"].isnull().all())
        missing = sweep.records[3].params
        assert str(ds["status"].sel(intruder=missing["intruder"], gamma=missing["gamma"],
                                    seed=missing["seed"]).values) == "missing"
        failed = sweep.records[5].params
        cell = ds.sel(intruder=failed["intruder"], gamma=failed["gamma"], seed=failed["seed"])
        assert str(cell["status"].values) == "failed"
        assert json.loads(str(cell["provenance"].values))["last_attempt"]["exit_status"] == 3
        assert json.loads(ds.attrs["failed_runs"]) == [failed_id]
        assert json.loads(ds.attrs["missing_runs"]) == [sweep.records[3].run_id]
        assert ds.attrs["schema_version"] == layout.SCHEMA_VERSION
        assert json.loads(ds.attrs["sweep"])["name"] == "s"
        assert float(ds["freq"]) == 5.0 and ds["freq"].dims == ()
        assert "variant" not in ds.dims and float(ds["friction"]) == 0.3 and ds["friction"].dims == ()
        assert np.allclose(ds["amplitude"], [shaking_amplitude(g, 5.0) for g in (0.2, 0.6)])
    # plain netCDF4 and h5py read it too, with units
    with netCDF4.Dataset(path) as nc:
        assert nc["depth"].units == "m" and nc["depth"].dimensions == ("intruder", "gamma", "seed", "time")
    with h5py.File(path, "r") as h5:
        assert h5["tilt"].attrs["units"] in (b"degree", "degree") and "time" in h5


def test_time_grid_is_the_coarsest_interval_and_nan_past_a_run_end(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'intruder = ["noring", "ring"]\n')
    store, ids = fake_store(tmp_path, fake_run, sweep, intervals=[0.005, 0.01], durations=[0.4, 0.2])
    with xr.open_dataset(collect(store, sweep, say=lambda s: None)) as ds:
        time = ds["time"].values
        assert np.allclose(np.diff(time), 0.01) and time[0] == 0 and np.isclose(time[-1], 0.4)
        fine = ds["depth"].sel(intruder="noring").squeeze()
        short = ds["depth"].sel(intruder="ring").squeeze()
        assert np.allclose(fine, 0.01 * time)
        assert np.allclose(short.where(ds.time <= 0.2 + 1e-9, drop=True), 0.02 * time[time <= 0.2 + 1e-9])
        assert bool(short.where(ds.time > 0.2 + 1e-9, drop=True).isnull().all())
        assert np.allclose(ds["recorded_duration"].squeeze(), [0.4, 0.2])


def test_varied_parameters_become_coordinates_of_a_variant_dimension_after_seed(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'gamma = [0.2, 0.6]\nfreq = [5.0, 10.0]\nfriction = [0.3, 0.5]\n')
    store, _ = fake_store(tmp_path, fake_run, sweep)
    with xr.open_dataset(collect(store, sweep, say=lambda s: None)) as ds:
        assert validate(ds) == []
        assert list(ds["depth"].dims) == ["intruder", "gamma", "seed", "variant", "time"]
        # a full product of friction and freq: its four combinations, sorted
        assert list(ds["variant"].values) == ["friction=0.3, freq=5", "friction=0.3, freq=10",
                                              "friction=0.5, freq=5", "friction=0.5, freq=10"]
        assert ds["freq"].dims == ("variant",) and ds["freq"].attrs["units"] == "Hz"
        assert ds["friction"].attrs["units"] == "1" and "friction" in ds["friction"].attrs["long_name"]
        assert ds["friction"].dtype.kind == "f" and ds["friction"].dims == ("variant",)
        assert ds["amplitude"].dims == ("gamma", "variant")
        by_freq = ds.set_xindex("freq").sel(freq=10.0)
        assert np.allclose(by_freq["amplitude"].sel(gamma=0.6), shaking_amplitude(0.6, 10.0))
        one = ds.where((ds.freq == 10.0) & (ds.friction == 0.5), drop=True).sel(gamma=0.6)
        assert int(one["depth"].notnull().sum()) > 0 and set(one["status"].values.ravel()) == {"ok"}
        assert json.loads(ds.attrs["varied"]) == ["friction", "gamma", "freq"]
        # the parameters the sweep does not vary are scalar coordinates
        assert ds["restitution"].dims == () and ds["gravity"].attrs["units"] == "m/s^2"


def test_snapshots_are_collected_per_run(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'intruder = ["noring", "ring"]\n')
    store, ids = fake_store(tmp_path, fake_run, sweep)
    collect(store, sweep, say=lambda s: None)
    with xr.open_dataset(store.snapshot_file(ids[1])) as snap:
        assert list(snap["snapshot"].values) == ["initial", "final"]
        assert snap["position"].dims == ("snapshot", "particle", "xyz") and snap["position"].shape == (2, 7, 3)
        assert snap["position"].attrs["units"] == "m" and snap["velocity"].attrs["units"] == "m/s"
        assert int(snap["is_intruder"].sel(snapshot="final").sum()) == 2
        assert snap.attrs["run_id"] == ids[1] and snap.attrs["intruder"] == "ring"
        assert snap.attrs["geometry"] == smoke_base()["geometry"] and np.isclose(snap.attrs["time_final"], 0.4)
        assert np.isclose(snap.attrs["amplitude"], shaking_amplitude(0.5, 5.0))
        assert snap.attrs["box_y"] == sweep.records[1].params["box_y"]  # a periodic bed's period (figures)


def test_collect_is_idempotent_and_notices_changes(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'intruder = ["noring", "ring"]\n')
    store, ids = fake_store(tmp_path, fake_run, sweep, skip=(1,))
    said = []
    collect(store, sweep, say=said.append)
    stamp = os.stat(store.study_path).st_mtime_ns
    collect(store, sweep, say=said.append)
    assert "up to date" in said[-1] and os.stat(store.study_path).st_mtime_ns == stamp
    fake_run(store.runs_dir, dict(sweep.records[1].params))
    collect(store, sweep, say=said.append)
    assert "wrote" in said[-1]
    with xr.open_dataset(store.study_path) as ds:
        assert list(ds["status"].values.ravel()) == ["ok", "ok"]


def test_collect_adds_the_folded_tilt_and_the_ramp_time(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'intruder = ["noring", "ring"]\n')
    store = Store(str(tmp_path / "store"))
    store.ensure_dirs()
    for record in sweep.records:
        # tilt = 300 t degree: 0 .. 120 over the 0.4 s record, past the square's next face
        fake_run(store.runs_dir, dict(record.params), depth_rate=3.0)
    with xr.open_dataset(collect(store, sweep, say=lambda s: None)) as ds:
        assert validate(ds) == []
        assert ds["tilt_folded"].attrs["units"] == "degree" and "raw" in ds["tilt_folded"].attrs["long_name"]
        assert ds["tilt_folded"].dims == ds["tilt"].dims
        for intruder in ("noring", "ring"):
            raw = ds["tilt"].sel(intruder=intruder).values
            np.testing.assert_array_equal(ds["tilt_folded"].sel(intruder=intruder).values,
                                          fold_intruder_tilt(raw, intruder))
        assert float(ds["tilt_folded"].sel(intruder="noring").max()) <= 45.0
        assert float(ds["tilt_folded"].sel(intruder="ring").max()) > 100.0
        # the fake run files carry 0.5 for every float attribute
        assert ds["ramp_time"].attrs["units"] == "s" and np.all(ds["ramp_time"].values == 0.5)
    decl = declarations("study")["variables"]
    assert "tilt_folded" in decl and "ramp_time" in decl and "immersion" in decl


def test_collect_without_a_recorded_sweep_uses_the_run_files(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'intruder = ["noring", "ring"]\ngamma = [0.2, 0.6]\n')
    store, ids = fake_store(tmp_path, fake_run, sweep)
    said = []
    with xr.open_dataset(collect(store, None, say=said.append)) as ds:
        assert validate(ds) == [] and ds.sizes["gamma"] == 2 and ds.sizes["intruder"] == 2
    assert "no sweep recorded" in said[0]


@pytest.fixture
def valid_study(tmp_path, fake_run):
    sweep = make_sweep(tmp_path, 'intruder = ["noring", "ring"]\ngamma = [0.2, 0.6]\n')
    store, _ = fake_store(tmp_path, fake_run, sweep)
    return xr.load_dataset(collect(store, sweep, say=lambda s: None))


def test_validate_reports_every_problem_at_once(valid_study):
    ds = valid_study
    assert validate(ds) == []
    bad = ds.drop_vars("gamma")  # the gamma dimension loses its labels
    bad["depth"].attrs["units"] = "cm"
    bad["tilt"] = bad["tilt"].transpose("time", ...)
    del bad["tilt_azimuth"].attrs["long_name"]
    bad = bad.drop_vars("wall_x")
    del bad.attrs["preset"]
    problems = validate(bad)
    text = "\n".join(problems)
    assert "coordinate 'gamma' missing" in text
    assert "dimension 'gamma' has no coordinate" in text
    assert "variable 'depth' has units 'cm', expected 'm'" in text
    assert "variable 'tilt' has dims ('time', 'intruder', 'gamma', 'seed')" in text
    assert "variable 'tilt_azimuth' has no long_name" in text
    assert "variable 'wall_x' missing" in text
    assert "attribute 'preset' missing" in text
    assert len(problems) >= 7


def test_validate_checks_dtypes_units_of_extra_variables_and_repeated_labels(valid_study):
    ds = valid_study.copy()
    ds["run_id"] = ds["wall_time"].copy()
    ds["run_id"].attrs = {"units": "", "long_name": "x"}
    ds["extra"] = ds["wall_time"].copy()
    ds["extra"].attrs = {}
    ds = ds.assign_coords(gamma=[0.2, 0.2])
    text = "\n".join(validate(ds))
    assert "variable 'run_id' has dtype float64, expected str" in text
    assert "variable 'extra' has no units" in text and "variable 'extra' has no long_name" in text
    assert "coordinate 'gamma' has repeated values" in text


def test_validate_is_generic_over_layout_modules():
    decl = declarations("summary")  # results_schema/summary_layout.py, imported only now
    assert decl["variables"] and "gamma" in decl["coords"] and "time" not in decl["coords"]
    problems = validate(xr.Dataset(), kind="summary")
    assert any("final_depth" in p for p in problems) and any("attribute" in p for p in problems)
    assert "coordinate 'time' missing" in validate(xr.Dataset(), kind="study")
    with pytest.raises(ValueError, match="no declarations for kind 'nosuch'"):
        validate(xr.Dataset(), kind="nosuch")
    assert validate("not a dataset") == ["not an xarray.Dataset: 'str'"]


def test_a_run_file_from_a_newer_script_says_so(tmp_path, fake_run):
    from results_schema.run_file import validate_run_file
    _, path = fake_run(str(tmp_path), {"gamma": 0.3})
    with h5py.File(path, "r+") as h5:
        record = json.loads(h5.attrs["parameters"])
        record["brand_new_parameter"] = 1.0
        h5.attrs["parameters"] = json.dumps(record)
    problems = validate_run_file(path)
    assert len(problems) == 1
    assert "unknown parameter 'brand_new_parameter'" in problems[0]
    assert "newer yade_scripts/" in problems[0] and ".h5.invalid" in problems[0]
