"""The tunings the seeking study flies: log grids of omega, a1 and a2, widened at an edge.

Each axis is geometric (a fixed ratio between neighbours) between the issue's bounds; an axis
whose best value lies on its first or last value is widened by one step on that side, up to a
limit past which the tuning stops meaning anything new (``Axis.limit_reason``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass, replace

import numpy as np

GAIN_AXES = ('omega_radps', 'a1', 'a2')


@dataclass(frozen=True, kw_only=True)
class Axis:
    """One gain's values (increasing, ``ratio`` apart) and how far it may be widened."""

    name: str
    values: tuple[float, ...]
    ratio: float
    lowest: float
    highest: float
    limit_reason: str
    """Why the axis stops at ``lowest``/``highest`` (docs/seeking.md)."""

    @classmethod
    def geometric(cls, name: str, low: float, high: float, per_factor_two: float = 1.0, *,
                  lowest: float, highest: float, limit_reason: str) -> Axis:
        """Values from ``low`` to at least ``high``, ``per_factor_two`` of them per doubling."""
        ratio = 2.0 ** (1.0 / per_factor_two)
        count = math.ceil(math.log(high / low, ratio) - 1e-9) + 1
        return cls(name=name, values=tuple(_round(low * ratio ** k) for k in range(count)),
                   ratio=ratio, lowest=lowest, highest=highest, limit_reason=limit_reason)

    def edge_of(self, value: float) -> str | None:
        """'low' or 'high' when ``value`` is this axis' first or last value, else None."""
        if math.isclose(value, self.values[0], rel_tol=1e-9):
            return 'low'
        if math.isclose(value, self.values[-1], rel_tol=1e-9):
            return 'high'
        return None

    def widened(self, side: str) -> Axis | None:
        """The axis one step wider on ``side`` ('low' or 'high'), or None past its limit."""
        if side == 'low':
            new = self.values[0] / self.ratio
            new = _round(new)
            return replace(self, values=(new, *self.values)) if new >= self.lowest * (
                1 - 1e-9) else None
        new = _round(self.values[-1] * self.ratio)
        return replace(self, values=(*self.values, new)) if new <= self.highest * (
            1 + 1e-9) else None


def _round(value: float) -> float:
    """``value`` to 12 significant figures (0.5 * 2**8 is 128, not 128.00000000000014)."""
    return float(f'{value:.12g}')


def default_axes(dt_s: float) -> dict[str, Axis]:
    """omega 0.5-128 rad/s, a1 1e-3-10, a2 1e-2-10 (the issue's spans, each reached or passed),
    limits as each ``limit_reason`` says; the step ``dt_s`` bounds omega."""
    omega_top = 0.2 / dt_s
    return {
        'omega_radps': Axis.geometric(
            'omega_radps', 0.5, 100.0, 2.0, lowest=0.125, highest=omega_top,
            limit_reason=f'omega up to {omega_top:.0f} rad/s: the law is sampled once per '
                         f'{dt_s * 1e3:g} ms step, and a dither period must span 30 steps; '
                         'down to 0.125 rad/s: a period 14 times the 3.5 s climb, the dither a '
                         'single ramp'),
        'a1': Axis.geometric(
            'a1', 1e-3, 10.0, 1.0, lowest=1e-6, highest=1e3,
            limit_reason='a1 from 1e-6 (the feedback under a thousandth of the dither) to 1e3 '
                         '(one step of the J-weighted term alone moves C_L across its range)'),
        'a2': Axis.geometric(
            'a2', 1e-2, 10.0, 1.0, lowest=1e-4, highest=100.0,
            limit_reason='a2 from 1e-4 (a dither of 1e-4 in C_L) to 100 (a dither swinging C_L '
                         'past both limits at every omega: C_L switches between them)'),
    }


def tunings_of(axes: dict[str, Axis]) -> list[tuple[float, float, float]]:
    """Every (omega, a1, a2) of the axes' product."""
    return list(itertools.product(*(axes[name].values for name in GAIN_AXES)))


def new_tunings(axes: dict[str, Axis], known: Iterable[tuple[float, float, float]]
                ) -> list[tuple[float, float, float]]:
    """The tunings of ``axes`` not in ``known`` (compared to 1e-9)."""
    seen = {tuple(round(math.log(v), 9) for v in t) for t in known}
    return [t for t in tunings_of(axes) if tuple(round(math.log(v), 9) for v in t) not in seen]


def as_array(tunings: Iterable[tuple[float, float, float]]) -> np.ndarray:
    """Tunings as an (n, 3) array, columns GAIN_AXES."""
    return np.array(list(tunings), dtype=np.float64).reshape(-1, 3)
