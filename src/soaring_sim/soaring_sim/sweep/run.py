"""The sweep engine: fly the chunks a sweep directory lacks, here or on Dask, then its bag.

``run_sweep`` plans the chunks (soaring_sim.sweep.chunks), flies those without a finished file
(a killed sweep resumes from its finished chunks), writes each as it comes in, and once all are
there assembles ``DIR/bag`` (soaring_sim.sweep.assembly). Chunks fly one after another in this
process, or on a dask.distributed cluster: by default a LocalCluster of this machine.
"""

from __future__ import annotations

import logging
import os
import sys
import time
import uuid
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from soaring_sim.core.compiled import KERNELS, resolve_engine, warm_up
from soaring_sim.sweep.assembly import BagAssembly
from soaring_sim.sweep.bag import read_sweep
from soaring_sim.sweep.chunks import (
    DEFAULT_ENGINE,
    FLYING_S,
    Chunk,
    SweepError,
    chunk_path,
    fly_chunk,
    missing_chunks,
    plan_chunks,
    prepare_dir,
    read_chunk,
    write_chunk,
)
from soaring_sim.sweep.config import SweepConfig
from soaring_sim.sweep.grid_sample import GridSample
from soaring_sim.sweep.selection import Counts

__all__ = ['Chunk', 'GridSample', 'SweepError', 'SweepOutcome', 'chunk_path', 'dask_client',
           'fly_chunk', 'missing_chunks', 'plan_chunks', 'prepare_dir', 'read_chunk',
           'read_sweep', 'run_chunks', 'run_sweep']


Progress = Callable[[Chunk], None]
"""Called in this process after each chunk is written."""
Arrival = Callable[[Chunk, dict], None]
"""Called in this process with each chunk's arrays once its file is written."""


def run_chunks(config: SweepConfig, out_dir: Path, chunks: Sequence[Chunk], *,
               client: Any = None, done: Progress | None = None,
               engine: str = DEFAULT_ENGINE, arrived: Arrival | None = None) -> None:
    """Fly and write ``chunks`` on the batch ``engine``: here one after another, or on
    ``client`` (a dask.distributed Client); each written chunk goes to ``arrived`` with its
    arrays, then to ``done``. Ctrl-C stops them; the files written so far stay."""
    report = done or (lambda _: None)
    take = arrived or (lambda chunk, arrays: None)
    if client is None:
        for chunk in chunks:
            arrays = fly_chunk(config, chunk, engine)
            write_chunk(chunk_path(out_dir, config, chunk), arrays)
            take(chunk, arrays)
            report(chunk)
        return
    from dask.distributed import as_completed

    if resolve_engine(engine) in KERNELS:  # compile (or load) here once: the workers then
        warm_up(resolve_engine(engine))  # load numba's cache instead of each compiling it
    futures = {client.submit(fly_chunk, config, c, engine, key=_task_key(config, c)): c
               for c in chunks}
    try:
        for future in as_completed(futures):
            chunk = futures[future]
            arrays = future.result()
            write_chunk(chunk_path(out_dir, config, chunk), arrays)
            future.release()
            take(chunk, arrays)
            report(chunk)
    finally:
        client.cancel(list(futures), force=True)


def _task_key(config: SweepConfig, chunk: Chunk) -> str:
    return f'fly_chunk-{config.name}-{chunk.name(config)}-{uuid.uuid4().hex[:12]}'


@contextmanager
def dask_client(*, scheduler: str | None = None, workers: int | None = None,
                in_process: bool = False) -> Iterator[Any]:
    """A dask.distributed Client: on ``scheduler`` when given, else on a LocalCluster of
    ``workers`` single-threaded workers (default: one per core), without dashboard and with the
    worker logs silenced: worker processes, or with ``in_process`` worker threads of this
    process (for an engine that runs without the GIL and may be called from several threads at
    once, the vector kernel: no worker process to start, the kernel loaded once, the chunks'
    arrays not pickled)."""
    import dask
    from dask.distributed import Client, LocalCluster

    for name in ('distributed', 'tornado', 'asyncio'):
        logging.getLogger(name).setLevel(logging.CRITICAL)
    if scheduler is not None:
        client = Client(scheduler, timeout='20s')
        try:
            yield client
        finally:
            client.close()
        return
    # Dask sets MALLOC_TRIM_THRESHOLD_ in its workers, which stops glibc from raising its mmap
    # threshold: every (8, N) temporary of the batch engine is then mmapped afresh, and the
    # workers fly about 1.4 times slower than this process. They get the default malloc here.
    spawn_env = {k: v for k, v in dask.config.get('distributed.nanny.pre-spawn-environ',
                                                  {}).items() if k != 'MALLOC_TRIM_THRESHOLD_'}
    with dask.config.set({'distributed.nanny.pre-spawn-environ': spawn_env}):
        # No dashboard; the scheduler's own HTTP server (always started) on a free loopback
        # port rather than 8787, so that runs side by side neither collide nor warn.
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                               processes=not in_process, dashboard_address=None,
                               scheduler_kwargs={'dashboard_address': '127.0.0.1:0'},
                               silence_logs=logging.CRITICAL, worker_dashboard_address=None)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def progress_bar(chunks: Sequence[Chunk], label: str) -> tuple[Any, Progress]:
    """A tqdm bar over the chunks, with climbs per second; (bar, callback)."""
    from tqdm import tqdm

    bar = tqdm(total=len(chunks), desc=label, unit='chunk', file=sys.stderr, disable=None,
               dynamic_ncols=True)
    started = time.perf_counter()
    flown = [0]

    def done(chunk: Chunk) -> None:
        flown[0] += len(chunk)
        rate = flown[0] / max(time.perf_counter() - started, 1e-9)
        bar.set_postfix_str(f'{rate:,.0f} climbs/s', refresh=False)
        bar.update(1)

    return bar, done


@dataclass(kw_only=True)
class SweepOutcome:
    """What one run of a sweep did: counts (None if it stopped before the bag)."""

    bag: Path | None
    counts: Counts | None
    chunks: int
    flown: list[Chunk]
    fly_s: float
    flying_s: float = 0.0
    """Seconds the workers spent flying the chunks of this run, summed over workers."""
    bag_s: float = 0.0
    messages: dict[str, int] | None = None


def run_sweep(config: SweepConfig, out_dir: Path, *, limit: int | None = None,
              sample: GridSample | None = None, client: Any = None,
              max_chunks: int | None = None, progress: bool = True,
              engine: str = DEFAULT_ENGINE) -> SweepOutcome:
    """Fly the chunks ``out_dir`` lacks (at most ``max_chunks`` this run) on the batch
    ``engine``, then, once all are there, write ``out_dir/bag``: of the whole grid, its first
    ``limit`` combinations or a grid ``sample`` (per species-objective; see plan_chunks).
    ``client``: a dask.distributed Client, or None for here."""
    chunks = plan_chunks(config, limit, sample)
    prepare_dir(out_dir, config, sample)
    missing = missing_chunks(out_dir, config, chunks)
    todo = missing if max_chunks is None else missing[:max_chunks]
    started = time.perf_counter()
    flown: list[Chunk] = []
    bar, tick = (progress_bar(todo, config.name) if progress and todo else (None, None))

    def done(chunk: Chunk) -> None:
        flown.append(chunk)
        if tick is not None:
            tick(chunk)

    # the bag is written while the chunks fly when this run flies every chunk still missing
    streamed = (BagAssembly(config, out_dir, chunks, limit, sample, coming=todo)
                if len(todo) == len(missing) else None)
    flying = [0.0]

    def arrived(chunk: Chunk, arrays: dict) -> None:
        flying[0] += float(arrays[FLYING_S])
        if streamed is not None:
            streamed.offer(chunk, arrays)

    try:
        run_chunks(config, out_dir, todo, client=client, done=done, engine=engine,
                   arrived=arrived)
    except BaseException:
        if streamed is not None:
            streamed.abort()
        raise
    finally:
        if bar is not None:
            bar.close()
    fly_s = time.perf_counter() - started
    flying_s = flying[0]
    if missing_chunks(out_dir, config, chunks):
        if streamed is not None:
            streamed.abort()
        return SweepOutcome(bag=None, counts=None, chunks=len(chunks), flown=flown, fly_s=fly_s,
                            flying_s=flying_s)
    started = time.perf_counter()
    counts, messages = (streamed or BagAssembly(config, out_dir, chunks, limit, sample)).finish()
    return SweepOutcome(bag=out_dir / 'bag', counts=counts, chunks=len(chunks), flown=flown,
                        fly_s=fly_s, flying_s=flying_s, bag_s=time.perf_counter() - started,
                        messages=messages)
