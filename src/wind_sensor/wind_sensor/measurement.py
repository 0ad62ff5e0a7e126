"""Measurement models of the ESC objective: the true J comes from the vehicle, noise from here.

The dynamics publish the true energy rate (``edot``) and wind shear rate (``Wdot``) with every
state; a sensor turns one of them into a measurement. Keeping the physics out of this package
means the sensor can sit on any vehicle that reports those two quantities.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from soaring_common.settings import Setting

FloatArray = NDArray[np.float64]
Objective = Literal['edot', 'wdot']
OBJECTIVES: tuple[Objective, ...] = ('edot', 'wdot')
SOURCE_QUANTITY: dict[str, str] = {'edot': 'edot', 'wdot': 'Wdot'}
"""Which quantity of the vehicle state each objective measures."""
MEASUREMENT_NAMES: dict[str, str] = {'edot': 'J_edot', 'wdot': 'J_Wdot'}
"""Name of the measured value on /sensor/measurement for each objective."""
OBJECTIVE_SETTING = Setting(name='objective', kind=str, default='edot', choices=OBJECTIVES,
                            doc='what J is: edot (energy rate, m/s) or wdot (wind shear rate, '
                                'm/s^2)')


def check_objective(name: str) -> Objective:
    """Return ``name`` as an Objective or raise ValueError naming the choices."""
    return OBJECTIVE_SETTING.check(name)


@dataclass(frozen=True, kw_only=True)
class NoiseModel:
    """Additive white Gaussian noise of standard deviation ``sigma`` (units of J)."""

    sigma: float = 0.0

    def __post_init__(self) -> None:
        if not np.isfinite(self.sigma) or self.sigma < 0.0:
            raise ValueError(f'noise sigma must be finite and >= 0, got {self.sigma!r}')


def measure(J_true: FloatArray | float, noise: NoiseModel, rng: np.random.Generator) -> FloatArray:
    """Measured J (one value or a batch); draws from ``rng`` only when sigma > 0."""
    J = np.asarray(J_true, dtype=np.float64)
    if noise.sigma == 0.0:
        return J
    return J + rng.normal(0.0, noise.sigma, size=J.shape)
