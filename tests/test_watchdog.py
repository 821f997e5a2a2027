"""The run's watchdog: each trigger on a made-up state, and a real run made to diverge (exit status 4)."""

import os
import sys

import numpy as np
import pytest

from results_schema import parameters
from results_schema.exit_status import EXIT_DIVERGED
from tests.tiny_beds import TINY_2D
from tests.yade_run import REPO, run_shake

sys.path.insert(0, os.path.join(REPO, "yade_scripts"))
import watchdog  # noqa: E402  (plain Python: the run script's module, importable here)

RECORD = parameters.normalize(TINY_2D)
SURFACE = 0.05
BED_MASS = 0.1


def guard(gamma=0.5):
    amplitude = parameters.shaking_amplitude(gamma, RECORD["freq"])
    return watchdog.Watchdog(dict(RECORD, gamma=gamma), SURFACE, BED_MASS, amplitude)


def sane_bed():
    x = np.linspace(0.005, RECORD["box_x"] - 0.005, 50)
    return np.column_stack([x, np.full_like(x, 0.02)])


def test_a_sane_state_passes():
    assert guard().check(0.001, sane_bed(), (0.05, 0.06), 1e-4) == ""


def _state(grain=None, intruder=(0.05, 0.06), energy=1e-4):
    """A sane state with, optionally, grains[index] set to value (``grain`` = (index, value))."""
    grains = sane_bed()
    if grain is not None:
        grains[grain[0]] = grain[1]
    return grains, intruder, energy


TRIGGERS = [
    (_state(grain=((3, 1), np.nan)), "grain's position is not finite"),
    (_state(intruder=(np.inf, 0.06)), "intruder's position is not finite"),
    (_state(intruder=(0.2, 0.06)), "intruder left the box"),
    (_state(intruder=(0.05, -0.001)), "intruder left the box"),
    (_state(intruder=(0.05, 0.5)), "intruder left the box"),
    (_state(grain=((0, 0), -0.01)), "1 grain left the box"),
    (_state(grain=((slice(0, 2), 1), 1.0)), "2 grains left the box"),
    (_state(energy=float("nan")), "kinetic energy is not finite"),
    (_state(energy=10.0), "beyond 100 x the drive"),
]


@pytest.mark.parametrize("state, words", TRIGGERS)
def test_each_trigger_names_its_reason(state, words):
    grains, intruder, energy = state
    why = guard().check(0.0, grains, intruder, energy)
    assert words in why, why


def test_the_bounds_follow_the_drive_and_the_walls():
    calm, strong = guard(0.1), guard(2.0)
    assert strong.energy_bound > calm.energy_bound > 0
    assert strong.ceiling > calm.ceiling >= 2 * SURFACE
    # the box moves with the walls: a grain beyond the start position of the right wall is inside
    # once the walls have moved that way
    bed = sane_bed()
    bed[0, 0] = RECORD["box_x"] + 1.5 * RECORD["grain_diameter"]  # beyond the one-diameter margin
    assert calm.check(0.0, bed, None, 0.0) != ""
    assert calm.check(RECORD["grain_diameter"], bed, None, 0.0) == ""


def test_a_run_made_to_diverge_stops_at_once_with_its_own_exit_status(tmp_path):
    # six times the default time step: the dense bed blows up within the first records
    params = dict(TINY_2D, intruder="noring", gamma=0.5, timestep_fraction=0.75, duration=2.0,
                  bed_cache=str(tmp_path / "beds"))
    out = tmp_path / "div.h5"
    proc = run_shake(params, out, tmp_path)
    assert proc.returncode == EXIT_DIVERGED, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "stopped by its watchdog" in proc.stderr and "diverged at t = " in proc.stderr
    said = proc.stderr.split("diverged at t = ")[1]
    assert float(said.split(" ")[0]) < 0.5  # long before the 2 s asked for
    assert not out.exists()


def test_a_smooth_intruder_must_not_reach_a_wall_it_cannot_touch():
    # boxes and polyhedra have no contact with YADE's walls: a smooth intruder there has gone through
    record = parameters.normalize(dict(geometry="3d", intruder_surface="smooth", box_x=RECORD["box_x"]))
    walls = watchdog.Watchdog(record, SURFACE, BED_MASS, parameters.shaking_amplitude(0.5, record["freq"]))
    box_x, box_y = record["box_x"], record["box_y"]
    inside = (np.array([0.04, 0.01, 0.02]), np.array([0.06, 0.02, 0.04]))
    assert walls.check(0.0, sane_bed(), (0.06, 0.03), 1e-4, intruder_bounds=inside) == ""
    for axis, value, words in ((0, -1e-4, "x "), (1, box_y + 1e-4, "y "), (2, -1e-4, "lowest point")):
        lo, hi = (b.copy() for b in inside)
        (hi if value > 0.01 else lo)[axis] = value
        why = walls.check(0.0, sane_bed(), (0.06, 0.03), 1e-4, intruder_bounds=(lo, hi))
        assert "smooth intruder reached a wall" in why and words in why, why
    # the side walls move with the drive: past their start, inside once they have moved
    lo, hi = inside[0].copy(), inside[1].copy()
    hi[0] = box_x + 0.001
    assert walls.check(0.0, sane_bed(), (0.06, 0.03), 1e-4, intruder_bounds=(lo, hi)) != ""
    assert walls.check(0.002, sane_bed(), (0.06, 0.03), 1e-4, intruder_bounds=(lo, hi)) == ""
    # in the plane there are no walls normal to y to reach
    plane = guard()
    assert plane.check(0.0, sane_bed(), (0.05, 0.06), 1e-4,
                       intruder_bounds=(np.array([0.04, -1.0, 0.05]), np.array([0.06, 1.0, 0.07]))) == ""
