"""What the ESC's feedback does: a climb flown three ways, and from several starts.

A climb's energy gain is judged against two climbs with a part of the ESC taken away:

- ``dither``: the same dither with the feedback removed (a1 = 0): C_L swings about C_L0;
- ``constant``: no ESC at all (a1 = a2 = 0): C_L held at C_L0.

The feedback share (dE_ESC - dE_dither) / |dE_dither| says what the J-weighted term adds to
what the dither alone gains; the gain over constant C_L says what the whole ESC adds. A share
measured against the dither alone flatters a destructive dither, so both are reported.

Adaptation: the same climb from C_L0 = 0.5 ... 1.5 (``ADAPTATION_CL0``). The adaptation ratio
is the worst ESC gain over the best; the poor-start share is the feedback share from the lowest
C_L0. ``FLOOR_SETTINGS`` are what a tuning must pass to count as seeking: both floors, and a
dither that is a perturbation (its C_L swing a2 / sqrt(omega) within half the C_L range: a
larger one switches C_L between its limits, and the feedback only moves the switching times).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from esc_controller.averaging import dither_amplitude
from soaring_common.settings import Setting, check_mapping
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import Flyer, Outcomes, fly_any, fly_each

ESC_PARTS = ('esc', 'dither', 'constant')
"""The ESC as configured; its dither alone (a1 = 0); C_L held at C_L0 (a1 = a2 = 0)."""
PART_LABELS = {'esc': 'ESC', 'dither': 'dither alone', 'constant': 'constant C_L'}
ADAPTATION_CL0 = (0.5, 0.75, 1.0, 1.25, 1.5)
"""The starts of an adaptation test: the Table 2 C_L0 values and two above them, up to the
paper's C_L limit."""
THREE_WAY_COLUMNS = ('delta_E_dither_J', 'delta_E_constant_J', 'feedback_share',
                     'gain_over_constant_J')
"""What a climb's row gets beside its own delta_E_J: the dither-alone and constant-C_L gains
(J), the feedback share (a fraction) and the ESC's gain over constant C_L (J)."""
ABLATION_COLUMNS = (*THREE_WAY_COLUMNS, 'met_by')
ADAPTATION_COLUMNS = ('CL0', 'delta_E_J', 'delta_E_dither_J', 'delta_E_constant_J',
                      'feedback_share')

FLOOR_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='adaptation_floor', kind=float, default=0.75, high=1.0,
            doc='least worst-over-best ESC gain across C_L0 0.5-1.5 of a seeking tuning'),
    Setting(name='share_floor', kind=float, default=0.25,
            doc='least feedback share (dE_ESC - dE_dither) / abs(dE_dither) of a seeking '
                'tuning from C_L0 = 0.5, and of a target met by the ESC'),
    Setting(name='dither_swing_max', kind=float, default=0.75, low=0.0, low_open=True,
            doc='largest C_L swing a2 / sqrt(omega) of a seeking tuning\'s dither (0.75: half '
                'the paper\'s C_L range 0-1.5)'),
)}
"""The floors of a seeking ESC (docs/seeking.md: the defaults and why)."""


@dataclass(frozen=True, kw_only=True)
class Floors:
    """What a tuning must pass to count as seeking (FLOOR_SETTINGS)."""

    adaptation_floor: float = FLOOR_SETTINGS['adaptation_floor'].field()
    share_floor: float = FLOOR_SETTINGS['share_floor'].field()
    dither_swing_max: float = FLOOR_SETTINGS['dither_swing_max'].field()

    def __post_init__(self) -> None:
        check_mapping(FLOOR_SETTINGS, dataclasses.asdict(self))


DEFAULT_FLOORS = Floors()


def with_part(config: ClimbConfig, part: str) -> ClimbConfig:
    """``config`` with the ESC ``part`` of ESC_PARTS kept: all of it, the dither alone, or
    none (C_L held at C_L0)."""
    if part == 'esc':
        return config
    if part == 'dither':
        return dataclasses.replace(config, a1=0.0)
    if part == 'constant':
        return dataclasses.replace(config, a1=0.0, a2=0.0)
    raise ValueError(f'unknown ESC part {part!r} (known: {", ".join(ESC_PARTS)})')


def feedback_share(esc_J: float, dither_J: float) -> float:
    """(dE_ESC - dE_dither) / |dE_dither|: what the feedback adds to the dither alone (NaN
    when the dither alone gains exactly 0 or either is not finite)."""
    if not (math.isfinite(esc_J) and math.isfinite(dither_J)) or dither_J == 0.0:
        return math.nan
    return (esc_J - dither_J) / abs(dither_J)


@dataclass(frozen=True, kw_only=True)
class Ablation:
    """One climb's energy gain (J) with the ESC, its dither alone and constant C_L."""

    esc_J: float
    dither_J: float
    constant_J: float

    @property
    def share(self) -> float:
        """The feedback share (feedback_share)."""
        return feedback_share(self.esc_J, self.dither_J)

    @property
    def gain_over_constant_J(self) -> float:
        """dE_ESC - dE_constant (J)."""
        return self.esc_J - self.constant_J

    def met_by(self, floors: Floors = DEFAULT_FLOORS) -> str:
        """'ESC' when the feedback share reaches the floor, else 'dither'."""
        return 'ESC' if self.share >= floors.share_floor else 'dither'

    def three_way(self) -> dict[str, float]:
        """The THREE_WAY_COLUMNS of the climb's row."""
        return {'delta_E_dither_J': self.dither_J, 'delta_E_constant_J': self.constant_J,
                'feedback_share': self.share, 'gain_over_constant_J': self.gain_over_constant_J}

    def line(self) -> str:
        """'ESC 93.1 J, dither alone 93.5 J, constant C_L 95.4 J, feedback share -0.4%, gain
        over constant C_L -2.2 J'."""
        share = (f'{100.0 * self.share:+.1f}%' if math.isfinite(self.share)
                 else 'n/a (the dither alone gains 0)')
        gains = {'esc': self.esc_J, 'dither': self.dither_J, 'constant': self.constant_J}
        return (', '.join(f'{PART_LABELS[p]} {g:.1f} J' for p, g in gains.items())
                + f', feedback share {share}, gain over constant C_L '
                  f'{self.gain_over_constant_J:+.1f} J')

    def columns(self, floors: Floors = DEFAULT_FLOORS) -> dict[str, Any]:
        """The table columns of ABLATION_COLUMNS."""
        return self.three_way() | {'met_by': self.met_by(floors)}


def ablate(configs: Sequence[ClimbConfig], *, fly: Flyer = fly_any,
           esc: Outcomes | None = None) -> list[Ablation]:
    """Each config flown with the ESC (unless ``esc`` gives those outcomes), the dither alone
    and constant C_L, all in one call of ``fly``."""
    parts = ESC_PARTS[1:] if esc is not None else ESC_PARTS
    flown = fly([with_part(c, p) for p in parts for c in configs]).delta_E_J
    gains = dict(zip(parts, np.split(flown, len(parts)), strict=True))
    if esc is not None:
        gains['esc'] = esc.delta_E_J
    return [Ablation(esc_J=float(e), dither_J=float(d), constant_J=float(c))
            for e, d, c in zip(gains['esc'], gains['dither'], gains['constant'], strict=True)]


def ablate_flown(config: ClimbConfig, esc_J: float, *, fly: Flyer = fly_each) -> Ablation:
    """One climb whose ESC gain ``esc_J`` (J) is known (flown in the graph, or timed), flown
    again with its dither alone and with constant C_L (by ``fly``: one at a time, any vehicle
    and sensor fault)."""
    parts = [with_part(config, p) for p in ESC_PARTS[1:]]
    dither, constant = fly(parts).delta_E_J
    return Ablation(esc_J=float(esc_J), dither_J=float(dither), constant_J=float(constant))


@dataclass(frozen=True, kw_only=True)
class Adaptation:
    """One climb flown from each C_L0 of ``CL0``, three ways (energy gains in J)."""

    CL0: tuple[float, ...]
    esc_J: np.ndarray
    dither_J: np.ndarray
    constant_J: np.ndarray
    dither_swing: float = 0.0
    """the tuning's dither swing in C_L, a2 / sqrt(omega)"""

    @property
    def ratio(self) -> float:
        """Worst over best ESC gain across the starts (-inf when none gains)."""
        best = float(np.max(self.esc_J))
        return float(np.min(self.esc_J)) / best if best > 0.0 else -math.inf

    @property
    def poor_start_share(self) -> float:
        """The feedback share from the lowest C_L0."""
        i = int(np.argmin(self.CL0))
        return feedback_share(float(self.esc_J[i]), float(self.dither_J[i]))

    def seeks(self, floors: Floors = DEFAULT_FLOORS) -> bool:
        """Adapts (ratio at the floor), its feedback adds from the poor start (share at the
        floor) and its dither is a perturbation (swing at most the ceiling)."""
        return self.ratio >= floors.adaptation_floor and \
            self.poor_start_share >= floors.share_floor and \
            self.dither_swing <= floors.dither_swing_max

    def rows(self) -> list[dict[str, Any]]:
        """One row per start (ADAPTATION_COLUMNS)."""
        return [{'CL0': c, 'delta_E_J': float(e), 'delta_E_dither_J': float(d),
                 'delta_E_constant_J': float(k),
                 'feedback_share': feedback_share(float(e), float(d))}
                for c, e, d, k in zip(self.CL0, self.esc_J, self.dither_J, self.constant_J,
                                      strict=True)]


def adaptation(configs: Sequence[ClimbConfig], *, CL0: Sequence[float] = ADAPTATION_CL0,
               fly: Flyer = fly_any) -> list[Adaptation]:
    """Each config flown from every C_L0 of ``CL0`` with the ESC, the dither alone and
    constant C_L (the rest of the config as it is), in one call of ``fly``."""
    starts = tuple(float(c) for c in CL0)
    planned = [with_part(dataclasses.replace(config, CL0=c0), part)
               for part in ESC_PARTS for config in configs for c0 in starts]
    gains = fly(planned).delta_E_J.reshape(len(ESC_PARTS), len(configs), len(starts))
    return [Adaptation(CL0=starts, esc_J=gains[0, i], dither_J=gains[1, i],
                       constant_J=gains[2, i],
                       dither_swing=float(dither_amplitude(c.omega_radps, c.a2)))
            for i, c in enumerate(configs)]
