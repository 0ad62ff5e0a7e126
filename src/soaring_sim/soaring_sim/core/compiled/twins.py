"""Code twins: the project's own functions compiled by numba from their own code objects.

``twin(f)`` compiles ``f.__code__`` with ``numba.njit`` under a copy of ``f``'s globals in
which the project's functions it names are replaced by their twins, ``np`` by a numpy whose
``asarray``, ``where`` and ``ndim`` are those of one climb's floats (the float itself, a select,
0: no 0-d arrays), and the default ``xp=NUMPY_MATH`` by ``COMPILED_MATH``; so the compiled
engine runs the model, the ESC law and the end checks from the source the numpy engine, the
dynamics node and the in-process loop run. ``twin_type(cls)`` is a namedtuple of a dataclass's
fields whose properties and methods are the class's own functions, twinned.

A ``Flavor`` says which numpy, which math namespace and which calls a kernel's twins get: the
scalar kernel's (``LIBM``) inlines the small twins in numba and leaves ``rk4_step`` and
``end_checks`` calls that LLVM inlines (compiling takes much longer when numba inlines
everything); the vector kernel's (soaring_sim.core.compiled.vector_math.VECTOR) inlines all,
for a lane loop LLVM vectorizes has no call in it.
"""

from __future__ import annotations

import collections
import dataclasses
import inspect
import types as pytypes
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numba import types as nbtypes
from numba.extending import overload_attribute, overload_method

from soaring_sim.core import climb, model
from soaring_sim.core.compiled.numba_types import COMPILED_MATH, all_finite, inline, njit
from soaring_sim.core.integrator import rk4_step

OWN_PACKAGES = ('soaring_sim', 'soaring_common', 'esc_controller', 'wind_sensor',
                'soaring_guidance')


def one_climb_numpy(name: str, **functions: Any) -> pytypes.ModuleType:
    """A numpy for one climb's floats: ``asarray`` the float itself, ``where`` a select,
    ``ndim`` 0 (no 0-d arrays), and ``functions`` in place of numpy's own."""
    shim = pytypes.ModuleType(name)
    shim.__dict__.update({k: v for k, v in vars(np).items() if not k.startswith('__')})
    shim.asarray = inline(lambda a, dtype=None: a)
    shim.where = inline(lambda c, a, b: a if c else b)
    shim.ndim = inline(lambda a: 0)
    shim.__dict__.update(functions)
    return shim


@dataclasses.dataclass(frozen=True, eq=False)
class Flavor:
    """How the twins of one kernel are compiled: ``numpy`` in place of ``np``, ``math`` in
    place of the default ``xp=NUMPY_MATH``, ``replaced`` project functions by a compiled
    function of the flavor's own, and ``calls``: twins numba keeps as calls (LLVM inlines them
    when the kernel compiles; compiling is much slower when numba inlines everything)."""

    name: str
    numpy: pytypes.ModuleType
    math: Any
    replaced: dict[Callable, Any]
    calls: tuple[Callable, ...] = ()


LIBM = Flavor('libm', one_climb_numpy('soaring_sim_compiled_numpy'), COMPILED_MATH,
              {climb.all_finite: all_finite}, calls=(rk4_step, climb.end_checks))
"""The scalar kernel's: numba's math (libm), ``rk4_step`` and ``end_checks`` LLVM-inlined."""
ONE_CLIMB_NUMPY = LIBM.numpy

_TWINS: dict[tuple[Callable, str], Any] = {}
TWINNED_SOURCES: dict[str, str] = {}
"""The source of every function twinned so far, by qualified name (what this process has
twinned; the kernels' names hash kernel.twinnable_sources instead, the same in every process)."""


def _code_names(code: pytypes.CodeType) -> set[str]:
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, pytypes.CodeType):
            names |= _code_names(const)
    return names


def _own(value: Any) -> bool:
    return (isinstance(value, pytypes.FunctionType)
            and (value.__module__ or '').split('.')[0] in OWN_PACKAGES)


def _compiled_defaults(values: tuple | None, flavor: Flavor) -> tuple | None:
    """Default arguments with the numpy math namespace replaced by the flavor's."""
    if values is None:
        return None
    return tuple(flavor.math if value is model.NUMPY_MATH else value for value in values)


def rebound(func: pytypes.FunctionType, defaults: bool = True,
            flavor: Flavor = LIBM) -> pytypes.FunctionType:
    """``func``'s own code object with the project's functions it names replaced by their
    twins of ``flavor`` and ``np`` by the flavor's numpy (``defaults``: keep its defaults, the
    math namespace the flavor's)."""
    scope = dict(func.__globals__)
    for name in sorted(_code_names(func.__code__)):
        if _own(scope.get(name)):
            scope[name] = twin(scope[name], flavor)
        elif scope.get(name) is np:
            scope[name] = flavor.numpy
    copy = pytypes.FunctionType(func.__code__, scope, func.__name__,
                                _compiled_defaults(func.__defaults__, flavor) if defaults
                                else None, func.__closure__)
    kwdefaults = func.__kwdefaults__ if defaults else None
    copy.__kwdefaults__ = None if kwdefaults is None else dict(zip(
        kwdefaults, _compiled_defaults(tuple(kwdefaults.values()), flavor), strict=True))
    copy.__qualname__, copy.__module__ = func.__qualname__, func.__module__
    TWINNED_SOURCES[f'{func.__module__}.{func.__qualname__}'] = inspect.getsource(func)
    return copy


def twin(func: pytypes.FunctionType, flavor: Flavor = LIBM) -> Any:
    """The numba dispatcher of ``func``'s own code in ``flavor`` (built once), inlined where
    called unless the flavor keeps it a call."""
    if func in flavor.replaced:
        return flavor.replaced[func]
    key = (func, flavor.name)
    if key not in _TWINS:
        how = njit if func in flavor.calls else inline
        _TWINS[key] = how(rebound(func, flavor=flavor))
    return _TWINS[key]


def twin_type(cls: type, skip: Sequence[str] = ()) -> type:
    """A namedtuple of ``cls``'s dataclass fields (but ``skip``), with ``cls``'s properties
    and public methods, twinned."""
    names = [f.name for f in dataclasses.fields(cls) if f.name not in skip]
    nt = collections.namedtuple(f'{cls.__name__}Twin', names)
    for name, member in vars(cls).items():
        if isinstance(member, property):
            _attach(nt, name, member.fget, overload_attribute)
        elif isinstance(member, pytypes.FunctionType) and not name.startswith('_'):
            _attach(nt, name, member, overload_method)
    return nt


def _attach(nt: type, name: str, func: pytypes.FunctionType, how: Callable) -> None:
    impl = rebound(func, defaults=False)

    def typer(*args: Any, **kwargs: Any) -> Any:
        return impl if getattr(args[0], 'instance_class', None) is nt else None
    # numba requires the typing function to name the arguments as impl does (it checks the
    # signature, which inspect reads from __signature__)
    typer.__signature__ = inspect.signature(impl)  # type: ignore[attr-defined]
    how(nbtypes.BaseNamedTuple, name, inline='always')(typer)
