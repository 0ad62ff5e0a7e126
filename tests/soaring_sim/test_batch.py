"""The batch engine: one climb at a time and many at once agree, the draws are keyed by climb id,
the filters select what they say, and mixed settings are refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from soaring_sim.batch import (
    SAMPLE_FIELDS,
    SampleSpec,
    airspeed_floor_instants,
    all_instants,
    fly_batch,
    instant_keys,
    upwind_instants,
    wind_along_flight_mps,
)
from soaring_sim.climb import Plant, fly_climb
from soaring_sim.config import ClimbConfig
from soaring_sim.model import GAMMA, PSI, VA, Z

BASE = ClimbConfig(dt_s=0.01)
CONFIGS = [dataclasses.replace(BASE, species=s, phi_deg=phi, psi0_deg=psi, VW_ref_mps=vw)
           for s, phi, psi, vw in [('WAN', 0.0, 90.0, 8.0), ('BBA', 20.0, 60.0, 12.0),
                                   ('GHA', -30.0, 120.0, 6.0), ('WAN_b', 10.0, 45.0, 10.0)]]


def test_each_climb_of_a_batch_is_the_climb_flown_alone() -> None:
    batch = fly_batch(CONFIGS)
    for i, config in enumerate(CONFIGS):
        alone = fly_climb(config)
        E = alone.column('E')
        assert batch.delta_E_J[i] == pytest.approx(E[-1] - E[0], rel=1e-12)
        assert batch.end_reasons()[i] == alone.end_reason
        assert batch.n_max[i] == pytest.approx(alone.column('n').max(), rel=1e-12)
        assert batch.steps[i] == len(alone.t_s) - 1


def test_draws_depend_on_the_climb_id_not_on_the_batch() -> None:
    spec = SampleSpec(resamples=4, seed=3, every_steps=1)
    ids = np.array([10, 11, 12, 13])
    whole = fly_batch(CONFIGS, climb_ids=ids, samples=spec)
    part = fly_batch(CONFIGS[2:], climb_ids=ids[2:], samples=spec)
    for name in SAMPLE_FIELDS:
        np.testing.assert_array_equal(whole.samples[name][2:], part.samples[name])
    other_seed = fly_batch(CONFIGS, climb_ids=ids, samples=dataclasses.replace(spec, seed=4))
    assert not np.array_equal(other_seed.samples['t_s'], whole.samples['t_s'])
    assert np.all(whole.samples['t_s'] <= whole.t_f_s[:, None])


def test_an_airspeed_floor_above_every_instant_leaves_nan() -> None:
    spec = SampleSpec(resamples=2, keep=airspeed_floor_instants)
    result = fly_batch(CONFIGS[:2], samples=spec, sample_floor_mps=np.array([0.0, 99.0]))
    assert np.all(np.isfinite(result.samples['V_a'][0]))
    assert np.all(np.isnan(result.samples['V_a'][1]))


def test_filters_select_what_they_name() -> None:
    plant = Plant.from_config(BASE)
    x = np.zeros((8, 4))
    x[Z], x[VA], x[GAMMA] = 1.0, 15.0, 0.0
    x[PSI] = np.radians([90.0, 200.0, 30.0, 90.0])  # W(1 m) is 5.5 m/s
    x[VA, 3] = 5.0  # slower than the wind at 1 m: drifts downwind though heading upwind
    floor = np.full(4, 10.0)
    assert list(upwind_instants(x, np.zeros((6, 4)), plant, floor)) == [True, False, True,
                                                                        False]
    assert list(airspeed_floor_instants(x, np.zeros((6, 4)), plant, floor)) == [True] * 3 + [
        False]
    assert all_instants(x, np.zeros((6, 4)), plant, floor).all()
    np.testing.assert_allclose(wind_along_flight_mps(x, 8.0)[:1], [-8.0])


def test_instant_keys_are_fixed_nonzero_and_distinct() -> None:
    keys = instant_keys(7, np.array([0, 1, 2]), 5, 10)
    assert keys.shape == (3, 10) and np.all(keys > 0)
    np.testing.assert_array_equal(keys, instant_keys(7, np.array([0, 1, 2]), 5, 10))
    assert len(np.unique(keys)) == keys.size


def test_mixed_shared_settings_and_sensor_faults_are_refused() -> None:
    with pytest.raises(ValueError, match=r'must share objective'):
        fly_batch([BASE, dataclasses.replace(BASE, objective='wdot')])
    with pytest.raises(ValueError, match=r'must share dt_s'):
        fly_batch([BASE, dataclasses.replace(BASE, dt_s=0.005)])
    with pytest.raises(ValueError, match=r'ideal sensor'):
        fly_batch([dataclasses.replace(BASE, bias=0.1)])
    with pytest.raises(ValueError, match=r'no climbs'):
        fly_batch([])
