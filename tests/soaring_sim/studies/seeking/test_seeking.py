"""The seeking study: its grid and widening, its phase-robust count on hand-built studies (a
tuning seeks only at every phase, with the bias probe, and completing from its Fig. 2 state),
its figures per tuning against climbs flown by hand, the bias probe against the sensor's own
bias, the dither's view of the climb against the drag gradient worked out by hand, and the
command (its CSV's count is the printed count)."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.core.model import OSWALD_E, RHO_KGPM3
from soaring_sim.core.paper_reading import fig2_config
from soaring_sim.core.seeking_criteria import Floors
from soaring_sim.studies.seeking.grid import Axis, new_tunings, tunings_of
from soaring_sim.studies.seeking.output import count_seeking_in_csv, write_csv
from soaring_sim.studies.seeking.response import climb_gradient, dither_response
from soaring_sim.studies.seeking.study import (
    ClimbFigures,
    Flown,
    Study,
    _widen,
    bias_probe,
    measures,
    run,
)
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


# A hand-built study of the featured climb from three starts (C_L0 0.75, 1.0 and 1.5; 1.0 is
# the Fig. 2 state) at two phases. C_L held gains 20, 95 and 40 J; the best constant 100 J,
# so 0.75 and 1.5 are the poor starts. A seeker's ESC gains 90, 100 and 90 J (closures 0.875
# and 0.83), its dither alone 40, 95 and 50 J; a loser's 30, 95 and 45 J.
STARTS = (0.75, 1.0, 1.5)
SEEKER = (90.0, 100.0, 90.0)
LOSER = (30.0, 95.0, 45.0)


def _flown(gains: np.ndarray, complete: np.ndarray | None = None) -> Flown:
    shape = gains.shape
    return Flown(delta_E_J=gains, t_f_s=np.full(shape, 3.0),
                 complete=np.ones(shape, bool) if complete is None else complete,
                 n_max=np.full(shape, 2.0), limit_share=np.zeros(shape),
                 J_in_phase=np.broadcast_to(np.array([0.2, 0.1, -0.2]), shape).copy())


def _hand_built(esc: np.ndarray, axes: dict[str, Axis] | None = None,
                complete: np.ndarray | None = None, load: float = 1.8) -> Study:
    """A study whose tuning i at phase p gains ``esc[i, p]`` (3 starts), over the tunings of
    ``axes`` (default: three tunings on one omega and a2); ``load`` at the Fig. 2 start."""
    axes = axes or {'omega_radps': _axis('omega_radps', (4.0,)),
                    'a1': _axis('a1', (0.1, 0.2, 0.4)), 'a2': _axis('a2', (0.5,))}
    tunings = np.array(tunings_of(axes))
    keys = sorted({(t[0], t[2]) for t in tunings})
    dither = np.broadcast_to(np.array([40.0, 95.0, 50.0]), (len(keys), 2, 1, 3)).copy()
    constant = np.array([20.0, 95.0, 40.0]).reshape(1, 1, 1, 3)
    figures = ClimbFigures(best_CL=np.array([1.05]), best_J=np.array([100.0]),
                           gradients_J=np.array([[[50.0, 60.0], [5.0, 6.0], [-9.0, -8.0]]]),
                           start_load=np.array([[1.3, load, 2.6]]),
                           J_range={'edot': np.array([1.0]), 'wdot': np.array([1.0])})
    flown = _flown(esc[:, :, None, :], None if complete is None else complete[:, :, None, :])
    return Study(axes=dict(axes), climbs=[('WAN', 10.0)], starts=STARTS, phases=(0.0, 180.0),
                 tunings=tunings, esc={'edot': flown, 'wdot': flown}, dither_keys=keys,
                 dither=_flown(dither), constant=_flown(constant), figures=figures)


def test_a_tuning_seeks_only_at_every_phase() -> None:
    """Tuning 0 passes at both phases, tuning 1 at phase 0 only, tuning 2 at neither."""
    esc = np.array([[SEEKER, SEEKER], [SEEKER, LOSER], [LOSER, LOSER]])
    m = measures(_hand_built(esc), 'edot', Floors())
    assert m.seeks_at_phase[:, :, 0].tolist() == [[True, True], [True, False], [False, False]]
    assert m.seeks[:, 0].tolist() == [True, False, False]
    assert m.worst_closure[0, 0, 0] == pytest.approx(50 / 60)


def test_a_tuning_whose_featured_climb_does_not_complete_never_seeks(tmp_path: Path) -> None:
    """The Fig. 2 start (1.0) a descent here, so no criterion reads it: tuning 1 passes every
    criterion at both phases, yet its climb from the Fig. 2 state does not reach its top, so it
    does not seek; the CSV's seeks column says so as the count does."""
    esc = np.array([[SEEKER, SEEKER], [SEEKER, SEEKER], [LOSER, LOSER]])
    complete = np.ones((3, 2, 3), dtype=bool)
    complete[1, 0, 1] = False
    study = _hand_built(esc, complete=complete, load=0.9)
    m = measures(study, 'edot', Floors())
    assert all(m.checks[name][1, 0, 0] for name in m.checks)
    assert m.seeks[:, 0].tolist() == [True, False, False]
    write_csv(study, tmp_path / 'tunings.csv', {'edot': m, 'wdot': m})
    assert count_seeking_in_csv(tmp_path / 'tunings.csv', 'edot') == int(m.seeks[:, 0].sum())


def test_the_bias_probe_removes_a_tuning_it_fails() -> None:
    esc = np.array([[SEEKER, SEEKER], [SEEKER, SEEKER], [LOSER, LOSER]])
    study = _hand_built(esc)
    failed = np.array([[True], [False], [True]])
    assert measures(study, 'edot', Floors(), bias_ok=failed).seeks[:, 0].tolist() == \
        [True, False, False]


def test_an_axis_whose_seeker_lies_on_an_edge_is_widened_unless_at_its_limit() -> None:
    axes = {'omega_radps': _axis('omega_radps', (4.0,), lowest=4.0, highest=4.0),
            'a1': _axis('a1', (0.1, 0.2, 0.4), highest=0.4), 'a2': _axis('a2', (0.5,))}
    esc = np.array([[LOSER, LOSER], [LOSER, LOSER], [SEEKER, SEEKER]])  # a1 = 0.4 seeks
    study = _hand_built(esc, axes)
    assert _widen(study, Floors())
    assert study.axes['a2'].values == (0.25, 0.5, 1.0)  # one value: both its edges widened
    assert study.axes['a1'].values == (0.1, 0.2, 0.4)   # at its limit: not widened
    assert any('a1 = 0.4, the high edge: not widened (a1 limit)' in w for w in study.widenings)
    wide = axes | {'a2': _axis('a2', (0.25, 0.5, 1.0))}
    esc = np.array([SEEKER if i == 4 else LOSER for i in range(9)])[:, None, :].repeat(2, 1)
    inner = _hand_built(esc, wide)  # the seeker (a1 0.2, a2 0.5) inside both axes
    assert measures(inner, 'edot', Floors()).seeks[:, 0].tolist() == [i == 4 for i in range(9)]
    assert not _widen(inner, Floors())


def test_the_figures_of_a_tuning_are_those_of_its_climbs_flown_by_hand() -> None:
    """A 2 x 2 x 1 grid on the featured climb at a 10 ms step at two phases, on the numpy
    engine: for one tuning at phase 90 deg, the gain at the Fig. 2 state, the share, the
    closures, the share of states on a C_L limit and the ratio equal fly_climb's with the
    gains, phase and C_L0 set by hand."""
    axes = {'omega_radps': _axis('omega_radps', (3.0, 6.0)), 'a1': _axis('a1', (0.5, 2.0)),
            'a2': _axis('a2', (0.5,))}
    study = run(axes, climbs=[('WAN', 10.0)], starts=(0.75, 1.0, 1.5), phases=(0.0, 90.0),
                engine='numpy', widen=False, overrides={'dt_s': DT_S})
    m = measures(study, 'wdot', Floors())
    i = int(np.flatnonzero(np.all(study.tunings == [6.0, 2.0, 0.5], axis=1))[0])
    base = fig2_config('WAN', 'wdot', 10.0, dt_s=DT_S, omega_radps=6.0, a1=2.0, a2=0.5,
                       dither_phase_deg=90.0)
    gains = [_gain(dataclasses.replace(base, CL0=c)) for c in (0.75, 1.0, 1.5)]
    dither = [_gain(dataclasses.replace(base, CL0=c, a1=0.0)) for c in (0.75, 1.0, 1.5)]
    held = [_gain(dataclasses.replace(base, CL0=c, a1=0.0, a2=0.0)) for c in (0.75, 1.0, 1.5)]
    best = float(study.figures.best_J[0])
    assert m.delta_E_J[i, 1, 0] == pytest.approx(gains[1], rel=1e-9)
    assert m.share[i, 1, 0] == pytest.approx((gains[1] - dither[1]) / abs(dither[1]), rel=1e-9)
    assert m.gain_over_constant_J[i, 1, 0] == pytest.approx(gains[1] - held[1], rel=1e-9)
    poor = [s for s in range(3) if best - held[s] >= 0.1 * abs(best)]
    assert poor  # the study has something to close
    closure = min((gains[s] - held[s]) / (best - held[s]) for s in poor)
    assert m.worst_closure[i, 1, 0] == pytest.approx(closure, rel=1e-9)
    flown = fly_climb(dataclasses.replace(base, CL0=1.0))
    at_limit = (flown.x[:, 7] <= 0.0) | (flown.x[:, 7] >= 1.5)
    assert m.limit_share[i, 1, 0] == pytest.approx(at_limit.mean(), abs=1e-12)
    ratio = min(gains) / max(gains) if max(gains) > 0 else -math.inf
    assert m.ratio[i, 1, 0] == pytest.approx(ratio, rel=1e-9)


def test_the_bias_probe_flies_the_sensors_own_bias() -> None:
    """The probe's climbs (a batch engine, J offset per climb) are the climbs flown alone with
    the sensor's bias fault set to +- the climb's J range (the sensor's own code)."""
    axes = {'omega_radps': _axis('omega_radps', (6.0,)), 'a1': _axis('a1', (2.0,)),
            'a2': _axis('a2', (0.5,))}
    study = run(axes, climbs=[('WAN', 10.0)], starts=(0.75, 1.0, 1.5), phases=(45.0,),
                engine='vector', widen=False, overrides={'dt_s': DT_S})
    probe = bias_probe(study, 'edot', np.array([0]), Floors())
    J_range = float(study.figures.J_range['edot'][0])
    assert probe.offsets['+'][0] == pytest.approx(J_range) and J_range > 0.1
    base = fig2_config('WAN', 'edot', 10.0, dt_s=DT_S, omega_radps=6.0, a1=2.0, a2=0.5,
                       dither_phase_deg=45.0)
    for sign in ('+', '-'):
        biased = dataclasses.replace(base, bias=float(probe.offsets[sign][0]))
        gains = [_gain(dataclasses.replace(biased, CL0=c)) for c in (0.75, 1.5)]
        held = [_gain(dataclasses.replace(base, CL0=c, a1=0.0, a2=0.0)) for c in (0.75, 1.5)]
        best = float(study.figures.best_J[0])
        closure = min((g - h) / (best - h) for g, h in zip(gains, held, strict=True))
        assert probe.worst_closure[sign][0, 0, 0] == pytest.approx(closure, rel=1e-6)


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


def test_the_command_counts_what_its_csv_holds(tmp_path: Path) -> None:
    """The quick grid at two phases with the floors loosened so that some tunings pass at a
    phase: the printed counts per phase and at every phase are the CSV's own, and the grid's
    size is the axes' product."""
    out = tmp_path / 'seek'
    loose = ['--adaptation-floor', '-5', '--closure-floor', '-5', '--feedback-closure-floor',
             '-5', '--sign-test', 'false', '--limit-share-max', '1']
    result = subprocess.run(
        [sys.executable, '-m', 'soaring_sim.studies.seeking.command', '--quick', '--out',
         str(out), '--set', f'dt_s={DT_S}', '--no-optimum', '--no-widen', '--phases', '0',
         '180', *loose], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    report = json.loads((out / 'seeking.json').read_text())
    size = math.prod(len(v) for v in report['axes'].values())
    with (out / 'seeking_tunings.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2 * 2 * size  # both objectives at both phases
    for objective, J in (('edot', 'J_edot'), ('wdot', 'J_Wdot')):
        mine = [r for r in rows if r['objective'] == objective]
        per_phase = {p: sum(int(r['seeks_at_phase']) for r in mine if r['phase_deg'] == p)
                     for p in ('0', '180')}
        line = next(ln for ln in result.stdout.splitlines() if ln.startswith(f'{J}: '))
        assert f'0 deg {per_phase["0"]}, 180 deg {per_phase["180"]};' in line
        seeking = count_seeking_in_csv(out / 'seeking_tunings.csv', objective)
        assert re.search(rf'and with J offset by its range {seeking} ', line), line
        assert report['answers'][objective]['seeking'] == seeking
    assert any(int(r['seeks_at_phase']) for r in rows)  # the loosened floors let some pass


@pytest.mark.parametrize('argv, named', [
    (['--set', 'a1=1'], 'a1'),
    (['--set', 'CL0=0.5'], 'CL0'),
    (['--set', 'dither_phase_deg=90'], 'dither_phase_deg'),
    (['--set', 'dt_s=-1'], 'dt_s'),
    (['--adaptation-floor', '2'], 'adaptation_floor'),
    (['--dither-swing-max', 'nan'], 'dither_swing_max'),
    (['--phases', '400'], '--phases'),
    (['--phases', 'inf'], '--phases'),
])
def test_the_command_refuses_bad_input_in_one_line(argv: list[str], named: str,
                                                   tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.studies.seeking.command',
                             '--out', str(tmp_path / 'o'), *argv], capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], result.stderr
