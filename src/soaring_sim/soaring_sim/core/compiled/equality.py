"""How closely the compiled engine's results equal the numpy engine's on this host.

Both engines do the same IEEE double arithmetic in the same order; they differ only where they
call sin, cos and log: the compiled engine calls libm (as ``math`` does), the numpy engine calls
numpy's float64 loops, which are libm on most CPUs but numpy's own SIMD code on some (AVX-512),
whose last bit may differ. So the engines agree bit for bit where numpy's sin, cos and log give
libm's results (``numpy_math_is_libm``), and to RTOL/ATOL elsewhere.

The vector kernel takes its own sin, cos and log (soaring_sim.core.compiled.vector_math), so it
agrees with the numpy engine by tolerance, climb by climb (``batch_differences``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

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
    """Whether numpy's float64 sin, cos, log and arccos give math's (libm's) results on
    ``count`` values drawn over the climbs' and flights' ranges (angles in +-4 pi rad; log's
    arguments 1e-3 to 1e4; arccos's -1 to 1, the guidance's), on a contiguous array, the way
    the numpy engine calls them."""
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-4.0 * np.pi, 4.0 * np.pi, count)
    positives = 10.0 ** rng.uniform(-3.0, 4.0, count)
    cosines = rng.uniform(-1.0, 1.0, count)
    return (agrees_elementwise(np.sin, math.sin, angles)
            and agrees_elementwise(np.cos, math.cos, angles)
            and agrees_elementwise(np.log, math.log, positives)
            and agrees_elementwise(np.arccos, math.acos, cosines))


VECTOR_RTOL = 1e-6
VECTOR_ATOL = 1e-6
"""The vector kernel against the numpy engine, per climb: delta_E, t_f, n_max, the C_L range, the
demodulated J and the sampled instants' values agree to this relative (absolute: J, s, m, m/s,
rad) tolerance. Its sin, cos and log are within a couple of ulp of libm's, not equal: about
1e-16 per call, grown over a climb's thousands of steps to 3e-11 at most in 1,499 of 1,500
random grid climbs, and to 1.1e-7 in one that grazes the ground (where the wind law's clip of z
at h0 and the J-weighted ESC amplify a last-bit difference; measured on pennycuick's grid, seed
5). A few climbs are so sensitive that their delta_E moves beyond it (1 in 4,000 on pennycuick's
grid, bench seed 1: 0.036 J of 1,730 J), as far as the numpy engine's own moves when the start
moves by one ulp (``own_sensitivity_J``: 0.090 J for that climb)."""
CLIMB_FIELDS = ('delta_E_J', 't_f_s', 'n_max', 'CL_min', 'CL_max', 'J_in_phase')


@dataclass(frozen=True)
class ClimbDifference:
    """Where one climb of a candidate batch differs from the reference: ``why`` says how;
    ``allowed`` when the equality by tolerance admits it (an end one step apart: a crossing
    within rounding of the step)."""

    index: int
    why: str
    allowed: bool


def batch_differences(reference: Any, candidate: Any, rtol: float = VECTOR_RTOL,
                      atol: float = VECTOR_ATOL) -> list[ClimbDifference]:
    """Every climb where ``candidate`` (a BatchResult) is not ``reference``'s within the
    tolerances: the end reason and step equal (or the step one apart, allowed), the floats of
    CLIMB_FIELDS and of the samples close, the drawn instants the same (both draw orders' data
    points: ``any_passing`` and ``drawn_passing``)."""
    out: list[ClimbDifference] = []
    steps_apart = np.abs(reference.steps - candidate.steps)
    for i in range(len(reference.steps)):
        if reference.end_code[i] != candidate.end_code[i]:
            out.append(ClimbDifference(i, f'end code {reference.end_code[i]} against '
                                          f'{candidate.end_code[i]}', False))
        elif steps_apart[i] == 1:
            out.append(ClimbDifference(i, 'the end one step apart', True))
        elif steps_apart[i] > 1:
            out.append(ClimbDifference(i, f'the end {steps_apart[i]} steps apart', False))
    ended_alike = steps_apart == 0
    for name in CLIMB_FIELDS:
        a, b = getattr(reference, name), getattr(candidate, name)
        far = ended_alike & ~_close(a, b, rtol, atol)
        out += [ClimbDifference(int(i), f'{name} {a[i]!r} against {b[i]!r}', False)
                for i in np.flatnonzero(far)]
    for name in ('any_passing', 'drawn_passing'):
        a, b = getattr(reference, name), getattr(candidate, name)
        rows = ended_alike & (a != b).reshape(len(a), -1).any(axis=1)
        out += [ClimbDifference(int(i), f'{name} differs', False) for i in np.flatnonzero(rows)]
    for name, a in reference.samples.items():
        b = candidate.samples[name]
        rows = ended_alike & ~_close(a, b, rtol, atol).reshape(len(a), -1).all(axis=1)
        out += [ClimbDifference(int(i), f'sample {name} differs', False)
                for i in np.flatnonzero(rows)]
    return sorted(out, key=lambda d: d.index)


def _close(a: np.ndarray, b: np.ndarray, rtol: float, atol: float) -> np.ndarray:
    """Elementwise: within the tolerance, or the same non-finite value (NaN, +-inf)."""
    with np.errstate(invalid='ignore'):
        return np.isclose(a, b, rtol=rtol, atol=atol, equal_nan=True) | (a == b)


def own_sensitivity_J(fly: Callable[[list], Any], climb: Any) -> float:
    """How far the reference engine's own delta_E moves (J) when the climb starts 1 ulp
    faster: ``fly`` a list of ClimbConfigs on the reference; a vector-kernel difference of
    the same order is the climb's sensitivity to a last bit, not the kernel's error."""
    nudged = dataclasses.replace(climb, V0_mps=float(np.nextafter(climb.V0_mps, np.inf)))
    nominal, moved = fly([climb, nudged]).delta_E_J
    return float(abs(moved - nominal))
