"""The gentle stop: ``kill -USR1`` lets the running runs finish and starts no more (real YADE, tiny beds)."""

import json
import os
import signal
import subprocess
import sys
import time

from orchestrator import drain
from orchestrator.journal import read_journal

from .conftest import run_py
from .tiny_beds import base_toml

HERE = os.path.dirname(os.path.abspath(__file__))
RUN_PY = os.path.join(os.path.dirname(HERE), "run.py")


def _journal(folder):
    # the sweep may be writing a line: read_journal leaves a half-written last line out
    return read_journal(os.path.join(folder, "journal.jsonl"))


def _start_and_ask(tmp_path, sweep, out, *argv):
    """Start ``run.py ARGV`` on ``sweep``, send the gentle stop once a run has started; (status, log text)."""
    log = open(tmp_path / "sweep.log", "w")
    proc = subprocess.Popen([sys.executable, RUN_PY] + list(argv) + ["--sweep", str(sweep), "--out", str(out),
                            "--jobs", "1", "--timeout", "0"], stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        deadline = time.time() + 300
        while time.time() < deadline:
            if any(e["event"] == "start" for e in _journal(out)):
                break
            assert proc.poll() is None, (tmp_path / "sweep.log").read_text()
            time.sleep(0.2)
        assert not any(e["event"] == "end" for e in _journal(out)), "the first run ended before it was asked"
        os.kill(proc.pid, drain.SIGNAL)
        status = proc.wait(timeout=600)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        log.close()
    return status, (tmp_path / "sweep.log").read_text(), proc.pid


def test_usr1_finishes_the_running_run_and_starts_no_more(tmp_path):
    sweep = tmp_path / "drain.toml"
    sweep.write_text('title = "drain: 3 tiny runs, one at a time"\n' + base_toml(duration=0.3) +
                     '[product]\nintruder = ["noring"]\ngamma = [0.2, 0.3, 0.4]\n')
    out = tmp_path / "study"
    status, text, pid = _start_and_ask(tmp_path, sweep, out, "sweep")
    assert status == drain.EXIT_STATUS, text
    assert "kill -USR1 %d" % pid in text
    assert "stopped gently: the running runs finished, 2 were not started" in text
    entries = _journal(out)
    ends = [e for e in entries if e["event"] == "end"]
    assert len(ends) == 1 and ends[0]["outcome"] == "ok"  # the running run finished as it would have
    assert len([e for e in entries if e["event"] == "start"]) == 1
    last = entries[-1]
    assert last["event"] == "sweep_end" and last["outcome"] == drain.SWEEP_OUTCOME and last["not_started"] == 2
    # one run file (every run's parameter file is written before the first starts)
    assert [n for n in os.listdir(out / "runs") if n.endswith(".h5")] == [ends[0]["run_id"] + ".h5"]
    with open(out / "failures.json") as f:
        assert json.load(f) == []  # a run left unstarted is no failure
    # the same command resumes with the two it left
    again = run_py("sweep", "--sweep", sweep, "--out", out, "--jobs", "1", "--timeout", "0")
    assert again.returncode == 0, again.output
    assert "1 done, 2 to run" in again.output


def test_a_stop_asked_for_after_the_last_run_started_ends_run_py_all_after_the_sweep(tmp_path):
    """Every run started already: they all finish, and no later stage (collect, analyze, ...) starts."""
    sweep = tmp_path / "one.toml"
    sweep.write_text('title = "drain: one tiny run"\n' + base_toml(duration=0.3) +
                     '[product]\nintruder = ["noring"]\ngamma = [0.3]\n')
    out = tmp_path / "study"
    status, text, _ = _start_and_ask(tmp_path, sweep, out, "all")
    assert status == drain.EXIT_STATUS, text
    assert [e["outcome"] for e in _journal(out) if e["event"] == "end"] == ["ok"]
    assert not os.path.exists(out / "study.nc"), "collect ran after the stop"


def test_listening_restores_the_handler_and_forgets_the_request():
    before = signal.getsignal(drain.SIGNAL)
    with drain.listening():
        assert not drain.requested()
        os.kill(os.getpid(), drain.SIGNAL)
        deadline = time.time() + 5
        while not drain.requested() and time.time() < deadline:
            time.sleep(0.01)
        assert drain.requested()
    assert not drain.requested() and signal.getsignal(drain.SIGNAL) == before
