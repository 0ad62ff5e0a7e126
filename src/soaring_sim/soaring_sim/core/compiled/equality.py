"""How closely the compiled engine's results equal the numpy engine's on this host.

Both engines do the same IEEE double arithmetic in the same order; they differ only where they
call sin, cos and log: the compiled engine calls libm (as ``math`` does), the numpy engine calls
numpy's float64 loops, which are libm on most CPUs but numpy's own SIMD code on some (AVX-512),
whose last bit may differ. So the engines agree bit for bit where numpy's sin, cos and log give
libm's results (``numpy_math_is_libm``), and to RTOL/ATOL elsewhere.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

RTOL = 1e-9
ATOL = 1e-9
"""Where numpy's math is not libm: the engines' floats agree to this relative (absolute: J, m,
m/s, s) tolerance; a few ulp of sin, cos and log per step, grown over a climb's steps."""


def agrees_elementwise(vector: Callable[[np.ndarray], np.ndarray],
                       scalar: Callable[[float], float], values: np.ndarray) -> bool:
    """Whether ``vector(values)`` equals ``scalar`` applied to each value, bit for bit."""
    expected = np.array([scalar(float(v)) for v in values])
    return bool(np.array_equal(vector(values).view(np.uint64), expected.view(np.uint64)))


def numpy_math_is_libm(count: int = 20_000, seed: int = 0) -> bool:
    """Whether numpy's float64 sin, cos and log give math's (libm's) results on ``count``
    values drawn over the climbs' ranges (angles in +-4 pi rad; log's arguments 1e-3 to 1e4),
    on a contiguous array, the way the numpy engine calls them."""
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-4.0 * np.pi, 4.0 * np.pi, count)
    positives = 10.0 ** rng.uniform(-3.0, 4.0, count)
    return (agrees_elementwise(np.sin, math.sin, angles)
            and agrees_elementwise(np.cos, math.cos, angles)
            and agrees_elementwise(np.log, math.log, positives))
