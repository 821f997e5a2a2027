"""A run with OpenMP threads (``yade -j2``), for real on the tiny 3D bed.

Every sweep runs YADE single-threaded (``-j1``), and that path is unchanged
bit for bit.  A threaded run gets the orchestrator's environment, whose
OpenMP threads sleep when idle (``OMP_WAIT_POLICY=passive``: spinning ones
cost a shared machine 20x the CPU, docs/performance.md section 12).  The physics is the same:
the threads only sum each body's forces in another order, so the series of
a short run agree to round-off, not bit for bit (on this rough bed, whose
-j1 runs are bit-reproducible: 2e-12 m in depth after 0.15 s).  No timing is checked here (bench/yade/profile_shake3d.py
measures the speed).
"""

import json
import os
import subprocess

import h5py
import numpy as np
import pytest

from tests.tiny_beds import TINY_3D
from tests.yade_run import REPO, SHAKE, run_shake, yade_executable


def _threaded(params, out, tmp_path, threads):
    json_path = os.path.join(str(tmp_path), os.path.basename(str(out)) + ".json")
    with open(json_path, "w") as f:
        json.dump(params, f)
    from orchestrator.runner import run_environment
    env = dict(run_environment(), OMP_NUM_THREADS=str(threads))  # the orchestrator's (OpenMP threads passive)
    return subprocess.run([yade_executable(), "-j%d" % threads, "-n", "-x", SHAKE, "--params", json_path,
                           "--out", str(out)], cwd=REPO, env=env, capture_output=True, text=True, timeout=900)


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    """The tiny 3D No-ring at Gamma 0.5 run single-threaded (which deposits and settles) and with two threads."""
    tmp = tmp_path_factory.mktemp("threads")
    params = dict(TINY_3D, intruder="noring", gamma=0.5, duration=0.15, ramp_cycles=0.0,
                  bed_cache=str(tmp / "beds"))
    one = tmp / "one.h5"
    proc = run_shake(params, one, tmp)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    two = tmp / "two.h5"
    proc = _threaded(params, two, tmp, 2)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return one, two


def test_a_threaded_run_keeps_the_physics_to_round_off(pair):
    one, two = pair
    with h5py.File(one, "r") as a, h5py.File(two, "r") as b:
        # the same settled state (loaded from the cache), the same steps and records
        assert b.attrs["settle_reused"] == 1 and a.attrs["shake_steps"] == b.attrs["shake_steps"]
        for name, tolerance in (("wall_x", 1e-12), ("depth", 1e-9), ("center_x", 1e-9), ("tilt", 1e-4)):
            x, y = a["series"][name][()], b["series"][name][()]
            assert x.shape == y.shape and len(x) > 10, name
            assert np.nanmax(np.abs(x - y)) < tolerance, (name, np.nanmax(np.abs(x - y)))
