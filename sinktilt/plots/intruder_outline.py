"""The intruder drawn as its envelope: the outline of its body and feet in the x-z plane.

A snapshot holds every sphere; a smooth intruder's members are boxes, so it
has no sphere to draw.  Its envelope, the same for both surfaces
(:func:`results_schema.shapes.square_body` with ``smooth=True``: one box
for the body, one per foot), is placed at the run's recorded geometric
centre and turned by its recorded tilt.  For a 3D cylinder the same boxes
are its section through the axis: a D x H rectangle, and the Ring's annulus
cut into two feet at the rims.
"""

import numpy as np

from results_schema import shapes

#: the outline's member radius: the boxes' thickness along y, which the x-z outline does not show
_ANY_RADIUS = 1e-3


def envelope_boxes(params):
    """The envelope's boxes in the body frame, as ((centre x, centre z), (half width, half height)) in m.

    Parameters
    ----------
    params : mapping
        The run's ``intruder``, ``intruder_diameter``, ``intruder_height``,
        ``ring_height_ratio``, ``ring_thickness_ratio``, ``right_foot_ratio``,
        ``member_diameter_ratio`` and ``grain_diameter`` (the feet are whole
        members, so their size depends on the member size).
    """
    shape = shapes.square_body(params, _ANY_RADIUS, smooth=True)
    return [((c[0], c[2]), (h[0], h[2])) for c, h in shape.boxes]


def in_plane_angle(tilt_deg, azimuth_deg):
    """The axis' angle from +z towards +x (degree) in the x-z plane, from its tilt and azimuth."""
    tilt, azimuth = np.radians(tilt_deg), np.radians(azimuth_deg)
    return float(np.degrees(np.arctan2(np.sin(tilt) * np.cos(azimuth), np.cos(tilt))))


def outline(params, centre_xz, tilt_deg, azimuth_deg):
    """The envelope's boxes as closed polygons in the world's x-z plane (m).

    Parameters
    ----------
    params : mapping
        See :func:`envelope_boxes`.
    centre_xz : (float, float)
        The geometric centre (m): the series' ``center_x``, ``center_z``.
    tilt_deg, azimuth_deg : float
        The series' ``tilt`` and ``tilt_azimuth``.

    Returns
    -------
    list of numpy.ndarray
        One (4, 2) array of corners per box; empty if the pose is not finite.
    """
    if not np.all(np.isfinite([centre_xz[0], centre_xz[1], tilt_deg, azimuth_deg])):
        return []
    a = np.radians(in_plane_angle(tilt_deg, azimuth_deg))
    # the rotation about +y that takes +z to the axis (as results_schema.intruder_geometry.rotation_y), restricted to x-z
    rot = np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float)
    out = []
    for (cx, cz), (hx, hz) in envelope_boxes(params):
        body = np.array([cx, cz]) + corners * np.array([hx, hz])
        out.append(np.asarray(centre_xz, dtype=float) + body.dot(rot.T))
    return out
