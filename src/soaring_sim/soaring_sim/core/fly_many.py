"""Fly a list of climbs and get their outcomes in order, whatever they share.

The batch engines fly climbs that share the settings of ``batch.SHARED_FIELDS`` (objective,
step, limits...), a point-mass vehicle and an ideal sensor; ``fly_many`` groups any list by
those settings, flies each group on a batch engine and puts the outcomes back in the list's
order. ``fly_each`` flies one climb at a time with ``loop.fly_point_mass`` (any sensor
fault; any vehicle when given ``soaring_sim.vehicles.fly_climb``); ``fly_any`` takes the batch
engine where every climb allows it.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from soaring_sim.core.batch import _SHARED_KEY
from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Trajectory, fly_point_mass
from soaring_sim.core.model import CL
from wind_sensor.faults import FAULT_NAMES


@dataclass(frozen=True, kw_only=True)
class Outcomes:
    """Per climb of the list flown: energy gain (J), duration (s), peak load factor, lowest
    and highest C_L, and why it ended (climb.END_REASONS)."""

    delta_E_J: np.ndarray
    t_f_s: np.ndarray
    n_max: np.ndarray
    CL_min: np.ndarray
    CL_max: np.ndarray
    end_reasons: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.delta_E_J)

    def take(self, index: np.ndarray | slice) -> Outcomes:
        """The outcomes at ``index`` (an index array or a slice)."""
        reasons = np.array(self.end_reasons, dtype=object)[index]
        return Outcomes(delta_E_J=self.delta_E_J[index], t_f_s=self.t_f_s[index],
                        n_max=self.n_max[index], CL_min=self.CL_min[index],
                        CL_max=self.CL_max[index], end_reasons=tuple(reasons))


Flyer = Callable[[Sequence[ClimbConfig]], Outcomes]
"""Flies a list of climbs: the outcome of each, in order."""


def batch_ready(config: ClimbConfig) -> bool:
    """Whether a batch engine can fly ``config``: the point mass with an ideal sensor."""
    return config.vehicle == 'point_mass' and not any(getattr(config, n) for n in FAULT_NAMES)


def fly_many(configs: Sequence[ClimbConfig], *, engine: str = 'compiled',
             threads: int | None = None) -> Outcomes:
    """Every config on the batch ``engine`` ('compiled' or 'numpy', compiled_engine's), in
    groups that share ``batch.SHARED_FIELDS``; ValueError when one is not ``batch_ready``."""
    from soaring_sim.core.compiled import fly_batch_with  # numba loads only when flown

    groups: dict[tuple, list[int]] = defaultdict(list)
    for i, config in enumerate(configs):
        groups[_SHARED_KEY(config)].append(i)
    count = len(configs)
    columns = {name: np.full(count, np.nan) for name in
               ('delta_E_J', 't_f_s', 'n_max', 'CL_min', 'CL_max')}
    codes = np.zeros(count, dtype=np.int64)
    for index in groups.values():
        result = fly_batch_with(engine, [configs[i] for i in index], threads=threads)
        for name, column in columns.items():
            column[index] = getattr(result, name)
        codes[index] = result.end_code
    return Outcomes(**columns, end_reasons=tuple(END_REASONS[c - 1] for c in codes))


def outcomes_of(trajectories: Sequence[Trajectory]) -> Outcomes:
    """The outcomes of flown trajectories."""
    def each(f: Callable[[Trajectory], float]) -> np.ndarray:
        return np.array([f(tr) for tr in trajectories], dtype=np.float64)
    return Outcomes(
        delta_E_J=each(lambda tr: tr.column('E')[-1] - tr.column('E')[0]),
        t_f_s=each(lambda tr: tr.t_s[-1]), n_max=each(lambda tr: tr.column('n').max()),
        CL_min=each(lambda tr: tr.x[:, CL].min()), CL_max=each(lambda tr: tr.x[:, CL].max()),
        end_reasons=tuple(tr.end_reason for tr in trajectories))


def fly_each(configs: Sequence[ClimbConfig], *,
             fly_climb: Callable[[ClimbConfig], Trajectory] = fly_point_mass) -> Outcomes:
    """Every config flown alone by ``fly_climb`` (any sensor; the point mass, or any vehicle
    with ``soaring_sim.vehicles.fly_climb``)."""
    return outcomes_of([fly_climb(config) for config in configs])


def fly_any(configs: Sequence[ClimbConfig], *, engine: str = 'compiled') -> Outcomes:
    """``fly_many`` when every config is ``batch_ready``, else ``fly_each``."""
    if all(batch_ready(c) for c in configs):
        return fly_many(configs, engine=engine)
    return fly_each(configs)
