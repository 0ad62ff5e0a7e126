"""The vector kernel (climbs in lanes) equals the numpy engine, the reference, within the stated
tolerances climb by climb (soaring_sim.core.compiled.equality.batch_differences), on a few
thousand random grid climbs of both shipped sweeps, time-limited and diverging ones included;
each lane flies its climb as if alone; its ends are the hand-worked ones."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.core import compiled
from soaring_sim.core.batch import (
    SAMPLE_ORDERS,
    SampleSpec,
    airspeed_floor_instants,
    all_instants,
    fly_batch,
    upwind_instants,
)
from soaring_sim.core.compiled.equality import VECTOR_RTOL, batch_differences, own_sensitivity_J
from soaring_sim.core.config import ClimbConfig
from soaring_sim.sweep.chunks import FILTERS
from soaring_sim.sweep.config import load_sweep_config
from soaring_sim.sweep.step_study import grid_points, point_config

pytestmark = pytest.mark.skipif(compiled.engine_problem() is not None,
                                reason=str(compiled.engine_problem()))
CONFIGS = Path(__file__).resolve().parents[3] / 'configs'
LIMITED = ClimbConfig(dt_s=0.02, t_max_s=1.0)
ODD_CLIMBS = [LIMITED, dataclasses.replace(LIMITED, V0_mps=3.0),
              dataclasses.replace(LIMITED, z0_m=0.002, gamma0_deg=-60.0),
              dataclasses.replace(LIMITED, CL0=LIMITED.CL_max),
              dataclasses.replace(LIMITED, V0_mps=1e300)]
"""Ended by the time limit, a stall at the first check, a ground strike, C_L at its limit and
an overflow (diverged)."""


def vector(configs: list[ClimbConfig], **kwargs: object) -> object:
    return compiled.fly_batch_compiled(configs, which='vector', **kwargs)


@pytest.mark.parametrize('name', ['pennycuick', 'richardson'])
def test_random_grid_climbs_equal_the_numpy_engine_within_tolerance(name: str) -> None:
    """1,500 random grid points of a shipped sweep at its own step, with its own draws and
    filter; time-limited copies of 200 of them cut mid-climb at 0.6 s. A climb beyond the
    tolerance is allowed only as one whose own sensitivity explains it (a 1-ulp change of its
    start moves the numpy engine's delta_E at least a tenth as far), at most 1 in 500."""
    config = load_sweep_config(CONFIGS / f'{name}.yaml')
    points = [point_config(config, g, c) for g, c in grid_points(config, 1500, seed=5)]
    spec = SampleSpec(resamples=config.resamples, seed=3, every_steps=config.every_steps,
                      keep=FILTERS[config.selection.sample_filter], order=config.sample_order)
    reasons: set[str] = set()
    for objective in config.objectives:
        whole = [c for c in points if c.objective == objective]
        for climbs in (whole, [dataclasses.replace(c, t_max_s=0.6) for c in whole[:200]]):
            kwargs = {'climb_ids': np.arange(len(climbs), dtype=np.uint64) + 7, 'samples': spec,
                      'sample_floor_mps': np.full(len(climbs), 12.0)}
            reference, candidate = fly_batch(climbs, **kwargs), vector(climbs, **kwargs)
            differences = batch_differences(reference, candidate)
            assert len(differences) <= len(climbs) // 500  # a few, if any
            for d in (d for d in differences if not d.allowed):
                # only delta_E beyond the tolerance, in a climb so sensitive that the numpy
                # engine itself moves as far when V0 moves by its last bit
                assert d.why.startswith('delta_E_J'), d
                apart = abs(reference.delta_E_J[d.index] - candidate.delta_E_J[d.index])
                assert apart <= 10 * own_sensitivity_J(fly_batch, climbs[d.index]), d
            reasons |= set(reference.end_reasons())
    assert {'climb_end', 'ground_strike', 'time_limit'} <= reasons


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize('keep', [all_instants, upwind_instants, airspeed_floor_instants])
@pytest.mark.parametrize('order', SAMPLE_ORDERS)
def test_odd_climbs_and_every_filter_agree_on_one_and_two_threads(keep: object,
                                                                  order: str) -> None:
    config = load_sweep_config(CONFIGS / 'richardson.yaml')
    grid = [dataclasses.replace(point_config(config, g, c), dt_s=0.01, objective='wdot')
            for g, c in grid_points(config, 40, seed=3)]
    spec = SampleSpec(resamples=5, seed=11, every_steps=3, keep=keep, order=order)
    for climbs in (grid, ODD_CLIMBS):
        kwargs = {'climb_ids': np.arange(len(climbs)) + 1000, 'samples': spec,
                  'sample_floor_mps': np.full(len(climbs), 14.0)}
        reference = fly_batch(climbs, **kwargs)
        for threads in (1, 2):
            assert batch_differences(reference, vector(climbs, threads=threads, **kwargs)) == []
    assert {'time_limit', 'stall', 'diverged'} <= set(reference.end_reasons())


def test_each_lane_flies_its_climb_as_if_alone() -> None:
    """A batch of 45 grid climbs of very different lengths (more than the lanes: lanes are
    refilled and, at the end, compacted) gives each climb exactly what flying it alone gives."""
    config = load_sweep_config(CONFIGS / 'pennycuick.yaml')
    climbs = [point_config(config, g, c) for g, c in grid_points(config, 80, seed=9)]
    climbs = [dataclasses.replace(c, dt_s=0.01)
              for c in climbs if c.objective == climbs[0].objective][:45]
    spec = SampleSpec(resamples=4, seed=2, every_steps=2, keep=upwind_instants)
    ids = np.arange(len(climbs), dtype=np.uint64) * 3
    batch = vector(climbs, climb_ids=ids, samples=spec)
    for i, climb in enumerate(climbs):
        alone = vector([climb], climb_ids=ids[i:i + 1], samples=spec)
        for name in ('delta_E_J', 't_f_s', 'n_max', 'CL_min', 'CL_max', 'steps', 'end_code',
                     'limit_steps', 'J_in_phase'):
            assert getattr(batch, name)[i] == getattr(alone, name)[0], name
        for name, values in batch.samples.items():
            np.testing.assert_array_equal(values[i], alone.samples[name][0], err_msg=name)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_the_ends_are_the_hand_worked_ones() -> None:
    """As test_compiled's: 1.0 / 0.02 = 50 steps to the time limit; a stall and an overflow
    after one step; C_L started at CL_max stays there."""
    climbs = [ODD_CLIMBS[0], ODD_CLIMBS[1], ODD_CLIMBS[4], ODD_CLIMBS[3]]
    result = vector(climbs)
    assert result.end_reasons()[:3] == ['time_limit', 'stall', 'diverged']
    assert list(result.steps[:3]) == [50, 1, 1]
    assert list(result.t_f_s[:3]) == [1.0, 0.02, 0.02]
    assert result.CL_max[3] == LIMITED.CL_max


def test_the_tolerance_check_catches_a_difference() -> None:
    """batch_differences is not blind: a delta_E moved by 10 x the tolerance, an end code and
    a drawn flag changed are each reported, an end one step later is allowed."""
    climbs = ODD_CLIMBS[:4]
    spec = SampleSpec(resamples=2, every_steps=1)
    reference = fly_batch(climbs, samples=spec)
    changed = fly_batch(climbs, samples=spec)
    changed.delta_E_J[0] *= 1 + 10 * VECTOR_RTOL
    changed.end_code[1] = 4
    changed.drawn_passing[2, 0] = ~changed.drawn_passing[2, 0]
    changed.steps[3] += 1
    found = {(d.index, d.allowed) for d in batch_differences(reference, changed)}
    assert found == {(0, False), (1, False), (2, False), (3, True)}


@pytest.mark.parametrize('which', compiled.KERNELS)
def test_a_grid_chunk_built_as_columns_is_the_chunk_of_configs(which: str) -> None:
    """fly_grid_compiled (the kernel's columns from the grid's axes, no config per climb)
    gives exactly what the same climbs as ClimbConfigs give (initial state from degrees,
    airframe of the species)."""
    config = load_sweep_config(CONFIGS / 'pennycuick.yaml')
    combos = np.arange(3000, 3300)
    spec = SampleSpec(resamples=3, seed=1, every_steps=2, keep=airspeed_floor_instants)
    floor = np.full(len(combos), 9.0)
    for group in (0, len(config.groups()) - 1):
        by_configs = compiled.fly_batch_compiled(
            config.climb_configs_at(group, combos), samples=spec, sample_floor_mps=floor,
            which=which)
        by_columns = compiled.fly_grid_compiled(
            config.base_config(group), config.axis_values(combos), samples=spec,
            sample_floor_mps=floor, which=which)
        for name in ('delta_E_J', 't_f_s', 'n_max', 'steps', 'end_code', 'drawn_passing'):
            np.testing.assert_array_equal(getattr(by_columns, name), getattr(by_configs, name))
        for name, values in by_configs.samples.items():
            np.testing.assert_array_equal(by_columns.samples[name], values, err_msg=name)
