"""A sinking model that predicts h(t) at a Gamma it was not fitted on: phenomenological, after the paper's Eq. 1.

The paper's Eq. 1 sets how deep the bed is fluidized, ``h_f = alpha (Gamma
- Gamma*)`` above the onset Gamma*.  The runs' own fits from the start of
the shaking (:mod:`sinktilt.analysis.sink_fit`) show the final depth rising with
Gamma and then holding at a plateau, while the rate changes little.  Eq. 9
does not give that: at p = 0 its equilibrium is the isostatic depth, which
does not depend on Gamma and is about H here, not the plateau's 0.6 H.
So the predictor is a relaxation towards an equilibrium depth that is the
fluidized layer's up to an empirical plateau,
``h_eq(Gamma) = min(alpha (Gamma - Gamma*), h_max)`` (0 below Gamma*).
h_max is measured, not derived: it is what holds the body above its
isostatic depth (the bed's yield or friction; not resolved here).  The rate
is ``lam(Gamma) = c Gamma**n`` (1/s).  The depth follows::

    dh/dt = lam(Gamma(t)) * (h_eq(Gamma(t)) - h)      while h < h_eq, else 0

with Gamma(t) the walls' ramp, from h(0) = 0: a body does not rise when
the ramp's early, shallow layer is passed.  Five constants per intruder
(alpha, Gamma*, h_max, c, n) are fitted to every cycle mean of the
training runs together (:func:`fit`); :func:`predict_depth` then needs
only Gamma, the ramp and the times, the inputs of a run.
:func:`leave_one_gamma_out` holds each Gamma out in turn, states the
error against the seeds' own scatter and the standard error of their
mean, and against a baseline without a model: the neighbouring Gamma's
measured curves, interpolated in Gamma (extrapolated linearly at the
ends).  The form (the cap) was chosen after the fits of every Gamma had
been seen, so the held-out scores test the constants, not the form.

A toppled body is not sinking: each run is used up to the first time it
turned past the topple angle (its ``t_end``), and the final depths compared
are those of the seeds that did not topple.
"""

from collections import OrderedDict, namedtuple

import numpy as np
from scipy.optimize import least_squares

from .sink_fit import cycle_average, depth_cycles

#: the fitted constants, in order: m per unit Gamma, 1, m, 1/s, 1
CONSTANTS = ("alpha", "gamma_star", "h_max", "c", "n")
#: the step (s) of the ramp's sum: 1 ms is 1/200 of a 5 Hz cycle; after the ramp h(t) is exact
STEP = 1e-3
#: how many cycles at the record's end make a run's final depth
FINAL_CYCLES = 2

#: one run as the predictor sees it
Run = namedtuple("Run", "gamma seed ramp_time freq mid mean t_end toppled")


def equilibrium_depth(gamma, alpha, gamma_star, h_max):
    """``min(alpha (Gamma - Gamma*), h_max)``, 0 below Gamma* (m)."""
    return np.clip(alpha * (np.asarray(gamma, dtype=float) - gamma_star), 0.0, h_max)


def predict_depth(t, gamma, ramp_time, constants):
    """The predicted depth h(t) (m) of a run at ``gamma`` whose walls ramp over ``ramp_time``.

    Parameters
    ----------
    t : array_like
        Times since the shaking started (s), >= 0.
    gamma : float
        The run's Gamma at the full amplitude.
    ramp_time : float
        The linear amplitude ramp (s); 0 or NaN for none.
    constants : mapping
        :data:`CONSTANTS` to their values (:func:`fit`'s ``constants``).

    Returns
    -------
    numpy.ndarray
        h on ``t`` (m), from h(0) = 0.
    """
    t = np.asarray(t, dtype=float)
    alpha, gamma_star, h_max, c, n = (float(constants[k]) for k in CONSTANTS)
    target = float(equilibrium_depth(gamma, alpha, gamma_star, h_max))
    rate = c * gamma ** n
    ramped = bool(np.isfinite(ramp_time) and ramp_time > 0)
    t_ramp = float(ramp_time) if ramped else 0.0
    h_ramp = 0.0
    during = np.zeros(0)
    if ramped:
        # the ramp in steps: Gamma(t) only rises, so the layer's depth does too and the body never
        # passes it; the recurrence h' = d h + (1 - d) target is then linear and sums in closed form
        grid = np.arange(0.0, t_ramp + 0.5 * STEP, STEP)
        grid[-1] = t_ramp
        width = np.diff(grid)
        g_t = gamma * (grid[:-1] + 0.5 * width) / t_ramp
        step_target = equilibrium_depth(g_t, alpha, gamma_star, h_max)
        step_log = -c * g_t ** n * width
        log_d = np.concatenate([[0.0], np.cumsum(step_log)])
        gain = step_target * -np.expm1(step_log) * np.exp(-log_d[1:])
        h_grid = np.exp(log_d) * np.concatenate([[0.0], np.cumsum(gain)])
        h_ramp = float(h_grid[-1])
        during = np.interp(t, grid, h_grid)
    after = np.clip(t - t_ramp, 0.0, None)
    h_after = target + (h_ramp - target) * np.exp(-rate * after) if target > h_ramp else np.full(t.shape, h_ramp)
    return np.where(t < t_ramp, during, h_after) if ramped else h_after


def predict_cycles(run, constants, gamma=None):
    """The prediction's mean over each of ``run``'s cycles (m), to compare with its cycle means."""
    gamma = run.gamma if gamma is None else gamma
    return cycle_average(lambda tt: predict_depth(tt, gamma, run.ramp_time, constants), run.mid, run.freq)


def run_from_record(time, depth, freq, ramp_time, t_end, gamma, seed):
    """A :class:`Run` from one run's depth record, cut at ``t_end`` (its topple; NaN: none); None if no whole cycle."""
    mid, mean = depth_cycles(time, depth, freq, t_end)
    if not mid.size:
        return None
    return Run(float(gamma), int(seed), float(ramp_time), float(freq), mid, mean, float(t_end), bool(np.isfinite(t_end)))


def runs_of(study, summary, intruder):
    """The :class:`Run` of every included run of ``intruder`` in a collected study.

    Parameters
    ----------
    study, summary : xarray.Dataset
        A study on (intruder, gamma, seed, time) and its analysis
        (``included``, ``topple_passage_time``).
    intruder : str
        The intruder to take; a run is cut at the summary's
        ``topple_passage_time`` (the regime's topple angle).

    Returns
    -------
    list of Run
    """
    t = study["time"].values
    freq = float(study["freq"].values)
    out = []
    for gamma in study["gamma"].values:
        for seed in study["seed"].values:
            at = dict(intruder=intruder, gamma=gamma, seed=seed)
            if not int(summary["included"].sel(at)):
                continue
            ramp = float(study["ramp_time"].sel(at)) if "ramp_time" in study else 0.0
            run = run_from_record(t, study["depth"].sel(at).values, freq, ramp,
                                  float(summary["topple_passage_time"].sel(at)), gamma, seed)
            if run is not None:
                out.append(run)
    return out


def _unpack(x):
    return OrderedDict(zip(CONSTANTS, (np.exp(x[0]), x[1], np.exp(x[2]), np.exp(x[3]), x[4])))


def fit(runs):
    """Fit the five :data:`CONSTANTS` to every cycle mean of ``runs`` together.

    Parameters
    ----------
    runs : list of Run
        The training runs (several Gamma; at least two above the onset).

    Returns
    -------
    dict
        ``constants`` (an OrderedDict of :data:`CONSTANTS`), ``rms`` (m,
        over every training cycle mean), ``n_runs``, ``gammas`` (the
        training Gamma), ``success`` and ``message``; ``starts``, every
        start's end as ``(cost, constants)`` in the order tried (the best is
        ``constants``), to show where the data leave the constants loose.

    Raises
    ------
    ValueError
        With fewer than 3 Gamma among ``runs``: five constants need them.
    """
    gammas = sorted(set(r.gamma for r in runs))
    if len(gammas) < 3:
        raise ValueError("fit: %d Gamma values among the runs; the predictor needs at least 3" % len(gammas))
    deepest = max(float(np.max(r.mean)) for r in runs)
    # seeds of one Gamma whose records cover the same cycles (none toppled) share their prediction:
    # computed once for them, by the very call each would make (so the fit is the same to the bit)
    distinct = OrderedDict()
    for r in runs:
        distinct.setdefault((r.gamma, r.ramp_time, r.freq, r.mid.tobytes()), r)
    keys = [(r.gamma, r.ramp_time, r.freq, r.mid.tobytes()) for r in runs]

    def residuals(x):
        k = _unpack(x)
        cycles = dict((key, predict_cycles(r, k)) for key, r in distinct.items())
        return np.concatenate([cycles[key] - r.mean for key, r in zip(keys, runs)])

    # eight starts: the layer's onset and the ramp exponent trade off against each other, and the
    # cost has several minima (one start finds a wrong one in synthetic tests; six missed paper2d's
    # best without Gamma = 0.4 by 1.5 % in rms); the layer starts out reaching the deepest sinking at
    # the largest Gamma, at a rate of 1/s
    lower = [-np.inf, 0.0, -np.inf, -np.inf, 0.0]
    # a rate above 100/s sinks within one cycle, which cycle means cannot tell apart (the bound keeps the ramp's sum
    # finite); a layer deepening by 10 m per unit Gamma is a step, as good as any steeper one
    upper = [np.log(10.0), gammas[-1], np.log(5.0 * deepest), np.log(100.0), 8.0]
    res, starts = None, []
    for onset in (0.1 * gammas[0], 0.9 * gammas[0]):
        for n in (0.0, 0.2, 1.0, 2.5):
            x0 = [np.log(deepest / max(gammas[-1] - onset, 1e-3)), onset, np.log(deepest), 0.0, n]
            trial = least_squares(residuals, x0, bounds=(lower, upper), x_scale="jac", max_nfev=2000)
            starts.append((float(trial.cost), _unpack(trial.x)))
            if res is None or trial.cost < res.cost:
                res = trial
    r = residuals(res.x)
    return dict(constants=_unpack(res.x), rms=float(np.sqrt(np.mean(r ** 2))), n_runs=len(runs),
                gammas=gammas, success=bool(res.success), message=str(res.message), starts=starts)


def final_depth(run):
    """A run's final depth (m): the mean of its last :data:`FINAL_CYCLES` cycle means; NaN for a toppled run."""
    return float("nan") if run.toppled else float(np.mean(run.mean[-FINAL_CYCLES:]))


def _cycle_index(run):
    """Each cycle mean's index in the record (cycle k is [k/f, (k+1)/f))."""
    return np.round(run.mid * run.freq - 0.5).astype(int)


def cell_curves(runs):
    """Per Gamma, the seeds' cycle means on one cycle index: {Gamma: (n_cycles, n_seeds) array, NaN where cut}."""
    out = {}
    for gamma in sorted(set(r.gamma for r in runs)):
        cell = [r for r in runs if r.gamma == gamma]
        length = max(int(_cycle_index(r).max()) + 1 for r in cell)
        table = np.full((length, len(cell)), np.nan)
        for j, r in enumerate(cell):
            table[_cycle_index(r), j] = r.mean
        out[gamma] = table
    return out


def seed_scatter(table):
    """The seeds' standard deviation about their cell mean, pooled over the cycles (m; NaN without 2 seeds).

    A model that gave the cell's true mean curve would miss each seed by
    this much (rms): the benchmark of :func:`leave_one_gamma_out`'s
    ``curve_rms``.
    """
    counts = np.sum(np.isfinite(table), axis=1)
    rows = counts >= 2
    if not rows.any():
        return float("nan")
    deviations = table[rows] - np.nanmean(table[rows], axis=1, keepdims=True)
    return float(np.sqrt(np.nansum(deviations ** 2) / np.sum(counts[rows] - 1)))


def _line_in_gamma(known, gamma):
    """Linear interpolation in Gamma, and linear extrapolation from the two nearest outside (clipped at 0)."""
    g, v = (np.asarray(x, dtype=float) for x in zip(*known))
    if g.size == 1:
        return float(v[0])
    if g[0] <= gamma <= g[-1]:
        return float(np.interp(gamma, g, v))
    pair = slice(0, 2) if gamma < g[0] else slice(-2, None)
    slope = (v[pair][1] - v[pair][0]) / (g[pair][1] - g[pair][0])
    return float(max(0.0, v[pair][0] + slope * (gamma - g[pair][0])))


def baseline_curve(curves, gamma, length):
    """The baseline a predictor must beat: the other Gamma's seed-mean curves, cycle by cycle, linear in Gamma.

    Parameters
    ----------
    curves : dict
        :func:`cell_curves` of the training runs.
    gamma : float
        The held-out Gamma.
    length : int
        Cycles to give.

    Returns
    -------
    numpy.ndarray
        One value per cycle (m), from the Gamma with a seed still standing
        at that cycle; NaN where fewer than one has.
    """
    out = np.full(length, np.nan)
    for c in range(length):
        known = [(g, float(np.nanmean(t[c]))) for g, t in sorted(curves.items())
                 if c < t.shape[0] and np.isfinite(t[c]).any()]
        if known:
            out[c] = _line_in_gamma(known, gamma)
    return out


def held_out_fits(runs):
    """{Gamma: :func:`fit` of the runs at every other Gamma}, for each Gamma of ``runs`` in increasing order.

    The one place a Gamma is held out of its own prediction: :func:`leave_one_gamma_out` scores these
    fits and :mod:`sinktilt.analysis.predicted_immersion` feeds them to the regime rules.
    """
    return OrderedDict((gamma, fit([r for r in runs if r.gamma != gamma]))
                       for gamma in sorted(set(r.gamma for r in runs)))


def leave_one_gamma_out(runs):
    """Hold each Gamma out, fit on the others, predict the held-out runs, and score it against a baseline.

    Parameters
    ----------
    runs : list of Run
        Every run of one intruder.

    Returns
    -------
    list of dict
        One per held-out Gamma:

        - ``gamma``, ``seeds`` (runs), ``toppled`` (of them), ``standing``
          (the others), ``inside`` (whether the Gamma lies between trained
          ones: else the prediction extrapolates), ``constants`` (fitted
          without it);
        - ``predicted_final`` (m, the prediction's mean over the record's
          last :data:`FINAL_CYCLES` cycles), ``measured_final`` (the standing
          seeds' mean of :func:`final_depth`), ``seed_sd`` (their standard
          deviation), ``error`` (predicted - measured) and ``z`` (the error
          over the standard error of the measured mean, NaN with fewer than
          2 standing seeds);
        - ``curve_rms`` (m: the prediction against every seed's cycle
          means, up to its topple, pooled) and ``seed_scatter`` (m:
          :func:`seed_scatter`, what ``curve_rms`` would be for a model of
          the true mean curve);
        - the baseline's ``baseline_final``, ``baseline_error`` and
          ``baseline_curve_rms`` (:func:`baseline_curve`; its final from the
          same last cycles).
    """
    curves = cell_curves(runs)
    rows = []
    gammas = sorted(curves)
    for gamma, trained in held_out_fits(runs).items():
        k = trained["constants"]
        held = [r for r in runs if r.gamma == gamma]
        longest = max(held, key=lambda r: r.mid.size)
        predicted = predict_cycles(longest, k)
        finals = np.array([final_depth(r) for r in held])
        standing = finals[np.isfinite(finals)]
        curve_err = np.concatenate([predict_cycles(r, k) - r.mean for r in held])
        base = baseline_curve(dict((g, t) for g, t in curves.items() if g != gamma), gamma, curves[gamma].shape[0])
        base_err = np.concatenate([base[_cycle_index(r)] - r.mean for r in held])
        measured = float(np.mean(standing)) if standing.size else float("nan")
        sd = float(np.std(standing, ddof=1)) if standing.size > 1 else float("nan")
        final = float(np.mean(predicted[-FINAL_CYCLES:]))
        base_final = float(np.mean(base[-FINAL_CYCLES:]))
        rows.append(OrderedDict([
            ("gamma", gamma), ("seeds", len(held)), ("toppled", int(sum(r.toppled for r in held))),
            ("standing", int(standing.size)), ("inside", bool(gammas[0] < gamma < gammas[-1])), ("constants", k),
            ("predicted_final", final), ("measured_final", measured), ("seed_sd", sd),
            ("error", final - measured), ("z", (final - measured) / (sd / np.sqrt(standing.size))
                                          if standing.size > 1 and sd > 0 else float("nan")),
            ("curve_rms", float(np.sqrt(np.mean(curve_err ** 2)))), ("seed_scatter", seed_scatter(curves[gamma])),
            ("baseline_final", base_final), ("baseline_error", base_final - measured),
            ("baseline_curve_rms", float(np.sqrt(np.nanmean(base_err ** 2)))),
        ]))
    return rows
