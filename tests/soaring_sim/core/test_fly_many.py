"""Flying a mixed list of climbs: grouped on the batch engine, outcomes back in the list's order,
equal to each climb flown alone."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import batch_ready, fly_any, fly_each, fly_many
from soaring_sim.vehicles import fly_climb

BASE = ClimbConfig(dt_s=0.005)
MIXED = [dataclasses.replace(BASE, objective='wdot', a1=0.3),
         dataclasses.replace(BASE, species='GHA', VW_ref_mps=8.0, z0_m=0.5, V0_mps=16.0),
         dataclasses.replace(BASE, dt_s=0.01, CL0=0.75),
         dataclasses.replace(BASE, objective='wdot', phi_deg=20.0)]
"""Two objectives and two steps: three batches, interleaved in the list."""


@pytest.mark.parametrize('engine', ['numpy', 'compiled'])
def test_a_mixed_list_comes_back_in_order_as_each_climb_alone(engine: str) -> None:
    flown = fly_many(MIXED, engine=engine)
    assert len(flown) == len(MIXED)
    for i, config in enumerate(MIXED):
        alone = fly_climb(config)
        E = alone.column('E')
        assert flown.delta_E_J[i] == pytest.approx(E[-1] - E[0], rel=1e-9)
        assert flown.t_f_s[i] == pytest.approx(alone.t_s[-1], rel=1e-12)
        assert flown.n_max[i] == pytest.approx(alone.column('n').max(), rel=1e-9)
        assert flown.end_reasons[i] == alone.end_reason
    picked = flown.take(np.array([3, 0]))
    assert picked.end_reasons == (flown.end_reasons[3], flown.end_reasons[0])


def test_a_sensor_fault_or_another_vehicle_flies_one_at_a_time() -> None:
    noisy = dataclasses.replace(BASE, noise_sigma=0.05, seed=3)
    assert batch_ready(BASE) and not batch_ready(noisy)
    assert batch_ready(dataclasses.replace(BASE, bias=0.3))  # the one fault batches fly
    with pytest.raises(ValueError, match='ideal sensor'):
        fly_many([noisy])
    flown = fly_any([BASE, noisy])
    assert flown.delta_E_J.tolist() == fly_each([BASE, noisy]).delta_E_J.tolist()


def test_one_at_a_time_gives_each_trajectorys_own_outcome() -> None:
    """The outcome of a climb flown alone is its trajectory's: delta_E = E at the end less E at
    the start, t_f its last time, n_max and the C_L range over it; and it equals the batch
    engine's where both can fly the climb."""
    noisy = dataclasses.replace(BASE, noise_sigma=0.05, seed=3)
    flown = fly_each([BASE, noisy])
    for i, config in enumerate((BASE, noisy)):
        trajectory = fly_climb(config)
        E = trajectory.column('E')
        assert flown.delta_E_J[i] == pytest.approx(E[-1] - E[0], rel=1e-12)
        assert flown.t_f_s[i] == trajectory.t_s[-1] and trajectory.t_s[-1] > 1.0
        assert flown.n_max[i] == trajectory.column('n').max()
    batch = fly_many([BASE], engine='numpy')
    assert flown.delta_E_J[0] == pytest.approx(batch.delta_E_J[0], rel=1e-9)
    assert flown.t_f_s[0] == pytest.approx(batch.t_f_s[0], rel=1e-12)


def test_only_the_point_mass_is_batch_ready() -> None:
    for vehicle in ('jsbsim:WAN', 'jsbsim:minisgs'):
        assert not batch_ready(dataclasses.replace(BASE, vehicle=vehicle))
