"""The Python API (``import sinktilt``): the CLI's stages as functions, on the real smoke study."""

import os
import shutil

import pytest

import sinktilt


def test_the_api_runs_the_stages_and_returns_what_they_made(smoke_store, tmp_path):
    out = str(tmp_path / "store")
    shutil.copytree(smoke_store, out, ignore=shutil.ignore_patterns(".lock"))
    # every run is done: the sweep runs nothing and says so
    result = sinktilt.sweep(out, preset="smoke", jobs=1)
    assert result.total == 4 and len(result.already_done) == 4 and not result.ran and not result.failures
    study = sinktilt.collect(out, preset="smoke")
    assert set(study.intruder.values) == {"noring", "ring"} and "depth" in study
    summary = sinktilt.analyze(out)
    assert "tilt_final" in summary or len(summary.data_vars) > 10
    names = sinktilt.figure_names()
    before = sorted(os.listdir(out))
    fig = sinktilt.figure(names[2], out)
    assert type(fig).__name__ == "Figure" and fig.axes
    assert sorted(os.listdir(out)) == before, "drawing a figure saved something"
    paths = sinktilt.figures(out)
    from sinktilt.plots.style import read_not_drawn
    # every figure drawn in PNG and PDF, and the animation of the frames the smoke runs keep
    assert len(paths) == 2 * (len(names) - len(read_not_drawn(out))) + 1 and all(os.path.exists(p) for p in paths)
    assert any(p.endswith("animation.gif") for p in paths)
    assert sinktilt.report(out).endswith("report.md")


def test_bad_options_are_refused_by_name_and_nothing_is_created(tmp_path):
    out = tmp_path / "never"
    with pytest.raises(TypeError, match="unknown option 'presett'.*preset"):
        sinktilt.sweep(out, presett="smoke")
    with pytest.raises(sinktilt.BadInput, match="no preset 'nope'"):
        sinktilt.sweep(out, preset="nope")
    with pytest.raises(sinktilt.BadInput, match="--jobs 0"):
        sinktilt.sweep(out, preset="smoke", jobs=0)
    with pytest.raises(sinktilt.BadInput, match="no study.nc"):
        sinktilt.analyze(out)
    for bad in ("two", 1.5, True):
        with pytest.raises(sinktilt.BadInput, match="option jobs = %r: expected a whole number" % (bad,)):
            sinktilt.sweep(out, preset="smoke", jobs=bad)
    with pytest.raises(sinktilt.BadInput, match="option timeout = '1 h': expected a number"):
        sinktilt.sweep(out, preset="smoke", timeout="1 h")
    plan = sinktilt.sweep(out, preset="smoke", dry_run=True, jobs=2.0)
    # the plan, returned: the smoke preset's 4 runs, none done, each with its cost; the estimate
    assert plan.done == [] and len(plan.todo) == 4 and plan.jobs == 2
    assert all(why == "missing" and cost > 0 for _, _, why, cost in plan.todo)
    assert plan.core_seconds >= sum(cost for *_, cost in plan.todo) and 0 < plan.wall_seconds <= plan.core_seconds
    assert not out.exists()
    assert issubclass(sinktilt.BadInput, sinktilt.SinktiltError)


def test_every_error_meant_for_the_user_has_the_one_base_class():
    from sinktilt.plots.data import MissingInputError
    from orchestrator.cli import InputProblems
    from orchestrator.collect import CollectError
    from orchestrator.lock import LockedError
    from orchestrator.store import StoreUnwritable
    from orchestrator.sweep_spec import SweepError
    from results_schema.cells import CellError
    from results_schema.parameters import ParameterError
    for cls in (InputProblems, SweepError, ParameterError, CellError, LockedError, MissingInputError):
        assert issubclass(cls, sinktilt.BadInput) and cls.exit_status == 2, cls
    for cls in (StoreUnwritable, CollectError):
        assert issubclass(cls, sinktilt.SinktiltError) and cls.exit_status == 1, cls


def test_an_unknown_figure_is_refused_by_name():
    with pytest.raises(sinktilt.BadInput, match="no figure 'fig99'.*fig07_final_values"):
        sinktilt.figure("fig99", "nowhere")
