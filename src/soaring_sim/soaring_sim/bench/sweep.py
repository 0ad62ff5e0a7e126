"""Benchmark of the sweeps: the batch engine against the one-at-a-time loop, then the full
shipped sweeps with wall time, climbs per second and peak memory, beside the paper's 0.02 s
per climb and about 4 h for its dataset.

    bench_sweep                        # both parts
    bench_sweep --no-full              # only the batch / loop ratio
    bench_sweep --step-study           # only the step-size study behind dt_s (a few minutes)

The full sweeps run as the ``sweep`` command in a child process (a local Dask cluster, one
worker per core); peak memory is the largest summed RSS of that process and its workers,
sampled every 0.2 s with psutil, and the largest single process (ru_maxrss).
"""

from __future__ import annotations

import argparse
import json
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import psutil

from soaring_common.cli import OneLineParser
from soaring_sim.core.batch import fly_batch
from soaring_sim.core.climb import fly_climb
from soaring_sim.sweep.config import SweepConfig, load_sweep_config
from soaring_sim.sweep.step_study import format_study, grid_points, point_config, step_study

CONFIGS_DIR = Path(__file__).resolve().parents[4] / 'configs'
SHIPPED = ('pennycuick.yaml', 'richardson.yaml')
PAPER_S_PER_CLIMB = 0.02
PAPER_DATASET_H = 4.0
PAPER_SIMULATIONS = 311_040 + 373_248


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


def full_sweep(path: Path, out: Path, workers: int | None) -> dict[str, float]:
    """Run ``sweep`` on a shipped config in a child process; wall time and peak memory."""
    argv = [sys.executable, '-m', 'soaring_sim.sweep.command', str(path), '--out', str(out)]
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
    return {'wall_s': wall_s, 'fly_s': summary['fly_s'], 'bag_s': summary['bag_s'],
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
    parser = OneLineParser(prog='bench_sweep', description=__doc__,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--climbs', type=int, default=300,
                        help='climbs of the loop / batch comparison per config (default 300)')
    parser.add_argument('--no-full', action='store_true', help='skip the full sweeps')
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
    print('climbs per second on one core: fly_climb one at a time and fly_batch on the same '
          'random grid points, then fly_batch on a chunk\'s worth of random points holding them')
    print(f'{"config":<12}{"dt_s":>7}{"climbs":>8}{"loop /s":>9}{"batch /s":>10}{"ratio":>7}'
          f'{"chunk":>7}{"batch /s":>10}{"ratio":>7}')
    for config in configs:
        r = loop_against_batch(config, args.climbs, seed=1)
        print(f'{config.name:<12}{config.fixed.get("dt_s", 0.0025):>7g}{r["climbs"]:>8}'
              f'{r["loop_per_s"]:>9.1f}{r["batch_per_s"]:>10.0f}'
              f'{r["batch_per_s"] / r["loop_per_s"]:>7.0f}{r["chunk"]:>7}'
              f'{r["chunk_per_s"]:>10.0f}{r["chunk_per_s"] / r["loop_per_s"]:>7.0f}', flush=True)
    if args.no_full:
        return 0
    root = args.keep or Path(tempfile.mkdtemp(prefix='bench_sweep-'))
    total_wall = total_climbs = 0.0
    print(f'\n{"full sweep":<12}{"climbs":>9}{"wall s":>8}{"fly s":>7}{"bag s":>7}'
          f'{"climbs/s":>10}{"s/climb":>10}{"peak MB":>9}{"bag MB":>8}{"chunks MB":>10}')
    try:
        for name, config in zip(SHIPPED, configs):
            out = root / config.name
            shutil.rmtree(out, ignore_errors=True)
            r = full_sweep(CONFIGS_DIR / name, out, args.workers)
            total_wall += r['wall_s']
            total_climbs += r['climbs']
            print(f'{config.name:<12}{r["climbs"]:>9,}{r["wall_s"]:>8.1f}{r["fly_s"]:>7.1f}'
                  f'{r["bag_s"]:>7.1f}{r["climbs"] / r["wall_s"]:>10.0f}'
                  f'{r["wall_s"] / r["climbs"]:>10.2e}{r["peak_tree_mb"]:>9.0f}'
                  f'{r["bag_mb"]:>8.0f}{r["chunks_mb"]:>10.0f}', flush=True)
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
    target = 600.0
    print(f'target: both full sweeps under {target / 60:.0f} min: '
          f'{"met" if total_wall < target else "MISSED"} ({np.round(total_wall, 1)} s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
