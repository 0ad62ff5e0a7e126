"""The ESC law of the paper, eq. (8)-(9), for the lift-coefficient channel.

u2 = b21(J) sqrt(omega) a1 u21(t) + b22 sqrt(omega) a2 u22(t) with b21 = J, b22 = 1.

Dither pair: u21 = sin(omega t), u22 = cos(omega t). Lie-bracket averaging of this pair gives
dC_L/dt ~ +(a1 a2 / 2) dJ/dC_L, so with a1, a2 > 0 the law climbs the gradient of J (maximises
it); the pair in the other order (u21 = cos, u22 = sin) gives -(a1 a2 / 2) dJ/dC_L and minimises.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from soaring_common.settings import Setting

FloatArray = NDArray[np.float64]


GAIN_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='omega_radps', kind=float, default=10.0, unit='rad/s', low=0.0, low_open=True,
            doc='dither angular frequency'),
    Setting(name='a1', kind=float, default=0.05, unit='1/(units of J)', low=0.0, low_open=True,
            doc='gain of the J-weighted dither sin(omega t)'),
    Setting(name='a2', kind=float, default=1.0, low=0.0, low_open=True,
            doc='amplitude of the plain dither cos(omega t)'),
)}
"""The ESC's tuning; the defaults are the one universal tuning (DEFAULT_GAINS)."""


@dataclass(frozen=True, kw_only=True)
class EscGains:
    """Tuning of the law: dither angular frequency in rad/s and the two amplitudes.

    Each is a float, or an array of one value per climb for the batch engine (its climbs may
    each have their own tuning; a calibration flies many tunings in one batch).
    """

    omega_radps: float | FloatArray
    a1: float | FloatArray
    a2: float | FloatArray

    def __post_init__(self) -> None:
        for name in GAIN_SETTINGS:
            value = np.asarray(getattr(self, name), dtype=np.float64)
            if not (np.isfinite(value).all() and (value > 0.0).all()):
                raise ValueError(f'ESC gain {name} must be a positive finite number, '
                                 f'got {getattr(self, name)!r}')


DEFAULT_GAINS = EscGains(**{name: s.default for name, s in GAIN_SETTINGS.items()})
"""The one universal tuning (README, "Reproducing Fig. 2"): the grid values ``calibrate_esc``
picks against the paper's Fig. 2, used unchanged for every species, roll angle and objective."""


def dither_pair(t_s: FloatArray | float,
                omega_radps: float | FloatArray) -> tuple[FloatArray, FloatArray]:
    """(u21, u22) = (sin(omega t), cos(omega t)): the order that maximises J."""
    phase = omega_radps * np.asarray(t_s, dtype=np.float64)
    return np.sin(phase), np.cos(phase)


def lift_rate_command(
    t_s: FloatArray | float, J: FloatArray | float, gains: EscGains
) -> FloatArray:
    """dC_L/dt in 1/s for measured objective J at time t (scalar or batch)."""
    u21, u22 = dither_pair(t_s, gains.omega_radps)
    sqrt_w = np.sqrt(gains.omega_radps)  # correctly rounded, as math.sqrt
    return np.asarray(J) * sqrt_w * gains.a1 * u21 + sqrt_w * gains.a2 * u22


class LiftRateController:
    """The law applied to one measurement at a time, as a vehicle runs it.

    A non-finite measurement is replaced by the last finite one (0 before any) and counted, so
    a NaN never becomes a NaN command. The ESC node and the in-process loop both use this.
    """

    def __init__(self, gains: EscGains) -> None:
        self.gains = gains
        self.last_finite_J = 0.0
        self.non_finite_count = 0

    def command(self, t_s: float, J: float) -> float:
        """dC_L/dt in 1/s answering measurement ``J`` taken at time ``t_s``."""
        if math.isfinite(J):
            self.last_finite_J = J
        else:
            self.non_finite_count += 1
            J = self.last_finite_J
        return float(lift_rate_command(t_s, J, self.gains))
