"""Benchmark of the sweeps: the compiled batch engine against the numpy one on the same climbs,
then the full shipped sweeps on the compiled engine with wall time, climbs per second and peak
memory, the estimate for the paper's dataset and the share of the arithmetic floor (10^7
climb-steps per second per core), beside the paper's 0.02 s per climb and about 4 h.

    bench_sweep                        # all parts
    bench_sweep --no-full              # only the engines on the same climbs
    bench_sweep --loop                 # also fly_climb one at a time on some of them
    bench_sweep --step-study           # only the step-size study behind dt_s (a few minutes)

The engines fly one random chunk's worth of grid points of each config in this process, on one
thread, the numpy engine first; the compiled kernel is loaded from numba's cache before (its
cold compile is timed in a child process with an empty cache, its load here: both printed).
The full sweeps run as the ``sweep`` command in a child process (a local Dask cluster, one
worker per core); peak memory is the largest summed RSS of that process and its workers,
sampled every 0.2 s with psutil, and the largest single process (ru_maxrss).
"""

from __future__ import annotations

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
from soaring_sim.core import compiled
from soaring_sim.core.batch import fly_batch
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
TARGET_RATIO = 5.0
TARGET_BOTH_S = 25.0
TARGET_PAPER_S = 30.0


def engines_on_same_climbs(config: SweepConfig, climbs: int, seed: int) -> dict[str, Any]:
    """Both engines on the same ``climbs`` random grid points (one batch per objective, one
    thread): climbs and climb-steps per second of each, and how far their results are apart."""
    configs = [point_config(config, g, c) for g, c in grid_points(config, climbs, seed)]
    out: dict[str, Any] = {'climbs': len(configs)}
    results = {}
    for engine in ('numpy', 'compiled'):
        began = time.perf_counter()
        results[engine] = _by_objective(engine, configs)
        seconds = time.perf_counter() - began
        steps = int(sum(r.steps.sum() for r in results[engine]))
        out[engine] = {'s': seconds, 'per_s': len(configs) / seconds,
                       'steps_per_s': steps / seconds}
    a, b = results['numpy'], results['compiled']
    out['identical'] = all(np.array_equal(x.delta_E_J, y.delta_E_J) and
                           np.array_equal(x.end_code, y.end_code) and
                           np.array_equal(x.steps, y.steps) for x, y in zip(a, b, strict=True))
    out['max_dE_diff'] = max(float(np.max(np.abs(x.delta_E_J - y.delta_E_J)))
                            for x, y in zip(a, b, strict=True))
    return out


def _by_objective(engine: str, configs: list) -> list:
    groups: dict[str, list] = {}
    for c in configs:
        groups.setdefault(c.objective, []).append(c)
    return [compiled.fly_batch_with(engine, group, threads=1) for group in groups.values()]


def cold_compile_s() -> float:
    """Seconds to compile the kernel with an empty numba cache, in a child process."""
    with tempfile.TemporaryDirectory(prefix='bench_sweep-numba-') as cache:
        code = ('from soaring_sim.core import compiled; compiled.warm_up(); '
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
               engine: str = 'compiled') -> dict[str, float]:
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
    parser.add_argument('--engine', choices=compiled.ENGINES, default='compiled',
                        help='engine of the full sweeps (default compiled)')
    parser.add_argument('--workers', type=int, default=None,
                        help='workers of the local cluster (default: cores)')
    parser.add_argument('--keep', type=Path, default=None, metavar='DIR',
                        help='keep the full sweeps\' output here (default: a temporary '
                             'directory, removed)')
    parser.add_argument('--step-study', action='store_true',
                        help='run only the step-size study of dt_s on both configs')
    parser.add_argument('--points', type=int, default=36,
                        help='grid points of the step study per config (default 36)')
    args = parser.parse_args(argv)
    configs = [load_sweep_config(CONFIGS_DIR / name) for name in SHIPPED]
    if args.step_study:
        for config in configs:
            rows = step_study(config, dts_s=(0.01, 0.005, 0.0025), points=args.points)
            print('\n'.join(format_study(config.name, rows, 10)), flush=True)
        return 0
    problem = compiled.engine_problem()
    if problem:
        print(f'compiled engine: not available ({problem}); only the numpy engine runs')
        return 0
    if not args.no_cold_compile:
        print(f'compiled engine: cold compile (empty numba cache, child process) '
              f'{cold_compile_s():.1f} s', flush=True)
    compiled.warm_up()
    print(f'compiled engine: kernel ready here in {sum(compiled.COMPILE_S.values()):.2f} s '
          f'(tracing the source {compiled.COMPILE_S["twins"]:.2f} s, numba\'s cache or a compile '
          f'{compiled.COMPILE_S["kernel_libm"]:.2f} s)', flush=True)
    print('\nthe engines on the same random grid points, one thread each (climbs/s per core; '
          'climb-steps/s against the floor of 10^7 per core)')
    print(f'{"config":<12}{"dt_s":>7}{"climbs":>8}{"numpy /s":>10}{"compiled /s":>13}'
          f'{"ratio":>7}{"Msteps/s":>10}{"floor":>7}  results')
    ratios = []
    for config in configs:
        r = engines_on_same_climbs(config, args.climbs or config.chunk_size, seed=1)
        ratio = r['compiled']['per_s'] / r['numpy']['per_s']
        ratios.append(ratio)
        same = ('identical' if r['identical'] else
                f'max |delta_E difference| {r["max_dE_diff"]:.1e} J')
        print(f'{config.name:<12}{config.fixed.get("dt_s", 0.0025):>7g}{r["climbs"]:>8}'
              f'{r["numpy"]["per_s"]:>10.0f}{r["compiled"]["per_s"]:>13.0f}{ratio:>7.1f}'
              f'{r["compiled"]["steps_per_s"] / 1e6:>10.2f}'
              f'{r["compiled"]["steps_per_s"] / FLOOR_STEPS_PER_S:>7.0%}  {same}', flush=True)
    print(f'target: compiled at least {TARGET_RATIO:g}x numpy per core: '
          f'{"met" if min(ratios) >= TARGET_RATIO else "MISSED"} '
          f'({", ".join(f"{x:.1f}x" for x in ratios)})')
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
    total_wall = total_climbs = total_fly = total_steps = 0.0
    workers = args.workers or os.cpu_count() or 1
    print(f'\nfull sweeps on the {args.engine} engine, a local cluster of {workers} workers')
    print(f'{"full sweep":<12}{"climbs":>9}{"wall s":>8}{"fly s":>7}{"bag s":>7}'
          f'{"climbs/s":>10}{"s/climb":>10}{"peak MB":>9}{"bag MB":>8}{"chunks MB":>10}'
          f'{"floor":>7}')
    try:
        for name, config in zip(SHIPPED, configs, strict=True):
            out = root / config.name
            shutil.rmtree(out, ignore_errors=True)
            r = full_sweep(CONFIGS_DIR / name, out, args.workers, args.engine)
            total_wall += r['wall_s']
            total_climbs += r['climbs']
            total_fly += r['fly_s']
            total_steps += r['steps']
            floor = r['steps'] / r['fly_s'] / workers / FLOOR_STEPS_PER_S
            print(f'{config.name:<12}{r["climbs"]:>9,}{r["wall_s"]:>8.1f}{r["fly_s"]:>7.1f}'
                  f'{r["bag_s"]:>7.1f}{r["climbs"] / r["wall_s"]:>10.0f}'
                  f'{r["wall_s"] / r["climbs"]:>10.2e}{r["peak_tree_mb"]:>9.0f}'
                  f'{r["bag_mb"]:>8.0f}{r["chunks_mb"]:>10.0f}{floor:>7.0%}', flush=True)
    finally:
        if args.keep is None:
            shutil.rmtree(root, ignore_errors=True)
    largest = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    paper_s = PAPER_S_PER_CLIMB * PAPER_SIMULATIONS
    print(f'both sweeps: {int(total_climbs):,} climbs in {total_wall:.0f} s '
          f'({total_wall / 60:.1f} min, {total_wall / total_climbs:.2e} s per climb); '
          f'largest single process {largest:.0f} MB (ru_maxrss)')
    print(f'paper: {PAPER_S_PER_CLIMB} s per climb (Simulink), about {PAPER_DATASET_H:g} h for '
          f'its dataset ({PAPER_SIMULATIONS:,} simulations x {PAPER_S_PER_CLIMB} s = '
          f'{paper_s / 3600:.1f} h); here {PAPER_S_PER_CLIMB / (total_wall / total_climbs):.0f} '
          'times faster per climb')
    estimate = total_wall / total_climbs * PAPER_SIMULATIONS
    print(f'the paper\'s {PAPER_SIMULATIONS:,} climbs at this rate: about {estimate:.0f} s wall '
          f'({total_fly / total_climbs * PAPER_SIMULATIONS:.0f} s of it flying); climb-steps '
          f'{total_steps / total_fly / workers / 1e6:.2f} M/s per worker while flying '
          f'({total_steps / total_fly / workers / FLOOR_STEPS_PER_S:.0%} of the floor)')
    print(f'target: both full sweeps in at most {TARGET_BOTH_S:g} s: '
          f'{"met" if total_wall <= TARGET_BOTH_S else "MISSED"} ({total_wall:.1f} s); '
          f'the paper\'s dataset in at most {TARGET_PAPER_S:g} s: '
          f'{"met" if estimate <= TARGET_PAPER_S else "MISSED"} ({estimate:.1f} s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
