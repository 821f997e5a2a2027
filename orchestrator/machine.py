"""How fast this machine runs YADE, against the machine the cost model was measured on.

The cost model (:mod:`orchestrator.cost`) states throughputs measured on
one machine.  Another machine runs the same scene faster or slower: the
project's own sessions ran the same runs 3x apart.  So the model is scaled
by a machine factor::

    factor = (probe speed here) / REFERENCE_PROBE_SPEED

where the probe is ``yade_scripts/speed_probe.py``, a fixed 400-grain
scene timed in CPU seconds (about 3 s, YADE's start included).  The probe
runs once per boot of the machine and its answer is kept in
``~/.cache/sinktilt/machine-speed.json``; the environment variable
``SINKTILT_MACHINE_FACTOR`` sets the factor outright (a cluster whose
nodes are known, or 1 for the reference model).  If YADE cannot run the
probe, the factor is 1 and the estimate says so.
"""

import json
import logging
import os
import subprocess
import tempfile

from results_schema import atomic

HERE = os.path.dirname(os.path.abspath(__file__))
PROBE_SCRIPT = os.path.join(os.path.dirname(HERE), "yade_scripts", "speed_probe.py")
#: the probe's particle-steps per CPU second on the machine of the cost
#: model's constants (docs/performance.md, "The machine factor"): session 6's
#: machine ran the probe at 3.10e6 and the plane's shaking at 2.34e6
#: particle-steps per CPU second at 1100 particles (validation/small-bed),
#: 4.2x the model's 0.55e6 per CPU second: 3.10e6 / 4.2
REFERENCE_PROBE_SPEED = 0.74e6
#: the environment variable that sets the factor without a probe
FACTOR_ENV = "SINKTILT_MACHINE_FACTOR"
#: where the probe's answer is kept, with the boot it belongs to
CACHE_FILE = os.path.join("~", ".cache", "sinktilt", "machine-speed.json")
#: seconds the probe may take before it counts as failed
PROBE_TIMEOUT = 120.0

_answer = {}


def boot_id():
    """An id of this boot of the machine ('' where the system has none): a new boot may be a new machine."""
    try:
        with open("/proc/sys/kernel/random/boot_id") as f:
            return f.read().strip()
    except OSError:
        return ""


def run_probe(yade="yade", timeout=PROBE_TIMEOUT):
    """Run the probe once and return its result (dict with ``particle_steps_per_second``).

    Raises
    ------
    RuntimeError
        If YADE cannot be started or the probe does not finish.
    """
    from .runner import run_environment
    with tempfile.TemporaryDirectory(prefix="sinktilt-probe-") as tmp:
        out = os.path.join(tmp, "probe.json")
        try:
            proc = subprocess.run([yade, "-n", "-j1", "-x", PROBE_SCRIPT, out], cwd=tmp, env=run_environment(),
                                  stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  timeout=timeout)
        except (OSError, subprocess.TimeoutExpired) as err:
            raise RuntimeError("the speed probe did not run: %s" % err)
        if proc.returncode != 0 or not os.path.exists(out):
            tail = proc.stdout.decode("utf-8", "replace").strip().splitlines()[-3:]
            raise RuntimeError("the speed probe failed (exit %d): %s" % (proc.returncode, " | ".join(tail)))
        with open(out) as f:
            return json.load(f)


def _cached(path, boot):
    try:
        with open(path) as f:
            kept = json.load(f)
    except (OSError, ValueError):
        return None
    if kept.get("boot_id") != boot or "particle_steps_per_second" not in kept:
        return None
    return kept


def speed_factor(yade="yade", cache_file=CACHE_FILE):
    """This machine's speed against the cost model's reference, and how it was found.

    Returns
    -------
    factor : float
        Multiplies the cost model's throughputs (1: the reference machine).
    how : str
        Where the factor came from, for the estimate's line.
    """
    if FACTOR_ENV in os.environ:
        try:
            factor = float(os.environ[FACTOR_ENV])
        except ValueError:
            factor = float("nan")
        if not factor > 0:
            from results_schema.errors import BadInput
            raise BadInput("%s must be a positive number, not %r" % (FACTOR_ENV, os.environ[FACTOR_ENV]))
        return factor, "set by %s" % FACTOR_ENV
    key = (yade, os.path.expanduser(cache_file))
    if key in _answer:
        return _answer[key]
    path, boot = key[1], boot_id()
    kept = _cached(path, boot) if boot else None
    measured = kept is None
    if measured:
        try:
            kept = run_probe(yade)
        except RuntimeError as err:
            _answer[key] = (1.0, "not measured (%s): the reference machine's speed assumed" % err)
            return _answer[key]
        kept["boot_id"] = boot
        try:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            atomic.write_json(path, kept)
        except OSError:
            pass  # the factor still holds for this process
    speed = float(kept["particle_steps_per_second"])
    logging.getLogger("sinktilt").debug("speed probe: %.4g particle-steps per CPU second (%s)", speed,
                                        "measured now" if measured else "cached in %s for this boot" % path)
    factor = speed / REFERENCE_PROBE_SPEED
    _answer[key] = (factor, "this machine %.2gx the cost model's (yade_scripts/speed_probe.py: %.3g M "
                            "particle-steps per CPU second)" % (factor, speed / 1e6))
    return _answer[key]
