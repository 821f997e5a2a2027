"""ParaView output: a real run's frames read back with meshio, and runs sharing vtk_dir kept apart."""

import os
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np

from results_schema import parameters
from tests.tiny_beds import TINY_2D
from tests.yade_run import run_shake


def collection(path):
    """(time, file) of every DataSet of a .pvd file."""
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def test_a_run_writes_a_time_series_paraview_reads_and_runs_do_not_overwrite_each_other(tmp_path):
    vtk = tmp_path / "vtk"
    runs = {}
    for gamma in (0.5, 0.8):
        # rough: the ParaView frames hold spheres, and a rough intruder's members are spheres
        params = dict(TINY_2D, intruder="ring", gamma=gamma, intruder_surface="rough", bed_cache=str(tmp_path / "beds"),
                      vtk_dir=str(vtk), vtk_interval=0.1, duration=0.2)
        out = tmp_path / ("g%g.h5" % gamma)
        proc = run_shake(params, out, tmp_path)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        runs[parameters.run_id(params)] = out
    assert sorted(os.listdir(vtk)) == sorted([r for r in runs] + [r + ".pvd" for r in runs])
    for run_id, out in runs.items():
        frames = collection(vtk / (run_id + ".pvd"))
        # the start, every 0.1 s of the 0.2 s shaking, and the end
        assert [round(t, 3) for t, _ in frames] == [0.0, 0.1, 0.2], frames
        assert all(f.startswith(run_id + "/") for _, f in frames)
        with h5py.File(out, "r") as h5:
            members = int(h5.attrs["n_intruder_members"])
            first = h5["snapshots/initial/position"][()]
            last = h5["snapshots/final/position"][()]
            radius = h5["snapshots/initial/radius"][()]
        meshes = [meshio.read(str(vtk / f)) for _, f in frames]
        for mesh in meshes:
            assert mesh.points.shape == first.shape
            assert int(np.sum(mesh.point_data["is_intruder"])) == members
            assert mesh.point_data["velocity"].shape == first.shape
            np.testing.assert_array_equal(np.ravel(mesh.point_data["radius"]), radius)
        # the frames are the run's own spheres: its HDF5 snapshots at the start and the end
        np.testing.assert_allclose(meshes[0].points, first, rtol=0, atol=1e-12)
        np.testing.assert_allclose(meshes[-1].points, last, rtol=0, atol=1e-12)
        assert not np.allclose(meshes[1].points, first)
    assert not list(vtk.rglob("*.tmp*"))


def test_a_sweep_puts_a_relative_vtk_dir_in_the_study(tmp_path):
    from orchestrator.presets import load_preset
    from orchestrator.store import Store
    from orchestrator.sweep_runner import make_tasks
    sweep = load_preset("smoke")
    store = Store(str(tmp_path / "study"))
    store.ensure_dirs()
    record = sweep.records[0]
    record.params["vtk_dir"] = "paraview"
    task = make_tasks(sweep, store, [record])[0]
    assert task.params["vtk_dir"] == os.path.join(store.root, "paraview")
