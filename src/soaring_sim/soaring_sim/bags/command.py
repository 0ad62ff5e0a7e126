"""``soaring bag``: info, play, recover and esc-loop for rosbag2 MCAP bags.

    soaring bag info BAG
    soaring bag play BAG [--rate 2] [--topics /a /b] [--remap /a:=/b] [--start-offset 1.5]
    soaring bag recover BAG [--out NEW_BAG]
    soaring bag esc-loop RUN_BAG [--out DIR]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from soaring_common.cli import OneLineParser
from soaring_common.command_errors import failing, refusing, run_command
from soaring_common.exit_codes import EXIT_BAD_INPUT, EXIT_RUN_FAILED
from soaring_common.outputs import new_output, output_dir
from soaring_common.signals import interrupt_on_signals
from soaring_sim.bags import play as play_module
from soaring_sim.bags.esc_loop import compare_commands, replay_into_esc
from soaring_sim.bags.inspect import damage_warning, format_info, summarize
from soaring_sim.bags.recover import recover, recovered_path
from soaring_sim.bags.run_bag import BagError
from soaring_sim.graph.supervisor import GraphError

EXIT_FAILED = EXIT_RUN_FAILED
"""esc-loop: a node of the loop failed or timed out (not the bag: that is EXIT_BAD_INPUT)."""


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring bag', description='Inspect, play, recover rosbag2 MCAP bags, and replay '
        "a run's measurements into a fresh ESC node.", epilog=__doc__.split('\n\n')[1])
    verbs = parser.add_subparsers(dest='verb', required=True, metavar='VERB')
    info = verbs.add_parser('info', help='topics, types, counts, start and duration')
    info.add_argument('bag', type=Path, help='bag directory (or one .mcap file)')
    play = verbs.add_parser('play', help='republish the stored bytes with their timing')
    play_module.add_play_arguments(play)
    rec = verbs.add_parser('recover', help='rewrite a bag whose writer was killed')
    rec.add_argument('bag', type=Path, help='bag directory (or one .mcap file)')
    rec.add_argument('--out', type=Path, help='new bag (default: BAG.recovered)')
    loop = verbs.add_parser('esc-loop', help="replay a run's /sensor/measurement into a new "
                            'ESC node and compare its commands with the recorded ones')
    loop.add_argument('bag', type=Path, help='a run bag recorded by soaring demo')
    loop.add_argument('--out', type=Path, default=Path('runs/esc_loop'),
                      help='directory of the new bag and logs')
    loop.add_argument('--rate', type=float, default=1.0, help='playback speed factor')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command(f'soaring bag {args.verb}', lambda: _run(args))


def _run(args: argparse.Namespace) -> int:
    """The verb of ``args``; a bad bag or value is refused, a node's failure is EXIT_FAILED."""
    with refusing(BagError, ValueError), failing(GraphError, code=EXIT_FAILED):
        if args.verb == 'info':
            summary = summarize(args.bag)
            print(format_info(summary))
            if summary.damage:  # metadata.yaml read, but a file is truncated or damaged
                print(f'soaring bag info: {damage_warning(summary)}', file=sys.stderr)
                return EXIT_BAD_INPUT
            return 0
        if args.verb == 'play':
            return play_module.run(args)
        if args.verb == 'recover':
            result = recover(args.bag, new_output(recovered_path(args.bag, args.out)))
            for topic, n in sorted(result.counts.items()):
                print(f'  {topic}: {n}')
            tail = f' (stopped at a damaged record: {result.stopped_by})' if result.stopped_by \
                else ''
            print(f'recovered {result.total} messages from {result.source} into {result.out}'
                  f'{tail}')
            return 0
        if args.verb == 'esc-loop':
            new_bag = replay_into_esc(args.bag, output_dir(args.out), rate=args.rate)
            comparison = compare_commands(args.bag, new_bag)
            print(comparison.line())
            return 0 if comparison.identical else 1
    return EXIT_BAD_INPUT


if __name__ == '__main__':
    sys.exit(main())
