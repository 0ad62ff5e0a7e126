"""The batch engine: many climbs at once, with the model, sensor and ESC of the graph.

The climbs of a batch are stepped together (they share the step and so the dither phase), as
arrays of shape ``(8, N)`` through the same ``climb.advance`` and ``climb.end_codes`` the
dynamics node uses; a climb that ends is dropped from the working set. Each climb's result is
the one ``climb.fly_climb`` gives for it alone: energy gain, peak load factor, end and, when
asked, instants drawn uniformly at random among the climb's candidate instants, then kept if
they pass a filter (or drawn among those that pass: SAMPLE_ORDERS).

The draw needs no trajectory storage: every candidate instant gets a key from a counter-based
hash of (seed, climb id, step, resample), and the instant with the largest key is kept, which is
a uniform draw among the candidates (among the passing ones: the largest key of those). The
keys depend on nothing else, so a climb gets the same instants whichever batch, chunk or worker
flies it, and both draw orders share them.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from esc_controller.averaging import demodulated_in_phase, demodulation_step
from esc_controller.law import GAIN_SETTINGS, EscGains, lift_rate_command
from soaring_common.simtime import step_time_s
from soaring_sim.core.climb import (
    END_REASONS,
    Plant,
    advance,
    end_codes,
    initial_state,
    on_lift_limit,
)
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES, derived_quantities
from soaring_sim.core.model import (
    CL,
    GAMMA,
    PSI,
    VA,
    Airframe,
    FloatArray,
    LogWind,
    Y,
    Z,
    ground_velocity_mps,
    ground_velocity_rows,
)
from soaring_sim.core.sample_quantities import horizontal_ground_speed_mps, wind_along_track_mps
from wind_sensor.faults import FAULT_NAMES
from wind_sensor.measurement import SOURCE_QUANTITY

BATCH_FAULTS = ('bias',)
"""The sensor faults a batch engine flies, per climb: a constant offset of the measured J."""
UNBATCHED_FAULTS = tuple(name for name in FAULT_NAMES if name not in BATCH_FAULTS)
"""The sensor faults only the one-climb loop flies (noise, delay, dropout, quantisation)."""
SHARED_FIELDS = ('objective', 'dt_s', 't_max_s', 'V_min_mps', 'CL_min', 'CL_max', 'z_ref_m',
                 'h0_m', 'z_floor_m', 'flight', *UNBATCHED_FAULTS)
"""Settings every climb of one batch must share (the rest, the ESC gains and the bias
included, may differ per climb)."""
GAIN_FIELDS = tuple(GAIN_SETTINGS)
SAMPLE_FIELDS = ('t_s', 'V_a', 'V_g', 'V_wf', 'z', 'psi_deg', 'gamma_deg', 'xdot', 'ydot',
                 'zdot', 'W')
"""What is kept of a sampled instant (see ``instant_columns``): time (s), airspeed, ground speed
and wind along the flight (m/s; the default definitions of soaring_sim.core.sample_quantities),
height (m), heading and flight path angle (deg), the inertial velocity components and the wind
at the bird's height (m/s), from which every definition of V_g and V_wf can be recomputed."""
SAMPLE_ORDERS = ('draw_then_filter', 'filter_then_draw')
"""How a resample's instant is drawn: one instant uniformly among all the climb's candidates,
kept only if it passes the filter (the paper's order: "(iv) For each complete trajectory, select
one random instant ... we isolate the samples for which ..."), or uniformly among the
candidates that pass (every climb with a passing instant then gives every resample)."""

SampleFilter = Callable[[FloatArray, FloatArray, Plant, FloatArray], np.ndarray]
"""(states (8, n), derived (6, n), plant of those climbs, their floors (n,)) -> which of the
instants may be drawn."""


def wind_along_flight_mps(x: FloatArray, wind: LogWind) -> FloatArray:
    """Wind in the direction of flight of states ``x`` (8, n), in m/s, tailwind positive, as
    Richardson et al. (2018) relate the flight direction of the ground track to the wind:
    V_wf = VW_ref cos(angle of the horizontal ground velocity to the direction the wind blows
    toward) = -VW_ref ydot / sqrt(xdot^2 + ydot^2) (soaring_sim.core.sample_quantities)."""
    v = ground_velocity_mps(x, wind)
    return wind_along_track_mps(v[0], v[1], wind.VW_ref_mps)


def instant_columns(x: FloatArray, wind: LogWind) -> dict[str, FloatArray]:
    """SAMPLE_FIELDS but ``t_s`` of states ``x`` (8, n) in ``wind`` (VW_ref one per state):
    V_a, V_g (horizontal), V_wf (along the track), W, xdot, ydot, zdot in m/s, z in m,
    psi_deg and gamma_deg in deg."""
    v = ground_velocity_mps(x, wind)
    return {
        'V_a': x[VA], 'V_g': horizontal_ground_speed_mps(v[0], v[1]),
        'V_wf': wind_along_track_mps(v[0], v[1], wind.VW_ref_mps), 'z': x[Z],
        'psi_deg': np.degrees(x[PSI]), 'gamma_deg': np.degrees(x[GAMMA]), 'xdot': v[0],
        'ydot': v[1], 'zdot': v[2], 'W': wind.speed_mps(x[Z]),
    }


def all_instants(x: FloatArray, derived: FloatArray, plant: Plant,
                 floor: FloatArray) -> np.ndarray:
    """Every instant may be drawn."""
    return np.ones(x.shape[1], dtype=bool)


def upwind_instants(x: FloatArray, derived: FloatArray, plant: Plant,
                    floor: FloatArray) -> np.ndarray:
    """The Richardson selection: heading within (0, 180) deg and moving upwind (dy/dt > 0)."""
    ydot = ground_velocity_rows(x, plant.wind)[Y]
    psi = np.mod(x[PSI], 2.0 * np.pi)
    return (psi > 0.0) & (psi < np.pi) & (ydot > 0.0)


def airspeed_floor_instants(x: FloatArray, derived: FloatArray, plant: Plant,
                            floor: FloatArray) -> np.ndarray:
    """The Pennycuick selection: V_a at or above the climb's floor (the species' minimum)."""
    return x[VA] >= floor


@dataclass(frozen=True, kw_only=True)
class SampleSpec:
    """How instants are drawn: ``resamples`` draws per climb among the candidate instants
    (every ``every_steps`` steps, and the last), filtered by ``keep`` in the ``order`` of
    SAMPLE_ORDERS. Both orders' outcomes are tracked whichever is stored (BatchResult)."""

    resamples: int = 10
    seed: int = 0
    every_steps: int = 4
    keep: SampleFilter = all_instants
    order: str = SAMPLE_ORDERS[0]

    def __post_init__(self) -> None:
        if self.order not in SAMPLE_ORDERS:
            raise ValueError(f'sample order must be one of {", ".join(SAMPLE_ORDERS)}, '
                             f'got {self.order!r}')


@dataclass(kw_only=True)
class BatchResult:
    """Per climb (index i of the batch): its summary, and ``samples[field]`` of shape
    (N, resamples) (NaN where a resample has no data point: no candidate passed the filter,
    or, drawing then filtering, the drawn instant did not pass).

    ``any_passing`` (N,): some candidate instant passed the filter (a climb filter-then-draw
    keeps); ``drawn_passing`` (N, resamples): the instant drawn among all candidates passed (the
    data points draw-then-filter keeps). Both come from the same keys, whichever order fills
    ``samples``."""

    climb_ids: np.ndarray
    delta_E_J: FloatArray
    n_max: FloatArray
    CL_min: FloatArray
    CL_max: FloatArray
    """The lowest and highest C_L of each climb."""
    t_f_s: FloatArray
    end_code: np.ndarray
    """1 + index into END_REASONS."""
    steps: np.ndarray
    samples: dict[str, FloatArray]
    limit_steps: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    """How many of the climb's states (steps + 1 of them) have C_L on a limit."""
    J_in_phase: FloatArray = field(default_factory=lambda: np.zeros(0))
    """The in-phase part of the measured J against the dither's C_L swing over the climb's
    whole dither periods (esc_controller.averaging.demodulated_in_phase; units of J)."""
    any_passing: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    drawn_passing: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), dtype=bool))

    def end_reasons(self) -> list[str]:
        return [END_REASONS[c - 1] for c in self.end_code]


_SHARED_KEY = operator.attrgetter(*SHARED_FIELDS)


def shared_settings(configs: Sequence[ClimbConfig]) -> ClimbConfig:
    """The first config, after checking every config shares SHARED_FIELDS (ValueError)."""
    first = configs[0]
    shared = _SHARED_KEY(first)  # one C call per config: a sweep chunk holds thousands
    for config in configs[1:]:
        if _SHARED_KEY(config) != shared:
            name = next(n for n in SHARED_FIELDS if getattr(config, n) != getattr(first, n))
            raise ValueError(f'climbs of one batch must share {name}')
    if any(getattr(first, name) for name in UNBATCHED_FAULTS):
        raise ValueError('the batch engine flies an ideal sensor or a constant bias; set '
                         + ', '.join(UNBATCHED_FAULTS) + ' to 0')
    if any(config.vehicle != 'point_mass' for config in configs):
        raise ValueError('the batch engine flies the point-mass model; set vehicle=point_mass')
    return first


def climbs_only(first: ClimbConfig) -> None:
    """Refuse a batch of flights of cycles where climbs are flown (core.flights flies those)."""
    if first.flight != 'climb':
        raise ValueError('fly_batch flies climbs; flights of cycles fly on '
                         'soaring_sim.core.flights.fly_flights')
    if first.wind_changes:
        raise ValueError('the climb engines fly a constant wind; a wind change (VW_change_s) '
                         'is flown by flights of cycles on numpy (core.flights)')


def fly_batch(configs: Sequence[ClimbConfig], *, climb_ids: np.ndarray | None = None,
              samples: SampleSpec | None = None,
              sample_floor_mps: FloatArray | None = None) -> BatchResult:
    """Fly every config; ``climb_ids`` (default 0..N-1) key the random instants.

    ``sample_floor_mps`` is the per-climb value a filter may compare with (see
    ``airspeed_floor_instants``).
    """
    if not configs:
        raise ValueError('no climbs to fly')
    shared = shared_settings(configs)
    climbs_only(shared)
    count = len(configs)
    ids = np.arange(count, dtype=np.uint64) if climb_ids is None else np.asarray(
        climb_ids, dtype=np.uint64)
    frames = [c.airframe() for c in configs]
    per_climb = {
        'm_kg': np.array([a.m_kg for a in frames]), 'S_m2': np.array([a.S_m2 for a in frames]),
        'AR': np.array([a.AR for a in frames]),
        **roll_limit_columns(configs),
        'VW_ref_mps': np.array([c.VW_ref_mps for c in configs]),
        **{name: np.array([getattr(c, name) for c in configs]) for name in GAIN_FIELDS},
        'bias': np.array([c.bias for c in configs], dtype=np.float64),
        'floor': (np.zeros(count) if sample_floor_mps is None
                  else np.asarray(sample_floor_mps, dtype=np.float64)),
    }
    source = DERIVED_NAMES.index(SOURCE_QUANTITY[shared.objective])
    x = np.stack([initial_state(c) for c in configs], axis=1)
    active = np.arange(count)
    plant, plant_gains = _plant(shared, per_climb, active), _gains(per_climb, active)
    E0 = derived_quantities(x, plant.airframe, plant.wind)[DERIVED_NAMES.index('E')]
    result = _empty_result(ids, samples)
    draws = _Draws.empty(count, samples.resamples) if samples else None
    codes = np.zeros(count, dtype=np.int8)
    sums = np.zeros((4, count))  # averaging.demodulation_step's running sums, per climb
    k = 0
    while True:
        d = derived_quantities(x, plant.airframe, plant.wind)
        n = d[DERIVED_NAMES.index('n')]
        # active holds each climb once, so plain fancy indexing is safe (and faster than .at)
        result.n_max[active] = np.maximum(result.n_max[active], n)
        result.CL_min[active] = np.minimum(result.CL_min[active], x[CL])
        result.CL_max[active] = np.maximum(result.CL_max[active], x[CL])
        result.limit_steps[active] += on_lift_limit(x[CL], shared.CL_min, shared.CL_max)
        finishing = codes != 0
        if samples and (k % samples.every_steps == 0 or finishing.any()):
            due = np.ones(len(active), bool) if k % samples.every_steps == 0 else finishing
            _draw(result, draws, samples, x, d, plant, per_climb['floor'][active],
                  active, ids, k, due)
        if finishing.any():
            done = active[finishing]
            result.delta_E_J[done] = d[DERIVED_NAMES.index('E'), finishing] - E0[done]
            result.t_f_s[done] = step_time_s(k, shared.dt_s)
            result.end_code[done] = codes[finishing]
            result.steps[done] = k
            result.J_in_phase[done] = demodulated_in_phase(tuple(sums[:, done]),
                                                           result.t_f_s[done])
            keep = ~finishing
            active, x, codes = active[keep], x[:, keep], codes[keep]
            d = d[:, keep]
            if not len(active):
                return _with_samples(result, draws, samples, per_climb['VW_ref_mps'], shared)
            plant, plant_gains = _plant(shared, per_climb, active), _gains(per_climb, active)
        t_s, t_next_s = step_time_s(k, shared.dt_s), step_time_s(k + 1, shared.dt_s)
        J = d[source] + per_climb['bias'][active]
        u = lift_rate_command(t_s, J, plant_gains)
        sums[:, active] = demodulation_step(tuple(sums[:, active]), J, t_s, t_next_s,
                                            shared.dt_s, plant_gains.omega_radps,
                                            plant_gains.dither_phase_deg)
        x_next = advance(x, u, plant)
        codes = end_codes(x, x_next, t_next_s, plant)
        x = x_next
        k += 1


def roll_limit_columns(configs: Sequence[ClimbConfig]) -> dict[str, np.ndarray]:
    """Each config's largest bank (rad) and roll rate (rad/s), as per-climb columns."""
    limits = np.radians(np.array([c.roll_limits() for c in configs], dtype=np.float64))
    return {'phi_max_rad': limits[:, 0], 'roll_rate_max_radps': limits[:, 1]}


def _plant(shared: ClimbConfig, per_climb: dict[str, np.ndarray], active: np.ndarray) -> Plant:
    airframe = Airframe(name='batch', m_kg=per_climb['m_kg'][active],
                        S_m2=per_climb['S_m2'][active], AR=per_climb['AR'][active])
    wind = LogWind(VW_ref_mps=per_climb['VW_ref_mps'][active], z_ref_m=shared.z_ref_m,
                   h0_m=shared.h0_m)
    return Plant(airframe=airframe, wind=wind, dt_s=shared.dt_s, CL_min=shared.CL_min,
                 CL_max=shared.CL_max, V_min_mps=shared.V_min_mps, t_max_s=shared.t_max_s,
                 phi_max_rad=per_climb['phi_max_rad'][active],
                 roll_rate_max_radps=per_climb['roll_rate_max_radps'][active],
                 stops_at_top=1.0 if shared.flight == 'climb' else 0.0,
                 z_floor_m=shared.z_floor_m)


def _gains(per_climb: dict[str, np.ndarray], active: np.ndarray) -> EscGains:
    return EscGains(**{name: per_climb[name][active] for name in GAIN_FIELDS})


def _empty_result(ids: np.ndarray, samples: SampleSpec | None) -> BatchResult:
    count = len(ids)
    resamples = samples.resamples if samples else 0
    return BatchResult(
        climb_ids=ids, delta_E_J=np.full(count, np.nan), n_max=np.full(count, -np.inf),
        CL_min=np.full(count, np.inf), CL_max=np.full(count, -np.inf),
        t_f_s=np.full(count, np.nan), end_code=np.zeros(count, dtype=np.int8),
        steps=np.zeros(count, dtype=np.int64),
        samples={name: np.full((count, resamples), np.nan) for name in SAMPLE_FIELDS},
        limit_steps=np.zeros(count, dtype=np.int64), J_in_phase=np.full(count, np.nan),
        any_passing=np.zeros(count, dtype=bool),
        drawn_passing=np.zeros((count, resamples), dtype=bool))


DRAWN_STATE = (('V_a', VA), ('gamma', GAMMA), ('psi', PSI), ('z', Z))
"""The state components kept of a drawn instant; every sample field derives from them."""


@dataclass(frozen=True)
class _Draws:
    """Per climb and resample (arrays (N, R)): the key of the instant drawn so far among all
    candidates (``best_any``) and among the passing ones (``best_passing``), 0 before any; and
    the time (s) and ``DRAWN_STATE`` of the instant of the stored order."""

    best_any: np.ndarray
    best_passing: np.ndarray
    values: dict[str, FloatArray]

    @classmethod
    def empty(cls, count: int, resamples: int) -> _Draws:
        shape = (count, resamples)
        return cls(best_any=np.zeros(shape, dtype=np.uint64),
                   best_passing=np.zeros(shape, dtype=np.uint64),
                   values={name: np.zeros(shape) for name in ('t_s', *dict(DRAWN_STATE))})


def _draw(result: BatchResult, draws: _Draws, spec: SampleSpec, x: FloatArray,
          d: FloatArray, plant: Plant, floor: FloatArray, active: np.ndarray, ids: np.ndarray,
          k: int, due: np.ndarray) -> None:
    """Offer this step's instants of the due climbs to every resample, in both orders: as the
    draw among all candidates (a data point if it passes the filter) and as the draw among the
    passing ones; ``spec.order`` says whose instant is kept for ``result.samples``."""
    if not due.any():
        return
    passes = spec.keep(x, d, plant, floor)[due]
    rows = active[due]
    result.any_passing[rows] |= passes
    keys = instant_keys(spec.seed, ids[rows], k, spec.resamples)  # (n, R), never 0
    best = draws.best_any[rows]
    i, r = np.nonzero(keys > best)  # this instant is now the draw among all candidates
    draws.best_any[rows] = np.maximum(keys, best)
    result.drawn_passing[rows[i], r] = passes[i]
    passing_keys = np.where(passes[:, None], keys, np.uint64(0))
    best = draws.best_passing[rows]
    if spec.order == 'filter_then_draw':
        i, r = np.nonzero(passing_keys > best)
    draws.best_passing[rows] = np.maximum(passing_keys, best)
    if not len(i):
        return
    at = np.flatnonzero(due)[i]
    draws.values['t_s'][rows[i], r] = step_time_s(k, plant.dt_s)
    for name, index in DRAWN_STATE:
        draws.values[name][rows[i], r] = x[index, at]


def _with_samples(result: BatchResult, draws: _Draws | None, spec: SampleSpec | None,
                  VW_ref_mps: FloatArray, shared: ClimbConfig) -> BatchResult:
    """``result`` with ``samples`` filled from the drawn instants (NaN where no data point)."""
    if draws is None or spec is None:
        return result
    count, resamples = draws.best_any.shape
    x = np.zeros((8, count * resamples))
    for name, index in DRAWN_STATE:
        x[index] = draws.values[name].ravel()
    wind = LogWind(VW_ref_mps=np.repeat(VW_ref_mps, resamples), z_ref_m=shared.z_ref_m,
                   h0_m=shared.h0_m)
    columns = instant_columns(x, wind) | {'t_s': draws.values['t_s'].ravel()}
    points = (result.drawn_passing if spec.order == 'draw_then_filter'
              else np.repeat(result.any_passing[:, None], resamples, axis=1))
    for name in SAMPLE_FIELDS:
        result.samples[name] = np.where(points, columns[name].reshape(count, resamples), np.nan)
    return result


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)


_SHIFT30, _SHIFT27, _SHIFT31, _ONE = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(1)


def instant_keys(seed: int, climb_ids: np.ndarray, step: int, resamples: int) -> np.ndarray:
    """Counter-based uniform keys (splitmix64) of shape (len(climb_ids), resamples), all > 0."""
    with np.errstate(over='ignore'):
        return instant_key(np.uint64(seed), np.asarray(climb_ids, np.uint64)[:, None],
                           np.uint64(step), np.arange(1, resamples + 1, dtype=np.uint64)[None, :])


def instant_key(seed: np.uint64, climb_id: np.ndarray, step: np.uint64,
                resample: np.ndarray) -> np.ndarray:
    """The splitmix64 key of (seed, climb id, step, resample >= 1), > 0: uint64 scalars or
    broadcasting arrays (wrapping arithmetic; the compiled engine calls it on scalars)."""
    z = seed * _MIX1 + climb_id * _GOLDEN + step * _MIX2 + resample * _GOLDEN * _MIX1
    z = (z ^ (z >> _SHIFT30)) * _MIX1
    z = (z ^ (z >> _SHIFT27)) * _MIX2
    z = z ^ (z >> _SHIFT31)
    return z | _ONE
