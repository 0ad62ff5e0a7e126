"""The settings schema: each value is taken or refused as the declaration says (values worked
out by hand here), and the docs' words for a range."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from soaring_common.settings import Setting, check_mapping, markdown_table

PROBABILITY = Setting(name='p', kind=float, default=0.0, low=0.0, high=1.0, high_open=True,
                      doc='a probability')
STEPS = Setting(name='steps', kind=int, default=0, low=0, doc='a count', unit='steps')
MODE = Setting(name='mode', kind=str, default='a', choices=('a', 'b'), doc='a choice')
FLAG = Setting(name='flag', kind=bool, default=True, doc='a switch')
LIMIT = Setting(name='limit', kind=float, default=None, nullable=True, doc='a bound or none')


@pytest.mark.parametrize(('setting', 'given', 'taken'), [
    (PROBABILITY, 0.0, 0.0), (PROBABILITY, 0.999, 0.999), (PROBABILITY, '0.5', 0.5),
    (PROBABILITY, 0, 0.0), (PROBABILITY, '1e-3', 0.001), (PROBABILITY, np.float32(0.25), 0.25),
    (STEPS, 3, 3), (STEPS, '7', 7), (STEPS, np.int64(2), 2),
    (MODE, 'b', 'b'), (FLAG, 'false', False), (FLAG, True, True), (LIMIT, None, None),
    (LIMIT, 3, 3.0),
])
def test_a_good_value_is_taken_in_the_declared_type(setting: Setting, given: object,
                                                    taken: object) -> None:
    value = setting.check(given)
    assert value == taken and type(value) is type(taken)


@pytest.mark.parametrize(('setting', 'given', 'message'), [
    (PROBABILITY, 1.0, 'p must lie in [0, 1), got 1.0'),
    (PROBABILITY, -0.1, 'p must lie in [0, 1), got -0.1'),
    (PROBABILITY, math.nan, 'p must be finite, got nan'),
    (PROBABILITY, math.inf, 'p must be finite, got inf'),
    (PROBABILITY, True, 'p must be a number, got True'),
    (PROBABILITY, 'half', "p must be a number, got 'half'"),
    (PROBABILITY, None, 'p must be a number, got None'),
    (STEPS, 1.5, 'steps must be an integer >= 0, got 1.5'),
    (STEPS, -1, 'steps must be an integer >= 0, got -1'),
    (MODE, 'c', "unknown mode 'c' (known: a, b)"),
    (FLAG, 1, 'flag must be true or false, got 1'),
])
def test_a_bad_value_is_refused_in_one_line_naming_it(setting: Setting, given: object,
                                                      message: str) -> None:
    with pytest.raises(ValueError) as refused:
        setting.check(given)
    assert str(refused.value) == message


def test_a_declaration_whose_default_breaks_its_range_is_refused() -> None:
    with pytest.raises(ValueError, match='must be > 0'):
        Setting(name='dt', kind=float, default=0.0, low=0.0, low_open=True, doc='a step')


def test_unknown_names_are_refused_by_name() -> None:
    with pytest.raises(ValueError, match='^unknown setting\\(s\\): nope, zzz$'):
        check_mapping({'p': PROBABILITY}, {'p': 0.1, 'zzz': 1, 'nope': 2})
    assert check_mapping({'p': PROBABILITY}, {'p': '0.25'}) == {'p': 0.25}


def test_an_unknown_name_close_to_a_known_one_gets_a_suggestion() -> None:
    known = {'p': PROBABILITY, 'steps': STEPS, 'mode': MODE}
    with pytest.raises(ValueError, match=r'^unknown setting\(s\): nope, step \(did you mean '
                                         r'steps\?\), zzz$'):
        check_mapping(known, {'step': 1, 'zzz': 1, 'nope': 2})


GRAPH = [sys.executable, '-m', 'soaring_sim.graph.command']


@pytest.mark.parametrize('how', ['--set', '--params-file'])
def test_a_misspelt_setting_is_refused_with_did_you_mean(how: str, tmp_path: Path) -> None:
    """soaring demo refuses before any node starts; the fig2, robustness, sweep, ... settings
    are checked by the same check_mapping."""
    params = tmp_path / 'params.yaml'
    params.write_text('a_1: 0.3\n')
    argv = ['--set', 'a_1=0.3'] if how == '--set' else ['--params-file', str(params)]
    result = subprocess.run([*GRAPH, *argv, '--out', str(tmp_path / 'run')],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        'soaring demo: unknown setting(s): a_1 (did you mean a1?)'], result.stderr
    assert not (tmp_path / 'run').exists()


def test_the_table_has_one_row_per_setting_in_the_readme_words() -> None:
    lines = markdown_table([PROBABILITY, STEPS, LIMIT]).splitlines()
    assert lines[2] == '| `p` | - | `0` | in [0, 1) | a probability |'
    assert lines[3] == '| `steps` | steps | `0` | >= 0 | a count |'
    assert lines[4] == '| `limit` | - | none | a number | a bound or none |'
