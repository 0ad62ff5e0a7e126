"""The optimal windward climb on the simulator's model, against the ESC climb it should beat."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soaring_sim.core.climb import initial_state
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import GAMMA, PHI, total_energy_J
from soaring_sim.optimal.climb_ocp import N_MAX, climb_problem, solve_climb
from soaring_sim.optimal.replay import replay
from soaring_sim.vehicles import fly_climb

CONFIG = ClimbConfig(species='WAN', phi_deg=10.0)
GAIN_TOLERANCE_J = 0.5


@pytest.fixture(scope='module')
def esc_and_optimum():
    esc = fly_climb(CONFIG)
    return esc, solve_climb(CONFIG, float(esc.t_s[-1]), esc=esc)


def test_windward_optimum_converges_within_bounds(esc_and_optimum) -> None:
    esc, optimum = esc_and_optimum
    s = optimum.solution
    assert s.success, s.status
    assert 0.0 < s.t_f_s <= esc.t_s[-1] + 1e-9
    assert CONFIG.CL_min - 1e-6 <= optimum.CL.min() and optimum.CL.max() <= CONFIG.CL_max + 1e-6
    assert optimum.n.max() < N_MAX + 1e-6
    np.testing.assert_allclose(s.x[0], initial_state(CONFIG), atol=1e-9)
    np.testing.assert_allclose(s.x[:, PHI], math.radians(CONFIG.phi_deg), atol=1e-9)
    assert s.x[:, GAMMA].min() >= -1e-8 and abs(s.x[-1, GAMMA]) < 1e-8  # top of the climb


def test_optimum_is_not_worse_than_the_esc(esc_and_optimum) -> None:
    esc, optimum = esc_and_optimum
    E = total_energy_J(esc.x.T, CONFIG.airframe())
    assert optimum.delta_E_J >= E[-1] - E[0] - GAIN_TOLERANCE_J


def test_optimum_flies_the_same_through_the_simulator_step(esc_and_optimum) -> None:
    _, optimum = esc_and_optimum
    _, x = replay(CONFIG, optimum.solution)
    E = total_energy_J(x.T, CONFIG.airframe())
    assert E[-1] - E[0] == pytest.approx(optimum.delta_E_J, rel=0.005)


def test_bad_bounds_are_refused() -> None:
    with pytest.raises(ValueError, match='t_f_max_s must be finite and exceed'):
        climb_problem(CONFIG, 0.0)
    with pytest.raises(ValueError, match='t_f_max_s must be finite'):
        climb_problem(CONFIG, float('nan'))
    with pytest.raises(ValueError, match='CL_bounds must satisfy'):
        climb_problem(CONFIG, 2.0, CL_bounds=(1.0, 1.0))
    with pytest.raises(ValueError, match='CL_rate_max_per_s must be > 0'):
        climb_problem(CONFIG, 2.0, CL_rate_max_per_s=0.0)
