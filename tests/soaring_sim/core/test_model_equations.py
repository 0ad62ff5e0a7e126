"""Each row of eq. (1)-(2) and the wind law (4) held to answers typed from the paper.

The reference below is written from the paper's text (eq. (1)-(4), (6)-(7)) with ``math`` on
Python floats; it imports nothing from the model but the state order. It is evaluated at random
states with the shear (Wdot) and bank (phi) terms non-zero, beside closed-form cases (still air,
the pure windward climb) and two balances along a flown climb in wind: eq. (7) against the
numerical derivative of e, and Newton's second law in the inertial frame.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Trajectory, fly_point_mass
from soaring_sim.core.model import (
    CL,
    GAMMA,
    N_STATES,
    PHI,
    PSI,
    SCALAR_MATH,
    STATE_NAMES,
    VA,
    Airframe,
    FloatArray,
    LogWind,
    Z,
    energy_rate_mps,
    ground_velocity_mps,
    specific_energy_m,
    state_derivative,
    total_energy_J,
)

G, RHO = 9.81, 1.24
"""g and rho of the supplement ("g = 9.81 m s^-2, rho = 1.24 kg m^-3")."""
BIRD = {'m': 8.5, 'S': 0.62, 'AR': 14.5, 'CD0': 0.02, 'e': 0.9}
"""A made-up bird (not a species of the package), so no table value is taken from the code."""
AIRFRAME = Airframe(name='test bird', m_kg=BIRD['m'], S_m2=BIRD['S'], AR=BIRD['AR'],
                    CD0=BIRD['CD0'], oswald_e=BIRD['e'])
WINDS = {'pennycuick': (10.0, 31.5, 1e-3), 'richardson': (8.0, 10.0, 0.03)}
"""(V_Wref m/s, z_ref m, h0 m) of the supplement's two set-ups."""


def _paper_wind(z: float, zdot: float, VW_ref: float, z_ref: float,
                h0: float) -> tuple[float, float]:
    """Eq. (4): W = V_Wref ln(z/h0)/ln(z_ref/h0), Wdot = V_Wref zdot/(z ln(z_ref/h0))."""
    return (VW_ref * math.log(z / h0) / math.log(z_ref / h0),
            VW_ref * zdot / (z * math.log(z_ref / h0)))


def _paper_rhs(s: list[float], u1: float, u2: float, VW_ref: float, z_ref: float,
               h0: float) -> list[float]:
    """f(x) + b1 u1 + b2 u2 of eq. (1)-(3), row by row as printed in the paper."""
    _, _, z, V, gam, psi, phi, C_L = s
    m, S, AR, CD0, e = BIRD['m'], BIRD['S'], BIRD['AR'], BIRD['CD0'], BIRD['e']
    L = 0.5 * RHO * V**2 * S * C_L
    D = 0.5 * RHO * V**2 * S * (CD0 + C_L**2 / (math.pi * AR * e))
    W, Wdot = _paper_wind(z, V * math.sin(gam), VW_ref, z_ref, h0)
    return [
        V * math.cos(gam) * math.cos(psi),
        V * math.cos(gam) * math.sin(psi) - W,
        V * math.sin(gam),
        (-D - m * G * math.sin(gam) + m * Wdot * math.cos(gam) * math.sin(psi)) / m,
        (L * math.cos(phi) - m * G * math.cos(gam) - m * Wdot * math.sin(gam) * math.sin(psi))
        / (m * V),
        (L * math.sin(phi) + m * Wdot * math.cos(psi)) / (m * V * math.cos(gam)),
        u1,
        u2,
    ]


def _random_states(n: int, seed: int) -> FloatArray:
    """A batch (8, n) with |gamma| >= 0.1 rad (Wdot != 0), |phi| >= 0.05 rad, any heading."""
    rng = np.random.default_rng(seed)
    sign = rng.choice([-1.0, 1.0], (2, n))
    lows = [-50.0, -50.0, 0.5, 6.0, 0.0, -math.pi, 0.0, 0.0]
    highs = [50.0, 50.0, 40.0, 28.0, 0.0, math.pi, 0.0, 1.5]
    x = rng.uniform(np.array(lows)[:, None], np.array(highs)[:, None], (N_STATES, n))
    x[GAMMA] = sign[0] * rng.uniform(0.1, 0.8, n)
    x[PHI] = sign[1] * rng.uniform(0.05, 0.6, n)
    return x


@pytest.mark.parametrize('wind_name', WINDS)
def test_every_row_equals_the_paper_at_random_states(wind_name: str) -> None:
    """Batch (numpy) and one-state (SCALAR_MATH) derivatives equal the typed eq. (1)-(2)."""
    VW_ref, z_ref, h0 = WINDS[wind_name]
    wind = LogWind(VW_ref_mps=VW_ref, z_ref_m=z_ref, h0_m=h0)
    x = _random_states(300, seed=len(wind_name))
    u1, u2 = 0.07, -0.4
    reference = np.array([_paper_rhs(s, u1, u2, *WINDS[wind_name]) for s in x.T.tolist()]).T
    batch = state_derivative(x, u1, u2, AIRFRAME, wind)
    one_by_one = np.array([state_derivative(s, u1, u2, AIRFRAME, wind, xp=SCALAR_MATH)
                           for s in x.T.tolist()]).T
    for i, name in enumerate(STATE_NAMES):
        scale = float(np.max(np.abs(reference[i])))
        np.testing.assert_allclose(batch[i], reference[i], rtol=1e-12, atol=1e-13 * scale,
                                   err_msg=name)
        np.testing.assert_allclose(one_by_one[i], reference[i], rtol=1e-12, atol=1e-13 * scale,
                                   err_msg=name)


def test_the_random_states_exercise_the_shear_and_bank_terms() -> None:
    """The shear terms of rows V_a, gamma, psi and the bank terms are far above the tolerance."""
    x = _random_states(300, seed=len('pennycuick'))
    wdot = np.array([_paper_wind(s[Z], s[VA] * math.sin(s[GAMMA]), *WINDS['pennycuick'])[1]
                     for s in x.T.tolist()])
    assert np.min(np.abs(wdot)) > 1e-3
    assert np.min(np.abs(np.sin(x[PHI]))) > 0.04
    assert np.ptp(np.cos(x[PSI])) > 1.9 and np.ptp(np.sin(x[PSI])) > 1.9


def test_still_air_gives_the_glider() -> None:
    """V_Wref = 0 (W = Wdot = 0): the still-air point-mass glider, typed without wind terms."""
    calm = LogWind(VW_ref_mps=0.0, z_ref_m=31.5, h0_m=1e-3)
    x = _random_states(100, seed=5)
    dx = state_derivative(x, 0.0, 0.0, AIRFRAME, calm)
    m, S = BIRD['m'], BIRD['S']
    for s, d in zip(x.T.tolist(), dx.T, strict=True):
        _, _, _, V, gam, psi, phi, C_L = s
        q_S = 0.5 * RHO * V * V * S
        L, D = q_S * C_L, q_S * (0.02 + C_L * C_L / (math.pi * 14.5 * 0.9))
        glider = [V * math.cos(gam) * math.cos(psi), V * math.cos(gam) * math.sin(psi),
                  V * math.sin(gam), -D / m - G * math.sin(gam),
                  (L * math.cos(phi) - m * G * math.cos(gam)) / (m * V),
                  L * math.sin(phi) / (m * V * math.cos(gam)), 0.0, 0.0]
        np.testing.assert_allclose(d, glider, rtol=1e-12, atol=1e-12)


def test_wings_level_upwind_keeps_the_heading_in_shear() -> None:
    """phi = 0 and psi = 90 deg (straight into the wind): psidot = 0 whatever the climb, and
    with L = m g cos(gamma), gammadot is the shear term alone, -Wdot sin(gamma)/V."""
    wind = LogWind(VW_ref_mps=10.0, z_ref_m=31.5, h0_m=1e-3)
    for z, V, gam_deg in ((2.0, 18.0, 25.0), (12.0, 9.0, -30.0), (0.7, 22.0, 40.0)):
        gam = math.radians(gam_deg)
        C_L = BIRD['m'] * G * math.cos(gam) / (0.5 * RHO * V * V * BIRD['S'])
        x = np.array([0.0, 0.0, z, V, gam, math.pi / 2, 0.0, C_L])
        dx = state_derivative(x, 0.0, 0.0, AIRFRAME, wind)
        Wdot = 10.0 * V * math.sin(gam) / (z * math.log(31.5 / 1e-3))
        assert abs(Wdot) > 0.1
        assert dx[PSI] == pytest.approx(0.0, abs=1e-15)
        assert dx[GAMMA] == pytest.approx(-Wdot * math.sin(gam) / V, rel=1e-12)
        assert dx[0] == pytest.approx(0.0, abs=1e-14)  # no across-wind drift


def test_across_the_wind_the_shear_turns_the_heading() -> None:
    """psi = 0 (flying along +x, the wind along -y), phi = 0: psidot = Wdot / (V cos(gamma)),
    and the shear adds nothing to Vdot (cos(gamma) sin(psi) = 0)."""
    wind = LogWind(VW_ref_mps=10.0, z_ref_m=31.5, h0_m=1e-3)
    z, V, gam, C_L = 5.0, 12.0, math.radians(30.0), 0.6
    x = np.array([0.0, 0.0, z, V, gam, 0.0, 0.0, C_L])
    dx = state_derivative(x, 0.0, 0.0, AIRFRAME, wind)
    Wdot = 10.0 * 12.0 * 0.5 / (5.0 * math.log(31500.0))  # 1.15855... m/s^2
    assert dx[PSI] == pytest.approx(Wdot / (V * math.cos(gam)), rel=1e-12)
    q_S = 0.5 * RHO * V * V * BIRD['S']
    drag = q_S * (0.02 + C_L * C_L / (math.pi * 14.5 * 0.9))
    assert dx[VA] == pytest.approx(-drag / BIRD['m'] - G * 0.5, rel=1e-12)


def test_log_wind_law_at_random_heights() -> None:
    """W and Wdot of eq. (4) at random heights above h0; at and below h0 W is held at 0 and its
    rate is 0 (the two agree: the lower turn of a cycle skims the sea)."""
    rng = np.random.default_rng(2)
    for VW_ref, z_ref, h0 in WINDS.values():
        wind = LogWind(VW_ref_mps=VW_ref, z_ref_m=z_ref, h0_m=h0)
        z = rng.uniform(h0, 60.0, 200)
        zdot = rng.normal(0.0, 5.0, 200)
        W, Wdot = np.array([_paper_wind(a, b, VW_ref, z_ref, h0) for a, b in zip(z, zdot,
                                                                              strict=True)]).T
        np.testing.assert_allclose(wind.speed_mps(z), W, rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(wind.rate_mps2(z, zdot), Wdot, rtol=1e-13)
        assert float(wind.speed_mps(z_ref)) == pytest.approx(VW_ref, rel=1e-15)
        assert float(wind.speed_mps(h0 / 4)) == 0.0
        assert wind.speed_mps(h0 / 4, SCALAR_MATH) == 0.0  # one state: math's own maximum
        assert wind.speed_mps(2 * h0, SCALAR_MATH) == pytest.approx(
            VW_ref * math.log(2.0) / math.log(z_ref / h0), rel=1e-13)
        # below h0 W is held at 0, so the wind a body meets there does not change: Wdot = 0,
        # W's own time derivative (a finite difference of speed_mps along the motion)
        assert float(wind.rate_mps2(h0 / 4, 2.0)) == 0.0
        assert float(wind.rate_mps2(h0, 2.0)) == 0.0
        dt = 1e-7
        assert float(wind.speed_mps(h0 / 4 + 2.0 * dt) - wind.speed_mps(h0 / 4)) / dt == 0.0


def test_energy_of_eq6_by_hand() -> None:
    """e = z + V^2/(2g) and E = m g e: z = 3 m, V = 14 m/s give e = 3 + 196/19.62 m."""
    x = np.array([0.0, 0.0, 3.0, 14.0, 0.2, 1.0, 0.1, 0.8])
    e = 3.0 + 196.0 / 19.62
    assert float(specific_energy_m(x)) == pytest.approx(e, rel=1e-15)
    assert float(total_energy_J(x, AIRFRAME)) == pytest.approx(8.5 * 9.81 * e, rel=1e-15)


@pytest.fixture(scope='module')
def windy_climb() -> Trajectory:
    """The default climb (WAN, 10 m/s of wind, phi = 10 deg), flown in this process."""
    climb = fly_point_mass(ClimbConfig())
    assert climb.end_reason == 'climb_end' and len(climb.t_s) > 1000
    return climb


def test_energy_rate_of_eq7_is_the_slope_of_e_along_a_flown_climb(windy_climb: Trajectory
                                                                  ) -> None:
    """The edot each state reports (the J_edot the sensor measures) is d/dt of e = z + V^2/(2g),
    a central difference of the flown e, to 1e-4 of its range."""
    x, t = windy_climb.x, windy_climb.t_s
    e = x[:, Z] + x[:, VA] ** 2 / (2.0 * G)
    slope = (e[2:] - e[:-2]) / (t[2:] - t[:-2])
    edot = windy_climb.column('edot')[1:-1]
    scale = float(np.ptp(edot))
    assert scale > 1.0, 'the climb must gain and lose energy'
    np.testing.assert_allclose(slope, edot, atol=1e-4 * scale)
    wind_share = edot - energy_rate_mps(x[1:-1].T, AIRFRAME, LogWind(VW_ref_mps=0.0, z_ref_m=1.0,
                                                                     h0_m=0.5))
    assert np.ptp(wind_share) > 0.5, 'the wind term of eq. (7) must matter along the climb'


def test_newton_in_the_inertial_frame_along_a_flown_climb(windy_climb: Trajectory) -> None:
    """m dv_g/dt = L + D + m g along the climb: the ground velocity's central difference equals
    lift (normal to the airspeed, banked by phi), drag (against it) and weight, per mass. This
    holds rows V_a, gamma and psi (shear and bank terms included) to a hand derivation."""
    x, t = windy_climb.x, windy_climb.t_s
    VW_ref, z_ref, h0 = 10.0, 31.5, 1e-3
    species = ClimbConfig().airframe()
    V, gam, psi, phi, C_L = (x[:, i] for i in (VA, GAMMA, PSI, PHI, CL))
    cg, sg, cp, sp = np.cos(gam), np.sin(gam), np.cos(psi), np.sin(psi)
    along = np.stack([cg * cp, cg * sp, sg], axis=1)  # unit airspeed
    up = np.stack([-sg * cp, -sg * sp, cg], axis=1)  # d(along)/d(gamma)
    side = np.stack([-sp, cp, np.zeros_like(sp)], axis=1)  # d(along)/d(psi) / cos(gamma)
    W = VW_ref * np.log(x[:, Z] / h0) / math.log(z_ref / h0)
    v_ground = V[:, None] * along - W[:, None] * np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(v_ground.T, ground_velocity_mps(x.T, ClimbConfig().wind()),
                               rtol=1e-12, atol=1e-12)
    q_S = 0.5 * RHO * V * V * species.S_m2
    L = q_S * C_L
    D = q_S * (species.CD0 + C_L * C_L / (math.pi * species.AR * species.oswald_e))
    force = (L * np.cos(phi))[:, None] * up + (L * np.sin(phi))[:, None] * side \
        - D[:, None] * along
    accel = force / species.m_kg - np.array([0.0, 0.0, G])
    slope = (v_ground[2:] - v_ground[:-2]) / (t[2:] - t[:-2])[:, None]
    scale = float(np.max(np.abs(accel)))
    np.testing.assert_allclose(slope, accel[1:-1], atol=2e-4 * scale)
    assert np.all(np.abs(phi - math.radians(10.0)) < 1e-15), 'b1 u1 = 0: the roll stays put'


def test_ground_speed_by_hand_in_wind() -> None:
    """|v_inertial| worked by hand: V_a 20 m/s, gamma 30 deg, psi 90 deg (upwind, +y) at the
    reference height of a 10 m/s wind blowing toward -y: (0, 20 cos 30 - 10, 20 sin 30)."""
    from soaring_sim.core.model import LogWind, ground_speed_mps

    wind = LogWind(VW_ref_mps=10.0, z_ref_m=10.0, h0_m=0.03)
    state = np.array([0.0, 0.0, 10.0, 20.0, math.radians(30.0), math.radians(90.0), 0.0, 1.0])
    by_hand = math.sqrt((20 * math.cos(math.radians(30)) - 10) ** 2 + 10.0 ** 2)
    assert float(ground_speed_mps(state, wind)) == pytest.approx(by_hand, rel=1e-12)


def test_total_energy_by_hand() -> None:
    """E = m g (z + V_a^2 / (2 g)), eq. (6) times m g: BBA at 5 m and 10 m/s, g = 9.81 typed."""
    from soaring_sim.core.model import total_energy_J
    from soaring_sim.core.species import get_airframe

    airframe = get_airframe('BBA')
    state = np.array([0.0, 0.0, 5.0, 10.0, 0.0, 1.0, 0.0, 1.0])
    by_hand = airframe.m_kg * 9.81 * (5.0 + 100.0 / (2 * 9.81))
    assert float(total_energy_J(state, airframe, g_mps2=9.81)) == pytest.approx(by_hand,
                                                                                rel=1e-12)


@pytest.mark.parametrize('a, b, larger', [(1.0, 2.0, 2.0), (2.0, 1.0, 2.0), (-3.0, -3.0, -3.0)])
def test_the_one_state_maximum_is_the_larger(a: float, b: float, larger: float) -> None:
    from soaring_sim.core.model import SCALAR_MATH

    assert SCALAR_MATH.maximum(a, b) == larger


def test_one_state_math_gives_nan_rows_where_numpy_gives_nan() -> None:
    """math.sqrt(-1) raises where np.sqrt(-1) is NaN: on_one_state turns the raise into NaN rows,
    and passes a finite answer through as floats."""
    from soaring_sim.core.model import on_one_state

    def root_rows(x: list[float], *, xp) -> list[float]:
        return [xp.sqrt(x[0]), 2.0 * x[0]]

    assert np.isnan(on_one_state(root_rows, np.array([-1.0]), 2)).all()
    with np.errstate(invalid='ignore'):
        assert np.isnan(np.sqrt(-1.0))  # what the batch path gives for the same state
    np.testing.assert_array_equal(on_one_state(root_rows, np.array([4.0]), 2), [2.0, 8.0])
