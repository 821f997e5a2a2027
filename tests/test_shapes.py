"""The shape table (results_schema.shapes): one definition of each intruder shape, read by every other module."""

import math
import subprocess

import numpy as np
import pytest

from results_schema import parameters, shapes, tilt
from results_schema.intruder_geometry import IntruderShape

from .conftest import REPO

#: a plane run of each shape: the 10 x 10 body of the paper on 4 mm grains
PLANE = dict(parameters.DEFAULTS, geometry="plane", intruder_diameter=0.04, intruder_height=0.04)


def test_the_parameter_takes_its_choices_default_and_words_from_the_table():
    param = parameters.PARAMETERS["intruder"]
    assert param.choices == shapes.NAMES == ("noring", "ring", "none")
    assert param.default == shapes.NORING
    # the studies' long_name of intruder: these words, as they were before the table
    assert param.doc == "intruder shape: 'noring' flat cylinder, 'ring' with foundation ring, 'none' bare bed"
    assert parameters.PARAMETERS["right_foot_ratio"].doc.startswith("2D 'ring' only: height of the right foot")


def test_an_unknown_shape_is_refused_naming_the_field():
    with pytest.raises(shapes.UnknownShape, match=r"^intruder = 'pyramid' is not an intruder shape "
                                                  r"\(results_schema.shapes.SHAPES lists 'noring', 'ring', 'none'\)$"):
        shapes.shape("pyramid")
    with pytest.raises(KeyError, match="a study's label = 'disc'"):
        shapes.shape("disc", field="a study's label")
    with pytest.raises(KeyError, match="'pyramid'"):
        tilt.fold_period("pyramid")
    with pytest.raises(parameters.ParameterError, match="parameter 'intruder' = 'pyramid': must be one of"):
        parameters.normalize({"intruder": "pyramid"})


def test_an_unknown_shape_is_not_counted_as_a_flat_block():
    """The regime map used to take any shape that was not the Ring for a flat base."""
    from sinktilt.analysis import regime_map
    assert regime_map.shape_of(dict(PLANE, intruder="noring")) == (1.0, (0, 0))
    assert regime_map.shape_of(dict(PLANE, intruder="ring", ring_height_ratio=0.2)) == (1.0, (2, 2))
    assert regime_map.shape_of(dict(PLANE, intruder="none")) is None
    with pytest.raises(shapes.UnknownShape, match="intruder = 'wedge'"):
        regime_map.shape_of(dict(PLANE, intruder="wedge"))


def test_every_shape_states_everything_the_modules_read():
    for s in shapes.SHAPE_LIST:
        assert s.name in shapes.SHAPES and s.label and s.description
        assert s.fold_period in (None, 90.0, 180.0)
        if s.body:
            assert s.colour and s.marker and s.smooth_members >= 1
        else:
            assert not s.footed and s.fold_period is None and s.smooth_members == 0
    assert shapes.BODIES == ("noring", "ring")
    assert [shapes.label(n) for n in shapes.NAMES] == ["No-ring", "Ring", "bare bed"]
    assert shapes.label("hand-made") == "hand-made"


def test_the_fold_period_colour_label_and_cost_come_from_the_table():
    from orchestrator import cost
    from sinktilt.plots import data, style
    assert tilt.FOLD_PERIOD == {"noring": 90.0, "ring": None, "none": None}
    assert tilt.fold_period(shapes.NORING, aspect=2.0) == 180.0
    assert style.INTRUDER_COLORS == {"noring": "#1f77b4", "ring": "#d62728"}
    assert style.INTRUDER_MARKERS == {"noring": "o", "ring": "s"}
    assert data.INTRUDER_ORDER == shapes.BODIES and data.intruder_name("ring") == "Ring"
    smooth = dict(PLANE, intruder_surface="smooth")
    assert [cost.intruder_members(dict(smooth, intruder=n)) for n in shapes.NAMES] == [1, 3, 0]
    assert cost.settle_cost(dict(smooth, intruder=shapes.NONE)) == 0.0


def test_the_bodies_are_the_geometry_of_the_run():
    """2D: the square (with its feet if footed); 3D: the cylinder (with its ring), smooth or rough."""
    plane = shapes.body(dict(PLANE, intruder="ring", intruder_surface="smooth"), 0.004)
    assert isinstance(plane, IntruderShape) and len(plane.boxes) == 3 and not len(plane.centers)
    rough = shapes.body(dict(PLANE, intruder="noring", intruder_surface="rough"), 0.004)
    assert len(rough.centers) == 100 and not len(rough.boxes)
    three_d = dict(parameters.DEFAULTS, intruder="ring", intruder_surface="smooth")
    cylinder = shapes.body(three_d, 0.03)
    assert cylinder.polyhedra and cylinder.bottom < -three_d["intruder_height"] / 2.0
    assert shapes.feet_members(dict(PLANE, intruder="ring", right_foot_ratio=0.0)) == (1, 0)
    with pytest.raises(ValueError, match="intruder = 'none' has no body"):
        shapes.body(dict(PLANE, intruder="none"), 0.004)


def test_the_floating_margin_of_each_section():
    assert shapes.floating_margin("rectangle", 1.0, 1.0, 0.5) == 1.5
    assert shapes.floating_margin("disc", 1.0, 1.0, 0.5) == 2.0
    assert shapes.floating_margin("rectangle", 2.0, 1.0, 5.0) == 0.0          # wholly immersed
    assert math.isclose(shapes.floating_margin("disc", 0.03, 0.03, 0.01), 8 * (1 / 3) * (2 / 3))
    from sinktilt.analysis import tilt_onset
    assert tilt_onset.floating_margin(tilt_onset.Block(0.04, 0.04), 0.02) == 1.5
    assert tilt_onset.cylinder_floating_margin(0.032, 0.032, 0.016) == 2.0
    assert np.isfinite(shapes.METACENTRIC_DIVISOR["rectangle"])


def test_the_table_imports_in_yades_python_without_the_venv():
    """YADE's /usr/bin/python3.11 imports results_schema.shapes and builds a body with Debian's numpy only."""
    code = ("import sys; sys.path.insert(0, %r)\n"
            "from results_schema import parameters, shapes\n"
            "r = parameters.normalize(dict(geometry='plane', intruder='ring'))\n"
            "print(len(shapes.body(r, 0.004).boxes), 'xarray' in sys.modules, 'matplotlib' in sys.modules)" % REPO)
    out = subprocess.run(["/usr/bin/python3.11", "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["3", "False", "False"]
