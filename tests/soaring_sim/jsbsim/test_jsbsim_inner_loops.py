"""The inner loops of the JSBSim glider: the elevator tracks a C_L step, the ailerons hold the
bank. Figures measured on the still-air glide of minisgs at C_L 0.5 (docs/jsbsim.md, inner
loops)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soaring_sim.core.config import config_from_mapping
from soaring_sim.jsbsim.vehicle import JSBSimVehicle

M_KG, S_M2, RHO = 11.07 * 0.45359237, 42.23 * 0.3048**2, 1.24
"""minisgs' mass and wing area from its XML, the project's air density."""
V_TRIM_MPS = math.sqrt(2 * M_KG * 9.81 / (RHO * S_M2 * 0.5))
"""Speed of a glide at C_L 0.5 (L = W), about 6.4 m/s."""


def _glider(phi_deg: float) -> JSBSimVehicle:
    return JSBSimVehicle(config_from_mapping({
        'species': 'minisgs', 'vehicle': 'jsbsim:minisgs', 'VW_ref_mps': 0.0, 'z0_m': 30.0,
        'V0_mps': V_TRIM_MPS, 'CL0': 0.5, 'phi_deg': phi_deg, 'gamma0_deg': -2.0,
        'CL_max': 1.1, 'V_min_mps': 3.0, 't_max_s': 60.0}))


def test_the_elevator_loop_follows_a_C_L_step() -> None:
    glider = _glider(0.0)
    dt = glider.dt_s
    for _ in range(round(5.0 / dt)):  # settle on C_L 0.5
        glider.step(0.0)
    glider.step(0.2 / dt)  # the target steps to 0.7 in one step
    flown = []
    for _ in range(round(3.0 / dt)):
        glider.step(0.0)
        flown.append(glider.inner_loop_values()['C_L_flown'])
    flown = np.array(flown)
    assert glider.inner_loop_values()['C_L_target'] == pytest.approx(0.7)
    rise_s = (np.argmax(flown >= 0.5 + 0.9 * 0.2) + 1) * dt
    assert rise_s < 0.15  # measured 0.07 s
    assert float(flown[round(1.0 / dt):].mean()) == pytest.approx(0.7, abs=0.03)  # 0.689


def test_the_aileron_loop_holds_the_bank() -> None:
    glider = _glider(10.0)
    for _ in range(round(3.0 / glider.dt_s)):
        glider.step(0.0)
    assert math.degrees(glider.report().x[6]) == pytest.approx(10.0, abs=1.0)
