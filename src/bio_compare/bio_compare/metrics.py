"""The comparison metrics of the paper: regression lines and their percent errors, histogram
L2 distances on stated bin edges (by one of the readings of ``L2_DEFINITIONS``), and the
Wasserstein distance (scipy.stats)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class Line:
    """y = slope x + intercept, and where it came from."""

    slope: float
    intercept: float
    source: str = ''
    n: int = 0


def fit_line(x: ArrayLike, y: ArrayLike, source: str = '') -> Line:
    """Least-squares line of y on x (scipy.stats.linregress); ValueError on < 2 distinct x."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if len(x) < 2 or np.ptp(x) == 0.0:
        raise ValueError(f'a regression line needs 2 or more distinct x values, got {len(x)}')
    fit = stats.linregress(x, y)
    return Line(slope=float(fit.slope), intercept=float(fit.intercept), source=source, n=len(x))


def mean_line(lines: list[Line], source: str = '') -> Line:
    """The mean of several lines (the paper averages the 10 resamplings' lines)."""
    return Line(slope=float(np.mean([ln.slope for ln in lines])),
                intercept=float(np.mean([ln.intercept for ln in lines])), source=source,
                n=int(np.mean([ln.n for ln in lines])))


def percent_error(value: float, reference: float) -> float:
    """Signed error 100 (value - reference) / reference in percent, as the paper's Tables 3
    and 4 print e_a% and e_b% (e.g. -1.60 and -3.32 for J_Wdot): negative when the value lies
    below a positive reference (or above a negative one)."""
    return (value - reference) / reference * 100.0


def common_edges(a: ArrayLike, b: ArrayLike, width: float) -> FloatArray:
    """Bin edges of ``width`` covering both samples, aligned on multiples of ``width``."""
    values = np.concatenate([np.asarray(a, float), np.asarray(b, float)])
    lo = np.floor(values.min() / width) * width
    hi = np.ceil(values.max() / width) * width
    if hi <= lo:
        hi = lo + width
    return np.arange(lo, hi + width / 2, width)


def density(values: ArrayLike, edges: FloatArray) -> FloatArray:
    """Probability density of ``values`` on ``edges`` (integrates to 1)."""
    counts, _ = np.histogram(np.asarray(values, float), bins=edges, density=True)
    return counts


def _density_l2(p: FloatArray, q: FloatArray, width: FloatArray) -> float:
    return float(np.sqrt(np.sum((p - q) ** 2 * width)))


def _probability_l2(p: FloatArray, q: FloatArray, width: FloatArray) -> float:
    return float(np.sqrt(np.sum(((p - q) * width) ** 2)))


def _density_values_l2(p: FloatArray, q: FloatArray, width: FloatArray) -> float:
    return float(np.sqrt(np.sum((p - q) ** 2)))


def _cdf_l2(p: FloatArray, q: FloatArray, width: FloatArray) -> float:
    return float(np.sqrt(np.sum((np.cumsum(p * width) - np.cumsum(q * width)) ** 2 * width)))


L2_DEFINITIONS: dict[str, tuple[Callable[[FloatArray, FloatArray, FloatArray], float], str]] = {
    'density': (_density_l2, 'sqrt(sum((p - q)^2 w)) of the densities p, q (1/(m/s)) with the '
                'bin width w: the L2 norm of the density difference, in (m/s)^-1/2'),
    'probability': (_probability_l2, 'sqrt(sum((P - Q)^2)) of the per-bin probabilities '
                    'P = p w (sum P = 1), no width: dimensionless, at most sqrt(2)'),
    'density-values': (_density_values_l2, 'sqrt(sum((p - q)^2)) of the density values '
                       'without the width (the norm of two numpy density=True histograms), '
                       'in 1/(m/s)'),
    'cdf': (_cdf_l2, 'sqrt(sum((F - G)^2 w)) of the cumulative probabilities at the right '
            'bin edges: the L2 sibling of D_W (the L1 of F - G), in (m/s)^1/2'),
}
"""The readings of the paper's "L_2 distance" between two histograms on the same edges, by
name: (function of the two densities and the bin widths, one-line definition with units)."""


def l2_distance(a: ArrayLike, b: ArrayLike, edges: FloatArray,
                definition: str = 'density') -> float:
    """L2 distance between the histograms of ``a`` and ``b`` on ``edges`` (m/s), by the
    reading ``definition`` of ``L2_DEFINITIONS`` (default ``'density'``:
    sqrt(sum((p_a - p_b)^2 * bin width)) of the normalised densities); ValueError on an unknown
    one."""
    if definition not in L2_DEFINITIONS:
        raise ValueError(f'unknown L2 definition {definition!r} '
                         f'(known: {", ".join(L2_DEFINITIONS)})')
    return L2_DEFINITIONS[definition][0](density(a, edges), density(b, edges), np.diff(edges))


def wasserstein(a: ArrayLike, b: ArrayLike) -> float:
    """First Wasserstein (earth mover's) distance between the two samples."""
    return float(stats.wasserstein_distance(np.asarray(a, float), np.asarray(b, float)))
