"""The project's tables: one Markdown writer and one CSV writer, so every study's table reads the
same (floats to 4 significant figures). Nothing here imports ROS: the offline analysis
(bio_compare) writes its tables with it on a machine without ROS wheels."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO


def cell(value: Any) -> str:
    """One Markdown cell: a float to 4 significant figures, anything else as ``str``."""
    return f'{value:.4g}' if isinstance(value, float) else str(value)


def markdown_table(rows: Sequence[dict[str, Any]], columns: Sequence[str],
                   header: Sequence[str] | None = None) -> str:
    """A GitHub-style Markdown table of ``rows`` (the ``columns`` of each, floats to 4
    significant figures); ``header`` names the columns when it is not ``columns`` itself."""
    names = list(columns if header is None else header)
    lines = ['| ' + ' | '.join(names) + ' |', '|' + '---|' * len(names)]
    lines += ['| ' + ' | '.join(cell(row[c]) for c in columns) + ' |' for row in rows]
    return '\n'.join(lines) + '\n'


def write_csv_rows(rows: Sequence[dict[str, Any]], stream: TextIO, columns: Sequence[str], *,
                   extrasaction: str = 'raise') -> None:
    """``rows`` as CSV with a header of ``columns`` on ``stream``; keys outside ``columns``
    raise (``extrasaction='raise'``) or are left out (``'ignore'``), as ``csv.DictWriter``."""
    writer = csv.DictWriter(stream, fieldnames=list(columns), extrasaction=extrasaction)
    writer.writeheader()
    writer.writerows(rows)


def write_csv(rows: Sequence[dict[str, Any]], path: Path, columns: Sequence[str], *,
              extrasaction: str = 'raise') -> Path:
    """``rows`` as a CSV file at ``path`` with a header of ``columns``; returns ``path``."""
    with path.open('w', newline='') as handle:
        write_csv_rows(rows, handle, columns, extrasaction=extrasaction)
    return path


def write_csv_and_markdown(rows: Sequence[dict[str, Any]], columns: Sequence[str],
                           csv_path: Path, md_path: Path, *,
                           extrasaction: str = 'raise') -> None:
    """``rows`` as CSV at ``csv_path`` and as a Markdown table at ``md_path``."""
    write_csv(rows, csv_path, columns, extrasaction=extrasaction)
    md_path.write_text(markdown_table(rows, columns))
