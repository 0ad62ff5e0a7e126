"""The seeking study: its grid and widening, its figures per tuning against climbs flown by hand,
the dither's view of the climb against the drag gradient worked out by hand, and the command."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.core.ablation import Floors
from soaring_sim.core.model import OSWALD_E, RHO_KGPM3
from soaring_sim.core.paper_reading import fig2_config
from soaring_sim.studies.seeking.grid import Axis, new_tunings, tunings_of
from soaring_sim.studies.seeking.response import climb_gradient, dither_response
from soaring_sim.studies.seeking.study import Flown, Study, _widen, measures, run
from soaring_sim.vehicles import fly_climb

DT_S = 0.01


def _gain(config) -> float:  # noqa: ANN001
    E = fly_climb(config).column('E')
    return float(E[-1] - E[0])


def _axis(name: str, values: tuple[float, ...], lowest: float = 1e-9,
          highest: float = 1e9) -> Axis:
    ratio = values[1] / values[0] if len(values) > 1 else 2.0
    return Axis(name=name, values=values, ratio=ratio, lowest=lowest, highest=highest,
                limit_reason=f'{name} limit')


def test_geometric_axes_reach_their_span_and_widen_up_to_a_limit() -> None:
    axis = Axis.geometric('a2', 0.01, 10.0, 1.0, lowest=0.005, highest=20.0, limit_reason='x')
    assert axis.values[0] == 0.01 and axis.values[-1] == pytest.approx(10.24)
    assert len(axis.values) == 11 and axis.ratio == 2.0
    assert axis.edge_of(0.01) == 'low' and axis.edge_of(10.24) == 'high'
    assert axis.edge_of(0.16) is None
    lower = axis.widened('low')
    assert lower is not None and lower.values[0] == 0.005
    assert lower.widened('low') is None  # 0.0025 is past the limit
    assert axis.widened('high') is None  # 20.48 > 20
    tunings = tunings_of({'omega_radps': _axis('omega_radps', (1.0, 2.0)),
                          'a1': _axis('a1', (0.1, 0.2)), 'a2': _axis('a2', (0.5, 1.0))})
    assert len(tunings) == 8
    assert new_tunings({'omega_radps': _axis('omega_radps', (1.0, 2.0, 4.0)),
                        'a1': _axis('a1', (0.1, 0.2)), 'a2': _axis('a2', (0.5, 1.0))},
                       tunings) == [(4.0, a1, a2) for a1 in (0.1, 0.2) for a2 in (0.5, 1.0)]


def _synthetic(best: tuple[float, float, float], axes: dict[str, Axis]) -> Study:
    """A study of one climb (the featured one) whose tuning ``best`` gains the most."""
    tunings = np.array(tunings_of(axes))
    gain = np.where(np.all(tunings == np.array(best), axis=1), 100.0, 50.0)
    shape = (len(tunings), 1, 2)
    E = np.broadcast_to(gain[:, None, None], shape).copy()
    flown = Flown(delta_E_J=E, t_f_s=np.full(shape, 3.0), complete=np.ones(shape, bool),
                  n_max=np.full(shape, 2.0))
    keys = sorted({(t[0], t[2]) for t in tunings})
    size = (len(keys), 1, 2)
    dither = Flown(delta_E_J=np.full(size, 40.0), t_f_s=np.full(size, 3.0),
                   complete=np.ones(size, bool), n_max=np.full(size, 2.0))
    return Study(axes=dict(axes), climbs=[('WAN', 10.0)], starts=(0.5, 1.0), tunings=tunings,
                 esc={'edot': flown, 'wdot': flown}, dither_keys=keys, dither=dither,
                 constant=dataclasses.replace(dither, delta_E_J=dither.delta_E_J[:1]))


def test_an_axis_whose_best_value_is_an_edge_is_widened_unless_at_its_limit() -> None:
    axes = {'omega_radps': _axis('omega_radps', (1.0, 2.0, 4.0)),
            'a1': _axis('a1', (0.1, 0.2, 0.4), highest=0.4), 'a2': _axis('a2', (0.5, 1.0, 2.0))}
    study = _synthetic((2.0, 0.4, 0.5), axes)
    assert _widen(study, Floors())
    assert study.axes['a2'].values[0] == 0.25          # widened below its low edge
    assert study.axes['a1'].values == (0.1, 0.2, 0.4)  # at its limit: not widened
    assert study.axes['omega_radps'].values == (1.0, 2.0, 4.0)
    assert any('a1 = 0.4, the high edge: not widened (a1 limit)' in w for w in study.widenings)
    inner = _synthetic((2.0, 0.2, 1.0), axes)
    assert not _widen(inner, Floors())


def test_the_figures_of_a_tuning_are_those_of_its_climbs_flown_by_hand() -> None:
    """A 2 x 2 x 1 grid on the featured climb at a 10 ms step: for one tuning, the gain at the
    Fig. 2 state, the shares and the adaptation ratio equal fly_climb's with the gains and
    C_L0 set by hand."""
    axes = {'omega_radps': _axis('omega_radps', (3.0, 6.0)), 'a1': _axis('a1', (0.5, 2.0)),
            'a2': _axis('a2', (0.5,))}
    study = run(axes, climbs=[('WAN', 10.0)], starts=(0.5, 1.0, 1.5), engine='numpy',
                widen=False, overrides={'dt_s': DT_S})
    m = measures(study, 'wdot', Floors())
    i = int(np.flatnonzero(np.all(study.tunings == [6.0, 2.0, 0.5], axis=1))[0])
    base = fig2_config('WAN', 'wdot', 10.0, dt_s=DT_S, omega_radps=6.0, a1=2.0, a2=0.5)
    gains = [_gain(dataclasses.replace(base, CL0=c)) for c in (0.5, 1.0, 1.5)]
    dither = [_gain(dataclasses.replace(base, CL0=c, a1=0.0)) for c in (0.5, 1.0, 1.5)]
    constant = _gain(dataclasses.replace(base, a1=0.0, a2=0.0))
    assert m.delta_E_J[i, 0] == pytest.approx(gains[1], rel=1e-9)
    assert m.share[i, 0] == pytest.approx((gains[1] - dither[1]) / abs(dither[1]), rel=1e-9)
    assert m.poor_share[i, 0] == pytest.approx((gains[0] - dither[0]) / abs(dither[0]),
                                               rel=1e-9)
    assert m.gain_over_constant_J[i, 0] == pytest.approx(gains[1] - constant, rel=1e-9)
    ratio = min(gains) / max(gains) if max(gains) > 0 else -math.inf
    assert m.ratio[i, 0] == pytest.approx(ratio, rel=1e-9)
    expected = ratio >= 0.75 and m.poor_share[i, 0] >= 0.25 and 0.5 / math.sqrt(6.0) <= 0.75
    assert bool(m.seeks[i, 0]) == expected


def test_a_fast_dither_sees_the_drag_gradient_of_J_edot_and_nothing_of_J_Wdot() -> None:
    """At omega = 64 rad/s (36 periods in the climb) J_edot's in-phase response is the drag
    term's d(edot)/dC_L = -rho V^3 S C_L / (pi AR e m g) along the held climb (worked out here
    from the model's constants), within 3%; J_Wdot answers C_L only through gamma, a quarter
    period late: its in-phase part is under 5% of its quadrature at that omega."""
    config = fig2_config('WAN', 'edot', 10.0)
    (fast,) = dither_response(config, [64.0])
    held = fly_climb(dataclasses.replace(config, a1=0.0, a2=0.0))
    airframe = config.airframe()
    V, CL = held.x[:, 3], held.x[:, 7]
    drag_slope = -RHO_KGPM3 * V ** 3 * airframe.S_m2 * CL / (
        math.pi * airframe.AR * OSWALD_E * airframe.m_kg * 9.81)
    assert fast.parts['edot'][0] == pytest.approx(float(np.mean(drag_slope)), rel=0.03)
    in_phase, quadrature = fast.parts['wdot']
    assert quadrature < 0.0 and abs(in_phase) < 0.05 * abs(quadrature)
    assert abs(fast.phase_deg('wdot') + 90.0) < 3.0


def test_the_climb_gradient_is_the_central_difference_of_constant_C_L() -> None:
    config = fig2_config('WAN', 'edot', 10.0, dt_s=DT_S)
    g = climb_gradient(config, step=0.05)
    up = _gain(dataclasses.replace(config, CL0=1.05, a1=0.0, a2=0.0))
    down = _gain(dataclasses.replace(config, CL0=0.95, a1=0.0, a2=0.0))
    assert g.dE_dCL0_J == pytest.approx((up - down) / 0.1, rel=1e-12)
    assert g.mean_edot_per_CL == pytest.approx(g.dE_dCL0_J / (8.73 * 9.81 * g.t_f_s), rel=1e-12)


def test_the_command_answers_and_writes_its_figures(tmp_path: Path) -> None:
    out = tmp_path / 'seek'
    result = subprocess.run(
        [sys.executable, '-m', 'soaring_sim.studies.seeking.command', '--quick', '--out',
         str(out), '--set', f'dt_s={DT_S}', '--no-optimum', '--no-widen'],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    for name in ('seeking.json', 'seeking_tunings.csv', 'seeking_maps_edot.png',
                 'seeking_maps_wdot.png', 'seeking_scatter.png', 'seeking_response.png',
                 'seeking_adaptation.png'):
        assert (out / name).stat().st_size > 0, name
    assert 'J_edot:' in result.stdout and 'J_Wdot:' in result.stdout
    assert 'Fig. 2 targets with C_L held at C_L0 (no ESC)' in result.stdout
    report = json.loads((out / 'seeking.json').read_text())
    assert set(report['answers']) == {'edot', 'wdot'}
    with (out / 'seeking_tunings.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2 * 100  # 5 omegas x 5 a1 x 4 a2, both objectives
    seeking = sum(int(r['seeks']) for r in rows if r['objective'] == 'edot')
    assert f'J_edot: {seeking} of 100 tunings seek' in result.stdout


@pytest.mark.parametrize('argv, named', [
    (['--set', 'a1=1'], 'a1'),
    (['--set', 'CL0=0.5'], 'CL0'),
    (['--set', 'dt_s=-1'], 'dt_s'),
    (['--adaptation-floor', '2'], 'adaptation_floor'),
    (['--dither-swing-max', 'nan'], 'dither_swing_max'),
])
def test_the_command_refuses_bad_input_in_one_line(argv: list[str], named: str,
                                                   tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.studies.seeking.command',
                             '--out', str(tmp_path / 'o'), *argv], capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], result.stderr
