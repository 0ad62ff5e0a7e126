"""What the dither sees on a climb: J's response to a small C_L swing, against omega.

The featured climb is flown with C_L held at C_L0 and again with a small dither alone
(a1 = 0, swing ``amplitude`` in C_L); the difference of the two J(t), over the swing, is J's
response. Its in-phase part (``averaging.demodulate``) is the gradient the averaged law climbs
(dC_L_bar/dt = a1 a2 / 2 times it), its quadrature part is what averaging discards. Both
J_edot and J_Wdot come from the same flights (every state carries edot and Wdot). Beside it,
the gradient that matters for the climb: d delta_E / d C_L0 of constant-C_L climbs, by central
differences, and the same as a mean energy rate, (d delta_E / d C_L0) / (m g t_f), in J_edot's
units (m/s).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from esc_controller.averaging import demodulate
from soaring_sim.core.ablation import with_part
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES
from soaring_sim.core.model import G_MPS2
from soaring_sim.vehicles import fly_climb

SWING = 0.02
"""The dither's C_L swing: small, so that J answers linearly."""
SOURCES = {'edot': 'edot', 'wdot': 'Wdot'}
RESPONSE_COLUMNS = ('omega_radps', 'periods', 'edot_in_phase', 'edot_quadrature',
                    'edot_phase_deg', 'wdot_in_phase', 'wdot_quadrature', 'wdot_phase_deg')


@dataclass(frozen=True, kw_only=True)
class Response:
    """J's response at one omega: in-phase and quadrature parts per unit C_L (J_edot in m/s,
    J_Wdot in m/s^2 per unit C_L), and the phase of J behind the swing (deg, negative: lag)."""

    omega_radps: float
    periods: float
    """dither periods in the climb"""
    parts: dict[str, tuple[float, float]]

    def phase_deg(self, objective: str) -> float:
        in_phase, quadrature = self.parts[objective]
        return math.degrees(math.atan2(quadrature, in_phase))

    def row(self) -> dict[str, Any]:
        row: dict[str, Any] = {'omega_radps': self.omega_radps, 'periods': self.periods}
        for objective, (i, q) in self.parts.items():
            row |= {f'{objective}_in_phase': i, f'{objective}_quadrature': q,
                    f'{objective}_phase_deg': self.phase_deg(objective)}
        return row


def dither_response(config: ClimbConfig, omegas: Sequence[float], *, swing: float = SWING,
                    progress: Callable[[int], None] = lambda n: None) -> list[Response]:
    """J's response to a dither of C_L swing ``swing`` on ``config``'s climb, per omega."""
    held = fly_climb(with_part(config, 'constant'))
    out = []
    for omega in omegas:
        dithered = fly_climb(dataclasses.replace(config, omega_radps=float(omega), a1=0.0,
                                                 a2=swing * math.sqrt(omega)))
        n = min(len(held.t_s), len(dithered.t_s))
        t = dithered.t_s[:n]
        parts = {}
        for objective, name in SOURCES.items():
            column = DERIVED_NAMES.index(name)
            delta = (dithered.derived[:n, column] - held.derived[:n, column]) / swing
            parts[objective] = demodulate(t, delta, float(omega), config.dither_phase_deg)
        out.append(Response(omega_radps=float(omega), periods=float(omega * t[-1] / (2 * math.pi)),
                            parts=parts))
        progress(1)
    return out


@dataclass(frozen=True, kw_only=True)
class ClimbGradient:
    """d delta_E / d C_L0 of constant-C_L climbs at ``CL0`` (J per unit C_L), and the same as a
    mean energy rate over the climb (m/s per unit C_L: J_edot's units)."""

    CL0: float
    dE_dCL0_J: float
    mean_edot_per_CL: float
    t_f_s: float


def climb_gradient(config: ClimbConfig, *, step: float = 0.05) -> ClimbGradient:
    """The gradient that matters for the climb, by central differences of constant C_L."""
    def gain(CL0: float) -> tuple[float, float]:
        flown = fly_climb(with_part(dataclasses.replace(config, CL0=CL0), 'constant'))
        E = flown.column('E')
        return float(E[-1] - E[0]), float(flown.t_s[-1])
    up, t_up = gain(config.CL0 + step)
    down, t_down = gain(config.CL0 - step)
    slope = (up - down) / (2 * step)
    weight = config.airframe().m_kg * G_MPS2
    t_f = 0.5 * (t_up + t_down)
    return ClimbGradient(CL0=config.CL0, dE_dCL0_J=slope, mean_edot_per_CL=slope / (weight * t_f),
                         t_f_s=t_f)
