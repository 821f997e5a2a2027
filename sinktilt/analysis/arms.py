"""One arm of a campaign that changes one thing: its runs as [gamma, seed] arrays and its seeds' values.

A campaign such as size-ratio (D/d) or friction-yield (a friction) is a
sweep of several products, one per arm.  Collected, its summary has a
``variant`` dimension whose coordinates are the parameters that differ
between the products (``grain_diameter``, ``intruder_friction``, ...); a
study of one product has them as scalars.  :class:`Arm` finds its variant
by those parameter values and reads a measure of one intruder as an array
over the design's Gamma and seeds, NaN wherever a run is not analysed.

The unit is the seed's bed: within an arm, every run of a seed shares its
bed, so a seed's value of a measure is its mean over the Gamma, and a seed
counts only when every run of it in the arm is analysed
(:attr:`Arm.complete`).  Seed values keep the design's seed order (NaN
for a seed that does not count), so that two arms on the same beds pair by
position and the tests of :mod:`sinktilt.analysis.paired` drop the
incomplete pairs themselves.
"""

import numpy as np

from results_schema import shapes


def same_value(values, wanted):
    """Elementwise: parameter ``values`` equal ``wanted``; a text exactly, a number to rounding.

    The one test of "the same parameter value" for the arms, their runs and
    their Gamma: the values come from TOML, JSON and netCDF, each with its own
    last digit.
    """
    values = np.atleast_1d(values)
    if isinstance(wanted, str) or values.dtype.kind in "OUS":
        return values.astype(str) == str(wanted)
    return np.isclose(values.astype(float), float(wanted), rtol=1e-9, atol=0.0)


def variant_index(summary, where):
    """The ``variant`` index of the runs whose parameters are ``where`` (a dict), or None if there are none.

    For a summary without a ``variant`` dimension, 0 if its scalar
    parameters match and None if not.  A parameter the summary does not
    carry at all matches nothing: an arm is never guessed.
    """
    for name in where:
        if name not in summary.variables:
            return None
    if "variant" not in summary.dims:
        ok = all(bool(same_value(summary[name].values, value).all()) for name, value in where.items())
        return 0 if ok else None
    hit = np.ones(summary.sizes["variant"], dtype=bool)
    for name, value in where.items():
        coord = summary[name]
        if "variant" in coord.dims:
            hit &= same_value(coord.values, value)
        elif not same_value(coord.values, value).all():
            return None
    found = np.flatnonzero(hit)
    if found.size > 1:
        raise ValueError("arm %r matches %d variants of the summary (%s): name more parameters"
                         % (where, found.size, ", ".join(str(v) for v in summary["variant"].values[found])))
    return int(found[0]) if found.size else None


class Arm(object):
    """One arm of a variant study, read as arrays [gamma, seed].

    Parameters
    ----------
    summary : xarray.Dataset or None
        The campaign's ``summary.nc`` (None: not analysed yet; every value NaN).
    name : str
        The arm's label in the output (e.g. "D/d = 14").
    where : dict
        The parameter values that pick its variant (e.g. ``{"grain_diameter": 0.002}``).
    gammas, seeds : sequence
        The design's Gamma and seeds, the arrays' axes.
    intruders : sequence of str
        The intruders whose runs make a seed complete.
    """

    def __init__(self, summary, name, where, gammas, seeds, intruders=(shapes.NORING, shapes.RING)):
        self.name, self.where = name, dict(where)
        self.gammas, self.seeds, self.intruders = tuple(gammas), tuple(seeds), tuple(intruders)
        self.summary = summary
        self.index = None if summary is None else variant_index(summary, self.where)

    def _axes(self):
        """(intruder labels, Gamma positions, seed positions) of the design's axes in the summary (-1: absent)."""
        if getattr(self, "_positions", None) is None:
            gammas = np.asarray(self.summary["gamma"].values, float)
            seeds = np.asarray(self.summary["seed"].values).astype(int)

            def position(found):
                return int(found[0]) if found.size else -1
            self._positions = (np.asarray(self.summary["intruder"].values).astype(str),
                               np.array([position(np.flatnonzero(same_value(gammas, g))) for g in self.gammas]),
                               np.array([position(np.flatnonzero(seeds == s)) for s in self.seeds]))
        return self._positions

    def _run_array(self, name, intruder, fill):
        """A per-run variable of one intruder on the design's [gamma, seed] axes, ``fill`` where it has no run.

        The variable is read whole, once per (name, intruder): the claims ask for the same arrays many times.
        """
        cache = self.__dict__.setdefault("_cache", {})
        if (name, intruder) in cache:
            return cache[(name, intruder)].copy()
        text = isinstance(fill, str)
        out = np.full((len(self.gammas), len(self.seeds)), fill, dtype=object if text else float)
        if self.index is not None:
            intruders, g, k = self._axes()
            if intruder in intruders:
                da = self.summary[name]
                if "variant" in da.dims:
                    da = da.isel(variant=self.index)
                values = da.isel(intruder=int(np.flatnonzero(intruders == intruder)[0]))
                values = values.transpose("gamma", "seed").values
                have = (g >= 0)[:, None] & (k >= 0)[None, :]
                picked = values[np.ix_(np.where(g >= 0, g, 0), np.where(k >= 0, k, 0))]
                out[have] = picked[have].astype(object if text else float)
        cache[(name, intruder)] = out
        return out.copy()

    def included(self, intruder):
        """1 where the run is analysed, 0 where not (or absent), as [gamma, seed]."""
        if self.summary is None or "included" not in self.summary:
            return np.zeros((len(self.gammas), len(self.seeds)))
        return np.nan_to_num(self._run_array("included", intruder, np.nan)).astype(float)

    def runs(self, measure, intruder):
        """``measure`` of ``intruder``'s runs as [gamma, seed] floats, NaN where a run is not analysed."""
        values = self._run_array(measure, intruder, np.nan).astype(float)
        return np.where(self.included(intruder) == 1, values, np.nan)

    def texts(self, name, intruder):
        """A per-run text variable (``run_id``, ``status``, ``exclusion_reason``) as [gamma, seed], '' if absent."""
        if self.summary is None or name not in self.summary:
            return np.full((len(self.gammas), len(self.seeds)), "", dtype=object)
        return self._run_array(name, intruder, "")

    @property
    def complete(self):
        """Boolean per design seed: every run of it in the arm (every intruder, every Gamma) analysed.

        Derived once from :meth:`included` (the summary does not change under an arm); a copy each time.
        """
        if getattr(self, "_complete", None) is None:
            self._complete = np.all([self.included(i) == 1 for i in self.intruders], axis=(0, 1)) \
                if self.intruders else np.zeros(len(self.seeds), dtype=bool)
        return self._complete.copy()

    def seed_values(self, values):
        """Per design seed, the mean over the Gamma of ``values`` [gamma, seed]; NaN for a seed not complete."""
        values = np.asarray(values, float)
        with np.errstate(invalid="ignore"):
            return np.where(self.complete, np.mean(values, axis=0), np.nan)

    def seed_measure(self, measure, intruder):
        """:meth:`seed_values` of ``measure`` of ``intruder``."""
        return self.seed_values(self.runs(measure, intruder))

    def at_gamma(self, values, gamma):
        """The complete seeds' values at one Gamma (NaN for the others), in the design's seed order."""
        row = int(np.flatnonzero(same_value(np.asarray(self.gammas, float), gamma))[0])
        return np.where(self.complete, np.asarray(values, float)[row], np.nan)

    def analysed_ids(self):
        """The run ids of the arm's analysed runs (every intruder)."""
        return set(str(i) for intruder in self.intruders
                   for i, inc in zip(self.texts("run_id", intruder).ravel(), self.included(intruder).ravel())
                   if i and inc == 1)

    def not_analysed(self):
        """The arm's runs present in the summary but not analysed: (intruder, gamma, seed, run_id, why) tuples."""
        out = []
        for intruder in self.intruders:
            ids, status = self.texts("run_id", intruder), self.texts("status", intruder)
            reason, included = self.texts("exclusion_reason", intruder), self.included(intruder)
            for j, gamma in enumerate(self.gammas):
                for k, seed in enumerate(self.seeds):
                    if ids[j, k] and included[j, k] != 1:
                        out.append((intruder, gamma, seed, str(ids[j, k]),
                                    str(reason[j, k]) or str(status[j, k]) or "not analysed"))
        return out
