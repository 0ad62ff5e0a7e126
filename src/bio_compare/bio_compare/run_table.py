"""``run_table``: one row per run bag (settings and climb summary), as CSV or Markdown."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from soaring_common.cli import OneLineParser
from soaring_common.exit_codes import EXIT_BAD_INPUT
from soaring_common.tables import markdown_table, write_csv_rows
from soaring_common.topics import STATE_TOPIC
from soaring_sim.bags.run_bag import BagError, read_run
from soaring_sim.core.summary import climb_summary_of

COLUMNS = ('bag', 'species', 'objective', 'phi_deg', 't_f_s', 'delta_E_J', 'CL_min', 'CL_max',
           'n_max', 'steps', 'across_wind_m', 'upwind_m')


def run_row(bag: Path) -> dict[str, Any]:
    """Settings and summary of one graph run bag, read back from its /bird/state stream."""
    record = read_run(bag)
    state = record.streams.get(STATE_TOPIC)
    if state is None or len(state) < 2:
        raise BagError(f'{bag} has no /bird/state stream with 2 or more states')
    summary = climb_summary_of(state.columns())
    return {'bag': str(bag), 'species': record.run.get('species', ''),
            'objective': record.run.get('objective', ''),
            'phi_deg': record.run.get('phi_deg', '')} | summary


def write_markdown(rows: list[dict[str, Any]], stream: Any) -> None:
    """A GitHub-style table of ``rows``."""
    stream.write(markdown_table(rows, COLUMNS))


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog='run_table', description=__doc__)
    parser.add_argument('bags', nargs='+', type=Path, help='rosbag2 directories of graph runs')
    parser.add_argument('--format', choices=('csv', 'markdown'), default='markdown')
    args = parser.parse_args(argv)
    try:
        rows = [run_row(bag) for bag in args.bags]
    except BagError as exc:
        print(f'run_table: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.format == 'csv':
        write_csv_rows(rows, sys.stdout, COLUMNS)
    else:
        write_markdown(rows, sys.stdout)
    return 0


if __name__ == '__main__':
    sys.exit(main())
