"""Published regression lines, as a small YAML file: the reference of the Pennycuick-style
comparison (Fig. 4, Table 4), V_a = slope (V_g - V_a) + intercept per species.

The file is a list of lines, one mapping each (``SCHEMA``)::

    - species: WAN            # the dataset's species code (WAN, BBA, GHA, WAN_b ...)
      slope: -0.25            # of V_a on V_g - V_a, dimensionless
      intercept: 15.6         # m/s
      mean_V_a_mps: 15.2      # optional: the mean airspeed, m/s (for the mean-airspeed error)
      figure: Pennycuick (1982), Fig. 11   # optional: where the line was read from
      source: read by hand from a scan     # optional: how
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml

from soaring_common.settings import with_suggestions
from soaring_sim.core.species import species_name

from .field_data import FieldDataError
from .metrics import Line

SCHEMA = {'species': 'species code of the line (required)',
          'slope': 'slope of V_a on V_g - V_a (required)',
          'intercept': 'intercept in m/s (required)',
          'mean_V_a_mps': 'mean airspeed in m/s (optional)',
          'figure': 'the figure the line was read from (optional)',
          'source': 'how it was read (optional)'}
OLD_SPELLINGS = {'dataset': 'species', 'mean_V_a': 'mean_V_a_mps'}
"""Keys of the first version of the format, still read."""
SCHEMA_TEXT = ('lines YAML: a list of {' + ', '.join(SCHEMA) + '}; species, slope and '
               'intercept required, V_a = slope (V_g - V_a) + intercept')


def read_lines(path: Path) -> tuple[dict[str, Line], dict[str, float]]:
    """The lines by species (each species by its one name, soaring_sim.core.species.
    species_name: a line for WAN is WAN_a's) and the mean airspeeds (m/s) where given;
    FieldDataError in one line naming the item and key of a bad file."""
    path = Path(path)
    if not path.is_file():
        raise FieldDataError(f'no such lines file: {path}')
    try:
        doc: Any = yaml.safe_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise FieldDataError(f'{path} is not YAML: {str(exc).splitlines()[0]}') from None
    if not isinstance(doc, list) or not doc:
        raise FieldDataError(f'{path} must be a non-empty list of lines ({SCHEMA_TEXT})')
    lines: dict[str, Line] = {}
    means: dict[str, float] = {}
    for i, item in enumerate(doc):
        where = f'{path} item {i + 1}'
        if not isinstance(item, dict):
            raise FieldDataError(f'{where}: not a mapping ({SCHEMA_TEXT})')
        item = {OLD_SPELLINGS.get(str(k), str(k)): v for k, v in item.items()}
        unknown = sorted(set(item) - set(SCHEMA))
        if unknown:
            raise FieldDataError(f'{where}: unknown key(s) '
                                 f'{with_suggestions(unknown, SCHEMA, quote=True)}')
        for key in ('species', 'slope', 'intercept'):
            if item.get(key) is None:
                raise FieldDataError(f'{where}: missing key {key!r}')
        given = str(item['species'])
        species = species_name(given)
        if species in lines:
            also = '' if given == species else f' (= {species})'
            raise FieldDataError(f'{where}: a second line for species {given!r}{also}')
        figure = ', '.join(str(item[k]) for k in ('figure', 'source') if item.get(k))
        lines[species] = Line(slope=_number(item, 'slope', where),
                              intercept=_number(item, 'intercept', where),
                              source=figure or str(path))
        if item.get('mean_V_a_mps') is not None:
            means[species] = _number(item, 'mean_V_a_mps', where)
    return lines, means


def _number(item: dict[str, Any], key: str, where: str) -> float:
    value = item[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value):
        raise FieldDataError(f'{where}: {key} must be a finite number, got {value!r}')
    return float(value)
