"""``sweep``: fly a Table 2 sweep on the batch engine (Dask by default) and write its bag.

    sweep configs/pennycuick.yaml --out runs/pennycuick
    sweep configs/richardson.yaml --out runs/richardson --limit 2000 --no-dask

Prints the grid's combinations and simulations beside the paper's, flies the chunks the output
directory lacks (a killed sweep resumes from its finished chunks), then prints the counts kept
at each selection stage, every reading's counts against the paper's 10,691 (with
``--with-sweep OTHER_DIR``, those of both sweeps together) and writes DIR/bag and
DIR/summary.json.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import textwrap
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Any

from soaring_common import jsonio
from soaring_common.cli import OneLineParser, whole_number
from soaring_common.params import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from soaring_common.signals import interrupt_on_signals
from soaring_sim.bags.run_bag import BagError, error_line, one_line
from soaring_sim.core.compiled import ENGINES, resolve_engine
from soaring_sim.core.version import code_version
from soaring_sim.sweep.chunks import DEFAULT_ENGINE
from soaring_sim.sweep.config import SweepConfig, count_lines, load_sweep_config
from soaring_sim.sweep.feedback_sample import SAMPLE_CLIMBS, SAMPLE_SEED, feedback_sample
from soaring_sim.sweep.feedback_sample import lines as feedback_lines
from soaring_sim.sweep.run import (
    SweepError,
    SweepOutcome,
    dask_client,
    missing_chunks,
    plan_chunks,
    prepare_dir,
    run_sweep,
)
from soaring_sim.sweep.selection import combined_table, config_variant, count_table

PROG = 'sweep'
EXIT_RUN_FAILED = 3
DESCRIPTION = ('Fly every combination of a sweep config (supplement Table 2) with the batch '
               'engine, in chunks on a Dask cluster (default: one worker per core here), keep '
               'each finished chunk under DIR/chunks, and write the simulated climbs and the '
               'sampled instants of the kept ones to the rosbag2 bag DIR/bag.')
EPILOG = """\
examples:
  sweep configs/pennycuick.yaml --out runs/pennycuick
  sweep configs/richardson.yaml --out runs/richardson --workers 2
  sweep configs/richardson.yaml --out runs/quick --limit 500 --no-dask
  sweep configs/pennycuick.yaml --out runs/pennycuick --scheduler tcp://10.0.0.5:8786
  sweep configs/pennycuick.yaml --out runs/pennycuick --with-sweep runs/richardson

run the same command again to resume a sweep that was stopped (Ctrl-C, --max-chunks, a
crash): finished chunks are kept and not flown again; the bag is rebuilt from the chunks.
"""



def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=textwrap.fill(DESCRIPTION), epilog=EPILOG,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('config', type=Path, metavar='CONFIG.yaml', help='the sweep config')
    parser.add_argument('--out', type=Path, default=None, metavar='DIR',
                        help='output directory (default: runs/sweep-<config name>); an '
                             'existing one of the same config is resumed')
    where = parser.add_mutually_exclusive_group()
    where.add_argument('--scheduler', metavar='ADDRESS', default=None,
                       help='use the Dask cluster of this scheduler (e.g. tcp://host:8786); '
                            'its workers need this project installed')
    where.add_argument('--no-dask', action='store_true',
                       help='fly the chunks one after another in this process')
    parser.add_argument('--workers', type=whole_number(1), default=None, metavar='N',
                        help=f'worker processes of the local cluster (default: cores, here '
                             f'{os.cpu_count()})')
    parser.add_argument('--engine', choices=ENGINES, default=DEFAULT_ENGINE,
                        help='batch engine: compiled (numba, the default; numpy where numba '
                             'is missing) or numpy (the reference); the results are equal')
    parser.add_argument('--limit', type=whole_number(1), default=None, metavar='N',
                        help='only the first N combinations of each species-objective, '
                             'for a quick look')
    parser.add_argument('--max-chunks', type=whole_number(1), default=None, metavar='N',
                        help='fly at most N chunks in this run, then stop (resume later)')
    parser.add_argument('--feedback-sample', type=whole_number(0), default=SAMPLE_CLIMBS,
                        metavar='N',
                        help='fly N random climbs of each species-objective again with the '
                             'dither alone and with constant C_L, and report what the feedback '
                             'adds (0: skip)')
    parser.add_argument('--with-sweep', type=Path, action='append', default=[], metavar='DIR',
                        help='a finished sweep (its DIR/summary.json) whose counts are added '
                             'to this one\'s against the paper\'s 10,691 (both sweeps together); '
                             'repeatable')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    if args.workers is not None and (args.scheduler or args.no_dask):
        print(f'{PROG}: --workers applies to the local cluster only', file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        config = load_sweep_config(args.config)
        out = args.out or Path('runs') / f'sweep-{config.name}'
        others = [_other_sweep(path) for path in args.with_sweep]
        prepare_dir(out, config)
    except (ValueError, SweepError) as exc:
        print(f'{PROG}: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:
        print(f'{PROG}: cannot use {args.out}: {exc.strerror}', file=sys.stderr)
        return EXIT_BAD_INPUT
    for line in count_lines(config):
        print(line)
    chunks = plan_chunks(config, args.limit)
    todo = missing_chunks(out, config, chunks)
    climbs = sum(len(c) for c in chunks)
    where = ('this process' if args.no_dask else f'the cluster of scheduler {args.scheduler}'
             if args.scheduler else f'a local cluster of {args.workers or os.cpu_count()} '
             'workers')
    limit = f' (first {args.limit:,} combinations each)' if args.limit else ''
    print(f'{climbs:,} climbs{limit} in {len(chunks)} chunks; {len(chunks) - len(todo)} '
          f'already in {out / "chunks"}; flying {min(len(todo), args.max_chunks or len(todo))} '
          f'in {where}', flush=True)
    started = time.perf_counter()
    try:
        with _client(args, bool(todo)) as client:
            outcome = run_sweep(config, out, limit=args.limit, client=client,
                                max_chunks=args.max_chunks, engine=args.engine)
    except KeyboardInterrupt:
        left = len(missing_chunks(out, config, chunks))
        print(f'{PROG}: interrupted; {len(chunks) - left} of {len(chunks)} chunks are kept in '
              f'{out / "chunks"}; run the same command to resume', file=sys.stderr)
        return EXIT_INTERRUPTED
    except (SweepError, BagError) as exc:
        print(f'{PROG}: {exc}', file=sys.stderr)
        return EXIT_RUN_FAILED
    except Exception as exc:  # a worker's failure or a lost scheduler, whatever Dask calls it
        print(f'{PROG}: sweep failed: {error_line(exc)}', file=sys.stderr)
        return EXIT_RUN_FAILED
    return _report(config, out, args, outcome, time.perf_counter() - started, others)


def _other_sweep(path: Path) -> tuple[str, dict[str, int], int]:
    """(name, 'total' counts, resamples) of the finished sweep in ``path`` (ValueError)."""
    summary = path / 'summary.json'
    try:
        data = json.loads(summary.read_text())
        other = (str(data['config']['name']), dict(data['counts']['total']),
                 int(data['config']['samples']['resamples']))
        combined_table([other], chosen='')  # refuses counts of another code version
        return other
    except FileNotFoundError:
        raise ValueError(f'--with-sweep {path}: no {summary} (finish that sweep first)') \
            from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ValueError(f'--with-sweep {path}: cannot use {summary}: {one_line(exc)}') \
            from None


@contextmanager
def _client(args: argparse.Namespace, needed: bool) -> Iterator[Any]:
    """The Dask client of the run (None: this process); Ctrl-C reaches only this process."""
    if args.no_dask or not needed:
        yield None
        return
    with ExitStack() as stack:
        try:
            with _children_ignore_sigint():
                client = stack.enter_context(dask_client(scheduler=args.scheduler,
                                                         workers=args.workers))
        except OSError as exc:  # includes dask's connection timeouts
            raise SweepError(f'cannot start or reach the Dask cluster: {one_line(exc)}') \
                from None
        yield client


@contextmanager
def _children_ignore_sigint() -> Iterator[None]:
    """Worker processes started inside inherit an ignored SIGINT: a terminal's Ctrl-C then
    stops this process, which shuts the cluster down, instead of every worker at once."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _report(config: SweepConfig, out: Path, args: argparse.Namespace, outcome: SweepOutcome,
            wall_s: float, others: list[tuple[str, dict[str, int], int]]) -> int:
    flown = sum(len(c) for c in outcome.flown)
    rate = f', {flown / outcome.fly_s:,.0f} climbs/s' if flown and outcome.fly_s > 0 else ''
    if outcome.flown:
        print(f'flew {len(outcome.flown)} chunks ({flown:,} climbs) in {outcome.fly_s:.1f} s'
              f'{rate}')
    if outcome.counts is None:
        left = len(missing_chunks(out, config, plan_chunks(config, args.limit)))
        print(f'{left} chunks left; run the same command to resume')
        return 0
    for line in count_table(config, outcome.counts):
        print(line)
    if others:
        for line in combined_table([(config.name, outcome.counts['total'], config.resamples),
                                    *others], config_variant(config)):
            print(line)
    feedback = None
    if args.feedback_sample:
        began = time.perf_counter()
        feedback = feedback_sample(config, limit=args.limit, size=args.feedback_sample,
                                   engine=resolve_engine(args.engine))
        print(f'what the feedback adds: {args.feedback_sample:,} random climbs per '
              f'species-objective (seed {SAMPLE_SEED}), each also flown with its dither alone '
              f'and with constant C_L ({time.perf_counter() - began:.1f} s):')
        for line in feedback_lines(feedback):
            print(line)
    messages = outcome.messages or {}
    print(f'wrote {outcome.bag} ({", ".join(f"{t} {n:,}" for t, n in messages.items())} '
          f'messages) in {outcome.bag_s:.1f} s; total {wall_s:.1f} s')
    summary = {'config': config.as_dict(), 'grid': count_lines(config), 'limit': args.limit,
               'counts': outcome.counts, 'messages': messages, 'fly_s': outcome.fly_s,
               'climbs_flown': flown, 'bag_s': outcome.bag_s, 'wall_s': wall_s,
               'engine': resolve_engine(args.engine), 'feedback_sample': feedback,
               'code_version': code_version()}
    (out / 'summary.json').write_text(jsonio.dumps(summary))
    return 0


if __name__ == '__main__':
    sys.exit(main())
