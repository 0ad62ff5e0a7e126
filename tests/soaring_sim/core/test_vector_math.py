"""The vector kernel's sin, cos, log and mod against libm and numpy (a second implementation),
and the lane loop they are written for compiled to packed AVX2 code where the CPU has it."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.core.compiled import engine_problem

pytestmark = pytest.mark.skipif(engine_problem() is not None, reason=str(engine_problem()))


def _applied(name: str, values: np.ndarray, divisor: float | None = None) -> np.ndarray:
    """The compiled function ``name`` of vector_math on each value (mod: by ``divisor``)."""
    from soaring_sim.core.compiled import vector_math
    from soaring_sim.core.compiled.numba_types import njit

    function = getattr(vector_math, name)
    out = np.empty_like(values)
    if divisor is None:
        @njit
        def loop(values, out):  # noqa: ANN001, ANN202
            for i in range(values.size):
                out[i] = function(values[i])
        loop(values, out)
    else:
        @njit
        def loop_by(values, out, divisor):  # noqa: ANN001, ANN202
            for i in range(values.size):
                out[i] = function(values[i], divisor)
        loop_by(values, out, divisor)
    return out


def _ulps(got: np.ndarray, expected: np.ndarray) -> np.ndarray:
    return np.abs(got - expected) / np.spacing(np.maximum(np.abs(expected), 1e-300))


RNG = np.random.default_rng(20261217)
ANGLES = np.concatenate([RNG.uniform(-1e3, 1e3, 100_000), RNG.uniform(-4.0, 4.0, 100_000),
                         np.arange(-64, 65) * (np.pi / 4)])


@pytest.mark.parametrize(('name', 'reference', 'ulps'),
                         [('sin', math.sin, 1), ('cos', math.cos, 2)])
def test_sin_and_cos_are_within_a_couple_of_ulp_of_libm(name: str, reference: object,
                                                        ulps: int) -> None:
    expected = np.array([reference(float(a)) for a in ANGLES])
    got = _applied(name, ANGLES)
    assert _ulps(got, expected).max() <= ulps
    specials = _applied(name, np.array([np.inf, -np.inf, np.nan]))
    assert np.isnan(specials).all()
    assert _applied(name, np.array([0.0]))[0] == (0.0 if name == 'sin' else 1.0)


def test_log_is_within_one_ulp_over_every_positive_float() -> None:
    values = np.concatenate([10.0 ** RNG.uniform(-307, 308, 100_000), RNG.uniform(1, 3e3, 100_000),
                             [5e-324, 2.2250738585072014e-308 / 3, 1.0, 2.0, np.e]])
    expected = np.array([math.log(float(v)) for v in values])
    assert _ulps(_applied('log', values), expected).max() <= 1
    assert _applied('log', np.array([1.0]))[0] == 0.0
    specials = _applied('log', np.array([0.0, -1.0, np.inf, np.nan]))
    assert specials[0] == -np.inf and np.isnan(specials[1]) and specials[2] == np.inf
    assert np.isnan(specials[3])


@pytest.mark.parametrize('divisor', [2.0 * np.pi, np.pi, -2.0 * np.pi, 1.0])
def test_mod_is_numpys_exactly(divisor: float) -> None:
    values = np.concatenate([RNG.uniform(-60.0, 60.0, 100_000), np.arange(-20, 21) * divisor,
                             [0.0, -0.0, 1e-300, -1e-300]])
    np.testing.assert_array_equal(_applied('mod', values, divisor), np.mod(values, divisor))


def _cpu_flags() -> set[str]:
    try:
        text = Path('/proc/cpuinfo').read_text()
    except OSError:
        return set()
    line = next((ln for ln in text.splitlines() if ln.startswith('flags')), '')
    return set(line.split(':', 1)[-1].split())


@pytest.mark.skipif('avx2' not in _cpu_flags(), reason='the CPU reports no AVX2')
def test_a_lane_loop_of_them_compiles_to_packed_avx2_code() -> None:
    """What the CPU reports (avx2 in /proc/cpuinfo) against what LLVM emitted: packed double
    multiplies on 256-bit registers (vmulpd ... ymm), where a libm call per value would leave
    none."""
    from soaring_sim.core.compiled import vector_math
    from soaring_sim.core.compiled.numba_types import njit

    @njit
    def lanes(values, out):  # noqa: ANN001, ANN202
        for i in range(values.size):
            out[i] = vector_math.sin(values[i]) * vector_math.log(values[i] + 2.0)

    values = RNG.uniform(0.0, 4.0, 64)
    lanes(values, np.empty_like(values))
    asm = lanes.inspect_asm(lanes.signatures[0])
    assert re.search(r'vmulpd\s+[^\n]*ymm', asm)
