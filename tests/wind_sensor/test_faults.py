"""Sensor faults: each with a known answer, seeded reproducibility, identity when all are off."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wind_sensor.faults import FAULT_NAMES, FaultySensor, SensorFaults, measure_series, quantise
from wind_sensor.measurement import NoiseModel, measure

J_TRUE = np.linspace(-1.0, 2.0, 41) ** 3 + 0.1
"""A ramp of irregular values (not multiples of any step used here)."""


def _series(rng_seed: int = 0, **faults: float) -> np.ndarray:
    return measure_series(J_TRUE, SensorFaults(**faults), np.random.default_rng(rng_seed))


def test_all_faults_off_is_identity_and_draws_nothing() -> None:
    """Every fault at 0: J bit for bit (-0.0 included) and the generator untouched."""
    rng = np.random.default_rng(3)
    before = rng.bit_generator.state
    J = np.concatenate([J_TRUE, [-0.0, 0.0, 1e-300]])
    out = measure_series(J, SensorFaults(), rng)
    np.testing.assert_array_equal(out, J)
    assert np.array_equal(np.signbit(out), np.signbit(J))
    assert rng.bit_generator.state == before
    assert SensorFaults().is_ideal and not SensorFaults(bias=0.1).is_ideal


def test_bias_shifts_every_value() -> None:
    np.testing.assert_array_equal(_series(bias=0.25), J_TRUE + 0.25)


def test_quantisation_rounds_to_the_step() -> None:
    step = 0.125
    out = _series(quant_step=step)
    np.testing.assert_array_equal(out, np.round(J_TRUE / step) * step)
    assert np.all(np.abs(out - J_TRUE) <= step / 2)
    assert quantise(0.3, 0.25) == 0.25 and quantise(0.4, 0.25) == 0.5
    assert quantise(-0.9, 0.5) == -1.0


@pytest.mark.parametrize('steps', [1, 3, 10])
def test_delay_shifts_by_n_steps_repeating_the_first_value(steps: int) -> None:
    out = _series(delay_steps=steps)
    np.testing.assert_array_equal(out[:steps], np.full(steps, J_TRUE[0]))
    np.testing.assert_array_equal(out[steps:], J_TRUE[:-steps])


def test_dropout_rate_is_close_to_p_and_seeded() -> None:
    """Over 20k steps the share of NaN is p within 4 standard errors; kept values unchanged."""
    p, n = 0.2, 20_000
    J = np.full(n, 1.5)
    faults = SensorFaults(dropout_prob=p)
    out = measure_series(J, faults, np.random.default_rng(4))
    dropped = np.isnan(out)
    assert abs(dropped.mean() - p) < 4.0 * math.sqrt(p * (1 - p) / n)
    np.testing.assert_array_equal(out[~dropped], J[~dropped])
    np.testing.assert_array_equal(measure_series(J, faults, np.random.default_rng(4)), out)
    assert not np.array_equal(np.isnan(measure_series(J, faults, np.random.default_rng(5))),
                              dropped)


def test_dropped_measurements_are_counted() -> None:
    sensor = FaultySensor(SensorFaults(dropout_prob=0.5), np.random.default_rng(0))
    out = [sensor.measure(1.0) for _ in range(200)]
    assert sensor.dropped_count == sum(math.isnan(v) for v in out) > 0


def test_noise_is_seeded_and_matches_the_noise_model() -> None:
    """Noise alone is exactly measure() with NoiseModel, draw for draw; seeds reproduce."""
    first = _series(rng_seed=9, noise_sigma=0.2)
    np.testing.assert_array_equal(_series(rng_seed=9, noise_sigma=0.2), first)
    assert not np.array_equal(_series(rng_seed=10, noise_sigma=0.2), first)
    np.testing.assert_array_equal(
        first, measure(J_TRUE, NoiseModel(sigma=0.2), np.random.default_rng(9)))


def test_order_is_delay_bias_noise_quantise_dropout() -> None:
    """All faults on: the documented order, with one normal then one uniform draw per step."""
    faults = SensorFaults(noise_sigma=0.05, bias=0.3, delay_steps=2, dropout_prob=0.25,
                          quant_step=0.1)
    out = measure_series(J_TRUE, faults, np.random.default_rng(7))
    rng = np.random.default_rng(7)
    delayed = np.concatenate([[J_TRUE[0]] * 2, J_TRUE[:-2]])
    expected = []
    for J in delayed:
        value = 0.1 * np.round((J + 0.3 + rng.normal(0.0, 0.05)) / 0.1)
        expected.append(math.nan if rng.random() < 0.25 else value)
    np.testing.assert_array_equal(out, expected)
    assert np.isnan(out).any() and np.isfinite(out).any()


def test_from_mapping_takes_the_fault_names_only() -> None:
    values = {'objective': 'edot', 'seed': 3, 'noise_sigma': 1, 'delay_steps': 2, 'bias': -0.5}
    faults = SensorFaults.from_mapping(values)
    assert faults == SensorFaults(noise_sigma=1.0, delay_steps=2, bias=-0.5)
    assert isinstance(faults.noise_sigma, float)
    assert set(FAULT_NAMES) == set(SensorFaults().__dataclass_fields__)


@pytest.mark.parametrize(('faults', 'reason'), [
    ({'noise_sigma': -0.1}, r'^noise_sigma must be >= 0, got -0.1$'),
    ({'noise_sigma': math.nan}, r'^noise_sigma must be finite'),
    ({'bias': math.inf}, r'^bias must be finite'),
    ({'bias': 'high'}, r"^bias must be a number, got 'high'$"),
    ({'delay_steps': -1}, r'^delay_steps must be an integer >= 0, got -1$'),
    ({'delay_steps': 1.5}, r'^delay_steps must be an integer >= 0, got 1.5$'),
    ({'delay_steps': True}, r'^delay_steps must be an integer >= 0'),
    ({'dropout_prob': 1.0}, r'^dropout_prob must lie in \[0, 1\), got 1.0$'),
    ({'dropout_prob': -0.01}, r'^dropout_prob must lie in \[0, 1\)'),
    ({'quant_step': -0.5}, r'^quant_step must be >= 0, got -0.5$'),
])
def test_bad_faults_are_refused_in_one_line(faults: dict[str, object], reason: str) -> None:
    with pytest.raises(ValueError, match=reason):
        SensorFaults(**faults)  # type: ignore[arg-type]
