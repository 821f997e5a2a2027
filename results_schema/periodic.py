"""Positions in a cell periodic along y (the bed ``parameters.PERIODIC_Y``): one owner for YADE's side and the figures'.

YADE never wraps a body's position: a grain that crossed the boundary keeps
counting y beyond it.  numpy only, so YADE's own Python imports it too.
"""

import numpy as np


def wrap(y, period):
    """``y`` (m, a number or an array) wrapped into [0, ``period``); a number stays a float."""
    wrapped = np.mod(y, period)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped


def nearest_image(dy, period):
    """The separation ``dy`` (m, a number or an array) to the nearest image; unchanged if ``period`` is 0 or None."""
    if not period:
        return dy
    return dy - period * np.round(np.asarray(dy) / period)
