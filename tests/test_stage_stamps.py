"""Rerunning a stage whose inputs are unchanged skips it (issue 29): the real stages on the real smoke study."""

import os
import shutil
import time

from orchestrator import stage_stamps
from orchestrator.store import Store
from tests.conftest import run_py


def _mtimes(folder):
    return dict((name, os.path.getmtime(os.path.join(folder, name)))
                for name in ("summary.nc", "report.md", os.path.join("figures", "fig07_final_values.png")))


def test_analyze_figures_and_report_skip_unchanged_inputs_and_redo_changed_ones(smoke_store, tmp_path):
    out = str(tmp_path / "store")
    shutil.copytree(smoke_store, out, ignore=shutil.ignore_patterns(".lock"))
    for stage in ("analyze", "figures", "report"):
        # the figures with -v: each one drawn or not, and why (issue 29), said here where they are drawn anyway
        first = run_py(stage, "--out", out, *(["-v"] if stage == "figures" else []))
        assert first.returncode == 0 and "up to date" not in first.output, first
        if stage == "figures":
            assert "figures: fig07_final_values: drawn" in first.output, first
            assert "figures: fig_variants: not drawn: " in first.output, first
    before = _mtimes(out)
    time.sleep(0.05)
    for stage in ("analyze", "figures", "report"):
        again = run_py(stage, "--out", out)
        assert again.returncode == 0 and "%s: up to date" % stage in again.output, again
    assert _mtimes(out) == before
    # --redo redoes a stage; the same study gives the same summary, byte for byte, so the figures stay up to date
    forced = run_py("analyze", "--out", out, "--redo")
    assert forced.returncode == 0 and "up to date" not in forced.output
    assert "figures: up to date" in run_py("figures", "--out", out).output
    # a changed input (a note added to the summary) makes the figures and the report redo
    import xarray as xr
    from results_schema import netcdf
    summary = xr.load_dataset(os.path.join(out, "summary.nc"))
    summary.attrs["comment"] = "edited by hand"
    netcdf.write_dataset(summary, os.path.join(out, "summary.nc"))
    # the figures' verdict from the stamps, which the CLI's skip asks (drawing them all again would take a
    # minute and show nothing more: their first run above drew them when the stamp said so)
    assert not stage_stamps.up_to_date(Store(out), "figures")
    redo = run_py("report", "--out", out)
    assert redo.returncode == 0 and "up to date" not in redo.output, redo
    # a missing output is not up to date, whatever the stamp says
    os.remove(os.path.join(out, "report.md"))
    assert not stage_stamps.up_to_date(Store(out), "report")
    assert run_py("report", "--out", out).returncode == 0 and os.path.exists(os.path.join(out, "report.md"))
