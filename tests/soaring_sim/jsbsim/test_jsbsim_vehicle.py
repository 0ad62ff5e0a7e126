"""JSBSimVehicle: wind applied, determinism, bad names, a crash, the in-process loop."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.loop import Controller, fly_vehicle
from soaring_sim.jsbsim.climb_setup import climb_setup
from soaring_sim.jsbsim.vehicle import JSBSimVehicle

FT = 0.3048


def default_climb_config(**overrides: Any) -> ClimbConfig:
    """The minisgs climb set-up with the wind and C_L0 these tests' known answers assume."""
    return config_from_mapping(climb_setup('jsbsim:minisgs') | {'VW_ref_mps': 5.0, 'CL0': 0.4}
                               | overrides)


def test_wind_applied_is_log_law_at_height() -> None:
    config = default_climb_config()
    vehicle = JSBSimVehicle(config)
    for _ in range(400):
        vehicle.step(0.0)
    z = vehicle.jsbsim_property('position/h-agl-ft') * FT
    expected = 5.0 * math.log(z / 0.03) / math.log(10.0 / 0.03)  # W(z), independent formula
    assert vehicle.jsbsim_property('atmosphere/wind-north-fps') * FT == pytest.approx(-expected,
                                                                                     rel=1e-12)
    assert abs(vehicle.jsbsim_property('atmosphere/wind-east-fps')) < 1e-12  # round-off
    assert vehicle.report().derived[5] == pytest.approx(expected, rel=1e-12)


def test_initial_state_in_project_frames() -> None:
    config = default_climb_config()
    x = JSBSimVehicle(config).report().x
    assert x[2] == pytest.approx(2.0, abs=1e-6)
    assert x[3] == pytest.approx(10.0, rel=1e-9)
    assert x[5] == pytest.approx(math.pi / 2, abs=1e-9)  # upwind, north
    assert x[6] == pytest.approx(math.radians(10.0), abs=1e-9)
    assert x[7] == pytest.approx(0.4, abs=1e-5)


def test_two_runs_bit_identical_and_reset() -> None:
    config = default_climb_config(t_max_s=2.0)
    a = fly_vehicle(JSBSimVehicle(config), Controller(config))
    vehicle = JSBSimVehicle(config)
    b = fly_vehicle(vehicle, Controller(config))
    vehicle.reset()
    c = fly_vehicle(vehicle, Controller(config))
    assert a.end_reason in END_REASONS
    for other in (b, c):
        assert np.array_equal(a.x, other.x) and np.array_equal(a.derived, other.derived)
        assert other.end_reason == a.end_reason


@pytest.mark.parametrize('name', ['nope', '', '../minisgs'])
def test_bad_aircraft_name_is_one_line_value_error(name: str) -> None:
    with pytest.raises(ValueError) as info:
        JSBSimVehicle(default_climb_config(), name)
    assert '\n' not in str(info.value) and 'minisgs' in str(info.value)


def test_dive_into_ground_ends_ground_strike() -> None:
    config = ClimbConfig(species='minisgs', VW_ref_mps=0.0, z0_m=1.0, V0_mps=10.0,
                         gamma0_deg=-30.0, CL0=0.2, phi_deg=0.0, V_min_mps=1.0, t_max_s=5.0)
    trajectory = fly_vehicle(JSBSimVehicle(config), Controller(config))
    assert trajectory.end_reason == 'ground_strike'
    assert trajectory.x[-1, 2] <= 0.03 + 1e-3 or trajectory.x[-1, 2] <= 1e-3


def test_energy_definition_matches_point_mass() -> None:
    config = default_climb_config()
    report = JSBSimVehicle(config).report()
    m = 11.07 * 0.45359237  # the XML's empty weight
    z, V = report.x[2], report.x[3]
    assert report.derived[0] == pytest.approx(m * 9.81 * (z + V * V / (2 * 9.81)), rel=1e-6)
