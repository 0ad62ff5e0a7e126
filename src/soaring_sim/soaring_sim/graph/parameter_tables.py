"""The docs pages' parameter tables, generated from the settings' declarations.

Each table sits in a page of docs/ between ``<!-- settings:NAME:begin -->`` and
``<!-- settings:NAME:end -->``; ``python -m soaring_sim.graph.parameter_tables`` prints them and
``--write docs`` puts them in place in whichever page holds their markers (a test holds the
pages to them).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from esc_controller.esc_node import SETTINGS as ESC_SETTINGS
from soaring_common.cli import OneLineParser
from soaring_common.relay import RELAY_SETTINGS
from soaring_common.settings import markdown_table
from soaring_guidance.cycle_esc import CYCLE_ESC_SETTINGS
from soaring_guidance.guidance_node import LIMIT_SETTINGS
from soaring_guidance.law import GUIDANCE_SETTINGS
from soaring_sim.core.config import CLIMB_SETTINGS
from soaring_sim.core.seeking_criteria import FLOOR_SETTINGS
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
             'guidance_node': 'the guidance\'s and the cycle ESC\'s (docs/cycles.md, '
                              'docs/cycle-esc.md), in a flight of cycles',
             'recorder_node': 'none of them: it records what the other nodes report on '
                              '/run/settings and writes that into the bag\'s custom_data'}
    lines = ['Which node reads which (ROS parameters of the same names):', '']
    for node, read in names.items():
        text = read if isinstance(read, str) else ', '.join(f'`{n}`' for n in read)
        lines.append(f'- `{node}`: {text}')
    return '\n'.join(lines)


def _prefixed(prefix: str, table: str) -> str:
    return re.sub(r'^\| `', f'| `{prefix}', table, flags=re.M)


def tables() -> dict[str, str]:
    """Table name -> Markdown."""
    sweep = '\n'.join([
        _prefixed('selection.', markdown_table(SELECTION_SETTINGS.values())),
        *_prefixed('samples.', markdown_table(SAMPLE_SETTINGS.values())).splitlines()[2:],
        *markdown_table([CHUNK_SIZE]).splitlines()[2:],
        *_prefixed('paper.', markdown_table(PAPER_SETTINGS.values())).splitlines()[2:],
    ])
    return {
        'climb': markdown_table(s for n, s in CLIMB_SETTINGS.items()
                                if n not in GUIDANCE_SETTINGS and n not in CYCLE_ESC_SETTINGS)
        + '\n\n' + _readers(),
        'guidance': markdown_table([*GUIDANCE_SETTINGS.values(), *LIMIT_SETTINGS,
                                    *RELAY_SETTINGS]),
        'cycle_esc': markdown_table(CYCLE_ESC_SETTINGS.values()),
        'dynamics': markdown_table(NODE_SETTINGS.values()),
        'recorder': markdown_table(BAG_SETTINGS.values()),
        'sensor': markdown_table([*SENSOR_SETTINGS, *RELAY_SETTINGS]),
        'esc': markdown_table([*ESC_SETTINGS, *RELAY_SETTINGS]),
        'floors': markdown_table(FLOOR_SETTINGS.values()),
        'sweep': sweep,
    }


def block(name: str, text: str) -> str:
    """A table with its markers."""
    return f'<!-- settings:{name}:begin -->\n{text}\n<!-- settings:{name}:end -->'


def blocks_in(page: str) -> dict[str, str]:
    """The tables found between markers in a page's text."""
    pattern = r'<!-- settings:(\w+):begin -->\n(.*?)\n<!-- settings:\1:end -->'
    return {m.group(1): m.group(2) for m in re.finditer(pattern, page, flags=re.S)}


def pages(path: Path) -> list[Path]:
    """The Markdown pages at ``path``: the file itself, or every ``*.md`` of a directory."""
    return sorted(path.glob('*.md')) if path.is_dir() else [path]


def write(path: Path) -> list[str]:
    """Put every table in place in the page(s) at ``path`` (a page, or a directory of pages);
    the names of the tables that no page has markers for."""
    placed = set()
    for page in pages(path):
        text = page.read_text()
        for name, table in tables().items():
            pattern = rf'<!-- settings:{name}:begin -->\n(?:.*?\n)?<!-- settings:{name}:end -->'
            if re.search(pattern, text, flags=re.S):
                placed.add(name)
                replacement = block(name, table)
                text = re.sub(pattern, lambda _match, new=replacement: new, text, flags=re.S)
        if text != page.read_text():
            page.write_text(text)
    return [name for name in tables() if name not in placed]


def main(argv: list[str] | None = None) -> None:
    parser = OneLineParser(prog='python -m soaring_sim.graph.parameter_tables',
                           description=__doc__.splitlines()[0])
    parser.add_argument('--write', type=Path, metavar='PAGE_OR_DIR',
                        help='put the tables in place in this docs page, or in the pages of '
                             'this directory (docs), instead of printing them')
    args = parser.parse_args(argv)
    if args.write is None:
        print('\n\n'.join(block(n, t) for n, t in tables().items()))
        return
    if not args.write.exists():
        parser.error(f'no such file or directory: {args.write}')
    missing = write(args.write)
    if missing:
        print(f'error: no page at {args.write} has markers for: {", ".join(missing)}',
              file=sys.stderr)
        sys.exit(2)


if __name__ == '__main__':
    main()
