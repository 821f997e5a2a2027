"""Sparse designs: the ``variant`` dimension, 'absent' cells and every parameter a coordinate.

A sweep that varies parameters besides intruder, Gamma and seed puts the
combinations of their values that it runs on one dimension ``variant`` (not
their full product); a cell that is no run of the sweep is 'absent', one not
done yet 'missing'.  Run files come from ``tests/conftest.py:write_fake_run``
(no YADE).
"""

import json
import os

import numpy as np
import pytest
import xarray as xr

from sinktilt.analysis.pipeline import analyze_store, analyze_study
from orchestrator.collect import build_study, collect, run_states
from orchestrator.journal import Journal
from orchestrator.store import Store
from orchestrator.sweep_spec import load_sweep_file
from results_schema import layout
from results_schema import parameters as P
from results_schema.parameters import shaking_amplitude
from results_schema.validate import validate

from .conftest import REPO, write_fake_run
from .tiny_beds import base_toml

BASE = base_toml(seed=None)

#: Like validation/sensitivity.toml: a base of two seeds, then seed 1 with one change each.
SENSITIVITY = BASE + """
[[product]]
intruder = ["noring", "ring"]
seed = [1, 2]

[[product]]
intruder = ["noring", "ring"]
timestep_fraction = [0.08]

[[product]]
intruder = ["noring", "ring"]
restitution = [0.3, 0.7]
"""

#: Like validation/convergence.toml: a product over the time step, and one more contact time.
CONVERGENCE = base_toml(seed=None, contact_time=None) + """
[[product]]
intruder = ["noring", "ring"]
gamma = [0.3, 0.75]
timestep_fraction = [0.125, 0.08, 0.04]

[[product]]
intruder = ["noring", "ring"]
gamma = [0.3, 0.75]
contact_time = [0.000125]
"""


def sweep_of(tmp_path, text, name="s"):
    path = tmp_path / (name + ".toml")
    path.write_text(text)
    return load_sweep_file(str(path))


def fake_store(tmp_path, sweep, skip=(), failed=()):
    """A store with a fake run file for every record but those in ``skip`` and ``failed`` (by index)."""
    store = Store(str(tmp_path / "store"))
    store.ensure_dirs()
    for i, record in enumerate(sweep.records):
        if i in skip or i in failed:
            continue
        rid, _ = write_fake_run(store.runs_dir, dict(record.params), depth_rate=0.01 * (i + 1), snapshots=False)
        assert rid == record.run_id
    for i in failed:
        Journal(store.journal_path).write("end", run_id=sweep.records[i].run_id, outcome="failed", exit_status=3,
                                          message="exit status 3", log="x.log", log_tail=["boom"])
    return store


@pytest.fixture
def sparse(tmp_path):
    """The sensitivity-like sweep collected, run 1 never run and run 6 failed: (sweep, store, study)."""
    sweep = sweep_of(tmp_path, SENSITIVITY)
    store = fake_store(tmp_path, sweep, skip=(1,), failed=(6,))
    said = []
    path = collect(store, sweep, say=said.append)
    assert "4 variants" in said[-1]
    return sweep, store, xr.load_dataset(path)


def cell(ds, record):
    """The study cell of a run record."""
    p = record.params
    label = "restitution=%g, timestep_fraction=%g" % (p["restitution"], p["timestep_fraction"])
    return ds.sel(intruder=p["intruder"], gamma=p["gamma"], seed=p["seed"], variant=label)


def test_a_sparse_design_has_one_variant_per_combination(sparse):
    sweep, _, ds = sparse
    assert len(sweep.records) == 10
    assert validate(ds) == []
    assert ds.attrs[layout.LAYOUT_ATTR] == layout.LAYOUT_VARIANT
    assert list(ds["depth"].dims) == ["intruder", "gamma", "seed", "variant", "time"]
    # the four combinations the sweep has, sorted; not the 2 x 2 product of the two varied parameters' values
    assert list(ds["variant"].values) == ["restitution=0.3, timestep_fraction=0.125",
                                          "restitution=0.5, timestep_fraction=0.08",
                                          "restitution=0.5, timestep_fraction=0.125",
                                          "restitution=0.7, timestep_fraction=0.125"]
    assert ds.sizes == {"intruder": 2, "gamma": 1, "seed": 2, "variant": 4, "time": ds.sizes["time"]}
    assert "units" not in ds["variant"].attrs and ds["variant"].attrs["long_name"]   # text has none
    np.testing.assert_allclose(ds["restitution"].values, [0.3, 0.5, 0.5, 0.7])
    np.testing.assert_allclose(ds["timestep_fraction"].values, [0.125, 0.08, 0.125, 0.125])
    for name in ("restitution", "timestep_fraction"):
        assert ds[name].dims == ("variant",) and ds[name].attrs["units"] == "1"
        assert ds[name].attrs["long_name"] == P.PARAMETERS[name].doc
    assert json.loads(ds.attrs["varied"]) == ["restitution", "timestep_fraction", "intruder", "seed"]


def test_cells_not_in_the_design_are_absent_not_missing(sparse):
    sweep, _, ds = sparse
    status = [str(s) for s in ds["status"].values.ravel()]
    assert status.count("ok") == 8 and status.count("failed") == 1 and status.count("missing") == 1
    assert status.count("absent") == ds["status"].size - 10 == 6
    for i, record in enumerate(sweep.records):
        one = cell(ds, record)
        assert str(one["run_id"].values) == record.run_id
        assert str(one["status"].values) == {1: "missing", 6: "failed"}.get(i, "ok")
        assert bool(one["depth"].notnull().any()) == (i not in (1, 6))
    absent = ds.where(ds["status"] == "absent", drop=True)
    assert set(str(r) for r in ds["run_id"].values[ds["status"].values == "absent"]) == {""}
    assert bool(absent["depth"].isnull().all())
    assert json.loads(ds.attrs["missing_runs"]) == [sweep.records[1].run_id]
    assert json.loads(ds.attrs["failed_runs"]) == [sweep.records[6].run_id]


def test_every_parameter_is_a_coordinate_with_units(sparse):
    _, _, ds = sparse
    for name in P.ID_PARAMETERS:
        coord = name + "_parameter" if name in ("n_grains", "intruder_height", "intruder_diameter") else name
        assert coord in ds.coords, coord
        # a quantity has units, text none (CF 1.8 section 3.1)
        assert ("units" in ds[coord].attrs) == (P.PARAMETERS[name].kind is not str), coord
        assert ds[coord].attrs["long_name"], coord
    assert ds["friction"].dims == () and float(ds["friction"]) == 0.3 and ds["friction"].attrs["units"] == "1"
    assert ds["contact_time"].attrs["units"] == "s" and str(ds["geometry"].values) == "plane"
    assert int(ds["n_grains_parameter"]) == 300 and ds["n_grains"].dims == ds["status"].dims  # measured, per run
    assert ds["freq"].dims == () and ds["freq"].attrs["units"] == "Hz"
    assert ds["amplitude"].dims == ("gamma",)
    # a constant parameter selects everything, a varied one its variants
    assert ds.where(ds.friction == 0.3, drop=True).sizes == ds.sizes
    halved = ds.where(ds.timestep_fraction == 0.08, drop=True)
    assert list(halved["variant"].values) == ["restitution=0.5, timestep_fraction=0.08"]
    by_label = ds.set_xindex("timestep_fraction").sel(timestep_fraction=0.08)
    assert list(by_label["status"].sel(seed=1).values) == ["ok", "ok"]
    default = ds.set_xindex("timestep_fraction").sel(timestep_fraction=0.125)
    assert default.sizes["variant"] == 3


def test_a_design_of_two_products_has_their_combinations(tmp_path):
    sweep = sweep_of(tmp_path, CONVERGENCE)
    assert len(sweep.records) == 16
    variants = sweep.variants()
    assert variants.names == ("contact_time", "timestep_fraction")
    assert variants.labels == ["contact_time=0.000125, timestep_fraction=0.125",
                               "contact_time=0.00025, timestep_fraction=0.04",
                               "contact_time=0.00025, timestep_fraction=0.08",
                               "contact_time=0.00025, timestep_fraction=0.125"]
    assert sorted(set(variants.index)) == [0, 1, 2, 3] and len(variants.index) == 16
    store = fake_store(tmp_path, sweep)
    ds = build_study(sweep, run_states(sweep, store), store)
    assert validate(ds) == []
    assert ds.sizes["variant"] == 4 and ds.sizes["seed"] == 1
    # every (intruder, gamma) in every variant: nothing is absent, nothing missing
    assert set(ds["status"].values.ravel()) == {"ok"} and json.loads(ds.attrs["missing_runs"]) == []
    np.testing.assert_allclose(ds["contact_time"].values, [0.000125, 0.00025, 0.00025, 0.00025])


def test_a_sweep_varying_only_intruder_gamma_seed_has_no_variant(tmp_path):
    sweep = sweep_of(tmp_path, BASE + '[product]\nintruder = ["noring", "ring"]\ngamma = [0.2, 0.6]\n')
    store = fake_store(tmp_path, sweep)
    with xr.open_dataset(collect(store, sweep, say=lambda s: None)) as ds:
        assert validate(ds) == []
        assert list(ds["depth"].dims) == ["intruder", "gamma", "seed", "time"] and "variant" not in ds.coords
        assert set(ds["status"].values.ravel()) == {"ok"}
        assert float(ds["timestep_fraction"]) == 0.125 and ds["timestep_fraction"].dims == ()
        assert ds["amplitude"].dims == ("gamma",)


def test_a_varied_frequency_gives_the_amplitude_per_variant(tmp_path):
    sweep = sweep_of(tmp_path, BASE + '[product]\ngamma = [0.2, 0.6]\nfreq = [5.0, 10.0]\n')
    store = fake_store(tmp_path, sweep)
    ds = build_study(sweep, run_states(sweep, store), store)
    assert validate(ds) == []
    assert list(ds["variant"].values) == ["freq=5", "freq=10"]
    assert ds["freq"].dims == ("variant",) and ds["freq"].attrs["units"] == "Hz"
    assert ds["amplitude"].dims == ("gamma", "variant")
    assert np.isclose(float(ds["amplitude"].sel(gamma=0.6, variant="freq=10")), shaking_amplitude(0.6, 10.0))
    summary = analyze_study(ds)
    # the analysis reads each run's own frequency
    assert bool((summary["included"] == 1).all()) and summary["freq"].dims == ("variant",)


def test_the_analysis_leaves_absent_cells_out_without_listing_them(sparse):
    sweep, _, ds = sparse
    s = analyze_study(ds)
    assert validate(s, kind="summary") == []
    assert s["final_depth"].dims == ("intruder", "gamma", "seed", "variant")
    assert s["final_depth_mean"].dims == ("intruder", "gamma", "variant")
    assert s["gamma_onset"].dims == ("intruder", "variant")
    assert s["timestep_fraction"].dims == ("variant",) and float(s["friction"]) == 0.3  # queryable as the study
    absent = s["status"] == "absent"
    assert int(absent.sum()) == 6
    assert bool((s["included"].where(absent) == 0).where(absent, True).all())
    assert bool(s["final_depth"].where(absent).isnull().all())
    assert set(str(r) for r in s["regime"].values[absent.values]) == {""}
    done = s["status"] == "ok"
    assert bool((s["included"].where(done) == 1).where(done, True).all())
    assert np.isfinite(s["final_depth"].values[done.values]).all()
    # runs of the sweep that were left out are listed; absent cells are no runs
    excluded = json.loads(s.attrs["excluded_runs"])
    assert sorted(e["run_id"] for e in excluded) == sorted([sweep.records[1].run_id, sweep.records[6].run_id])
    # one seed in the one-change variants: their seed means are that seed's value
    one = s.sel(variant="restitution=0.7, timestep_fraction=0.125")
    assert (one["n_seeds"].values == 1).all()
    np.testing.assert_allclose(one["final_depth_mean"].values, one["final_depth"].sel(seed=1).values)


def test_the_report_counts_the_runs_of_the_design(sparse):
    from sinktilt.plots import data, report
    sweep, store, _ = sparse
    analyze_store(store.root)
    text = report.render(store.root)
    assert "; 10 runs (1 failed, 1 missing, 8 ok)." in text
    failed = text.split("## What failed", 1)[1].split("\n## ", 1)[0]
    assert "2 of 10 runs did not complete" in failed and "absent" not in failed
    assert "restitution=0.5, timestep_fraction=0.125" in failed  # the variant of each run
    # the figures and tables show the variant with the most runs: the base, with its two seeds
    study, summary = data.load_store(store.root)
    assert str(study["variant"].values) == str(summary["variant"].values) == "restitution=0.5, timestep_fraction=0.125"
    assert "variant = restitution=0.5, timestep_fraction=0.125" in text
    whole = data.load_full_store(store.root)[0]
    assert int(data.design_runs(whole).sum()) == 10
    rows = [line for line in text.splitlines() if line.startswith("| No-ring | 0.5 |")]
    assert rows and "| 1/2 |" in rows[0]  # base: seed 2 of the No-ring ok, seed 1 never ran


def test_validate_counts_runs_of_the_design(sparse):
    _, _, ds = sparse
    bad = ds.copy()
    bad.attrs["missing_runs"] = "[]"
    assert any("'missing_runs' lists 0 runs, but 1 runs" in p for p in validate(bad))
    bad = ds.copy()
    bad["status"] = bad["status"].where(bad["status"] != "absent", "gone")
    assert any("variable 'status' has values 'gone'" in p for p in validate(bad))


def test_an_old_dense_study_still_counts_its_design_runs():
    """validation/sensitivity was collected as a dense product: 144 cells, 16 runs."""
    from sinktilt.plots import data
    study = xr.load_dataset(os.path.join(REPO, "validation", "sensitivity", "study.nc"))
    assert layout.LAYOUT_ATTR not in study.attrs and study["status"].size == 144
    assert int(data.design_runs(study).sum()) == 16
    summary = analyze_study(study)
    assert json.loads(summary.attrs["excluded_runs"]) == [] and int(summary["included"].sum()) == 16
