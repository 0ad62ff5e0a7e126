"""What the ESC's feedback does: a climb flown three ways.

A climb's energy gain is judged against two climbs with a part of the ESC taken away:

- ``dither``: the same dither with the feedback removed (a1 = 0): C_L swings about C_L0;
- ``constant``: no ESC at all (a1 = a2 = 0): C_L held at C_L0.

The feedback share (dE_ESC - dE_dither) / |dE_dither| says what the J-weighted term adds to
what the dither alone gains; the gain over constant C_L says what the whole ESC adds. A share
measured against the dither alone flatters a destructive dither, so both are reported.

The same climb from several starts, and what counts as seeking: core.adaptation and
core.seeking_criteria.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import Flyer, fly_any, fly_each
from soaring_sim.core.seeking_criteria import DEFAULT_FLOORS, Floors

ESC_PARTS = ('esc', 'dither', 'constant')
"""The ESC as configured; its dither alone (a1 = 0); C_L held at C_L0 (a1 = a2 = 0)."""
PART_LABELS = {'esc': 'ESC', 'dither': 'dither alone', 'constant': 'constant C_L'}
THREE_WAY_COLUMNS = ('delta_E_dither_J', 'delta_E_constant_J', 'feedback_share',
                     'gain_over_constant_J')
"""What a climb's row gets beside its own delta_E_J: the dither-alone and constant-C_L gains
(J), the feedback share (a fraction) and the ESC's gain over constant C_L (J)."""
ABLATION_COLUMNS = (*THREE_WAY_COLUMNS, 'met_by')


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
           esc_J: Sequence[float] | None = None) -> list[Ablation]:
    """Each config flown with the ESC (unless ``esc_J`` gives its gains, J), the dither alone
    and constant C_L, all in one call of ``fly``."""
    parts = ESC_PARTS[1:] if esc_J is not None else ESC_PARTS
    flown = fly([with_part(c, p) for p in parts for c in configs]).delta_E_J
    gains = dict(zip(parts, np.split(flown, len(parts)), strict=True))
    if esc_J is not None:
        gains['esc'] = np.asarray(esc_J, dtype=np.float64)
    return [Ablation(esc_J=float(e), dither_J=float(d), constant_J=float(c))
            for e, d, c in zip(gains['esc'], gains['dither'], gains['constant'], strict=True)]


def ablate_flown(config: ClimbConfig, esc_J: float, *, fly: Flyer = fly_each) -> Ablation:
    """One climb whose ESC gain ``esc_J`` (J) is known (flown in the graph, or timed), flown
    again with its dither alone and with constant C_L (by ``fly``: one at a time, any vehicle
    and sensor fault)."""
    parts = [with_part(config, p) for p in ESC_PARTS[1:]]
    dither, constant = fly(parts).delta_E_J
    return Ablation(esc_J=float(esc_J), dither_J=float(dither), constant_J=float(constant))
