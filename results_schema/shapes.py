"""The intruder shapes, each defined once: what a value of the ``intruder`` parameter is.

A shape is one row of :data:`SHAPE_LIST`: its name (the parameter's value,
stored in every run file and study), what it is, whether it has a body and
a foundation, its fold period, the members the cost model counts for it,
and the label, colour and marker of the figures.  How its envelope is
built in each kind of bed is :func:`body` (the geometry itself is
:mod:`results_schema.intruder_geometry`), and how stable it floats is
:func:`floating_margin`.  Every other module reads a shape from here:
the parameter's choices and checks (:mod:`results_schema.parameters`), the
fold period (:mod:`results_schema.tilt`), YADE's builder
(``yade_scripts/intruder.py``), the regime map, the cost model and the
figures.  :func:`shape` refuses a name the table does not list, naming the
field, rather than take it for a flat block.

Plain Python at import (YADE's ``/usr/bin/python3.11`` and the virtual
environment both import it, through :mod:`results_schema.parameters`);
numpy is imported only when a body is built.

Adding a shape: a row in :data:`SHAPE_LIST` (and a name constant), its
envelope in :func:`body` if it is not the flat or the footed block, and
its tests (``docs/extending.md``).
"""

from collections import OrderedDict

#: The names of the shapes, spelled here once (every module says ``shapes.NORING``, ...).
NORING = "noring"
RING = "ring"
#: ... and the bare bed: no intruder, the run shakes the bed itself.
NONE = "none"


class Shape(object):
    """One intruder shape.

    Parameters
    ----------
    name : str
        The value of the ``intruder`` parameter.
    description : str
        What it is, as the parameter's documentation says it (the studies'
        ``long_name`` of ``intruder`` is made of these, so they stay as
        written).
    label : str
        Its name in titles, legends and the report.
    body : bool
        Whether there is a body at all (False for the bare bed).
    footed : bool
        Whether it stands on a foundation: two feet under the square's
        corners in 2D, a ring under the cylinder's rim in 3D.
    fold_period : float or None
        The angle (degree) it turns before a face like its first one is
        down again, for a body as high as it is wide
        (:func:`results_schema.tilt.fold_period` doubles it for any other
        aspect); None: no folding (one face only, or no body).
    smooth_members : int
        The members of its smooth body in the plane, which the cost model
        counts (:func:`orchestrator.cost.intruder_members`): one box for
        the body and one per foot; 0 without a body.
    colour, marker : str or None
        Its matplotlib colour and marker in every figure; None without a body.
    """

    def __init__(self, name, description, label, body=True, footed=False, fold_period=None, smooth_members=0,
                 colour=None, marker=None):
        self.name = name
        self.description = description
        self.label = label
        self.body = body
        self.footed = footed
        self.fold_period = fold_period
        self.smooth_members = smooth_members
        self.colour = colour
        self.marker = marker

    def __repr__(self):
        return "Shape(%r)" % self.name


#: Every shape, in the figures' order (the bodies first).
SHAPE_LIST = [
    # flat-bottomed: it lies flat again after 90 degree (the square in 2D, the H = D cylinder edge-on in 3D)
    Shape(NORING, "flat cylinder", "No-ring", fold_period=90.0, smooth_members=1, colour="#1f77b4", marker="o"),
    # its feet are on one face only: no folding
    Shape(RING, "with foundation ring", "Ring", footed=True, fold_period=None, smooth_members=3,
          colour="#d62728", marker="s"),
    Shape(NONE, "bare bed", "bare bed", body=False),
]

#: name -> :class:`Shape`
SHAPES = OrderedDict((s.name, s) for s in SHAPE_LIST)
#: Every value of ``intruder`` (the parameter's choices).
NAMES = tuple(SHAPES)
#: The shapes with a body, in display order.
BODIES = tuple(s.name for s in SHAPE_LIST if s.body)


class UnknownShape(KeyError):
    """A shape name that :data:`SHAPES` does not list; the message names the field it came from."""

    def __str__(self):
        return str(self.args[0]) if self.args else ""


def shape(name, field="intruder"):
    """The :class:`Shape` called ``name``.

    Parameters
    ----------
    name : str
        A shape name (a study's ``intruder`` label, a run's parameter).
    field : str
        Where the name came from, for the message.

    Raises
    ------
    UnknownShape
        For a name :data:`SHAPES` does not list: what a shape is must be
        stated, not guessed (a KeyError).
    """
    try:
        return SHAPES[str(name)]
    except KeyError:
        raise UnknownShape("%s = %r is not an intruder shape (results_schema.shapes.SHAPES lists %s)"
                           % (field, name, ", ".join(repr(n) for n in NAMES))) from None


def has_body(name, field="intruder"):
    """Whether the shape ``name`` has a body (not the bare bed)."""
    return shape(name, field).body


def label(name):
    """The figures' name of a shape; an unknown name (a label of a hand-made study) is shown as it is."""
    return SHAPES[name].label if name in SHAPES else name


def parameter_doc():
    """The ``intruder`` parameter's documentation, one clause per shape."""
    return "intruder shape: " + ", ".join("%r %s" % (s.name, s.description) for s in SHAPE_LIST)


def member_diameter(params):
    """The diameter (m) of the intruder's members: its feet are whole numbers of them."""
    return float(params["grain_diameter"]) * float(params.get("member_diameter_ratio", 1.0))


def feet_members(params):
    """(left, right) depth of the 2D body's feet in whole members, (0, 0) for a flat base.

    The left foot is ``ring_height_ratio`` of the height, at least one
    member; the right one ``right_foot_ratio`` of the left's (0: one foot
    only), as :func:`results_schema.intruder_geometry.square` builds them.

    Raises
    ------
    UnknownShape
        For an ``intruder`` :data:`SHAPES` does not list.
    ValueError
        For the bare bed, which has no body.
    """
    kind = shape(params["intruder"])
    if not kind.body:
        raise ValueError("intruder = %r has no body, hence no feet" % kind.name)
    if not kind.footed:
        return 0, 0
    member = member_diameter(params)
    left = max(1, int(round(float(params["ring_height_ratio"]) * float(params["intruder_height"]) / member)))
    return left, int(round(float(params.get("right_foot_ratio", 1.0)) * left))


def square_body(params, thickness, smooth):
    """The 2D envelope of a run's shape: the W x H square, with its feet if it is footed.

    Parameters
    ----------
    params : mapping
        The run's intruder parameters (``intruder``, sizes, ratios,
        ``member_diameter_ratio``, ``grain_diameter``).
    thickness : float
        Its depth along y (m): the slab's gap, or the plane's unit depth.
    smooth : bool
        Exact boxes instead of member spheres.

    Returns
    -------
    results_schema.intruder_geometry.IntruderShape
    """
    from . import intruder_geometry
    member_r = params["grain_diameter"] * params["member_diameter_ratio"] / 2.0
    return intruder_geometry.square(
        params["intruder_diameter"], params["intruder_height"], thickness, member_r,
        ring=_body_of(params).footed, ring_height_ratio=params["ring_height_ratio"],
        ring_thickness_ratio=params["ring_thickness_ratio"], right_foot_ratio=params["right_foot_ratio"],
        smooth=smooth)


def cylinder_body(params, smooth):
    """The 3D envelope of a run's shape: the D x H cylinder, with its ring if it is footed.

    A smooth one is a prism on a polygon of enough sides that a flat side
    is at most :data:`~results_schema.intruder_geometry.SINK_TOLERANCE` of
    the smallest grain inside the round cylinder.
    """
    from . import intruder_geometry
    member_r = params["grain_diameter"] * params["member_diameter_ratio"] / 2.0
    sides = intruder_geometry.MIN_SIDES
    if smooth:
        smallest = params["grain_diameter"] * (1.0 - params["grain_spread"])
        sides = intruder_geometry.polygon_sides(params["intruder_diameter"] / 2.0,
                                                intruder_geometry.SINK_TOLERANCE * smallest)
    return intruder_geometry.cylinder(
        params["intruder_diameter"], params["intruder_height"], member_r, ring=_body_of(params).footed,
        ring_height_ratio=params["ring_height_ratio"], ring_thickness_ratio=params["ring_thickness_ratio"],
        smooth=smooth, sides=sides)


def body(params, thickness):
    """The envelope and members of a run's intruder, in its bed's geometry (what YADE clumps).

    Parameters
    ----------
    params : mapping
        A normalised parameter record.
    thickness : float
        The bed's width along y (m), the 2D body's depth (``scene.box_width_y``).

    Returns
    -------
    results_schema.intruder_geometry.IntruderShape
    """
    from .parameters import TWO_D_GEOMETRIES
    smooth = params["intruder_surface"] == "smooth"
    if params["geometry"] in TWO_D_GEOMETRIES:
        return square_body(params, thickness, smooth)
    return cylinder_body(params, smooth)


def _body_of(params):
    """The :class:`Shape` of ``params``, which must have a body."""
    kind = shape(params["intruder"])
    if not kind.body:
        raise ValueError("intruder = %r has no body to build" % kind.name)
    return kind


#: How far above its centre of buoyancy a floating body's centre of mass may sit, per envelope section:
#: the metacentric radius is BM = W^2 / (k s H) for a body W wide, H high, immersed to s H, with k = 12 for
#: the 2D body's rectangle and 16 for the 3D cylinder's disc (its waterline's second moment over the
#: immersed volume).  :func:`floating_margin` is (z_G - z_B) / BM = (k / 2) s (1 - s) (H / W)^2.
METACENTRIC_DIVISOR = {"rectangle": 12.0, "disc": 16.0}


def floating_margin(section, height, width, depth):
    """(k / 2) s (1 - s) (H / W)^2 of an upright envelope floating immersed to ``depth``: above 1 it tips over.

    Parameters
    ----------
    section : str
        ``"rectangle"`` (a 2D body, feet counted in its height) or
        ``"disc"`` (a 3D cylinder): a key of :data:`METACENTRIC_DIVISOR`.
    height, width : float
        The envelope's total height H and width (or diameter) W (m).
    depth : float
        How deep it is immersed (m); s = depth / H, within 0..1.

    Returns
    -------
    float
        The height of its centre of mass above its centre of buoyancy over
        its metacentric radius (1.5 for the half-immersed square, 2 for the
        half-immersed H = D cylinder).
    """
    half = METACENTRIC_DIVISOR[section] / 2.0
    s = min(1.0, max(0.0, depth / height))
    return half * s * (1.0 - s) * (height / width) ** 2
