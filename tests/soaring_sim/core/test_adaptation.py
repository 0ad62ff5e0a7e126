"""The adaptation test against climbs flown one at a time with the gains and C_L0 set by hand:
every start three ways, the best constant C_L against a brute-force line, the gradients against
hand differences, the load factor at the start against L / (m g) worked out here."""

from __future__ import annotations

import dataclasses
import math
from functools import partial

import numpy as np
import pytest

from soaring_sim.core.adaptation import (
    ADAPTATION_CL0,
    Adaptation,
    adaptation,
    best_constant,
    constant_gradients,
    fly_unique,
    gradient_sign,
    start_load_factor,
)
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import fly_many
from soaring_sim.core.model import G_MPS2, RHO_KGPM3
from soaring_sim.core.seeking_criteria import Floors
from soaring_sim.vehicles import fly_climb

BASE = ClimbConfig(species='BBA', phi_deg=5.0, VW_ref_mps=8.0, z0_m=0.5, V0_mps=16.0,
                   dt_s=0.005, omega_radps=6.0, a1=0.8, a2=0.6)
NUMPY = partial(fly_many, engine='numpy')


def _gain(config: ClimbConfig) -> float:
    E = fly_climb(config).column('E')
    return float(E[-1] - E[0])


def test_adaptation_flies_every_start_three_ways_as_by_hand() -> None:
    (test,) = adaptation([BASE], fly=NUMPY)
    assert test.CL0 == ADAPTATION_CL0
    for i, c0 in enumerate(test.CL0):
        start = dataclasses.replace(BASE, CL0=c0)
        flown = fly_climb(start)
        assert test.esc_J[i] == pytest.approx(_gain(start), rel=1e-9)
        assert test.dither_J[i] == pytest.approx(_gain(dataclasses.replace(start, a1=0.0)),
                                                 rel=1e-9)
        assert test.constant_J[i] == pytest.approx(
            _gain(dataclasses.replace(start, a1=0.0, a2=0.0)), rel=1e-9)
        assert bool(test.complete[i]) == (flown.end_reason == 'climb_end')
        at_limit = (flown.x[:, 7] <= BASE.CL_min) | (flown.x[:, 7] >= BASE.CL_max)
        assert test.limit_share[i] == pytest.approx(at_limit.mean(), abs=1e-12)
    assert test.dither_swing == pytest.approx(0.6 / math.sqrt(6.0))


def test_the_load_factor_at_the_start_is_lift_over_weight_by_hand() -> None:
    """BBA: m 3.79 kg, S 0.356 m^2 (Table 1); n0 = rho V0^2 S C_L0 / (2 m g)."""
    for c0 in (0.5, 1.0, 1.5):
        expected = 0.5 * RHO_KGPM3 * 16.0 ** 2 * 0.356 * c0 / (3.79 * G_MPS2)
        assert start_load_factor(dataclasses.replace(BASE, CL0=c0)) == pytest.approx(
            expected, rel=1e-12)


def test_the_best_constant_C_L_is_the_best_of_a_brute_force_line() -> None:
    """Against every constant C_L from 0.3 to 1.5 at 0.005, flown alone: the best found is
    within one fine step of the line's best and gains as much, to 0.1%."""
    (best_CL,), (best_J,) = best_constant([BASE], fly=NUMPY)
    line = np.round(np.arange(0.3, 1.5 + 1e-9, 0.005), 3)
    gains = fly_many([dataclasses.replace(BASE, CL0=float(c), a1=0.0, a2=0.0) for c in line],
                     engine='numpy')
    complete = gains.complete
    j = int(np.flatnonzero(complete)[np.argmax(gains.delta_E_J[complete])])
    assert abs(best_CL - line[j]) <= 0.005 + 1e-12
    assert best_J == pytest.approx(gains.delta_E_J[j], rel=1e-3)


def test_the_gradients_are_central_differences_one_sided_at_a_limit() -> None:
    (g,) = constant_gradients([BASE], (1.0, 1.5), steps=(0.05,), fly=NUMPY)

    def held(c0: float) -> float:
        return _gain(dataclasses.replace(BASE, CL0=c0, a1=0.0, a2=0.0))
    assert g[0, 0] == pytest.approx((held(1.05) - held(0.95)) / 0.1, rel=1e-9)
    assert g[1, 0] == pytest.approx((held(1.5) - held(1.45)) / 0.05, rel=1e-9)
    assert gradient_sign(np.array([[1.0, 2.0], [-1.0, -3.0], [-1.0, 2.0]])).tolist() == \
        [1, -1, 0]


def test_equal_climbs_are_flown_once() -> None:
    flown: list[int] = []

    def counting(configs: list[ClimbConfig]):  # noqa: ANN202
        flown.append(len(configs))
        return NUMPY(configs)
    other = dataclasses.replace(BASE, CL0=1.25)
    out = fly_unique([BASE, other, BASE, BASE, other], counting)
    assert flown == [2]
    assert out.delta_E_J[0] == out.delta_E_J[2] == out.delta_E_J[3]
    assert out.delta_E_J[1] == out.delta_E_J[4] != out.delta_E_J[0]


def test_a_hand_built_test_is_judged_and_tabled() -> None:
    test = Adaptation(CL0=(0.75, 1.0, 1.5), esc_J=np.array([90.0, 100.0, 90.0]),
                      dither_J=np.array([40.0, 95.0, 50.0]),
                      constant_J=np.array([20.0, 95.0, 40.0]),
                      complete=np.array([True, True, True]), limit_share=np.zeros(3),
                      J_in_phase=np.array([0.2, 0.1, -0.3]),
                      start_load=np.array([1.3, 1.8, 2.6]),
                      gradients_J=np.array([[50.0, 60.0], [5.0, 6.0], [-9.0, -8.0]]),
                      best_CL=1.05, best_J=100.0, dither_swing=0.3)
    assert test.seeks(Floors()) and test.failed(Floors()) == []
    assert test.worst_closure() == pytest.approx(50 / 60)
    rows = test.rows()
    assert [r['closure'] for r in rows] == pytest.approx([70 / 80, 1.0, 50 / 60])
    assert [r['gradient_sign'] for r in rows] == [1, 1, -1]
    worse = dataclasses.replace(test, J_in_phase=np.array([-0.2, 0.1, -0.3]))
    assert worse.failed(Floors()) == ['right_sign']
