"""The report: written from the store alone, complete, deterministic."""

import hashlib
import json
import os
import re

import pytest
import xarray as xr

from sinktilt import plots
from sinktilt.plots import report
from sinktilt.plots.compare import compare
from sinktilt.plots.data import MissingInputError
from sinktilt.plots.markdown_html import to_html
from sinktilt.plots.paper_values import PAPER_VALUES

from tests.test_figures_store import FAILED, copy_store, figure_store, write_store  # noqa: F401


def _read(path):
    with open(path, "rb") as fh:
        return fh.read()


@pytest.fixture(scope="module")
def written(figure_store):
    out_dir, _ = figure_store
    md = report.write_report(out_dir)
    return out_dir, md, _read(md).decode("utf-8")


def test_report_files_exist(written):
    out_dir, md, text = written
    assert md == os.path.join(out_dir, "report.md")
    assert os.path.getsize(md) > 1000
    html = os.path.join(out_dir, "report.html")
    assert os.path.getsize(html) > 1000
    page = _read(html).decode("utf-8")
    assert page.startswith("<!DOCTYPE html>") and "<table>" in page


def test_report_shows_every_figure_that_exists(written):
    out_dir, md, text = written
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    from sinktilt.plots.style import read_not_drawn
    not_drawn = read_not_drawn(out_dir)
    # every figure and the animation is shown, or the report says why it was not drawn
    assert len(images) + len(not_drawn) == len(plots.FIGURES) + 1
    for rel in images:
        assert os.path.exists(os.path.join(out_dir, rel)), rel
    for reason in not_drawn.values():
        assert "Not drawn: %s" % reason.rstrip(".") in text
    page = _read(os.path.join(out_dir, "report.html")).decode("utf-8")
    assert page.count("<img ") == len(images)


def test_report_compares_every_paper_value(written):
    out_dir, md, text = written
    for entry in PAPER_VALUES.values():
        assert entry.quantity in text, entry.key
    # known answers of the hand-built store: onset 0.3 (paper 0.3), plateau 0.7 (paper 0.75)
    from sinktilt.plots.data import load_store
    rows = dict((r["key"], r) for r in compare(*load_store(out_dir)))
    assert rows["onset_noring"]["this"] == "0.3" and rows["onset_noring"]["difference"] == "+0"
    assert rows["plateau_noring"]["difference"] == "-0.05"
    assert rows["plateau_ring"]["difference"] == "agrees"      # no Ring plateau in the store
    assert rows["tilt_noring_max"]["difference"] == "0 (inside)"  # No-ring stays below 5°
    assert rows["tilt_ring_2d"]["difference"].endswith("(outside)")  # 70° is not 80-90°
    # Ring below No-ring at every Γ above the onset except 1.2, where both are fully sunk
    assert rows["ring_sinks_less"]["this"] == "less at 4, equal within the spread at 1, more at 0 of 5 Γ"
    assert rows["ring_sinks_less"]["difference"] == "partly"


def test_report_names_what_failed(written):
    out_dir, md, text = written
    from sinktilt.plots.data import load_store
    study = load_store(out_dir)[0]
    failed_id = str(study["run_id"].sel(intruder=FAILED[0], gamma=FAILED[1], seed=FAILED[2]).values)
    section = text.split("## What failed", 1)[1].split("\n## ", 1)[0]
    assert failed_id in section
    assert "runs/%s.log" % failed_id in section
    assert "1 of 24 runs did not complete" in section


def test_report_provenance(written):
    out_dir, md, text = written
    section = text.split("## Provenance", 1)[1]
    assert "2023.02a" in section and "0123456789abcdef" in section
    assert "| grain_diameter | 0.004 |" in section
    assert re.search(r"\| gamma \| 0\.2, 0\.4, 0\.6, 0\.8, 1\.0, 1\.2 \|", section)


def test_report_is_deterministic(written, tmp_path):
    out_dir, md, text = written
    again = copy_store(out_dir, str(tmp_path / "again"))
    # the same figures too, so that only the report could differ
    import shutil
    shutil.copytree(os.path.join(out_dir, "figures"), os.path.join(again, "figures"))
    md2 = report.write_report(again)
    assert hashlib.sha256(_read(md2)).hexdigest() == hashlib.sha256(text.encode("utf-8")).hexdigest()
    assert _read(os.path.join(again, "report.html")) == _read(os.path.join(out_dir, "report.html"))


def test_report_without_figures_says_so(tmp_path):
    out_dir = write_store(str(tmp_path / "nofig"), snapshots=False)
    text = _read(report.write_report(out_dir)).decode("utf-8")
    assert text.count("Not generated") == len(plots.FIGURES) + 1  # and the animation


def test_report_missing_summary_is_named(tmp_path):
    out_dir = write_store(str(tmp_path / "nosum"), snapshots=False)
    os.remove(os.path.join(out_dir, "summary.nc"))
    with pytest.raises(MissingInputError) as err:
        report.write_report(out_dir)
    assert "summary.nc" in str(err.value)


def test_report_with_one_intruder(tmp_path):
    out_dir = write_store(str(tmp_path / "one"), intruders=("noring",), snapshots=False)
    text = _read(report.write_report(out_dir)).decode("utf-8")
    rows = [line for line in text.splitlines() if line.startswith("| Ring sinks less")]
    assert rows and "needs both intruders" in rows[0]


def test_excluded_runs_as_records(tmp_path):
    out_dir = write_store(str(tmp_path / "ex"), snapshots=False)
    path = os.path.join(out_dir, "summary.nc")
    with xr.open_dataset(path) as ds:
        summary = ds.load()
    summary.attrs["excluded_runs"] = json.dumps([{"run_id": "abc", "intruder": "ring", "gamma": 0.2, "seed": 2,
                                                  "status": "failed", "reason": "status 'failed'"}])
    summary.to_netcdf(path)
    text = _read(report.write_report(out_dir)).decode("utf-8")
    assert "abc (gamma 0.2, intruder ring, seed 2): status 'failed'" in text


def test_markdown_conversion():
    page = to_html("# T\n\nsome **bold**, `a|b` and [link](x.pdf)\n\n| h | i |\n|---|---|\n| 1 \\| 2 | 3 |\n\n"
                   "- one\n- two\n\n![cap](figures/a.png)\n")
    assert "<h1>T</h1>" in page
    assert "<strong>bold</strong>" in page and "<code>a|b</code>" in page and '<a href="x.pdf">link</a>' in page
    assert "<td>1 | 2</td><td>3</td>" in page
    assert page.count("<li>") == 2
    assert '<img src="figures/a.png" alt="cap">' in page
    assert "<script" not in to_html("<script>alert(1)</script>")


def test_report_maps_every_shape_and_gamma_with_its_seeds_regimes(written):
    """The regime map section: one row per intruder shape and Γ, its tilted count from the summary's regimes."""
    out_dir, md, text = written
    section = text.split("## The regime map", 1)[1].split("\n## ", 1)[0]
    rows = [line.split(" | ") for line in section.splitlines() if re.match(r"\| [0-9.]+ \| ", line)]
    with xr.open_dataset(os.path.join(out_dir, "summary.nc")) as s:
        regimes = s["regime"].load()
    intruders = [i for i in regimes.intruder.values if str(i) != "none"]
    assert len(rows) == len(intruders) * regimes.sizes["gamma"]
    flat = [r for r in rows if r[1] == "flat base (no feet)"]
    for row, gamma in zip(flat, regimes.gamma.values):
        seeds = [str(v) for v in regimes.sel(intruder="noring", gamma=gamma).values if str(v)]
        toppled = sum(v == "topples" for v in seeds)
        assert row[2] == "%g" % gamma and row[5] == "%d/%d" % (toppled, len(seeds)), row


def test_report_leaves_cells_without_a_judged_run_out_of_the_map(written):
    """A campaign in progress: a shape and Γ with no judged run is left out of the table, and counted."""
    from sinktilt.plots import report
    out_dir, md, text = written
    with xr.open_dataset(os.path.join(out_dir, "study.nc")) as st, \
            xr.open_dataset(os.path.join(out_dir, "summary.nc")) as su:
        study, summary = st.load(), su.load()
    full = report._regime_map(study, summary)
    first = summary.gamma.values[0]
    regime = summary["regime"].copy()
    regime.loc[dict(intruder="noring", gamma=first)] = ""
    summary["regime"] = regime
    partial = report._regime_map(study, summary)

    def rows(lines):
        return [line for line in lines if re.match(r"\| [0-9.]+ \| ", line)]
    assert len(rows(partial)) == len(rows(full)) - 1
    cells = len(rows(full))
    assert "1 of the %d cells (shape and Γ) have no judged run yet" % cells in "\n".join(partial)
    assert not any("no judged run yet" in line for line in full)


def test_report_of_an_older_summary_says_it_lacks_the_rotation_rate(written):
    """The hand-built summary predates final_rotation_rate: the section says so instead of failing."""
    _, _, text = written
    section = text.split("## Are the rotations still changing at the end?", 1)[1].split("\n## ", 1)[0]
    assert "`summary.nc` lacks `final_rotation_rate`" in section


def _turning_store(out_dir, rate, duration=4.0):
    """A synthetic study whose every run turns at ``rate`` deg/s under a cyclic wobble, analysed for real."""
    import numpy as np
    from sinktilt.analysis.pipeline import analyze_store
    from tests.synthetic import make_synthetic_study
    study = make_synthetic_study(gammas=(0.3, 0.6), seeds=(1, 2, 3), duration=duration)
    t = study["time"].values
    # the wobble keeps the axis on one side of its start (1 - cos): the rotation since the start, an unsigned angle,
    # is then the signed one, and its cycle means lie on a line of slope ``rate``
    theta = 5.0 + rate * t + 3.0 * (1.0 - np.cos(2 * np.pi * 5.0 * t))
    study["tilt"] = (study["tilt"].dims, np.broadcast_to(theta, study["tilt"].shape).copy(), study["tilt"].attrs)
    study["tilt_azimuth"] = (study["tilt"].dims, np.zeros(study["tilt"].shape), study["tilt_azimuth"].attrs)
    os.makedirs(out_dir, exist_ok=True)
    study.to_netcdf(os.path.join(out_dir, "study.nc"))
    analyze_store(out_dir)
    text = _read(report.write_report(out_dir)).decode("utf-8")
    return text.split("## Are the rotations still changing at the end?", 1)[1].split("\n## ", 1)[0]


def test_report_says_the_rotations_have_not_stopped(tmp_path):
    """Turning at 3 deg/s to the end: still turning, with the seeds' median |rate| per intruder and Gamma."""
    section = _turning_store(str(tmp_path / "turning"), 3.0)
    assert "**Still turning at the end: the rotations have not stopped** (median |rate| ≥ 1 °/s over the last " \
           "2 s in 4 of the 4 intruder and Γ cells)." in section
    assert "| No-ring | 0.3 | 3 | 3 | 3–3 | still turning |" in section
    assert "pre-registered \"stopped\" threshold (`validation/run-length/hypotheses.md`)" in section
    assert "`docs/validation.md`" in section and "no run length up to 10 s" in section
    assert "the window is the whole record" not in section  # 4 s runs, a 2 s window
    html = _read(str(tmp_path / "turning" / "report.html")).decode("utf-8")
    assert "Still turning at the end: the rotations have not stopped" in html


def test_report_says_stopped_by_this_measure(tmp_path):
    """Turning at 0.5 deg/s, below the 1 deg/s stop; 2 s runs: the window is the whole record, and it says so."""
    section = _turning_store(str(tmp_path / "slow"), 0.5, duration=2.0)
    assert "**Stopped by this measure**: every intruder and Γ has a seed median |rate| below 1 °/s over the " \
           "last 2 s" in section and "still turning" not in section
    assert "| Ring | 0.6 | 3 | 0.5 | 0.5–0.5 | stopped by this measure |" in section
    assert "These runs last 2 s, so the window is the whole record" in section


def test_report_of_runs_too_short_for_a_rate_says_why(tmp_path):
    """1 s runs have no rate over the last 2 s: no verdict, the reason instead."""
    section = _turning_store(str(tmp_path / "short"), 3.0, duration=1.0)
    assert "No rate: the record's whole cycles span 1 s, less than the 2 s window." in section
    assert "Still turning" not in section and "Stopped by" not in section and "whole record" not in section
