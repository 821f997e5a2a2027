"""Sweeps, ids, presets, tables, journal, lock and input checks (no YADE run needed)."""

import io
import os
import time

import pytest

from orchestrator import cost as costs
from orchestrator.journal import Journal, last_ends, measured_pace, read_journal, run_factors, sweep_factors
from orchestrator.lock import LockedError, StoreLock
from orchestrator.presets import load_preset, preset_names
from orchestrator.progress import Progress
from orchestrator.records import make_record
from orchestrator.sweep_spec import SweepError, load_sweep_file
from orchestrator.sweep_runner import bed_interleaved
from orchestrator.table import read_table, sweep_from_table, write_table
from results_schema import parameters as P
from results_schema.parameters import run_id

from .conftest import REPO, run_py


@pytest.fixture(autouse=True)
def reference_machine(monkeypatch):
    """The cost model's own numbers: this module checks the model, not this machine's speed (test_machine.py)."""
    from orchestrator.machine import FACTOR_ENV
    monkeypatch.setenv(FACTOR_ENV, "1")

SMOKE_BASE = """
[base]
geometry = "quasi2d"
intruder_surface = "rough"
n_grains = 300
grain_diameter = 0.004
grain_spread = 0.01
box_x = 0.10
intruder_diameter = 0.02
intruder_height = 0.02
"""


# ---------------------------------------------------------------- run ids
def test_run_ids_are_pinned():
    # golden values: they change only when results_schema.parameters bumps PARAMETERS_VERSION
    # or a preset changes
    assert run_id({}) == "c6f4efaf7eb704c1"
    smoke = load_preset("smoke")
    assert [(r.run_id, smoke.label(r)) for r in smoke.records] == [
        ("de9d388d3855c0e3", "intruder=noring gamma=0.2 seed=1"),
        ("de60da8b7065c627", "intruder=noring gamma=1 seed=1"),
        ("9196cf41667d0bb2", "intruder=ring gamma=0.2 seed=1"),
        ("3286356b8cebeedf", "intruder=ring gamma=1 seed=1"),
    ]


def test_run_id_ignores_number_types_order_and_paths():
    assert run_id({"gamma": 1}) == run_id({"gamma": 1.0}) == run_id({"gamma": "1.0"})
    assert run_id({"seed": 2.0}) == run_id({"seed": 2})
    assert run_id({"gamma": 0.3, "seed": 4, "intruder": "ring"}) == run_id({"intruder": "ring", "seed": 4,
                                                                            "gamma": 0.3})
    assert run_id({"out": "/a/b.h5", "bed_cache": "none"}) == run_id({})
    assert run_id({"gamma": 0.3}) != run_id({"gamma": 0.30000001})


# ---------------------------------------------------------------- sweeps
def write(tmp_path, text, name="s.toml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_product_and_explicit_runs(tmp_path):
    path = write(tmp_path, 'title = "t"\n' + SMOKE_BASE + """
[product]
intruder = ["noring", "ring"]
gamma = [0.2, 0.6, 1]
seed = [1, 2]

[[runs]]
intruder = "ring"
gamma = 0.4
friction = 0.5
""")
    sweep = load_sweep_file(path)
    assert len(sweep.records) == 2 * 3 * 2 + 1 and sweep.title == "t" and sweep.name == "s"
    assert len(set(sweep.run_ids)) == 13
    assert sweep.varied == ("friction", "intruder", "gamma", "seed")
    assert sweep.extra_dims == ("friction",)
    gammas = sorted(set(r.params["gamma"] for r in sweep.records))
    assert gammas == [0.2, 0.4, 0.6, 1.0] and all(isinstance(g, float) for g in gammas)


def test_several_products_union(tmp_path):
    path = write(tmp_path, SMOKE_BASE + """
[[product]]
intruder = ["noring"]
gamma = [0.2, 0.4]
[[product]]
intruder = ["ring"]
gamma = [0.8]
""")
    sweep = load_sweep_file(path)
    assert sorted((r.params["intruder"], r.params["gamma"]) for r in sweep.records) == [
        ("noring", 0.2), ("noring", 0.4), ("ring", 0.8)]


def test_every_problem_of_a_sweep_file_at_once_with_lines(tmp_path):
    path = write(tmp_path, SMOKE_BASE + """gama = 0.3
out = "x.h5"

[product]
gamma = [0.2, -1.0]
intruder = ["noring", "square"]
seed = []

[[runs]]
gamma = 1
[[runs]]
gamma = 1.0
""")
    with pytest.raises(SweepError) as info:
        load_sweep_file(path)
    text = str(info.value)
    problems = info.value.problems
    assert "%s:11: [base] gama: unknown parameter 'gama' (did you mean 'gamma'?)" % path in text
    assert "%s:12: [base] out: parameter 'out' is set by the orchestrator" % path in text
    assert "%s:17: [product] seed: empty list" % path in text
    assert "%s:15: [product] gamma: parameter 'gamma' = -1.0: must be >= 0" % path in text
    assert "%s:16: [product] intruder: parameter 'intruder' = 'square': must be one of" % path in text
    assert "is the same run as" in text  # gamma = 1 and 1.0 are one run
    assert len(problems) == 6, problems


def test_consistency_problems_name_the_field_and_the_runs(tmp_path):
    path = write(tmp_path, SMOKE_BASE.replace("box_x = 0.10", "box_x = 0.05") + '[product]\ngamma = [0.1, 0.2]\n')
    with pytest.raises(SweepError) as info:
        load_sweep_file(path)
    assert len(info.value.problems) == 1
    assert "%s:8: [base] box_x: parameter 'box_x' = 0.05: the box must be at least 3 intruder widths" % path \
        in info.value.problems[0]
    assert "in 2 runs" in info.value.problems[0]


def test_toml_syntax_error_names_the_line(tmp_path):
    path = write(tmp_path, '[base]\ngamma = 0.3\nseed = 1 2\n')
    with pytest.raises(SweepError, match=r"TOML syntax error: .*line 3"):
        load_sweep_file(path)
    with pytest.raises(SweepError, match="cannot read"):
        load_sweep_file(str(tmp_path / "absent.toml"))
    with pytest.raises(SweepError, match="unknown top-level key 'prodcut'"):
        load_sweep_file(write(tmp_path, "[prodcut]\ngamma = [1]\n", "t.toml"))


# ---------------------------------------------------------------- presets
def test_presets_load_and_are_sized():
    assert set(preset_names()) >= {"smoke", "quick", "paper2d", "paper3d"}
    for name in preset_names():
        load_preset(name)
    smoke, quick, paper2d, paper3d = (load_preset(n) for n in ("smoke", "quick", "paper2d", "paper3d"))
    for sweep in (smoke, quick, paper2d, paper3d):
        assert {r.params["intruder"] for r in sweep.records} == {"noring", "ring"}, sweep.name
    assert len({r.params["gamma"] for r in smoke.records}) == 2
    assert costs.wall_estimate(costs.sweep_cost(smoke.records), 2) < 180
    quick_gammas = sorted({r.params["gamma"] for r in quick.records})
    # the default study: both intruders, one seed, a Gamma below the sinking onset and one above it, the
    # paper's 10 x 10 intruder (D/d = 10) in the plane (the design: validation/default_study_design.py,
    # checked in tests/test_validation.py)
    assert quick_gammas[0] < 0.2 < quick_gammas[-1] and len(quick_gammas) >= 2
    assert {r.params["seed"] for r in quick.records} == {1}
    q = quick.records[0].params
    assert q["geometry"] == "plane" and q["intruder_diameter"] / q["grain_diameter"] == 10
    assert costs.wall_estimate(costs.sweep_cost(quick.records), 2) <= 45 * 60
    gammas = sorted({r.params["gamma"] for r in paper2d.records})
    assert gammas[0] == 0.1 and gammas[-1] == 1.3 and len(gammas) >= 7
    assert gammas == [0.1, 0.2, 0.3, 0.4, 0.5, 0.75, 1.0, 1.3]  # the campaign of issue 13
    order = bed_interleaved(paper2d.records)
    assert {r.params["gamma"] for r in order[:10]} == {0.3}  # a part run first holds every seed of 0.3
    assert {r.params["seed"] for r in paper2d.records} == {1, 2, 3, 4, 5}
    p = paper2d.records[0].params
    assert (p["geometry"], p["n_grains"], p["grain_diameter"], p["grain_spread"], p["box_x"]) == \
        ("plane", 2000, 0.004, 0.2, 0.30)
    assert (p["intruder_diameter"], p["intruder_height"], p["ring_height_ratio"]) == (0.04, 0.04, 0.2)
    assert paper3d.records[0].params["geometry"] == "3d"
    assert costs.sweep_cost(paper3d.records)["core_seconds"] > 100 * costs.sweep_cost(paper2d.records)[
        "core_seconds"] / 10


def test_cost_model():
    record = make_record({"geometry": "quasi2d", "intruder_surface": "rough", "n_grains": 1000, "box_x": 0.2,
                          "duration": 2.0})
    dt = P.DEFAULTS["contact_time"] * P.DEFAULTS["timestep_fraction"]
    prep_dt = P.DEFAULTS["contact_time"] * P.PREPARATION_TIMESTEP_FRACTION
    members = costs.intruder_members(record.params)
    throughput = costs.throughput(record.params)
    expected = (1000 + members) * 2.0 / dt / throughput + costs.STARTUP
    assert costs.run_cost(record.params) == pytest.approx(expected)
    settle = (1000 + members) * costs.SETTLE_TIME / prep_dt / throughput
    assert costs.settle_cost(record.params) == pytest.approx(settle)
    total = costs.sweep_cost([record, make_record(dict(record.params, gamma=0.9))])
    # the second run reuses the bed and the settled intruder
    assert total["runs"] == 2 and total["beds"] == 1 and total["settles"] == 1
    assert total["core_seconds"] == pytest.approx(2 * expected + settle + costs.deposit_cost(record.params))
    other = costs.sweep_cost([record, make_record(dict(record.params, intruder="ring"))])
    assert other["beds"] == 1 and other["settles"] == 2  # another intruder settles on the same bed


def test_cost_follows_the_measured_speedups():
    base = make_record({"geometry": "3d"}).params
    assert costs.throughput(base) == costs.THROUGHPUT["3d"]
    assert costs.throughput(dict(base, verlet_distance=0.1)) == pytest.approx(1.37 * costs.THROUGHPUT["3d"])
    between = costs.throughput(dict(base, verlet_distance=0.15)) / costs.THROUGHPUT["3d"]
    assert 1.2 < between < 1.37
    assert costs.throughput(dict(base, verlet_distance=0.001)) == pytest.approx(0.84 * costs.THROUGHPUT["3d"])
    slab = make_record({"geometry": "quasi2d", "intruder_surface": "rough", "n_grains": 1000, "box_x": 0.2, "verlet_distance": 0.1,
                        "contact_time": 0.001}).params
    assert costs.throughput(slab) == costs.THROUGHPUT["quasi2d"]
    # stiffer contacts: faster per step in the slab (measured), unchanged in 3D (not measured)
    assert costs.throughput(dict(slab, contact_time=0.25e-3)) == pytest.approx(1.47 * costs.THROUGHPUT["quasi2d"])
    assert costs.throughput(dict(base, contact_time=0.25e-3)) == costs.THROUGHPUT["3d"]


def test_the_bed_periodic_along_y_costs_as_the_box_at_its_measured_speed():
    walled = make_record({"geometry": "3d"}).params
    periodic = dict(walled, geometry=P.PERIODIC_Y)
    for speed in (costs.throughput, lambda p: costs.preparation_throughput(p, False),
                  lambda p: costs.preparation_throughput(p, True)):
        # the 3D size and Verlet factors apply to both; only the per-step rate differs
        assert speed(periodic) == pytest.approx(costs.PERIODIC_Y_SPEED * speed(walled))
    assert costs.deposit_cost(periodic) == pytest.approx(costs.deposit_cost(walled) / costs.PERIODIC_Y_SPEED)
    assert costs.settle_cost(periodic) == pytest.approx(costs.settle_cost(walled) / costs.PERIODIC_Y_SPEED)
    assert costs.intruder_members(periodic) == costs.intruder_members(walled)  # a cylinder, as in the box


def test_a_bare_bed_run_has_no_intruder_settling_to_pay_for():
    bare = make_record({"geometry": "quasi2d", "n_grains": 1000, "box_x": 0.2, "intruder": "none"}).params
    steps = bare["duration"] / costs.time_step(bare)
    assert costs.run_cost(bare) == pytest.approx(1000 * steps / costs.throughput(bare) + costs.STARTUP)



def test_presets_stage_lists_runs_and_cost():
    done = run_py("presets")
    assert done.returncode == 0, done
    for name, runs in (("smoke", 4), ("quick", None), ("paper2d", 80), ("paper3d", 66)):
        line = [l for l in done.output.splitlines() if l.strip().startswith(name + " ")]
        assert line, done.output
        if runs:
            assert line[0].split()[1] == str(runs)
    assert "core-seconds" in done.output


def test_help_explains_itself():
    done = run_py("--help")
    assert done.returncode == 0
    for word in ("sweep", "collect", "analyze", "figures", "report", "table", "presets", "--executor",
                 "--scheduler", "--timeout", "--jobs", "--preset", "--out"):
        assert word in done.output


# ---------------------------------------------------------------- tables
def test_table_round_trip(tmp_path):
    sweep = load_preset("smoke")
    rows = [(r.run_id, r.params, str(tmp_path / "runs" / (r.run_id + ".h5"))) for r in sweep.records]
    table = str(tmp_path / "jobs.table")
    write_table(table, rows, REPO, title="hello\nworld")
    text = open(table).read()
    assert text.startswith("# hello\n# world\n") and "'plane'" in text
    back, problems = read_table(table)
    assert problems == [] and len(back) == 4
    assert sweep_from_table(table).run_ids == sweep.run_ids


def test_bad_table_lines_are_all_reported(tmp_path):
    table = tmp_path / "bad.table"
    table.write_text("description gamma intruder colour\n"
                     "a 0.3 'ring' 1\n"
                     "b -1 'ring' 1\n"
                     "c 0.3 ring 1\n"
                     "d 0.3\n")
    with pytest.raises(SweepError) as info:
        sweep_from_table(str(table))
    text = str(info.value)
    assert "bad.table:1: column 'colour' is not a parameter" in text
    assert "bad.table:3: column 'gamma': parameter 'gamma' = -1: must be >= 0" in text
    assert "bad.table:4: column 'intruder': cannot read value 'ring'" in text
    assert "bad.table:5: 2 values for 4 columns" in text


# ---------------------------------------------------------------- journal, lock, progress, order
def test_each_run_takes_the_machine_factor_of_the_sweep_that_started_it_last():
    entries = [{"time": "t1", "event": "sweep_start", "machine_factor": 2.0}, {"event": "start", "run_id": "a"},
               {"event": "start", "run_id": "b"}, {"time": "t2", "event": "sweep_start", "machine_factor": 5.0},
               {"event": "start", "run_id": "b"}, {"time": "t3", "event": "sweep_start"},
               {"event": "start", "run_id": "c"}, {"event": "start", "run_id": "a"}]
    # b ran last on the second machine; c's sweep recorded no factor, and a ran again there, on a machine unknown
    assert run_factors(entries) == {"b": 5.0}
    assert sweep_factors(entries) == [("t1", 2.0), ("t2", 5.0), ("t3", None)]


def test_journal_appends_and_survives_a_cut_line(tmp_path):
    path = str(tmp_path / "journal.jsonl")
    journal = Journal(path)
    journal.write("start", run_id="a")
    journal.write("end", run_id="a", outcome="failed")
    journal.write("end", run_id="a", outcome="ok")
    with open(path, "a") as handle:
        handle.write('{"event": "end", "run_id": "b", "outc')
    entries = read_journal(path)
    assert [e["event"] for e in entries] == ["start", "end", "end"] and all("time" in e for e in entries)
    assert last_ends(entries)["a"]["outcome"] == "ok" and "b" not in last_ends(entries)


def test_the_measured_pace_is_the_latest_sweep_whose_estimated_runs_ended_ok():
    entries = [{"time": "t1", "event": "sweep_start", "host": "a", "jobs": 2},
               {"event": "start", "run_id": "x", "estimate_seconds": 100.0},
               {"event": "start", "run_id": "y", "estimate_seconds": 50.0},
               {"event": "start", "run_id": "old"},  # journalled before estimates were: not counted
               {"event": "end", "run_id": "x", "outcome": "ok", "wall_time": 250.0},
               {"event": "end", "run_id": "y", "outcome": "failed", "wall_time": 10.0},
               {"event": "end", "run_id": "old", "outcome": "ok", "wall_time": 999.0},
               {"time": "t2", "event": "sweep_start", "host": "b", "jobs": 1},
               {"event": "start", "run_id": "z", "estimate_seconds": 40.0}]  # stopped before it ended
    pace = measured_pace(entries)
    assert (pace["runs"], pace["wall_seconds"], pace["estimate_seconds"]) == (1, 250.0, 100.0)
    assert (pace["ratio"], pace["since"], pace["host"], pace["jobs"]) == (2.5, "t1", "a", 2)
    entries += [{"event": "end", "run_id": "z", "outcome": "ok", "wall_time": 60.0}]
    assert (measured_pace(entries)["ratio"], measured_pace(entries)["host"]) == (1.5, "b")
    # an end from an earlier sweep's start does not count in a later sweep
    assert measured_pace(entries[:2] + [entries[7], {"event": "end", "run_id": "x", "outcome": "ok",
                                                      "wall_time": 5.0}]) is None
    assert measured_pace([]) is None


def test_lock_refuses_a_second_holder(tmp_path):
    path = str(tmp_path / "d" / ".lock")
    first = StoreLock(path).acquire()
    with pytest.raises(LockedError, match="in use by another orchestrator .*pid %d" % os.getpid()):
        StoreLock(path).acquire()
    first.release()
    with StoreLock(path) as again:
        assert again.held


def test_second_orchestrator_refuses_clearly(tmp_path):
    out = tmp_path / "store"
    lock = StoreLock(str(out / ".lock")).acquire()
    try:
        done = run_py("collect", "--out", out)
    finally:
        lock.release()
    assert done.returncode == 2, done
    assert "is in use by another orchestrator (pid %d" % os.getpid() in done.output


def test_progress_plain_lines_and_bar():
    stream = io.StringIO()
    progress = Progress(2, stream=stream, bar=False)
    progress.started("run a")
    progress.finished("run a", "ok", 1.5)
    progress.started("run b")
    progress.finished("run b", "failed", 2.0, "exit status 3")
    lines = stream.getvalue().splitlines()
    assert lines[0] == "sweep: start   run a (running 1)"
    assert lines[1].startswith("sweep: [1/2] ok      run a in 1.5 s")
    assert lines[3].startswith("sweep: [2/2] failed  run b in 2.0 s; exit status 3")
    stream = io.StringIO()
    progress = Progress(2, stream=stream, bar=True)
    progress.started("a")
    progress.finished("a", "ok")
    progress.close()
    assert "1/2" in stream.getvalue() and "ok 1, failed 0" in stream.getvalue()


def test_progress_eta_counts_the_runs_at_once():
    """Two at a time, 5 runs of 100 s: after the first, 4 left take 2 rounds, 200 s (elapsed / done said 400)."""
    stream = io.StringIO()
    progress = Progress(5, stream=stream, bar=False)
    progress.started("a")
    progress.started("b")
    progress.finished("a", "ok", 100.0)
    assert stream.getvalue().splitlines()[-1].endswith("(ETA 3:20)")
    progress.started("c")
    progress.finished("b", "ok", 100.0)
    progress.started("d")
    progress.finished("c", "failed", 40.0)
    progress.finished("d", "ok", 80.0)
    assert stream.getvalue().splitlines()[-1].endswith("(ETA 1:20)")


def test_the_eta_corrects_the_estimates_by_the_runs_ended():
    """One at a time: a 100 s estimate that took 200 s doubles the 400 s estimated for the rest; a failed run
    (which ended early, not as estimated) changes the ratio not at all."""
    stream = io.StringIO()
    progress = Progress(3, stream=stream, bar=False, estimates={"a": 100.0, "b": 100.0, "c": 300.0})
    progress.started("a")
    progress.finished("a", "ok", 200.0)
    assert stream.getvalue().splitlines()[-1].endswith("(ETA 13:20; the runs so far took 2.00x their estimate)")
    progress.started("b")
    progress.finished("b", "failed", 10.0)
    assert stream.getvalue().splitlines()[-1].endswith("(ETA 10:00; the runs so far took 2.00x their estimate)")
    stream = io.StringIO()
    progress = Progress(2, stream=stream, bar=True, estimates={"a": 100.0, "b": 100.0})
    progress.started("a")
    progress.finished("a", "ok", 50.0)
    progress.close()
    assert "runs at 0.50x their estimate" in stream.getvalue()


def test_the_eta_counts_only_what_is_left_of_a_running_run():
    """Two at a time, estimates of 100 s and a ratio of 2 from the first run: the one still running since
    150 s has 50 s left, the one not started 200 s; (50 + 200) / 2 at once = 125 s."""
    now = [0.0]
    stream = io.StringIO()
    progress = Progress(3, stream=stream, bar=False, estimates={"a": 100.0, "b": 100.0, "c": 100.0},
                        clock=lambda: now[0])
    progress.started("a")
    progress.started("b")
    now[0] = 150.0
    progress.finished("a", "ok", 200.0)
    assert stream.getvalue().splitlines()[-1].endswith("(ETA 2:05; the runs so far took 2.00x their estimate)")


def test_without_every_estimate_the_eta_is_the_mean_run():
    """Labels that collide (or estimates missing) leave the ETA to the mean wall time, not to a wrong ratio."""
    stream = io.StringIO()
    progress = Progress(3, stream=stream, bar=False, estimates={"a": 100.0})
    progress.started("a")
    progress.finished("a", "ok", 200.0)
    assert stream.getvalue().splitlines()[-1].endswith("(ETA 6:40)")


def test_the_first_run_of_a_bed_carries_its_preparation():
    """Of two runs on one bed the first (in the order they start) deposits it and settles the intruder, the
    second loads both; the parts add up to the sweep's estimate."""
    record = make_record({"geometry": "plane", "n_grains": 1000, "duration": 2.0})
    other = make_record(dict(record.params, gamma=0.9))
    apart = make_record(dict(record.params, seed=record.params["seed"] + 1))
    shares = costs.run_shares([record, other, apart])
    deposit, settle = costs.deposit_cost(record.params), costs.settle_cost(record.params)
    assert shares[0] == pytest.approx(costs.run_cost(record.params) + deposit + settle)
    assert shares[1] == pytest.approx(costs.run_cost(other.params))
    assert shares[2] == pytest.approx(costs.run_cost(apart.params) + costs.deposit_cost(apart.params)
                                      + costs.settle_cost(apart.params))
    assert sum(shares) == pytest.approx(costs.sweep_cost([record, other, apart])["core_seconds"])


def test_the_eta_reads_as_a_clock():
    from orchestrator.progress import clock
    assert [clock(s) for s in (0, 59.6, 200, 3600, 7509, 36000 + 61)] == \
        ["0:00", "1:00", "3:20", "1:00:00", "2:05:09", "10:01:01"]


def test_runs_sharing_a_bed_are_spread_out():
    records = [make_record({"seed": s, "gamma": g}) for s in (1, 2) for g in (0.1, 0.2, 0.3)]
    order = bed_interleaved(records)
    assert [r.params["seed"] for r in order] == [1, 2, 1, 2, 1, 2]


def test_the_first_runs_settle_each_intruder_once_on_different_beds():
    records = [make_record({"seed": s, "intruder": i, "gamma": g})
               for i in ("noring", "ring") for s in (1, 2) for g in (0.1, 0.2, 0.3)]
    order = bed_interleaved(records)
    first = order[:4]
    # one run per settled state first, and no two consecutive ones on the same bed
    assert len({r.settle_key for r in first}) == 4
    assert all(a.bed_key != b.bed_key for a, b in zip(order, order[1:4]))
    assert sorted(r.run_id for r in order) == sorted(r.run_id for r in records)
    # the settled state ignores the shaking, the time step and the Verlet distance
    base = records[0].params
    for change in ({"gamma": 0.9}, {"timestep_fraction": 0.05}, {"verlet_distance": 0.2}, {"duration": 3.0}):
        assert make_record(dict(base, **change)).settle_key == records[0].settle_key, change
    assert make_record(dict(base, intruder="none")).settle_key == ""


# ---------------------------------------------------------------- bad input on the command line
def test_bad_input_is_reported_all_at_once_and_nothing_starts(tmp_path):
    sweep = write(tmp_path, SMOKE_BASE + '[product]\ngamma = [-1]\nshape = ["x"]\n')
    out = tmp_path / "out"
    done = run_py("sweep", "--sweep", sweep, "--out", out, "--jobs", "0", "--timeout", "-3",
                  "--scheduler", "tcp://x:1")
    assert done.returncode == 2, done
    assert "nothing started; 5 problems" in done.output, done
    for text in ("--jobs 0: must be at least 1", "--timeout -3", "--scheduler needs --executor dask",
                 "[product] gamma: parameter 'gamma' = -1", "[product] shape: unknown parameter 'shape'"):
        assert text in done.output, done
    assert not out.exists()
    done = run_py("sweep", "--preset", "nosuch", "--out", out)
    assert done.returncode == 2 and "no preset 'nosuch' (presets: paper2d, paper3d, quick, regime, smoke" in done.output
    done = run_py("sweep", "--out", out)
    assert done.returncode == 2 and "needs the runs: --preset NAME" in done.output
    assert not out.exists()


def test_missing_yade_stops_before_anything(tmp_path):
    out = tmp_path / "out"
    done = run_py("sweep", "--preset", "smoke", "--out", out, env={"PATH": str(tmp_path)})
    assert done.returncode == 2, done
    assert "the 'yade' program is not on PATH" in done.output
    done = run_py("sweep", "--preset", "smoke", "--out", out, "--executor", "yade-batch", env={"PATH": str(tmp_path)})
    assert "the 'yade-batch' program is not on PATH" in done.output and "the 'yade' program" in done.output
    assert not os.path.exists(out / "journal.jsonl") and not os.path.exists(out / "runs")


def test_unreachable_dask_scheduler_is_reported_quickly(tmp_path):
    t0 = time.time()
    done = run_py("sweep", "--preset", "smoke", "--out", tmp_path / "out", "--executor", "dask",
                  "--scheduler", "tcp://127.0.0.1:9")
    assert done.returncode == 2, done
    assert "--scheduler tcp://127.0.0.1:9: no Dask scheduler reachable within 5 s" in done.output
    assert time.time() - t0 < 30
    assert not (tmp_path / "out" / "journal.jsonl").exists()


def test_table_stage_needs_paths_a_table_can_hold(tmp_path):
    done = run_py("table", "--preset", "smoke", "--out", tmp_path / "a b")
    assert done.returncode == 2 and "contains blanks" in done.output, done
    sweep = write(tmp_path, '[base]\nvtk_dir = "a b"\n')
    done = run_py("sweep", "--sweep", sweep, "--out", tmp_path / "o", "--executor", "yade-batch")
    assert done.returncode == 2 and "parameter 'vtk_dir': value 'a b' cannot go into a yade-batch table" \
        in done.output, done
    assert not (tmp_path / "o").exists()


def test_a_study_never_mixes_model_versions():
    from orchestrator.collect import CollectError, single_model_version
    assert single_model_version([2.0, 2.0, float("nan")]) == 2
    assert single_model_version([float("nan")]) == P.PARAMETERS_VERSION  # nothing ran yet
    with pytest.raises(CollectError, match="model versions 1, 2"):
        single_model_version([1.0, 2.0])


def test_every_run_has_a_default_timeout_from_its_estimate_unless_told():
    from orchestrator.sweep_runner import describe_timeouts, run_timeouts
    quick = load_preset("quick").records
    limits = run_timeouts(quick)
    for record, limit in zip(quick, limits):
        p = record.params
        whole = costs.run_cost(p) + costs.deposit_cost(p) + costs.settle_cost(p)
        assert limit == pytest.approx(3 * whole + 60)
    assert "3 x its estimate + 60 s" in describe_timeouts(limits)
    assert run_timeouts(quick, 0) == [None] * len(quick) and describe_timeouts([None], 0) == "no timeout"
    assert run_timeouts(quick[:2], 50) == [50, 50] and "50 s per run" in describe_timeouts([50, 50], 50)


def test_dry_run_prints_the_plan_and_creates_nothing(tmp_path):
    out = tmp_path / "study"
    done = run_py("sweep", "--preset", "quick", "--out", out, "--dry-run")
    assert done.returncode == 0, done
    n = len(load_preset("quick").records)
    assert "0 done, %d to run" % n in done.output and "core-hours" in done.output and "timeout per run" in done.output
    assert done.output.count("intruder=") == n and "nothing was run or written" in done.output
    assert not out.exists()
    refused = run_py("collect", "--preset", "quick", "--out", out, "--dry-run")
    assert refused.returncode == 2 and "--dry-run: only for the stages sweep and all" in refused.output
    assert not out.exists()


def test_version_names_the_model_and_the_schema():
    done = run_py("--version")
    assert done.returncode == 0
    assert "model %d" % P.PARAMETERS_VERSION in done.output and "schema" in done.output


def test_a_closed_pipe_ends_quietly(tmp_path):
    import subprocess
    import sys
    from tests.conftest import RUN_PY
    # `run.py sweep --dry-run | head -1` on 2000 runs: more lines than a pipe holds (64 KiB), so the
    # writer is still writing when the reader stops after one line
    sweep = write(tmp_path, SMOKE_BASE + "[product]\ngamma = [%s]\nseed = [%s]\n"
                  % (", ".join("%.2f" % (0.01 * i) for i in range(1, 101)), ", ".join(str(i) for i in range(20))))
    proc = subprocess.Popen([sys.executable, RUN_PY, "sweep", "--sweep", str(sweep), "--out", str(tmp_path / "s"),
                             "--dry-run"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 0, err
    assert "Traceback" not in err and "BrokenPipe" not in err, err


def test_an_interrupted_run_is_missing_for_the_study_and_not_a_failure(tmp_path):
    from results_schema import states
    from orchestrator.journal import Journal
    from orchestrator.store import Store
    from orchestrator.sweep_runner import failure_records
    assert states.study_status(False, "interrupted") == "missing" == states.study_status(False, None)
    assert states.study_status(False, "timeout") == "failed" and states.study_status(True, "failed") == "ok"
    sweep = load_preset("smoke")
    store = Store(str(tmp_path / "s"))
    store.ensure_dirs()
    journal = Journal(store.journal_path)
    a, b = sweep.records[0].run_id, sweep.records[1].run_id
    journal.write("end", run_id=a, outcome="interrupted")
    journal.write("end", run_id=b, outcome="timeout", message="killed")
    assert [f["run_id"] for f in failure_records(sweep, store)] == [b]


def test_a_stage_without_its_input_is_refused_on_stderr_and_creates_nothing(tmp_path):
    import subprocess
    import sys
    from tests.conftest import RUN_PY
    for stage in ("analyze", "figures", "report", "collect"):
        out = tmp_path / stage
        proc = subprocess.run([sys.executable, RUN_PY, stage, "--out", str(out)], capture_output=True, text=True)
        assert proc.returncode == 2, (stage, proc.stdout, proc.stderr)
        assert "nothing started" in proc.stderr and "Traceback" not in proc.stderr + proc.stdout
        assert proc.stdout == ""
        assert not out.exists(), stage
    quiet = subprocess.run([sys.executable, RUN_PY, "-q", "sweep", "--preset", "smoke", "--out",
                            str(tmp_path / "q"), "--dry-run"], capture_output=True, text=True)
    assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == ""


def test_the_plane_gets_slower_per_particle_with_the_bed_size():
    # the rough intruder the plane's rates were measured with (the smooth one's factor: the next test)
    quick = dict(load_preset("quick").records[0].params, intruder_surface="rough")
    paper = dict(load_preset("paper2d").records[0].params, intruder_surface="rough")
    reference = dict(quick, n_grains=costs.PLANE_REFERENCE_PARTICLES - costs.intruder_members(quick))
    assert costs.throughput(reference) == pytest.approx(costs.THROUGHPUT["plane"])
    ratio = costs.throughput(paper) / costs.throughput(reference)
    particles = paper["n_grains"] + costs.intruder_members(paper)
    assert ratio == pytest.approx((particles / 1100.0) ** costs.PLANE_SIZE_EXPONENT, rel=1e-9) and ratio < 0.85
    assert costs.throughput(quick) > costs.throughput(paper)


def test_a_smooth_intruder_in_the_plane_costs_its_measured_step():
    # docs/performance.md section 13: a step of the paper-size bed with model 4's smooth intruder cost 1.08x
    # the rough one's (bench/yade/profile_plane.py), its scene's bounds the whole Verlet distance
    smooth = make_record(dict(load_preset("paper2d").records[0].params, intruder_surface="smooth")).params
    rough = dict(smooth, intruder_surface="rough")
    bare = dict(smooth, intruder="none")
    assert costs.throughput(bare) == pytest.approx(costs.THROUGHPUT["plane"] * (
        smooth["n_grains"] / float(costs.PLANE_REFERENCE_PARTICLES)) ** costs.PLANE_SIZE_EXPONENT)
    per_step = [(costs.run_cost(p) - costs.STARTUP) for p in (smooth, rough)]
    assert per_step[0] / per_step[1] == pytest.approx(1.08, abs=0.015)
    # the settling runs with the same collider, at the shaking's rate
    assert costs.settle_cost(smooth) / costs.settle_cost(rough) == pytest.approx(per_step[0] / per_step[1])
    assert costs.deposit_cost(smooth) == costs.deposit_cost(rough)  # a bare bed: no smooth members yet
    # 3D keeps its own measured rates (3d-wide's), whatever the surface
    walled = make_record({"geometry": "3d"}).params
    assert costs.throughput(walled) == costs.throughput(dict(walled, intruder_surface="rough"))


def test_the_journal_keeps_the_estimate_and_the_machine_factor_it_used(tmp_path):
    # what bench/rate_over_time.py needs to check the cost model against an archive's times
    from orchestrator.executors.base import Executor
    from orchestrator.store import Store
    from orchestrator.sweep_runner import run_sweep

    class Idle(Executor):
        name = "idle"

        def run(self, tasks, events, store):
            pass

    sweep = load_preset("smoke")
    store = Store(str(tmp_path / "s"))
    run_sweep(sweep, store, Idle(2), say=lambda *a: None)
    start = [e for e in read_journal(store.journal_path) if e["event"] == "sweep_start"][0]
    estimate = costs.sweep_cost(sweep.records)
    assert start["machine_factor"] == 1.0 and "SINKTILT_MACHINE_FACTOR" in start["machine_factor_source"]
    assert start["estimate_core_seconds"] == pytest.approx(estimate["core_seconds"])
    assert start["estimate_wall_seconds"] == pytest.approx(costs.wall_estimate(estimate, 2))


def test_a_run_killed_while_writing_leaves_no_half_written_file(tmp_path):
    # a stand-in for YADE that starts its run file and its bed, then is killed -9 (pid kept by setpriv's exec)
    import stat
    from orchestrator.runner import RunTask, run_one
    fake = tmp_path / "fake-yade"
    fake.write_text('#!/bin/sh\nfor a; do out="$a"; done\ntouch "$out.tmp$$" "%s/bed.tmp$$.yade.bz2"\nkill -9 $$\n'
                    % (tmp_path / "beds"))
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    (tmp_path / "beds").mkdir()
    out = str(tmp_path / "runs" / "abc.h5")
    os.makedirs(os.path.dirname(out))
    earlier = out + ".tmp1"           # left by an earlier attempt of the same run
    open(earlier, "w").close()
    other = str(tmp_path / "beds" / "other.tmp1.yade.bz2")   # another run's: not ours to remove
    open(other, "w").close()
    task = RunTask("abc", "label", str(tmp_path / "p.json"), out, str(tmp_path / "logs" / "abc.log"),
                   "shake.py", str(tmp_path), yade=str(fake), params={"bed_cache": str(tmp_path / "beds")})
    outcome = run_one(task)
    assert outcome["outcome"] == "failed" and outcome["exit_status"] == -9
    assert sorted(os.listdir(tmp_path / "runs")) == []
    assert os.listdir(tmp_path / "beds") == ["other.tmp1.yade.bz2"]


def test_a_resumed_sweep_removes_only_the_dead_writers_temporaries(tmp_path):
    import subprocess
    from orchestrator.store import Store
    store = Store(str(tmp_path / "s"))
    store.ensure_dirs()
    os.makedirs(store.beds_dir)
    dead = subprocess.Popen(["true"])
    dead.wait()
    paths = {name: os.path.join(folder, name % pid) for name, folder, pid in (
        ("a.h5.tmp%d", store.runs_dir, dead.pid), ("b.h5.tmp%d", store.runs_dir, os.getpid()),
        ("bed.tmp%d.yade.bz2", store.beds_dir, dead.pid), ("bed2.tmp%d.yade.bz2", store.beds_dir, os.getpid()))}
    for path in paths.values():
        open(path, "w").close()
    removed = store.remove_stale_temporaries()
    assert sorted(removed) == sorted([paths["a.h5.tmp%d"], paths["bed.tmp%d.yade.bz2"]])
    assert os.path.exists(paths["b.h5.tmp%d"]) and os.path.exists(paths["bed2.tmp%d.yade.bz2"])


def test_the_regime_preset_holds_every_shape_of_the_map():
    regime = load_preset("regime")
    shapes = {}
    for r in regime.records:
        p = r.params
        aspect = round(p["intruder_height"] / p["intruder_diameter"], 6)
        if p["intruder"] == "noring":
            feet = (0, 0)
        else:
            # feet in whole members: the left one's rows, then the right one's
            left = max(1, round(p["ring_height_ratio"] * p["intruder_height"] / p["grain_diameter"]))
            feet = (left, round(p["right_foot_ratio"] * left))
        shapes.setdefault((aspect, feet), set()).add((p["gamma"], p["seed"]))
        assert P.estimated_bed_height(p) > p["intruder_height"]
    expected = {(a, f) for a in (0.5, 1.0, 2.0) for f in ((0, 0), (1, 1), (2, 2), (4, 4), (2, 0))}
    assert set(shapes) == expected
    for cells in shapes.values():
        assert cells == {(g, s) for g in (0.15, 0.25, 0.35, 0.6, 1.2) for s in (1, 2, 3)}
    assert len({r.run_id for r in regime.records}) == 225


def test_beds_and_settled_intruders_in_the_cache_are_not_paid_for_again(tmp_path):
    from orchestrator.store import Store
    from results_schema.layout import BED_CACHE_FILE, SETTLED_CACHE_FILE
    sweep = load_preset("smoke")
    store = Store(str(tmp_path / "s"))
    fresh = costs.sweep_cost(sweep.records, cached=store)
    assert (fresh["beds"], fresh["settles"], fresh["cached"]) == (1, 2, 0)
    assert fresh["core_seconds"] == costs.sweep_cost(sweep.records)["core_seconds"]
    os.makedirs(store.beds_dir)
    record = sweep.records[0]
    for name in (BED_CACHE_FILE % record.bed_key, SETTLED_CACHE_FILE % record.settle_key):
        open(os.path.join(store.beds_dir, name), "w").close()
    warm = costs.sweep_cost(sweep.records, cached=store)
    assert (warm["beds"], warm["settles"], warm["cached"]) == (0, 1, 2)
    assert warm["core_seconds"] == pytest.approx(fresh["core_seconds"] - costs.deposit_cost(record.params)
                                                 - costs.settle_cost(record.params))


def test_a_large_3d_bed_costs_more_per_particle_step_as_measured():
    """3D: the rate is flat up to 3d-large's 4260 particles; at 3d-wide's sizes it is what was measured there:
    depositing 16800 at 0.36 of it, shaking 8632 at side-walls' 0.136 (and 16800, not measured, at 0.136 x 0.36 /
    0.41);
    the settling runs at the preparation's Verlet distance, so the run's does not speed it up."""
    small = make_record({"geometry": "3d", "n_grains": 2000, "intruder": "none"}).params
    large = dict(small, n_grains=16800)
    base = costs.THROUGHPUT["3d"] * costs.machine_factor()
    assert costs.throughput(small) == pytest.approx(base)
    shake_large = 0.136 * 0.36 / 0.41
    assert costs.throughput(large) == pytest.approx(shake_large * base)
    assert costs.run_cost(large) / costs.run_cost(small) == pytest.approx(8.4 / shake_large, rel=0.05)
    assert costs.deposit_cost(large) / costs.deposit_cost(small) == pytest.approx(16800 / 2000.0 / 0.36)
    wide = make_record({"geometry": "3d", "n_grains": 8200, "intruder": "noring", "intruder_diameter": 0.032,
                        "intruder_height": 0.032, "verlet_distance": 0.1, "box_x": 0.112, "box_y": 0.08}).params
    fast = dict(wide, verlet_distance=0.5)
    assert costs.throughput(wide) / costs.throughput(fast) == pytest.approx(1.37)
    assert costs.settle_cost(wide) == pytest.approx(costs.settle_cost(fast))


def test_a_sweep_file_refuses_numbers_as_text_and_an_empty_product(tmp_path):
    from orchestrator.sweep_spec import SweepError, load_sweep_file
    path = tmp_path / "typed.toml"
    path.write_text('[base]\nn_grains = "300"\n[product]\ngamma = ["0.2", 0.3]\n')
    with pytest.raises(SweepError) as err:
        load_sweep_file(str(path))
    text = "\n".join(err.value.problems)
    assert "'n_grains' = '300': a number is expected, not text" in text and "typed.toml:2" in text
    assert "'gamma' = '0.2': a number is expected" in text
    path.write_text("[base]\nn_grains = 1000\n[product]\n")
    with pytest.raises(SweepError, match=r"empty \[product\]"):
        load_sweep_file(str(path))
    path.write_text('[base]\nn_grains = 1000\nintruder = "ring"\n[product]\ngamma = [0.2, 0.3]\n')
    assert len(load_sweep_file(str(path)).records) == 2  # text where text is meant stays fine


def test_verbose_adds_the_plan_of_every_run_and_quiet_none(tmp_path):
    from .conftest import run_py
    loud = run_py("sweep", "--preset", "smoke", "--out", tmp_path / "v", "--dry-run", "-v")
    plain = run_py("sweep", "--preset", "smoke", "--out", tmp_path / "v", "--dry-run")
    assert loud.returncode == 0 and plain.returncode == 0
    assert loud.output.count("plan: run ") == 4
    assert "plan: run " not in plain.output


def test_verbose_says_what_collect_analyze_and_figures_read_and_why(tmp_path, fake_run):
    """-v adds debug lines to the stages after the sweep too (issue 29): each run file read or left out, the
    analysis's inputs, options and thresholds; the default and -q print none (the figures': test_stage_stamps)."""
    store = tmp_path / "store"
    # bodies that do not sink: the lines are the same, and the saturating fits stop at once instead of chasing
    # a straight line's infinite plateau through 20000 evaluations each (150 of this test's 177 s)
    ids = [fake_run(str(store / "runs"), dict(intruder=i, gamma=g), duration=1.0, depth_rate=0.0)[0]
           for i in ("noring", "ring") for g in (0.2, 0.6)]
    (store / "runs" / "0123456789abcdef.h5").write_bytes(b"not an HDF5 file")
    debug = ("collect: run ", "not a valid run file", "collect: inputs ", "analyze: reading ", " options: ",
             "analyze: intruder=")
    plain = [run_py("collect", "--out", store), run_py("collect", "--out", store, "-q", "--force"),
             run_py("analyze", "--out", store)]
    # the figures stage's -v lines are checked where a test draws them anyway (test_stage_stamps.py): drawing
    # every figure here again would double the cost of this test
    loud = [run_py("collect", "--out", store, "-v", "--force"), run_py("analyze", "--out", store, "-v", "--redo")]
    assert all(p.returncode == 0 for p in plain + loud), plain + loud
    assert plain[1].output == ""
    for p in plain:
        assert not any(d in p.output for d in debug), p.output
    collected, analysed = (p.output for p in loud)
    for rid in ids:
        assert "collect: run %s (intruder=" % rid in collected
    assert collected.count(": ok: read ") == 4 and "collect: inputs " in collected
    assert "0123456789abcdef.h5: not a valid run file, not collected: " in collected
    assert "analyze: reading " in analysed and "analyze: 4 runs on 2 intruder x 2 gamma x 1 seed" in analysed
    assert " options: " in analysed and "final_cycles=" in analysed
    assert "analyze: intruder=noring: depth_floor " in analysed
