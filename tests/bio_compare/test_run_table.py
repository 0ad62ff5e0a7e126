"""run_table: one summary row per run bag."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'soaring_sim'))
from bag_factory import write_run_bag  # noqa: E402
from bio_compare.run_table import main, run_row  # noqa: E402
from soaring_sim.core.config import ClimbConfig  # noqa: E402


def test_row_matches_the_flown_climb(tmp_path: Path) -> None:
    trajectory = write_run_bag(tmp_path / 'bag', ClimbConfig(species='GHA', phi_deg=20.0))
    row = run_row(tmp_path / 'bag')
    energy = trajectory.column('E')
    assert (row['species'], row['phi_deg']) == ('GHA', 20.0)
    assert row['delta_E_J'] == pytest.approx(energy[-1] - energy[0], rel=1e-12)
    assert row['steps'] == len(trajectory.t_s) - 1


def test_cli_prints_csv_and_refuses_a_missing_bag(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    write_run_bag(tmp_path / 'bag', ClimbConfig())
    assert main([str(tmp_path / 'bag'), '--format', 'csv']) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith('bag,species,objective') and len(lines) == 2
    assert main([str(tmp_path / 'nope')]) == 2
    assert 'no such bag' in capsys.readouterr().err
