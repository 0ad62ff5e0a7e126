"""Hermite-Simpson direct collocation of a one-phase optimal control problem, solved by IPOPT.

Time runs over [0, t_f], t_f a decision variable (fixed when its bounds meet), on N equal
intervals. States and controls are decision variables at the 2N + 1 nodes and midpoints (the
separated Hermite-Simpson form); on each interval, with h = t_f / N,

    x_mid   = (x_k + x_k+1) / 2 + h (f_k - f_k+1) / 8
    x_k+1   = x_k + h (f_k + 4 f_mid + f_k+1) / 6.

Path constraints hold at every node and midpoint; a running cost is integrated by Simpson's rule.
Dynamics, path, boundary and cost functions receive CasADi column vectors (SX) and return
CasADi expressions; any function written for ``soaring_sim.core.model``'s math namespace will do.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
Dynamics = Callable[[ca.SX, ca.SX, ca.SX], ca.SX]
"""(x, u, p) -> xdot, each a column vector."""
PointFunction = Callable[[ca.SX, ca.SX, ca.SX], ca.SX]
"""(x, u, p) -> a column of path values, or a scalar running cost."""
EndpointFunction = Callable[[ca.SX, ca.SX, ca.SX, ca.SX], ca.SX]
"""(x(0), x(t_f), t_f, p) -> a column of boundary values, or a scalar terminal cost."""

DEFAULT_IPOPT: dict[str, Any] = {'print_level': 0, 'sb': 'yes', 'max_iter': 3000, 'tol': 1e-8}


@dataclass(frozen=True, kw_only=True)
class Ocp:
    """A one-phase problem: minimise mayer + integral of lagrange subject to the dynamics.

    Bounds are per component (``np.inf`` for none). ``x_initial_*`` and ``x_final_*`` bound the
    end states (default: the state bounds). ``*_scale`` are typical magnitudes: the solver works
    on variables divided by them, and the dynamics defects are divided by ``x_scale`` too.
    """

    dynamics: Dynamics
    x_lb: Sequence[float]
    x_ub: Sequence[float]
    u_lb: Sequence[float]
    u_ub: Sequence[float]
    t_f_lb_s: float
    t_f_ub_s: float
    p_lb: Sequence[float] = ()
    p_ub: Sequence[float] = ()
    x_initial_lb: Sequence[float] | None = None
    x_initial_ub: Sequence[float] | None = None
    x_final_lb: Sequence[float] | None = None
    x_final_ub: Sequence[float] | None = None
    mayer: EndpointFunction | None = None
    lagrange: PointFunction | None = None
    path: PointFunction | None = None
    path_lb: Sequence[float] = ()
    path_ub: Sequence[float] = ()
    boundary: EndpointFunction | None = None
    boundary_lb: Sequence[float] = ()
    boundary_ub: Sequence[float] = ()
    x_scale: Sequence[float] | None = None
    u_scale: Sequence[float] | None = None
    p_scale: Sequence[float] | None = None
    t_f_scale_s: float = 1.0

    @property
    def n_x(self) -> int:
        return len(self.x_lb)

    @property
    def n_u(self) -> int:
        return len(self.u_lb)

    @property
    def n_p(self) -> int:
        return len(self.p_lb)


@dataclass(frozen=True, kw_only=True)
class Guess:
    """A starting trajectory: samples at times ``t_s`` (from 0 to the guessed t_f), rows of
    ``x`` (M, n_x) and ``u`` (M, n_u), and parameters ``p``; interpolated onto the grid."""

    t_s: ArrayLike
    x: ArrayLike
    u: ArrayLike
    p: Sequence[float] = ()


@dataclass(frozen=True, kw_only=True)
class Solution:
    """The solved grid (2N + 1 points): t_s (M,), x (M, n_x), u (M, n_u), and IPOPT's verdict.

    ``solve_s`` is the wall time of the whole call (transcription and IPOPT), ``ipopt_s``
    IPOPT's own share.
    """

    t_s: FloatArray
    x: FloatArray
    u: FloatArray
    p: FloatArray
    t_f_s: float
    objective: float
    status: str
    success: bool
    iterations: int
    solve_s: float
    ipopt_s: float


def _column(values: Sequence[float] | None, n: int, name: str) -> FloatArray:
    out = np.ones(n) if values is None else np.asarray(values, dtype=float).reshape(-1)
    if out.shape != (n,):
        raise ValueError(f'{name} must have {n} entries, got {out.size}')
    return out


def _check(ocp: Ocp, n_intervals: int) -> None:
    if n_intervals < 1:
        raise ValueError(f'n_intervals must be >= 1, got {n_intervals}')
    if not 0.0 < ocp.t_f_lb_s <= ocp.t_f_ub_s:
        raise ValueError(f't_f bounds must satisfy 0 < lb <= ub, got [{ocp.t_f_lb_s}, '
                         f'{ocp.t_f_ub_s}]')
    for lo, hi, name in ((ocp.x_ub, ocp.x_lb, 'x'), (ocp.u_ub, ocp.u_lb, 'u'),
                         (ocp.p_ub, ocp.p_lb, 'p'), (ocp.path_ub, ocp.path_lb, 'path'),
                         (ocp.boundary_ub, ocp.boundary_lb, 'boundary')):
        if len(lo) != len(hi):
            raise ValueError(f'{name} bounds differ in length: {len(hi)} and {len(lo)}')


def _unscale(scaled: ca.SX, scale: FloatArray) -> ca.SX:
    """Rows of ``scaled`` multiplied by ``scale`` (one factor per row)."""
    if scaled.shape[0] == 0:
        return scaled
    return ca.diag(ca.DM(scale)) @ scaled


def _interpolate(guess: Guess, tau: FloatArray, n: int, name: str) -> FloatArray:
    t = np.asarray(guess.t_s, dtype=float)
    values = np.asarray(getattr(guess, name), dtype=float).reshape(len(t), -1)
    if values.shape[1] != n:
        raise ValueError(f'guess {name} must have {n} columns, got {values.shape[1]}')
    return np.column_stack([np.interp(tau * t[-1], t, values[:, i]) for i in range(n)])


def solve(ocp: Ocp, guess: Guess, *, n_intervals: int = 50,
          ipopt_options: Mapping[str, Any] | None = None) -> Solution:
    """Transcribe ``ocp`` on ``n_intervals`` Hermite-Simpson intervals and solve it with IPOPT."""
    started = time.perf_counter()
    _check(ocp, n_intervals)
    n_x, n_u, n_p, n_pts = ocp.n_x, ocp.n_u, ocp.n_p, 2 * n_intervals + 1
    sx, su = _column(ocp.x_scale, n_x, 'x_scale'), _column(ocp.u_scale, n_u, 'u_scale')
    sp = _column(ocp.p_scale, n_p, 'p_scale')
    st = float(ocp.t_f_scale_s)

    Xs, Us = ca.SX.sym('X', n_x, n_pts), ca.SX.sym('U', n_u, n_pts)
    Ps, Ts = ca.SX.sym('p', n_p), ca.SX.sym('t_f')
    X, U, P, T = _unscale(Xs, sx), _unscale(Us, su), _unscale(Ps, sp), st * Ts

    x, u, p = ca.SX.sym('x', n_x), ca.SX.sym('u', n_u), ca.SX.sym('p', n_p)
    f = ca.Function('f', [x, u, p], [ocp.dynamics(x, u, p)]).map(n_pts)
    F = f(X, U, ca.repmat(P, 1, n_pts))
    h = T / n_intervals
    k, mid, k1 = slice(0, n_pts - 1, 2), slice(1, n_pts, 2), slice(2, n_pts, 2)
    d_mid = X[:, mid] - (X[:, k] + X[:, k1]) / 2 - h / 8 * (F[:, k] - F[:, k1])
    d_simpson = X[:, k1] - X[:, k] - h / 6 * (F[:, k] + 4 * F[:, mid] + F[:, k1])
    g = [ca.vec(_unscale(d_mid, 1.0 / sx)), ca.vec(_unscale(d_simpson, 1.0 / sx))]
    lbg = [np.zeros(2 * n_x * n_intervals)]
    ubg = [np.zeros(2 * n_x * n_intervals)]
    if ocp.path is not None:
        h_map = ca.Function('h', [x, u, p], [ocp.path(x, u, p)]).map(n_pts)
        g.append(ca.vec(h_map(X, U, ca.repmat(P, 1, n_pts))))
        lbg.append(np.tile(np.asarray(ocp.path_lb, dtype=float), n_pts))
        ubg.append(np.tile(np.asarray(ocp.path_ub, dtype=float), n_pts))
    x_first, x_last = X[:, 0], X[:, n_pts - 1]
    if ocp.boundary is not None:
        g.append(ocp.boundary(x_first, x_last, T, P))
        lbg.append(np.asarray(ocp.boundary_lb, dtype=float))
        ubg.append(np.asarray(ocp.boundary_ub, dtype=float))

    J = ca.SX(0.0)
    if ocp.mayer is not None:
        J += ocp.mayer(x_first, x_last, T, P)
    if ocp.lagrange is not None:
        L = ca.Function('L', [x, u, p], [ocp.lagrange(x, u, p)]).map(n_pts)(
            X, U, ca.repmat(P, 1, n_pts))
        J += h / 6 * (ca.sum2(L[:, k]) + 4 * ca.sum2(L[:, mid]) + ca.sum2(L[:, k1]))

    lbx, ubx = _variable_bounds(ocp, n_pts, sx, su, sp, st)
    tau = np.linspace(0.0, 1.0, n_pts)
    x0 = np.concatenate([
        (_interpolate(guess, tau, n_x, 'x') / sx).ravel(),
        (_interpolate(guess, tau, n_u, 'u') / su).ravel(),
        np.asarray(guess.p, dtype=float).reshape(n_p) / sp,
        [float(np.asarray(guess.t_s, dtype=float)[-1]) / st]])
    x0 = np.clip(x0, lbx, ubx)

    w = ca.vertcat(ca.vec(Xs), ca.vec(Us), Ps, Ts)
    chosen = DEFAULT_IPOPT | dict(ipopt_options or {})
    options = {f'ipopt.{key}': value for key, value in chosen.items()}
    solver = ca.nlpsol('ocp', 'ipopt', {'x': w, 'f': J, 'g': ca.vertcat(*g)},
                       options | {'print_time': False})
    ipopt_started = time.perf_counter()
    result = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=np.concatenate(lbg), ubg=np.concatenate(ubg))
    ipopt_s = time.perf_counter() - ipopt_started
    stats = solver.stats()
    wv = np.asarray(result['x'], dtype=float).ravel()
    nx_all, nu_all = n_x * n_pts, n_u * n_pts
    t_f = float(wv[-1] * st)
    return Solution(
        t_s=tau * t_f,
        x=wv[:nx_all].reshape(n_pts, n_x) * sx,
        u=wv[nx_all:nx_all + nu_all].reshape(n_pts, n_u) * su,
        p=wv[nx_all + nu_all:nx_all + nu_all + n_p] * sp,
        t_f_s=t_f,
        objective=float(result['f']),
        status=str(stats['return_status']),
        success=bool(stats['success']),
        iterations=int(stats.get('iter_count', -1)),
        solve_s=time.perf_counter() - started,
        ipopt_s=ipopt_s,
    )


def _variable_bounds(ocp: Ocp, n_pts: int, sx: FloatArray, su: FloatArray, sp: FloatArray,
                     st: float) -> tuple[FloatArray, FloatArray]:
    """Scaled lower and upper bounds of the decision vector [vec(X), vec(U), p, t_f]."""
    n_x = ocp.n_x
    x_lb = np.tile(np.asarray(ocp.x_lb, dtype=float), (n_pts, 1))
    x_ub = np.tile(np.asarray(ocp.x_ub, dtype=float), (n_pts, 1))
    for row, lo, hi in ((0, ocp.x_initial_lb, ocp.x_initial_ub),
                        (n_pts - 1, ocp.x_final_lb, ocp.x_final_ub)):
        if lo is not None:
            x_lb[row] = _column(lo, n_x, 'end-state lower bound')
        if hi is not None:
            x_ub[row] = _column(hi, n_x, 'end-state upper bound')
    u_lb = np.tile(np.asarray(ocp.u_lb, dtype=float), (n_pts, 1))
    u_ub = np.tile(np.asarray(ocp.u_ub, dtype=float), (n_pts, 1))
    p_lb, p_ub = np.asarray(ocp.p_lb, dtype=float), np.asarray(ocp.p_ub, dtype=float)
    lbx = np.concatenate([(x_lb / sx).ravel(), (u_lb / su).ravel(), p_lb / sp,
                          [ocp.t_f_lb_s / st]])
    ubx = np.concatenate([(x_ub / sx).ravel(), (u_ub / su).ravel(), p_ub / sp,
                          [ocp.t_f_ub_s / st]])
    return lbx, ubx
