"""What each part of a controller contributes to a flight of cycles: the controller and each
of its ablations (soar.controllers.ABLATIONS) flown on a batch engine from the same settings,
each summarised over its cycles (core.cycles.flight_summary)."""

from __future__ import annotations

import dataclasses
from typing import Any

from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.cycles import flight_summary, result_rows
from soaring_sim.soar.controllers import ABLATIONS, controller_settings
from soaring_sim.soar.schedule import held_schedule

SUMMARY_FIELDS = ('sustains', 'end_reason', 't_f_s', 'cycles', 'delta_E_per_cycle_J',
                  'delta_E_last_cycles_J', 'mean_cycle_s')


def controller_config(base: ClimbConfig, controller: str, regime: str) -> ClimbConfig:
    """``base`` flown by ``controller`` (its gains from ``regime``; ``schedule``'s bank held
    from its reference flight)."""
    config = dataclasses.replace(base, **controller_settings(controller, regime))
    if controller == 'schedule':
        config = dataclasses.replace(config, **held_schedule(config))
    return config


def contributions(base: ClimbConfig, controller: str, regime: str, *,
                  engine: str = 'compiled') -> list[dict[str, Any]]:
    """One row per flight: ``controller`` on ``base`` and each of its ablations, with what
    flight_summary says of it (SUMMARY_FIELDS)."""
    from soaring_sim.core.compiled.flight_engine import fly_flights_with

    names = (controller, *ABLATIONS[controller])
    configs = [controller_config(base, name, regime) for name in names]
    result = fly_flights_with(engine, configs)
    rows = []
    for i, name in enumerate(names):
        summary = flight_summary(result_rows(result, i),
                                 end_reason=END_REASONS[int(result.end_code[i]) - 1],
                                 t_f_s=float(result.t_f_s[i]), horizon_s=base.t_max_s)
        rows.append({'controller': name} | {k: summary[k] for k in SUMMARY_FIELDS})
    return rows


def contribution_lines(rows: list[dict[str, Any]]) -> list[str]:
    """The rows as aligned text lines, the controller's own first."""
    lines = [f'{"controller":<18} {"sustains":>8} {"end":>13} {"t_f s":>7} {"cycles":>6} '
             f'{"dE/cycle J":>10} {"dE last10 J":>11}']
    for r in rows:
        lines.append(f'{r["controller"]:<18} {str(r["sustains"]):>8} {r["end_reason"]:>13} '
                     f'{r["t_f_s"]:7.1f} {r["cycles"]:6d} {r["delta_E_per_cycle_J"]:10.2f} '
                     f'{r["delta_E_last_cycles_J"]:11.2f}')
    return lines
