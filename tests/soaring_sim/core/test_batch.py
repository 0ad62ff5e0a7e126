"""The batch engine (each climb is the climb flown alone: test_batch_alone.py): the draws are
keyed by climb id and give what a second implementation on the full trajectories gives in
both draw orders, the filters select what they say, the sampled quantities are known answers,
and mixed settings are refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from soaring_sim.core.batch import (
    SAMPLE_FIELDS,
    SAMPLE_ORDERS,
    SampleSpec,
    airspeed_floor_instants,
    all_instants,
    fly_batch,
    instant_columns,
    instant_key,
    instant_keys,
    upwind_instants,
    wind_along_flight_mps,
)
from soaring_sim.core.climb import Plant
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES
from soaring_sim.core.model import GAMMA, PSI, VA, LogWind, Z
from soaring_sim.vehicles import fly_climb

BASE = ClimbConfig(dt_s=0.01)
CONFIGS = [dataclasses.replace(BASE, species=s, phi_deg=phi, psi0_deg=psi, VW_ref_mps=vw)
           for s, phi, psi, vw in [('WAN', 0.0, 90.0, 8.0), ('BBA', 20.0, 60.0, 12.0),
                                   ('GHA', -30.0, 120.0, 6.0), ('WAN_b', 10.0, 45.0, 10.0)]]


@pytest.mark.parametrize('order', SAMPLE_ORDERS)
def test_draws_depend_on_the_climb_id_not_on_the_batch(order: str) -> None:
    spec = SampleSpec(resamples=4, seed=3, every_steps=1, order=order)
    ids = np.array([10, 11, 12, 13])
    whole = fly_batch(CONFIGS, climb_ids=ids, samples=spec)
    part = fly_batch(CONFIGS[2:], climb_ids=ids[2:], samples=spec)
    for name in SAMPLE_FIELDS:
        np.testing.assert_array_equal(whole.samples[name][2:], part.samples[name])
    np.testing.assert_array_equal(whole.drawn_passing[2:], part.drawn_passing)
    np.testing.assert_array_equal(whole.any_passing[2:], part.any_passing)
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
    VW = plant.wind.VW_ref_mps  # straight upwind over the ground: a full headwind; drifting
    np.testing.assert_allclose(wind_along_flight_mps(x, plant.wind)[[0, 3]], [-VW, VW],
                               atol=1e-12)  # straight downwind: a full tailwind


def test_a_hand_built_instant_gives_the_known_speeds_and_winds() -> None:
    """xdot = 3, ydot = 4, zdot = 1.5 m/s in a known wind: V_g = 5 (horizontal), the track is
    4/5 upwind, so V_wf = -VW_ref 4/5; the heading and the 3-D speed differ."""
    VW_ref, z = 8.0, 5.0
    wind = LogWind(VW_ref_mps=np.array([VW_ref]), z_ref_m=10.0, h0_m=0.03)
    W = VW_ref * np.log(z / 0.03) / np.log(10.0 / 0.03)
    air_y = 4.0 + W  # the air-relative velocity is the ground velocity plus the headwind
    horizontal = np.hypot(3.0, air_y)
    x = np.zeros((8, 1))
    x[Z], x[VA] = z, np.hypot(horizontal, 1.5)
    x[GAMMA], x[PSI] = np.arctan2(1.5, horizontal), np.arctan2(air_y, 3.0)
    got = {k: float(v[0]) for k, v in instant_columns(x, wind).items()}
    assert got['xdot'] == pytest.approx(3.0) and got['ydot'] == pytest.approx(4.0)
    assert got['zdot'] == pytest.approx(1.5) and got['W'] == pytest.approx(W)
    assert got['V_g'] == pytest.approx(5.0)
    assert got['V_wf'] == pytest.approx(-VW_ref * 4.0 / 5.0)
    assert got['psi_deg'] == pytest.approx(np.degrees(np.arctan2(air_y, 3.0)))
    assert got['gamma_deg'] == pytest.approx(np.degrees(np.arctan2(1.5, horizontal)))
    assert got['V_a'] == x[VA, 0] and got['z'] == z
    assert -VW_ref * np.sin(x[PSI, 0]) < got['V_wf']  # the heading points more upwind


def _second_draw(config: ClimbConfig, climb_id: int, spec: SampleSpec,
                 floor: float) -> tuple[list[bool], list[float | None], list[float | None]]:
    """Both orders' draws from the whole trajectory, written independently of the batch:
    per resample, whether the instant drawn among all candidates passes, and the time of the
    data point drawing then filtering and filtering then drawing (None: no data point)."""
    trajectory = fly_climb(config)
    plant = Plant.from_config(config)
    last = len(trajectory.t_s) - 1
    steps = [k for k in range(last + 1) if k % spec.every_steps == 0 or k == last]
    x = trajectory.x[steps].T
    passes = spec.keep(x, trajectory.derived[steps].T, plant, np.full(len(steps), floor))
    keys = np.stack([instant_keys(spec.seed, np.array([climb_id]), k, spec.resamples)[0]
                     for k in steps])  # (candidates, R)
    drawn, dtf, ftd = [], [], []
    for r in range(spec.resamples):
        best = int(np.argmax(keys[:, r]))
        drawn.append(bool(passes[best]))
        dtf.append(float(trajectory.t_s[steps[best]]) if passes[best] else None)
        if passes.any():
            among = np.flatnonzero(passes)
            ftd.append(float(trajectory.t_s[steps[among[np.argmax(keys[among, r])]]]))
        else:
            ftd.append(None)
    return drawn, dtf, ftd


def test_both_draw_orders_match_a_second_implementation_on_the_whole_trajectories() -> None:
    configs = [dataclasses.replace(c, dt_s=0.02) for c in CONFIGS] + [
        dataclasses.replace(BASE, dt_s=0.02, psi0_deg=10.0, phi_deg=25.0, VW_ref_mps=12.0)]
    ids = np.arange(100, 100 + len(configs))
    results = {order: fly_batch(configs, climb_ids=ids, samples=SampleSpec(
        resamples=6, seed=9, every_steps=3, keep=upwind_instants, order=order))
        for order in SAMPLE_ORDERS}
    some_fail = False
    for i, config in enumerate(configs):
        drawn, dtf, ftd = _second_draw(config, int(ids[i]), SampleSpec(
            resamples=6, seed=9, every_steps=3, keep=upwind_instants), 0.0)
        some_fail |= not all(drawn)
        for order, expected in (('draw_then_filter', dtf), ('filter_then_draw', ftd)):
            result = results[order]
            assert result.drawn_passing[i].tolist() == drawn
            assert bool(result.any_passing[i]) == any(t is not None for t in ftd)
            got = [None if np.isnan(t) else pytest.approx(t, abs=1e-9)
                   for t in result.samples['t_s'][i]]
            assert got == expected, (order, i)
    assert some_fail  # the set has resamples the two orders keep differently


def test_a_drawn_instant_holds_the_state_of_its_time() -> None:
    config = dataclasses.replace(CONFIGS[1], dt_s=0.02)
    result = fly_batch([config], samples=SampleSpec(resamples=3, seed=1, every_steps=1))
    trajectory = fly_climb(config)
    for r in range(3):
        k = int(round(result.samples['t_s'][0, r] / config.dt_s))
        assert result.samples['V_a'][0, r] == pytest.approx(trajectory.x[k, VA], rel=1e-12)
        V_g_3d = trajectory.derived[k, DERIVED_NAMES.index('V_g')]
        horizontal = np.hypot(result.samples['xdot'][0, r], result.samples['ydot'][0, r])
        assert result.samples['V_g'][0, r] == pytest.approx(horizontal, rel=1e-12)
        assert np.sqrt(horizontal ** 2 + result.samples['zdot'][0, r] ** 2) == pytest.approx(
            V_g_3d, rel=1e-9)


def test_instant_keys_are_fixed_nonzero_and_distinct() -> None:
    keys = instant_keys(7, np.array([0, 1, 2]), 5, 10)
    assert keys.shape == (3, 10) and np.all(keys > 0)
    np.testing.assert_array_equal(keys, instant_keys(7, np.array([0, 1, 2]), 5, 10))
    assert len(np.unique(keys)) == keys.size


def _splitmix64_by_hand(seed: int, climb_id: int, step: int, resample: int) -> int:
    """The key on Python integers mod 2^64: splitmix64's finaliser (Steele, Lea & Flood
    2014; Vigna's splitmix64.c) on seed M1 + id G + step M2 + resample G M1."""
    m, g, m1, m2 = (1 << 64) - 1, 0x9E3779B97F4A7C15, 0xBF58476D1CE4E5B9, 0x94D049BB133111EB
    z = (seed * m1 + climb_id * g + step * m2 + resample * g * m1) & m
    z = ((z ^ (z >> 30)) * m1) & m
    z = ((z ^ (z >> 27)) * m2) & m
    return (z ^ (z >> 31)) | 1


def test_instant_keys_are_splitmix64() -> None:
    """The published first outputs of splitmix64 from state 0 (0xe220a8397b1dcdaf,
    0x6e789e6aa1b965f4) are the keys of climbs 1 and 2 (seed, step and resample 0), and any
    key is the one worked on Python integers."""
    with np.errstate(over='ignore'):
        first = instant_key(np.uint64(0), np.array([1, 2], np.uint64), np.uint64(0),
                            np.uint64(0))
    assert [int(k) for k in first] == [0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4 | 1]
    rng = np.random.default_rng(5)
    ids = rng.integers(0, 2**40, 20)
    keys = instant_keys(11, ids, 1234, 3)
    for i, climb in enumerate(ids):
        for r in range(3):
            assert int(keys[i, r]) == _splitmix64_by_hand(11, int(climb), 1234, r + 1)


def test_the_default_draw_is_the_papers() -> None:
    """Draw, then filter (the paper's order: select one random instant, then isolate the
    samples), from seed 0, among every 4th step."""
    spec = SampleSpec()
    assert (spec.order, spec.seed, spec.every_steps) == ('draw_then_filter', 0, 4)


def test_the_wind_along_a_slanting_track() -> None:
    """Heading 30 deg, climbing at 10 deg: V_wf = -VW_ref ydot / sqrt(xdot^2 + ydot^2) of
    the horizontal ground velocity, worked here from V_a, gamma, psi and W(z)."""
    plant = Plant.from_config(BASE)
    x = np.zeros((8, 1))
    x[Z], x[VA], x[GAMMA], x[PSI] = 3.0, 15.0, np.radians(10.0), np.radians(30.0)
    W = float(plant.wind.speed_mps(3.0))
    xdot = 15.0 * np.cos(np.radians(10.0)) * np.cos(np.radians(30.0))
    ydot = 15.0 * np.cos(np.radians(10.0)) * np.sin(np.radians(30.0)) - W
    expected = -plant.wind.VW_ref_mps * ydot / np.hypot(xdot, ydot)
    assert wind_along_flight_mps(x, plant.wind)[0] == pytest.approx(expected, rel=1e-12)


def test_mixed_shared_settings_and_sensor_faults_are_refused() -> None:
    with pytest.raises(ValueError, match=r'must share objective'):
        fly_batch([BASE, dataclasses.replace(BASE, objective='wdot')])
    with pytest.raises(ValueError, match=r'must share dt_s'):
        fly_batch([BASE, dataclasses.replace(BASE, dt_s=0.005)])
    with pytest.raises(ValueError, match=r'ideal sensor or a constant bias; set noise_sigma'):
        fly_batch([dataclasses.replace(BASE, noise_sigma=0.1)])
    with pytest.raises(ValueError, match=r'set .*delay_steps'):
        fly_batch([dataclasses.replace(BASE, delay_steps=2)])
    with pytest.raises(ValueError, match=r'no climbs'):
        fly_batch([])
    with pytest.raises(ValueError, match=r'sample order must be one of'):
        SampleSpec(order='shuffle')


def test_the_upwind_filter_at_its_edges() -> None:
    """Heading in (0, 180) deg, any number of turns away, and moving upwind (dy/dt > 0): at
    psi = 0 and 180 deg, at ydot = 0 and at ydot = -0.5 m/s the instant is not upwind."""
    plant = Plant.from_config(BASE)
    W = float(plant.wind.speed_mps(1.0))
    psi_deg = [0.0, 180.0, 450.0, -270.0, -90.0, 90.0, 90.0, 89.0]
    V_a = [15.0] * 5 + [W, W - 0.5, 15.0]  # at 90 deg: ydot = V_a - W(1 m)
    x = np.zeros((8, len(psi_deg)))
    x[Z], x[VA], x[GAMMA], x[PSI] = 1.0, V_a, 0.0, np.radians(psi_deg)
    floor = np.zeros(len(psi_deg))
    got = upwind_instants(x, np.zeros((6, len(psi_deg))), plant, floor).tolist()
    assert got == [False, False, True, True, False, False, False, True]


def test_an_airspeed_at_the_floor_passes() -> None:
    """The floor is a minimum: V_a >= floor (Pennycuick's Fig. 15 minima)."""
    plant = Plant.from_config(BASE)
    x = np.zeros((8, 3))
    x[Z], x[VA] = 1.0, [8.97, 8.98, 8.99]
    passes = airspeed_floor_instants(x, np.zeros((6, 3)), plant, np.full(3, 8.98))
    assert passes.tolist() == [False, True, True]


def test_ten_resamplings_by_default() -> None:
    """The paper: the lines and means are "the mean of 10 different uniform sampling"."""
    assert SampleSpec().resamples == 10


def test_a_refusal_names_the_setting_that_differs() -> None:
    """Settings compared by value: a dt_s equal to the first's but a different float object is
    shared, and the refusal names h0_m, the one that differs."""
    same_dt = dataclasses.replace(BASE, dt_s=float('0.01'), h0_m=0.1)
    with pytest.raises(ValueError, match='climbs of one batch must share h0_m'):
        fly_batch([BASE, same_dt])


def test_the_point_mass_is_known_by_its_name_not_its_object() -> None:
    """A vehicle named at run time (as YAML or a command line gives it) is the point mass."""
    built = ''.join(['point', '_mass'])
    result = fly_batch([dataclasses.replace(BASE, vehicle=built)])
    assert result.end_reasons() == [fly_climb(BASE).end_reason]


@pytest.mark.parametrize('order', SAMPLE_ORDERS)
def test_a_draw_order_named_at_run_time_is_that_order(order: str) -> None:
    """The order is read by its name, as YAML gives it, not by the object of the literal."""
    built = ''.join(list(order))
    config = dataclasses.replace(CONFIGS[1], dt_s=0.02)
    spec = SampleSpec(resamples=6, seed=9, every_steps=3, keep=upwind_instants, order=order)
    literal = fly_batch([config], samples=spec)
    named = fly_batch([config], samples=dataclasses.replace(spec, order=built))
    np.testing.assert_array_equal(named.samples['t_s'], literal.samples['t_s'])
