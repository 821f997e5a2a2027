"""A small hand-built store for the figure and report tests.

The study follows ``results_schema/layout.py``; the summary carries the names
the analysis declares; the snapshots follow the collector's layout.  The
curves are the paper's model (Eq. 10 for the depth, a saturating tilt) with a
superposed 5 Hz oscillation, so the figures have something known to show.
tests/test_figures.py also runs the synthetic study of
``tests/synthetic.py`` through the real analysis.
"""

import json
import os

import numpy as np
import pytest
import xarray as xr

from sinktilt.analysis import regime as reg
from sinktilt.analysis import thresholds as thr
from results_schema import layout, study_extras
from results_schema import parameters as P
from results_schema.tilt import fold_intruder_tilt

FREQ = 5.0
GAMMAS = (0.2, 0.4, 0.6, 0.8, 1.0, 1.2)
SEEDS = (1, 2)
HEIGHT = 0.016
DURATION = 3.0
ONSET = {"noring": 0.3, "ring": 0.35}
ALPHA = {"noring": 0.04, "ring": 0.02}
TILT_MAX = {"noring": 3.0, "ring": 70.0}
#: (intruder, gamma, seed) of the run recorded as failed
FAILED = ("ring", 0.2, 2)


def _final_depth(intruder, gamma):
    return float(np.clip(ALPHA[intruder] * (gamma - ONSET[intruder]), 0.0, HEIGHT)) + 0.0005


def _final_tilt(intruder, gamma):
    return TILT_MAX[intruder] * float(np.clip((gamma - 0.25) / 0.5, 0.0, 1.0))


def _curves(intruder, gamma, seed, time):
    rng = np.random.RandomState(int(1000 * gamma) + 17 * seed + (0 if intruder == "noring" else 5))
    h_end = _final_depth(intruder, gamma) * (1.0 + 0.05 * (seed - 1.5))
    a = 2.0
    wiggle = 0.0003 * gamma * np.sin(2 * np.pi * FREQ * time)
    depth = h_end * (1.0 - np.exp(-a * time)) + wiggle + rng.normal(0, 5e-5, time.size)
    theta = _final_tilt(intruder, gamma) * (1.0 - np.exp(-time / 0.4))
    tilt = np.abs(theta + rng.normal(0, 0.3, time.size))
    return depth, tilt


def build_study(intruders=("noring", "ring")):
    """The hand-built study (xarray.Dataset) following layout.py."""
    time = np.round(np.arange(0.0, DURATION + 1e-9, 1.0 / (8 * FREQ)), 6)
    shape = (len(intruders), len(GAMMAS), len(SEEDS))
    series = dict((n, np.full(shape + (time.size,), np.nan)) for n in layout.STUDY_SERIES)
    run_vars = dict((n, np.full(shape, np.nan)) for n in layout.STUDY_RUN_VARS
                    if layout.STUDY_RUN_VARS[n].dtype != "str")
    run_id = np.empty(shape, dtype=object)
    status = np.empty(shape, dtype=object)
    prov = np.empty(shape, dtype=object)
    folded = np.full(shape + (time.size,), np.nan)
    ramp = np.full(shape, np.nan)
    for i, intr in enumerate(intruders):
        for j, g in enumerate(GAMMAS):
            for k, s in enumerate(SEEDS):
                rid = "%s%02d%d" % (intr[:2], int(round(g * 10)), s) + "0" * 11
                run_id[i, j, k] = rid
                params = {"intruder": intr, "gamma": g, "seed": s, "freq": FREQ, "duration": DURATION,
                          "geometry": "3d", "n_grains": 1000, "grain_diameter": 0.004,
                          "intruder_height": HEIGHT}
                failed = (intr, g, s) == FAILED
                status[i, j, k] = "failed" if failed else "ok"
                prov[i, j, k] = json.dumps({
                    "run_id": rid, "parameters": params, "yade_version": "2023.02a",
                    "script_sha256": "ab" * 32, "git_commit": "0123456789abcdef", "host": "testhost",
                    "exit_status": 1 if failed else 0, "status": status[i, j, k],
                    "log": "runs/%s.log" % rid if failed else ""}, sort_keys=True)
                if failed:
                    continue
                depth, tilt = _curves(intr, g, s, time)
                series["depth"][i, j, k] = depth
                series["tilt"][i, j, k] = tilt
                tilt_folded = fold_intruder_tilt(tilt, intr)
                series["tilt_azimuth"][i, j, k] = 0.0
                series["center_x"][i, j, k] = 0.03
                series["center_y"][i, j, k] = 0.015
                series["center_z"][i, j, k] = 0.05 - depth
                series["wall_x"][i, j, k] = g * 9.81 / (2 * np.pi * FREQ) ** 2 * np.sin(2 * np.pi * FREQ * time)
                series["kinetic_energy"][i, j, k] = 1e-4 * g
                series["intruder_contacts"][i, j, k] = 20.0
                run_vars["recorded_duration"][i, j, k] = DURATION
                run_vars["wall_time"][i, j, k] = 60.0
                run_vars["n_grains"][i, j, k] = 1000
                run_vars["bed_surface_z"][i, j, k] = 0.042
                run_vars["bed_bulk_density"][i, j, k] = 620.0
                run_vars["bed_packing_fraction"][i, j, k] = 0.59
                run_vars["intruder_mass"][i, j, k] = 0.002
                run_vars["intruder_height"][i, j, k] = HEIGHT
                run_vars["intruder_diameter"][i, j, k] = HEIGHT
                folded[i, j, k] = tilt_folded
                ramp[i, j, k] = 1.0 / FREQ
    dims = ("intruder", "gamma", "seed")
    data_vars = {}
    for n, v in layout.STUDY_SERIES.items():
        data_vars[n] = (dims + ("time",), series[n], v.attrs())
    data_vars["tilt_folded"] = (dims + ("time",), folded, study_extras.STUDY_DERIVED_SERIES["tilt_folded"].attrs())
    data_vars["ramp_time"] = (dims, ramp, study_extras.STUDY_RUN_ATTR_VARS["ramp_time"].attrs())
    data_vars["model_version"] = (dims, np.full(ramp.shape, float(P.PARAMETERS_VERSION)),
                                  study_extras.STUDY_RUN_ATTR_VARS["model_version"].attrs())
    for n, v in layout.STUDY_RUN_VARS.items():
        if n == "run_id":
            values = run_id.astype(str)
        elif n == "status":
            values = status.astype(str)
        elif n == "provenance":
            values = prov.astype(str)
        else:
            values = run_vars[n]
        data_vars[n] = (dims, values, v.attrs())
    amplitude = np.array(GAMMAS) * 9.81 / (2 * np.pi * FREQ) ** 2
    coords = {
        "time": ("time", time, layout.STUDY_COORDS["time"].attrs()),
        "intruder": ("intruder", list(intruders), layout.STUDY_COORDS["intruder"].attrs()),
        "gamma": ("gamma", list(GAMMAS), layout.STUDY_COORDS["gamma"].attrs()),
        "seed": ("seed", list(SEEDS), layout.STUDY_COORDS["seed"].attrs()),
        "freq": ((), FREQ, layout.STUDY_COORDS["freq"].attrs()),
        "amplitude": ("gamma", amplitude, layout.STUDY_COORDS["amplitude"].attrs()),
    }
    failed = [str(run_id[intruders.index(FAILED[0]), GAMMAS.index(FAILED[1]), SEEDS.index(FAILED[2])])] \
        if FAILED[0] in intruders else []
    attrs = {"schema_version": layout.SCHEMA_VERSION, "title": "hand-built figure test store",
             "preset": "figtest", "sweep": json.dumps({"gamma": list(GAMMAS), "seed": list(SEEDS)}),
             "failed_runs": json.dumps(failed), "missing_runs": json.dumps([])}
    return xr.Dataset(data_vars, coords, attrs)


def build_summary(study):
    """A summary with the analysis's names, computed from the known curves."""
    intr = [str(v) for v in study["intruder"].values]
    dims = ("intruder", "gamma", "seed")
    shape = (len(intr), len(GAMMAS), len(SEEDS))
    ok = (study["status"] == "ok").values
    last = study["time"] >= DURATION - 1.0
    fd = study["depth"].where(last).mean("time").values
    fds = study["depth"].where(last).std("time").values
    ft = study["tilt"].where(last).mean("time").values
    fts = study["tilt"].where(last).std("time").values
    g = study["gamma"].values[None, :, None]
    sink = np.where(ok, 0.5 + 1.5 * np.minimum(g, 0.9) + 0.0 * fd, np.nan)
    tilt_t = np.where(ok, 0.4 + 0.8 * (g > 0.3), np.nan)
    a = np.where(ok, 2.0, np.nan)
    b = np.where(ok, 2.0 * fd, np.nan)
    per_run = {
        "final_depth": (fd, "m"), "final_depth_std": (fds, "m"), "final_tilt": (ft, "degree"),
        "final_tilt_std": (fts, "degree"), "sink_time": (sink, "s"), "tilt_time": (tilt_t, "s"),
        "sink_time_cyclic": (sink * 1.2, "s"), "tilt_time_cyclic": (tilt_t * 1.2, "s"),
        "initial_sink_velocity": (b, "m/s"), "fit_p0_a": (a, "1/s"), "fit_p0_b": (b, "m/s"),
        "fit_p0_a_err": (a * 0.01, "1/s"), "fit_p0_b_err": (b * 0.01, "m/s"),
        "fit_p1_a": (a / np.where(fd > 0, fd, np.nan), "1/(m s)"), "fit_p1_b": (b, "m/s"),
        "fit_p1_a_err": (a * 0.01, "1/(m s)"), "fit_p1_b_err": (b * 0.01, "m/s"),
        "best_p": (np.where(ok, 0.0, np.nan), "1"),
        "fit_p0_h0": (np.where(ok, 0.0, np.nan), "m"), "fit_p1_h0": (np.where(ok, 0.0, np.nan), "m"),
        "startup_end": (np.where(ok, 0.2, np.nan), "s"),
        # the local surface falls by a tenth of the depth
        "final_immersion": (0.9 * fd, "m"),
        "final_tilt_folded": (np.stack([fold_intruder_tilt(ft[i], n) for i, n in enumerate(intr)]), "degree"),
    }
    data_vars = {}
    for name, (values, units) in per_run.items():
        data_vars[name] = (dims, values, {"units": units, "long_name": name.replace("_", " ")})
    data_vars["included"] = (dims, ok, {"units": "1", "long_name": "run used in the per-Gamma values"})
    regimes = np.full(shape, "", dtype=object)
    for idx in zip(*np.nonzero(ok)):
        regimes[idx] = reg.regime(fd[idx], 0.1 * HEIGHT, ft[idx], data_vars["final_tilt_folded"][1][idx])
    data_vars["regime"] = (dims, regimes.astype(str), {"units": "", "long_name": "regime", "criterion": reg.CRITERION})
    for name in ("final_depth", "final_immersion", "final_tilt", "final_tilt_folded", "sink_time", "tilt_time"):
        values = np.where(ok, data_vars[name][1], np.nan)
        units = data_vars[name][2]["units"]
        mean, spread, ci, n = thr.seed_statistics(values, axis=2)
        for suffix, v in (("_mean", mean), ("_spread", spread), ("_ci95", ci)):
            data_vars[name + suffix] = (("intruder", "gamma"), v, {"units": units, "long_name": name + suffix})
    judged = ok & (regimes != "")
    data_vars["n_seeds"] = (("intruder", "gamma"), judged.sum(axis=2), {"units": "1", "long_name": "seeds"})
    for name, hit in (("fraction_tilted", np.isin(regimes, reg.TILTED)), ("fraction_toppled", regimes == "topples")):
        for suffix, v in zip(("", "_lo", "_hi"), thr.wilson_interval((judged & hit).sum(axis=2), judged.sum(axis=2))):
            data_vars[name + suffix] = (("intruder", "gamma"), v, {"units": "1", "long_name": name + suffix})
    onset = [ONSET[i] for i in intr]
    data_vars["gamma_onset"] = ("intruder", onset, {"units": "1", "long_name": "sinking onset"})
    data_vars["gamma_onset_fit"] = ("intruder", onset, {"units": "1", "long_name": "Eq. 1 onset"})
    data_vars["alpha"] = ("intruder", [ALPHA[i] for i in intr], {"units": "m", "long_name": "Eq. 1 slope"})
    data_vars["gamma_plateau"] = ("intruder", [0.7 if i == "noring" else np.nan for i in intr],
                                  {"units": "1", "long_name": "plateau"})
    data_vars["gamma_tilt_onset"] = ("intruder", [np.nan if i == "noring" else 0.4 for i in intr],
                                     {"units": "1", "long_name": "tilt onset"})
    data_vars["gamma_tilt_plateau"] = ("intruder", [np.nan if i == "noring" else 0.8 for i in intr],
                                       {"units": "1", "long_name": "tilt plateau"})
    for name in ("gamma_onset", "gamma_plateau", "gamma_tilt_onset", "gamma_tilt_plateau"):
        reasons = ["" if np.isfinite(float(data_vars[name][1][n])) else "not reached in the range"
                   for n in range(len(intr))]
        data_vars[name + "_reason"] = ("intruder", np.array(reasons, dtype=str), {"units": "", "long_name": name})
    excluded = [str(v) for v in study["run_id"].values[~ok]]
    coords = dict((c, study[c]) for c in ("intruder", "gamma", "seed"))
    return xr.Dataset(data_vars, coords, {"schema_version": "1", "excluded_runs": json.dumps(excluded)})


def _bed(geometry, rng):
    """Grain centres and radii of a small bed (box 0.06 x 0.03 m, z up)."""
    r = 0.002
    xs = np.arange(r, 0.06, 2 * r)
    zs = np.arange(r, 0.040, 2 * r * 0.87)
    ys = [0.001] if geometry == "quasi2d" else np.arange(r, 0.03, 2 * r)
    pts = []
    for iz, z in enumerate(zs):
        for y in ys:
            for x in xs:
                pts.append((x + (r if iz % 2 else 0.0), y, z))
    pos = np.array(pts) + rng.normal(0, 1e-4, (len(pts), 3))
    return pos, np.full(len(pts), r) * rng.uniform(0.9, 1.1, len(pts))


def write_snapshots(out_dir, study):
    """One snapshot file per completed run, in the collector's layout."""
    folder = os.path.join(out_dir, "snapshots")
    os.makedirs(folder, exist_ok=True)
    for intr in study["intruder"].values:
        for g in study["gamma"].values:
            for s in study["seed"].values:
                run = study.sel(intruder=intr, gamma=g, seed=s)
                if str(run["status"].values) != "ok":
                    continue
                geometry = "quasi2d" if str(intr) == "ring" else "3d"
                rng = np.random.RandomState(int(s))
                pos, rad = _bed(geometry, rng)
                # intruder: a square of member spheres centred above the bed
                m = np.arange(-0.006, 0.0061, 0.004)
                mem = np.array([(0.03 + x, pos[0, 1] if geometry == "quasi2d" else 0.015, 0.050 + z)
                                for x in m for z in m])
                ang = np.radians(float(run["tilt"].values[-1]))
                final_mem = mem - [0.03, 0, 0.05]
                final_mem = np.stack([final_mem[:, 0] * np.cos(ang) + final_mem[:, 2] * np.sin(ang),
                                      final_mem[:, 1],
                                      -final_mem[:, 0] * np.sin(ang) + final_mem[:, 2] * np.cos(ang)], 1)
                final_mem = final_mem + [0.03, 0, 0.05 - float(run["depth"].values[-1])]
                keep = np.linalg.norm((pos - [0.03, pos[0, 1], 0.05])[:, [0, 2]], axis=1) > 0.009
                pos, rad = pos[keep], rad[keep]
                final = pos + rng.normal(0, 4e-4, pos.shape)
                position = np.stack([np.vstack([pos, mem]), np.vstack([final, final_mem])])
                radius = np.concatenate([rad, np.full(len(mem), 0.002)])
                vel = np.zeros_like(position)
                vel[1] = rng.normal(0, 0.05 * g, position[1].shape)
                is_intr = np.concatenate([np.zeros(len(pos), int), np.ones(len(mem), int)])
                rid = str(run["run_id"].values)
                if geometry == "quasi2d":
                    # the collector's form: every field per snapshot, the
                    # shorter snapshot padded (NaN radius, is_intruder -1)
                    pad = ((0, 0), (0, 3))
                    position = np.pad(position, pad + ((0, 0),), constant_values=np.nan)
                    vel = np.pad(vel, pad + ((0, 0),), constant_values=np.nan)
                    radius = np.pad(np.stack([radius, radius]), pad, constant_values=np.nan)
                    is_intr = np.pad(np.stack([is_intr, is_intr]), pad, constant_values=-1)
                    per = ("snapshot", "particle")
                else:
                    per = ("particle",)
                ds = xr.Dataset(
                    {"position": (("snapshot", "particle", "xyz"), position,
                                  layout.SNAPSHOT_FIELDS["position"].attrs()),
                     "radius": (per, radius, layout.SNAPSHOT_FIELDS["radius"].attrs()),
                     "velocity": (("snapshot", "particle", "xyz"), vel, layout.SNAPSHOT_FIELDS["velocity"].attrs()),
                     "is_intruder": (per, is_intr, layout.SNAPSHOT_FIELDS["is_intruder"].attrs())},
                    {"snapshot": ["initial", "final"], "xyz": ["x", "y", "z"]},
                    {"run_id": rid, "intruder": str(intr), "gamma": float(g), "seed": int(s),
                     "amplitude": float(g) * 9.81 / (2 * np.pi * FREQ) ** 2, "geometry": geometry,
                     "time_initial": 0.0, "time_final": DURATION})
                ds.to_netcdf(os.path.join(folder, rid + ".nc"))


def write_store(out_dir, intruders=("noring", "ring"), snapshots=True):
    """Write study.nc, summary.nc and snapshots/ of the hand-built store.

    Returns
    -------
    str
        ``out_dir``.
    """
    os.makedirs(out_dir, exist_ok=True)
    study = build_study(tuple(intruders))
    study.to_netcdf(os.path.join(out_dir, "study.nc"))
    build_summary(study).to_netcdf(os.path.join(out_dir, "summary.nc"))
    if snapshots:
        write_snapshots(out_dir, study)
    return out_dir


def test_hand_built_study_validates():
    """The hand-built study must follow the schema, or the figure tests prove little."""
    from results_schema.validate import validate
    problems = validate(build_study())
    assert not problems, problems


def copy_store(src, dst):
    """Copy the inputs of a store (study, summary, snapshots; not figures) to ``dst``."""
    import shutil
    os.makedirs(dst, exist_ok=True)
    for name in ("study.nc", "summary.nc"):
        if os.path.exists(os.path.join(src, name)):
            shutil.copy2(os.path.join(src, name), os.path.join(dst, name))
    if os.path.isdir(os.path.join(src, "snapshots")):
        shutil.copytree(os.path.join(src, "snapshots"), os.path.join(dst, "snapshots"))
    return dst


_BUILT = {}


@pytest.fixture(scope="session")
def figure_store(tmp_path_factory):
    """The hand-built store with its figures made once: (out_dir, paths).

    Imported by several test modules, each of which gets its own fixture
    object; the cache makes the (slow) figures once per session all the same.
    """
    from sinktilt import plots
    if "store" not in _BUILT:
        out_dir = write_store(str(tmp_path_factory.mktemp("figstore")))
        _BUILT["store"] = (out_dir, plots.make_figures(out_dir, strict=True))
    return _BUILT["store"]
