"""Start the real YADE script from the tests (no mocks: YADE must be installed)."""

import json
import os
import shutil
import subprocess

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHAKE = os.path.join(REPO, "yade_scripts", "shake.py")

def yade_executable():
    """Path of ``yade``; raises (the test fails, it does not skip) when missing."""
    path = shutil.which("yade")
    if not path:
        raise RuntimeError("yade is not installed: run `make setup` (apt-get install yade python3-h5py)")
    return path


def run_yade(script, args=(), cwd=None, env=None, timeout=600):
    """Run ``yade -n -x script args`` single-threaded; return the CompletedProcess."""
    full_env = dict(os.environ, OMP_NUM_THREADS="1")
    full_env.update(env or {})
    return subprocess.run([yade_executable(), "-j1", "-n", "-x", script] + list(args), cwd=cwd or REPO,
                          env=full_env, capture_output=True, text=True, timeout=timeout)


def run_shake(params, out, tmp_path, env=None):
    """Write ``params`` to JSON beside ``out`` and run shake.py on it."""
    json_path = os.path.join(str(tmp_path), os.path.basename(str(out)) + ".json")
    with open(json_path, "w") as f:
        json.dump(params, f)
    return run_yade(SHAKE, ["--params", json_path, "--out", str(out)], env=env)
