"""The closed-loop windward climb: stream bookkeeping, determinism, C_L limits, end detection."""

from __future__ import annotations

import math

import numpy as np
import pytest

from esc_controller.law import EscGains, lift_rate_command
from soaring_common.simtime import stamp_seconds, step_stamp_ns
from soaring_sim.core.climb import (
    Plant,
    advance,
    end_reason,
    initial_state,
    limited_lift_rate,
)
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES, derived_quantities
from soaring_sim.core.loop import Trajectory
from soaring_sim.core.model import CL, GAMMA, N_STATES, VA, FloatArray, Z
from soaring_sim.vehicles import fly_climb

DEFAULT = ClimbConfig()
PLANT = Plant.from_config(DEFAULT)


@pytest.fixture(scope='module')
def default_climb() -> Trajectory:
    """The default climb, flown once for the whole module."""
    return fly_climb(DEFAULT)


def _assert_same_trajectory(a: Trajectory, b: Trajectory) -> None:
    """Bit-identical streams and end reason."""
    assert a.end_reason == b.end_reason
    for name in ('t_s', 'x', 'derived', 'J', 'u_CL_per_s'):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_default_climb_ends_at_the_top_near_the_papers_time(default_climb: Trajectory) -> None:
    """The featured climb (WAN, J_edot, phi = 10 deg) ends 'climb_end' at the first state where
    gamma comes back down through 0 (gamma > 0 at every state between), within 10% of the
    paper's t_f_ESC = 3.26 s, with a net energy gain inside the paper's WAN range 58-107 J."""
    gamma = default_climb.x[:, GAMMA]
    assert default_climb.end_reason == 'climb_end'
    assert gamma[0] == 0.0 and np.all(gamma[1:-1] > 0.0) and gamma[-1] <= 0.0
    assert default_climb.t_s[-1] == pytest.approx(3.26, rel=0.10)
    energy = default_climb.column('E')
    assert 58.0 <= energy[-1] - energy[0] <= 107.0


def test_default_climb_keeps_CL_within_limits(default_climb: Trajectory) -> None:
    """C_L never leaves [CL_min, CL_max]."""
    c_l = default_climb.x[:, CL]
    assert np.all(c_l >= DEFAULT.CL_min)
    assert np.all(c_l <= DEFAULT.CL_max)


def test_one_measurement_and_command_per_state(default_climb: Trajectory) -> None:
    """Every stream has one row per state, the final state included."""
    n = len(default_climb.t_s)
    assert n > 2
    assert default_climb.x.shape == (n, N_STATES)
    assert default_climb.derived.shape == (n, len(DERIVED_NAMES))
    assert default_climb.J.shape == (n,)
    assert default_climb.u_CL_per_s.shape == (n,)


def test_times_are_read_back_from_nanosecond_stamps(default_climb: Trajectory) -> None:
    """t_k is exactly stamp_seconds(step_stamp_ns(k, dt)), as every driver computes it."""
    steps = range(len(default_climb.t_s))
    expected = [stamp_seconds(step_stamp_ns(k, DEFAULT.dt_s)) for k in steps]
    np.testing.assert_array_equal(default_climb.t_s, np.array(expected))
    np.testing.assert_array_equal(default_climb.x[0], initial_state(DEFAULT))


def test_streams_follow_the_step_contract(default_climb: Trajectory) -> None:
    """Noise off: J_k = edot(x_k), u_k = ESC(t_k, J_k), x_{k+1} = advance(x_k, u_k)."""
    gains = EscGains(omega_radps=DEFAULT.omega_radps, a1=DEFAULT.a1, a2=DEFAULT.a2)
    traj = default_climb
    for k in range(len(traj.t_s)):
        x_k = traj.x[k]
        np.testing.assert_array_equal(
            traj.derived[k], derived_quantities(x_k, PLANT.airframe, PLANT.wind)
        )
        assert traj.J[k] == traj.column('edot')[k]
        assert traj.u_CL_per_s[k] == float(lift_rate_command(traj.t_s[k], traj.J[k], gains))
        if k + 1 < len(traj.t_s):
            np.testing.assert_array_equal(traj.x[k + 1], advance(x_k, traj.u_CL_per_s[k], PLANT))


def test_same_config_gives_bit_identical_trajectory(default_climb: Trajectory) -> None:
    """A second flight of the default config repeats the first to the bit."""
    _assert_same_trajectory(fly_climb(DEFAULT), default_climb)


def test_noisy_climb_is_reproducible_per_seed() -> None:
    """With noise on, equal seeds repeat the run exactly and a different seed changes it."""
    noisy = ClimbConfig(noise_sigma=0.05, seed=11)
    first = fly_climb(noisy)
    _assert_same_trajectory(fly_climb(noisy), first)
    assert not np.array_equal(first.J, first.column('edot')), 'noise must reach J'
    other = fly_climb(ClimbConfig(noise_sigma=0.05, seed=12))
    n = min(len(first.J), len(other.J))
    assert not np.array_equal(first.J[:n], other.J[:n])
    assert first.J[0] != other.J[0]


def test_limited_lift_rate_blocks_only_pushing_out_at_the_limits() -> None:
    """At CL_max an increase is zeroed, at CL_min a decrease; everything else passes."""
    x = np.tile(initial_state(DEFAULT)[:, None], (1, 6))
    x[CL] = [PLANT.CL_max, PLANT.CL_max, PLANT.CL_min, PLANT.CL_min, 0.7, 0.7]
    u = np.array([2.0, -2.0, -3.0, 3.0, 5.0, -5.0])
    np.testing.assert_array_equal(limited_lift_rate(x, u, PLANT), [0.0, -2.0, 0.0, 3.0, 5.0, -5.0])
    at_max = initial_state(DEFAULT)
    at_max[CL] = PLANT.CL_max + 0.1
    assert float(limited_lift_rate(at_max, 1.0, PLANT)) == 0.0
    assert float(limited_lift_rate(at_max, -1.0, PLANT)) == -1.0
    # small commands back inside pass too (the dither's are of order 0.05 1/s)
    x[CL] = [PLANT.CL_max, PLANT.CL_max, PLANT.CL_min, PLANT.CL_min, 0.7, 0.7]
    u = np.array([-0.05, 0.05, 0.05, -0.05, 0.05, -0.05])
    np.testing.assert_array_equal(limited_lift_rate(x, u, PLANT),
                                  [-0.05, 0.0, 0.05, 0.0, 0.05, -0.05])


def test_advance_never_leaves_CL_limits() -> None:
    """A large command at CL_max leaves C_L at CL_max."""
    x = initial_state(DEFAULT)
    x[CL] = PLANT.CL_max
    assert advance(x, 100.0, PLANT)[CL] == PLANT.CL_max
    x[CL] = PLANT.CL_min
    assert advance(x, -100.0, PLANT)[CL] == PLANT.CL_min


def _pair(**changes: float) -> tuple[FloatArray, FloatArray]:
    """(x_prev, x): the initial state, climbing (gamma 0.1 rad), and a copy with the given state
    entries replaced."""
    x_prev = initial_state(DEFAULT)
    x_prev[GAMMA] = 0.1
    x = x_prev.copy()
    index = {'z': Z, 'V_a': VA, 'gamma': GAMMA}
    for name, value in changes.items():
        x[index[name]] = value
    return x_prev, x


def test_end_reason_on_hand_made_states() -> None:
    """Each end condition is recognised; a healthy mid-climb state goes on."""
    mid = 0.5 * DEFAULT.t_max_s
    assert end_reason(*_pair(), mid, PLANT) is None
    assert end_reason(*_pair(z=PLANT.wind.h0_m), mid, PLANT) == 'ground_strike'
    assert end_reason(*_pair(z=-1.0), mid, PLANT) == 'ground_strike'
    assert end_reason(*_pair(V_a=PLANT.V_min_mps), mid, PLANT) == 'stall'
    assert end_reason(*_pair(V_a=0.5 * PLANT.V_min_mps), mid, PLANT) == 'stall'  # below too
    assert end_reason(*_pair(gamma=0.0), mid, PLANT) == 'climb_end'
    assert end_reason(*_pair(gamma=-0.01), mid, PLANT) == 'climb_end'
    assert end_reason(*_pair(), DEFAULT.t_max_s, PLANT) == 'time_limit'
    assert end_reason(*_pair(V_a=float('nan')), mid, PLANT) == 'diverged'


def test_end_reason_climb_end_needs_a_climb_before() -> None:
    """gamma <= 0 ends the climb only when the previous state was still climbing: not from
    level flight (the climbs start level, gamma0 = 0) into a descent."""
    x_prev, x = _pair(gamma=-0.02)
    x_prev[GAMMA] = -0.01
    assert end_reason(x_prev, x, 1.0, PLANT) is None
    x_prev[GAMMA] = 0.0
    assert end_reason(x_prev, x, 1.0, PLANT) is None


def test_tiny_time_limit_ends_with_time_limit() -> None:
    """t_max_s of four steps: five states, the last at t_max_s, ended by the time limit."""
    config = ClimbConfig(t_max_s=4 * DEFAULT.dt_s)
    traj = fly_climb(config)
    assert traj.end_reason == 'time_limit'
    assert len(traj.t_s) == 5
    assert traj.t_s[-1] == pytest.approx(config.t_max_s, abs=1e-12)
    one_step = fly_climb(ClimbConfig(t_max_s=DEFAULT.dt_s))
    assert (one_step.end_reason, len(one_step.t_s)) == ('time_limit', 2)


def test_wdot_objective_measures_the_wind_rate() -> None:
    """objective='wdot' feeds the ESC with the Wdot column, not edot."""
    traj = fly_climb(ClimbConfig(objective='wdot', t_max_s=0.25))
    np.testing.assert_array_equal(traj.J, traj.column('Wdot'))
    assert not np.array_equal(traj.J, traj.column('edot'))


def test_a_state_outside_the_math_domain_diverges_instead_of_raising() -> None:
    plant = Plant.from_config(ClimbConfig())
    x = initial_state(ClimbConfig())
    x[VA] = 0.0  # the psi and gamma equations divide by V_a
    x_next = advance(x, 0.0, plant)
    assert not np.all(np.isfinite(x_next))
    assert end_reason(x, x_next, plant.dt_s, plant) == 'diverged'
    x[VA] = math.inf
    assert end_reason(x, advance(x, 0.0, plant), plant.dt_s, plant) == 'diverged'
