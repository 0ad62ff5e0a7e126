"""The compiled batch engine: numba flies a batch of climbs in one loop over climbs and steps.

One physics: nothing here restates the model, the ESC law or the end of a climb. ``twin(f)``
compiles ``f``'s own code object with ``numba.njit``, the project's functions it calls replaced
by their twins (inlined by numba, or, for ``rk4_step`` and ``end_checks``, by LLVM: the whole
step is one LLVM function, so LLVM computes once the sin, cos and log that several of the
model's functions take of the same angle, and merges sin and cos into sincos); so
``model.state_derivative``, ``derived.derived_rows``, ``integrator.rk4_step``,
``esc_controller.law.lift_rate_command``, ``climb.limited_lift_rate``, ``climb.end_checks``,
``batch.instant_key`` and the sample filters run compiled from the source the numpy engine,
the dynamics node and ``fly_climb`` run. What numba cannot type is given a twin of its own:

- the math namespace ``xp``: ``COMPILED_MATH['libm']``, a numba type whose methods are numba's
  scalar math (as SCALAR_MATH: the same libm calls), ``model``'s own ``_scalar_maximum`` and a
  stack into a ``State``;
- ``State``: one climb's 8 states as a value held in registers (a struct of 8 doubles), with
  the elementwise ``+`` and scalar ``*`` ``rk4_step`` uses and indexing; an (8,) array would be
  a heap allocation per right-hand side;
- ``np`` in the twins' globals: numpy itself but for ``asarray``, ``where`` and ``ndim``, which
  on one climb's floats are the float itself, a select and 0 (no 0-d arrays);
- ``Airframe``, ``LogWind``, ``Plant`` and ``EscGains``: namedtuples of their fields, whose
  properties and methods (``k_induced``, ``speed_mps``, ``rate_mps2``) are the classes' own
  functions, attached with numba's ``overload_attribute``/``overload_method``;
- ``climb.all_finite`` (an axis-0 reduction).

The kernel itself holds only the bookkeeping of ``batch.fly_batch``: the loop, ``climb.advance``'s
three lines (limit the command, one RK4 step, clip C_L) and the draws of ``batch._draw`` for
one climb. ``prange`` runs the climbs on numba's threads (``threads``; the sweep's Dask workers
use one each). The compiled code is cached next to this module (``cache=True``) under a name
that carries a hash of every twinned source, so an edit of the physics compiles afresh (about
20 s; loading the cache about 0.4 s).

The arithmetic is IEEE double without fast-math and with numba's ``error_model='numpy'``, the
libm calls are those numpy makes: the results equal the numpy engine's bit for bit. The step is
bound by those libm calls (per climb-step about 13 sincos and 5 log); numba here has no vector
math library (llvmlite's LLVM lacks the SVML patch), so they run one climb at a time.
"""

from __future__ import annotations

import collections
import dataclasses
import hashlib
import inspect
import math
import operator
import time
import types as pytypes
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

try:
    import llvmlite.binding
    import numba
    from numba import types as nbtypes
    from numba.core import cgutils
    from numba.extending import (
        intrinsic,
        models,
        overload,
        overload_attribute,
        overload_method,
        register_model,
    )
except ImportError:  # the numpy engine stays; engine_problem() says why
    numba = None

from esc_controller.law import EscGains, lift_rate_command
from soaring_common.simtime import step_time_s
from soaring_sim.core import climb, model
from soaring_sim.core.batch import (
    BatchResult,
    SampleSpec,
    _Draws,
    _empty_result,
    _with_samples,
    airspeed_floor_instants,
    all_instants,
    fly_batch,
    instant_key,
    shared_settings,
    upwind_instants,
)
from soaring_sim.core.climb import (
    END_CHECKS,
    END_REASONS,
    Plant,
    end_checks,
    initial_state,
    limited_lift_rate,
)
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES, derived_rows
from soaring_sim.core.integrator import rk4_step
from soaring_sim.core.model import (
    CL,
    GAMMA,
    N_STATES,
    PSI,
    VA,
    Airframe,
    LogWind,
    Z,
    state_derivative,
)
from wind_sensor.measurement import SOURCE_QUANTITY

ENGINES = ('compiled', 'numpy')
OWN_PACKAGES = ('soaring_sim', 'soaring_common', 'esc_controller', 'wind_sensor')
FILTER_CODES = {all_instants: 0, upwind_instants: 1, airspeed_floor_instants: 2}
"""The sample filters the kernel knows (all_instants is every instant: no call)."""
INLINE_THRESHOLD = 3000
"""LLVM's inline threshold while the kernel compiles (its default is 225)."""
COMPILE_S: dict[str, float] = {}
"""Seconds spent building the kernel in this process: 'twins' (tracing the source), 'kernel'
(compiling it, or loading numba's cache, on the first call)."""


def engine_problem() -> str | None:
    """Why the compiled engine cannot run here (one line), or None."""
    return None if numba is not None else 'numba is not installed'


def resolve_engine(name: str) -> str:
    """``name`` if it can run here, else 'numpy' for 'compiled' (ValueError for others)."""
    if name not in ENGINES:
        raise ValueError(f'engine must be one of {", ".join(ENGINES)}, got {name!r}')
    return 'numpy' if name == 'compiled' and engine_problem() else name


def _njit(func: Any = None, **options: Any) -> Any:
    """numba.njit with numpy's error model: x/0 gives inf or NaN as in the numpy engine (a
    diverging climb ends 'diverged'), not ZeroDivisionError."""
    options.setdefault('error_model', 'numpy')
    return numba.njit(**options) if func is None else numba.njit(func, **options)


def _inline(func: Any) -> Any:
    return _njit(func, inline='always')


# --- twins -------------------------------------------------------------------------------

VARIANTS = ('libm',)
"""The twins' math: 'libm', numpy's libm calls (bit for bit the numpy engine). The machinery
takes other variants (a vectorizable polynomial math was tried: see the issue's report)."""
_TWINS: dict[tuple[Any, str], Any] = {}
_SOURCES: list[str] = []
_COMPILED_NP: dict[str, pytypes.ModuleType] = {}
COMPILED_MATH: dict[str, Any] = {}


def _code_names(code: pytypes.CodeType) -> set[str]:
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, pytypes.CodeType):
            names |= _code_names(const)
    return names


def _own(value: Any) -> bool:
    return (isinstance(value, pytypes.FunctionType)
            and (value.__module__ or '').split('.')[0] in OWN_PACKAGES)


def _rebound(func: pytypes.FunctionType, defaults: bool = True,
             variant: str = 'libm') -> pytypes.FunctionType:
    """``func``'s own code object with the project's functions it names replaced by twins and
    ``np`` by the compiled numpy."""
    scope = dict(func.__globals__)
    for name in sorted(_code_names(func.__code__)):
        if _own(scope.get(name)):
            scope[name] = twin(scope[name], variant)
        elif scope.get(name) is np:
            scope[name] = _COMPILED_NP[variant]
    copy = pytypes.FunctionType(func.__code__, scope, func.__name__,
                                _compiled_defaults(func.__defaults__, variant) if defaults
                                else None, func.__closure__)
    kwdefaults = func.__kwdefaults__ if defaults else None
    copy.__kwdefaults__ = None if kwdefaults is None else dict(zip(
        kwdefaults, _compiled_defaults(tuple(kwdefaults.values()), variant), strict=True))
    copy.__qualname__, copy.__module__ = func.__qualname__, func.__module__
    _SOURCES.append(inspect.getsource(func))
    return copy


def _compiled_defaults(values: tuple | None, variant: str) -> tuple | None:
    """Default arguments with the numpy math namespace replaced by COMPILED_MATH[variant]."""
    if values is None:
        return None
    return tuple(COMPILED_MATH[variant] if value is model.NUMPY_MATH else value
                 for value in values)


def twin(func: pytypes.FunctionType, variant: str = 'libm') -> Any:
    """The numba dispatcher of ``func``'s own code in the math ``variant`` (cached), inlined
    where called."""
    if (func, variant) not in _TWINS:  # numba inlines the small ones (compiling the kernel
        # takes much longer when it inlines everything); LLVM inlines the rest
        how = _njit if func in (rk4_step, end_checks) else _inline
        _TWINS[func, variant] = how(_rebound(func, variant=variant))
    return _TWINS[func, variant]


def _twin_type(cls: type, skip: Sequence[str] = ()) -> type:
    """A namedtuple of ``cls``'s dataclass fields, with ``cls``'s properties and methods."""
    names = [f.name for f in dataclasses.fields(cls) if f.name not in skip]
    nt = collections.namedtuple(f'{cls.__name__}Twin', names)
    for name, member in vars(cls).items():
        if isinstance(member, property):
            _attach(nt, name, member.fget, overload_attribute)
        elif isinstance(member, pytypes.FunctionType) and not name.startswith('_'):
            _attach(nt, name, member, overload_method)
    return nt


def _attach(nt: type, name: str, func: pytypes.FunctionType, how: Callable) -> None:
    impl = _rebound(func, defaults=False)
    args = ', '.join(func.__code__.co_varnames[:func.__code__.co_argcount])
    scope: dict[str, Any] = {'nt': nt, 'impl': impl}
    exec(f'def typer({args}):\n'  # the typing function must name the arguments as impl does
         f'    if getattr({func.__code__.co_varnames[0]}, "instance_class", None) is nt:\n'
         f'        return impl\n', scope)
    how(nbtypes.BaseNamedTuple, name, inline='always')(scope['typer'])


# --- State: one climb's state, by value -----------------------------------------------------

class StateType(nbtypes.Type if numba is not None else object):  # type: ignore[misc]
    def __init__(self) -> None:
        super().__init__(name='SoaringState')


def _build_state_type() -> Any:
    state = StateType()
    rows = nbtypes.UniTuple(nbtypes.float64, N_STATES)

    @register_model(StateType)
    class _StateModel(models.StructModel):
        def __init__(self, dmm, fe_type):  # noqa: ANN001
            super().__init__(dmm, fe_type, [('v', rows)])

    @intrinsic
    def make_state(typingctx, values):  # noqa: ANN001, ANN202
        if not (isinstance(values, nbtypes.UniTuple) and values.count == N_STATES):
            return None

        def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
            cast = [context.cast(builder, builder.extract_value(args[0], i), values.dtype,
                                 nbtypes.float64) for i in range(N_STATES)]
            s = cgutils.create_struct_proxy(state)(context, builder)
            s.v = context.make_tuple(builder, rows, cast)
            return s._getvalue()
        return state(values), codegen

    @intrinsic
    def state_rows(typingctx, s):  # noqa: ANN001, ANN202
        if s is not state:
            return None

        def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
            return cgutils.create_struct_proxy(state)(context, builder, value=args[0]).v
        return rows(s), codegen

    src = ', '.join(f'a[{i}] {{op}} b[{i}]' for i in range(N_STATES))
    scope = {'make_state': make_state, 'state_rows': state_rows}
    exec('def add(a, b):\n    a, b = state_rows(a), state_rows(b)\n'
         f'    return make_state(({src.format(op="+")}))\n'
         'def scale(a, b):\n    b = state_rows(b)\n'
         f'    return make_state(({", ".join(f"a * b[{i}]" for i in range(N_STATES))}))\n',
         scope)
    add, scale = scope['add'], scope['scale']

    @overload(operator.add, inline='always')
    def _add(a, b):  # noqa: ANN001, ANN202
        if a is state and b is state:
            return add
        return None

    @overload(operator.mul, inline='always')
    def _mul(a, b):  # noqa: ANN001, ANN202
        if isinstance(a, (nbtypes.Float, nbtypes.Integer)) and b is state:
            return scale
        if a is state and isinstance(b, (nbtypes.Float, nbtypes.Integer)):
            return lambda a, b: scale(b, a)
        return None

    @overload(operator.getitem, inline='always')
    def _getitem(s, i):  # noqa: ANN001, ANN202
        if s is state:
            return lambda s, i: state_rows(s)[i]
        return None

    rows_but_cl = ', '.join('value' if i == CL else f'r[{i}]' for i in range(N_STATES))
    exec(f'def with_cl(s, value):\n    r = state_rows(s)\n    return make_state(({rows_but_cl}))\n',
         scope)

    all_finite = 'def all_finite(x):\n    r = state_rows(x)\n    return ' + ' and '.join(
        f'math.isfinite(r[{i}])' for i in range(N_STATES)) + '\n'
    scope['math'] = math
    exec(all_finite, scope)
    return state, make_state, state_rows, _inline(scope['all_finite']), _inline(scope['with_cl'])


class CompiledMath:
    """The compiled math namespace of one variant: a numba type whose methods (the fields of
    model.MathNamespace) are inlined into the caller, so that LLVM sees, shares and vectorizes
    the math (a namedtuple of dispatchers would leave calls)."""

    def __init__(self, variant: str) -> None:
        self.variant = variant


_MATH_TYPES: dict[str, Any] = {}


def _math_namespace(variant: str, methods: dict[str, Callable]) -> CompiledMath:
    from numba.core.imputils import lower_constant
    from numba.extending import typeof_impl

    if not _MATH_TYPES:
        @typeof_impl.register(CompiledMath)
        def _typeof(value, c):  # noqa: ANN001, ANN202
            return _MATH_TYPES[value.variant]

    class CompiledMathType(nbtypes.Type):  # one class per variant: methods are per class
        def __init__(self) -> None:
            super().__init__(name=f'CompiledMath({variant})')

    register_model(CompiledMathType)(models.OpaqueModel)

    @lower_constant(CompiledMathType)
    def _constant(context, builder, ty, value):  # noqa: ANN001, ANN202
        return context.get_dummy_value()

    math_type = _MATH_TYPES[variant] = CompiledMathType()
    for name in (f.name for f in dataclasses.fields(model.MathNamespace)):
        _math_method(math_type, name, _njit(methods[name]))
    return CompiledMath(variant)


def _math_method(math_type: Any, name: str, function: Any) -> None:
    args = ', '.join(function.py_func.__code__.co_varnames[
        :function.py_func.__code__.co_argcount])
    scope: dict[str, Any] = {'function': function, 'math_type': math_type}
    exec(f'def typer(xp, {args}):\n'
         f'    if xp is math_type:\n'
         f'        return lambda xp, {args}: function({args})\n', scope)
    overload_method(type(math_type), name)(scope['typer'])  # LLVM inlines it


def _calling(function: Any) -> Callable:
    return lambda a, b: function(a, b)


def _build_twins() -> None:
    global AirframeTwin, LogWindTwin, PlantTwin, GainsTwin
    global _state_type, make_state, state_rows, with_cl

    _state_type, make_state, state_rows, finite, with_cl = _build_state_type()

    shim = pytypes.ModuleType('soaring_sim_compiled_numpy')
    shim.__dict__.update({k: v for k, v in vars(np).items() if not k.startswith('__')})
    shim.asarray = _inline(lambda a, dtype=None: a)  # one climb: its float as it is
    shim.where = _inline(lambda c, a, b: a if c else b)
    shim.ndim = _inline(lambda a: 0)
    _COMPILED_NP['libm'] = shim

    functions = {
        'libm': {'sin': lambda a: math.sin(a), 'cos': lambda a: math.cos(a),
                 'log': lambda a: math.log(a), 'sqrt': lambda a: math.sqrt(a)},
    }
    for variant in VARIANTS:
        COMPILED_MATH[variant] = _math_namespace(variant, functions[variant] | {
            'maximum': _calling(twin(model._scalar_maximum, variant)),
            'asarray': lambda a: float(a), 'stack_state': lambda rows, like: make_state(rows)})
    for variant in VARIANTS:
        _TWINS[climb.all_finite, variant] = finite
    AirframeTwin = _twin_type(Airframe, skip=('name',))
    LogWindTwin = _twin_type(LogWind)
    PlantTwin = _twin_type(Plant)
    GainsTwin = _twin_type(EscGains)
    _overload_vehicle_rhs()


def vehicle_rhs(xs: Any, held: Any) -> Any:
    """The vehicle's xdot under a held lift-rate command (roll rate 0), as ``climb.advance``
    steps it, ``held`` = (command, airframe, wind); compiled only (an overload: a dispatcher
    passed to ``rk4_step`` as a value would keep the kernel out of numba's cache)."""
    raise NotImplementedError('vehicle_rhs runs in the compiled kernel only')


def _overload_vehicle_rhs() -> None:
    _overload_rhs(vehicle_rhs, twin(state_derivative))


def _overload_rhs(rhs: Callable, derivative: Any) -> None:
    @overload(rhs)
    def _rhs(xs, held):  # noqa: ANN001, ANN202
        def impl(xs, held):  # noqa: ANN001, ANN202
            return derivative(xs, 0.0, held[0], held[1], held[2])  # xp: COMPILED_MATH
        return impl


# --- the kernel -----------------------------------------------------------------------------

_N_CHECKS = 5
_E, _N = DERIVED_NAMES.index('E'), DERIVED_NAMES.index('n')


def _kernel_source(variant: str) -> Callable:
    """The kernel of a math ``variant``, its globals (the twins it calls) set; numba resolves
    them at compile time. It is a module-level function, not a closure: numba keys a closure's
    cache entry by its pickled cells, which differ from process to process."""
    global derived, rk4, law, limit, checks, stamp, key, upwind, floor_ok
    global Afr, Wnd, Plt, Gns, c0, c1, c2, c3, c4
    check_codes = tuple(END_REASONS.index(name) + 1 for name in END_CHECKS)
    assert len(check_codes) == _N_CHECKS
    derived, rk4, law, limit, checks = (twin(derived_rows), twin(rk4_step),
                                        twin(lift_rate_command), twin(limited_lift_rate),
                                        twin(end_checks))
    stamp, key = twin(step_time_s), twin(instant_key)
    upwind, floor_ok = twin(upwind_instants), twin(airspeed_floor_instants)
    Afr, Wnd, Plt, Gns = AirframeTwin, LogWindTwin, PlantTwin, GainsTwin
    c0, c1, c2, c3, c4 = check_codes
    body, wrapper = _fly_climb, _fly_parallel_libm
    sources = [*sorted(set(_SOURCES)), inspect.getsource(_kernel_source),
               inspect.getsource(body), inspect.getsource(wrapper),
               inspect.getsource(_build_state_type),
               inspect.getsource(_build_twins), inspect.getsource(_math_namespace),
               inspect.getsource(_math_method)]
    digest = hashlib.sha256('\n'.join(sources).encode()).hexdigest()[:16]
    part = pytypes.FunctionType(body.__code__, globals(), f'fly_part_{variant}_{digest}')
    part.__qualname__, part.__module__ = part.__name__, __name__
    globals()[f'fly_part_{variant}'] = _njit(part, nogil=True)  # no parfor pass: it trips
    kernel = pytypes.FunctionType(wrapper.__code__, globals(), f'fly_kernel_{variant}_{digest}')
    kernel.__qualname__, kernel.__module__ = kernel.__name__, __name__  # on inlined tuples
    return _njit(kernel, parallel=True, cache=True, nogil=True)


def _fly_parallel_libm(x0, m_kg, S_m2, AR, CD0, oswald_e, VW_ref, scale, omega, a1, a2,  # noqa
                       phase, floor, ids, z_ref_m, h0_m, dt_s, CL_lo, CL_hi, V_min, t_max, source,
                       filter_code, resamples, seed, every, filter_first, delta_E, n_max,
                       CL_min, CL_max, t_f, end_code, steps, any_passing, drawn_passing,
                       t_draw, Va_draw, gamma_draw, psi_draw, z_draw):
    """Fly climbs x0[:, i] on numba's threads, writing their results at i (see
    fly_batch_compiled): one climb at a time."""
    for part in numba.prange(x0.shape[1]):
        fly_part_libm(part, x0, m_kg, S_m2, AR, CD0, oswald_e, VW_ref, scale, omega, a1, a2,
                      phase, floor, ids, z_ref_m, h0_m, dt_s, CL_lo, CL_hi, V_min, t_max, source,
                      filter_code, resamples, seed, every, filter_first, delta_E, n_max,
                      CL_min, CL_max, t_f, end_code, steps, any_passing, drawn_passing,
                      t_draw, Va_draw, gamma_draw, psi_draw, z_draw)


def _fly_climb(part, x0, m_kg, S_m2, AR, CD0, oswald_e, VW_ref, scale, omega, a1, a2, phase,  # noqa
                floor, ids,
                z_ref_m, h0_m, dt_s, CL_lo, CL_hi, V_min, t_max, source, filter_code,
                resamples, seed, every, filter_first,
                delta_E, n_max, CL_min, CL_max, t_f, end_code, steps,
                any_passing, drawn_passing, t_draw, Va_draw, gamma_draw, psi_draw, z_draw):
    """Fly climb i = part (see fly_batch_compiled)."""
    for i in range(part, part + 1):
        airframe = Afr(m_kg[i], S_m2[i], AR[i], CD0[i], oswald_e[i])
        wind = Wnd(VW_ref[i], z_ref_m, h0_m, scale[i])
        plant = Plt(airframe, wind, dt_s, CL_lo, CL_hi, V_min, t_max)
        gains = Gns(omega[i], a1[i], a2[i], phase[i])
        x = make_state((x0[0, i], x0[1, i], x0[2, i], x0[3, i], x0[4, i], x0[5, i], x0[6, i],
                        x0[7, i]))
        E0 = derived(x, airframe, wind)[_E]
        best_any = np.zeros(resamples, dtype=np.uint64)
        best_passing = np.zeros(resamples, dtype=np.uint64)
        lo, hi, top = np.inf, -np.inf, -np.inf
        code = 0
        k = 0
        while True:
            d = derived(x, airframe, wind)
            top = np.maximum(top, d[_N])
            lo = np.minimum(lo, x[CL])
            hi = np.maximum(hi, x[CL])
            if resamples and (k % every == 0 or code != 0):
                if filter_code == 0:
                    passes = True
                elif filter_code == 1:
                    passes = upwind(x, d, plant, floor[i])
                else:
                    passes = floor_ok(x, d, plant, floor[i])
                any_passing[i] |= passes
                for r in range(resamples):
                    kr = key(np.uint64(seed), ids[i], np.uint64(k), np.uint64(r + 1))
                    take = False
                    if kr > best_any[r]:
                        best_any[r] = kr
                        drawn_passing[i, r] = passes
                        take = not filter_first
                    if passes and kr > best_passing[r]:
                        best_passing[r] = kr
                        take = take or filter_first
                    if take:
                        t_draw[i, r] = stamp(k, dt_s)
                        Va_draw[i, r] = x[VA]
                        gamma_draw[i, r] = x[GAMMA]
                        psi_draw[i, r] = x[PSI]
                        z_draw[i, r] = x[Z]
            if code != 0:
                delta_E[i] = d[_E] - E0
                t_f[i] = stamp(k, dt_s)
                end_code[i] = code
                steps[i] = k
                n_max[i], CL_min[i], CL_max[i] = top, lo, hi
                break
            u = law(stamp(k, dt_s), d[source], gains)
            u_CL = limit(x, u, plant)  # climb.advance: limit, RK4, clip
            x_next = rk4(vehicle_rhs, x, dt_s, (u_CL, airframe, wind))
            x_next = with_cl(x_next, np.minimum(np.maximum(x_next[CL], CL_lo), CL_hi))
            hit = checks(x, x_next, stamp(k + 1, dt_s), plant)  # later ones take precedence
            code = 0
            if hit[0]:
                code = c0
            if hit[1]:
                code = c1
            if hit[2]:
                code = c2
            if hit[3]:
                code = c3
            if hit[4]:
                code = c4
            x = x_next
            k += 1




fly_part_libm: Any = None
"""The dispatcher of one climb's flight (set by ``_kernel_source``; the kernel calls it)."""
_KERNEL: dict[str, Any] = {}


def kernel(variant: str = 'libm') -> Any:
    """The kernel's dispatcher in a math ``variant``, its twins built (numba compiles or
    loads it on first call: ``warm_up``)."""
    if variant not in _KERNEL:
        problem = engine_problem()
        if problem:
            raise RuntimeError(f'the compiled engine cannot run: {problem}')
        began = time.perf_counter()
        # LLVM's inliner, at its default threshold, keeps rk4_step (the four right-hand
        # sides) a call: the sin, cos and log the step's derived quantities share with its
        # first right-hand side are then worked out twice. A higher threshold inlines it (about
        # 15% faster, same code semantics). A process-wide LLVM option: it holds for numba's
        # later compiles in this process too, which only inline more.
        llvmlite.binding.set_option('', f'-inline-threshold={INLINE_THRESHOLD}')
        if not _TWINS:
            _build_twins()
        _KERNEL[variant] = _kernel_source(variant)
        COMPILE_S['twins'] = COMPILE_S.get('twins', 0.0) + time.perf_counter() - began
    return _KERNEL[variant]


def warm_up(variant: str = 'libm') -> float:
    """Compile (or load from numba's cache) the kernel of ``variant`` with a one-climb batch;
    its seconds."""
    if f'kernel_{variant}' not in COMPILE_S:
        began = time.perf_counter()
        fly_batch_compiled([ClimbConfig(dt_s=0.05, t_max_s=0.2)],
                           samples=SampleSpec(resamples=1, every_steps=1), variant=variant)
        COMPILE_S[f'kernel_{variant}'] = time.perf_counter() - began
    return COMPILE_S[f'kernel_{variant}']


def fly_batch_compiled(configs: Sequence[ClimbConfig], *, climb_ids: np.ndarray | None = None,
                       samples: SampleSpec | None = None,
                       sample_floor_mps: np.ndarray | None = None,
                       threads: int | None = None, variant: str = 'libm') -> BatchResult:
    """``batch.fly_batch`` on the compiled kernel: the same arguments and result; ``threads``
    (default: numba's current count) run the climbs in parallel."""
    if not configs:
        raise ValueError('no climbs to fly')
    if samples is not None and samples.keep not in FILTER_CODES:
        raise ValueError(f'the compiled engine knows the sample filters '
                         f'{", ".join(f.__name__ for f in FILTER_CODES)}')
    shared = shared_settings(configs)
    count = len(configs)
    ids = np.arange(count, dtype=np.uint64) if climb_ids is None else np.asarray(
        climb_ids, dtype=np.uint64)
    airframes: dict[tuple, Airframe] = {}  # ClimbConfig.airframe of species and overrides

    def airframe_of(c: ClimbConfig) -> Airframe:
        key = (c.species, c.m_kg, c.S_m2, c.AR)
        if key not in airframes:
            airframes[key] = c.airframe()
        return airframes[key]

    frames = [airframe_of(c) for c in configs]

    def column(values: Any) -> np.ndarray:
        return np.ascontiguousarray(np.array(values, dtype=np.float64))

    result = _empty_result(ids, samples)
    resamples = samples.resamples if samples else 0
    draws = _Draws.empty(count, resamples)
    floor = (np.zeros(count) if sample_floor_mps is None
             else column(np.broadcast_to(sample_floor_mps, (count,))))
    end_code = np.zeros(count, dtype=np.int64)
    VW = column([c.VW_ref_mps for c in configs])
    run = kernel(variant)
    previous = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    try:
        run(np.ascontiguousarray(np.stack([initial_state(c) for c in configs], axis=1)),
            column([a.m_kg for a in frames]), column([a.S_m2 for a in frames]),
            column([a.AR for a in frames]), column([a.CD0 for a in frames]),
            column([a.oswald_e for a in frames]), VW, column(LogWind(
                VW_ref_mps=VW, z_ref_m=shared.z_ref_m, h0_m=shared.h0_m).shear_scale_mps),
            column([c.omega_radps for c in configs]), column([c.a1 for c in configs]),
            column([c.a2 for c in configs]), column([c.dither_phase_deg for c in configs]),
            floor, ids,
            float(shared.z_ref_m), float(shared.h0_m), float(shared.dt_s),
            float(shared.CL_min), float(shared.CL_max), float(shared.V_min_mps),
            float(shared.t_max_s), DERIVED_NAMES.index(SOURCE_QUANTITY[shared.objective]),
            FILTER_CODES[samples.keep] if samples else 0, resamples,
            int(samples.seed) if samples else 0, int(samples.every_steps) if samples else 1,
            bool(samples and samples.order == 'filter_then_draw'),
            result.delta_E_J, result.n_max, result.CL_min, result.CL_max, result.t_f_s,
            end_code, result.steps, result.any_passing, result.drawn_passing,
            draws.values['t_s'], draws.values['V_a'], draws.values['gamma'],
            draws.values['psi'], draws.values['z'])
    finally:
        numba.set_num_threads(previous)
    result.end_code = end_code.astype(np.int8)
    return _with_samples(result, draws if samples else None, samples, VW, shared)


def fly_batch_with(engine: str, configs: Sequence[ClimbConfig], *, threads: int | None = None,
                   **kwargs: Any) -> BatchResult:
    """``fly_batch`` on ``engine`` ('compiled' or 'numpy'; 'compiled' falls back to numpy
    where numba is missing); ``threads`` is the compiled kernel's (the numpy engine runs on
    one)."""
    if resolve_engine(engine) == 'compiled':
        return fly_batch_compiled(configs, threads=threads, **kwargs)
    return fly_batch(configs, **kwargs)
