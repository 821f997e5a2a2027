"""The tiny beds the tests run, spelled once: the smoke preset's base.

``sinktilt/presets/smoke.toml`` is the smallest real study (300 grains in the plane,
5 x 5 member intruders, 1 ms contacts and a one-cycle ramp for speed); the YADE tests run its bed directly and the sweep
tests write it into their own TOML files, so all of them share one bed key
(and one cached deposition) and change together when the preset changes.
"""

import json
import os
import tomllib

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def smoke_base():
    """The ``[base]`` table of ``sinktilt/presets/smoke.toml`` as a dict."""
    with open(os.path.join(REPO, "sinktilt", "presets", "smoke.toml"), "rb") as f:
        return dict(tomllib.load(f)["base"])


def base_toml(**overrides):
    """A ``[base]`` TOML table: the smoke base with ``overrides`` (None drops a key)."""
    params = dict(smoke_base(), **overrides)
    lines = ["[base]"] + ["%s = %s" % (k, json.dumps(v)) for k, v in params.items() if v is not None]
    return "\n".join(lines) + "\n"


#: The tiny 2D bed (300 grains, 5 x 5 member intruder): a few seconds a run.
#: Its intruders are rough (models 1-3's member spheres): the tests on it check members, snapshots of them
#: and bit-identity with model 3; a test of the smooth base (model 4's default) says "smooth".
TINY_2D = dict(smoke_base(), duration=0.3, intruder_surface="rough")
#: A tiny 3D bed (500 grains, 12 mm cylinder), with the smoke bed's fast contacts and short ramp.
TINY_3D = {
    "geometry": "3d", "n_grains": 500, "box_x": 0.05, "box_y": 0.03,
    "intruder_diameter": 0.012, "intruder_height": 0.012, "duration": 0.2,
    "contact_time": 0.001, "ramp_cycles": 1.0,
    "intruder_surface": "rough",
}
