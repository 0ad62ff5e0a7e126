"""The adaptation test: a climb flown from several starts C_L0, three ways, beside its best
constant C_L and the gradient that matters at each start; judged by core.seeking_criteria.

From each start of ``ADAPTATION_CL0`` the climb is flown with the ESC, its dither alone and C_L
held (core.ablation's parts). Beside them: the climb's best constant C_L (``best_constant``: a
coarse line over the C_L range, then a fine one about its best), the gradient d delta_E / d C_L0
of constant C_L at each start by finite differences of the steps ``GRADIENT_STEPS`` (it depends
on the step: every one is kept), and the load factor at each start. Equal climbs are flown once
(``fly_unique``): constant C_L does not depend on the ESC's tuning, nor the dither alone on a1.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from esc_controller.averaging import dither_amplitude
from esc_controller.law import GAIN_SETTINGS
from soaring_sim.core.ablation import feedback_share, with_part
from soaring_sim.core.climb import initial_state
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES, derived_quantities
from soaring_sim.core.fly_many import Flyer, Outcomes, fly_any
from soaring_sim.core.seeking_criteria import (
    CRITERIA,
    DEFAULT_FLOORS,
    Floors,
    StartFigures,
    judge,
)

ADAPTATION_CL0 = (0.5, 0.75, 1.0, 1.25, 1.5)
"""The starts of an adaptation test: the Table 2 C_L0 values and two above them, up to the
paper's C_L limit."""
GRADIENT_STEPS = (0.01, 0.05, 0.1)
"""The C_L0 steps of the finite differences of d delta_E / d C_L0 (central, one-sided at a
C_L limit)."""
BEST_COARSE_STEP = 0.05
BEST_FINE_STEP = 0.005
"""The best constant C_L: a line at the coarse step over [CL_min, CL_max], then one at the
fine step within a coarse step of its best."""
ADAPTATION_COLUMNS = ('CL0', 'start_load', 'delta_E_J', 'delta_E_dither_J', 'delta_E_constant_J',
                      'feedback_share', 'closure', 'feedback_closure', 'limit_share',
                      'J_in_phase', 'gradient_sign', 'complete')


def fly_unique(configs: Sequence[ClimbConfig], fly: Flyer) -> Outcomes:
    """``fly(configs)``'s outcomes, each distinct config flown once."""
    index: dict[ClimbConfig, int] = {}
    order = [index.setdefault(c, len(index)) for c in configs]
    return fly(list(index)).take(np.array(order, dtype=np.int64))


def held_at(config: ClimbConfig, CL0: float) -> ClimbConfig:
    """``config``'s climb with C_L held at ``CL0``: no ESC, and the dither's settings at their
    defaults, so that the same climb under any tuning is one config (it flies the same)."""
    neutral = {name: GAIN_SETTINGS[name].default for name in ('omega_radps',
                                                               'dither_phase_deg')}
    return dataclasses.replace(config, CL0=float(CL0), a1=0.0, a2=0.0, bias=0.0, **neutral)


def start_load_factor(config: ClimbConfig) -> float:
    """The load factor L / (m g) at the climb's start."""
    derived = derived_quantities(initial_state(config)[:, None], config.airframe(),
                                 config.wind())
    return float(derived[DERIVED_NAMES.index('n'), 0])


def best_constant(configs: Sequence[ClimbConfig], *, fly: Flyer = fly_any
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Per config, (the constant C_L of the largest gain among complete climbs, that gain in
    J): a line at BEST_COARSE_STEP over the C_L range, then at BEST_FINE_STEP about its best
    (over every climb where none completes)."""
    lines = [_line(c.CL_min, c.CL_max, BEST_COARSE_STEP) for c in configs]
    best_CL = _best_on_lines(configs, lines, fly)[0]
    fine = [_line(max(c.CL_min, b - BEST_COARSE_STEP), min(c.CL_max, b + BEST_COARSE_STEP),
                  BEST_FINE_STEP) for c, b in zip(configs, best_CL, strict=True)]
    return _best_on_lines(configs, fine, fly)


def _line(low: float, high: float, step: float) -> np.ndarray:
    count = int(math.floor((high - low) / step + 1e-9))
    values = low + step * np.arange(count + 1)
    return np.unique(np.round(np.append(values, high), 12))


def _best_on_lines(configs: Sequence[ClimbConfig], lines: Sequence[np.ndarray],
                   fly: Flyer) -> tuple[np.ndarray, np.ndarray]:
    flown = fly_unique([held_at(c, v) for c, line in zip(configs, lines, strict=True)
                        for v in line], fly)
    best_CL, best_J = np.zeros(len(configs)), np.zeros(len(configs))
    first = 0
    for i, line in enumerate(lines):
        part = flown.take(slice(first, first + len(line)))
        first += len(line)
        pool = part.complete if part.complete.any() else np.ones(len(line), dtype=bool)
        j = int(np.flatnonzero(pool)[np.argmax(part.delta_E_J[pool])])
        best_CL[i], best_J[i] = line[j], part.delta_E_J[j]
    return best_CL, best_J


def constant_gradients(configs: Sequence[ClimbConfig], starts: Sequence[float], *,
                       steps: Sequence[float] = GRADIENT_STEPS, fly: Flyer = fly_any
                       ) -> np.ndarray:
    """d delta_E / d C_L0 of constant C_L (J per unit C_L), shape (configs, starts, steps):
    central differences of each step, one-sided where a step would pass a C_L limit."""
    planned, widths = [], []
    for c in configs:
        for c0 in starts:
            for h in steps:
                low, high = max(c.CL_min, c0 - h), min(c.CL_max, c0 + h)
                planned += [held_at(c, low), held_at(c, high)]
                widths.append(high - low)
    ends = fly_unique(planned, fly).delta_E_J.reshape(-1, 2)
    return ((ends[:, 1] - ends[:, 0]) / np.array(widths)).reshape(
        len(configs), len(starts), len(steps))


def gradient_sign(gradients_J: np.ndarray) -> np.ndarray:
    """+1 or -1 where the gradients of every step (last axis) share that sign, else 0."""
    return np.where((gradients_J > 0).all(axis=-1), 1, np.where((gradients_J < 0).all(axis=-1),
                                                                 -1, 0))


@dataclass(frozen=True, kw_only=True)
class Adaptation:
    """One climb flown from each C_L0 of ``CL0``: per start (arrays of len(CL0)) the gains of
    the ESC, its dither alone and constant C_L (J), whether the ESC climb completed, its share
    of states on a C_L limit and the in-phase part of its J (units of J), the load factor at
    the start and d delta_E / d C_L0 at each of GRADIENT_STEPS (J per unit C_L, shape
    (starts, steps)); the climb's best constant C_L and its gain (J); the dither's C_L swing."""

    CL0: tuple[float, ...]
    esc_J: np.ndarray
    dither_J: np.ndarray
    constant_J: np.ndarray
    complete: np.ndarray
    limit_share: np.ndarray
    J_in_phase: np.ndarray
    start_load: np.ndarray
    gradients_J: np.ndarray
    best_CL: float
    best_J: float
    dither_swing: float = 0.0

    @property
    def figures(self) -> StartFigures:
        """The figures core.seeking_criteria judges."""
        return StartFigures(esc_J=self.esc_J, dither_J=self.dither_J, constant_J=self.constant_J,
                            complete=self.complete, limit_share=self.limit_share,
                            J_in_phase=self.J_in_phase, start_load=self.start_load,
                            gradient_sign=gradient_sign(self.gradients_J),
                            best_J=np.asarray(self.best_J),
                            dither_swing=np.asarray(self.dither_swing))

    def ratio(self, floors: Floors = DEFAULT_FLOORS) -> float:
        """Worst over best ESC gain across the scored starts (-inf when none gains)."""
        return float(self.figures.ratio(floors))

    def worst_closure(self, floors: Floors = DEFAULT_FLOORS) -> float:
        """The least gap closure over the poor starts (NaN where none is poor)."""
        return float(self.figures.worst_closure(floors))

    def worst_feedback_closure(self, floors: Floors = DEFAULT_FLOORS) -> float:
        """The least feedback closure over the poor starts (NaN where none is poor)."""
        return float(self.figures.worst_feedback_closure(floors))

    def checks(self, floors: Floors = DEFAULT_FLOORS) -> dict[str, bool]:
        """Each criterion of seeking_criteria.CRITERIA, passed or not."""
        return {name: bool(ok) for name, ok in judge(self.figures, floors).items()}

    def seeks(self, floors: Floors = DEFAULT_FLOORS) -> bool:
        """Passes every criterion (at this climb's dither phase and bias only)."""
        return all(self.checks(floors).values())

    def failed(self, floors: Floors = DEFAULT_FLOORS) -> list[str]:
        """The criteria it fails, in CRITERIA order."""
        checks = self.checks(floors)
        return [name for name in CRITERIA if not checks[name]]

    def lowest_scored(self, floors: Floors = DEFAULT_FLOORS) -> int | None:
        """Index of the lowest scored start, or None."""
        scored = np.flatnonzero(self.figures.scored(floors))
        return int(scored[np.argmin(np.asarray(self.CL0)[scored])]) if len(scored) else None

    def rows(self) -> list[dict[str, Any]]:
        """One row per start (ADAPTATION_COLUMNS)."""
        f = self.figures
        closure, feedback = f.closure(), f.feedback_closure()
        signs = gradient_sign(self.gradients_J)
        return [{'CL0': c, 'start_load': float(self.start_load[i]),
                 'delta_E_J': float(self.esc_J[i]), 'delta_E_dither_J': float(self.dither_J[i]),
                 'delta_E_constant_J': float(self.constant_J[i]),
                 'feedback_share': feedback_share(float(self.esc_J[i]),
                                                  float(self.dither_J[i])),
                 'closure': float(closure[i]), 'feedback_closure': float(feedback[i]),
                 'limit_share': float(self.limit_share[i]),
                 'J_in_phase': float(self.J_in_phase[i]), 'gradient_sign': int(signs[i]),
                 'complete': bool(self.complete[i])}
                for i, c in enumerate(self.CL0)]


def adaptation(configs: Sequence[ClimbConfig], *, CL0: Sequence[float] = ADAPTATION_CL0,
               fly: Flyer = fly_any) -> list[Adaptation]:
    """Each config flown from every C_L0 of ``CL0`` with the ESC and its dither alone, beside
    constant C_L there, the best constant C_L and the gradients (the rest of the config as it
    is); equal climbs flown once."""
    starts = tuple(float(c) for c in CL0)
    planned = [dataclasses.replace(with_part(config, part), CL0=c0)
               for part in ('esc', 'dither') for config in configs for c0 in starts]
    planned += [held_at(config, c0) for config in configs for c0 in starts]
    flown = fly_unique(planned, fly)
    shape = (3, len(configs), len(starts))
    gains = flown.delta_E_J.reshape(shape)
    esc = flown.take(slice(0, len(configs) * len(starts)))
    best_CL, best_J = best_constant(configs, fly=fly)
    gradients = constant_gradients(configs, starts, fly=fly)
    out = []
    for i, c in enumerate(configs):
        row = slice(i * len(starts), (i + 1) * len(starts))
        out.append(Adaptation(
            CL0=starts, esc_J=gains[0, i], dither_J=gains[1, i], constant_J=gains[2, i],
            complete=esc.complete[row], limit_share=esc.limit_share[row],
            J_in_phase=esc.J_in_phase[row],
            start_load=np.array([start_load_factor(dataclasses.replace(c, CL0=c0))
                                 for c0 in starts]),
            gradients_J=gradients[i], best_CL=float(best_CL[i]), best_J=float(best_J[i]),
            dither_swing=float(dither_amplitude(c.omega_radps, c.a2))))
    return out
