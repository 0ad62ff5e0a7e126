"""The least-wind study's search on flights whose outcome this test decides: the least wind
lands within the tolerance above the threshold set here, the band's top is the highest grid
wind that sustains, and the command refuses bad input in one line."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.flights import empty_result
from soaring_sim.studies.least_wind.study import Plan, least_on_grid, study

LOW, HIGH = 13.37, 25.2
"""The winds between which this test's flights sustain, m/s."""
HORIZON_S = 150.0


def fly_by_threshold(configs):
    """Flights that hold 150 s with 20 level cycles of 7 s inside [LOW, HIGH], and strike the
    sea after 10 s losing 100 J a cycle outside."""
    result = empty_result(len(configs))
    for i, config in enumerate(configs):
        held = LOW <= config.VW_ref_mps <= HIGH
        cycles = 20 if held else 1
        result.end_code[i] = END_REASONS.index('time_limit' if held else 'ground_strike') + 1
        result.t_f_s[i] = HORIZON_S if held else 10.0
        result.cycles[i] = cycles
        result.n_max[i] = 2.4
        for k in range(cycles + 1):
            result.cycle['t_start_s'][i, k] = 7.0 * k
            result.cycle['E_start_J'][i, k] = 2000.0 if held else 2000.0 - 100.0 * k
            for name in ('x_start_m', 'y_start_m', 'z_min_m', 'z_max_m', 'V_min_mps',
                         'V_max_mps', 'CL_min', 'CL_max', 'phi_min_rad', 'phi_max_rad'):
                result.cycle[name][i, k] = 0.0
        result.E_end_J[i] = result.cycle['E_start_J'][i, cycles] - (0.0 if held else 50.0)
        result.x_end_m[i] = result.y_end_m[i] = 0.0
    return result


def test_the_least_wind_is_found_within_the_tolerance_above_the_threshold() -> None:
    plan = Plan(species=('WAN',), controllers=('constant', 'roll-esc'),
                winds_mps=tuple(float(v) for v in np.arange(8.0, 30.01, 1.0)),
                tolerance_mps=0.05, horizon_s=HORIZON_S, dt_s=0.01)
    stages = []
    result = study(plan, fly_by_threshold, progress=lambda stage, n: stages.append((stage, n)))
    for controller in plan.controllers:
        least = result['least'][('WAN', controller)]
        assert LOW <= least <= LOW + 0.05, least
    assert stages[0] == ('scan', 2 * 23)
    assert all(n == 2 for _, n in stages[1:]) and len(stages) - 1 == 5  # 1 m/s to 1/32 m/s
    scan = [r for r in result['scan'] if r['controller'] == 'constant']
    assert max(r['VW_ref_mps'] for r in scan if r['sustains']) == 25.0
    assert least_on_grid(scan) == (13.0, 14.0)


def test_a_controller_that_never_sustains_has_no_least_wind() -> None:
    assert least_on_grid([{'VW_ref_mps': v, 'sustains': False} for v in (10.0, 20.0)]) == \
        (None, None)
    assert least_on_grid([{'VW_ref_mps': 10.0, 'sustains': True}]) == (None, 10.0)


@pytest.mark.parametrize('argv, named', [
    (['--winds', '10', '5', '1'], '--winds'),
    (['--set', 'species=BBA'], 'species'),
    (['--species', 'DODO'], 'DODO'),
    (['--set', 'level_height_m=0.1'], 'level_height_m'),
])
def test_the_command_refuses_bad_input_in_one_line(argv, named, tmp_path) -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.studies.least_wind.command',
                             *argv, '--out', str(tmp_path / 'x')], capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], result.stderr


def test_the_figure_marks_the_optimum_and_stays_on_its_canvas(tmp_path) -> None:
    from figure_checks import check_figure
    from soaring_sim.studies.least_wind.plot import plot_least_wind

    plan = Plan(species=('WAN',), controllers=('constant', 'esc'),
                winds_mps=tuple(float(v) for v in range(8, 31)), horizon_s=HORIZON_S, dt_s=0.01)
    result = study(plan, fly_by_threshold)
    table = [{'species': 'WAN', 'controller': c, 'least_VW_ref_mps': result['least'][('WAN', c)],
              'optimum_VW_ref_mps': 11.9, 'optimum_fixed_CL_VW_ref_mps': 12.63}
             for c in plan.controllers]
    figure = plot_least_wind(tmp_path / 'least_wind.png', result['scan'] + result['bisection'],
                             table, horizon_s=HORIZON_S)
    check_figure(figure)
    lines = [line for ax in figure.axes for line in ax.get_lines()]
    assert any(list(line.get_xdata()) == [11.9, 11.9] for line in lines)  # the optimum
