"""The compiled batch engine's API: ``batch.fly_batch``'s arguments and result on the kernel.

numba loads here only when a batch is first flown (``kernel``), so importing this module
(``resolve_engine``, ``fly_batch_with``) costs nothing where the numpy engine runs.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np

from soaring_sim.core.batch import (
    DRAWN_STATE,
    SHARED_FIELDS,
    BatchResult,
    SampleSpec,
    _Draws,
    _empty_result,
    _with_samples,
    fly_batch,
    shared_settings,
)
from soaring_sim.core.climb import initial_state
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES
from soaring_sim.core.model import CL, GAMMA, N_STATES, PHI, PSI, VA, Airframe, LogWind, Z
from wind_sensor.measurement import SOURCE_QUANTITY

ENGINES = ('vector', 'compiled', 'numpy')
"""The batch engines: the vector kernel (lanes of climbs, soaring_sim.core.compiled.lanes), the
scalar compiled kernel (a climb at a time, libm: bit for bit the numpy engine's results where
numpy's math is libm) and the numpy engine (the reference)."""
KERNELS = ('vector', 'compiled')
INLINE_THRESHOLD = 3000
"""LLVM's inline threshold while the kernel compiles. At LLVM's default (250 at numba's -O3)
the inliner keeps rk4_step (the four right-hand sides) a call, and the sin, cos and log the
step's derived quantities share with its first right-hand side are worked out twice; at this
threshold it inlines it (about 15% faster, the same arithmetic)."""
COMPILE_S: dict[str, float] = {}
"""Seconds spent building the kernel in this process: 'twins' (tracing the source), 'kernel'
(compiling it, or loading numba's cache, on the first call)."""


@functools.cache
def engine_problem() -> str | None:
    """Why the compiled engine cannot run here (one line), or None."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return 'numba is not installed'
    return None


def resolve_engine(name: str) -> str:
    """``name`` if it can run here, else 'numpy' for a compiled one (ValueError for others)."""
    if name not in ENGINES:
        raise ValueError(f'engine must be one of {", ".join(ENGINES)}, got {name!r}')
    return 'numpy' if name in KERNELS and engine_problem() else name


_STARTING = threading.RLock()
"""Held while a kernel is built, compiled or loaded: a second thread asking for it waits."""


def kernel(which: str = 'compiled') -> Any:
    """The dispatcher of kernel ``which`` (KERNELS), its twins built (numba compiles or loads
    it on first call: ``warm_up``); safe to call from several threads."""
    with _STARTING:
        return _kernel(which)


@functools.cache
def _kernel(which: str) -> Any:
    problem = engine_problem()
    if problem:
        raise RuntimeError(f'the compiled engine cannot run: {problem}')
    began = time.perf_counter()
    if which == 'vector':
        from soaring_sim.core.compiled.lanes import build_lane_kernel as build
    else:
        from soaring_sim.core.compiled.kernel import build_kernel as build  # numba types
    dispatcher = build()
    COMPILE_S['twins'] = COMPILE_S.get('twins', 0.0) + time.perf_counter() - began
    return dispatcher


def warm_up(which: str = 'compiled') -> float:
    """Compile (or load from numba's cache) kernel ``which`` with a one-climb batch; its
    seconds (also in COMPILE_S['kernel_<which>'])."""
    name = f'kernel_{which}'
    with _STARTING:
        if name not in COMPILE_S:
            began = time.perf_counter()
            fly_batch_compiled([ClimbConfig(dt_s=0.05, t_max_s=0.2)],
                               samples=SampleSpec(resamples=1, every_steps=1), which=which)
            COMPILE_S[name] = time.perf_counter() - began
    return COMPILE_S[name]


@contextmanager
def _llvm_inline_threshold(threshold: int) -> Iterator[None]:
    """LLVM's inline threshold set to ``threshold`` for what numba compiles inside, under
    numba's compiler lock (no other compile of this process sees it), then set back.

    numba has no per-function option for it (its pass builder leaves the tuning options'
    inlining threshold unset), and llvmlite only sets LLVM's process-wide command-line option,
    which cannot be unset: once given, LLVM's inliner uses exactly its value. So it is set back
    to the value LLVM derives from numba's optimisation level (250 at -O3, 225 below)."""
    import llvmlite.binding
    from numba.core import config
    from numba.core.compiler_lock import global_compiler_lock

    default = 250 if config.OPT > 2 else 225
    with global_compiler_lock:
        llvmlite.binding.set_option('', f'-inline-threshold={threshold}')
        try:
            yield
        finally:
            llvmlite.binding.set_option('', f'-inline-threshold={default}')


COMPILE_HERE = 'SOARING_COMPILE_HERE'
"""Set in the child process that compiles the vector kernel (see ``_run``)."""


def _run(dispatcher: Any, which: str, *args: Any) -> None:
    """Call the kernel, compiling it first (or loading numba's cache) for these types with
    the inline threshold INLINE_THRESHOLD.

    The vector kernel is compiled in a child process when numba's cache lacks it, and then
    loaded from the cache here: compiled in this process it runs about 3 times slower than the
    same code loaded from the cache in another (measured with numba 0.68 and llvmlite 0.50,
    fresh and cached, in one run; the scalar kernel shows no such difference; the cause was
    not found)."""
    import numba

    signature = tuple(numba.typeof(arg) for arg in args)
    with _STARTING:
        _compiled_for(dispatcher, which, signature)
    dispatcher(*args)


def _compiled_for(dispatcher: Any, which: str, signature: tuple) -> None:
    """Compile or load kernel ``which`` for ``signature`` unless it is there (see _run)."""
    if signature in dispatcher.overloads:
        return
    if not which.endswith('vector'):  # the scalar kernels (climbs, flights)
        with _llvm_inline_threshold(INLINE_THRESHOLD):
            dispatcher.compile(signature)
        return
    if not os.environ.get(COMPILE_HERE) and not _in_cache(dispatcher, signature):
        _compile_in_child(which)
    dispatcher.compile(signature)  # its twins are inlined by numba: no threshold to raise


def _in_cache(dispatcher: Any, signature: tuple) -> bool:
    """Whether numba's cache holds the kernel for ``signature`` (numba's own index lookup;
    True where the cache cannot be asked, so that this process compiles)."""
    try:
        return dispatcher._cache.load_overload(signature, dispatcher.targetctx) is not None
    except Exception:  # a private API of numba's: any change there means compile here
        return True


def _compile_in_child(which: str) -> None:
    """Compile kernel ``which`` into numba's cache in a child process (its warm_up; flight
    kernel ``flights_<kernel>``: flight_engine's). The child names it as this process does:
    a kernel's name hashes sources, not what a process has imported (kernel.source_digest)."""
    module, kernel = (('flight_engine', which.removeprefix('flights_'))
                      if which.startswith('flights_') else ('engine', which))
    code = f'from soaring_sim.core.compiled import {module}; {module}.warm_up({kernel!r})'
    done = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          env=os.environ | {COMPILE_HERE: '1'}, check=False)
    if done.returncode != 0:
        lines = (done.stderr.strip() or 'no message').splitlines()
        raise RuntimeError(f'compiling the {which} kernel failed: {lines[-1]}')


RANGE_CLIMBS = 512
"""Climbs per task when the vector kernel runs on several threads."""


def _run_ranges(run: Any, count: int, threads: int | None, *records: Any,
                which: str = 'vector') -> None:
    """Vector kernel ``which`` (the climbs', or 'flights_vector') over climbs 0..count-1: in
    one call, or in ranges of RANGE_CLIMBS on ``threads`` threads (default: the cores) at once
    (it runs without the GIL)."""
    threads = threads or os.cpu_count() or 1
    if threads == 1 or count <= RANGE_CLIMBS:
        _run(run, which, 0, count, *records)
        return
    _run(run, which, 0, 1, *records)  # compiled or loaded before the threads start
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=threads) as pool:
        list(pool.map(lambda first: run(first, min(count, first + RANGE_CLIMBS), *records),
                      range(1, count, RANGE_CLIMBS)))


def _column(values: Any) -> np.ndarray:
    return np.ascontiguousarray(np.array(values, dtype=np.float64))


def fly_batch_compiled(configs: Sequence[ClimbConfig], *, climb_ids: np.ndarray | None = None,
                       samples: SampleSpec | None = None,
                       sample_floor_mps: np.ndarray | None = None,
                       threads: int | None = None, which: str = 'compiled') -> BatchResult:
    """``batch.fly_batch`` on compiled kernel ``which`` (KERNELS): the same arguments and
    result; ``threads`` (default: numba's current count) run the climbs in parallel."""
    if not configs:
        raise ValueError('no climbs to fly')
    shared = shared_settings(configs)
    airframes: dict[tuple, Airframe] = {}  # ClimbConfig.airframe of species and overrides

    def airframe_of(c: ClimbConfig) -> Airframe:
        key = (c.species, c.m_kg, c.S_m2, c.AR)
        if key not in airframes:
            airframes[key] = c.airframe()
        return airframes[key]

    frames = [airframe_of(c) for c in configs]
    columns = {name: _column([getattr(a, name) for a in frames]) for name in AIRFRAME_COLUMNS}
    columns |= {name: _column([getattr(c, name) for c in configs]) for name in CLIMB_COLUMNS}
    columns['x0'] = np.ascontiguousarray(np.stack([initial_state(c) for c in configs], axis=1))
    return _fly_columns(which, shared, columns, climb_ids, samples, sample_floor_mps, threads)


AIRFRAME_COLUMNS = ('m_kg', 'S_m2', 'AR', 'CD0', 'oswald_e')
CLIMB_COLUMNS = ('VW_ref_mps', 'omega_radps', 'a1', 'a2', 'dither_phase_deg', 'bias')
AIRFRAME_SETTINGS = ('species', 'm_kg', 'S_m2', 'AR', 'vehicle')
"""ClimbConfig fields that change the airframe (or the vehicle): a grid over them flies
through ``fly_batch_compiled``'s configs."""


def fly_grid_compiled(base: ClimbConfig, axes: dict[str, np.ndarray], *,
                      climb_ids: np.ndarray | None = None, samples: SampleSpec | None = None,
                      sample_floor_mps: np.ndarray | None = None, threads: int | None = None,
                      which: str = 'vector') -> BatchResult:
    """``fly_batch_compiled`` of the climbs ``base`` with each of ``axes``' fields set to the
    arrays' values (climb i: ``axes[name][i]``), built as columns, without a ClimbConfig per
    climb (a sweep chunk's thousands); the values are assumed checked (a sweep config checks
    its axes when loaded). Axes over the shared settings or the airframe fly the configs."""
    count = len(next(iter(axes.values())))
    if set(axes) & {*SHARED_FIELDS, *AIRFRAME_SETTINGS}:
        configs = [dataclasses.replace(base, **{n: v[i] for n, v in axes.items()})
                   for i in range(count)]
        return fly_batch_compiled(configs, climb_ids=climb_ids, samples=samples,
                                  sample_floor_mps=sample_floor_mps, threads=threads,
                                  which=which)
    shared = shared_settings([base])

    def column(name: str) -> np.ndarray:
        return _column(axes[name] if name in axes else np.full(count, getattr(base, name)))

    airframe = base.airframe()
    columns = {name: np.full(count, float(getattr(airframe, name))) for name in AIRFRAME_COLUMNS}
    columns |= {name: column(name) for name in CLIMB_COLUMNS}
    x0 = np.zeros((N_STATES, count))  # climb.initial_state, a column per climb
    x0[Z], x0[VA], x0[CL] = column('z0_m'), column('V0_mps'), column('CL0')
    for row, name in ((GAMMA, 'gamma0_deg'), (PSI, 'psi0_deg'), (PHI, 'phi_deg')):
        x0[row] = np.radians(column(name))  # math.radians' x * (pi / 180), the same bits
    columns['x0'] = x0
    return _fly_columns(which, shared, columns, climb_ids, samples, sample_floor_mps, threads)


def _fly_columns(which: str, shared: ClimbConfig, columns: dict[str, np.ndarray],
                 climb_ids: np.ndarray | None, samples: SampleSpec | None,
                 sample_floor_mps: np.ndarray | None, threads: int | None) -> BatchResult:
    """Fly the climbs of ``columns`` (x0 (8, N) and the per-climb settings) sharing
    ``shared``'s settings on kernel ``which``."""
    run = kernel(which)
    from soaring_sim.core.compiled.kernel import FILTER_CODES, Climbs, Results, Settings

    if samples is not None and samples.keep not in FILTER_CODES:
        raise ValueError(f'the compiled engine knows the sample filters '
                         f'{", ".join(f.__name__ for f in FILTER_CODES)}')
    count = columns['x0'].shape[1]
    ids = np.arange(count, dtype=np.uint64) if climb_ids is None else np.asarray(
        climb_ids, dtype=np.uint64)
    VW = columns['VW_ref_mps']
    climbs = Climbs(
        x0=np.ascontiguousarray(columns['x0']), ids=np.ascontiguousarray(ids),
        **{name: columns[name] for name in (*AIRFRAME_COLUMNS, *CLIMB_COLUMNS)},
        shear_scale_mps=_column(LogWind(VW_ref_mps=VW, z_ref_m=shared.z_ref_m,
                                        h0_m=shared.h0_m).shear_scale_mps),
        sample_floor_mps=(np.zeros(count) if sample_floor_mps is None
                          else _column(np.broadcast_to(sample_floor_mps, (count,)))))
    settings = Settings(
        z_ref_m=float(shared.z_ref_m), h0_m=float(shared.h0_m), dt_s=float(shared.dt_s),
        CL_min=float(shared.CL_min), CL_max=float(shared.CL_max),
        V_min_mps=float(shared.V_min_mps), t_max_s=float(shared.t_max_s),
        z_floor_m=float(shared.z_floor_m),
        source=DERIVED_NAMES.index(SOURCE_QUANTITY[shared.objective]),
        filter_code=FILTER_CODES[samples.keep] if samples else 0,
        resamples=samples.resamples if samples else 0,
        seed=int(samples.seed) if samples else 0,
        every_steps=int(samples.every_steps) if samples else 1,
        filter_first=bool(samples and samples.order == 'filter_then_draw'))
    result = _empty_result(ids, samples)
    drawn = np.zeros((1 + len(DRAWN_STATE), count, settings.resamples))
    draws = _Draws(best_any=np.zeros((count, settings.resamples), dtype=np.uint64),
                   best_passing=np.zeros((count, settings.resamples), dtype=np.uint64),
                   values={name: drawn[j] for j, name in
                           enumerate(('t_s', *(name for name, _ in DRAWN_STATE)))})
    end_code = np.zeros(count, dtype=np.int64)
    out = Results(delta_E_J=result.delta_E_J, n_max=result.n_max, CL_min=result.CL_min,
                  CL_max=result.CL_max, t_f_s=result.t_f_s, end_code=end_code,
                  steps=result.steps, any_passing=result.any_passing,
                  drawn_passing=result.drawn_passing, drawn=drawn,
                  limit_steps=result.limit_steps, J_in_phase=result.J_in_phase)
    if which == 'vector':
        _run_ranges(run, count, threads, climbs, settings, out)
    else:
        import numba

        previous = numba.get_num_threads()
        if threads is not None:
            numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
        try:
            _run(run, which, climbs, settings, out)
        finally:
            numba.set_num_threads(previous)
    result.end_code = end_code.astype(np.int8)
    return _with_samples(result, draws if samples else None, samples, VW, shared)


def fly_batch_with(engine: str, configs: Sequence[ClimbConfig], *, threads: int | None = None,
                   **kwargs: Any) -> BatchResult:
    """``fly_batch`` on ``engine`` (ENGINES; a compiled one falls back to numpy where numba is
    missing); ``threads`` is a compiled kernel's (the numpy engine runs on one)."""
    engine = resolve_engine(engine)
    if engine in KERNELS:
        return fly_batch_compiled(configs, threads=threads, which=engine, **kwargs)
    return fly_batch(configs, **kwargs)
