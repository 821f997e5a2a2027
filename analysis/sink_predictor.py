"""A sinking model that predicts h(t) at a Gamma it was not fitted on.

The paper's model has two parts.  Eq. 1 sets how deep the bed is
fluidized, ``h_f = alpha (Gamma - Gamma*)`` above the onset Gamma*, and
Eq. 9 sinks the body towards its equilibrium depth at a rate the bed's
viscosity sets.  A body cannot sink past the fluidized layer, and in a
deep layer it stops where the buoyancy holds it, so its equilibrium depth
is ``h_eq(Gamma) = min(alpha (Gamma - Gamma*), h_max)`` (0 below Gamma*).
The rate is ``lam(Gamma) = c Gamma**n`` (1/s): the fluidity as a power of
the shaking, as in :mod:`analysis.sink_fit`.  With p = 0 (the paper's
choice after Eq. 12) the depth follows::

    dh/dt = lam(Gamma(t)) * (h_eq(Gamma(t)) - h)      while h < h_eq, else 0

with Gamma(t) the walls' ramp, from h(0) = 0: a body does not rise when
the ramp's early, shallow layer is passed.  Five constants per intruder
(alpha, Gamma*, h_max, c, n) are fitted to every cycle mean of the
training runs together (:func:`fit`); :func:`predict_depth` then needs
only Gamma, the ramp and the times, the inputs of a run.
:func:`leave_one_gamma_out` holds each Gamma out in turn and states the
error against the seeds' own spread.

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
            t_end = float(summary["topple_passage_time"].sel(at))
            ramp = float(study["ramp_time"].sel(at)) if "ramp_time" in study else 0.0
            mid, mean = depth_cycles(t, study["depth"].sel(at).values, freq, t_end)
            if mid.size:
                out.append(Run(float(gamma), int(seed), ramp, freq, mid, mean, t_end, bool(np.isfinite(t_end))))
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
        training Gamma), ``success`` and ``message``.

    Raises
    ------
    ValueError
        With fewer than 3 Gamma among ``runs``: five constants need them.
    """
    gammas = sorted(set(r.gamma for r in runs))
    if len(gammas) < 3:
        raise ValueError("fit: %d Gamma values among the runs; the predictor needs at least 3" % len(gammas))
    deepest = max(float(np.max(r.mean)) for r in runs)

    def residuals(x):
        k = _unpack(x)
        return np.concatenate([predict_cycles(r, k) - r.mean for r in runs])

    # a few starts: the layer's onset and the ramp exponent trade off against each other, and one
    # start alone finds a wrong minimum in synthetic tests; the layer starts out reaching the deepest
    # sinking at the largest Gamma, at a rate of 1/s
    lower = [-np.inf, 0.0, -np.inf, -np.inf, 0.0]
    # a rate above 100/s sinks within one cycle, which cycle means cannot tell apart; the bound keeps the ramp's sum finite
    upper = [np.inf, gammas[-1], np.log(5.0 * deepest), np.log(100.0), 8.0]
    res = None
    for onset in (0.1 * gammas[0], 0.9 * gammas[0]):
        for n in (0.2, 1.0, 2.5):
            x0 = [np.log(deepest / max(gammas[-1] - onset, 1e-3)), onset, np.log(deepest), 0.0, n]
            trial = least_squares(residuals, x0, bounds=(lower, upper), x_scale="jac", max_nfev=2000)
            if res is None or trial.cost < res.cost:
                res = trial
    r = residuals(res.x)
    return dict(constants=_unpack(res.x), rms=float(np.sqrt(np.mean(r ** 2))), n_runs=len(runs),
                gammas=gammas, success=bool(res.success), message=str(res.message))


def final_depth(run):
    """A run's final depth (m): the mean of its last :data:`FINAL_CYCLES` cycle means; NaN for a toppled run."""
    return float("nan") if run.toppled else float(np.mean(run.mean[-FINAL_CYCLES:]))


def _interpolated_final(runs, gamma):
    """The runs' seed-mean final depth interpolated linearly in Gamma at ``gamma`` (m; nearest outside)."""
    finals = {}
    for r in runs:
        finals.setdefault(r.gamma, []).append(final_depth(r))
    known = sorted((g, np.nanmean(v)) for g, v in finals.items() if np.isfinite(v).any())
    if not known:
        return float("nan")
    g, v = zip(*known)
    return float(np.interp(gamma, g, v))


def leave_one_gamma_out(runs):
    """Hold each Gamma out, fit on the others, predict the held-out runs.

    Parameters
    ----------
    runs : list of Run
        Every run of one intruder.

    Returns
    -------
    list of dict
        One per held-out Gamma: ``gamma``, ``seeds`` (runs), ``toppled``
        (of them), ``constants`` (fitted without it), ``predicted_final``
        (m, the prediction at the record's end), ``measured_final`` (mean
        over the seeds that did not topple, m), ``seed_sd`` (their standard
        deviation, m; NaN with fewer than 2), ``error`` (predicted -
        measured, m), ``curve_rms`` (m: the prediction against each seed's
        cycle means, up to its topple, pooled) and ``seed_rms`` (m: each
        seed against the other seeds' mean at the same cycles, pooled: the
        error a perfect model of the mean would still make); and the baseline
        a model must beat, ``baseline_final`` (m: the training Gamma's
        measured finals interpolated linearly in Gamma, the nearest one
        outside their range) and ``baseline_error``.
    """
    rows = []
    for gamma in sorted(set(r.gamma for r in runs)):
        held = [r for r in runs if r.gamma == gamma]
        trained = fit([r for r in runs if r.gamma != gamma])
        k = trained["constants"]
        longest = max(held, key=lambda r: r.mid.size)
        predicted = predict_cycles(longest, k)
        finals = np.array([final_depth(r) for r in held])
        standing = finals[np.isfinite(finals)]
        curve_err = np.concatenate([predict_cycles(r, k) - r.mean for r in held])
        seed_err = []
        for i, r in enumerate(held):
            others = [o for j, o in enumerate(held) if j != i]
            for m, v in zip(r.mid, r.mean):
                vals = [o.mean[np.argmin(np.abs(o.mid - m))] for o in others if np.min(np.abs(o.mid - m)) < 1e-6]
                if vals:
                    seed_err.append(v - np.mean(vals))
        measured = float(np.mean(standing)) if standing.size else float("nan")
        baseline = _interpolated_final([r for r in runs if r.gamma != gamma], gamma)
        rows.append(OrderedDict([
            ("gamma", gamma), ("seeds", len(held)), ("toppled", int(sum(r.toppled for r in held))),
            ("constants", k), ("predicted_final", float(predicted[-1])), ("measured_final", measured),
            ("seed_sd", float(np.std(standing, ddof=1)) if standing.size > 1 else float("nan")),
            ("error", float(predicted[-1]) - measured),
            ("curve_rms", float(np.sqrt(np.mean(curve_err ** 2)))),
            ("seed_rms", float(np.sqrt(np.mean(np.square(seed_err)))) if seed_err else float("nan")),
            ("baseline_final", baseline), ("baseline_error", baseline - measured),
        ]))
    return rows
