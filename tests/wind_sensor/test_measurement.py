"""Measurement of the ESC objective: exact pass-through without noise, seeded Gaussian noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wind_sensor.measurement import (
    MEASUREMENT_NAMES,
    OBJECTIVES,
    SOURCE_QUANTITY,
    NoiseModel,
    check_objective,
    measure,
)


def test_zero_sigma_returns_J_exactly_and_draws_nothing() -> None:
    """sigma = 0 gives J bit for bit and leaves the generator untouched."""
    rng = np.random.default_rng(5)
    before = rng.bit_generator.state
    J = np.array([0.125, -3.5, 1e-12, 42.0])
    np.testing.assert_array_equal(measure(J, NoiseModel(), rng), J)
    assert float(measure(0.3, NoiseModel(sigma=0.0), rng)) == 0.3
    assert rng.bit_generator.state == before


def test_seeded_noise_is_reproducible() -> None:
    """Equal seeds give equal measurements; another seed gives others."""
    noise = NoiseModel(sigma=0.2)
    J = np.linspace(-1.0, 1.0, 50)
    first = measure(J, noise, np.random.default_rng(9))
    np.testing.assert_array_equal(measure(J, noise, np.random.default_rng(9)), first)
    assert not np.array_equal(measure(J, noise, np.random.default_rng(10)), first)
    assert first.shape == J.shape
    assert not np.array_equal(first, J)


def test_noise_statistics() -> None:
    """100k draws: mean error ~ 0 and standard deviation ~ sigma."""
    sigma, n = 0.3, 100_000
    J = np.full(n, 2.0)
    error = measure(J, NoiseModel(sigma=sigma), np.random.default_rng(1)) - J
    assert abs(float(np.mean(error))) < 5.0 * sigma / math.sqrt(n)
    assert float(np.std(error)) == pytest.approx(sigma, rel=0.01)


def test_scalar_measurement_draws_one_value() -> None:
    """A scalar J gets one draw, the same as the first draw of the generator."""
    noise = NoiseModel(sigma=0.5)
    value = measure(1.0, noise, np.random.default_rng(2))
    assert np.shape(value) == ()
    assert float(value) == 1.0 + np.random.default_rng(2).normal(0.0, 0.5)


@pytest.mark.parametrize('sigma', [-0.1, math.nan, math.inf])
def test_noise_model_refuses_bad_sigma(sigma: float) -> None:
    """A negative or non-finite sigma is refused, naming sigma."""
    with pytest.raises(ValueError, match=r'noise sigma must be finite and >= 0'):
        NoiseModel(sigma=sigma)


def test_check_objective() -> None:
    """The two objectives pass through; anything else is refused by name."""
    assert [check_objective(name) for name in OBJECTIVES] == ['edot', 'wdot']
    with pytest.raises(ValueError, match=r"unknown objective 'foo'"):
        check_objective('foo')
    assert set(SOURCE_QUANTITY) == set(MEASUREMENT_NAMES) == set(OBJECTIVES)
