"""Each bird of the paper, flown by JSBSim in a held still-air glide, has the point mass's
L/D and sink within 2% at C_L 0.5 and 1.0: the same polar, C_D0 0.02 and e 0.9."""

from __future__ import annotations

import math

import pytest

from soaring_sim.core.species import get_airframe
from soaring_sim.jsbsim.birds.spec import BIRDS
from soaring_sim.jsbsim.glide import jsbsim_glide, point_mass_glide


@pytest.mark.parametrize('CL', [0.5, 1.0])
@pytest.mark.parametrize('bird', sorted(BIRDS))
def test_the_glide_is_the_point_mass_glide(bird: str, CL: float) -> None:
    airframe = get_airframe(bird)
    ref = point_mass_glide(airframe, CL)
    # the reference by hand: L/D = C_L / (0.02 + C_L^2 / (pi AR 0.9))
    assert ref.L_over_D == pytest.approx(CL / (0.02 + CL * CL / (math.pi * airframe.AR * 0.9)))
    glide = jsbsim_glide(bird, airframe, CL, settle_s=30.0, average_s=10.0, dt_s=0.005)
    assert glide.L_over_D == pytest.approx(ref.L_over_D, rel=0.02)  # measured within 0.63%
    assert glide.sink_mps == pytest.approx(ref.sink_mps, rel=0.02)  # within 0.44%
    assert glide.V_a_mps == pytest.approx(ref.V_a_mps, rel=0.01)  # within 0.2%
