"""Field samples the user brings, as a CSV of derived columns (Movebank tracks: the
``movebank`` package; published lines: ``reference_lines``).

Samples CSV: one row per observation, a header of ``name [unit]`` columns (unit optional, then
m/s). Known names: ``V_a`` airspeed, ``V_g`` ground speed, ``V_wf`` wind in the direction of
flight (tailwind positive), ``VW_ref`` reference wind speed, ``species`` (text, optional).
Speed units: m/s, km/h, kn, mph. Which names are required depends on the comparison
(``REQUIRED``).
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

SPEED_UNITS_MPS = {'m/s': 1.0, 'km/h': 1.0 / 3.6, 'kn': 0.514444, 'mph': 0.44704}
NUMERIC = ('V_a', 'V_g', 'V_wf', 'VW_ref')
TEXT = ('species',)
REQUIRED = {'richardson': ('V_a', 'V_g', 'V_wf', 'VW_ref'),
            'pennycuick': ('species', 'V_a', 'V_g')}
_HEADER = re.compile(r'^\s*(?P<name>[A-Za-z_]+)\s*(?:\[(?P<unit>[^\]]*)\])?\s*$')


class FieldDataError(ValueError):
    """Field data that cannot be used; the message is one line naming the column or key."""


@dataclass(frozen=True, kw_only=True)
class FieldSamples:
    """Observations in SI units: numeric columns by name, and ``species`` when given."""

    columns: dict[str, np.ndarray]
    source: str

    def __len__(self) -> int:
        return len(next(iter(self.columns.values())))


def read_samples(path: Path, comparison: str) -> FieldSamples:
    """Read and check a samples CSV for ``comparison`` ('richardson' or 'pennycuick')."""
    path = Path(path)
    if not path.is_file():
        raise FieldDataError(f'no such field data file: {path}')
    try:
        with path.open(newline='') as handle:
            reader = csv.reader(handle)
            header = next(reader, None)
            rows = [row for row in reader if any(cell.strip() for cell in row)]
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise FieldDataError(f'cannot read {path}: {exc}') from None
    if not header:
        raise FieldDataError(f'{path} is empty (no header)')
    names, scales = _parse_header(header, path)
    missing = [n for n in REQUIRED[comparison] if n not in names]
    if missing:
        raise FieldDataError(f'{path}: missing column {missing[0]!r} (needed for {comparison}: '
                             f'{", ".join(REQUIRED[comparison])})')
    if not rows:
        raise FieldDataError(f'{path} has no data rows')
    columns: dict[str, np.ndarray] = {}
    for index, name in enumerate(names):
        cells = [row[index].strip() if index < len(row) else '' for row in rows]
        if name in TEXT:
            columns[name] = np.array(cells, dtype=object)
            continue
        values = []
        for line_no, cell in enumerate(cells, start=2):
            try:
                value = float(cell)
            except ValueError:
                raise FieldDataError(f'{path} line {line_no}: column {name!r} holds {cell!r}, '
                                     'not a number') from None
            if not math.isfinite(value):
                raise FieldDataError(f'{path} line {line_no}: column {name!r} is not finite')
            values.append(value * scales[name])
        columns[name] = np.array(values)
    return FieldSamples(columns=columns, source=str(path))


def _parse_header(header: list[str], path: Path) -> tuple[list[str], dict[str, float]]:
    names, scales = [], {}
    for cell in header:
        match = _HEADER.match(cell)
        name = match.group('name') if match else cell.strip()
        if not match or name not in NUMERIC + TEXT:
            raise FieldDataError(f'{path}: unknown column {cell.strip()!r} (known: '
                                 f'{", ".join(NUMERIC + TEXT)}, with an optional [unit])')
        unit = (match.group('unit') or 'm/s').strip()
        if name in NUMERIC:
            if unit not in SPEED_UNITS_MPS:
                raise FieldDataError(f'{path}: column {name!r} has unit {unit!r} (known: '
                                     f'{", ".join(SPEED_UNITS_MPS)})')
            scales[name] = SPEED_UNITS_MPS[unit]
        names.append(name)
    return names, scales
