"""validation/friction_yield_claims.py on synthetic summaries (issue 26, test 5).

The campaign has not run: these check that each pre-registered test of
``validation/friction-yield/hypotheses.md`` finds what known numbers hold
(and says "refuted" where they hold nothing), that a part is labelled
INTERIM, that F7's own rules (refuted whatever the p when the discordant
pairs favour mu_i 0.5; not testable without a discordant pair) are kept,
and that the design, the parts and the shared runs come from the sweep
file.
"""

import os
import re
import shutil
import sys

import numpy as np
import pytest
from scipy import stats

from .synthetic_arms import arm_summary

HERE = os.path.dirname(os.path.abspath(__file__))
VALIDATION = os.path.join(os.path.dirname(HERE), "validation")
#: the arms' places on the summaries' variant axis: the sweep's order of products
CONTROL, LOW, HIGH, BED = range(4)
NORING, RING = 0, 1
SHAPE = (4, 2, 2, 11)


@pytest.fixture(scope="module")
def F():
    """The script as a module, imported with validation/ on the path only while importing (as tests/test_validation.py)."""
    import importlib
    sys.path.insert(0, VALIDATION)
    try:
        return importlib.import_module("friction_yield_claims")
    finally:
        sys.path.remove(VALIDATION)


@pytest.fixture(scope="module")
def d(F):
    return F.design()


def _rotations(noring_by_arm, ring_by_arm=(60.0,) * 4, spread=3.0, seed=1):
    """R [arm, intruder, gamma, seed] around the given means per arm, uniform within +- ``spread`` (no ties)."""
    rng = np.random.default_rng(seed)
    r = np.zeros(SHAPE)
    r[:, NORING] = np.asarray(noring_by_arm, float)[:, None, None] + rng.uniform(-spread, spread, (4, 2, 11))
    r[:, RING] = np.asarray(ring_by_arm, float)[:, None, None] + rng.uniform(-spread, spread, (4, 2, 11))
    return r


def _summary(d, included=None, **values):
    return arm_summary(d.arms, d.gammas, d.seeds, d.duration, values=values, included=included, design=d)


def _line(text, start):
    """The first line of ``text`` starting (after its indent) with ``start``."""
    return next(line for line in text.splitlines() if line.strip().startswith(start))


def _detail(text, start):
    """The line after a test's line: its numbers."""
    lines = text.splitlines()
    k = next(i for i, line in enumerate(lines) if line.strip().startswith(start))
    return lines[k + 1]


def _p(line):
    """The first (raw) p of a test's line."""
    return float(re.search(r": p = ([0-9.e+-]+)", line).group(1))


def _criterion(text, arm):
    return next(line for line in text.splitlines() if line.strip().startswith(arm) and "No-ring upright" in line)


# ------------------------------------------------------------------------------------------------ the design
def test_the_design_is_the_sweep_files(F, d):
    assert d.names == ["control", "mu_i 0.1", "mu_i 0.5", "bed 0.5"]
    assert d.arms == [dict(friction=0.3, intruder_friction=-1.0), dict(friction=0.3, intruder_friction=0.1),
                      dict(friction=0.3, intruder_friction=0.5), dict(friction=0.5, intruder_friction=0.3)]
    assert d.gammas == (0.5, 0.75) and d.seeds == tuple(range(1, 12)) and d.duration == 10.0
    assert len(d.records) == 176


def test_a_sweep_with_other_arms_is_refused(F, tmp_path):
    text = open(F.SWEEP).read().replace("friction = [0.5]", "friction = [0.4]")
    other = tmp_path / "friction-yield.toml"
    other.write_text(text)
    with pytest.raises(ValueError, match="that hypotheses.md does not have"):
        F.design(str(other))


def test_a_part_is_every_arm_of_its_seeds(F, d, tmp_path, capsys):
    study = str(tmp_path / "friction-yield")
    none = str(tmp_path / "none")  # no shared study: nothing read outside tmp_path
    os.makedirs(none)
    assert F.main([study, "--runs-for-seeds", "1", "--sources", none]) == 0
    ids = capsys.readouterr().out.strip().split(",")
    # 4 arms x 2 intruders x 2 Gamma
    assert len(ids) == 16 and len(set(ids)) == 16
    assert set(ids) == set(r.run_id for r in d.records if r.params["seed"] == 1)
    # a run file that validates is done: the part lists it no more (run-length holds the control's seed 1)
    control = next(i for i in ids if i in set(d.arm_run_ids(d.arms[d.names.index("control")])))
    os.makedirs(os.path.join(study, "runs"))
    shutil.copy(os.path.join(VALIDATION, "run-length", "runs", control + ".h5"), os.path.join(study, "runs"))
    assert F.main([study, "--runs-for-seeds", "1,2", "--sources", none]) == 0
    assert len(capsys.readouterr().out.strip().split(",")) == 31
    # an empty file of another id is not a run: it stays in the part
    open(os.path.join(study, "runs", ids[-1] + ".h5"), "w").close()
    assert F.main([study, "--runs-for-seeds", "1,2", "--sources", none]) == 0
    assert len(capsys.readouterr().out.strip().split(",")) == 31


def test_the_control_shares_run_lengths_runs(F, d, tmp_path):
    """hypotheses.md: at T = 10 s the control's seeds 1-9 are run-length's own runs (the same ids)."""
    shared = d.shared_runs(str(tmp_path), [os.path.join(VALIDATION, "run-length")])
    control = [r.run_id for r in d.records if r.params["intruder_friction"] == -1.0 and r.params["seed"] <= 9]
    assert len(shared) == 36
    assert set(run_id for run_id, _ in shared) == set(control)
    # the first source that holds a run gives it: a study built here, then run-length
    first = tmp_path / "first"
    os.makedirs(first / "runs")
    shutil.copy(os.path.join(VALIDATION, "run-length", "runs", control[0] + ".h5"), first / "runs")
    (first / "runs" / (control[1] + ".h5")).write_bytes(b"")  # not a run file: the next source gives it
    sources = dict(d.shared_runs(str(tmp_path), [str(first), os.path.join(VALIDATION, "run-length")]))
    assert sources[control[0]] == str(first) and sources[control[1]] == os.path.join(VALIDATION, "run-length")


def test_copy_shared_copies_a_run_another_study_holds(F, d, tmp_path, capsys):
    control_seed_1 = next(r.run_id for r in d.records if r.params["intruder_friction"] == -1.0
                          and r.params["seed"] == 1)
    source = tmp_path / "size-ratio"
    (source / "runs").mkdir(parents=True)
    original = os.path.join(VALIDATION, "run-length", "runs", control_seed_1 + ".h5")
    shutil.copy(original, source / "runs")
    (source / "runs" / (control_seed_1 + ".json")).write_text('{"out": "elsewhere"}')
    study = str(tmp_path / "friction-yield")
    assert F.main([study, "--copy-shared", "--sources", str(source)]) == 0
    assert "1 shared runs copied" in capsys.readouterr().out
    assert open(os.path.join(study, "runs", control_seed_1 + ".h5"), "rb").read() == open(original, "rb").read()
    # the run file alone: the source's parameter file names the source's paths
    assert os.listdir(os.path.join(study, "runs")) == [control_seed_1 + ".h5"]
    assert F.main([study, "--runs-for-seeds", "1", "--sources", str(source)]) == 0
    assert len(capsys.readouterr().out.strip().split(",")) == 15


# ------------------------------------------------------------------------------------------------ family A
def test_a_strong_intruder_friction_effect_supports_f1(F, d):
    text = F.claims(_summary(d, max_rotation=_rotations([20.0, 10.0, 35.0, 20.0])), d)
    assert "INTERIM" not in text
    assert _line(text, "F1: a more frictional").endswith(": supported")
    # every one of the 11 differences positive: the smallest one-sided exact p, 1/2^11
    assert _p(_line(text, "F1: a more frictional")) == pytest.approx(2.0 ** -11, rel=0.01)
    hl = float(re.search(r"Hodges-Lehmann ([+-][0-9.]+) deg", _detail(text, "F1: a more frictional")).group(1))
    assert 22.0 < hl < 28.0
    assert "two-sided p = 9.8e-04 (secondary)" in _detail(text, "F1: a more frictional")
    decides = _line(text, "what the result decides")
    assert "F1 supported" in decides
    # mu_i 0.1's No-ring is within 3 deg of 10 in every run: 2+ past 10 deg, the criterion is refuted there
    assert _criterion(text, "mu_i 0.1").endswith(": refuted")
    assert decides.endswith("the criterion at mu_i 0.1: refuted")


def test_f1_with_the_criterion_met_at_mu_i_0_1_names_the_next_question(F, d):
    text = F.claims(_summary(d, max_rotation=_rotations([20.0, 4.0, 35.0, 20.0])), d)
    assert _criterion(text, "mu_i 0.1").endswith(": met")
    assert "F1 supported" in _line(text, "what the result decides")
    assert "the criterion at mu_i 0.1: met; the next question" in _line(text, "what the result decides")


def test_a_strong_bed_friction_effect_supports_f2(F, d):
    text = F.claims(_summary(d, max_rotation=_rotations([25.0, 25.0, 25.0, 5.0])), d)
    assert _line(text, "F2: a bed of higher friction").endswith(": supported")
    assert "refuted by the pre-registered rule" in _line(text, "F1: a more frictional")
    decides = [line for line in text.splitlines() if line.startswith("what the result decides")]
    assert len(decides) == 1 and "F2 supported" in decides[0]
    # the bed arm's No-ring upright everywhere, the control's nowhere
    assert _criterion(text, "bed 0.5").endswith(": met") and _criterion(text, "control").endswith(": refuted")


def test_f1_the_other_way_is_refuted_and_seen_in_the_two_sided_p(F, d):
    text = F.claims(_summary(d, max_rotation=_rotations([20.0, 35.0, 10.0, 20.0])), d)
    assert "refuted by the pre-registered rule" in _line(text, "F1: a more frictional")
    assert _p(_line(text, "F1: a more frictional")) > 0.99
    assert "two-sided p = 9.8e-04 (secondary)" in _detail(text, "F1: a more frictional")


def test_no_effect_refutes_f1_and_f2(F, d):
    r = _rotations([25.0] * 4, spread=8.0)
    # mu_i 0.5: mu_i 0.1's values moved by differences of alternating sign, 0.1 to 1.1 deg (W+ = 36 of 66)
    r[HIGH, NORING] = r[LOW, NORING] + 0.1 * np.arange(1, 12) * (-1.0) ** np.arange(11)
    # the bed arm: the control's values on other seeds, 0.01 deg above (U = 66 of 121)
    r[BED, NORING] = r[CONTROL, NORING][:, ::-1] + 0.01
    text = F.claims(_summary(d, max_rotation=r), d)
    assert _p(_line(text, "F1: a more frictional")) > 0.2 and _p(_line(text, "F2: a bed of higher friction")) > 0.2
    assert "refuted by the pre-registered rule" in _line(text, "F1: a more frictional")
    assert "refuted by the pre-registered rule" in _line(text, "F2: a bed of higher friction")
    assert "F1 and F2 refuted" in _line(text, "what the result decides")


# ------------------------------------------------------------------------------------------------ interim
def test_a_run_left_out_makes_its_seed_incomplete_and_the_claims_interim(F, d):
    included = np.ones(SHAPE, int)
    included[HIGH, RING, 0, 10] = 0  # mu_i 0.5's Ring at Gamma 0.5, seed 11
    summary = _summary(d, included=included, max_rotation=_rotations([20.0, 10.0, 35.0, 20.0]))
    text = F.claims(summary, d)
    assert "INTERIM: design runs without a final outcome yet (not run, not analysed, or to be rerun): mu_i 0.5 1;" \
        in text
    assert "mu_i 0.5 (friction = 0.3, intruder_friction = 0.5): 10 complete seeds of 11" in text
    run_id = summary["run_id"].values[HIGH, RING, 0, 10]
    assert "  mu_i 0.5 Ring Gamma 0.5 seed 11 (%s): the run failed" % run_id in text
    assert _line(text, "F1: a more frictional").endswith(
        "INTERIM (descriptive; confirmatory once each run of the 11 seeds has a final outcome)")
    # the No-ring's seed 11 is out too: the unit is the seed's bed, all four of its runs
    assert _detail(text, "F1: a more frictional").strip().startswith("10 seeds paired")
    assert "INTERIM (nothing is decided" in _line(text, "what the result decides")
    assert "supported" not in text


def test_the_empty_campaign_prints_without_a_traceback(F, tmp_path, capsys):
    (tmp_path / "none").mkdir()
    assert F.main([str(tmp_path / "friction-yield"), "--sources", str(tmp_path / "none")]) == 0
    out = capsys.readouterr().out
    assert "does not exist yet" in out and "INTERIM: design runs without a final outcome yet" in out
    assert "control 44, mu_i 0.1 44, mu_i 0.5 44, bed 0.5 44" in out
    assert "INTERIM (nothing is decided" in out


# ------------------------------------------------------------------------------------------------ family B
def test_family_b_reads_each_gamma_alone(F, d):
    r = _rotations([20.0, 10.0, 10.0, 20.0])
    r[HIGH, NORING, 1] += 25.0  # mu_i 0.5 turns further at Gamma 0.75 only
    text = F.claims(_summary(d, max_rotation=r), d)
    assert _line(text, "F1 at Gamma 0.75 alone").endswith(": supported")
    assert "refuted by the pre-registered rule" in _line(text, "F1 at Gamma 0.5 alone")
    # the Gamma first
    assert text.index("F1 at Gamma 0.75 alone") < text.index("F1 at Gamma 0.5 alone")


# ------------------------------------------------------------------------------------------------ family C
def test_f6_finds_a_bed_that_holds_the_body_higher_in_mm(F, d):
    rng = np.random.default_rng(3)
    immersion = 0.020 + rng.uniform(-0.001, 0.001, SHAPE)
    immersion[BED] -= 0.010
    text = F.claims(_summary(d, max_rotation=_rotations([20.0] * 4), final_immersion=immersion,
                             final_depth=np.full(SHAPE, 0.030)), d)
    # the depth beside the immersion, per arm and intruder, in mm
    assert "depth (mm) median 30.0 (30.0 to 30.0, 11 seeds)" in _line(text, "No-ring  R (deg)")
    for label in ("F6n", "F6r"):
        assert _line(text, label + ":").endswith(": supported")
        shift = float(re.search(r"Hodges-Lehmann shift ([+-][0-9.]+) mm", _detail(text, label + ":")).group(1))
        assert -11.0 < shift < -9.0
    # F5 has no pre-registered refutation rule: not shown, not refuted
    assert "not shown (Holm p >= 0.05" in _line(text, "F5n:")


def test_f7_is_refuted_whatever_the_p_when_the_pairs_favour_mu_i_0_5(F, d):
    r = _rotations([20.0, 20.0, 20.0, 20.0])
    r[HIGH, NORING, :, :6] = 5.0  # mu_i 0.5's No-ring upright in 12 of the 22 (seed, Gamma) pairs, mu_i 0.1's in none
    text = F.claims(_summary(d, max_rotation=r), d)
    line = _line(text, "F7:")
    # 12 discordant pairs all one way: p = 2 / 2^12, well below Holm's threshold in a family of 7
    assert _p(line) == pytest.approx(2.0 ** -11, rel=0.01)
    assert line.endswith(": refuted (the discordant pairs favour mu_i 0.5)")
    assert "mu_i 0.1 only 0, mu_i 0.5 only 12" in _detail(text, "F7:")


def test_f7_is_supported_when_the_pairs_favour_mu_i_0_1(F, d):
    r = _rotations([20.0, 20.0, 20.0, 20.0])
    r[LOW, NORING, :, :6] = 5.0
    text = F.claims(_summary(d, max_rotation=r), d)
    assert _line(text, "F7:").endswith(": supported")


def test_f7_without_a_discordant_pair_is_not_testable(F, d):
    text = F.claims(_summary(d, max_rotation=_rotations([20.0] * 4)), d)
    assert _line(text, "F7:").endswith(": not testable (no discordant pair)")


# ------------------------------------------------------------------------------------------------ secondary
def test_the_secondary_tests_find_a_trend_a_slip_and_a_time(F, d):
    r = _rotations([20.0, 10.0, 35.0, 20.0], ring_by_arm=(40.0, 5.0, 5.0, 20.0))
    slip = np.full(SHAPE, 0.6) + np.random.default_rng(5).uniform(-0.05, 0.05, SHAPE)
    slip[BED] -= 0.4
    tilt = np.full(SHAPE, np.nan)
    tilt[HIGH, RING] = 1.0 + np.random.default_rng(6).uniform(0.0, 1.0, (2, 11))  # mu_i 0.5's Ring tilts; 0.1's never
    tilt[CONTROL, RING] = 2.0  # the control's Ring tilts, the bed arm's never
    text = F.claims(_summary(d, max_rotation=r, surface_slip_ratio=slip, tilt_passage_time=tilt), d)
    # every seed in the predicted order mu_i 0.1 < control < mu_i 0.5: Page's L at its largest
    page = _line(text, "Page's trend of the No-ring's R")
    assert _p(page) < 1e-4 and "11 seeds complete in all three arms" in _detail(text, "Page's trend of the No-ring")
    assert _p(_line(text, "Page's trend of the Ring's R")) > 0.05
    # 11 against 11 wholly apart: two-sided p = 2 / C(22, 11)
    for gamma in ("0.5", "0.75"):
        assert _p(_line(text, "the bed's surface slip ratio at Gamma %s," % gamma)) == pytest.approx(
            2.0 / 705432, rel=0.02)
    assert _p(_line(text, "Ring time to tilt (R past 10 deg), mu_i 0.5 vs mu_i 0.1: log-rank, stratified")) < 1e-3
    assert _p(_line(text, "Ring time to tilt (R past 10 deg), bed 0.5 vs control: log-rank, unstratified")) < 1e-3
    assert "events 22 of 22 vs 0 of 22 runs" in _detail(text, "Ring time to tilt (R past 10 deg), mu_i 0.5")
    # the foundation's contrast: the Ring turns further than the No-ring in the control (20 vs 10), not at mu_i 0.5
    assert _p(_line(text, "the foundation's contrast in control")) < 1e-3
    assert _p(_line(text, "the foundation's contrast in mu_i 0.5")) > 0.99
    # on runs: mu_i 0.5's No-ring upright in none of its 22, mu_i 0.1's (10 +- 3 deg) in some
    upright_low = int(np.sum(r[LOW, NORING] < 10.0))
    assert 0 < upright_low < 22
    assert _detail(text, "No-ring upright, mu_i 0.5 vs mu_i 0.1").strip() == "0 of 22 vs %d of 22 runs" % upright_low
    assert _p(_line(text, "No-ring upright, mu_i 0.5 vs mu_i 0.1: Fisher on runs (runs, not seeds)")) == \
        pytest.approx(stats.fisher_exact([[0, 22], [upright_low, 22 - upright_low]])[1], rel=0.05)


# ------------------------------------------------------------------------------------------------ figures
def test_the_figures_are_written_and_say_interim_while_interim(F, d, tmp_path):
    from PIL import Image
    r = _rotations([20.0, 10.0, 35.0, 20.0])
    tilt = np.where(r > 10.0, 2.0, np.nan)
    names = ["fig_friction_yield_survival.png", "fig_friction_yield_rotation.png"]
    included = np.ones(SHAPE, int)
    included[BED, NORING, 1, 0] = 0
    paths = F.write_figures(str(tmp_path / "part"), _summary(d, included, max_rotation=r, tilt_passage_time=tilt), d)
    assert [os.path.basename(p) for p in paths] == names
    for path in paths:
        assert Image.open(path).text["Title"].startswith("INTERIM")
    paths = F.write_figures(str(tmp_path / "whole"), _summary(d, max_rotation=r, tilt_passage_time=tilt), d)
    for path in paths:
        assert Image.open(path).text["Title"].startswith("friction-yield: ")


def test_a_bed_that_turns_the_no_ring_more_refutes_f2(F, d):
    # the stronger bed's No-ring turns further: F2's one-sided "less" must not find it
    text = F.claims(_summary(d, max_rotation=_rotations([20.0, 20.0, 20.0, 35.0])), d)
    assert _p(_line(text, "F2: a bed of higher friction")) > 0.9
    assert "refuted by the pre-registered rule" in _line(text, "F2: a bed of higher friction")


def test_the_families_have_their_pre_registered_sizes(F, d):
    text = F.claims(_summary(d, max_rotation=_rotations([20.0, 10.0, 35.0, 20.0])), d)
    assert "family A (Holm over 2)" in text and "family C (Holm over 7)" in text
    assert "family B, the issue's one Gamma (0.75) and the other (Holm over 4)" in text
    family_c = text[text.index("family C (Holm over 7)"):text.index("the secondary tests (secondary")]
    for label in ("F3:", "F4:", "F5n:", "F5r:", "F6n:", "F6r:", "F7:"):
        assert "\n  %s" % label in family_c, label
