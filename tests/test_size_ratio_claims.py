"""validation/size_ratio_claims.py and sinktilt.analysis.arms on synthetic summaries (issue 26, test 4).

The campaign has not run: these check that the pre-registered tests find
what known numbers hold, that a part is labelled INTERIM, and that the
design, the parts and the shared runs come from the sweep file.
"""

import os
import sys

import numpy as np
import pytest

from sinktilt.analysis import arms as arms_module

from .synthetic_arms import arm_summary

HERE = os.path.dirname(os.path.abspath(__file__))
VALIDATION = os.path.join(os.path.dirname(HERE), "validation")


@pytest.fixture(scope="module")
def S():
    import importlib
    sys.path.insert(0, VALIDATION)
    try:
        module = importlib.import_module("size_ratio_claims")
    finally:
        sys.path.remove(VALIDATION)
    return module


@pytest.fixture
def fast(S, monkeypatch):
    """Fewer permutations: the tests' effects are far from the threshold, and 100 000 take a second each."""
    monkeypatch.setattr(S, "PERMUTATIONS", dict(n_resamples=4000, rng=26))
    return S


def _rotations(noring_by_arm, ring=60.0, sd=3.0, seed=1):
    """R [arm, intruder, gamma, seed] of 3 arms x 2 Gamma x 10 seeds around the given No-ring means."""
    rng = np.random.default_rng(seed)
    r = np.zeros((3, 2, 2, 10))
    r[:, 0] = np.asarray(noring_by_arm, float)[:, None, None] + rng.normal(0.0, sd, (3, 2, 10))
    r[:, 1] = ring + rng.normal(0.0, sd, (3, 2, 10))
    return r


def _line(text, start):
    return next(line for line in text.splitlines() if line.strip().startswith(start))


def test_the_design_is_the_sweep_files(S):
    d = S.design()
    assert d.ratios == [10, 14, 20]
    assert d.gammas == (0.5, 0.75) and d.seeds == tuple(range(1, 11)) and d.duration == 10.0
    assert len(d.records) == 120
    # a part is every arm of its seeds: 3 arms x 2 intruders x 2 Gamma per seed
    assert len(d.part_run_ids("/nonexistent", [1, 2])) == 24


def test_the_d10_arm_shares_run_lengths_runs(S, tmp_path):
    """hypotheses.md: at T = 10 s the D/d = 10 arm's seeds 1-9 are run-length's own runs (the same ids)."""
    d = S.design()
    shared = d.shared_runs(str(tmp_path), [os.path.join(VALIDATION, "run-length")])
    assert len(shared) == 36
    ids = set(run_id for run_id, _ in shared)
    d10 = [r for r in d.records if r.params["grain_diameter"] == 0.004 and r.params["seed"] <= 9]
    assert ids == set(r.run_id for r in d10)
    # copied, the part to run lists them no more; the copies are whole (the run file, and its parameter file
    # where the source keeps one: an archive's are not committed)
    written = S.C.copy_shared(str(tmp_path), shared[:2])
    assert [p for p in written if p.endswith(".h5")] == [str(tmp_path / "runs" / (i + ".h5")) for i, _ in shared[:2]]
    assert not any(p.endswith(".part") for p in os.listdir(tmp_path / "runs"))
    for run_id, source in shared[:2]:
        assert (tmp_path / "runs" / (run_id + ".h5")).read_bytes() == \
            open(os.path.join(source, "runs", run_id + ".h5"), "rb").read()
    assert len(d.part_run_ids(str(tmp_path), list(range(1, 11)))) == 118


def test_a_strong_fall_with_d_over_d_supports_d1_and_meets_the_criterion(fast):
    d = fast.design()
    summary = arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, values=dict(max_rotation=_rotations([30.0, 18.0, 4.0])))
    text = fast.claims(summary, d)
    assert "INTERIM" not in text
    assert _line(text, "D1 the No-ring's R falls").endswith(": supported")
    assert _line(text, "D2 the Ring turns further").endswith(": supported")
    # the Theil-Sen slope: about (4 - 30) / log2(2) = -26 deg per doubling
    slope = float(_line(text, "Theil-Sen slope").split(":")[1].split()[0])
    assert -30.0 < slope < -22.0
    assert _line(text, "D/d = 20         No-ring upright").endswith(": met")
    assert _line(text, "D/d = 10         No-ring upright").endswith(": refuted")
    assert "D1 supported and the criterion met at D/d = 20" in text


def test_no_fall_refutes_d1(fast):
    d = fast.design()
    summary = arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, values=dict(max_rotation=_rotations([25.0, 25.0, 25.0],
                                                                                              seed=4)))
    text = fast.claims(summary, d)
    assert "refuted by the pre-registered rule" in _line(text, "D1 the No-ring's R falls")
    assert "D1 refuted" in _line(text, "what the result decides")


def test_a_missing_run_makes_its_seed_incomplete_and_the_claims_interim(fast):
    d = fast.design()
    included = np.ones((3, 2, 2, 10), int)
    included[2, 1, 0, 9] = 0  # D/d 20's Ring at Gamma 0.5, seed 10
    summary = arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, values=dict(max_rotation=_rotations([30.0, 18.0, 4.0])),
                          included=included)
    text = fast.claims(summary, d)
    assert "INTERIM: design runs without a final outcome yet (not run, not analysed, or to be rerun): D/d = 20 1;" \
        in text
    assert "D/d = 20 (grain_diameter = 0.002): 9 complete seeds of 10" in text
    assert "D/d = 20 Ring Gamma 0.5 seed 10" in text and "the run failed" in text
    assert "INTERIM (descriptive" in _line(text, "D1 the No-ring's R falls")
    # the seed is out of the No-ring's values too: the unit is the seed's bed, all four runs
    assert "9 seeds paired" in text


def test_d5_is_refuted_when_the_no_ring_topples_more(fast):
    d = fast.design()
    r = _rotations([30.0, 18.0, 4.0])
    r[2, 0] = 60.0  # at D/d = 20 the No-ring topples everywhere
    r[2, 1] = 20.0  # and the Ring never
    text = fast.claims(arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, values=dict(max_rotation=r)), d)
    assert _line(text, "D5 the Ring topples").endswith("refuted (the discordant pairs favour the No-ring)")


def test_the_figures_are_written_and_say_interim(fast, tmp_path):
    from PIL import Image
    d = fast.design()
    included = np.ones((3, 2, 2, 10), int)
    included[0, 0, 0, 0] = 0
    passage = np.where(_rotations([30.0, 18.0, 4.0]) > 10.0, 2.0, np.nan)
    summary = arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, included=included,
                          values=dict(max_rotation=_rotations([30.0, 18.0, 4.0]), tilt_passage_time=passage))
    paths = fast.write_figures(str(tmp_path), summary, d)
    assert [os.path.basename(p) for p in paths] == ["fig_size_ratio_survival.png", "fig_size_ratio_rotation.png"]
    for path in paths:
        assert Image.open(path).text["Title"].startswith("INTERIM")


def test_the_empty_campaign_prints_without_a_traceback(S, tmp_path, capsys):
    # no shared study either (their journals are read for the watchdog's stops): nothing outside tmp_path
    (tmp_path / "none").mkdir()
    assert S.main([str(tmp_path / "size-ratio"), "--sources", str(tmp_path / "none")]) == 0
    out = capsys.readouterr().out
    assert "does not exist yet" in out and "INTERIM" in out


def test_an_arm_is_found_by_its_parameters_and_never_guessed():
    summary = arm_summary([{"grain_diameter": 0.004}, {"grain_diameter": 0.002}], (0.5,), (1, 2), 10.0)
    assert arms_module.variant_index(summary, {"grain_diameter": 0.002}) == 1
    assert arms_module.variant_index(summary, {"grain_diameter": 0.003}) is None
    assert arms_module.variant_index(summary, {"friction": 0.3}) is None  # a parameter it does not carry
    twin = arm_summary([{"grain_diameter": 0.004, "friction": 0.3}, {"grain_diameter": 0.004, "friction": 0.5}],
                       (0.5,), (1, 2), 10.0)
    with pytest.raises(ValueError, match="name more parameters"):
        arms_module.variant_index(twin, {"grain_diameter": 0.004})
    # a study of one product: its scalar parameters decide
    single = summary.isel(variant=0).drop_vars("variant").assign_coords(grain_diameter=0.004)
    assert arms_module.variant_index(single, {"grain_diameter": 0.004}) == 0
    arm = arms_module.Arm(single, "one", {"grain_diameter": 0.004}, (0.5,), (1, 2, 3))
    assert arm.complete.tolist() == [True, True, False]  # seed 3 is not in the summary


def test_the_d10_arm_is_friction_yields_control_by_run_id(S):
    """hypotheses.md (both): size-ratio's D/d = 10 arm and friction-yield's control are one set of runs."""
    from orchestrator.sweep_spec import load_sweep_file
    d10 = set(r.run_id for r in S.design().records if r.params["grain_diameter"] == 0.004)
    friction = load_sweep_file(os.path.join(VALIDATION, "friction-yield.toml")).records
    control = set(r.run_id for r in friction if r.params["friction"] == 0.3 and r.params["intruder_friction"] == -1.0
                  and r.params["seed"] <= 10)
    assert len(d10) == 40 and d10 == control


def test_the_permutations_are_the_pre_registered_ones(S):
    """hypotheses.md: the trend test's p from 100 000 resamples with rng = 26 (the tests use fewer, `fast`)."""
    assert S.PERMUTATIONS == dict(n_resamples=100000, rng=26)


def test_the_families_have_their_pre_registered_sizes(fast):
    d = fast.design()
    text = fast.claims(arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d,
                                   values=dict(max_rotation=_rotations([30.0, 18.0, 4.0]))), d)
    assert "family A (Holm over 2)" in text and "family B (Holm over 6)" in text
    for name in ("D1 at Gamma 0.5 alone", "D1 at Gamma 0.75 alone", "D3 ", "D4n ", "D4r ", "D5 "):
        start = text.index("family B (Holm over 6)")
        assert name in text[start:text.index("secondary (secondary")], name


def test_a_rise_with_d_over_d_refutes_d1_and_a_reversed_foundation_refutes_d2(fast):
    d = fast.design()
    r = _rotations([5.0, 18.0, 30.0])  # the No-ring turns more on finer beds: the other way
    r[2, 1] = r[2, 0] - 20.0  # and at D/d = 20 the Ring turns less than the No-ring
    text = fast.claims(arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, values=dict(max_rotation=r)), d)
    assert "refuted by the pre-registered rule" in _line(text, "D1 the No-ring's R falls")
    assert "refuted by the pre-registered rule" in _line(text, "D2 the Ring turns further")
    # the secondary Mann-Whitney keeps its direction: D/d 20 < 10 is not shown when 20 turns more
    assert float(_line(text, "No-ring R, D/d = 20 < D/d = 10").split("p = ")[1].split()[0]) > 0.9


def test_d5_is_supported_when_the_ring_topples_more(fast):
    d = fast.design()
    r = _rotations([30.0, 18.0, 4.0], ring=60.0)
    text = fast.claims(arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, values=dict(max_rotation=r)), d)
    assert _line(text, "D5 the Ring topples").endswith(": supported")
    # D3 has no pre-registered refutation rule: without an effect it is not shown, not refuted
    assert "not shown (Holm p >= 0.05" in _line(text, "D3 D/d changes the Ring's R")


def test_a_run_the_watchdog_stopped_is_final_and_its_seed_does_not_count(fast):
    """hypotheses.md: such a run is a result of the model, not rerun; its seed then does not count in the arm."""
    d = fast.design()
    included = np.ones((3, 2, 2, 10), int)
    included[1, 0, 1, 4] = 0  # D/d = 14's No-ring at Gamma 0.75, seed 5
    summary = arm_summary(d.arms, d.gammas, d.seeds, 10.0, design=d, included=included,
                          values=dict(max_rotation=_rotations([30.0, 18.0, 4.0])))
    run_id = str(summary["run_id"].values[1, 0, 1, 4])
    stopped = {run_id: "exit status 4 (the run diverged and its watchdog stopped it): a wall was reached"}
    text = fast.claims(summary, d, stopped=stopped)
    assert "INTERIM" not in text
    assert _line(text, "D1 the No-ring's R falls").endswith(": supported")
    assert "D/d = 14 (grain_diameter = 0.00285714): 9 complete seeds of 10" in text
    assert "the watchdog stopped it, not rerun, its seed does not count in the arm: exit status 4" in text
    assert run_id not in fast.design().part_run_ids("/nonexistent", [5], stopped=stopped)
    # the same run failed for another reason: it is rerun, and the claims wait for it
    assert "INTERIM: design runs without a final outcome yet" in fast.claims(summary, d)
