"""How the store's netCDF files are encoded (issue 29, the archive's diet): what is compressed, and the narrow
integer types of the summary's flags and counts, which every reader gets back as int64."""

import os

import netCDF4
import numpy as np
import pytest
import xarray as xr

from results_schema import netcdf, summary_layout
from results_schema.layout import Var
from results_schema.reading import load_dataset
from results_schema.validate import validate
from sinktilt.analysis.pipeline import analyze_study, write_summary
from tests.synthetic import make_synthetic_study


def test_every_array_of_4_kb_is_compressed_whatever_it_holds_and_a_smaller_one_is_not(tmp_path):
    big = 600  # 4.8 kB of float64 or int64
    ds = xr.Dataset(dict(
        depth=("time", np.linspace(0.0, 1.0, big)),
        count=("time", np.arange(big, dtype="int64")),
        provenance=("run", np.array(['{"parameters": {"gamma": %d}}' % i for i in range(200)], dtype=object)),
        small_float=("run2", np.arange(5.0)),
        small_text=("run2", np.array(["a", "bc", "", "d", "e"], dtype=object))),
        coords=dict(time=np.arange(big) * 0.005))
    path = str(tmp_path / "x.nc")
    netcdf.write_dataset(ds, path)
    with netCDF4.Dataset(path) as nc:
        for name in ("depth", "count", "provenance", "time"):
            assert nc[name].filters()["zlib"] and nc[name].filters()["shuffle"], name
        for name in ("small_float", "small_text"):
            assert not nc[name].filters()["zlib"] and nc[name].chunking() == "contiguous", name
    back = load_dataset(path)
    for name in ds.variables:
        assert (back[name].values == ds[name].values.astype(back[name].dtype)).all(), name
    # compress=False (the snapshots) compresses nothing
    netcdf.write_dataset(ds, path, compress=False)
    with netCDF4.Dataset(path) as nc:
        assert not any(nc[name].filters()["zlib"] for name in nc.variables)


@pytest.fixture(scope="module")
def summary_files(tmp_path_factory):
    """A synthetic study's summary, in memory and as written to summary.nc: (summary, path)."""
    out = tmp_path_factory.mktemp("encoding")
    summary = analyze_study(make_synthetic_study(seeds=(1, 2, 3), duration=4.0))
    return summary, write_summary(summary, str(out))


def test_the_summary_stores_its_flags_in_one_byte_and_its_counts_in_two(summary_files):
    summary, path = summary_files
    narrow = dict((n, v.storage) for n, v in summary_layout.SUMMARY_VARS.items() if v.storage != v.dtype)
    assert narrow == {"included": "int8", "final_cycles": "int16", "depth_settled": "int8", "tilt_settled": "int8",
                      "n_seeds": "int16"}
    with netCDF4.Dataset(path) as nc:
        for name, storage in narrow.items():
            assert nc[name].dtype == np.dtype(storage), name
    # the schema accepts the file as it is stored ...
    with xr.open_dataset(path) as raw:
        assert raw["included"].dtype == np.int8
        assert validate(raw, kind="summary") == []


def test_every_reader_gets_the_flags_and_counts_back_as_the_int64_the_analysis_made(summary_files, tmp_path):
    import sinktilt
    summary, path = summary_files
    for back in (load_dataset(path), sinktilt.open_summary(os.path.dirname(path))):
        for name in ("included", "final_cycles", "depth_settled", "tilt_settled", "n_seeds"):
            assert back[name].dtype == np.int64, name
            np.testing.assert_array_equal(back[name].values, summary[name].values)
    # widened, a sum over many flags cannot wrap around as int8 arithmetic would
    flags = xr.Dataset(dict(included=("run", np.ones(300, dtype="int64"))))
    flagged = str(tmp_path / "flags.nc")
    netcdf.write_dataset(flags, flagged, declared=summary_layout.SUMMARY_VARS)
    assert int(load_dataset(flagged)["included"].sum()) == 300
    assert int((load_dataset(flagged)["included"] + 127).max()) == 128


def test_a_value_that_does_not_fit_its_storage_type_is_refused(tmp_path):
    flag = Var("1", "a flag", "int64", ("run",), storage="int8")
    assert flag.stored([0, 1, 127]).dtype == np.int8
    with pytest.raises(ValueError, match=r"included: values from 0 to 300 do not fit its storage type int8"):
        flag.stored([0, 300], "included")
    with pytest.raises(ValueError, match="not whole numbers"):
        flag.stored([0.5, 1.0], "included")
    too_many = xr.Dataset(dict(n_seeds=(("intruder", "gamma"), np.array([[40000]]))))
    with pytest.raises(ValueError, match="n_seeds: values from 40000 to 40000 do not fit its storage type int16"):
        netcdf.write_dataset(too_many, str(tmp_path / "s.nc"), declared=summary_layout.SUMMARY_VARS)
