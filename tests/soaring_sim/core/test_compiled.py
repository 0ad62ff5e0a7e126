"""The compiled batch engine: built from the model's own functions, each of its climbs is the
climb ``fly_climb`` flies alone, it gives the numpy engine's results bit for bit (summaries,
draws in both orders, every filter, on 1 and 2 threads), and a sweep's bag is the same on both
engines."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.core import compiled
from soaring_sim.core.batch import (
    SAMPLE_FIELDS,
    SAMPLE_ORDERS,
    SampleSpec,
    airspeed_floor_instants,
    all_instants,
    fly_batch,
    upwind_instants,
)
from soaring_sim.core.climb import fly_climb
from soaring_sim.core.config import ClimbConfig
from soaring_sim.sweep.bag import read_sweep
from soaring_sim.sweep.config import load_sweep_config, sweep_config_from_mapping
from soaring_sim.sweep.run import run_sweep
from soaring_sim.sweep.step_study import grid_points, point_config
from sweep_helpers import TINY_SWEEP

pytestmark = pytest.mark.skipif(compiled.engine_problem() is not None,
                                reason=str(compiled.engine_problem()))
CONFIGS = Path(__file__).resolve().parents[3] / 'configs'
ENGINES = {'numpy': fly_batch, 'compiled': compiled.fly_batch_compiled}
SUMMARY = ('delta_E_J', 'n_max', 'CL_min', 'CL_max', 't_f_s', 'end_code', 'steps',
           'any_passing', 'drawn_passing')


@pytest.fixture(scope='module', autouse=True)
def kernel_ready() -> None:
    """Compile (or load from numba's cache) before the tests."""
    compiled.warm_up()


def _grid_climbs(name: str, count: int, seed: int) -> list[ClimbConfig]:
    config = load_sweep_config(CONFIGS / name)
    return [dataclasses.replace(point_config(config, g, c), dt_s=0.01)
            for g, c in grid_points(config, count, seed)]


@pytest.mark.parametrize('engine', sorted(ENGINES))
@pytest.mark.parametrize('name', ['pennycuick.yaml', 'richardson.yaml'])
def test_each_climb_of_a_batch_is_the_climb_flown_alone(engine: str, name: str) -> None:
    climbs = _grid_climbs(name, 6, seed=7)
    for objective in sorted({c.objective for c in climbs}):
        group = [c for c in climbs if c.objective == objective]
        batch = ENGINES[engine](group)
        for i, config in enumerate(group):
            alone = fly_climb(config)
            E = alone.column('E')
            assert batch.delta_E_J[i] == pytest.approx(E[-1] - E[0], rel=1e-9, abs=1e-9)
            assert batch.end_reasons()[i] == alone.end_reason
            assert batch.steps[i] == len(alone.t_s) - 1
            assert batch.n_max[i] == pytest.approx(alone.column('n').max(), rel=1e-9)
            assert batch.CL_min[i] == pytest.approx(alone.x[:, -1].min(), rel=1e-9)
            assert batch.CL_max[i] == pytest.approx(alone.x[:, -1].max(), rel=1e-9)


@pytest.mark.parametrize('keep', [all_instants, upwind_instants, airspeed_floor_instants])
@pytest.mark.parametrize('order', SAMPLE_ORDERS)
def test_the_engines_agree_bit_for_bit(keep: object, order: str) -> None:
    climbs = [c for c in _grid_climbs('richardson.yaml', 40, seed=3) if c.objective == 'wdot']
    ids = np.arange(1000, 1000 + len(climbs))
    floor = np.full(len(climbs), 14.0)
    spec = SampleSpec(resamples=5, seed=11, every_steps=3, keep=keep, order=order)
    numpy_result = fly_batch(climbs, climb_ids=ids, samples=spec, sample_floor_mps=floor)
    for threads in (1, 2):
        result = compiled.fly_batch_compiled(climbs, climb_ids=ids, samples=spec,
                                             sample_floor_mps=floor, threads=threads)
        for name in SUMMARY:
            np.testing.assert_array_equal(getattr(result, name), getattr(numpy_result, name),
                                          err_msg=name)
        for name in SAMPLE_FIELDS:
            np.testing.assert_array_equal(result.samples[name], numpy_result.samples[name],
                                          err_msg=name)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_a_diverging_or_limited_climb_ends_alike() -> None:
    base = ClimbConfig(dt_s=0.02, t_max_s=1.0)
    climbs = [base, dataclasses.replace(base, V0_mps=3.0),
              dataclasses.replace(base, z0_m=0.002, gamma0_deg=-60.0),
              dataclasses.replace(base, CL0=base.CL_max), dataclasses.replace(base, V0_mps=1e300)]
    a, b = fly_batch(climbs), compiled.fly_batch_compiled(climbs)
    assert {'time_limit', 'stall', 'diverged'} <= set(a.end_reasons())
    for name in SUMMARY[:7]:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_twins_are_the_model_s_own_code() -> None:
    from soaring_sim.core.model import state_derivative
    twin = compiled.twin(state_derivative)
    assert twin.py_func.__code__ is state_derivative.__code__


def test_an_unknown_engine_or_filter_is_refused() -> None:
    with pytest.raises(ValueError, match='engine must be one of'):
        compiled.resolve_engine('jax')
    with pytest.raises(ValueError, match='sample filters'):
        compiled.fly_batch_compiled([ClimbConfig()], samples=SampleSpec(
            keep=lambda x, d, plant, floor: x[0] > 0))


TINY = TINY_SWEEP | {'name': 'tiny-engines'}


def test_a_tiny_sweep_gives_the_same_bag_on_both_engines(tmp_path: Path) -> None:
    config = sweep_config_from_mapping(TINY)
    outcomes = {engine: run_sweep(config, tmp_path / engine, progress=False, engine=engine)
                for engine in ('numpy', 'compiled')}
    assert outcomes['numpy'].counts == outcomes['compiled'].counts
    bags = {engine: read_sweep(outcome.bag) for engine, outcome in outcomes.items()}
    for table in ('climbs', 'samples'):
        left, right = getattr(bags['numpy'], table), getattr(bags['compiled'], table)
        assert left.keys() == right.keys()
        for name in left:
            np.testing.assert_array_equal(left[name], right[name], err_msg=f'{table}.{name}')
