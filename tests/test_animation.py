"""The run file's frames and the animation drawn from them: a real run, a real GIF, the envelope of a smooth body."""

import os
import shutil

import h5py
import numpy as np
import pytest

from results_schema import layout, parameters
from results_schema.run_file import validate_run_file
from tests.tiny_beds import TINY_2D
from tests.yade_run import run_shake


@pytest.fixture(scope="module")
def framed_run(tmp_path_factory):
    """A real tiny smooth Ring run keeping a frame every 0.05 s of its 0.2 s: (path, parameters)."""
    tmp = tmp_path_factory.mktemp("frames")
    params = dict(TINY_2D, intruder="ring", gamma=0.8, intruder_surface="smooth", duration=0.2,
                  frame_interval=0.05, bed_cache=str(tmp / "beds"))
    out = tmp / "run.h5"
    proc = run_shake(params, out, tmp)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return str(out), parameters.normalize(params)


def test_a_run_keeps_its_frames_and_they_are_its_own_spheres(framed_run):
    path, params = framed_run
    assert validate_run_file(path) == []
    with h5py.File(path, "r") as h5:
        frames = dict((f, h5["frames"][f][()]) for f in layout.FRAME_FIELDS)
        first = h5["snapshots/initial/position"][()]
        last = h5["snapshots/final/position"][()]
        assert h5["series/tilt"].compression == "gzip" and h5["series/tilt"].shuffle
    # the start, every 0.05 s, and the end
    np.testing.assert_allclose(frames["time"], [0.0, 0.05, 0.1, 0.15, 0.2], atol=1e-3)
    assert frames["position"].shape == (5,) + first.shape and frames["position"].dtype == np.float32
    # float32 positions: within 0.1 um of the float64 snapshots at the start and the end
    np.testing.assert_allclose(frames["position"][0], first, rtol=0, atol=1e-7)
    np.testing.assert_allclose(frames["position"][-1], last, rtol=0, atol=1e-7)
    assert not np.allclose(frames["position"][2], first, atol=1e-6)
    # a smooth intruder's members are boxes: no sphere of it among the frames
    assert frames["is_intruder"].sum() == 0


def test_a_run_files_groups_open_as_netcdf_on_named_dimensions(framed_run):
    """Dimension scales name the layout's dimensions: xarray opens the frames, a snapshot and the series."""
    import xarray as xr
    path, _ = framed_run
    with xr.open_dataset(path, group="frames", decode_timedelta=False) as frames:
        assert frames["position"].dims == ("frame", "particle", "xyz")
        assert frames["time"].dims == ("frame",) and frames["radius"].dims == ("particle",)
        assert list(frames["xyz"].values) == ["x", "y", "z"] and frames.sizes["frame"] == 5
        assert frames["position"].attrs["units"] == "m" and frames["time"].attrs["units"] == "s"
        # the heights of the last frame, by label
        assert frames["position"].sel(xyz="z").isel(frame=-1).shape == (frames.sizes["particle"],)
    with xr.open_dataset(path, group="snapshots/final") as final:
        assert final["velocity"].dims == ("particle", "xyz")
    with xr.open_dataset(path, group="series", decode_timedelta=False) as series:
        assert series["depth"].dims == ("time",) and "time" in series.coords
        assert series["depth"].attrs["units"] == "m"


def test_an_altered_frame_fails_validation(framed_run, tmp_path):
    path, _ = framed_run
    altered = str(tmp_path / "altered.h5")
    shutil.copy(path, altered)
    with h5py.File(altered, "r+") as h5:
        h5["frames/position"][1, 0, 0] += 1e-3
    problems = validate_run_file(altered)
    assert any("frames field 'position' does not match its checksum" in p for p in problems), problems


def test_the_animation_is_a_gif_of_every_frame(framed_run, tmp_path):
    from PIL import Image
    from sinktilt.plots import animation
    path, params = framed_run
    store = tmp_path / "store"
    os.makedirs(store / "runs")
    shutil.copy(path, store / "runs" / (parameters.run_id(params) + ".h5"))
    out, reason = animation.make_animation(str(store))
    assert reason == "" and out == str(store / animation.PATH)
    with Image.open(out) as gif:
        assert gif.n_frames == 5
        first = np.asarray(gif.convert("RGB"))
        gif.seek(4)
        last = np.asarray(gif.convert("RGB"))
    # the intruder's red is drawn (its envelope: a smooth body has no member sphere), and the bed moved
    red = np.all(first == (214, 39, 40), axis=-1)
    assert red.sum() > 100
    assert not np.array_equal(first, last)


def test_a_store_without_frames_lists_the_animation_as_not_drawn(tmp_path):
    from sinktilt.plots import animation
    os.makedirs(tmp_path / "runs")
    out, reason = animation.make_animation(str(tmp_path))
    assert out is None and reason == animation.NO_FRAMES


def test_the_envelope_outline_is_the_shape_turned_by_its_tilt():
    from sinktilt.plots.intruder_outline import envelope_boxes, outline
    params = dict(parameters.DEFAULTS, geometry="plane", intruder="noring", intruder_diameter=0.04,
                  intruder_height=0.02)
    (box,) = envelope_boxes(params)
    assert box == ((0.0, 0.0), (0.02, 0.01))
    upright = outline(params, (0.1, 0.05), 0.0, 0.0)[0]
    np.testing.assert_allclose(upright.min(axis=0), [0.08, 0.04])
    np.testing.assert_allclose(upright.max(axis=0), [0.12, 0.06])
    # tilted 90 degree towards +x (azimuth 0): the axis lies along +x, so the 4 cm side stands along z
    lying = outline(params, (0.1, 0.05), 90.0, 0.0)[0]
    np.testing.assert_allclose(lying.min(axis=0), [0.09, 0.03], atol=1e-12)
    np.testing.assert_allclose(lying.max(axis=0), [0.11, 0.07], atol=1e-12)
    # towards -x (azimuth 180) the same box, mirrored; a ring adds its two feet
    ring = dict(params, intruder="ring")
    assert len(outline(ring, (0.1, 0.05), 30.0, 180.0)) == 3
    assert outline(params, (np.nan, 0.05), 0.0, 0.0) == []
