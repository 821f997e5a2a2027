"""Checksummed run files: a flipped byte or a truncated file is found, named, and never collected."""

import os
import shutil

import h5py
import pytest

from orchestrator.collect import collect
from orchestrator.records import make_record
from orchestrator.store import Store
from orchestrator.sweep_spec import Sweep
from results_schema import layout
from results_schema.run_file import CHECKSUM_ATTR, checksum, validate_run_file
from tests.tiny_beds import TINY_2D
from tests.yade_run import run_shake


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    """One real tiny run (the smoke bed's No-ring, 0.3 s), and its record."""
    tmp = tmp_path_factory.mktemp("checksums")
    params = dict(TINY_2D, intruder="noring", gamma=0.4, bed_cache=str(tmp / "beds"))
    path = tmp / "run.h5"
    proc = run_shake(params, path, tmp)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return str(path), make_record(params)


def flip_a_byte(path, dataset):
    """Invert one byte in the middle of ``dataset``'s stored data, in place (the HDF5 structure intact)."""
    with h5py.File(path, "r") as h5:
        ds = h5[dataset]
        if ds.chunks is None:
            offset, size = ds.id.get_offset(), ds.id.get_storage_size()
        else:  # compressed: a byte of its first chunk's stored (deflated) bytes
            chunk = ds.id.get_chunk_info(0)
            offset, size = chunk.byte_offset, chunk.size
        middle = offset + size // 2
    with open(path, "r+b") as f:
        f.seek(middle)
        byte = f.read(1)
        f.seek(middle)
        f.write(bytes([byte[0] ^ 0xFF]))


def test_every_series_and_snapshot_array_carries_its_checksum(run_file):
    path, _ = run_file
    assert validate_run_file(path) == []
    with h5py.File(path, "r") as h5:
        for name in layout.RUN_SERIES:
            assert len(h5["series"][name].attrs[CHECKSUM_ATTR]) == 64, name
        for stage in h5["snapshots"]:
            for field in layout.SNAPSHOT_FIELDS:
                assert len(h5["snapshots"][stage][field].attrs[CHECKSUM_ATTR]) == 64


def test_every_array_of_a_run_file_is_compressed_and_a_flag_takes_one_byte(run_file):
    """The archive's diet (issue 29): the dimension scales' indices are compressed as the data are (uncompressed,
    a 2000-grain snapshot's particle index took a tenth of its run file), and is_intruder is int8."""
    path, _ = run_file
    with h5py.File(path, "r") as h5:
        arrays = []
        h5.visititems(lambda name, obj: arrays.append(name) if isinstance(obj, h5py.Dataset) else None)
        # the xyz labels are variable-length strings: HDF5 would compress only their pointers
        for name in [a for a in arrays if not a.endswith("/xyz")]:
            assert h5[name].compression == "gzip" and h5[name].shuffle, name
        assert "snapshots/final/particle" in arrays
        for stage in h5["snapshots"]:
            assert h5["snapshots"][stage]["is_intruder"].dtype == "int8"


def test_an_array_of_another_kind_than_declared_is_invalid(run_file, tmp_path):
    """The kind is checked, not the width: an archived int64 is_intruder stays valid beside the present int8."""
    path, _ = run_file
    copy = str(tmp_path / "retyped.h5")
    shutil.copyfile(path, copy)
    with h5py.File(copy, "r+") as h5:
        for dtype, stage in (("float64", "initial"), ("int64", "final")):
            group = h5["snapshots"][stage]
            values = group["is_intruder"][()].astype(dtype)
            del group["is_intruder"]
            group.create_dataset("is_intruder", data=values).attrs[CHECKSUM_ATTR] = checksum(values)
    problems = validate_run_file(copy)
    assert [p for p in problems if "stored as" in p] == [
        "%s: snapshot 'initial' field 'is_intruder' is stored as float64, where the layout declares int8" % copy]


@pytest.mark.parametrize("dataset", ["series/depth", "series/tilt", "series/time"])
def test_a_flipped_byte_is_found_and_named(run_file, tmp_path, dataset):
    path, _ = run_file
    copy = str(tmp_path / "copy.h5")
    shutil.copyfile(path, copy)
    flip_a_byte(copy, dataset)
    problems = validate_run_file(copy)
    name = dataset.split("/")[1]
    # a flipped byte of deflated data either inflates to other values or does not inflate at all
    assert any("series %r does not match its checksum" % name in p or "series %r could not be read" % name in p
               for p in problems), problems


def test_a_truncated_file_is_invalid(run_file, tmp_path):
    path, _ = run_file
    copy = str(tmp_path / "cut.h5")
    with open(path, "rb") as src, open(copy, "wb") as dst:
        dst.write(src.read(os.path.getsize(path) // 2))
    assert validate_run_file(copy)


def test_a_file_removed_of_its_checksums_is_invalid(run_file, tmp_path):
    path, _ = run_file
    copy = str(tmp_path / "stripped.h5")
    shutil.copyfile(path, copy)
    with h5py.File(copy, "r+") as h5:
        del h5["series/depth"].attrs[CHECKSUM_ATTR]
    assert any("series 'depth' has no checksum" in p for p in validate_run_file(copy))


def _one_run_study(run_file, tmp_path):
    """(store, sweep, run file, record): a study of the fixture's run (copied in) and one never run."""
    path, record = run_file
    store = Store(str(tmp_path / "study"))
    os.makedirs(store.runs_dir)
    target = store.run_file(record.run_id)
    shutil.copyfile(path, target)
    other = make_record(dict(record.params, gamma=0.9))  # never run: missing
    return store, Sweep("checks", [record, other], {"runs": []}), target, record


def test_collect_sets_an_altered_file_aside_and_names_it(run_file, tmp_path):
    store, sweep, target, record = _one_run_study(run_file, tmp_path)
    flip_a_byte(target, "series/immersion")
    said = []
    collect(store, sweep, say=said.append)
    assert any("run %s: set aside" % record.run_id in s and "checksum" in s for s in said), said
    assert not os.path.exists(target) and os.path.exists(target + ".invalid")
    import xarray as xr
    with xr.open_dataset(store.study_path) as ds:
        assert set(ds["status"].values.ravel()) == {"missing"}


def test_collect_keeps_a_complete_study_that_a_bad_file_would_shrink(run_file, tmp_path):
    """A study.nc with a run that the run files no longer give is not overwritten (issue 29), unless forced."""
    import xarray as xr
    from orchestrator.collect import CollectError, collected_run_ids
    store, sweep, target, record = _one_run_study(run_file, tmp_path)
    collect(store, sweep, say=lambda text: None)
    with open(store.study_path, "rb") as f:
        complete = f.read()
    flip_a_byte(target, "series/immersion")
    said, warned = [], []
    with pytest.raises(CollectError, match="holds 1 completed runs that the run files no longer give.*%s"
                       % record.run_id):
        collect(store, sweep, say=said.append, warn=warned.append)
    assert any("set aside" in w for w in warned) and not any("set aside" in s for s in said)
    with open(store.study_path, "rb") as f:
        assert f.read() == complete  # the complete study, untouched
    collect(store, sweep, say=said.append, force=True)
    with xr.open_dataset(store.study_path) as ds:
        assert collected_run_ids(ds) == set()
