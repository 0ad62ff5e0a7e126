"""The README's parameter tables, generated from the settings' declarations.

Each table sits in the README between ``<!-- settings:NAME:begin -->`` and
``<!-- settings:NAME:end -->``; ``python -m soaring_sim.graph.parameter_tables`` prints them and
``--write README.md`` puts them in place (a test holds the README to them).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from esc_controller.esc_node import SETTINGS as ESC_SETTINGS
from soaring_common.cli import OneLineParser
from soaring_common.relay import RELAY_SETTINGS
from soaring_common.settings import markdown_table
from soaring_sim.core.ablation import FLOOR_SETTINGS
from soaring_sim.core.config import CLIMB_SETTINGS
from soaring_sim.nodes.dynamics_node import NODE_SETTINGS, PLANT_FIELDS
from soaring_sim.nodes.recorder_node import BAG_SETTINGS
from soaring_sim.sweep.config import (
    CHUNK_SIZE,
    PAPER_SETTINGS,
    SAMPLE_SETTINGS,
    SELECTION_SETTINGS,
)
from wind_sensor.sensor_node import SETTINGS as SENSOR_SETTINGS


def _readers() -> str:
    names = {'dynamics_node': PLANT_FIELDS,
             'sensor_node': [s.name for s in SENSOR_SETTINGS],
             'esc_node': [s.name for s in ESC_SETTINGS],
             'recorder_node': 'none of them: it records what the three nodes report on '
                              '/run/settings and writes that into the bag\'s custom_data'}
    lines = ['Which node reads which (ROS parameters of the same names):', '']
    for node, read in names.items():
        text = read if isinstance(read, str) else ', '.join(f'`{n}`' for n in read)
        lines.append(f'- `{node}`: {text}')
    return '\n'.join(lines)


def _prefixed(prefix: str, table: str) -> str:
    return re.sub(r'^\| `', f'| `{prefix}', table, flags=re.M)


def tables() -> dict[str, str]:
    """Table name -> Markdown, in README order."""
    sweep = '\n'.join([
        _prefixed('selection.', markdown_table(SELECTION_SETTINGS.values())),
        *_prefixed('samples.', markdown_table(SAMPLE_SETTINGS.values())).splitlines()[2:],
        *markdown_table([CHUNK_SIZE]).splitlines()[2:],
        *_prefixed('paper.', markdown_table(PAPER_SETTINGS.values())).splitlines()[2:],
    ])
    return {
        'climb': markdown_table(CLIMB_SETTINGS.values()) + '\n\n' + _readers(),
        'dynamics': markdown_table(NODE_SETTINGS.values()),
        'recorder': markdown_table(BAG_SETTINGS.values()),
        'sensor': markdown_table([*SENSOR_SETTINGS, *RELAY_SETTINGS]),
        'esc': markdown_table([*ESC_SETTINGS, *RELAY_SETTINGS]),
        'floors': markdown_table(FLOOR_SETTINGS.values()),
        'sweep': sweep,
    }


def block(name: str, text: str) -> str:
    """A table with its README markers."""
    return f'<!-- settings:{name}:begin -->\n{text}\n<!-- settings:{name}:end -->'


def blocks_in(readme: str) -> dict[str, str]:
    """The tables found between markers in a README text."""
    pattern = r'<!-- settings:(\w+):begin -->\n(.*?)\n<!-- settings:\1:end -->'
    return {m.group(1): m.group(2) for m in re.finditer(pattern, readme, flags=re.S)}


def write(readme: Path) -> list[str]:
    """Put every table in place in ``readme``; the names of the tables it lacks markers for."""
    text = readme.read_text()
    missing = []
    for name, table in tables().items():
        pattern = rf'<!-- settings:{name}:begin -->\n(?:.*?\n)?<!-- settings:{name}:end -->'
        if not re.search(pattern, text, flags=re.S):
            missing.append(name)
            continue
        replacement = block(name, table)
        text = re.sub(pattern, lambda _match, new=replacement: new, text, flags=re.S)
    readme.write_text(text)
    return missing


def main(argv: list[str] | None = None) -> None:
    parser = OneLineParser(prog='python -m soaring_sim.graph.parameter_tables',
                           description=__doc__.splitlines()[0])
    parser.add_argument('--write', type=Path, metavar='README',
                        help='put the tables in place in this file instead of printing them')
    args = parser.parse_args(argv)
    if args.write is None:
        print('\n\n'.join(block(n, t) for n, t in tables().items()))
        return
    if not args.write.is_file():
        parser.error(f'no such file: {args.write}')
    missing = write(args.write)
    if missing:
        print(f'error: {args.write} has no markers for: {", ".join(missing)}', file=sys.stderr)
        sys.exit(2)


if __name__ == '__main__':
    main()
