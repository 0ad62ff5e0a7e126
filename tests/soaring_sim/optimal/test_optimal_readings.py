"""The three readings of Fig. 2g: their bounds, guesses and end times, against hand values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import CL, GAMMA, PHI, PSI, VA, X, Y, Z
from soaring_sim.optimal import climb_ocp
from soaring_sim.optimal.climb_ocp import solve_climb, straight_guess
from soaring_sim.optimal.readings import DEFAULT_READING, READINGS, get_reading

# Round numbers, so the straight-line end state follows by hand (see the guess test).
HAND = ClimbConfig(species='WAN', z0_m=1.0, V0_mps=20.0, gamma0_deg=30.0, psi0_deg=90.0,
                   phi_deg=10.0, CL0=0.5, CL_min=0.1, CL_max=1.2)
COARSE = 8


class _Captured(Exception):
    pass


def _capture(monkeypatch, reading: str, t_f_max_s: float):
    """The problem and guess that ``solve_climb`` hands the solver under ``reading``."""
    seen = {}

    def fake_solve(problem, guess, **_):
        seen.update(problem=problem, guess=guess)
        raise _Captured

    monkeypatch.setattr(climb_ocp, 'solve', fake_solve)
    with pytest.raises(_Captured):
        solve_climb(HAND, t_f_max_s, n_intervals=COARSE, reading=reading)
    return seen['problem'], seen['guess']


def test_the_default_reading_is_the_caption_one() -> None:
    assert DEFAULT_READING == 'caption'
    assert set(READINGS) == {'caption', 'esc-warm', 'fixed-tf'}
    with pytest.raises(ValueError, match="unknown reading 'foo'"):
        get_reading('foo')


def test_straight_guess_spans_zero_to_t_f_max_with_the_hand_end_state() -> None:
    guess = straight_guess(HAND, 2.0)
    np.testing.assert_array_equal(guess.t_s, [0.0, 2.0])
    start, end = np.asarray(guess.x)
    # 20 m/s at 30 deg heading +y (psi 90 deg) for 2 s: y += 20 cos 30 * 2 = 20 sqrt(3),
    # z += 20 sin 30 * 2 / 2 = 10, x += 0; gamma to 0; speed, heading, roll and C_L held.
    assert end[Y] == pytest.approx(34.64101615137755, abs=1e-9)
    assert end[Z] == pytest.approx(11.0, abs=1e-12)
    assert end[X] == pytest.approx(0.0, abs=1e-9)
    assert end[GAMMA] == 0.0 and start[GAMMA] == pytest.approx(math.pi / 6)
    assert end[VA] == start[VA] == 20.0 and end[CL] == start[CL] == 0.5
    assert end[PSI] == pytest.approx(math.pi / 2) and end[PHI] == pytest.approx(math.pi / 18)
    np.testing.assert_array_equal(guess.u, np.zeros((2, 1)))


@pytest.mark.parametrize('t_f_max_s', [1.0, 2.5, 6.0])
def test_caption_reading_guesses_over_zero_to_t_f_max(monkeypatch, t_f_max_s) -> None:
    problem, guess = _capture(monkeypatch, 'caption', t_f_max_s)
    assert np.asarray(guess.t_s)[0] == 0.0 and np.asarray(guess.t_s)[-1] == t_f_max_s
    assert (problem.t_f_lb_s, problem.t_f_ub_s) == (0.05, t_f_max_s)


@pytest.mark.parametrize('reading, CL_bounds, t_f_lb_s', [
    ('caption', (-math.inf, math.inf), 0.05),
    ('esc-warm', (0.1, 1.2), 0.05),          # HAND's CL_min, CL_max
    ('fixed-tf', (-math.inf, math.inf), 2.5),
])
def test_each_reading_poses_its_bounds(monkeypatch, reading, CL_bounds, t_f_lb_s) -> None:
    problem, _ = _capture(monkeypatch, reading, 2.5)
    for lb, ub in ((problem.x_lb, problem.x_ub), (problem.x_final_lb, problem.x_final_ub)):
        assert (lb[CL], ub[CL]) == CL_bounds
    assert (problem.t_f_lb_s, problem.t_f_ub_s) == (t_f_lb_s, 2.5)
    assert get_reading(reading).CL_bounds(HAND) == CL_bounds


def test_fixed_reading_ends_exactly_at_t_f_max() -> None:
    optimum = solve_climb(ClimbConfig(), 1.5, n_intervals=COARSE, reading='fixed-tf')
    assert optimum.solution.t_f_s == 1.5
    assert optimum.solution.t_s[-1] == 1.5 and optimum.reading == 'fixed-tf'


@pytest.mark.parametrize('reading', ['caption', 'esc-warm', 'fixed-tf'])
def test_a_coarse_solve_of_each_reading_returns_a_status(reading) -> None:
    optimum = solve_climb(ClimbConfig(), 1.5, n_intervals=COARSE, reading=reading)
    assert optimum.solution.status == 'Solve_Succeeded', optimum.solution.status
    assert optimum.solution.x.shape == (2 * COARSE + 1, 8)
    assert 0.05 - 1e-9 <= optimum.solution.t_f_s <= 1.5 + 1e-6
