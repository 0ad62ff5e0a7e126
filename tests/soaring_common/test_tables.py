"""The shared table writers: Markdown with floats to 4 significant figures, CSV with a header."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from soaring_common.tables import markdown_table, write_csv, write_csv_and_markdown

ROWS = [{'name': 'WAN', 'x': 1.234567, 'n': 3, 'y': np.float64(2.0e-5)},
        {'name': 'BBA', 'x': 10.0, 'n': 4, 'y': np.float64(123456.0)}]


def test_markdown_formats_floats_to_4_significant_figures() -> None:
    assert markdown_table(ROWS, ('name', 'x', 'n', 'y')) == (
        '| name | x | n | y |\n|---|---|---|---|\n'
        '| WAN | 1.235 | 3 | 2e-05 |\n| BBA | 10 | 4 | 1.235e+05 |\n')


def test_markdown_header_can_rename_the_columns() -> None:
    assert markdown_table(ROWS[:1], ('name', 'x'), ['species', 'x']) == (
        '| species | x |\n|---|---|\n| WAN | 1.235 |\n')


def test_csv_and_markdown(tmp_path: Path) -> None:
    write_csv_and_markdown(ROWS, ('name', 'n'), tmp_path / 't.csv', tmp_path / 't.md',
                           extrasaction='ignore')
    assert (tmp_path / 't.csv').read_bytes() == b'name,n\r\nWAN,3\r\nBBA,4\r\n'
    assert (tmp_path / 't.md').read_text() == markdown_table(ROWS, ('name', 'n'))
    with pytest.raises(ValueError):
        write_csv(ROWS, tmp_path / 'u.csv', ('name',))
