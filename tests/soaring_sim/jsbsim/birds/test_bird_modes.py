"""The birds' modes and inner loops, measured in JSBSim, against textbook estimates: the
phugoid of Lanchester (w = sqrt(2) g/V, zeta = 1/(sqrt(2) L/D)), the roll subsidence
tau = 2 V Ixx / (-Cl_p qbar S b^2), and a C_L loop that follows the ESC's 10 rad/s dither."""

from __future__ import annotations

import math

import pytest

from soaring_sim.core.model import RHO_KGPM3
from soaring_sim.core.species import get_airframe
from soaring_sim.jsbsim.birds.spec import bird_spec
from soaring_sim.jsbsim.glide import point_mass_glide
from soaring_sim.jsbsim.modes import longitudinal_modes, roll_mode
from soaring_sim.jsbsim.tracking import track


@pytest.mark.parametrize('bird', ['WAN', 'BBA'])
def test_modes_are_the_textbooks_for_a_bird_of_that_size(bird: str) -> None:
    airframe, spec = get_airframe(bird), bird_spec(bird)
    glide = point_mass_glide(airframe, 0.8)
    short, phugoid = longitudinal_modes(bird, 0.8)
    assert 5.0 < short.omega_radps < 25.0 and 0.2 < short.zeta < 0.8  # WAN 10.3, 0.41
    # named by their eigenvectors: the short period moves alpha, the phugoid the airspeed
    assert short.alpha_share > 0.9 and phugoid.alpha_share < 0.1  # WAN 0.98, 0.05
    assert phugoid.omega_radps == pytest.approx(math.sqrt(2) * 9.81 / glide.V_a_mps, rel=0.15)
    assert phugoid.zeta == pytest.approx(1 / (math.sqrt(2) * glide.L_over_D), rel=0.3)
    q_S = 0.5 * RHO_KGPM3 * glide.V_a_mps ** 2 * airframe.S_m2
    tau = 2 * glide.V_a_mps * spec.inertia_kgm2[0] / (-spec.Cl_p * q_S * spec.span_m ** 2)
    assert roll_mode(bird, 0.8).tau_s == pytest.approx(tau, rel=0.15)  # WAN 0.073 s


def test_the_wan_loop_follows_the_dither_without_reaching_a_stop() -> None:
    """At 10 rad/s the flown C_L keeps its swing (gain within 10%) and phase (within 15 deg),
    its rms error within 15% of the swing's (measured 5.1%), the elevator far from its 20 deg
    stops."""
    at = track('WAN', 10.0)
    assert at.gain == pytest.approx(1.0, abs=0.1)
    assert abs(at.phase_deg) < 15.0
    assert at.rms_error_share < 0.15
    assert at.elevator_max_deg < 5.0
