"""Sensor faults: each with a known answer, seeded reproducibility, identity when all are off."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wind_sensor.faults import (
    FAULT_NAMES,
    SEED_SETTING,
    FaultySensor,
    SensorFaults,
    measure_series,
    quantise,
)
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


def test_bias_adds_the_offset() -> None:
    """Hand values (all exact in binary): [1, -2.5, 0, 3.75] + 0.25."""
    out = measure_series(np.array([1.0, -2.5, 0.0, 3.75]), SensorFaults(bias=0.25),
                         np.random.default_rng(0))
    assert out.tolist() == [1.25, -2.25, 0.25, 4.0]


def test_quantisation_rounds_to_the_step() -> None:
    """Step 1/8, by hand: 0.3 = 2.4 steps -> 0.25; 0.4 = 3.2 -> 0.375; -0.9 = -7.2 -> -0.875;
    1/16 = half a step -> 0 and 3/16 = 1.5 steps -> 0.25 (halves to even); 1 stays."""
    J = np.array([0.3, 0.4, -0.9, 0.0625, 0.1875, 1.0])
    out = measure_series(J, SensorFaults(quant_step=0.125), np.random.default_rng(0))
    assert out.tolist() == [0.25, 0.375, -0.875, 0.0, 0.25, 1.0]
    assert quantise(0.3, 0.25) == 0.25 and quantise(0.4, 0.25) == 0.5
    assert quantise(-0.9, 0.5) == -1.0
    assert np.all(np.abs(_series(quant_step=0.125) - J_TRUE) <= 0.0625)


def test_delay_by_hand() -> None:
    """Two steps of delay: [1, 2, 3, 4, 5] is measured as [1, 1, 1, 2, 3]."""
    out = measure_series(np.arange(1.0, 6.0), SensorFaults(delay_steps=2),
                         np.random.default_rng(0))
    assert out.tolist() == [1.0, 1.0, 1.0, 2.0, 3.0]


@pytest.mark.parametrize('steps', [1, 3, 10])
def test_delay_shifts_by_n_steps_repeating_the_first_value(steps: int) -> None:
    out = _series(delay_steps=steps)
    np.testing.assert_array_equal(out[:steps], np.full(steps, J_TRUE[0]))
    np.testing.assert_array_equal(out[steps:], J_TRUE[:-steps])


@pytest.mark.parametrize('p', [0.05, 0.2, 0.5])
def test_dropout_count_is_binomial_and_seeded(p: float) -> None:
    """The number of NaN in n = 20,000 steps is Binomial(n, p): within 4 of its standard
    deviations sqrt(n p (1 - p)) of n p (a bound a fair coin breaks with probability < 1e-4);
    kept values are unchanged and the seed reproduces the pattern."""
    n = 20_000
    J = np.full(n, 1.5)
    faults = SensorFaults(dropout_prob=p)
    out = measure_series(J, faults, np.random.default_rng(4))
    dropped = np.isnan(out)
    assert abs(int(dropped.sum()) - n * p) < 4.0 * math.sqrt(n * p * (1 - p))
    assert np.all(out[~dropped] == 1.5)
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
    """Each order shows in a known answer. Bias before quantisation: 0 + 0.3 on a step of 1/4
    is 0.25 (the other order would give 0.3). Noise before quantisation: every value kept is a
    whole number of steps. Dropout last, after the delay: the lost steps are the same with and
    without a delay (a delayed dropout would shift them)."""
    J = np.zeros(8)
    out = measure_series(J, SensorFaults(bias=0.3, quant_step=0.25), np.random.default_rng(0))
    assert out.tolist() == [0.25] * 8
    noisy = measure_series(J_TRUE, SensorFaults(noise_sigma=0.3, bias=0.3, quant_step=0.25),
                           np.random.default_rng(1))
    assert np.all(noisy * 4 == np.round(noisy * 4))
    assert not np.array_equal(noisy, _series(bias=0.3, quant_step=0.25))  # noise moved some
    lost = {d: np.isnan(measure_series(J_TRUE, SensorFaults(delay_steps=d, dropout_prob=0.3),
                                       np.random.default_rng(7))) for d in (0, 5)}
    assert lost[0].any() and np.array_equal(lost[0], lost[5])
    delayed = measure_series(J_TRUE, SensorFaults(delay_steps=5, dropout_prob=0.3),
                             np.random.default_rng(7))
    kept = ~lost[5]
    np.testing.assert_array_equal(delayed[kept], np.concatenate([[J_TRUE[0]] * 5,
                                                                 J_TRUE[:-5]])[kept])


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


def test_a_negative_bias_is_a_fault_and_shifts_every_measurement() -> None:
    """A bias below zero is as much a fault as one above: the sensor is not ideal and reads
    J - 0.2 for J."""
    faults = SensorFaults(bias=-0.2)
    assert not faults.is_ideal
    sensor = FaultySensor(faults, np.random.default_rng(0))
    assert [sensor.measure(J) for J in (1.0, -3.0)] == [0.8, -3.2]


def test_the_seed_is_a_whole_number_from_0() -> None:
    assert SEED_SETTING.default == 0 and SEED_SETTING.check(0) == 0
    with pytest.raises(ValueError, match='seed'):
        SEED_SETTING.check(-1)
