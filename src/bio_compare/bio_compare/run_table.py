"""``run_table``: one row per run bag (settings and climb summary), as CSV or Markdown; with
``--cycles``, one row per cycle of each bag of a flight of cycles (``soaring soar``'s).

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


def cycle_rows(bag: Path) -> list[dict[str, Any]]:
    """One row per cycle of a bag of a flight of cycles (core.cycles' columns, the bag's path
    first); BagError, one line, for a bag of a climb."""
    from soaring_sim.soar.record import from_bag_record

    try:
        flight = from_bag_record(read_run(bag))
    except ValueError as exc:
        raise BagError(f'{bag}: {exc}') from None
    return [{'bag': str(bag)} | row for row in flight.rows()]


def write_markdown(rows: list[dict[str, Any]], stream: Any,
                   columns: tuple[str, ...] = COLUMNS) -> None:
    """A GitHub-style table of ``rows``."""
    stream.write(markdown_table(rows, columns))


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog='soaring run_table', description=__doc__.replace('``', '`'))
    parser.add_argument('bags', nargs='+', type=Path, help='rosbag2 directories of graph runs')
    parser.add_argument('--format', choices=('csv', 'markdown'), default='markdown')
    parser.add_argument('--cycles', action='store_true',
                        help='a row per cycle of each bag (bags of soaring soar\'s flights)')
    args = parser.parse_args(argv)
    return run_command('soaring run_table', lambda: _table(args.bags, args.format,
                                                           cycles=args.cycles))


def _table(bags: list[Path], form: str, *, cycles: bool = False) -> int:
    """Print the table of ``bags`` as ``form`` ('csv' or 'markdown'), a row per run or per
    cycle; a bad bag is refused."""
    from soaring_sim.core.cycles import CYCLE_COLUMNS

    with refusing(BagError):
        rows = ([row for bag in bags for row in cycle_rows(bag)] if cycles
                else [run_row(bag) for bag in bags])
    columns = ('bag', *CYCLE_COLUMNS) if cycles else COLUMNS
    if form == 'csv':
        write_csv_rows(rows, sys.stdout, columns)
    else:
        write_markdown(rows, sys.stdout, columns)
    return 0


if __name__ == '__main__':
    sys.exit(main())
