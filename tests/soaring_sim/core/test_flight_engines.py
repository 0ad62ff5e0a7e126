"""The flight engines agree: on a mixed batch of flights of cycles (three species, three shapes,
winds from too weak to strong, the ESC on C_L and on roll; flights that strike the ground or
stall within steps or cycles, and flights that hold their horizon for many cycles), the scalar
compiled kernel gives the numpy engine's results (core.flights, the reference) bit for bit
where numpy's sin, cos, log and arccos are libm's, else to equality's RTOL, ATOL; the vector
kernel (flights in lanes) to equality's VECTOR_RTOL, VECTOR_ATOL, the climb engines'
tolerances. Ends, steps, cycle counts and states on a C_L limit are equal in every engine.
Each lane flies its flight as if alone; the lanes' arccos is within 1 ulp of libm's."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from soaring_sim.core import compiled
from soaring_sim.core.compiled.equality import (
    ATOL,
    RTOL,
    VECTOR_ATOL,
    VECTOR_RTOL,
)
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.flights import FlightResult, fly_flights

pytestmark = pytest.mark.skipif(compiled.engine_problem() is not None,
                                reason=str(compiled.engine_problem()))
BASE = ClimbConfig(species='WAN', flight='cycles', t_max_s=60.0, dt_s=0.01, VW_ref_mps=16.0,
                   a1=0.0, a2=0.0, z_floor_m=1.0, CL0=1.3, z0_m=1.6, V0_mps=20.0, psi0_deg=0.0,
                   phi_deg=0.0)
ESC, ROLL_ESC = {'a1': 0.05, 'a2': 0.2}, {'roll_a1': 0.02, 'roll_a2': 0.1}
MIXED = [dataclasses.replace(BASE, **change) for change in (
    {}, {'VW_ref_mps': 22.0}, {'VW_ref_mps': 10.0}, {'VW_ref_mps': 6.0}, ESC, ROLL_ESC,
    {**ESC, **ROLL_ESC, 'species': 'BBA', 'psi0_deg': 30.0}, {'species': 'BBA'},
    {'species': 'GHA'}, {'species': 'GHA', **ESC}, {'shape': 'periodic'},
    {'shape': 'loitering'}, {'shape': 'loitering', 'VW_ref_mps': 12.0, **ESC},
    {'V0_mps': 3.0}, {'gamma0_deg': -60.0}, {'CL0': BASE.CL_max}, {'phi_deg': 80.0},
    {'V0_mps': 8.0, 'gamma0_deg': 30.0}, {'VW_ref_mps': 18.0, 'psi0_deg': -20.0})]
"""19 flights (more than the lanes: a lane is refilled, and at the end they are compacted)."""
SUMMARY = ('t_f_s', 'delta_E_J', 'E_end_J', 'n_max', 'CL_min', 'CL_max', 'x_end_m', 'y_end_m')
COUNTS = ('end_code', 'steps', 'cycles', 'limit_steps')
BIT_FOR_BIT = compiled.numpy_math_is_libm()
"""Whether this host's numpy calls libm for float64 sin, cos, log and arccos (the guidance's):
then the scalar compiled kernel equals the numpy engine bit for bit."""


@pytest.fixture(scope='module', autouse=True)
def kernels_ready() -> None:
    """Compile (or load from numba's cache) both flight kernels before the tests."""
    from soaring_sim.core.compiled import flight_engine

    for which in compiled.KERNELS:
        flight_engine.warm_up(which)


@pytest.fixture(scope='module')
def reference() -> FlightResult:
    """The numpy engine's flights of MIXED (the slow part: about 3 s)."""
    return fly_flights(MIXED)


def assert_flights_agree(actual: FlightResult, expected: FlightResult, which: str) -> None:
    """The counts equal; the floats, the per-cycle ones included, bit for bit (the compiled
    kernel where BIT_FOR_BIT) or within the engine's tolerance, NaN where NaN (cycles not
    begun)."""
    for name in COUNTS:
        np.testing.assert_array_equal(getattr(actual, name), getattr(expected, name), name)
    floats = {name: (getattr(actual, name), getattr(expected, name)) for name in SUMMARY}
    floats |= {f'cycle {name}': (actual.cycle[name], values)
               for name, values in expected.cycle.items()}
    assert set(actual.cycle) == set(expected.cycle)
    for name, (a, b) in floats.items():
        if which == 'compiled' and BIT_FOR_BIT:
            np.testing.assert_array_equal(a, b, err_msg=name)
        else:
            rtol, atol = (RTOL, ATOL) if which == 'compiled' else (VECTOR_RTOL, VECTOR_ATOL)
            np.testing.assert_allclose(a, b, rtol=rtol, atol=atol, err_msg=name)


@pytest.mark.parametrize('which', compiled.KERNELS)
def test_the_kernels_equal_the_numpy_engine_on_a_mixed_batch(reference: FlightResult,
                                                             which: str) -> None:
    from soaring_sim.core.compiled.flight_engine import fly_flights_compiled

    assert_flights_agree(fly_flights_compiled(MIXED, which=which), reference, which)
    reasons = reference.end_reasons()
    assert {'time_limit', 'ground_strike', 'stall'} <= set(reasons)
    assert min(reference.steps[[i for i, r in enumerate(reasons) if r != 'time_limit']]) < 10
    assert reference.cycles.max() >= 8 and reference.cycles.min() == 0


@pytest.mark.filterwarnings('ignore::RuntimeWarning')
@pytest.mark.parametrize('which', ['compiled', 'vector'])
def test_a_diverging_flight_ends_alike(which: str) -> None:
    """A flight started at 1e300 m/s overflows after one step: its ranges hold the NaN."""
    from soaring_sim.core.compiled.flight_engine import fly_flights_compiled

    flights = [dataclasses.replace(BASE, t_max_s=1.0, V0_mps=1e300),
               dataclasses.replace(BASE, t_max_s=1.0)]
    expected = fly_flights(flights)
    assert expected.end_reasons() == ['diverged', 'time_limit']
    assert_flights_agree(fly_flights_compiled(flights, which=which), expected, which)


def test_each_lane_flies_its_flight_as_if_alone() -> None:
    """Each flight of the batch, flown alone on the vector kernel, gives exactly what it gives
    in the batch (refilled into a lane, moved by the compaction)."""
    from soaring_sim.core.compiled.flight_engine import fly_flights_compiled

    batch = fly_flights_compiled(MIXED, which='vector')
    for i, flight in enumerate(MIXED):
        alone = fly_flights_compiled([flight], which='vector')
        for name in (*COUNTS, *SUMMARY):
            assert getattr(batch, name)[i] == getattr(alone, name)[0], name
        for name, values in batch.cycle.items():
            np.testing.assert_array_equal(values[i], alone.cycle[name][0], err_msg=name)


def test_ranges_of_flights_on_two_threads_give_what_one_thread_gives() -> None:
    """Beyond engine.RANGE_CLIMBS flights the vector kernel flies ranges on threads: the same
    results, flight by flight, as in one call."""
    from soaring_sim.core.compiled.engine import RANGE_CLIMBS
    from soaring_sim.core.compiled.flight_engine import fly_flights_compiled

    flights = [dataclasses.replace(MIXED[i % len(MIXED)], t_max_s=2.0)
               for i in range(RANGE_CLIMBS + 40)]
    one, two = (fly_flights_compiled(flights, which='vector', threads=n) for n in (1, 2))
    for name in (*COUNTS, *SUMMARY):
        np.testing.assert_array_equal(getattr(two, name), getattr(one, name), err_msg=name)
    for name, values in one.cycle.items():
        np.testing.assert_array_equal(two.cycle[name], values, err_msg=name)


def test_the_lanes_arccos_is_within_an_ulp_of_libm() -> None:
    """flight_lanes.arccos (branch-free, for the guidance in lanes) against math.acos over
    [-1, 1], its ends, its range boundaries at +-1/2 and values near 0; NaN beyond."""
    from soaring_sim.core.compiled.flight_lanes import arccos
    from soaring_sim.core.compiled.numba_types import njit

    @njit
    def each(values, out):  # noqa: ANN001, ANN202
        for i in range(values.size):
            out[i] = arccos(values[i])

    rng = np.random.default_rng(4)
    values = np.concatenate([
        rng.uniform(-1.0, 1.0, 50_000), 1.0 - 10.0 ** rng.uniform(-16, 0, 2000),
        -1.0 + 10.0 ** rng.uniform(-16, 0, 2000), 10.0 ** rng.uniform(-300, 0, 2000),
        [-1.0, -0.5, -0.0, 0.0, 0.5, 1.0, np.nextafter(0.5, 0.0), np.nextafter(-0.5, 0.0)]])
    out = np.empty_like(values)
    each(values, out)
    expected = np.array([math.acos(v) for v in values])
    ulp = np.spacing(expected)
    assert np.all(np.abs(out - expected) <= ulp), values[np.abs(out - expected) > ulp][:5]
    beyond = np.array([1.0 + 1e-15, -1.5, 2.0, np.inf, np.nan])
    out = np.empty_like(beyond)
    each(beyond, out)
    assert np.all(np.isnan(out))
