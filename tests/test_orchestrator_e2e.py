"""End to end with the real YADE: local pool, resume, yade-batch, Dask, failures.

The smoke sweep runs once per session (``smoke_store`` in conftest.py); the
other tests work on copies of it with one or two runs removed, so each runs
only one or two tiny YADE simulations (the deposited bed is reused).
"""

import datetime
import json
import os
import re
import shlex
import subprocess

import h5py
import netCDF4
import numpy as np
import pytest
import xarray as xr

from orchestrator.presets import load_preset
from results_schema import layout
from results_schema import parameters as P
from results_schema.run_file import validate_run_file
from results_schema.validate import validate

from .conftest import REPO, journal, run_py

SMOKE = load_preset("smoke")
IDS = SMOKE.run_ids
BY_LABEL = dict((SMOKE.label(r), r.run_id) for r in SMOKE.records)


def starts(out, after=0):
    return [e["run_id"] for e in journal(out)[after:] if e["event"] == "start"]


def ends(out, after=0):
    return [e for e in journal(out)[after:] if e["event"] == "end"]


def test_each_start_journals_its_estimate_and_a_dry_run_gives_the_study_s_own_pace(smoke_run, store_copy):
    """The sweep journals each run's estimated core-seconds (their sum is the sweep's); --dry-run on a study with
    runs left sets the cost model's wall time against the pace its last sweep measured."""
    entries = journal(smoke_run["out"])
    first = [e for e in entries if e["event"] == "sweep_start"][0]
    estimated = dict((e["run_id"], e["estimate_seconds"]) for e in entries if e["event"] == "start")
    assert sorted(estimated) == sorted(IDS) and all(v > 0 for v in estimated.values())
    assert sum(estimated.values()) == pytest.approx(first["estimate_core_seconds"])
    wall = sum(e["wall_time"] for e in ends(smoke_run["out"]) if e["outcome"] == "ok")
    out = store_copy(drop=IDS[:1])
    dry = run_py("sweep", "--preset", "smoke", "--out", out, "--dry-run")
    assert dry.returncode == 0, dry
    found = re.search(r"at this study's own pace, about (\S+ (?:s|min|h)): its latest sweep's 4 finished runs took "
                      r"([0-9.]+)x their estimates", dry.output)
    assert found, dry.output
    assert float(found.group(2)) == pytest.approx(wall / sum(estimated.values()), rel=0.01)
    fresh = run_py("sweep", "--preset", "smoke", "--out", str(smoke_run["out"]) + "-none", "--dry-run")
    assert fresh.returncode == 0 and "own pace" not in fresh.output


def test_smoke_sweep_collected_validated_and_selected_by_label(smoke_run):
    out = smoke_run["out"]
    sweep_output = smoke_run["sweep"].output
    assert "sweep 'smoke': 4 runs; 0 done, 4 to run (4 missing, 0 invalid)" in sweep_output
    assert re.search(r"estimated [0-9.e+-]+ core-hours \([0-9]+ beds to deposit and [0-9]+ intruders to settle; "
                     r"[0-9]+ found cached\), about [0-9.]+ (s|min) of wall time at [0-9]+ at a time",
                     sweep_output), sweep_output
    assert "sweep: [4/4] ok" in sweep_output  # plain log lines when not on a terminal
    assert "4 ran (4 ok)" in sweep_output
    for run_id in IDS:
        assert validate_run_file(os.path.join(out, "runs", run_id + ".h5"), run_id) == []
        assert os.path.exists(os.path.join(out, "runs", run_id + ".json"))
        assert os.path.getsize(os.path.join(out, "logs", run_id + ".log")) > 0
    entries = journal(out)
    assert sorted(starts(out)) == sorted(IDS)
    assert sorted(e["run_id"] for e in ends(out) if e["outcome"] == "ok") == sorted(IDS)
    assert entries[0]["event"] == "sweep_start" and entries[-1]["event"] == "sweep_end"
    assert json.load(open(os.path.join(out, "failures.json"))) == []
    assert os.listdir(os.path.join(out, "beds")), "the deposited bed is cached"

    path = os.path.join(out, "study.nc")
    with xr.open_dataset(path) as ds:
        assert validate(ds) == []
        assert dict(ds.sizes) == {"intruder": 2, "gamma": 2, "seed": 1, "time": ds.sizes["time"]}
        assert ds.sizes["time"] > 50
        assert ds.attrs["preset"] == "smoke" and json.loads(ds.attrs["failed_runs"]) == []
        assert json.loads(ds.attrs["missing_runs"]) == []
        run = ds.sel(intruder="ring", gamma=1.0).squeeze("seed")
        assert run["depth"].dims == ("time",) and run["tilt"].dims == ("time",)
        assert str(run["run_id"].values) == BY_LABEL["intruder=ring gamma=1 seed=1"]
        assert str(run["status"].values) == "ok"
        assert np.isfinite(run["depth"]).all() and abs(float(run["depth"][0])) < 1e-6
        with h5py.File(os.path.join(out, "runs", str(run["run_id"].values) + ".h5"), "r") as h5:
            raw_time, raw_depth = h5["series/time"][()], h5["series/depth"][()]
        assert np.allclose(run["depth"], np.interp(ds["time"], raw_time, raw_depth))
        prov = json.loads(str(run["provenance"].values))
        assert prov["attributes"]["yade_version"] and prov["attributes"]["script_sha256"]
        assert prov["parameters"]["gamma"] == 1.0 and prov["attributes"]["host"]
        assert float(ds["amplitude"].sel(gamma=1.0)) == np.float64(9.81 / (2 * np.pi * 5.0) ** 2)
        for name in ds.variables:
            # a quantity has units, text none (CF 1.8 section 3.1)
            text = ds[name].dtype.kind in "OUS"
            assert ("units" in ds[name].attrs) != text and ds[name].attrs["long_name"], name
    with netCDF4.Dataset(path) as nc:
        assert nc["tilt"].units == "degree" and nc["time"].units == "s"
        assert nc.schema_version == layout.SCHEMA_VERSION == "3"
        assert nc.model_version == P.PARAMETERS_VERSION == 4
    with h5py.File(path, "r") as h5:
        assert h5["depth"].shape[-1] == h5["time"].shape[0]
    for run_id in IDS:
        with xr.open_dataset(os.path.join(out, "snapshots", run_id + ".nc")) as snap:
            assert snap["position"].dims == ("snapshot", "particle", "xyz")
            assert snap.attrs["run_id"] == run_id and snap.attrs["geometry"] == "plane"
            # the smoke intruders are smooth (model 4): boxes, no sphere among the snapshot's particles, so the
            # snapshot keeps the intruder's pose and parameters for the figures to draw its envelope
            assert int(snap["is_intruder"].sel(snapshot="initial").sum()) == 0
            assert json.loads(snap.attrs["parameters"])["intruder_surface"] == "smooth"
            assert np.all(np.isfinite(snap.attrs["pose_initial"])) and snap.attrs["pose_names"].split()[0] == "center_x"


def test_collect_again_is_a_no_op(smoke_store):
    stamp = os.stat(os.path.join(smoke_store, "study.nc")).st_mtime_ns
    done = run_py("collect", "--out", smoke_store)
    assert done.returncode == 0 and "is up to date" in done.output, done
    assert os.stat(os.path.join(smoke_store, "study.nc")).st_mtime_ns == stamp


def test_resume_runs_only_the_missing_and_the_invalid(store_copy):
    out = store_copy(drop=[IDS[1]])
    before = len(journal(out))
    done = run_py("sweep", "--preset", "smoke", "--out", out)
    assert done.returncode == 0, done
    assert "4 runs; 3 done, 1 to run (1 missing, 0 invalid)" in done.output
    assert starts(out, before) == [IDS[1]]

    with open(os.path.join(out, "runs", IDS[2] + ".h5"), "r+b") as handle:
        handle.truncate(2048)  # a corrupt run file
    before = len(journal(out))
    done = run_py("sweep", "--preset", "smoke", "--out", out)
    assert done.returncode == 0, done
    assert "3 done, 1 to run (0 missing, 1 invalid)" in done.output
    assert "run %s (intruder=ring gamma=0.2 seed=1): its run file is invalid" % IDS[2] in done.output
    assert "it is redone" in done.output
    assert starts(out, before) == [IDS[2]]
    assert [e["event"] for e in journal(out)[before:]][0] == "invalid"
    assert validate_run_file(os.path.join(out, "runs", IDS[2] + ".h5"), IDS[2]) == []

    before = len(journal(out))
    done = run_py("sweep", "--preset", "smoke", "--out", out)
    assert "4 done, 0 to run" in done.output and starts(out, before) == []


def _same_shape(out, smoke_store):
    with xr.open_dataset(os.path.join(out, "study.nc")) as ds, \
            xr.open_dataset(os.path.join(smoke_store, "study.nc")) as ref:
        assert validate(ds) == []
        assert dict(ds.sizes) == dict(ref.sizes)
        for name in ("intruder", "gamma", "seed", "time", "amplitude"):
            assert np.array_equal(ds[name].values, ref[name].values), name
        assert (ds["status"] == "ok").all()
        assert sorted(ds["run_id"].values.ravel().tolist()) == sorted(IDS)


def test_yade_batch_executor(store_copy, smoke_store):
    out = store_copy(drop=IDS[:2])
    before = len(journal(out))
    done = run_py("sweep", "--preset", "smoke", "--out", out, "--executor", "yade-batch", "--jobs", "2")
    assert done.returncode == 0, done
    assert sorted(starts(out, before)) == sorted(IDS[:2])
    assert all(e["outcome"] == "ok" for e in ends(out, before))
    assert "yade-batch" in open(os.path.join(out, "logs", "yade-batch.log")).read()
    table = open(os.path.join(out, "jobs.table")).read()
    assert IDS[0] in table and IDS[2] not in table
    assert run_py("collect", "--out", out).returncode == 0
    _same_shape(out, smoke_store)


def test_table_then_plain_yade_batch_then_collect(store_copy, smoke_store):
    out = store_copy(drop=IDS[2:])
    done = run_py("table", "--preset", "smoke", "--out", out, "--jobs", "2")
    assert done.returncode == 0, done
    assert "2 runs to do (2 of the sweep's 4 are done)" in done.output
    command = [l.strip() for l in done.output.splitlines() if l.strip().startswith("yade-batch ")][0]
    argv = shlex.split(command)
    assert argv[-2:] == [os.path.relpath(os.path.join(out, "jobs.table"), REPO), "yade_scripts/shake.py"] or \
        argv[-2:] == [os.path.join(out, "jobs.table"), "yade_scripts/shake.py"]
    batch = subprocess.run(argv, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=300)
    assert batch.returncode == 0, batch.stdout
    for run_id in IDS[2:]:
        assert validate_run_file(os.path.join(out, "runs", run_id + ".h5"), run_id) == []
        assert os.path.exists(os.path.join(out, "logs", run_id + ".log"))
    done = run_py("collect", "--out", out)
    assert done.returncode == 0, done
    _same_shape(out, smoke_store)


def test_dask_local_cluster(store_copy, smoke_store):
    out = store_copy(drop=[IDS[0], IDS[3]])
    before = len(journal(out))
    done = run_py("sweep", "--preset", "smoke", "--out", out, "--executor", "dask", "--jobs", "2")
    assert done.returncode == 0, done
    assert "dask (LocalCluster, 2 workers)" in done.output
    assert sorted(starts(out, before)) == sorted([IDS[0], IDS[3]])
    finished = ends(out, before)
    assert [e["outcome"] for e in finished] == ["ok", "ok"]
    # gathered as each finished: each end is journalled within moments of the run's own end
    for entry in finished:
        lag = datetime.datetime.fromisoformat(entry["time"]) - datetime.datetime.fromisoformat(entry["end"])
        assert lag.total_seconds() < 3, entry
    assert run_py("collect", "--out", out).returncode == 0
    _same_shape(out, smoke_store)


def test_a_failing_run_is_recorded_and_the_others_go_on(store_copy, tmp_path):
    out = store_copy(drop=[IDS[0]])
    smoke = open(os.path.join(REPO, "sinktilt", "presets", "smoke.toml")).read()
    sweep = tmp_path / "fail.toml"
    # settling cannot finish within 1 ms of simulated time: YADE exits non-zero
    sweep.write_text(smoke + "\n[[runs]]\nintruder = \"noring\"\ngamma = 0.2\nsettle_max_time = 0.001\n")
    before = len(journal(out))
    done = run_py("sweep", "--sweep", sweep, "--out", out)
    assert done.returncode == 1, done
    assert "4 done" not in done.output and "5 runs; 3 done, 2 to run" in done.output
    finished = dict((e["run_id"], e) for e in ends(out, before))
    assert finished[IDS[0]]["outcome"] == "ok"
    failed_id = [i for i in finished if i != IDS[0]][0]
    failure = finished[failed_id]
    assert failure["outcome"] == "failed" and failure["exit_status"] not in (0, None)
    assert failure["params"]["settle_max_time"] == 0.001 and failure["log_tail"]
    records = json.load(open(os.path.join(out, "failures.json")))
    assert [r["run_id"] for r in records] == [failed_id]
    assert records[0]["log"].endswith(failed_id + ".log") and records[0]["exit_status"] == failure["exit_status"]
    assert "failed runs" in done.output and failed_id in done.output
    assert "rerun them with: python run.py sweep --sweep %s --out %s --runs %s" % (sweep, out, failed_id) \
        in done.output
    assert not os.path.exists(os.path.join(out, "runs", failed_id + ".h5"))
    done = run_py("collect", "--out", out)
    assert done.returncode == 0, done
    with xr.open_dataset(os.path.join(out, "study.nc")) as ds:
        assert validate(ds) == []
        # the sweep varies it: a coordinate of the variant dimension, one variant per value run
        assert list(ds["variant"].values) == ["settle_max_time=0.001", "settle_max_time=4"]
        assert ds["settle_max_time"].dims == ("variant",) and ds["settle_max_time"].attrs["units"] == "s"
        assert json.loads(ds.attrs["failed_runs"]) == [failed_id]
        cell = ds.sel(intruder="noring", gamma=0.2, seed=1, variant="settle_max_time=0.001")
        assert str(cell["status"].values) == "failed" and bool(cell["depth"].isnull().all())
        ok = ds.set_xindex("settle_max_time").sel(intruder="noring", gamma=0.2, seed=1, settle_max_time=4.0)
        assert str(ok["status"].values) == "ok"
        # the cells of the grid that are no run of the sweep are absent, not missing
        assert str(ds["status"].sel(intruder="ring", gamma=1.0, seed=1, variant="settle_max_time=0.001").values) \
            == "absent"
        assert json.loads(ds.attrs["missing_runs"]) == []


def test_a_run_past_its_timeout_is_killed_and_recorded(store_copy):
    out = store_copy(drop=[IDS[3]])
    before = len(journal(out))
    # well under YADE's own start (about 1 s): a whole smoke run took 1.5 s on a fast machine's idle cores
    done = run_py("sweep", "--preset", "smoke", "--out", out, "--timeout", "0.4")
    assert done.returncode == 1, done
    (end,) = ends(out, before)
    assert end["run_id"] == IDS[3] and end["outcome"] == "timeout" and end["wall_time"] < 15
    assert "timeout" in done.output and "--timeout 0.4 --runs %s" % IDS[3] in done.output
    assert not os.path.exists(os.path.join(out, "runs", IDS[3] + ".h5"))
    log = open(os.path.join(out, "logs", IDS[3] + ".log")).read()
    assert "timed out after 0.4 s" in log


def _read_only_folder(tmp_path):
    """A folder holding a (bogus) study.nc that cannot be written, and a function that undoes it.

    A read-only tmpfs where the machine lets us mount one (root); else a
    path below a regular file, which no stage can create either.
    """
    mount = tmp_path / "ro"
    mount.mkdir()
    try:
        subprocess.run(["mount", "-t", "tmpfs", "tmpfs", str(mount)], check=True, capture_output=True)
    except (OSError, subprocess.CalledProcessError):
        blocker = tmp_path / "a-file"
        blocker.write_text("not a folder")
        return blocker / "study", lambda: None
    (mount / "study").mkdir()
    (mount / "study" / "study.nc").write_bytes(b"not netCDF")
    subprocess.run(["mount", "-o", "remount,ro", str(mount)], check=True)
    return mount / "study", lambda: subprocess.run(["umount", str(mount)], check=True)


def test_a_read_only_study_folder_gets_a_message_not_a_traceback(tmp_path):
    out, undo = _read_only_folder(tmp_path)
    try:
        for stage in ("sweep", "collect", "analyze", "report"):
            if stage in ("analyze", "report") and not (out / "study.nc").exists():
                continue  # the fallback path: these are refused earlier, for want of a study
            proc = run_py(stage, "--preset", "smoke", "--out", out)
            assert proc.returncode == 2, (stage, proc.output)
            assert "cannot write the study folder" in proc.output and "Traceback" not in proc.output, proc.output
    finally:
        undo()


def test_a_truncated_study_gets_a_message_not_a_traceback(tmp_path):
    out = tmp_path / "cut"
    out.mkdir()
    with open(os.path.join(REPO, "validation", "quick", "study.nc"), "rb") as f:
        (out / "study.nc").write_bytes(f.read(100000))  # a copy cut short
    proc = run_py("analyze", "--out", out)
    assert proc.returncode == 2, proc.output
    assert "study.nc is not a readable netCDF file" in proc.output and "collect --force" in proc.output
    assert "Traceback" not in proc.output
