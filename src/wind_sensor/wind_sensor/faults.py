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
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from soaring_common.settings import Setting

from .measurement import FloatArray, NoiseModel, measure

FAULT_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='noise_sigma', kind=float, default=0.0, unit='units of J', low=0.0,
            doc='standard deviation of additive white Gaussian noise'),
    Setting(name='bias', kind=float, default=0.0, unit='units of J',
            doc='constant offset added to J'),
    Setting(name='delay_steps', kind=int, default=0, unit='steps', low=0,
            doc='measurement delay, in steps of the dynamics'),
    Setting(name='dropout_prob', kind=float, default=0.0, low=0.0, high=1.0, high_open=True,
            doc='probability that a measurement is lost (published as NaN)'),
    Setting(name='quant_step', kind=float, default=0.0, unit='units of J', low=0.0,
            doc='quantisation step (0: none)'),
)}
"""The fault settings, named as the ROS parameters and the ClimbConfig fields."""
FAULT_NAMES = tuple(FAULT_SETTINGS)
SEED_SETTING = Setting(name='seed', kind=int, default=0, low=0,
                       doc='seed of the noise and dropout generator')


@dataclass(frozen=True, kw_only=True)
class SensorFaults:
    """The faults of one sensor (see the module docstring for units and order)."""

    noise_sigma: float = FAULT_SETTINGS['noise_sigma'].field()
    bias: float = FAULT_SETTINGS['bias'].field()
    delay_steps: int = FAULT_SETTINGS['delay_steps'].field()
    dropout_prob: float = FAULT_SETTINGS['dropout_prob'].field()
    quant_step: float = FAULT_SETTINGS['quant_step'].field()

    def __post_init__(self) -> None:
        for name, setting in FAULT_SETTINGS.items():
            object.__setattr__(self, name, setting.check(getattr(self, name)))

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
