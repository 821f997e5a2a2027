"""A summary.nc-like dataset of a campaign of arms, for the claims scripts' tests (no YADE: numbers only).

The one-change campaigns (size-ratio, friction-yield) collect into a
summary with a ``variant`` dimension whose coordinates are the parameters
that tell the arms apart; :func:`arm_summary` builds one with chosen
per-run values, so that a test knows what each pre-registered test must
find.
"""

import numpy as np
import xarray as xr

INTRUDERS = ("noring", "ring")
#: the per-run measures the claims read, and the value a run gets when a test does not set it
DEFAULTS = dict(max_rotation=5.0, final_immersion=0.02, final_depth=0.015, tilt_passage_time=np.nan,
                topple_passage_time=np.nan,
                surface_slip_ratio=0.5)


def arm_summary(arms, gammas, seeds, duration, values=None, included=None, scalars=None, design=None):
    """A summary of ``arms`` x intruder x Gamma x seed.

    Parameters
    ----------
    arms : list of dict
        Each arm's parameters, e.g. ``[{"grain_diameter": 0.004}, ...]``: one
        variant each, the keys its coordinates (every arm names the same keys).
    gammas, seeds : sequence
        The axes.
    duration : float
        Every run's ``record_end`` (s).
    values : dict, optional
        ``{measure: array [arm, intruder, gamma, seed]}`` (broadcast); the
        others take :data:`DEFAULTS`.
    included : array_like [arm, intruder, gamma, seed] of 0/1, optional
        1 everywhere by default; a 0 run gets status "failed" and an
        exclusion reason.
    scalars : dict, optional
        Scalar parameter coordinates (e.g. ``{"friction": 0.3}``).
    design : arm_claims.Design, optional
        Whose run ids the runs get (``arms`` must then be ``design.arms``), so that
        the claims find every design run in the summary; else made-up ids.
    """
    shape = (len(arms), len(INTRUDERS), len(gammas), len(seeds))
    dims = ("variant", "intruder", "gamma", "seed")
    values = dict(values or {})
    inc = np.ones(shape, int) if included is None else np.broadcast_to(np.asarray(included, int), shape).copy()
    data = {}
    for name, default in DEFAULTS.items():
        data[name] = (dims, np.broadcast_to(np.asarray(values.pop(name, default), float), shape).copy())
    for name, v in values.items():
        data[name] = (dims, np.broadcast_to(np.asarray(v, float), shape).copy())
    data["record_end"] = (dims, np.full(shape, float(duration)))
    data["included"] = (dims, inc)
    ids = np.array(["%016x" % (i + 1) for i in range(int(np.prod(shape)))], dtype=object).reshape(shape)
    if design is not None:
        for k, where in enumerate(arms):
            mine = set(design.arm_run_ids(where))
            for r in design.records:
                p = r.params
                if r.run_id in mine and p["intruder"] in INTRUDERS:
                    ids[k, INTRUDERS.index(p["intruder"]), list(gammas).index(p["gamma"]),
                        list(seeds).index(p["seed"])] = r.run_id
    data["run_id"] = (dims, ids)
    data["status"] = (dims, np.where(inc == 1, "ok", "failed").astype(object))
    data["exclusion_reason"] = (dims, np.where(inc == 1, "", "the run failed").astype(object))
    coords = dict(intruder=list(INTRUDERS), gamma=[float(g) for g in gammas], seed=[int(s) for s in seeds],
                  variant=[",".join("%s=%g" % kv for kv in sorted(a.items())) for a in arms])
    for key in arms[0]:
        coords[key] = ("variant", [a[key] for a in arms])
    for key, value in (scalars or {}).items():
        coords[key] = value
    return xr.Dataset(data, coords=coords)
