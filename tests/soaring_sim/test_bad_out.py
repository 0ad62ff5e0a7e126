"""No verb prints a traceback for a bad output folder: each refuses it in one line,
``'<prog>: cannot use --out PATH: REASON'``, exit 2, before any work (the wording is
soaring_common.outputs'; the reasons typed here are the OS's). Every verb whose help offers
``--out`` (or bench_sweep's ``--keep``) is run, in this process (each refuses at once)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from conftest import FIXTURES
from soaring_sim.command import VERBS
from soaring_sim.command import main as soaring_main

RUN_BAG = FIXTURES / 'soaring' / 'split_run'
VERB_ARGS: dict[str, list[str]] = {
    'demo': ['demo'],
    'demo --in-process': ['demo', '--in-process'],
    'fig2': ['fig2', '--species', 'WAN'],
    'fig2g': ['fig2g'],
    'calibrate': ['calibrate', '--quick'],
    'seeking': ['seeking', '--quick'],
    'robustness': ['robustness', '--fault', 'bias', '--values', '0', '--in-process'],
    'robustness (graph)': ['robustness', '--fault', 'bias', '--values', '0'],
    'sweep': ['sweep', 'configs/richardson.yaml', '--sample', '1', '--no-dask'],
    'compare': ['compare', 'SWEEP_BAG', '--reference-dataset', 'J_Wdot'],
    'compare_vehicles': ['compare_vehicles'],
    'bag recover': ['bag', 'recover', str(RUN_BAG)],
    'bag esc-loop': ['bag', 'esc-loop', str(RUN_BAG)],
    'bench_realtime': ['bench_realtime'],
    'bench_sweep --keep': ['bench_sweep', '--no-cold-compile'],
    'soar': ['soar', '--in-process', '--set', 't_max_s=1'],
    'least_wind': ['least_wind', '--quick'],
    'cycle_esc': ['cycle_esc', '--quick'],
    'report': ['report', '--quick'],
}
"""How each verb is run, short of its output folder (appended as --out, or --keep)."""


def _verb_of(case: str) -> str:
    return VERB_ARGS[case][0]


def _run(argv: list[str], capsys: pytest.CaptureFixture[str],
         monkeypatch: pytest.MonkeyPatch) -> tuple[int, str]:
    monkeypatch.setattr(sys, 'argv', list(sys.argv))  # the dispatcher renames the program
    try:
        code = soaring_main(argv)
    except SystemExit as ended:  # argparse's refusals
        code = ended.code
    return code, capsys.readouterr().err


def _helps(verb: str, capsys, monkeypatch) -> list[str]:
    """The help texts of ``verb`` (each sub-verb's for ``bag``)."""
    subs = [['recover'], ['esc-loop'], ['info'], ['play']] if verb == 'bag' else [[]]
    texts = []
    monkeypatch.setattr(sys, 'argv', list(sys.argv))
    for sub in subs:
        with pytest.raises(SystemExit):
            soaring_main([verb, *sub, '--help'])
        texts.append(capsys.readouterr().out)
    return texts


def test_every_verb_with_an_output_folder_is_run_here(capsys, monkeypatch) -> None:
    """The cases cover every verb whose help offers --out (or --keep), and only those."""
    offering = {verb for verb in VERBS
                if any('--out' in text or '--keep' in text
                       for text in _helps(verb, capsys, monkeypatch))}
    assert offering == {_verb_of(case) for case in VERB_ARGS}


def _option(case: str) -> str:
    return '--keep' if case.endswith('--keep') else '--out'


def _prog(case: str) -> str:
    """The program name a case's refusal starts with ('soaring bag recover', 'soaring fig2')."""
    argv = VERB_ARGS[case]
    return 'soaring ' + ' '.join(argv[:2] if argv[0] == 'bag' else argv[:1])


def _refusal(case: str, out: Path, request: pytest.FixtureRequest, capsys,
             monkeypatch) -> tuple[int, str]:
    """The exit code and stderr of ``case`` run with ``out`` as its output folder (the
    session's small sweep bag flown only for the case that reads one)."""
    argv = VERB_ARGS[case]
    if 'SWEEP_BAG' in argv:
        bag = str(request.getfixturevalue('sweep_bag'))
        argv = [bag if arg == 'SWEEP_BAG' else arg for arg in argv]
    return _run([*argv, _option(case), str(out)], capsys, monkeypatch)


@pytest.mark.parametrize('case', sorted(VERB_ARGS))
def test_an_existing_file_as_out_is_refused_in_one_line(case: str, tmp_path: Path, capsys,
                                                         monkeypatch, request) -> None:
    taken = tmp_path / 'taken'
    taken.write_text('a file, not a folder\n')
    code, err = _refusal(case, taken, request, capsys, monkeypatch)
    if case == 'bag recover':  # its --out is the new bag itself
        reason = f'{taken} already exists; choose another --out'
    else:
        reason = f'cannot use {_option(case)} {taken}: {taken} is a file, not a folder'
    assert (code, err) == (2, f'{_prog(case)}: {reason}\n')
    assert taken.read_text() == 'a file, not a folder\n'


@pytest.mark.parametrize('case', sorted(VERB_ARGS))
def test_a_folder_that_cannot_be_made_is_refused_in_one_line(case: str, capsys, monkeypatch,
                                                             request) -> None:
    out = Path('/proc/forbidden')
    code, err = _refusal(case, out, request, capsys, monkeypatch)
    assert (code, err) == (
        2, f'{_prog(case)}: cannot use {_option(case)} {out}: No such file or directory\n')
