"""validation/arm_claims.py: what the one-change campaigns' claims share (issue 26, tests 4 and 5)."""

import json
import os
import sys

import numpy as np
import pytest

from .synthetic_arms import arm_summary

HERE = os.path.dirname(os.path.abspath(__file__))
VALIDATION = os.path.join(os.path.dirname(HERE), "validation")


@pytest.fixture(scope="module")
def C():
    import importlib
    sys.path.insert(0, VALIDATION)
    try:
        importlib.import_module("size_ratio_claims")  # for the command's tests
        return importlib.import_module("arm_claims")
    finally:
        sys.path.remove(VALIDATION)


def _two_arms(C, tilt):
    """Arms "low" and "high" on one bed per seed (2 intruders x 1 Gamma x 8 seeds), tilt passages [arm, ...]."""
    summary = arm_summary([{"intruder_friction": 0.1}, {"intruder_friction": 0.5}], (0.5,), range(1, 9), 10.0,
                          values=dict(tilt_passage_time=tilt))
    return [C.Arm(summary, name, {"intruder_friction": v}, (0.5,), tuple(range(1, 9)))
            for name, v in (("low", 0.1), ("high", 0.5))]


def test_the_stratified_log_rank_pairs_by_seed(C):
    """Within every seed the high arm tilts a little sooner, but the seeds' times spread widely: the
    comparison by seed (the same beds) finds what the pooled one does not."""
    seed_time = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0])
    tilt = np.zeros((2, 2, 1, 8))
    tilt[0] = seed_time + 0.4  # low
    tilt[1] = seed_time        # high
    low, high = _two_arms(C, tilt)
    paired_p, counts = C.logrank_arms(high, low, "noring", "tilt_passage_time", 10.0, stratified=True)
    pooled_p, _ = C.logrank_arms(high, low, "noring", "tilt_passage_time", 10.0, stratified=False)
    assert counts == (8, 8, 8, 8)
    assert paired_p < 0.01 < 0.5 < pooled_p
    # scrambled strata would lose it: the seeds of one arm reversed against the other's
    t1, o1 = C.survival_data(high, "noring", "tilt_passage_time", 10.0)
    t2, o2 = C.survival_data(low, "noring", "tilt_passage_time", 10.0)
    from sinktilt.analysis import paired
    _, scrambled = paired.logrank(np.r_[t1, t2], np.r_[o1, o2], np.r_[np.zeros(8), np.ones(8)],
                                  strata=np.r_[np.arange(8), np.arange(8)[::-1]])
    assert scrambled > paired_p


def test_the_criterion_counts_the_seeds_that_count(C):
    """A seed with a run left out is not one of the arm's seeds, upright or not."""
    rotation = np.full((1, 2, 2, 10), 30.0)
    rotation[:, 0] = 3.0  # the No-ring upright in every run
    included = np.ones((1, 2, 2, 10), int)
    included[0, 1, 0, 9] = 0  # seed 10's Ring run is left out
    summary = arm_summary([{"friction": 0.3}], (0.5, 0.75), range(1, 11), 10.0, included=included,
                          values=dict(max_rotation=rotation))
    arm = C.Arm(summary, "arm", {"friction": 0.3}, (0.5, 0.75), tuple(range(1, 11)))
    line = C.criterion_state(arm, 10, 10, (0.5, 0.75))[1]
    assert "upright 9/9" in line and "9 seeds that count" in line and line.endswith("open (too few seeds yet)")
    assert C.criterion_state(arm, 9, 10, (0.5, 0.75))[1].endswith(": met")
    # once every run has its final outcome (seed 10's run stopped by the watchdog), 9 of 10 is not met
    state, line = C.criterion_state(arm, 10, 10, (0.5, 0.75), final=True)
    assert state == "not met: fewer than 10 seeds upright at every Gamma" and line.endswith(state)


def test_watchdog_stops_are_read_from_every_journal_and_the_latest_end_decides(C, tmp_path):
    from results_schema.exit_status import EXIT_DIVERGED

    def journal(name, *ends):
        os.makedirs(tmp_path / name, exist_ok=True)
        with open(tmp_path / name / "journal.jsonl", "w") as f:
            for run_id, status, time in ends:
                f.write(json.dumps(dict(event="end", run_id=run_id, outcome="ok" if status == 0 else "failed",
                                        exit_status=status, time=time, message="exit status %d" % status)) + "\n")
    journal("here", ("a", 1, "2026-12-01T10:00"), ("b", 0, "2026-12-02T10:00"))
    journal("there", ("a", EXIT_DIVERGED, "2026-12-01T09:00"), ("b", EXIT_DIVERGED, "2026-12-01T09:00"),
            ("c", EXIT_DIVERGED, "2026-12-01T09:00"))
    stopped = C.watchdog_stops([str(tmp_path / "here"), str(tmp_path / "there"), str(tmp_path / "absent")])
    # a: stopped there, failed later here for another reason (rerun); b: stopped there, done later here; c: stopped
    assert sorted(stopped) == ["c"] and stopped["c"].startswith("exit status %d" % EXIT_DIVERGED)
    assert "there" in stopped["c"]


def test_the_command_names_a_bad_argument(C, tmp_path, capsys):
    import size_ratio_claims as S  # validation/ is on the path while the module fixture imports arm_claims
    a_file = tmp_path / "a-file"
    a_file.write_text("")
    for argv, said in (([str(a_file)], "is a file, not a study folder"),
                       ([str(tmp_path / "s"), "--runs-for-seeds", "1,x"], "comma-separated seed numbers"),
                       ([str(tmp_path / "s"), "--runs-for-seeds", "99"], "seed 99 not in the design"),
                       ([str(tmp_path / "s"), "--sources", str(tmp_path / "none")], "is not a study folder"),
                       ([str(tmp_path / "s"), "--figures", str(a_file)], "is a file, not a folder"),
                       ([str(tmp_path / "s"), "--copy-shared", "--runs-for-seeds", "1"], "not allowed with")):
        with pytest.raises(SystemExit) as stop:
            S.main(argv)
        assert stop.value.code == 2 and said in capsys.readouterr().err, argv
