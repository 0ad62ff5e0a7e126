"""The numba types the twins need where the model's own objects cannot be typed.

- ``State``: one climb's 8 states as a value held in registers (a struct of 8 doubles), with
  the elementwise ``+`` and scalar ``*`` that ``integrator.rk4_step`` uses, indexing,
  ``with_cl`` (the state with another C_L) and ``all_finite``; ``choose``, a select that is
  never a branch; an (8,) array would be a heap
  allocation per right-hand side. Its arithmetic is emitted as LLVM ``fadd``/``fmul`` of
  doubles, the instructions numba emits for ``a + b`` and ``a * b`` on floats.
- ``math_namespace``: a math namespace ``xp`` (``model.MathNamespace``) as a numba type;
  ``COMPILED_MATH``'s methods are numba's scalar math (the libm calls ``model.SCALAR_MATH``
  makes), ``model``'s own ``_scalar_maximum`` and a stack into a ``State`` (the vector kernel's
  namespace: soaring_sim.core.compiled.vector_math); LLVM inlines them into the caller, so it
  sees and shares the sin, cos and log several functions take of one angle.

Importing this module registers the types with numba (numba's extension API works by
registration); soaring_sim.core.compiled imports it only when the engine first runs.
"""

from __future__ import annotations

import dataclasses
import math
import operator
from collections.abc import Callable
from typing import Any

import numba
from numba import types as nbtypes
from numba.core import cgutils
from numba.core.dispatcher import Dispatcher
from numba.core.imputils import lower_constant
from numba.extending import (
    intrinsic,
    models,
    overload,
    overload_method,
    register_model,
    typeof_impl,
)

from soaring_sim.core import model
from soaring_sim.core.model import CL, N_STATES, PHI


def njit(func: Any = None, **options: Any) -> Any:
    """numba.njit with numpy's error model: x/0 gives inf or NaN as in the numpy engine (a
    diverging climb ends 'diverged'), not ZeroDivisionError."""
    options.setdefault('error_model', 'numpy')
    return numba.njit(**options) if func is None else numba.njit(func, **options)


def inline(func: Any) -> Any:
    """``njit`` inlined by numba where it is called."""
    return njit(func, inline='always')


# --- State: one climb's state, by value -----------------------------------------------------

class StateType(nbtypes.Type):
    """The numba type of one climb's state (``STATE``, its only instance)."""

    def __init__(self) -> None:
        super().__init__(name='SoaringState')


STATE = StateType()
ROWS = nbtypes.UniTuple(nbtypes.float64, N_STATES)


@register_model(StateType)
class _StateModel(models.StructModel):
    def __init__(self, dmm, fe_type):  # noqa: ANN001
        super().__init__(dmm, fe_type, [('v', ROWS)])


def _rows_of(context: Any, builder: Any, value: Any) -> Any:
    return cgutils.create_struct_proxy(STATE)(context, builder, value=value).v


def _state_of(context: Any, builder: Any, rows: Any) -> Any:
    s = cgutils.create_struct_proxy(STATE)(context, builder)
    s.v = rows
    return s._getvalue()


def _floats(context: Any, builder: Any, values: Any, dtype: Any) -> list[Any]:
    return [context.cast(builder, builder.extract_value(values, i), dtype, nbtypes.float64)
            for i in range(N_STATES)]


@intrinsic
def make_state(typingctx, values):  # noqa: ANN001, ANN201
    """The State of an 8-tuple of numbers (cast to float64)."""
    if not (isinstance(values, nbtypes.UniTuple) and values.count == N_STATES):
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        cast = _floats(context, builder, args[0], values.dtype)
        return _state_of(context, builder, context.make_tuple(builder, ROWS, cast))
    return STATE(values), codegen


@intrinsic
def state_rows(typingctx, s):  # noqa: ANN001, ANN201
    """The 8 floats of a State, as a tuple."""
    if s is not STATE:
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        return _rows_of(context, builder, args[0])
    return ROWS(s), codegen


@intrinsic
def _add(typingctx, a, b):  # noqa: ANN001, ANN202
    if not (a is STATE and b is STATE):
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        left, right = (_rows_of(context, builder, v) for v in args)
        rows = context.make_tuple(builder, ROWS, [
            builder.fadd(builder.extract_value(left, i), builder.extract_value(right, i))
            for i in range(N_STATES)])
        return _state_of(context, builder, rows)
    return STATE(a, b), codegen


@intrinsic
def _scale(typingctx, a, s):  # noqa: ANN001, ANN202
    if not (isinstance(a, (nbtypes.Float, nbtypes.Integer)) and s is STATE):
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        factor = context.cast(builder, args[0], a, nbtypes.float64)
        rows = _rows_of(context, builder, args[1])
        return _state_of(context, builder, context.make_tuple(builder, ROWS, [
            builder.fmul(factor, builder.extract_value(rows, i)) for i in range(N_STATES)]))
    return STATE(a, s), codegen


def _with_row(row: int) -> Any:
    """An intrinsic: State ``s`` with its row ``row`` replaced by ``value``."""
    def typer(typingctx, s, value):  # noqa: ANN001, ANN202
        if not (s is STATE and isinstance(value, nbtypes.Float)):
            return None

        def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
            cast = context.cast(builder, args[1], value, nbtypes.float64)
            rows = builder.insert_value(_rows_of(context, builder, args[0]), cast, row)
            return _state_of(context, builder, rows)
        return STATE(s, value), codegen
    return intrinsic(typer)


with_cl = _with_row(CL)
"""State ``s`` with its C_L replaced by ``value``."""
with_phi = _with_row(PHI)
"""State ``s`` with its bank replaced by ``value``."""


@overload(operator.add, inline='always')
def _state_plus(a, b):  # noqa: ANN001, ANN202
    if a is STATE and b is STATE:
        return lambda a, b: _add(a, b)
    return None


@overload(operator.mul, inline='always')
def _state_times(a, b):  # noqa: ANN001, ANN202
    if isinstance(a, (nbtypes.Float, nbtypes.Integer)) and b is STATE:
        return lambda a, b: _scale(a, b)
    if a is STATE and isinstance(b, (nbtypes.Float, nbtypes.Integer)):
        return lambda a, b: _scale(b, a)
    return None


@overload(operator.getitem, inline='always')
def _state_item(s, i):  # noqa: ANN001, ANN202
    if s is STATE:
        return lambda s, i: state_rows(s)[i]
    return None


@inline
def all_finite(x: Any) -> bool:
    """Whether every component of one climb's State is finite (``climb.all_finite``'s twin:
    that one reduces over axis 0 of an array)."""
    for value in state_rows(x):
        if not math.isfinite(value):
            return False
    return True


@intrinsic
def choose(typingctx, condition, a, b):  # noqa: ANN001, ANN201
    """``a if condition else b`` as an LLVM select: no branch, whatever numba's control flow
    would be (a conditional expression becomes branches that LLVM does not always fold)."""
    if not isinstance(condition, nbtypes.Boolean):
        return None
    if isinstance(a, nbtypes.Float) or isinstance(b, nbtypes.Float):
        result = nbtypes.float64
    elif isinstance(a, nbtypes.Integer) and isinstance(b, nbtypes.Integer):
        result = nbtypes.int64
    else:
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        left = context.cast(builder, args[1], a, result)
        right = context.cast(builder, args[2], b, result)
        return builder.select(args[0], left, right)
    return result(condition, a, b), codegen


@inline
def all_finite_branch_free(x: Any) -> bool:
    """``all_finite`` without a branch, for a loop LLVM vectorizes: value * 0 is 0 for a
    finite value and NaN for inf or NaN, so the sum is 0 exactly when all 8 are finite."""
    r = state_rows(x)
    total = ((r[0] * 0.0 + r[1] * 0.0) + (r[2] * 0.0 + r[3] * 0.0)) + \
        ((r[4] * 0.0 + r[5] * 0.0) + (r[6] * 0.0 + r[7] * 0.0))
    return total == 0.0


# --- the math namespaces -------------------------------------------------------------------

def _sin(a: float) -> float:
    return math.sin(a)


def _cos(a: float) -> float:
    return math.cos(a)


def _log(a: float) -> float:
    return math.log(a)


def _sqrt(a: float) -> float:
    return math.sqrt(a)


def _asarray(a: Any) -> float:
    return float(a)


def _stack_state(rows: Any, like: Any) -> Any:
    return make_state(rows)


MATH_METHODS: dict[str, Callable] = {
    'sin': _sin, 'cos': _cos, 'log': _log, 'sqrt': _sqrt, 'maximum': model._scalar_maximum,
    'asarray': _asarray, 'stack_state': _stack_state}
"""model.MathNamespace's fields in the compiled math (maximum: the model's own scalar one)."""
assert set(MATH_METHODS) == {f.name for f in dataclasses.fields(model.MathNamespace)}


def _one_argument(function: Any, math_type: nbtypes.Type) -> Callable:
    def typer(xp, a):  # noqa: ANN001, ANN202
        if xp is math_type:
            return lambda xp, a: function(a)
        return None
    return typer


def _two_arguments(function: Any, math_type: nbtypes.Type) -> Callable:
    def typer(xp, a, b):  # noqa: ANN001, ANN202
        if xp is math_type:
            return lambda xp, a, b: function(a, b)
        return None
    return typer


def math_namespace(name: str, methods: dict[str, Callable]) -> Any:
    """A value for ``xp`` in compiled code: an instance of a new class ``name`` whose numba
    type has ``methods`` (model.MathNamespace's fields; plain functions are compiled, numba
    dispatchers used as they are). Not inlined by numba: LLVM inlines them into the caller."""
    if set(methods) != {f.name for f in dataclasses.fields(model.MathNamespace)}:
        raise ValueError(f'{name}: the methods must be model.MathNamespace\'s fields')
    cls = type(name, (), {'__doc__': f'The value of ``xp`` in compiled code ({name}).'})
    math_type = type(f'{name}Type', (nbtypes.Type,), {})(name=name)
    register_model(type(math_type))(models.OpaqueModel)
    typeof_impl.register(cls)(lambda value, c: math_type)
    lower_constant(type(math_type))(lambda context, builder, ty, value:
                                    context.get_dummy_value())
    for method_name, method in methods.items():
        compiled = method if isinstance(method, Dispatcher) else \
            njit(method)
        arity = (method.py_func if hasattr(method, 'py_func') else method).__code__.co_argcount
        typer = (_one_argument if arity == 1 else _two_arguments)(compiled, math_type)
        overload_method(type(math_type), method_name)(typer)
    return cls()


COMPILED_MATH = math_namespace('CompiledMath', MATH_METHODS)
"""numba's scalar math: the libm calls model.SCALAR_MATH makes."""
