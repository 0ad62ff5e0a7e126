"""The compiled batch engine gives the numpy engine's results (summaries, draws in both orders,
every filter, on 1 and 2 threads, and a sweep's bag) bit for bit where numpy's sin, cos and log
are libm's, and to soaring_sim.core.compiled.equality's tolerance elsewhere; its ends are the
hand-worked ones. (Each of its climbs is the climb flown alone: test_batch_alone.py.)"""

from __future__ import annotations

import dataclasses
import math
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
from soaring_sim.core.compiled.equality import ATOL, RTOL, agrees_elementwise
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
           'limit_steps', 'J_in_phase',
           'any_passing', 'drawn_passing')
BIT_FOR_BIT = compiled.numpy_math_is_libm()
"""Whether this host's numpy calls libm for float64 sin, cos and log (then the engines agree bit
for bit; elsewhere to RTOL, ATOL)."""


def assert_engines_agree(actual: np.ndarray, expected: np.ndarray, err_msg: str) -> None:
    """Bit for bit where BIT_FOR_BIT (and always for counts, codes and flags), else floats to
    RTOL, ATOL (NaN where the other is NaN)."""
    if BIT_FOR_BIT or not np.issubdtype(np.asarray(expected).dtype, np.floating):
        np.testing.assert_array_equal(actual, expected, err_msg=err_msg)
    else:
        np.testing.assert_allclose(actual, expected, rtol=RTOL, atol=ATOL, err_msg=err_msg)


@pytest.fixture(scope='module', autouse=True)
def kernel_ready() -> None:
    """Compile (or load from numba's cache) before the tests."""
    compiled.warm_up()


def _grid_climbs(name: str, count: int, seed: int) -> list[ClimbConfig]:
    config = load_sweep_config(CONFIGS / name)
    return [dataclasses.replace(point_config(config, g, c), dt_s=0.01)
            for g, c in grid_points(config, count, seed)]


@pytest.mark.parametrize('keep', [all_instants, upwind_instants, airspeed_floor_instants])
@pytest.mark.parametrize('order', SAMPLE_ORDERS)
def test_the_engines_agree(keep: object, order: str) -> None:
    climbs = [c for c in _grid_climbs('richardson.yaml', 40, seed=3) if c.objective == 'wdot']
    ids = np.arange(1000, 1000 + len(climbs))
    floor = np.full(len(climbs), 14.0)
    spec = SampleSpec(resamples=5, seed=11, every_steps=3, keep=keep, order=order)
    numpy_result = fly_batch(climbs, climb_ids=ids, samples=spec, sample_floor_mps=floor)
    for threads in (1, 2):
        result = compiled.fly_batch_compiled(climbs, climb_ids=ids, samples=spec,
                                             sample_floor_mps=floor, threads=threads)
        for name in SUMMARY:
            assert_engines_agree(getattr(result, name), getattr(numpy_result, name), name)
        for name in SAMPLE_FIELDS:
            assert_engines_agree(result.samples[name], numpy_result.samples[name], name)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_a_diverging_or_limited_climb_ends_alike() -> None:
    base = ClimbConfig(dt_s=0.02, t_max_s=1.0)
    climbs = [base, dataclasses.replace(base, V0_mps=3.0),
              dataclasses.replace(base, z0_m=0.002, gamma0_deg=-60.0),
              dataclasses.replace(base, CL0=base.CL_max), dataclasses.replace(base, V0_mps=1e300)]
    a, b = fly_batch(climbs), compiled.fly_batch_compiled(climbs)
    assert {'time_limit', 'stall', 'diverged'} <= set(a.end_reasons())
    for name in SUMMARY[:9]:
        assert_engines_agree(getattr(a, name), getattr(b, name), name)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_the_ends_are_the_hand_worked_ones() -> None:
    """Worked by hand from the settings: a climb that neither stalls nor lands nor tops out in
    1 s ends at the time limit, after 1.0 / 0.02 = 50 steps; one started at 3 m/s (below V_min
    = 4 m/s) stalls at the first check, after one step (0.02 s); one started at 1e300 m/s
    overflows (V_a^2) and diverges after one step; C_L stays within its limits and, started
    at CL_max, reaches CL_max itself."""
    base = ClimbConfig(dt_s=0.02, t_max_s=1.0)
    climbs = [base, dataclasses.replace(base, V0_mps=3.0),
              dataclasses.replace(base, V0_mps=1e300), dataclasses.replace(base, CL0=base.CL_max)]
    result = compiled.fly_batch_compiled(climbs)
    assert result.end_reasons()[:3] == ['time_limit', 'stall', 'diverged']
    assert list(result.steps[:3]) == [50, 1, 1]
    assert list(result.t_f_s[:3]) == [1.0, 0.02, 0.02]
    assert result.CL_max[3] == base.CL_max
    flown = [0, 1, 3]  # the diverged climb's C_L range is NaN
    assert np.all((result.CL_min[flown] >= base.CL_min) & (result.CL_max[flown] <= base.CL_max))


def test_the_host_check_tells_libm_from_other_math() -> None:
    """The check that decides bit for bit or tolerance: math.sin elementwise is itself; a sin
    one ulp off is not; and another draw of values gives this host the same answer."""
    values = np.linspace(-10.0, 10.0, 1001)
    assert agrees_elementwise(np.vectorize(math.sin), math.sin, values)
    assert not agrees_elementwise(lambda v: np.nextafter(np.sin(v), np.inf), math.sin, values)
    assert compiled.numpy_math_is_libm(count=5000, seed=1) == BIT_FOR_BIT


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
            assert_engines_agree(left[name], right[name], f'{table}.{name}')
