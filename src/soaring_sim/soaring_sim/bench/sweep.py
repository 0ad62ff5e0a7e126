"""Benchmark of the sweeps: the three batch engines (numpy, the scalar compiled kernel, the
vector kernel) on the same climbs, then the full shipped sweeps on the vector engine with wall
time, the share of it spent flying, climbs per second and peak memory, the estimate for the
paper's dataset and the share of the arithmetic floor (10^7 climb-steps per second per core),
beside the paper's 0.02 s per climb and about 4 h; first, the in-process loop's steps per
second (the demo climb, fly_climb), a yardstick of the machine's speed that day.

    bench_sweep                        # all parts
    bench_sweep --no-full              # only the engines on the same climbs
    bench_sweep --loop                 # also fly_climb one at a time on some of them
    bench_sweep --engines-full         # only both full sweeps on two engines, compared
    bench_sweep --step-study           # only the step-size study behind dt_s (a few minutes)

The engines fly one random chunk's worth of grid points of each config with its draws and
filter in this process, on one thread, the numpy engine first; the kernels are loaded from
numba's cache before (their cold compiles are timed in a child process with an empty cache,
their loads here: both printed).
The full sweeps run as the ``sweep`` command in a child process (a local Dask cluster, one
worker per core); peak memory is the largest summed RSS of that process and its workers,
sampled every 0.2 s with psutil, and the largest single process (ru_maxrss).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import psutil

from soaring_common.cli import OneLineParser
from soaring_common.command_errors import run_command
from soaring_common.outputs import output_dir
from soaring_sim.bench.reference_loop import in_process_steps_per_s
from soaring_sim.bench.sweep_engines import compare_engines
from soaring_sim.core import compiled
from soaring_sim.core.batch import SampleSpec, fly_batch
from soaring_sim.core.compiled.equality import batch_differences, own_sensitivity_J
from soaring_sim.sweep.chunks import DEFAULT_ENGINE, FILTERS
from soaring_sim.sweep.config import SweepConfig, load_sweep_config
from soaring_sim.sweep.step_study import format_study, grid_points, point_config, step_study
from soaring_sim.vehicles import fly_climb

CONFIGS_DIR = Path(__file__).resolve().parents[4] / 'configs'
SHIPPED = ('pennycuick.yaml', 'richardson.yaml')
PAPER_S_PER_CLIMB = 0.02
PAPER_DATASET_H = 4.0
PAPER_SIMULATIONS = 311_040 + 373_248
FLOOR_STEPS_PER_S = 1e7
"""The arithmetic floor of one core: climb-steps per second of a compiled loop (issue 14)."""
TARGET_TO_NUMPY = 15.0
TARGET_TO_COMPILED = 3.0
TARGET_FLYING_SHARE = 0.85
TARGET_BOTH_S = 25.0
TARGET_AT_REFERENCE = 15_000
"""The both-sweeps target holds when the reference loop runs at least this many steps/s."""


BENCH_ENGINES = ('numpy', 'compiled', 'vector')


def engines_on_same_climbs(config: SweepConfig, climbs: int, seed: int) -> dict[str, Any]:
    """The three engines on the same ``climbs`` random grid points with the config's own draws
    and filter (one batch per objective, one thread each): climbs and climb-steps per second,
    and how the compiled engines' results stand to the numpy engine's (the scalar kernel's bit
    for bit, the vector kernel's by equality.batch_differences)."""
    configs = [point_config(config, g, c) for g, c in grid_points(config, climbs, seed)]
    out: dict[str, Any] = {'climbs': len(configs)}
    results = {}
    for engine in BENCH_ENGINES:
        began = time.perf_counter()
        results[engine] = _by_objective(engine, configs, config)
        seconds = time.perf_counter() - began
        steps = int(sum(r.steps.sum() for r in results[engine]))
        out[engine] = {'s': seconds, 'per_s': len(configs) / seconds,
                       'steps_per_s': steps / seconds}
    pairs = list(zip(results['numpy'], results['compiled'], strict=True))
    out['identical'] = all(np.array_equal(x.delta_E_J, y.delta_E_J) and
                           np.array_equal(x.end_code, y.end_code) and
                           np.array_equal(x.steps, y.steps) for x, y in pairs)
    out['vector_differences'], out['sensitive'] = [], []
    for group, x, y in zip(_groups(configs).values(), results['numpy'], results['vector'],
                           strict=True):
        for d in batch_differences(x, y):
            out['vector_differences'].append(d)
            if not d.allowed:  # how far the numpy engine itself moves for a 1-ulp change
                own = own_sensitivity_J(fly_batch, group[d.index])
                out['sensitive'].append((d, abs(x.delta_E_J[d.index] - y.delta_E_J[d.index]),
                                         own))
    return out


def _groups(configs: list) -> dict[str, list]:
    groups: dict[str, list] = {}
    for c in configs:
        groups.setdefault(c.objective, []).append(c)
    return groups


def _by_objective(engine: str, configs: list, config: SweepConfig) -> list:
    groups = _groups(configs)
    spec = SampleSpec(resamples=config.resamples, seed=config.sample_seed,
                      every_steps=config.every_steps,
                      keep=FILTERS[config.selection.sample_filter], order=config.sample_order)
    return [compiled.fly_batch_with(engine, group, threads=1, samples=spec,
                                    sample_floor_mps=np.array([config.floor_mps(c.species)
                                                               for c in group]))
            for group in groups.values()]


def _verdict(met: bool) -> str:
    return 'met' if met else 'MISSED'


def cold_compile_s(which: str) -> float:
    """Seconds to compile kernel ``which`` with an empty numba cache, in a child process."""
    with tempfile.TemporaryDirectory(prefix='bench_sweep-numba-') as cache:
        code = (f'from soaring_sim.core import compiled; compiled.warm_up({which!r}); '
                'print(sum(compiled.COMPILE_S.values()))')
        done = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                              env=os.environ | {'NUMBA_CACHE_DIR': cache}, check=True)
    return float(done.stdout.split()[-1])


def loop_against_batch(config: SweepConfig, climbs: int, seed: int) -> dict[str, float]:
    """Climbs per second of fly_climb one at a time and of fly_batch on the same random grid
    points; and of fly_batch on a chunk's worth of random points that holds those."""
    population = [point_config(config, g, c)
                  for g, c in grid_points(config, max(config.chunk_size, climbs), seed)]
    rng = np.random.default_rng(seed)
    same = [population[i] for i in np.sort(rng.choice(len(population), climbs, replace=False))]
    began = time.perf_counter()
    for c in same:
        fly_climb(c)
    loop_s = time.perf_counter() - began
    return {'climbs': len(same), 'loop_per_s': len(same) / loop_s,
            'batch_per_s': len(same) / _batch_s(same), 'chunk': len(population),
            'chunk_per_s': len(population) / _batch_s(population)}


def _batch_s(configs: list) -> float:
    """Wall time of fly_batch over ``configs``, one batch per objective."""
    by_objective: dict[str, list] = {}
    for c in configs:
        by_objective.setdefault(c.objective, []).append(c)
    began = time.perf_counter()
    for group in by_objective.values():
        fly_batch(group)
    return time.perf_counter() - began


def full_sweep(path: Path, out: Path, workers: int | None,
               engine: str = DEFAULT_ENGINE) -> dict[str, float]:
    """Run ``sweep`` on a shipped config in a child process; wall time, peak memory and the
    climb-steps flown (from the chunk files)."""
    argv = [sys.executable, '-m', 'soaring_sim.sweep.command', str(path), '--out', str(out),
            '--engine', engine]
    if workers:
        argv += ['--workers', str(workers)]
    began = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    peak = 0
    watched = psutil.Process(proc.pid)
    while proc.poll() is None:
        try:
            tree = [watched, *watched.children(recursive=True)]
            peak = max(peak, sum(_rss(p) for p in tree))
        except psutil.NoSuchProcess:
            pass
        time.sleep(0.2)
    stdout = proc.stdout.read() if proc.stdout else ''
    wall_s = time.perf_counter() - began
    if proc.returncode != 0:
        raise RuntimeError(f'sweep {path.name} exited with {proc.returncode}')
    summary = json.loads((out / 'summary.json').read_text())
    steps = 0
    for chunk in (out / 'chunks').glob('*.npz'):
        with np.load(chunk) as data:
            steps += int(data['steps'].sum())
    return {'wall_s': wall_s, 'fly_s': summary['fly_s'], 'bag_s': summary['bag_s'],
            'flying_s': summary.get('flying_s', 0.0),
            'steps': steps, 'engine': summary.get('engine', engine),
            'climbs': summary['climbs_flown'], 'peak_tree_mb': peak / 2**20,
            'stdout': stdout, 'bag_mb': _size_mb(out / 'bag'),
            'chunks_mb': _size_mb(out / 'chunks')}


def _rss(process: psutil.Process) -> int:
    try:
        return process.memory_info().rss
    except psutil.NoSuchProcess:
        return 0


def _size_mb(path: Path) -> float:
    return sum(f.stat().st_size for f in path.rglob('*') if f.is_file()) / 2**20


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog='soaring bench_sweep', description=__doc__)
    parser.add_argument('--climbs', type=int, default=None,
                        help='climbs of the engine comparison per config (default: its chunk '
                             'size)')
    parser.add_argument('--loop', action='store_true',
                        help='also fly_climb one at a time against fly_batch (300 climbs)')
    parser.add_argument('--no-full', action='store_true', help='skip the full sweeps')
    parser.add_argument('--no-cold-compile', action='store_true',
                        help='skip timing a compile with an empty numba cache')
    parser.add_argument('--engine', choices=compiled.ENGINES, default=DEFAULT_ENGINE,
                        help=f'engine of the full sweeps (default {DEFAULT_ENGINE})')
    parser.add_argument('--workers', type=int, default=None,
                        help='workers of the local cluster (default: cores)')
    parser.add_argument('--keep', type=Path, default=None, metavar='DIR',
                        help='keep the full sweeps\' output here (default: a temporary '
                             'directory, removed)')
    parser.add_argument('--engines-full', action='store_true',
                        help='run only both full sweeps on the scalar compiled engine and on the '
                             'vector kernel, and list the climbs that differ, with why (about '
                             '2 min)')
    parser.add_argument('--step-study', action='store_true',
                        help='run only the step-size study of dt_s on both configs')
    parser.add_argument('--points', type=int, default=36,
                        help='grid points of the step study per config (default 36)')
    args = parser.parse_args(argv)
    return run_command('soaring bench_sweep', lambda: _bench(args))


def _bench(args: argparse.Namespace) -> int:
    """The benchmarks ``args`` asks for; a bad --keep is refused before any of them."""
    if args.keep is not None and not (args.no_full or args.step_study or args.engines_full):
        output_dir(args.keep, '--keep')
    configs = [load_sweep_config(CONFIGS_DIR / name) for name in SHIPPED]
    if args.step_study:
        for config in configs:
            rows = step_study(config, dts_s=(0.01, 0.005, 0.0025), points=args.points)
            print('\n'.join(format_study(config.name, rows, 10)), flush=True)
        return 0
    problem = compiled.engine_problem()
    if problem:
        print(f'compiled engines: not available ({problem}); only the numpy engine runs')
        return 0
    if args.engines_full:
        with tempfile.TemporaryDirectory(prefix='bench_sweep-engines-') as root:
            for name in SHIPPED:
                print('\n'.join(compare_engines(CONFIGS_DIR / name, Path(root))), flush=True)
        return 0
    reference = in_process_steps_per_s()
    print(f'reference: the in-process loop of the demo climb ran {reference:,.0f} steps/s in '
          f'this process (fly_climb, one step at a time; the machine\'s speed today)', flush=True)
    if not args.no_cold_compile:
        for which in compiled.KERNELS:
            print(f'{which} kernel: cold compile (empty numba cache, child process) '
                  f'{cold_compile_s(which):.1f} s', flush=True)
    for which in compiled.KERNELS:
        compiled.warm_up(which)
        print(f'{which} kernel: ready here in {compiled.COMPILE_S[f"kernel_{which}"]:.2f} s '
              '(numba\'s cache, or a compile)', flush=True)
    print('\nthe engines on the same random grid points with each config\'s draws, one thread '
          'each (climbs/s per core; climb-steps/s against the floor of 10^7 per core)')
    print(f'{"config":<12}{"climbs":>7}{"numpy /s":>10}{"compiled /s":>12}{"vector /s":>11}'
          f'{"v/numpy":>9}{"v/comp":>8}{"Msteps/s":>9}{"floor":>7}  results')
    to_numpy, to_compiled = [], []
    for config in configs:
        r = engines_on_same_climbs(config, args.climbs or config.chunk_size, seed=1)
        to_numpy.append(r['vector']['per_s'] / r['numpy']['per_s'])
        to_compiled.append(r['vector']['per_s'] / r['compiled']['per_s'])
        far = [d for d in r['vector_differences'] if not d.allowed]
        same = (f'compiled {"identical" if r["identical"] else "NOT identical"}; vector: '
                f'{len(far)} climbs beyond tolerance, '
                f'{len(r["vector_differences"]) - len(far)} ending one step apart')
        print(f'{config.name:<12}{r["climbs"]:>7}{r["numpy"]["per_s"]:>10.0f}'
              f'{r["compiled"]["per_s"]:>12.0f}{r["vector"]["per_s"]:>11.0f}'
              f'{to_numpy[-1]:>9.1f}{to_compiled[-1]:>8.1f}'
              f'{r["vector"]["steps_per_s"] / 1e6:>9.2f}'
              f'{r["vector"]["steps_per_s"] / FLOOR_STEPS_PER_S:>7.0%}  {same}', flush=True)
        for d, apart, own in r['sensitive']:
            print(f'  beyond tolerance: climb {d.index}, {d.why}: {apart:.3g} J apart; the numpy '
                  f'engine itself moves {own:.3g} J when V0 moves 1 ulp', flush=True)
    print(f'target: vector at least {TARGET_TO_NUMPY:g}x numpy per core: '
          f'{_verdict(min(to_numpy) >= TARGET_TO_NUMPY)} '
          f'({", ".join(f"{x:.1f}x" for x in to_numpy)}); at least {TARGET_TO_COMPILED:g}x the '
          f'scalar compiled kernel: {_verdict(min(to_compiled) >= TARGET_TO_COMPILED)} '
          f'({", ".join(f"{x:.1f}x" for x in to_compiled)})')
    if args.loop:
        print('\nclimbs per second on one core: fly_climb one at a time and fly_batch (numpy) '
              'on the same random grid points, then on a chunk\'s worth holding them')
        print(f'{"config":<12}{"dt_s":>7}{"climbs":>8}{"loop /s":>9}{"batch /s":>10}'
              f'{"ratio":>7}{"chunk":>7}{"batch /s":>10}{"ratio":>7}')
        for config in configs:
            r = loop_against_batch(config, 300, seed=1)
            print(f'{config.name:<12}{config.fixed.get("dt_s", 0.0025):>7g}{r["climbs"]:>8}'
                  f'{r["loop_per_s"]:>9.1f}{r["batch_per_s"]:>10.0f}'
                  f'{r["batch_per_s"] / r["loop_per_s"]:>7.0f}{r["chunk"]:>7}'
                  f'{r["chunk_per_s"]:>10.0f}{r["chunk_per_s"] / r["loop_per_s"]:>7.0f}',
                  flush=True)
    if args.no_full:
        return 0
    root = args.keep or Path(tempfile.mkdtemp(prefix='bench_sweep-'))
    total_wall = total_climbs = total_flying = total_steps = 0.0
    shares = []
    workers = args.workers or os.cpu_count() or 1
    print(f'\nfull sweeps on the {args.engine} engine, a local cluster of {workers} workers; '
          '"flying": the seconds the workers spent in the engine, summed, over workers x wall')
    print(f'{"full sweep":<12}{"climbs":>9}{"wall s":>8}{"flying":>8}{"bag s":>7}'
          f'{"climbs/s":>10}{"peak MB":>9}{"bag MB":>8}{"chunks MB":>10}{"floor":>7}')
    try:
        for name, config in zip(SHIPPED, configs, strict=True):
            out = root / config.name
            shutil.rmtree(out, ignore_errors=True)
            r = full_sweep(CONFIGS_DIR / name, out, args.workers, args.engine)
            total_wall += r['wall_s']
            total_climbs += r['climbs']
            total_flying += r['flying_s']
            total_steps += r['steps']
            shares.append(r['flying_s'] / (workers * r['wall_s']))
            floor = r['steps'] / max(r['flying_s'], 1e-9) / FLOOR_STEPS_PER_S
            print(f'{config.name:<12}{r["climbs"]:>9,}{r["wall_s"]:>8.1f}{shares[-1]:>8.0%}'
                  f'{r["bag_s"]:>7.1f}{r["climbs"] / r["wall_s"]:>10.0f}'
                  f'{r["peak_tree_mb"]:>9.0f}{r["bag_mb"]:>8.0f}{r["chunks_mb"]:>10.0f}'
                  f'{floor:>7.0%}', flush=True)
    finally:
        if args.keep is None:
            shutil.rmtree(root, ignore_errors=True)
    largest = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    paper_s = PAPER_S_PER_CLIMB * PAPER_SIMULATIONS
    print(f'both sweeps: {int(total_climbs):,} climbs in {total_wall:.1f} s '
          f'({total_wall / total_climbs:.2e} s per climb); largest single process '
          f'{largest:.0f} MB (ru_maxrss)')
    print(f'paper: {PAPER_S_PER_CLIMB} s per climb (Simulink), about {PAPER_DATASET_H:g} h for '
          f'its dataset ({PAPER_SIMULATIONS:,} simulations x {PAPER_S_PER_CLIMB} s = '
          f'{paper_s / 3600:.1f} h); here {PAPER_S_PER_CLIMB / (total_wall / total_climbs):.0f} '
          'times faster per climb')
    estimate = total_wall / total_climbs * PAPER_SIMULATIONS
    print(f'the paper\'s {PAPER_SIMULATIONS:,} climbs at this rate: about {estimate:.0f} s wall; '
          f'climb-steps {total_steps / max(total_flying, 1e-9) / 1e6:.2f} M/s per worker while '
          f'flying ({total_steps / max(total_flying, 1e-9) / FLOOR_STEPS_PER_S:.0%} of the floor)')
    print(f'target: flying at least {TARGET_FLYING_SHARE:.0%} of each full sweep\'s wall time: '
          f'{_verdict(min(shares) >= TARGET_FLYING_SHARE)} '
          f'({", ".join(f"{x:.0%}" for x in shares)})')
    day = (f'the reference loop ran {reference:,.0f} steps/s, '
           f'{"at or above" if reference >= TARGET_AT_REFERENCE else "below"} the '
           f'{TARGET_AT_REFERENCE:,} the target is set at')
    print(f'target: both full sweeps in at most {TARGET_BOTH_S:g} s when the reference loop runs '
          f'{TARGET_AT_REFERENCE:,} steps/s or more: {_verdict(total_wall <= TARGET_BOTH_S)} '
          f'({total_wall:.1f} s; {day})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
