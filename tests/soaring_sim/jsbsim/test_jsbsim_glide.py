"""Still air, controller off: JSBSim's glide against the point-mass model of the same airframe."""

from __future__ import annotations

import math

import pytest

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.species import get_airframe
from soaring_sim.jsbsim.airframes import identify_minisgs_like
from soaring_sim.jsbsim.glide import jsbsim_glide, point_mass_glide


def test_registered_airframe_is_the_xml_fit() -> None:
    fit = identify_minisgs_like('minisgs').airframe
    registered = get_airframe('minisgs')
    assert registered.m_kg == pytest.approx(11.07 * 0.45359237, rel=1e-4)  # XML emptywt
    assert registered.S_m2 == pytest.approx(42.23 * 0.3048**2, rel=1e-4)  # XML wingarea
    assert registered.AR == pytest.approx(8.0**2 / 42.23, rel=1e-4)  # XML span^2/area
    assert registered.CD0 == pytest.approx(fit.CD0, rel=1e-3)
    assert registered.oswald_e == pytest.approx(fit.oswald_e, rel=1e-3)
    assert ClimbConfig(species='minisgs').airframe().name == 'minisgs'


@pytest.mark.parametrize('CL', [0.5, 0.8])
def test_glide_matches_point_mass_within_5_percent(CL: float) -> None:
    airframe = get_airframe('minisgs')
    ref = point_mass_glide(airframe, CL)
    # independent check of the reference: trim speed from L = W
    assert ref.V_a_mps == pytest.approx(
        math.sqrt(2 * airframe.m_kg * 9.81 / (1.24 * airframe.S_m2 * CL)), rel=1e-3)
    glide = jsbsim_glide('minisgs', airframe, CL, settle_s=30.0, average_s=10.0)
    assert glide.L_over_D == pytest.approx(ref.L_over_D, rel=0.05)  # measured 0.1 %, 1.9 %
    assert glide.sink_mps == pytest.approx(ref.sink_mps, rel=0.05)  # 1.0 %, 3.7 %
    assert glide.V_a_mps == pytest.approx(ref.V_a_mps, rel=0.03)
