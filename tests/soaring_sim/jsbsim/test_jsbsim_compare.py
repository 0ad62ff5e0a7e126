"""compare_vehicles: both vehicles flown three ways on the default climb (the ESC, its dither
alone, constant C_L), the table's part, share and gain columns against climbs flown by hand
with the gains set by hand, the three-way lines, the figure, and one-line refusals."""

from __future__ import annotations

import csv
import dataclasses
import re
from pathlib import Path

import pytest

from figure_checks import check_figure
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.loop import Trajectory
from soaring_sim.jsbsim.climb_setup import climb_setup
from soaring_sim.jsbsim.command import main
from soaring_sim.vehicles import fly_climb

VEHICLES = ('point_mass', 'jsbsim:minisgs')
HAND_GAINS = {'ESC': {}, 'dither alone': {'a1': 0.0}, 'constant C_L': {'a1': 0.0, 'a2': 0.0}}
"""Each part's gains, set by hand."""


def _gain(trajectory: Trajectory) -> float:
    E = trajectory.column('E')
    return float(E[-1] - E[0])


def _default_climb(vehicle: str) -> ClimbConfig:
    return config_from_mapping(climb_setup('jsbsim:minisgs') | {'vehicle': vehicle})


@pytest.fixture(scope='module')
def by_hand() -> dict[tuple[str, str], Trajectory]:
    """(vehicle, part) -> the default climb flown with that part's gains set by hand."""
    return {(vehicle, part): fly_climb(dataclasses.replace(_default_climb(vehicle), **gains))
            for vehicle in VEHICLES for part, gains in HAND_GAINS.items()}


def test_each_vehicle_is_flown_three_ways(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                          by_hand: dict[tuple[str, str], Trajectory],
                                          kept_figures: list) -> None:
    assert main(['--out', str(tmp_path)]) == 0
    with (tmp_path / 'comparison.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert [(r['vehicle'], r['part']) for r in rows] == [
        (v, p) for v in VEHICLES for p in HAND_GAINS]
    out = capsys.readouterr().out
    for vehicle in VEHICLES:
        gains = {part: _gain(by_hand[(vehicle, part)]) for part in HAND_GAINS}
        mine = {r['part']: r for r in rows if r['vehicle'] == vehicle}
        for part, gain in gains.items():
            assert float(mine[part]['delta_E_J']) == gain
            assert mine[part]['end_reason'] == by_hand[(vehicle, part)].end_reason
            assert float(mine[part]['gain_over_constant_J']) == pytest.approx(
                gain - gains['constant C_L'], rel=1e-12, abs=1e-12)
        esc, dither, constant = gains.values()
        share = (esc - dither) / abs(dither)
        assert float(mine['ESC']['feedback_share']) == pytest.approx(share, rel=1e-12)
        assert mine['dither alone']['feedback_share'] == mine['constant C_L'][
            'feedback_share'] == ''
        # constant C_L: the target (and, for the point mass, C_L itself) stays at C_L0
        assert float(mine['constant C_L']['CL_target_min']) == float(
            mine['constant C_L']['CL_target_max']) == 0.3
        assert float(mine['ESC']['CL_target_max']) > 0.5
        line = (f'{vehicle}: ESC {esc:.1f} J, dither alone {dither:.1f} J, constant C_L '
                f'{constant:.1f} J, feedback share {100 * share:+.1f}%, gain over constant C_L '
                f'{esc - constant:+.1f} J')
        assert line in out.splitlines()
        assert line in (tmp_path / 'comparison.md').read_text()
    assert (tmp_path / 'comparison.png').stat().st_size > 20_000
    _check_comparison_figure(kept_figures, by_hand)


ABLATION_STYLES = {'ESC': '-', 'dither alone': ':', 'constant C_L': '--'}
"""The line style of each part in every figure of the project (typed here)."""


def _check_comparison_figure(kept_figures: list,
                             by_hand: dict[tuple[str, str], Trajectory]) -> None:
    """comparison.png: on its canvas, nothing outside its axes unmarked, the ablation's one
    line style, what the feedback adds over the dither alone said in J (the curves alone hide
    it), and JSBSim's lift curve over every angle of attack the ESC climb flew."""
    (figure,) = kept_figures
    check_figure(figure)
    energy, lift = figure.axes[0], figure.axes[-1]
    for line in energy.get_lines():
        vehicle, _, part = line.get_label().partition(' ')
        assert line.get_linestyle() == ABLATION_STYLES[part.split(':')[0]], line.get_label()
    for vehicle in VEHICLES:
        adds = _gain(by_hand[(vehicle, 'ESC')]) - _gain(by_hand[(vehicle, 'dither alone')])
        assert f'{vehicle} {adds:+.1f} J' in energy.get_title()
    assert 'lift curve' in figure.texts[0].get_text()
    curve = next(line for line in lift.get_lines() if line.get_label() == 'JSBSim lift curve')
    flown = next(line for line in lift.get_lines() if line.get_label().endswith('ESC climb'))
    assert min(curve.get_xdata()) <= min(flown.get_xdata())


def test_the_inner_loop_holds_the_target_at_CL0_with_constant_CL(
        by_hand: dict[tuple[str, str], Trajectory]) -> None:
    """With a1 = a2 = 0 the JSBSim aircraft's C_L target never moves from C_L0 = 0.3, and its
    elevator loop keeps the wing's C_L near it."""
    inner = by_hand[('jsbsim:minisgs', 'constant C_L')].inner_loop
    assert (inner['C_L_target'] == 0.3).all()
    assert abs(inner['C_L_flown'][len(inner['C_L_flown']) // 4:] - 0.3).max() < 0.1


@pytest.mark.parametrize(('argv', 'reason'), [
    (['--set', 'a1=-1'], r'a1 must be'),
    (['--set', 'nonsense'], r'KEY=VALUE'),
    (['--vehicle', 'jsbsim:nope'], r"invalid choice: 'jsbsim:nope'"),
])
def test_bad_input_is_refused_in_one_line(argv: list[str], reason: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    try:
        code = main([*argv, '--out', str(tmp_path / 'never')])
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    assert code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('soaring compare_vehicles: '), lines
    assert re.search(reason, lines[0]), lines[0]
    assert not (tmp_path / 'never').exists()


def test_the_figure_keeps_each_vehicle_one_colour_and_the_targets_on_top(
        tmp_path: Path, kept_figures: list,
        by_hand: dict[tuple[str, str], Trajectory]) -> None:
    """C_L: each target dashed above every flown curve; alpha and elevator (JSBSim only) in
    the JSBSim colour, told apart by line style; every curve named in its panel's legend."""
    from soaring_sim.core.ablation import PART_LABELS
    from soaring_sim.jsbsim.plot import VEHICLE_COLOURS, plot_comparison
    flights = {v: {part: by_hand[(v, label)] for part, label in PART_LABELS.items()}
               for v in VEHICLES}
    from soaring_sim.core.species import get_airframe
    assert plot_comparison(flights, tmp_path / 'c.png', get_airframe('minisgs'),
                           'minisgs').stat().st_size > 20_000
    (fig,) = kept_figures
    cl_panel, angle_panel = fig.axes[1], fig.axes[2]
    by_label = {line.get_label(): line for line in cl_panel.get_lines()}
    assert set(by_label) == {f'{v} {kind}' for v in VEHICLES for kind in ('flown', 'target')}
    top_flown = max(by_label[f'{v} flown'].get_zorder() for v in VEHICLES)
    for vehicle in VEHICLES:
        target = by_label[f'{vehicle} target']
        assert target.get_zorder() > top_flown and target.get_linestyle() == '--'
    angles = {line.get_label(): line for line in angle_panel.get_lines()}
    assert set(angles) == {'jsbsim:minisgs alpha', 'jsbsim:minisgs elevator'}
    assert {line.get_color() for line in angles.values()} == {VEHICLE_COLOURS[1]}
    assert len({line.get_linestyle() for line in angles.values()}) == 2
    for ax in (cl_panel, angle_panel):
        assert [t.get_text() for t in ax.get_legend().get_texts()] == [
            line.get_label() for line in ax.get_lines()]
