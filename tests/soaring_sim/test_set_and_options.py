"""One precedence for a setting given twice on a command line: a ``--set`` of a setting that
the command's own option sets (which would win without a word) is refused in one line, exit 2,
before any work, by every verb that has such options; a ``--set`` alone, or an option over a
``--params-file``, is taken as documented (docs/commands.md)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from soaring_sim.command import main as soaring_main
from soaring_sim.core.config import config_from_mapping

CASES = [
    (['demo', '--phi-deg', '10', '--set', 'phi_deg=20'], 'phi_deg', '--phi-deg', '20'),
    (['demo', '--species', 'WAN', '--set', 'species=BBA'], 'species', '--species', 'BBA'),
    (['demo', '--objective', 'edot', '--set', 'objective=wdot'], 'objective', '--objective',
     'wdot'),
    (['demo', '--in-process', '--vehicle', 'point_mass', '--set', 'vehicle=jsbsim:WAN'],
     'vehicle', '--vehicle', 'jsbsim:WAN'),
    (['fig2', '--set', 'phi_deg=20'], 'phi_deg', '--phi-deg', '20'),
    (['fig2', '--set', 'species=BBA'], 'species', '--species', 'BBA'),
    (['fig2', '--set', 'objective=wdot'], 'objective', '--objectives', 'wdot'),
    (['fig2g', '--set', 'phi_deg=20'], 'phi_deg', '--phi-deg', '20'),
    (['fig2g', '--set', 'species=BBA'], 'species', '--species', 'BBA'),
    (['compare_vehicles', '--set', 'vehicle=jsbsim:WAN'], 'vehicle', '--vehicle', 'jsbsim:WAN'),
    (['compare_vehicles', '--species', 'BBA', '--set', 'vehicle=jsbsim:WAN'], 'vehicle',
     '--species', 'jsbsim:WAN'),
]


@pytest.mark.parametrize(('argv', 'name', 'option', 'value'), CASES,
                         ids=[' '.join(c[0]) for c in CASES])
def test_a_set_beside_its_option_is_refused(argv: list[str], name: str, option: str,
                                            value: str, tmp_path: Path, capsys,
                                            monkeypatch) -> None:
    monkeypatch.setattr(sys, 'argv', list(sys.argv))  # the dispatcher renames the program
    code = soaring_main([*argv, '--out', str(tmp_path / 'never')])
    assert (code, capsys.readouterr().err) == (
        2, f'soaring {argv[0]}: {name} is set by {option} here: give it there, not with '
           f'--set {name}={value}\n')
    assert not (tmp_path / 'never').exists()


def _demo_config(argv: list[str]):
    from soaring_sim.graph.command import build_parser, settings_from_args

    return config_from_mapping(settings_from_args(build_parser().parse_args(argv)))


def test_a_set_alone_is_flown() -> None:
    config = _demo_config(['--set', 'phi_deg=20', '--set', 'species=BBA'])
    assert (config.phi_deg, config.species) == (20.0, 'BBA')


def test_an_option_wins_over_the_params_file(tmp_path: Path) -> None:
    params = tmp_path / 'params.yaml'
    params.write_text('phi_deg: 20\nspecies: BBA\nVW_ref_mps: 8\n')
    config = _demo_config(['--params-file', str(params), '--phi-deg', '10'])
    assert (config.phi_deg, config.species, config.VW_ref_mps) == (10.0, 'BBA', 8.0)
