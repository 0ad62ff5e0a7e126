"""Flights of cycles: in calm air the energy only drains, by the drag's work; the numpy batch
engine flies what the in-process loop flies, cycle for cycle."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.core.cycles import result_rows
from soaring_sim.core.flights import concat_results, fly_flights
from soaring_sim.core.loop import fly_point_mass
from soaring_sim.soar.defaults import SOAR_DEFAULTS
from soaring_sim.soar.record import from_trajectory

RHO, CD0, OSWALD_E = 1.24, 0.02, 0.9
"""The paper's air density (kg/m^3), zero-lift drag coefficient and Oswald factor (Table 1)."""


def soaring(**changes) -> ClimbConfig:
    return config_from_mapping(dict(SOAR_DEFAULTS) | {'t_max_s': 40.0} | changes)


CALM = {
    'constant': {},
    'esc': {'a1': 0.05, 'a2': 1.0, 'omega_radps': 10.0},
    'roll-esc': {'roll_a1': 0.005, 'roll_a2': 0.05},
    'periodic': {'shape': 'periodic'},
    'BBA loitering': {'species': 'BBA', 'shape': 'loitering', 'V0_mps': 16.0},
}


@pytest.mark.parametrize('changes', CALM.values(), ids=CALM.keys())
def test_in_calm_air_no_cycle_gains_energy_and_the_loss_is_the_drag_work(changes) -> None:
    config = soaring(VW_ref_mps=0.0, **changes)
    flight = from_trajectory(fly_point_mass(config))
    rows = flight.rows()
    assert all(r['delta_E_J'] < 0.0 for r in rows), [r['delta_E_J'] for r in rows]
    c = flight.columns
    frame = config.airframe()
    k = 1.0 / (math.pi * frame.AR * OSWALD_E)
    drag_power = 0.5 * RHO * c['V_a'] ** 3 * frame.S_m2 * (CD0 + k * c['C_L'] ** 2)
    drag_work = float(np.sum(0.5 * (drag_power[1:] + drag_power[:-1]) * np.diff(c['t'])))
    lost = float(c['E'][0] - c['E'][-1])
    assert lost == pytest.approx(drag_work, rel=1e-6), (lost, drag_work)
    assert lost > 100.0  # a flight of many seconds, not a trivial one


def test_the_numpy_engine_flies_the_in_process_flight_cycle_for_cycle() -> None:
    configs = [soaring(VW_ref_mps=15.0, dt_s=0.005),
               soaring(VW_ref_mps=9.0, dt_s=0.005),  # too little wind: ends by ground strike
               soaring(VW_ref_mps=15.0, dt_s=0.005, a1=0.05, a2=1.0),
               soaring(VW_ref_mps=16.0, dt_s=0.005, shape='periodic', roll_a2=0.05)]
    result = fly_flights(configs)
    assert len({int(c) for c in result.cycles}) > 1  # flights of different lengths
    for i, config in enumerate(configs):
        flight = from_trajectory(fly_point_mass(config))
        expected, got = flight.rows(), result_rows(result, i)
        assert len(got) == len(expected) >= 2
        for a, b in zip(got, expected, strict=True):
            assert a.keys() == b.keys()
            for key in a:
                assert a[key] == pytest.approx(b[key], rel=1e-9, abs=1e-9), (i, a['cycle'], key)
        assert result.t_f_s[i] == pytest.approx(flight.columns['t'][-1], abs=1e-12)


def test_results_of_batches_flown_apart_join_in_order() -> None:
    configs = [soaring(VW_ref_mps=v, dt_s=0.01, t_max_s=20.0) for v in (12.0, 15.0, 18.0)]
    whole = fly_flights(configs)
    joined = concat_results([fly_flights(configs[:1]), fly_flights(configs[1:])])
    for field in dataclasses.fields(whole):
        a, b = getattr(whole, field.name), getattr(joined, field.name)
        if field.name == 'cycle':
            for name in a:
                np.testing.assert_array_equal(a[name], b[name])
        else:
            np.testing.assert_array_equal(a, b)
