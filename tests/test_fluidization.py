"""Known answers for the bed's sliding threshold (sinktilt.analysis.fluidization)."""

import numpy as np

from sinktilt.analysis import fluidization


def _slip(amplitude, drift=0.0, freq=5.0, duration=1.5, dt=0.005, noise=0.0, seed=0):
    t = np.arange(0, duration + 1e-9, dt)
    rng = np.random.default_rng(seed)
    return t, amplitude * np.sin(2 * np.pi * freq * t + 0.4) + drift * t + noise * rng.standard_normal(t.size)


def test_amplitude_of_a_drifting_sine_is_recovered():
    t, y = _slip(1.2e-3, drift=4e-3, noise=2e-6)
    assert abs(fluidization.slip_amplitude(t, y, 5.0) - 1.2e-3) < 0.02 * 1.2e-3


def test_amplitude_needs_a_whole_cycle():
    t, y = _slip(1e-3, duration=0.1)
    assert np.isnan(fluidization.slip_amplitude(t, y, 5.0))


def test_threshold_is_the_first_gamma_that_slides_for_good():
    gamma = np.array([0.5, 0.1, 0.2, 0.3, 0.4, 0.6])
    ratio = np.array([1.1, 0.3, 0.7, 0.3, 0.9, 1.2])  # 0.2 is a lone jolt: not yet sliding
    out = fluidization.sliding_threshold(gamma, ratio, floor=0.5)
    assert out["gamma_slide"] == 0.4 and out["gamma_last_solid"] == 0.3


def test_threshold_missing_when_nothing_slides():
    out = fluidization.sliding_threshold([0.1, 0.2], [0.2, 0.3], floor=0.5)
    assert np.isnan(out["gamma_slide"]) and "never" in out["reason"]


def test_pipeline_slip_ratio_and_threshold_from_a_study():
    from sinktilt.analysis.pipeline import analyze_study
    from tests.synthetic import make_synthetic_study
    study = make_synthetic_study(intruders=("none",), seeds=(1,), duration=1.5)
    gamma = study["gamma"].values
    amplitude = gamma * 9.81 / (2 * np.pi * 5.0) ** 2
    ratio = np.where(gamma >= 0.45, 1.1, 0.2)  # the bed slides from 0.45
    t = study["time"].values
    slip = (ratio * amplitude)[:, None] * np.sin(2 * np.pi * 5.0 * t)[None, :]
    study["surface_slip"] = (("intruder", "gamma", "seed", "time"), slip[None, :, None, :])
    summary = analyze_study(study)
    got = summary["surface_slip_ratio"].squeeze(("intruder", "seed")).values
    np.testing.assert_allclose(got, ratio, rtol=0.02)
    assert float(summary["gamma_slide"].squeeze()) == 0.45
