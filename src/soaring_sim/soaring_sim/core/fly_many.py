"""Fly a list of climbs and get their outcomes in order, whatever they share.

The batch engines fly climbs that share the settings of ``batch.SHARED_FIELDS`` (objective,
step, limits...), a point-mass vehicle and an ideal sensor (or a constant bias); ``fly_many``
groups any list by those settings, flies each group on a batch engine and puts the outcomes
back in the list's order. ``fly_each`` flies one climb at a time with ``loop.fly_point_mass``
(any sensor fault; any vehicle when given ``soaring_sim.vehicles.fly_climb``); ``fly_any``
takes the batch engine where every climb allows it.
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from esc_controller.averaging import trajectory_in_phase
from soaring_sim.core.batch import _SHARED_KEY, UNBATCHED_FAULTS
from soaring_sim.core.climb import END_REASONS, on_lift_limit
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Trajectory, fly_point_mass
from soaring_sim.core.model import CL

FLOAT_OUTCOMES = ('delta_E_J', 't_f_s', 'n_max', 'CL_min', 'CL_max', 'limit_share',
                  'J_in_phase')


@dataclass(frozen=True, kw_only=True)
class Outcomes:
    """Per climb of the list flown: energy gain (J), duration (s), peak load factor, lowest
    and highest C_L, the share of its states with C_L on a limit, the in-phase part of its
    measured J against its dither (units of J: esc_controller.averaging.demodulated_in_phase)
    and why it ended (climb.END_REASONS)."""

    delta_E_J: np.ndarray
    t_f_s: np.ndarray
    n_max: np.ndarray
    CL_min: np.ndarray
    CL_max: np.ndarray
    limit_share: np.ndarray
    J_in_phase: np.ndarray
    end_reasons: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.delta_E_J)

    @property
    def complete(self) -> np.ndarray:
        """Whether each climb reached its top (ended ``climb_end``)."""
        return np.array(self.end_reasons) == 'climb_end'

    def take(self, index: np.ndarray | slice) -> Outcomes:
        """The outcomes at ``index`` (an index array or a slice)."""
        reasons = np.array(self.end_reasons, dtype=object)[index]
        return Outcomes(**{name: getattr(self, name)[index] for name in FLOAT_OUTCOMES},
                        end_reasons=tuple(reasons))


Flyer = Callable[[Sequence[ClimbConfig]], Outcomes]
"""Flies a list of climbs: the outcome of each, in order."""


def batch_ready(config: ClimbConfig) -> bool:
    """Whether a batch engine can fly ``config``: the point mass with an ideal sensor, or one
    whose only fault is a constant bias."""
    return config.vehicle == 'point_mass' and not any(
        getattr(config, n) for n in UNBATCHED_FAULTS)


def fly_many(configs: Sequence[ClimbConfig], *, engine: str = 'compiled',
             threads: int | None = None) -> Outcomes:
    """Every config on the batch ``engine`` ('compiled' or 'numpy', compiled_engine's), in
    groups that share ``batch.SHARED_FIELDS``; ValueError when one is not ``batch_ready``."""
    from soaring_sim.core.compiled import fly_batch_with  # numba loads only when flown

    groups: dict[tuple, list[int]] = defaultdict(list)
    for i, config in enumerate(configs):
        groups[_SHARED_KEY(config)].append(i)
    count = len(configs)
    columns = {name: np.full(count, np.nan) for name in FLOAT_OUTCOMES}
    codes = np.zeros(count, dtype=np.int64)
    for index in groups.values():
        result = fly_batch_with(engine, [configs[i] for i in index], threads=threads)
        for name, column in columns.items():
            if name == 'limit_share':
                column[index] = result.limit_steps / (result.steps + 1)
            else:
                column[index] = getattr(result, name)
        codes[index] = result.end_code
    return Outcomes(**columns, end_reasons=tuple(END_REASONS[c - 1] for c in codes))


def outcomes_of(trajectories: Sequence[Trajectory],
                configs: Sequence[ClimbConfig]) -> Outcomes:
    """The outcomes of trajectories flown under ``configs`` (their C_L limits and dithers)."""
    pairs = list(zip(trajectories, configs, strict=True))

    def each(f: Callable[[Trajectory, ClimbConfig], float]) -> np.ndarray:
        return np.array([f(tr, c) for tr, c in pairs], dtype=np.float64)
    return Outcomes(
        delta_E_J=each(lambda tr, c: tr.column('E')[-1] - tr.column('E')[0]),
        t_f_s=each(lambda tr, c: tr.t_s[-1]), n_max=each(lambda tr, c: tr.column('n').max()),
        CL_min=each(lambda tr, c: tr.x[:, CL].min()),
        CL_max=each(lambda tr, c: tr.x[:, CL].max()),
        limit_share=each(lambda tr, c: on_lift_limit(tr.x[:, CL], c.CL_min, c.CL_max).mean()),
        J_in_phase=each(lambda tr, c: trajectory_in_phase(
            tr.t_s, tr.J, c.dt_s, c.omega_radps, c.dither_phase_deg)),
        end_reasons=tuple(tr.end_reason for tr in trajectories))


def fly_each(configs: Sequence[ClimbConfig], *,
             fly_climb: Callable[[ClimbConfig], Trajectory] = fly_point_mass) -> Outcomes:
    """Every config flown alone by ``fly_climb`` (any sensor; the point mass, or any vehicle
    with ``soaring_sim.vehicles.fly_climb``)."""
    return outcomes_of([fly_climb(config) for config in configs], configs)


def fly_any(configs: Sequence[ClimbConfig], *, engine: str = 'compiled') -> Outcomes:
    """``fly_many`` when every config is ``batch_ready``, else ``fly_each``."""
    if all(batch_ready(c) for c in configs):
        return fly_many(configs, engine=engine)
    return fly_each(configs)


def fly_grid(base: ClimbConfig, axes: dict[str, np.ndarray], *, engine: str = 'vector',
             threads: int | None = None) -> Outcomes:
    """The climbs ``base`` with each field of ``axes`` set per climb (climb i:
    ``axes[name][i]``, values already checked), on the batch ``engine``: columns straight
    into a compiled kernel, ClimbConfigs for the numpy engine."""
    from soaring_sim.core.compiled import engine as engines  # numba loads only when flown

    which = engines.resolve_engine(engine)
    count = len(next(iter(axes.values())))
    if which in engines.KERNELS:
        result = engines.fly_grid_compiled(base, axes, threads=threads, which=which)
    else:
        result = engines.fly_batch_with(which, [dataclasses.replace(
            base, **{name: values[i].item() for name, values in axes.items()})
            for i in range(count)])
    return Outcomes(delta_E_J=result.delta_E_J, t_f_s=result.t_f_s, n_max=result.n_max,
                    CL_min=result.CL_min, CL_max=result.CL_max,
                    limit_share=result.limit_steps / (result.steps + 1),
                    J_in_phase=result.J_in_phase,
                    end_reasons=tuple(END_REASONS[c - 1] for c in result.end_code))
