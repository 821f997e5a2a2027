"""The smooth 2D intruder (YADE boxes), run for real: a turning corner meets a waiting grain in time.

YADE's collider refreshes a body's bounds only when some body has moved
further than its sweep, and tracks positions alone: a box turning about its
centre reached past its stale bounds unseen (the smooth No-ring's corners
went through a grain at rest, tests/yade_checks/check_smooth2d.py).  The
clump's trackers (``Intruder._carriers``) and the whole Verlet distance for
every body (``scene.make_engines``) make the contact at once.
"""

import json
import os

import pytest

from tests.yade_run import REPO, run_yade

CHECK = os.path.join(REPO, "tests", "yade_checks", "check_smooth2d.py")


@pytest.fixture(scope="module")
def checked(tmp_path_factory):
    out = tmp_path_factory.mktemp("smooth2d") / "smooth2d.json"
    proc = run_yade(CHECK, [str(out)])
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    return json.loads(out.read_text())


def test_a_turning_corner_meets_a_waiting_grain_at_once(checked):
    assert len(checked) == 8  # No-ring and Ring, bottom and top corner, 5 and 10 rad/s
    for case, got in checked.items():
        assert got["trackers"] == 8, case
        per_step, face = got["per_step"], got["face"]
        # the reference: a grain coming at the corner's speed onto the top face, seen within a step
        assert 0 < face["overlap"] <= face["per_step"] == pytest.approx(per_step, rel=1e-12), case
        overlaps, forces = got["project"]["overlap"], got["project"]["force"]
        # the corner meets the grain within a step's motion, as the grain meets the face,
        # and pushes it no harder than a face would after a whole step's overlap
        assert all(o is not None and 0 < o <= per_step for o in overlaps), (case, got)
        assert max(forces) < 2 * face["force"], (case, got)


def test_without_the_trackers_a_no_rings_corner_goes_through_the_grain(checked):
    # the control: the square's one box turns about its own centre, which does not move
    for case, got in checked.items():
        if case.startswith("noring"):
            assert got["no trackers"]["overlap"] == [None] * len(got["angles"]), (case, got)
