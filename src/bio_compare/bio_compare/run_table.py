"""``run_table``: one row per run bag (settings and climb summary), as CSV or Markdown.

The settings are those the run's nodes reported (``soaring_sim.bags.run_meta``): a setting no
node reported shows as ``unknown``, never as a default. ``end_reason`` is the vehicle's report
(``interrupted`` when a bag that records /run/end has none), ``interrupted`` says whether the
run stopped before its climb ended.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from soaring_common.cli import OneLineParser
from soaring_common.command_errors import refusing, run_command
from soaring_common.tables import markdown_table, write_csv_rows
from soaring_common.topics import STATE_TOPIC
from soaring_sim.bags.run_bag import BagError, read_run
from soaring_sim.bags.run_meta import UNKNOWN, setting_or_unknown
from soaring_sim.core.summary import climb_summary_of

SETTING_COLUMNS = ('vehicle', 'species', 'objective', 'phi_deg')
COLUMNS = ('bag', *SETTING_COLUMNS, 'end_reason', 'interrupted', 't_f_s', 'delta_E_J',
           'CL_min', 'CL_max', 'n_max', 'steps', 'across_wind_m', 'upwind_m')


def run_row(bag: Path) -> dict[str, Any]:
    """Settings and summary of one graph run bag, read back from its /bird/state stream."""
    record = read_run(bag)
    state = record.streams.get(STATE_TOPIC)
    if state is None or len(state) < 2:
        raise BagError(f'{bag} has no /bird/state stream with 2 or more states')
    summary = climb_summary_of(state.columns())
    interrupted = record.interrupted
    return ({'bag': str(bag)}
            | {name: setting_or_unknown(record.run, name) for name in SETTING_COLUMNS}
            | {'end_reason': record.end_reason,
               'interrupted': UNKNOWN if interrupted is None else interrupted}
            | summary)


def write_markdown(rows: list[dict[str, Any]], stream: Any) -> None:
    """A GitHub-style table of ``rows``."""
    stream.write(markdown_table(rows, COLUMNS))


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog='soaring run_table', description=__doc__.replace('``', '`'))
    parser.add_argument('bags', nargs='+', type=Path, help='rosbag2 directories of graph runs')
    parser.add_argument('--format', choices=('csv', 'markdown'), default='markdown')
    args = parser.parse_args(argv)
    return run_command('soaring run_table', lambda: _table(args.bags, args.format))


def _table(bags: list[Path], form: str) -> int:
    """Print the table of ``bags`` as ``form`` ('csv' or 'markdown'); a bad bag is refused."""
    with refusing(BagError):
        rows = [run_row(bag) for bag in bags]
    if form == 'csv':
        write_csv_rows(rows, sys.stdout, COLUMNS)
    else:
        write_markdown(rows, sys.stdout)
    return 0


if __name__ == '__main__':
    sys.exit(main())
