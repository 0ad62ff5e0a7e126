"""run_table: one summary row per run bag."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader

from bag_factory import write_run_bag
from bio_compare.run_table import main, run_row
from soaring_sim.core.config import ClimbConfig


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
    assert lines[0].startswith('bag,vehicle,species,objective,phi_deg,end_reason,interrupted')
    assert len(lines) == 2 and ',climb_end,False,' in lines[1]
    assert main([str(tmp_path / 'nope')]) == 2
    assert 'no such bag' in capsys.readouterr().err


SPLIT_RUN = Path(__file__).resolve().parents[1] / 'fixtures' / 'soaring' / 'split_run'
RUN_TABLE = [sys.executable, '-m', 'bio_compare.run_table']
INFO = [sys.executable, '-m', 'soaring_sim.bags.command', 'info']


def _damaged(tmp_path: Path, *, metadata: bool, truncated: bool) -> Path:
    """The split run fixture without its metadata.yaml (a recorder killed before it closed the
    bag) and/or with its last file cut inside its last chunk."""
    bag = tmp_path / 'bag'
    shutil.copytree(SPLIT_RUN, bag)
    if not metadata:
        (bag / 'metadata.yaml').unlink()
    if truncated:
        last = bag / 'split_run_3.mcap'
        with last.open('rb') as handle:
            chunk = make_reader(handle).get_summary().chunk_indexes[-1]
        with last.open('r+b') as handle:
            handle.truncate(chunk.chunk_start_offset + chunk.chunk_length // 2)
    return bag


def _refusal(argv: list[str]) -> str:
    """The one line of stderr of a command refused with exit code 2."""
    result = subprocess.run(argv, capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    return lines[0]


@pytest.mark.parametrize('metadata, truncated, problem', [
    (False, False, 'has no metadata.yaml'),
    (True, True, 'split_run_3.mcap: truncated'),
    (False, True, 'split_run_3.mcap: truncated'),
], ids=['no-metadata', 'truncated', 'killed-recorder'])
def test_a_bag_rosbags_cannot_open_is_named_with_the_recover_hint(
        tmp_path: Path, metadata: bool, truncated: bool, problem: str) -> None:
    bag = _damaged(tmp_path, metadata=metadata, truncated=truncated)
    line = _refusal([*RUN_TABLE, str(bag)])
    assert line.startswith('soaring run_table: ') and problem in line, line
    assert line.endswith(f'try `soaring bag recover {bag}`'), line
    assert 'File end magic' not in line and 'Expected metadata' not in line
    if truncated:  # soaring bag info words it the same way
        info = _refusal([*INFO, str(bag)]).removeprefix('soaring bag info: ')
        assert info.startswith(line.removeprefix('soaring run_table: ')), info


def test_a_folder_without_a_bag_is_named_as_soaring_bag_names_it(tmp_path: Path) -> None:
    (tmp_path / 'notes').mkdir()
    line = _refusal([*RUN_TABLE, str(tmp_path / 'notes')])
    assert line == _refusal([*INFO, str(tmp_path / 'notes')]).replace('soaring bag info',
                                                                      'soaring run_table')
    assert 'holds no .mcap file' in line
