"""The step-size study behind the sweeps' dt_s: batch-engine speed against the step error.

Random grid points of a sweep are flown by the batch engine at each candidate step, and one at a
time by ``climb.fly_climb`` at a step ``factor`` times finer as the reference. Reported per
step: climbs per second of the batch engine on one chunk, the error of delta_E (absolute, and
relative where |delta_E| > 5 J), the selections it flips (net gain, n_max < 3), end reasons that
differ, the largest t_f error, and the largest airspeed and ground-speed differences at common
instants (the sampled quantities of the dataset).
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np

from soaring_sim.core.batch import fly_batch
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Trajectory
from soaring_sim.core.model import VA
from soaring_sim.sweep.config import SweepConfig
from soaring_sim.vehicles import fly_climb

RELATIVE_FLOOR_J = 5.0
"""Relative errors are taken only where the reference |delta_E| exceeds this."""


def grid_points(config: SweepConfig, count: int, seed: int) -> list[tuple[int, int]]:
    """``count`` distinct (group, combination) pairs drawn uniformly from the whole sweep."""
    rng = np.random.default_rng(seed)
    picks = rng.choice(config.simulations(), size=min(count, config.simulations()),
                       replace=False)
    return [(int(p) // config.combinations(), int(p) % config.combinations())
            for p in np.sort(picks)]


def point_config(config: SweepConfig, group: int, combo: int) -> ClimbConfig:
    return config.climb_configs(group, combo, combo + 1)[0]


def _delta_E(trajectory: Trajectory) -> float:
    E = trajectory.column('E')
    return float(E[-1] - E[0])


def _speed_error(coarse: Trajectory, fine: Trajectory, factor: int) -> tuple[float, float]:
    """Largest |V_a| and |V_g| differences at the instants both have."""
    m = min(len(coarse.t_s), (len(fine.t_s) - 1) // factor + 1)
    fine_rows = slice(0, factor * (m - 1) + 1, factor)
    va = np.abs(coarse.x[:m, VA] - fine.x[fine_rows, VA])
    vg = np.abs(coarse.column('V_g')[:m] - fine.column('V_g')[fine_rows])
    return float(va.max()), float(vg.max())


def batch_rate(config: SweepConfig, dt_s: float, climbs: int) -> float:
    """Climbs per second of the batch engine on the first ``climbs`` of the middle of the
    first group, at step ``dt_s``."""
    start = config.combinations() // 2
    stop = min(start + climbs, config.combinations())
    configs = [dataclasses.replace(c, dt_s=dt_s) for c in config.climb_configs(0, start, stop)]
    began = time.perf_counter()
    fly_batch(configs)
    return len(configs) / (time.perf_counter() - began)


def step_study(config: SweepConfig, *, dts_s: tuple[float, ...], points: int = 36,
               factor: int = 10, seed: int = 0, rate_climbs: int = 2000) -> list[dict[str, Any]]:
    """One row per candidate step (see the module docstring)."""
    picks = grid_points(config, points, seed)
    configs = [point_config(config, g, c) for g, c in picks]
    rows = []
    for dt in dts_s:
        coarse = [fly_climb(dataclasses.replace(c, dt_s=dt)) for c in configs]
        fine = [fly_climb(dataclasses.replace(c, dt_s=dt / factor)) for c in configs]
        by_group: dict[str, list[int]] = {}
        for i, c in enumerate(configs):
            by_group.setdefault(c.objective, []).append(i)
        batch_dE = np.empty(len(configs))
        for indices in by_group.values():
            result = fly_batch([dataclasses.replace(configs[i], dt_s=dt) for i in indices])
            batch_dE[indices] = result.delta_E_J
        ref = np.array([_delta_E(t) for t in fine])
        err = np.abs(batch_dE - ref)
        big = np.abs(ref) > RELATIVE_FLOOR_J
        rel = err[big] / np.abs(ref[big])
        n_c = np.array([t.column('n').max() for t in coarse])
        n_f = np.array([t.column('n').max() for t in fine])
        speeds = np.array([_speed_error(a, b, factor) for a, b in zip(coarse, fine)])
        rows.append({
            'dt_s': dt, 'points': len(configs), 'batch_climbs_per_s': batch_rate(
                config, dt, rate_climbs),
            'dE_err_median_J': float(np.median(err)), 'dE_err_max_J': float(err.max()),
            'dE_rel_median_pct': float(np.median(rel) * 100) if big.any() else float('nan'),
            'dE_rel_max_pct': float(rel.max() * 100) if big.any() else float('nan'),
            'gain_flips': int(np.sum((batch_dE > 0) != (ref > 0))),
            'n3_flips': int(np.sum((n_c < 3.0) != (n_f < 3.0))),
            'end_differs': int(sum(a.end_reason != b.end_reason
                                   for a, b in zip(coarse, fine))),
            't_f_err_max_s': float(max(abs(a.t_s[-1] - b.t_s[-1])
                                       for a, b in zip(coarse, fine))),
            'V_a_err_median_mps': float(np.median(speeds[:, 0])),
            'V_a_err_max_mps': float(speeds[:, 0].max()),
            'V_g_err_max_mps': float(speeds[:, 1].max()),
        })
    return rows


def format_study(name: str, rows: list[dict[str, Any]], factor: int) -> list[str]:
    """The study as aligned lines."""
    head = (f'{"dt_s":>7} {"climbs/s":>9} {"dE err med/max J":>17} {"rel med/max %":>14} '
            f'{"flips gain/n<3":>15} {"end":>4} {"t_f err s":>10} {"V_a err med/max":>16} '
            f'{"V_g max":>8}')
    lines = [f'{name}: {rows[0]["points"]} random grid points, batch engine at dt against '
             f'fly_climb at dt/{factor} (relative errors where |delta_E| > '
             f'{RELATIVE_FLOOR_J:g} J; speed errors in m/s at common instants)', head]
    for r in rows:
        lines.append(
            f'{r["dt_s"]:>7g} {r["batch_climbs_per_s"]:>9.0f} '
            f'{r["dE_err_median_J"]:>8.3f}/{r["dE_err_max_J"]:<8.2f} '
            f'{r["dE_rel_median_pct"]:>6.2f}/{r["dE_rel_max_pct"]:<7.2f} '
            f'{r["gain_flips"]:>7d}/{r["n3_flips"]:<7d} {r["end_differs"]:>4d} '
            f'{r["t_f_err_max_s"]:>10.3f} {r["V_a_err_median_mps"]:>7.4f}/'
            f'{r["V_a_err_max_mps"]:<8.3f} {r["V_g_err_max_mps"]:>8.3f}')
    return lines
