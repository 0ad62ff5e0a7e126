"""The batch engine: many climbs at once, with the model, sensor and ESC of the graph.

The climbs of a batch are stepped together (they share the step and so the dither phase), as
arrays of shape ``(8, N)`` through the same ``climb.advance`` and ``climb.end_codes`` the
dynamics node uses; a climb that ends is dropped from the working set. Each climb's result is
the one ``climb.fly_climb`` gives for it alone: energy gain, peak load factor, end and, when
asked, instants drawn uniformly at random among the climb's samples that pass a filter.

The draw needs no trajectory storage: every candidate instant gets a key from a counter-based
hash of (seed, climb id, step, resample), and the instant with the largest key is kept, which is
a uniform draw among the candidates. The keys depend on nothing else, so a climb gets the same
instants whichever batch, chunk or worker flies it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from esc_controller.law import EscGains, lift_rate_command
from soaring_common.simtime import step_time_s
from wind_sensor.faults import FAULT_NAMES
from wind_sensor.measurement import SOURCE_QUANTITY

from .climb import END_REASONS, Plant, advance, end_codes, initial_state
from .config import ClimbConfig
from .derived import DERIVED_NAMES, derived_quantities
from .model import PSI, VA, Airframe, FloatArray, LogWind, Y, Z, ground_velocity_mps

SHARED_FIELDS = ('objective', 'omega_radps', 'a1', 'a2', 'dt_s', 't_max_s', 'V_min_mps',
                 'CL_min', 'CL_max', 'z_ref_m', 'h0_m', *FAULT_NAMES)
"""Settings every climb of one batch must share (the rest may differ per climb)."""
SAMPLE_FIELDS = ('t_s', 'V_a', 'V_g', 'V_wf', 'z', 'psi_deg')
"""What is kept of a sampled instant: time, airspeed, ground speed, wind along the flight
direction (m/s; see ``wind_along_flight_mps``), height (m) and heading (deg)."""

SampleFilter = Callable[[FloatArray, FloatArray, Plant, FloatArray], np.ndarray]
"""(states (8, n), derived (6, n), plant of those climbs, their floors (n,)) -> which of the
instants may be drawn."""


def wind_along_flight_mps(x: FloatArray, VW_ref_mps: FloatArray) -> FloatArray:
    """Wind in the direction of flight, as Richardson et al. (2018) define it from reanalysis
    wind at 10 m: the reference wind times the cosine of the angle between wind and heading.
    The wind blows toward -y and psi = 90 deg flies upwind, so V_wf = -VW_ref sin(psi)
    (negative: a headwind)."""
    return -np.asarray(VW_ref_mps) * np.sin(x[PSI])


def all_instants(x: FloatArray, derived: FloatArray, plant: Plant,
                 floor: FloatArray) -> np.ndarray:
    """Every instant may be drawn."""
    return np.ones(x.shape[1], dtype=bool)


def upwind_instants(x: FloatArray, derived: FloatArray, plant: Plant,
                    floor: FloatArray) -> np.ndarray:
    """The Richardson selection: heading within (0, 180) deg and moving upwind (dy/dt > 0)."""
    ydot = ground_velocity_mps(x, plant.wind)[Y]
    psi = np.mod(x[PSI], 2.0 * np.pi)
    return (psi > 0.0) & (psi < np.pi) & (ydot > 0.0)


def airspeed_floor_instants(x: FloatArray, derived: FloatArray, plant: Plant,
                            floor: FloatArray) -> np.ndarray:
    """The Pennycuick selection: V_a at or above the climb's floor (the species' minimum)."""
    return x[VA] >= floor


@dataclass(frozen=True, kw_only=True)
class SampleSpec:
    """How instants are drawn: ``resamples`` draws per climb among the instants every
    ``every_steps`` steps (and the last) that pass ``keep``."""

    resamples: int = 10
    seed: int = 0
    every_steps: int = 4
    keep: SampleFilter = all_instants


@dataclass(kw_only=True)
class BatchResult:
    """Per climb (index i of the batch): its summary, and ``samples[field]`` of shape
    (N, resamples) (NaN where the climb had no instant to draw)."""

    climb_ids: np.ndarray
    delta_E_J: FloatArray
    n_max: FloatArray
    t_f_s: FloatArray
    end_code: np.ndarray
    """1 + index into END_REASONS."""
    steps: np.ndarray
    samples: dict[str, FloatArray]

    def end_reasons(self) -> list[str]:
        return [END_REASONS[c - 1] for c in self.end_code]


def shared_settings(configs: Sequence[ClimbConfig]) -> ClimbConfig:
    """The first config, after checking every config shares SHARED_FIELDS (ValueError)."""
    first = configs[0]
    for config in configs[1:]:
        for name in SHARED_FIELDS:
            if getattr(config, name) != getattr(first, name):
                raise ValueError(f'climbs of one batch must share {name}')
    if any(getattr(first, name) for name in FAULT_NAMES):
        raise ValueError('the batch engine flies an ideal sensor; set the sensor faults to 0')
    return first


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
    count = len(configs)
    ids = np.arange(count, dtype=np.uint64) if climb_ids is None else np.asarray(
        climb_ids, dtype=np.uint64)
    frames = [c.airframe() for c in configs]
    per_climb = {
        'm_kg': np.array([a.m_kg for a in frames]), 'S_m2': np.array([a.S_m2 for a in frames]),
        'AR': np.array([a.AR for a in frames]),
        'VW_ref_mps': np.array([c.VW_ref_mps for c in configs]),
        'floor': (np.zeros(count) if sample_floor_mps is None
                  else np.asarray(sample_floor_mps, dtype=np.float64)),
    }
    gains = EscGains(omega_radps=shared.omega_radps, a1=shared.a1, a2=shared.a2)
    source = DERIVED_NAMES.index(SOURCE_QUANTITY[shared.objective])
    x = np.stack([initial_state(c) for c in configs], axis=1)
    active = np.arange(count)
    plant = _plant(shared, per_climb, active)
    E0 = derived_quantities(x, plant.airframe, plant.wind)[DERIVED_NAMES.index('E')]
    result = _empty_result(ids, samples)
    best_key = np.zeros((count, samples.resamples), dtype=np.uint64) if samples else None
    codes = np.zeros(count, dtype=np.int8)
    k = 0
    while True:
        d = derived_quantities(x, plant.airframe, plant.wind)
        n = d[DERIVED_NAMES.index('n')]
        np.maximum.at(result.n_max, active, n)
        finishing = codes != 0
        if samples and (k % samples.every_steps == 0 or finishing.any()):
            due = np.ones(len(active), bool) if k % samples.every_steps == 0 else finishing
            _draw(result, best_key, samples, x, d, plant, per_climb['floor'][active],
                  active, ids, k, due)
        if finishing.any():
            done = active[finishing]
            result.delta_E_J[done] = d[DERIVED_NAMES.index('E'), finishing] - E0[done]
            result.t_f_s[done] = step_time_s(k, shared.dt_s)
            result.end_code[done] = codes[finishing]
            result.steps[done] = k
            keep = ~finishing
            active, x, codes = active[keep], x[:, keep], codes[keep]
            d = d[:, keep]
            if not len(active):
                return result
            plant = _plant(shared, per_climb, active)
        u = lift_rate_command(step_time_s(k, shared.dt_s), d[source], gains)
        x_next = advance(x, u, plant)
        codes = end_codes(x, x_next, step_time_s(k + 1, shared.dt_s), plant)
        x = x_next
        k += 1


def _plant(shared: ClimbConfig, per_climb: dict[str, np.ndarray], active: np.ndarray) -> Plant:
    airframe = Airframe(name='batch', m_kg=per_climb['m_kg'][active],
                        S_m2=per_climb['S_m2'][active], AR=per_climb['AR'][active])
    wind = LogWind(VW_ref_mps=per_climb['VW_ref_mps'][active], z_ref_m=shared.z_ref_m,
                   h0_m=shared.h0_m)
    return Plant(airframe=airframe, wind=wind, dt_s=shared.dt_s, CL_min=shared.CL_min,
                 CL_max=shared.CL_max, V_min_mps=shared.V_min_mps, t_max_s=shared.t_max_s)


def _empty_result(ids: np.ndarray, samples: SampleSpec | None) -> BatchResult:
    count = len(ids)
    resamples = samples.resamples if samples else 0
    return BatchResult(
        climb_ids=ids, delta_E_J=np.full(count, np.nan), n_max=np.full(count, -np.inf),
        t_f_s=np.full(count, np.nan), end_code=np.zeros(count, dtype=np.int8),
        steps=np.zeros(count, dtype=np.int64),
        samples={name: np.full((count, resamples), np.nan) for name in SAMPLE_FIELDS})


def _draw(result: BatchResult, best_key: np.ndarray, spec: SampleSpec, x: FloatArray,
          d: FloatArray, plant: Plant, floor: FloatArray, active: np.ndarray, ids: np.ndarray,
          k: int, due: np.ndarray) -> None:
    """Offer this step's instants of the due climbs that pass the filter to every resample."""
    eligible = due & spec.keep(x, d, plant, floor)
    if not eligible.any():
        return
    rows = active[eligible]
    keys = instant_keys(spec.seed, ids[rows], k, spec.resamples)  # (n, R), never 0
    better = keys > best_key[rows]
    if not better.any():
        return
    best_key[rows] = np.where(better, keys, best_key[rows])
    xe = x[:, eligible]
    values = {
        't_s': np.full(len(rows), step_time_s(k, plant.dt_s)),
        'V_a': xe[VA],
        'V_g': d[DERIVED_NAMES.index('V_g'), eligible],
        'V_wf': wind_along_flight_mps(xe, plant.wind.VW_ref_mps[eligible]),
        'z': xe[Z],
        'psi_deg': np.degrees(xe[PSI]),
    }
    for name, column in values.items():
        store = result.samples[name]
        store[rows] = np.where(better, column[:, None], store[rows])


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)


def instant_keys(seed: int, climb_ids: np.ndarray, step: int, resamples: int) -> np.ndarray:
    """Counter-based uniform keys (splitmix64) of shape (len(climb_ids), resamples), all > 0."""
    with np.errstate(over='ignore'):
        base = (np.uint64(seed) * _MIX1 + np.asarray(climb_ids, np.uint64)[:, None] * _GOLDEN
                + np.uint64(step) * _MIX2
                + np.arange(1, resamples + 1, dtype=np.uint64)[None, :] * _GOLDEN * _MIX1)
        z = base
        z = (z ^ (z >> np.uint64(30))) * _MIX1
        z = (z ^ (z >> np.uint64(27))) * _MIX2
        z = z ^ (z >> np.uint64(31))
    return z | np.uint64(1)
