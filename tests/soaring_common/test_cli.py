"""Every command refuses a bad option the same way: one line on stderr, exit code 2 (the code
docs/commands.md documents for bad input), no usage block."""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import FIXTURES

DOCUMENTED_BAD_INPUT = 2
"""docs/commands.md's exit code for a refusal (written here, not taken from the code under test)."""
TALKER = str(FIXTURES / 'rosbag2' / 'talker')

COMMANDS = [
    # (command as it names itself, module whose main() it runs, a bad command line)
    ('soaring demo', 'soaring_sim.graph.command', ['--phi-deg', 'abc']),
    ('soaring fig2', 'soaring_sim.studies.fig2.command', ['--phi-deg', 'abc']),
    ('soaring fig2g', 'soaring_sim.optimal.command', ['--intervals', 'abc']),
    ('soaring calibrate', 'soaring_sim.studies.calibration.command', ['--no-such-option']),
    ('soaring robustness', 'soaring_sim.studies.robustness.command', ['--seeds', 'x']),
    ('soaring sweep', 'soaring_sim.sweep.command', ['--no-such-option']),
    ('soaring bag', 'soaring_sim.bags.command', ['frobnicate']),
    ('soaring bag play', 'soaring_sim.bags.command', ['play', TALKER, '--rate', 'abc']),
    ('soaring bag info', 'soaring_sim.bags.command', ['info']),
    ('soaring bag recover', 'soaring_sim.bags.command', ['recover']),
    ('soaring bag esc-loop', 'soaring_sim.bags.command', ['esc-loop', TALKER, '--rate', 'x']),
    ('soaring bag play (module)', 'soaring_sim.bags.play', [TALKER, '--rate', 'x']),
    ('soaring run_table', 'bio_compare.run_table', ['--format', 'xml', 'some_bag']),
    ('soaring compare', 'bio_compare.compare_cli', ['bag', '--style', 'foo', '--field', 'f.csv']),
    ('soaring bench_graph', 'soaring_sim.bench.graph', ['--repeats', 'x']),
    ('soaring bench_optimal', 'soaring_sim.bench.optimal', ['--repeats', 'x']),
    ('soaring bench_realtime', 'soaring_sim.bench.realtime', ['--rate-hz', 'x']),
    ('soaring bench_sweep', 'soaring_sim.bench.sweep', ['--climbs', 'x']),
]


@pytest.mark.parametrize('command, module, argv', COMMANDS, ids=[c[0] for c in COMMANDS])
def test_a_bad_option_is_refused_in_one_line_with_exit_2(
        command: str, module: str, argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    main = importlib.import_module(module).main
    with pytest.raises(SystemExit) as refused:
        main(argv)
    assert refused.value.code == DOCUMENTED_BAD_INPUT
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and out == '', err
    assert lines[0].startswith(f"{command.split(' (')[0]}: "), lines[0]
    assert 'usage:' not in err


@pytest.mark.parametrize('argv', [
    ['-m', 'soaring_sim.studies.fig2.command', '--phi-deg', 'abc'],
    ['-m', 'bio_compare.compare_cli', 'bag', '--style', 'foo', '--field', 'f.csv'],
    ['-m', 'soaring_sim.bags.command', 'play', TALKER, '--rate', 'abc'],
], ids=['fig2', 'compare', 'soaring bag play'])
def test_the_installed_commands_refuse_in_one_line_too(argv: list[str]) -> None:
    result = subprocess.run([sys.executable, *argv], capture_output=True, text=True, timeout=60)
    assert result.returncode == DOCUMENTED_BAD_INPUT
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr


EXIT_BROKEN_PIPE = 141
"""docs/commands.md's exit code when the reader of standard output has left (128 + SIGPIPE)."""


@pytest.mark.parametrize('argv', [
    ['-m', 'soaring_sim.bags.command', 'info', TALKER],
    ['-m', 'soaring_sim.bags.command', 'recover', TALKER, '--out', '{tmp}/recovered'],
    ['-m', 'bio_compare.run_table', str(FIXTURES / 'soaring' / 'split_run')],
    ['-m', 'soaring_sim.command', '--help'],
    ['-m', 'soaring_sim.command', '--version'],
], ids=['soaring bag info', 'soaring bag recover', 'run_table', 'soaring --help',
        'soaring --version'])
def test_a_reader_that_has_left_ends_the_command_quietly(argv: list[str],
                                                          tmp_path: Path) -> None:
    """``CMD | head -1`` with the reader already gone: exit 141 and nothing on stderr (no
    BrokenPipeError traceback); OneLineParser sets this up for every command. (``--help`` is
    quiet already: argparse ignores a failed write of its help, exit 0.)"""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        result = subprocess.run([sys.executable, *(a.format(tmp=tmp_path) for a in argv)],
                                stdout=write_end, stderr=subprocess.PIPE, text=True,
                                timeout=60, env=os.environ | {'PYTHONUNBUFFERED': '1'})
    finally:
        os.close(write_end)
    assert result.returncode == EXIT_BROKEN_PIPE and result.stderr == '', result.stderr


def test_a_set_of_what_an_option_sets_is_refused_naming_both() -> None:
    from soaring_common.cli import refuse_set_of_options

    refuse_set_of_options({'VW_ref_mps': 8}, {'phi_deg': '--phi-deg'})  # no overlap: taken
    with pytest.raises(ValueError) as refused:
        refuse_set_of_options({'VW_ref_mps': 8, 'phi_deg': 20}, {'phi_deg': '--phi-deg'})
    assert str(refused.value) == ('phi_deg is set by --phi-deg here: give it there, not with '
                                  '--set phi_deg=20')
