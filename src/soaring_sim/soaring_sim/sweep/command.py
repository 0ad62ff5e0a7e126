"""``sweep``: fly a Table 2 sweep on the batch engine (Dask by default) and write its bag.

    sweep configs/pennycuick.yaml --out runs/pennycuick
    sweep configs/richardson.yaml --out runs/quick --sample 2000 --no-dask

Prints the grid's combinations and simulations beside the paper's, flies the chunks the output
directory lacks (a killed sweep resumes from its finished chunks), then prints the counts kept
at each selection stage, every reading's counts against the paper's 10,691 (with
``--with-sweep OTHER_DIR``, those of both sweeps together) and writes DIR/bag and
DIR/summary.json.

``--sample N`` flies N combinations of each species-objective drawn uniformly without
replacement (``--sample-seed``, default 0; the same combinations for every species-objective),
a spread of the grid for a quick look, and its counts against the paper are also given scaled
to the whole grid; ``--limit N`` flies the first N in grid order (C order, the last axis
fastest), which share the first axes' values (soaring_sim.sweep.grid_sample says why a random
draw and not a stride). Either way the climbs keep their grid ids: a climb flown in a sample or
a prefix is the same climb, with the same sampled instants, as in the full sweep.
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
from soaring_common.command_errors import CommandEnd, failing, refusing, run_command
from soaring_common.outputs import output_dir
from soaring_common.params import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from soaring_common.progress import say
from soaring_common.signals import interrupt_on_signals
from soaring_sim.bags.run_bag import BagError, error_line, one_line
from soaring_sim.core.compiled import ENGINES, KERNELS, resolve_engine, warm_up
from soaring_sim.core.version import code_version
from soaring_sim.sweep.chunks import DEFAULT_ENGINE
from soaring_sim.sweep.config import SweepConfig, load_sweep_config
from soaring_sim.sweep.feedback_sample import SAMPLE_CLIMBS, SAMPLE_SEED, feedback_sample
from soaring_sim.sweep.feedback_sample import lines as feedback_lines
from soaring_sim.sweep.grid_counts import count_lines
from soaring_sim.sweep.grid_sample import (
    DEFAULT_SEED,
    GridSample,
    describe,
    scale,
    short,
    subset_size,
    whole_grid_line,
)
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

PROG = 'soaring sweep'
COMPILE_ABOUT_S = {'vector': 30, 'compiled': 15}
"""Seconds numba took to compile each kernel from an empty cache on the shared 2-core machine
(2026-12-22: 27.4 s and 15.2 s; 0.6 s to load the vector kernel from its cache)."""
EXIT_RUN_FAILED = 3
DESCRIPTION = ('Fly every combination of a sweep config (supplement Table 2) with the batch '
               'engine, in chunks on a Dask cluster (default: one worker per core here), keep '
               'each finished chunk under DIR/chunks, and write the simulated climbs and the '
               'sampled instants of the kept ones to the rosbag2 bag DIR/bag.')
EPILOG = """\
examples:
  soaring sweep configs/pennycuick.yaml --out runs/pennycuick
  soaring sweep configs/richardson.yaml --out runs/richardson --workers 2
  soaring sweep configs/richardson.yaml --out runs/quick --sample 2000 --no-dask
  soaring sweep configs/pennycuick.yaml --out runs/pennycuick --scheduler tcp://10.0.0.5:8786
  soaring sweep configs/pennycuick.yaml --out runs/pennycuick --with-sweep runs/richardson

run the same command again to resume a sweep that was stopped (Ctrl-C, --max-chunks, a
crash): finished chunks are kept and not flown again; the bag is rebuilt from the chunks.
"""



def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=textwrap.fill(DESCRIPTION), epilog=EPILOG)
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
                        help=f'workers of the local cluster (default: cores, here '
                             f'{os.cpu_count()}): threads of this process on the vector '
                             'engine, worker processes on the others (docs/dataset.md)')
    parser.add_argument('--engine', choices=ENGINES, default=DEFAULT_ENGINE,
                        help='batch engine: vector (numba, climbs in lanes, the default), '
                             'compiled (numba, a climb at a time) or numpy (the reference; '
                             'also where numba is missing); vector equals numpy within '
                             'tolerances (docs/dataset.md), compiled bit for bit')
    part = parser.add_mutually_exclusive_group()
    part.add_argument('--sample', type=whole_number(1), default=None, metavar='N',
                      help='a quick look: N combinations of each species-objective drawn '
                           'uniformly without replacement with --sample-seed (the same '
                           'combinations for every species-objective; a random draw, not a '
                           'stride, which would alias with the grid axes), with their grid '
                           'ids, so each is the same climb as in the full sweep; the counts '
                           "say they are a sample's and give its estimate over the whole "
                           'grid; DIR then holds this sample only')
    part.add_argument('--limit', type=whole_number(1), default=None, metavar='N',
                      help='only the first N combinations of each species-objective in grid '
                           'order (the last axis fastest: they share the first axes\' values, '
                           'e.g. VW_ref = 3 m/s for the first 19,440 of Richardson\'s, so not '
                           'a look at the grid: use --sample)')
    parser.add_argument('--sample-seed', type=whole_number(0), default=None, metavar='S',
                        help=f'seed of --sample\'s draw (numpy default_rng; default '
                             f'{DEFAULT_SEED})')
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
    return run_command(PROG, lambda: _sweep(args))


def _sweep(args: argparse.Namespace) -> int:
    """Plan, fly and report the sweep of ``args``; raises CommandEnd on bad input, a failed
    run or an interruption (soaring_common.command_errors)."""
    if args.workers is not None and (args.scheduler or args.no_dask):
        raise CommandEnd(EXIT_BAD_INPUT, '--workers applies to the local cluster only')
    if args.sample_seed is not None and args.sample is None:
        raise CommandEnd(EXIT_BAD_INPUT, '--sample-seed applies to --sample only')
    args.grid_sample = (None if args.sample is None else
                        GridSample(args.sample, DEFAULT_SEED if args.sample_seed is None
                                   else args.sample_seed))
    with refusing(OSError, prefix=f'cannot use {args.out}: ',
                  text=lambda exc: str(getattr(exc, 'strerror', exc))), \
            refusing(ValueError, SweepError):
        config = load_sweep_config(args.config)
        out = output_dir(args.out or Path('runs') / f'sweep-{config.name}')
        others = [_other_sweep(path) for path in args.with_sweep]
        prepare_dir(out, config, args.grid_sample)
    for line in count_lines(config):
        print(line)
    whole = whole_grid_line(config.combinations(), args.limit, args.grid_sample)
    if whole:
        print(whole)
    chunks = plan_chunks(config, args.limit, args.grid_sample)
    todo = missing_chunks(out, config, chunks)
    climbs = sum(len(c) for c in chunks)
    where = ('this process' if args.no_dask else f'the cluster of scheduler {args.scheduler}'
             if args.scheduler else f'a local cluster of {args.workers or os.cpu_count()} '
             'workers')
    flown = describe(config.combinations(), args.limit, args.grid_sample)
    part = f', {flown},' if flown else ''
    print(f'{climbs:,} climbs{part} in {len(chunks)} chunks; {len(chunks) - len(todo)} '
          f'already in {out / "chunks"}; flying {min(len(todo), args.max_chunks or len(todo))} '
          f'in {where}', flush=True)
    if todo:
        _load_kernel(resolve_engine(args.engine))
    started = time.perf_counter()
    try:
        # Exception: a worker's failure or a lost scheduler, whatever Dask calls it
        with failing(Exception, prefix='sweep failed: ', text=error_line), \
                failing(SweepError, BagError), _client(args, bool(todo)) as client:
            outcome = run_sweep(config, out, limit=args.limit, sample=args.grid_sample,
                                client=client, max_chunks=args.max_chunks, engine=args.engine)
    except KeyboardInterrupt:
        left = len(missing_chunks(out, config, chunks))
        raise CommandEnd(EXIT_INTERRUPTED, f'interrupted; {len(chunks) - left} of {len(chunks)} '
                         f'chunks are kept in {out / "chunks"}; run the same command to resume') \
            from None
    return _report(config, out, args, outcome, time.perf_counter() - started, others)


def _load_kernel(engine: str) -> None:
    """Load (or compile) a numba kernel before the first chunk, saying so: a first run after a
    clone, or after an edit of the physics, compiles it for tens of seconds in silence."""
    if engine not in KERNELS:
        return
    say(f'{PROG}: loading the {engine} kernel (numba compiles it on the first run after a '
        f'clone or an edit of the physics, about {COMPILE_ABOUT_S[engine]} s; else it loads '
        'from its cache in about a second) ...')
    say(f'{PROG}: the {engine} kernel is ready ({warm_up(engine):.1f} s)')


def _timed_feedback(config: SweepConfig, args: argparse.Namespace) -> tuple[Any, float]:
    """The feedback sample of the sweep (feedback_sample) and its seconds of flying."""
    began = time.perf_counter()
    feedback = feedback_sample(config, limit=args.limit, sample=args.grid_sample,
                               size=args.feedback_sample, engine=resolve_engine(args.engine))
    return feedback, time.perf_counter() - began


def _other_sweep(path: Path) -> tuple[str, dict[str, int], int]:
    """(name, 'total' counts, resamples) of the finished sweep in ``path`` (ValueError); the
    name says if that sweep flew a grid sample or a limit."""
    summary = path / 'summary.json'
    try:
        data = json.loads(summary.read_text())
        part = short(data.get('limit'), GridSample.from_dict(data.get('sample')))
        other = (_named(str(data['config']['name']), part), dict(data['counts']['total']),
                 int(data['config']['samples']['resamples']))
        combined_table([other], chosen='')  # refuses counts of another code version
        return other
    except FileNotFoundError:
        raise ValueError(f'--with-sweep {path}: no {summary} (finish that sweep first)') \
            from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ValueError(f'--with-sweep {path}: cannot use {summary}: {one_line(exc)}') \
            from None


def _named(name: str, part: str | None) -> str:
    """A sweep's name in the combined table, with the part of its grid it flew."""
    return name if part is None else f'{name} [{part}]'


@contextmanager
def _client(args: argparse.Namespace, needed: bool) -> Iterator[Any]:
    """The Dask client of the run (None: this process); Ctrl-C reaches only this process."""
    if args.no_dask or not needed:
        yield None
        return
    with ExitStack() as stack:
        try:
            with _children_ignore_sigint():
                client = stack.enter_context(dask_client(
                    scheduler=args.scheduler, workers=args.workers,
                    in_process=resolve_engine(args.engine) == 'vector'))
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
        left = len(missing_chunks(out, config, plan_chunks(config, args.limit,
                                                           args.grid_sample)))
        print(f'{left} chunks left; run the same command to resume')
        return 0
    combinations = config.combinations()
    for line in count_table(config, outcome.counts,
                            flown=describe(combinations, args.limit, args.grid_sample),
                            scale=scale(combinations, args.limit, args.grid_sample)):
        print(line)
    if others:
        name = _named(config.name, short(args.limit, args.grid_sample))
        for line in combined_table([(name, outcome.counts['total'], config.resamples),
                                    *others], config_variant(config)):
            print(line)
    feedback, feedback_s = None, 0.0
    if args.feedback_sample:
        feedback, feedback_s = _timed_feedback(config, args)
        size = min(args.feedback_sample, subset_size(combinations, args.limit, args.grid_sample))
        of = '' if args.limit is None and args.grid_sample is None else ' of those flown'
        print(f'what the feedback adds: {size:,} random climbs{of} per '
              f'species-objective (seed {SAMPLE_SEED}), each also flown with its dither alone '
              f'and with constant C_L ({feedback_s:.1f} s):')
        for line in feedback_lines(feedback):
            print(line)
    messages = outcome.messages or {}
    print(f'wrote {outcome.bag} ({", ".join(f"{t} {n:,}" for t, n in messages.items())} '
          f'messages) in {outcome.bag_s:.1f} s; total {wall_s:.1f} s')
    summary = {'config': config.as_dict(), 'grid': count_lines(config), 'limit': args.limit,
               'sample': None if args.grid_sample is None else args.grid_sample.as_dict(),
               'flown': describe(config.combinations(), args.limit, args.grid_sample),
               'counts': outcome.counts, 'messages': messages, 'fly_s': outcome.fly_s,
               'climbs_flown': flown, 'flying_s': outcome.flying_s, 'feedback_s': feedback_s,
               'bag_s': outcome.bag_s,
               'wall_s': wall_s,
               'engine': resolve_engine(args.engine), 'feedback_sample': feedback,
               'code_version': code_version()}
    (out / 'summary.json').write_text(jsonio.dumps(summary))
    return 0


if __name__ == '__main__':
    sys.exit(main())
