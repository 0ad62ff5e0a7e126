"""bench_optimal says which reading of Fig. 2g it solves, and solves that one: its delta_E at
t_f_max = 1 s is the optimum of that reading's problem (solved here directly), which differs
between readings."""

from __future__ import annotations

import re

import pytest

from soaring_sim.bench.optimal import main
from soaring_sim.core.config import config_from_mapping
from soaring_sim.optimal.climb_ocp import solve_climb
from soaring_sim.optimal.readings import READINGS

ARGS = ['--repeats', '1', '--t-f-max-s', '1', '--intervals', '8']


def _bench(reading: str | None, capsys) -> tuple[str, float]:
    """The header line and the delta_E of the 1 s row of one run."""
    assert main([*ARGS, *([] if reading is None else ['--reading', reading])]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith('1 '))
    return out.splitlines()[0], float(row.split()[4])


@pytest.mark.parametrize('reading', [None, 'caption'])
def test_the_bench_names_the_reading_it_solves(reading: str | None, capsys) -> None:
    header, delta_E_J = _bench(reading, capsys)
    name = reading or 'esc-warm'  # the default: the problem this project solved first
    assert header.endswith(f'reading {name}: {READINGS[name].summary}'), header
    direct = solve_climb(config_from_mapping({'species': 'WAN', 'phi_deg': 10.0}), 1.0,
                         n_intervals=8, reading=name)
    assert delta_E_J == pytest.approx(direct.delta_E_J, abs=0.006)  # printed to 0.01 J
    assert re.search(r'\d+ Hermite-Simpson intervals; reading ', header)


def test_the_readings_pose_different_problems() -> None:
    config = config_from_mapping({'species': 'WAN', 'phi_deg': 10.0})
    gains = {name: solve_climb(config, 1.0, n_intervals=8, reading=name).delta_E_J
             for name in ('esc-warm', 'caption')}
    assert abs(gains['esc-warm'] - gains['caption']) > 0.1, gains
