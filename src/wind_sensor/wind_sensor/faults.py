"""Seeded sensor faults: delay, bias, noise, quantisation and dropout of the measured J.

A ``FaultySensor`` turns the true J of step k into the measured J of step k, in this order:

  1. delay: take the true J of step k - delay_steps (the first true J stands in before that);
  2. bias: add ``bias`` (units of J);
  3. noise: add white Gaussian noise of standard deviation ``noise_sigma`` (units of J);
  4. quantise: round to the nearest multiple of ``quant_step`` (halves to even; 0: none);
  5. dropout: with probability ``dropout_prob`` the measurement is lost and reported as NaN
     (in lockstep the ESC still gets one message per state; it holds the last finite J).

All randomness comes from the one generator given (``np.random.default_rng(seed)``): per step,
one normal draw when noise_sigma > 0, then one uniform draw when dropout_prob > 0. A fault at 0
is skipped, so with every fault at 0 the output is the input bit for bit and nothing is drawn.
"""

from __future__ import annotations

import math
import numbers
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from .measurement import FloatArray, NoiseModel, measure

FAULT_NAMES = ('noise_sigma', 'bias', 'delay_steps', 'dropout_prob', 'quant_step')
"""The fault settings, named as the ROS parameters and the ClimbConfig fields."""
FAULT_DOCS = {
    'noise_sigma': 'standard deviation of additive Gaussian noise, units of J (>= 0)',
    'bias': 'constant offset added to J, units of J',
    'delay_steps': 'measurement delay in steps of the dynamics (int >= 0)',
    'dropout_prob': 'probability in [0, 1) that a measurement is lost (published as NaN)',
    'quant_step': 'quantisation step, units of J (>= 0; 0: none)',
}


def _real(name: str, value: Any) -> float:
    """``value`` as a finite float, or ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f'{name} must be a number, got {value!r}')
    if not math.isfinite(value):
        raise ValueError(f'{name} must be finite, got {value!r}')
    return float(value)


@dataclass(frozen=True, kw_only=True)
class SensorFaults:
    """The faults of one sensor (see the module docstring for units and order)."""

    noise_sigma: float = 0.0
    bias: float = 0.0
    delay_steps: int = 0
    dropout_prob: float = 0.0
    quant_step: float = 0.0

    def __post_init__(self) -> None:
        for name in ('noise_sigma', 'bias', 'dropout_prob', 'quant_step'):
            object.__setattr__(self, name, _real(name, getattr(self, name)))
        steps = self.delay_steps
        if isinstance(steps, bool) or not isinstance(steps, numbers.Integral) or steps < 0:
            raise ValueError(f'delay_steps must be an integer >= 0, got {steps!r}')
        object.__setattr__(self, 'delay_steps', int(steps))
        if self.noise_sigma < 0.0:
            raise ValueError(f'noise_sigma must be >= 0, got {self.noise_sigma!r}')
        if not 0.0 <= self.dropout_prob < 1.0:
            raise ValueError(f'dropout_prob must lie in [0, 1), got {self.dropout_prob!r}')
        if self.quant_step < 0.0:
            raise ValueError(f'quant_step must be >= 0, got {self.quant_step!r}')

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> SensorFaults:
        """The faults named in ``values`` (other keys ignored, missing ones 0)."""
        return cls(**{f.name: values[f.name] for f in fields(cls) if f.name in values})

    @property
    def is_ideal(self) -> bool:
        """True when every fault is off (the sensor passes J through unchanged)."""
        return all(getattr(self, name) == 0 for name in FAULT_NAMES)


class FaultySensor:
    """The measurement of one run, one step at a time (it keeps the delay line)."""

    def __init__(self, faults: SensorFaults, rng: np.random.Generator) -> None:
        self.faults = faults
        self.rng = rng
        self.noise = NoiseModel(sigma=faults.noise_sigma)
        self._line: deque[float] = deque(maxlen=faults.delay_steps + 1)
        self.dropped_count = 0

    def measure(self, J_true: float) -> float:
        """The measured J of this step (NaN when dropped) from the true J of this step."""
        J = self._delayed(float(J_true))
        if self.faults.bias != 0.0:
            J = J + self.faults.bias
        J = float(measure(J, self.noise, self.rng))  # draws only when noise_sigma > 0
        if self.faults.quant_step > 0.0:
            J = quantise(J, self.faults.quant_step)
        if self.faults.dropout_prob > 0.0 and self.rng.random() < self.faults.dropout_prob:
            self.dropped_count += 1
            return math.nan
        return J

    def _delayed(self, J_true: float) -> float:
        if not self._line:
            self._line.extend([J_true] * self.faults.delay_steps)
        self._line.append(J_true)
        return self._line[0]


def quantise(J: float, step: float) -> float:
    """``J`` rounded to the nearest multiple of ``step`` (> 0; halves to even)."""
    return float(step * np.round(J / step))


def measure_series(J_true: FloatArray, faults: SensorFaults,
                   rng: np.random.Generator) -> FloatArray:
    """The measured series of a true series, step by step through one FaultySensor."""
    sensor = FaultySensor(faults, rng)
    return np.array([sensor.measure(J) for J in np.asarray(J_true, dtype=np.float64)])
