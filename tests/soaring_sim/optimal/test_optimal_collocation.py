"""Hermite-Simpson collocation: an analytic problem, the Zhao/Darby benchmark, bad input."""

from __future__ import annotations

import dataclasses

import casadi as ca
import numpy as np
import pytest

from soaring_sim.optimal.collocation import Guess, Ocp, solve
from soaring_sim.optimal.zhao_benchmark import BETA_PUBLISHED_PER_S, solve_benchmark


def _double_integrator() -> Ocp:
    """min int u^2 dt, x'' = u, from rest at 0 to rest at 1 in 1 s: u = 6 - 12 t, cost 12."""
    return Ocp(dynamics=lambda x, u, p: ca.vertcat(x[1], u[0]),
               x_lb=[-10.0, -10.0], x_ub=[10.0, 10.0], x_initial_lb=[0.0, 0.0],
               x_initial_ub=[0.0, 0.0], x_final_lb=[1.0, 0.0], x_final_ub=[1.0, 0.0],
               u_lb=[-100.0], u_ub=[100.0], t_f_lb_s=1.0, t_f_ub_s=1.0,
               lagrange=lambda x, u, p: u[0] ** 2)


def _rest_guess() -> Guess:
    return Guess(t_s=[0.0, 1.0], x=[[0.0, 0.0], [1.0, 0.0]], u=[[0.0], [0.0]])


def test_double_integrator_matches_the_analytic_optimum() -> None:
    solution = solve(_double_integrator(), _rest_guess(), n_intervals=10)
    assert solution.success, solution.status
    assert solution.objective == pytest.approx(12.0, rel=1e-9)
    np.testing.assert_allclose(solution.u[:, 0], 6.0 - 12.0 * solution.t_s, atol=1e-6)
    assert solution.t_s[-1] == pytest.approx(1.0) and len(solution.t_s) == 21


def test_zhao_darby_least_wind_gradient_within_half_a_percent() -> None:
    result = solve_benchmark(n_intervals=50)
    assert result.solution.success, result.solution.status
    assert abs(result.beta_per_s / BETA_PUBLISHED_PER_S - 1.0) < 0.005, result.line()
    x = result.solution.x
    np.testing.assert_allclose(x[-1, :3], 0.0, atol=1e-6)  # back at the origin
    assert x[-1, 5] - x[0, 5] == pytest.approx(2 * np.pi, abs=1e-6)
    assert 10.0 <= result.solution.t_f_s <= 30.0


def test_bad_problems_are_refused() -> None:
    ocp = _double_integrator()
    with pytest.raises(ValueError, match='n_intervals must be >= 1'):
        solve(ocp, _rest_guess(), n_intervals=0)
    with pytest.raises(ValueError, match='t_f bounds'):
        solve(dataclasses.replace(ocp, t_f_lb_s=2.0), _rest_guess())
    with pytest.raises(ValueError, match='u bounds differ in length'):
        solve(dataclasses.replace(ocp, u_ub=[1.0, 2.0]), _rest_guess())
    with pytest.raises(ValueError, match='guess x must have 2 columns'):
        solve(ocp, Guess(t_s=[0.0, 1.0], x=[[0.0], [1.0]], u=[[0.0], [0.0]]))
