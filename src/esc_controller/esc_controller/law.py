"""The ESC law of the paper, eq. (8)-(9), for the lift-coefficient channel.

u2 = b21(J) sqrt(omega) a1 u21(t) + b22 sqrt(omega) a2 u22(t) with b21 = J, b22 = 1.

Dither pair: u21 = sin(omega t + theta), u22 = cos(omega t + theta), theta the dither phase
(0 by default: C_L first swings up). Lie-bracket averaging of this pair gives
dC_L/dt ~ +(a1 a2 / 2) dJ/dC_L whatever theta, so with a1, a2 > 0 the law climbs the gradient of
J (maximises it); the pair in the other order (u21 = cos, u22 = sin) gives -(a1 a2 / 2) dJ/dC_L
and minimises (esc_controller.averaging). a1 = 0 removes the feedback (the dither alone);
a1 = a2 = 0 holds C_L (no ESC).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from soaring_common.settings import Setting

FloatArray = NDArray[np.float64]


GAIN_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='omega_radps', kind=float, default=10.0, unit='rad/s', low=0.0, low_open=True,
            doc='dither angular frequency'),
    Setting(name='a1', kind=float, default=0.05, unit='1/(units of J)', low=0.0,
            doc='gain of the J-weighted dither sin(omega t); 0: no feedback (the dither alone)'),
    Setting(name='a2', kind=float, default=1.0, low=0.0,
            doc='amplitude of the plain dither cos(omega t); 0 with a1 = 0: C_L held'),
    Setting(name='dither_phase_deg', kind=float, default=0.0, unit='deg', low=-360.0,
            high=360.0, doc='phase of both dithers at t = 0 (180: C_L first swings down)'),
)}
"""The ESC's tuning; the defaults are the one universal tuning (DEFAULT_GAINS)."""
ROLL_GAIN_SETTINGS: dict[str, Setting] = {f'roll_{name}': dataclasses.replace(
    s, name=f'roll_{name}', default=0.0 if name in ('a1', 'a2') else s.default,
    doc=f'roll channel (the roll-angle ESC, added to the guidance\'s roll rate): {s.doc}'
    + ('; 0 with roll_a2 = 0: no roll ESC' if name == 'a1' else ''))
    for name, s in GAIN_SETTINGS.items()}
"""The same law on the roll channel (Pokhrel & Eisa 2023's roll-angle ESC): dphi/dt = J sqrt(omega)
a1 sin(omega t + theta) + sqrt(omega) a2 cos(omega t + theta), off by default (a1 = a2 = 0)."""


@dataclass(frozen=True, kw_only=True)
class EscGains:
    """Tuning of the law: dither angular frequency in rad/s, the two amplitudes and the
    dithers' phase at t = 0 in deg.

    Each is a float, or an array of one value per climb for the batch engine (its climbs may
    each have their own tuning; a calibration flies many tunings in one batch).
    """

    omega_radps: float | FloatArray
    a1: float | FloatArray
    a2: float | FloatArray
    dither_phase_deg: float | FloatArray = 0.0

    def __post_init__(self) -> None:
        for name, setting in GAIN_SETTINGS.items():
            value = np.asarray(getattr(self, name), dtype=np.float64)
            low = -np.inf if setting.low is None else setting.low
            high = np.inf if setting.high is None else setting.high
            inside = ((value > low) if setting.low_open else (value >= low)) & (value <= high)
            if not (np.isfinite(value).all() and inside.all()):
                raise ValueError(f'ESC gain {name} must be finite and {setting.range_text()}, '
                                 f'got {getattr(self, name)!r}')

    @classmethod
    def of(cls, settings: Any) -> EscGains:
        """The tuning held by an object with one attribute per GAIN_SETTINGS name (a
        ClimbConfig)."""
        return cls(**{name: getattr(settings, name) for name in GAIN_SETTINGS})

    @classmethod
    def roll_of(cls, settings: Any) -> EscGains:
        """The roll channel's tuning held by an object with one attribute per
        ROLL_GAIN_SETTINGS name."""
        return cls(**{name: getattr(settings, f'roll_{name}') for name in GAIN_SETTINGS})

    @property
    def acts(self) -> bool:
        """Whether the law commands anything (a1 or a2 not 0)."""
        return bool(np.any(np.asarray(self.a1) != 0.0) or np.any(np.asarray(self.a2) != 0.0))


DEFAULT_GAINS = EscGains(**{name: s.default for name, s in GAIN_SETTINGS.items()})
"""The one universal tuning (docs/fig2.md): the grid values ``soaring calibrate``
picks against the paper's Fig. 2, used unchanged for every species, roll angle and objective."""


def dither_pair(t_s: FloatArray | float, omega_radps: float | FloatArray,
                phase_deg: float | FloatArray = 0.0) -> tuple[FloatArray, FloatArray]:
    """(u21, u22) = (sin(omega t + phase), cos(omega t + phase)): the order that maximises J."""
    phase = omega_radps * np.asarray(t_s, dtype=np.float64) + np.radians(phase_deg)
    return np.sin(phase), np.cos(phase)


def lift_rate_command(
    t_s: FloatArray | float, J: FloatArray | float, gains: EscGains
) -> FloatArray:
    """dC_L/dt in 1/s for measured objective J at time t (scalar or batch)."""
    u21, u22 = dither_pair(t_s, gains.omega_radps, gains.dither_phase_deg)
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
