"""The comparison metrics of the paper: regression lines and their percent errors, histogram
L2 distance on stated bin edges, and the Wasserstein distance (scipy.stats)."""

from __future__ import annotations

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


def l2_distance(a: ArrayLike, b: ArrayLike, edges: FloatArray) -> float:
    """L2 distance between the two normalised histograms on ``edges``:
    sqrt(sum((p_a - p_b)^2 * bin width))."""
    pa, pb = density(a, edges), density(b, edges)
    return float(np.sqrt(np.sum((pa - pb) ** 2 * np.diff(edges))))


def wasserstein(a: ArrayLike, b: ArrayLike) -> float:
    """First Wasserstein (earth mover's) distance between the two samples."""
    return float(stats.wasserstein_distance(np.asarray(a, float), np.asarray(b, float)))
