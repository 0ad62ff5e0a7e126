"""sin, cos and log that LLVM can vectorize: branch-free polynomials on one float64.

numba calls libm for ``math.sin`` (a call per value: no loop holding one is vectorized, and
numba here has no vector math library). These are fdlibm's algorithms (the kernels of
``__kernel_sin``, ``__kernel_cos`` and ``__ieee754_log``, the same coefficients) written as
straight-line arithmetic and selects, so a loop over lanes that calls them inlined becomes
AVX2 code, four lanes to an instruction:

- ``sin``/``cos``: ``n = rint(x 2/pi)``, ``r = x - n pi/2`` in three parts (Cody-Waite, exact
  products for ``|n| < 2^20``), the kernels on ``r`` in [-pi/4, pi/4] and the quadrant
  ``n mod 4`` chosen by selects; within 1 ulp of the correctly rounded value for
  ``|x| < 1e6`` (tests/soaring_sim/core/compiled/test_vector_math.py measures it against
  ``math``); less accurate beyond (no Payne-Hanek reduction), NaN for inf and NaN.
- ``log``: the exponent and mantissa taken from the bits (shift, mask and the 2^52 trick for
  the exponent as a float: AVX2 has no int64-to-double conversion), the mantissa in
  [sqrt(1/2), sqrt(2)), fdlibm's series in ``s = f / (2 + f)``; within 1 ulp for every
  positive float (subnormals scaled first); -inf at 0, NaN below 0 and for NaN, inf at inf.

Sharing: the sin and cos of one angle are each written whole; after inlining LLVM merges the
common reduction and both kernels, so a caller taking both pays for one.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import types as nbtypes
from numba.extending import intrinsic

from soaring_sim.core import climb
from soaring_sim.core.compiled.numba_types import (
    MATH_METHODS,
    all_finite_branch_free,
    choose,
    inline,
    math_namespace,
)
from soaring_sim.core.compiled.twins import Flavor, one_climb_numpy

# fdlibm's pi/2 in three 33-bit parts (pio2_1, pio2_2, pio2_3) and the tail of the third
PIO2_1 = 1.57079632673412561417e+00
PIO2_2 = 6.07710050630396597660e-11
PIO2_3 = 2.02226624871116645580e-21
PIO2_3T = 8.47842766036889956997e-32
TWO_OVER_PI = 6.36619772367581382433e-01
# __kernel_sin and __kernel_cos on [-pi/4, pi/4]
S1, S2, S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
S4, S5, S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
C1, C2, C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
C4, C5, C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
# __ieee754_log
LN2_HI, LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10
LG1, LG2, LG3 = 6.666666666666735130e-01, 3.999999999940941908e-01, 2.857142874366239149e-01
LG4, LG5, LG6 = 2.222219843214978396e-01, 1.818357216161805012e-01, 1.531383769920937332e-01
LG7 = 1.479819860511658591e-01
SQRT2 = 1.4142135623730951
SMALLEST_NORMAL = 2.2250738585072014e-308
TWO_52 = 4503599627370496.0
TWO_54 = 18014398509481984.0
EXPONENT_MAGIC = np.uint64(0x4330000000000000)  # the bits of 2^52
MANTISSA_MASK = np.uint64(0x000FFFFFFFFFFFFF)
ONE_BITS = np.uint64(0x3FF0000000000000)
SHIFT_52 = np.uint64(52)


@intrinsic
def float_bits(typingctx, a):  # noqa: ANN001, ANN201
    """The IEEE bits of a float64, as uint64 (an LLVM bitcast: no memory round trip)."""
    if not isinstance(a, nbtypes.Float):
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        return builder.bitcast(args[0], ir.IntType(64))
    return nbtypes.uint64(nbtypes.float64), codegen


@intrinsic
def bits_float(typingctx, b):  # noqa: ANN001, ANN201
    """The float64 of IEEE bits given as uint64."""
    if not isinstance(b, nbtypes.Integer):
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        return builder.bitcast(args[0], ir.DoubleType())
    return nbtypes.float64(nbtypes.uint64), codegen


@inline
def scalar_maximum(a: float, b: float) -> float:
    """``model._scalar_maximum`` as a select: b where b > a, else a (a NaN ``a`` comes
    through, a NaN ``b`` does not)."""
    return choose(b > a, b, a)


@inline
def maximum(a: float, b: float) -> float:
    """np.maximum of two floats as selects: NaN if either is."""
    return choose((b > a) | (b != b), b, a)


@inline
def minimum(a: float, b: float) -> float:
    """np.minimum of two floats as selects: NaN if either is."""
    return choose((b < a) | (b != b), b, a)


@intrinsic
def fma(typingctx, a, b, c):  # noqa: ANN001, ANN201
    """a * b + c with one rounding (LLVM's fma: one instruction where the CPU has FMA)."""
    if not all(isinstance(v, nbtypes.Float) for v in (a, b, c)):
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        double = ir.DoubleType()
        function = builder.module.declare_intrinsic(
            'llvm.fma', [double], ir.FunctionType(double, [double, double, double]))
        return builder.call(function, list(args))
    return nbtypes.float64(nbtypes.float64, nbtypes.float64, nbtypes.float64), codegen


@inline
def mod(a: float, b: float) -> float:
    """np.mod of two floats (the remainder with the sign of b), branch-free, for |a / b|
    below 2^52: the quotient truncated, the remainder a - q b exact with one FMA (the true
    remainder is a float, so the rounded one is it), q corrected by one where a / b rounded
    across an integer, then numpy's sign rule."""
    q = np.trunc(a / b)
    r = fma(-q, b, a)
    r = choose((r != 0.0) & ((r < 0.0) != (a < 0.0)), r + choose((r < 0.0) == (b < 0.0), -b, b),
               r)
    return choose((r != 0.0) & ((b < 0.0) != (r < 0.0)), r + b, r)


@inline
def _kernel_sin(r: float) -> float:
    z = r * r
    tail = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))
    return r + (z * r) * (S1 + z * tail)


@inline
def _kernel_cos(r: float) -> float:
    z = r * r
    poly = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))
    half = 0.5 * z
    w = 1.0 - half
    return w + (((1.0 - w) - half) + z * poly)


@inline
def _reduced(x: float) -> tuple[float, float]:
    """(r, q): x = r + n pi/2 with |r| <= pi/4 (about), q = n mod 4 as a float."""
    n = np.rint(x * TWO_OVER_PI)
    r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3
    r = r - n * PIO2_3T
    q = n - 4.0 * np.floor(n * 0.25)
    return r, q


@inline
def sin(x: float) -> float:
    """sin(x), branch-free (see the module docstring for its accuracy)."""
    r, q = _reduced(x)
    s, c = _kernel_sin(r), _kernel_cos(r)
    v = choose((q == 1.0) | (q == 3.0), c, s)
    return choose(q >= 2.0, -v, v)


@inline
def cos(x: float) -> float:
    """cos(x), branch-free (see the module docstring for its accuracy)."""
    r, q = _reduced(x)
    s, c = _kernel_sin(r), _kernel_cos(r)
    v = choose((q == 1.0) | (q == 3.0), s, c)
    return choose((q == 1.0) | (q == 2.0), -v, v)


@inline
def log(a: float) -> float:
    """The natural logarithm, branch-free (see the module docstring for its accuracy)."""
    subnormal = a < SMALLEST_NORMAL
    scaled = choose(subnormal, a * TWO_54, a)
    bits = float_bits(scaled)
    exponent = bits_float((bits >> SHIFT_52) | EXPONENT_MAGIC) - (TWO_52 + 1023.0)
    exponent = choose(subnormal, exponent - 54.0, exponent)
    m = bits_float((bits & MANTISSA_MASK) | ONE_BITS)  # in [1, 2)
    high = m > SQRT2
    m = choose(high, 0.5 * m, m)
    e = choose(high, exponent + 1.0, exponent)
    f = m - 1.0
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    t1 = w * (LG2 + w * (LG4 + w * LG6))
    t2 = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7)))
    half_f2 = 0.5 * f * f
    value = e * LN2_HI - ((half_f2 - (s * (half_f2 + (t2 + t1)) + e * LN2_LO)) - f)
    value = choose(a < np.inf, value, a)  # inf, and NaN (NaN < inf is false)
    return choose(a > 0.0, value, choose(a == 0.0, -np.inf, np.nan))


@intrinsic
def sqrt(typingctx, a):  # noqa: ANN001, ANN201
    """The square root as LLVM's intrinsic (numba's np.sqrt and math.sqrt call libm's, a
    call per value); correctly rounded, as both."""
    if not isinstance(a, nbtypes.Float):
        return None

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        value = context.cast(builder, args[0], a, nbtypes.float64)
        function = builder.module.declare_intrinsic('llvm.sqrt', [ir.DoubleType()])
        return builder.call(function, [value])
    return nbtypes.float64(a), codegen


@inline
def _sqrt(a: float) -> float:
    return sqrt(a)


VECTOR_MATH = math_namespace('VectorMath', MATH_METHODS | {
    'sin': sin, 'cos': cos, 'log': log, 'sqrt': _sqrt, 'maximum': scalar_maximum})
"""The model's ``xp`` in the vector kernel: these sin, cos and log."""
VECTOR = Flavor('vector', one_climb_numpy('soaring_sim_vector_numpy', sin=sin, cos=cos, log=log,
                                                sqrt=_sqrt, maximum=maximum, minimum=minimum,
                                                where=choose, mod=mod),
                VECTOR_MATH, {climb.all_finite: all_finite_branch_free})
"""The vector kernel's twins: every one inlined by numba (a lane loop with a call in it is not
vectorized), ``np.sin``, ``np.cos``, ``np.log`` and ``np.sqrt`` (the ESC law's) and ``xp``'s
the functions above, and ``all_finite`` without a branch."""
