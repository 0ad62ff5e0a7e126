"""``compare_vehicles --species BBA``: the paper's BBA against the point mass of BBA on its
featured climb, each three ways, with the JSBSim bird's modes and C_L tracking printed."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from soaring_sim.jsbsim.command import main


def test_species_flies_the_bird_against_its_own_point_mass(tmp_path: Path,
                                                           capsys: pytest.CaptureFixture) -> None:
    assert main(['--species', 'BBA', '--out', str(tmp_path), '--no-figure']) == 0
    out = capsys.readouterr().out
    with (tmp_path / 'comparison.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert {r['vehicle'] for r in rows} == {'point_mass', 'jsbsim:BBA'}
    assert {r['end_reason'] for r in rows} == {'climb_end'}
    esc = {r['vehicle']: float(r['delta_E_J']) for r in rows if r['part'] == 'ESC'}
    # the same bird, the same polar: the six-degree-of-freedom bird within 10% of the point mass
    assert esc['jsbsim:BBA'] == pytest.approx(esc['point_mass'], rel=0.10)
    bird = [r for r in rows if r['vehicle'] == 'jsbsim:BBA']
    assert all(-20.0 < float(r['elevator_min_deg']) <= float(r['elevator_max_deg']) < 20.0
               for r in bird)  # off the stops
    assert 'BBA trimmed at C_L 0.8, surfaces held: short period: ' in out
    assert "at the ESC's dither 10 rad/s: gain " in out
    assert (tmp_path / 'checks.txt').read_text().count('\n') == 2
