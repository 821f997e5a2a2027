"""Figures regenerated from a store alone: files, determinism, missing data.

Run with ``.venv/bin/python -m pytest -q tests/test_figures*.py``.
"""

import hashlib
import json
import os
import subprocess
import sys
from collections import OrderedDict

import matplotlib
import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

from sinktilt import plots
from sinktilt.plots import data, phase, style
from sinktilt.plots.data import MissingInputError

from tests.test_figures_store import copy_store, figure_store, write_store  # noqa: F401

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _digest(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def _expected(out_dir):
    """The files of every figure the store's data give (the others are listed in figures/not_drawn.json)."""
    not_drawn = style.read_not_drawn(out_dir)
    return [os.path.join(out_dir, f) for name in plots.FIGURES if name not in not_drawn
            for f in plots.figure_files(name)]


def _not_drawn(out_dir, name):
    """Why ``name`` was not drawn (b'' when it was), as bytes like _png_text."""
    return style.read_not_drawn(out_dir).get(name, "").encode("utf-8")


def _png_text(path):
    """The missing-data notices a figure carries (its PNG's Description)."""
    return style.missing_notes(path).encode("utf-8")


def test_every_figure_file_exists_and_is_nonempty(figure_store):
    out_dir, paths = figure_store
    expected = _expected(out_dir)
    assert sorted(paths) == sorted(expected)
    # every figure is drawn, or listed with why not: no placeholder is saved
    not_drawn = style.read_not_drawn(out_dir)
    from sinktilt.plots.animation import NAME as ANIMATION
    # the synthetic store has no run file: no frames, so no animation, listed with why
    assert set(not_drawn) | set(os.path.basename(p)[:-4] for p in expected) == set(plots.FIGURES) | {ANIMATION}
    assert all(reason for reason in not_drawn.values())
    assert not any(os.path.exists(os.path.join(out_dir, f)) for n in not_drawn for f in plots.figure_files(n))
    for path in expected:
        assert os.path.getsize(path) > 1000, path
        with open(path, "rb") as fh:
            head = fh.read(8)
        assert head == PNG_MAGIC if path.endswith(".png") else head.startswith(b"%PDF"), path


def test_regeneration_is_byte_identical(figure_store, tmp_path):
    """Regenerated from a copy of the inputs alone, elsewhere: the same bytes."""
    out_dir, paths = figure_store
    again = copy_store(out_dir, str(tmp_path / "again"))
    paths2 = plots.make_figures(again, strict=True)
    assert [os.path.basename(p) for p in paths2] == [os.path.basename(p) for p in paths]
    for p1, p2 in zip(paths, paths2):
        assert _digest(p1) == _digest(p2), os.path.basename(p1)


def test_missing_input_file_is_named(tmp_path):
    out_dir = write_store(str(tmp_path / "s"), snapshots=False)
    os.remove(os.path.join(out_dir, "summary.nc"))
    with pytest.raises(MissingInputError) as err:
        plots.make_figures(out_dir)
    assert "summary.nc" in str(err.value)
    assert not os.path.exists(os.path.join(out_dir, "figures"))


def test_store_missing_one_intruder_still_gives_the_other_figures(tmp_path, monkeypatch):
    out_dir = write_store(str(tmp_path / "noring_only"), intruders=("noring",))
    paths = plots.make_figures(out_dir, strict=True)
    for path in _expected(out_dir):
        assert path in paths and os.path.getsize(path) > 0, path
    # the Ring snapshot figure is not drawn, and says why; the No-ring one is drawn
    assert b"no snapshot" in _not_drawn(out_dir, "fig05_snapshot_ring")
    assert not os.path.exists(os.path.join(out_dir, "figures", "fig05_snapshot_ring.png"))
    assert b"no snapshot" not in _png_text(os.path.join(out_dir, "figures", "fig04_snapshot_noring.png"))
    # the reason does not depend on where the store is either
    again = copy_store(out_dir, str(tmp_path / "elsewhere"))
    monkeypatch.setattr(plots, "FIGURES", OrderedDict([("fig05_snapshot_ring", plots.FIGURES["fig05_snapshot_ring"])]))
    assert plots.make_figures(again, strict=True) == []
    assert _not_drawn(again, "fig05_snapshot_ring") == _not_drawn(out_dir, "fig05_snapshot_ring")


def test_missing_summary_variables_are_said_on_the_figure(tmp_path, monkeypatch):
    out_dir = write_store(str(tmp_path / "s"), snapshots=False)
    path = os.path.join(out_dir, "summary.nc")
    with xr.open_dataset(path) as ds:
        summary = ds.load()
    summary = summary.drop_vars([v for v in summary.data_vars if v.startswith(("fit_", "sink_time", "tilt_time"))])
    summary.to_netcdf(path)
    # only the figures that read those variables, to keep the test fast
    names = ("fig07_final_values", "fig08_times", "fig09_model_fits", "fig10_tilt_model")
    monkeypatch.setattr(plots, "FIGURES", OrderedDict((n, plots.FIGURES[n]) for n in names))
    paths = plots.make_figures(out_dir, strict=True)
    # Figs. 9 and 10 have nothing to draw without the fits: not drawn, with why; Fig. 8 draws what it has
    assert len(paths) == 2 * 2
    assert b"fit_p0_a" in _not_drawn(out_dir, "fig09_model_fits")
    assert b"fit_p0_a" in _not_drawn(out_dir, "fig10_tilt_model")
    assert b"sink_time" in _png_text(os.path.join(out_dir, "figures", "fig08_times.png"))
    # Fig. 7 still has all its data
    assert _png_text(os.path.join(out_dir, "figures", "fig07_final_values.png")) == b""


def test_a_failing_figure_does_not_stop_the_stage(figure_store, tmp_path, monkeypatch):
    out_dir = copy_store(figure_store[0], str(tmp_path / "broken"))

    def broken(study, summary, out_dir):
        raise RuntimeError("deliberately broken")

    # two figures only, to keep the test fast: the broken one and a real one
    registry = OrderedDict([("fig08_times", (plots.FIGURES["fig08_times"][0], broken)),
                            ("fig07_final_values", plots.FIGURES["fig07_final_values"])])
    monkeypatch.setattr(plots, "FIGURES", registry)
    paths = plots.make_figures(out_dir)
    assert [os.path.basename(p) for p in paths] == ["fig08_times.png", "fig08_times.pdf",
                                                    "fig07_final_values.png", "fig07_final_values.pdf"]
    assert b"deliberately broken" in _png_text(os.path.join(out_dir, "figures", "fig08_times.png"))
    # the failure is listed, so the figures stage does not count as done (orchestrator/stage_stamps.py)
    assert "deliberately broken" in style.read_failed(out_dir)["fig08_times"]
    assert _png_text(os.path.join(out_dir, "figures", "fig07_final_values.png")) == b""
    with pytest.raises(RuntimeError):
        plots.make_figures(out_dir, strict=True)


def test_phase_diagram_marks_every_regime_of_the_analysis():
    # the rule itself is sinktilt.analysis.regime's (tests/test_analysis_regime.py); the figure reads it from the summary
    from sinktilt.analysis.regime import REGIMES
    assert set(phase.REGIME_MARKERS) == set(REGIMES)


def test_axis_labels_carry_units():
    assert data.axis_label("depth", "mm") == "depth [mm]"
    assert data.axis_label("tilt", "degree") == "tilt [°]"
    assert "dimensionless" in data.axis_label("Γ", "1")
    assert data.display(0.016, "m") == (pytest.approx(16.0), "mm")


def test_snapshot_section_keeps_a_slab_around_the_intruder(figure_store):
    out_dir, _ = figure_store
    from sinktilt.plots.snapshots import _section, choose_snapshot
    study = data.load_store(out_dir)[0]
    path, snap = choose_snapshot(out_dir, study, "noring")
    assert snap.attrs["geometry"] == "3d" and snap.attrs["gamma"] == max(study["gamma"].values)
    pos, rad, shown, member = _section(snap, "initial")
    y_mid = pos[member, 1].mean()
    assert shown.any() and (~shown & ~member).any()
    assert np.all(np.abs(pos[shown, 1] - y_mid) < 2 * np.median(rad[~member]))
    # quasi-2D (and the collector's padded form): every grain is shown
    path, snap = choose_snapshot(out_dir, study, "ring")
    pos, rad, shown, member = _section(snap, "final")
    present = np.isfinite(np.asarray(snap["radius"].sel(snapshot="final").values))
    assert shown.sum() + member.sum() == present.sum()


def test_snapshot_section_of_a_bed_periodic_along_y_reaches_across_its_boundary():
    from sinktilt.plots.snapshots import _section
    from results_schema.parameters import PERIODIC_Y
    # an intruder near y = 0 of a 25 mm period: grains just below the period's end are beside it
    position = np.array([[[0.02, 0.0010, 0.01], [0.02, 0.0245, 0.01], [0.02, 0.0125, 0.01], [0.02, 0.0005, 0.03]]])
    snap = xr.Dataset({"position": (("snapshot", "particle", "xyz"), position),
                       "radius": (("particle",), np.full(4, 0.002)),
                       "is_intruder": (("particle",), np.array([0, 0, 0, 1]))},
                      {"snapshot": ["initial"]}, {"geometry": PERIODIC_Y, "box_y": 0.025})
    _, _, shown, _ = _section(snap, "initial")
    assert list(shown) == [True, True, False, False]
    snap.attrs["geometry"] = "3d"  # a walled box: the far side is far
    assert list(_section(snap, "initial")[2]) == [True, False, False, False]


def test_with_the_synthetic_study_and_the_real_analysis(tmp_path):
    from sinktilt.analysis import pipeline
    from tests import synthetic
    out_dir = str(tmp_path / "syn")
    synthetic.write_synthetic_store(out_dir, gammas=(0.1, 0.3, 0.5, 0.75, 1.0, 1.25), seeds=(1, 2),
                                    duration=3.0, record_interval=0.01, height=0.016,
                                    failed=[("ring", 0.1, 2)])
    pipeline.analyze_store(out_dir)
    # no snapshots/ here (the hand-built store tests them): Figs. 4, 5 say so
    paths = plots.make_figures(out_dir, strict=True)
    assert len(paths) == len(_expected(out_dir))
    for path in paths:
        assert os.path.getsize(path) > 1000
    # the real summary has the fits: Fig. 9 is drawn, not a notice
    for name in ("fig06_time_series", "fig07_final_values", "fig08_times", "fig09_model_fits",
                 "fig10_tilt_model", "fig_phase_diagram"):
        assert _png_text(os.path.join(out_dir, "figures", name + ".png")) == b"", name
    assert b"no snapshot" in _not_drawn(out_dir, "fig04_snapshot_noring")


def test_smoke_store(smoke_store, tmp_path, monkeypatch):
    """The real smoke store (session fixture ``smoke_store`` of tests/conftest.py)."""
    src = str(smoke_store)
    out_dir = copy_store(src, str(tmp_path / "smoke"))
    if not os.path.exists(os.path.join(out_dir, "summary.nc")):
        from sinktilt.analysis.pipeline import analyze_store
        analyze_store(out_dir)
    paths = plots.make_figures(out_dir, strict=True)
    assert len(paths) == len(_expected(out_dir))
    for path in paths:
        assert os.path.getsize(path) > 1000, path
    # the smoke runs save snapshots: Figs. 4 and 5 show the real bed
    for name in ("fig04_snapshot_noring", "fig05_snapshot_ring", "fig06_time_series", "fig07_final_values"):
        assert _png_text(os.path.join(out_dir, "figures", name + ".png")) == b"", name
    # regenerated from a second copy, the figures drawn from real data hash the same
    again = copy_store(out_dir, str(tmp_path / "smoke2"))
    names = ("fig04_snapshot_noring", "fig05_snapshot_ring", "fig06_time_series")
    monkeypatch.setattr(plots, "FIGURES", OrderedDict((n, plots.FIGURES[n]) for n in names))
    for p2 in plots.make_figures(again, strict=True):
        p1 = os.path.join(out_dir, "figures", os.path.basename(p2))
        assert _digest(p1) == _digest(p2), os.path.basename(p1)


def _listing(folder):
    """Every file and directory under ``folder`` with its size and modification time."""
    found = []
    for root, dirs, files in os.walk(folder):
        for name in sorted(dirs) + sorted(files):
            st = os.stat(os.path.join(root, name))
            found.append((os.path.relpath(os.path.join(root, name), folder), st.st_size, st.st_mtime_ns))
    return sorted(found)


_NO_PYPLOT = """
import json, sys
import matplotlib
used = []
matplotlib.use = lambda *args, **kwargs: used.append(args)  # any backend selection is recorded
from sinktilt import plots
from sinktilt.plots import style
seen = {"import": "matplotlib.pyplot" in sys.modules}
fig = plots.draw_figure(sys.argv[1], sys.argv[2])
seen["draw"] = "matplotlib.pyplot" in sys.modules
style.save(fig, sys.argv[3], sys.argv[1])
seen["save"] = "matplotlib.pyplot" in sys.modules
seen["use"] = used
print(json.dumps(seen))
"""


def test_figures_use_no_pyplot_and_no_backend(figure_store, tmp_path):
    """Importing, drawing and saving a figure imports no pyplot and selects no backend.

    In a fresh interpreter, so that what the other tests imported does not count.
    """
    store = copy_store(figure_store[0], str(tmp_path / "store"))
    # a snapshot figure: it reads the store's snapshots/ as well
    proc = subprocess.run([sys.executable, "-c", _NO_PYPLOT, "fig04_snapshot_noring", store, str(tmp_path / "out")],
                          cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    seen = json.loads(proc.stdout.strip().splitlines()[-1])
    assert seen == {"import": False, "draw": False, "save": False, "use": []}, seen
    assert os.path.getsize(str(tmp_path / "out" / "figures" / "fig04_snapshot_noring.png")) > 1000


def test_draw_figure_returns_every_figure_unsaved(figure_store, tmp_path):
    """draw_figure gives each registered figure as a Figure and writes nothing into the store."""
    out_dir, paths = figure_store
    store = copy_store(out_dir, str(tmp_path / "store"))
    before = _listing(store)
    assert plots.figure_names() == list(plots.FIGURES)
    drawn = {}
    for name in plots.figure_names():
        fig = plots.draw_figure(name, store)
        assert isinstance(fig, Figure), name
        drawn[name] = fig
    assert _listing(store) == before
    assert not os.path.exists(os.path.join(store, style.FIGURE_DIR))
    # saved by style.save, even under other rcParams, they are make_figures' bytes
    saved = str(tmp_path / "saved")
    with matplotlib.rc_context({"savefig.dpi": 72, "pdf.fonttype": 42, "figure.facecolor": "red",
                                "savefig.facecolor": "blue"}):
        for name in ("fig04_snapshot_noring", "fig08_times"):
            for p2 in style.save(drawn[name], saved, name):
                assert _digest(p2) == _digest(os.path.join(out_dir, style.FIGURE_DIR, os.path.basename(p2))), p2
        assert matplotlib.rcParams["savefig.dpi"] == 72  # the caller's rcParams are back
    assert not [f for f in os.listdir(os.path.join(saved, style.FIGURE_DIR)) if f.endswith(".tmp")]


def test_draw_figure_names_the_known_figures(figure_store):
    with pytest.raises(KeyError) as err:
        plots.draw_figure("fig99_nonsense", figure_store[0])
    assert "fig99_nonsense" in str(err.value) and "fig07_final_values" in str(err.value)


def test_the_passage_time_figure_draws_every_analysed_run_and_opens_the_censored(tmp_path):
    """fig_passage_times: one marker per analysed intruder run, open where a time was never reached."""
    import xarray as xr
    from sinktilt.analysis import pipeline
    from sinktilt.plots.passage_times import draw_passage_times
    from tests import synthetic
    out_dir = str(tmp_path / "syn")
    synthetic.write_synthetic_store(out_dir, gammas=(0.1, 0.5, 1.0), seeds=(1, 2), duration=3.0,
                                    record_interval=0.01, height=0.016)
    pipeline.analyze_store(out_dir)
    with xr.open_dataset(os.path.join(out_dir, "summary.nc")) as s:
        s = s.load()
    included = s["included"] == 1
    censored = included & (~np.isfinite(s["sink_time"]) | ~np.isfinite(s["tilt_passage_time"]))
    fig = draw_passage_times(None, None, out_dir)
    markers = [line for ax in fig.axes for line in ax.lines if line.get_marker() not in (None, "None", "")]
    assert len(markers) == int(included.sum())
    assert sum(line.get_markerfacecolor() == "none" for line in markers) == int(censored.sum())
    assert 0 < int(censored.sum()) < int(included.sum())  # both kinds are drawn


def test_the_seed_rotation_figure_draws_every_completed_run_and_counts_the_toppled(tmp_path):
    """fig_seed_rotations: one line per completed run on its Gamma's panel, the title's counts the summary's."""
    import xarray as xr
    from sinktilt.analysis import pipeline
    from sinktilt.plots.seed_rotations import draw_seed_rotations
    from tests import synthetic
    out_dir = str(tmp_path / "syn")
    synthetic.write_synthetic_store(out_dir, gammas=(0.1, 0.5, 1.0), seeds=(1, 2), duration=3.0,
                                    record_interval=0.01, height=0.016, toppled=[("noring", 1.0, 2)])
    pipeline.analyze_store(out_dir)
    study, summary = (xr.load_dataset(os.path.join(out_dir, n)) for n in ("study.nc", "summary.nc"))
    fig = draw_seed_rotations(study, summary, out_dir)
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == 3
    ok = study["status"].astype(str) == "ok"
    for ax, gamma in zip(panels, study["gamma"].values):
        runs = [line for line in ax.lines if len(line.get_xdata()) > 2]
        assert len(runs) == int(ok.sel(gamma=gamma).sum())
        for intruder, name in (("noring", "No-ring"), ("ring", "Ring")):
            cell = summary.sel(intruder=intruder, gamma=gamma)
            toppled = int(((cell["regime"].astype(str) == "topples") & (cell["included"] == 1)).sum())
            judged = int(((cell["regime"].astype(str) != "") & (cell["included"] == 1)).sum())
            assert "%s %d/%d" % (name, toppled, judged) in ax.get_title()
    assert "No-ring 1/2" in panels[2].get_title()  # the toppled run is counted


def test_the_survival_figure_steps_down_at_each_passage_and_ticks_the_censored(tmp_path):
    """fig_survival: a Kaplan-Meier curve per intruder and Gamma, its last value the share never past the
    threshold, a tick per censored run."""
    import xarray as xr
    from sinktilt.analysis import pipeline
    from sinktilt.plots.survival import EVENTS, draw_survival
    from tests import synthetic
    out_dir = str(tmp_path / "syn")
    synthetic.write_synthetic_store(out_dir, gammas=(0.1, 0.5, 1.0), seeds=(1, 2), duration=3.0,
                                    record_interval=0.01, height=0.016, toppled=[("noring", 1.0, 2)])
    pipeline.analyze_store(out_dir)
    summary = xr.load_dataset(os.path.join(out_dir, "summary.nc"))
    fig = draw_survival(None, None, out_dir)
    panels = [ax for ax in fig.axes if ax.get_visible() and ax.lines]
    assert len(panels) == len(EVENTS) * 3
    for row, (event, _, _) in enumerate(EVENTS):
        for col, gamma in enumerate(summary["gamma"].values):
            ax = panels[row * 3 + col]
            curves = [line for line in ax.lines if line.get_drawstyle() == "steps-post"]
            ticks = [line for line in ax.lines if line.get_marker() == "|"]
            assert len(curves) == 2  # No-ring and Ring
            for curve, intruder in zip(curves, ("noring", "ring")):
                cell = summary.sel(intruder=intruder, gamma=gamma)
                passed = np.isfinite(cell[event].values[cell["included"].values == 1])
                assert curve.get_ydata()[-1] == pytest.approx(1.0 - passed.mean())
            censored = sum(len(t.get_xdata()) for t in ticks)
            cell = summary.sel(gamma=gamma)
            assert censored == int(((cell["included"] == 1) & ~np.isfinite(cell[event])).sum())
            assert "log-rank" in ax.get_title()


def test_a_folded_tilts_interval_stops_at_zero():
    from sinktilt.plots.aggregate import error_bars
    yerr = error_bars("final_tilt_folded", [2.0, 30.0, 5.0], [5.0, 4.0, np.nan])
    assert yerr[0].tolist() == [2.0, 4.0, 0.0] and yerr[1].tolist() == [5.0, 4.0, 0.0]
    # a measure without a bound keeps its symmetric interval
    assert error_bars("final_depth", [0.001], [0.002])[0].tolist() == [0.002]


def test_a_few_gamma_values_get_a_colour_each_and_a_stepped_bar():
    from matplotlib.figure import Figure
    from sinktilt.plots import style
    norm, cmap, ticks = style.gamma_colours([0.3, 0.4, 0.55, 0.4])
    assert ticks == [0.3, 0.4, 0.55]
    shades = [tuple(cmap(norm(g))) for g in (0.3, 0.32, 0.4, 0.55)]
    assert shades[0] == shades[1] != shades[2] != shades[3]  # one colour a value, no shade between
    fig = Figure()
    bar = style.gamma_colorbar(fig, [0.3, 0.4, 0.55], "Γ", ax=fig.subplots())
    assert [t.get_text() for t in bar.ax.get_yticklabels()] == ["0.3", "0.4", "0.55"]
    assert style.gamma_colours(np.linspace(0.1, 1.3, 12))[2] is None  # many values: a continuous map
    assert style.gamma_colours([0.5])[2] is None
