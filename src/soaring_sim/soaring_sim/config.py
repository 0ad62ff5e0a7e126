"""Settings of one windward climb, their defaults, and the checks every driver applies.

The same dataclass feeds the in-process loop, the batch engine and (as ROS parameters) every node
of the graph; a bad value is refused with one line naming it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from esc_controller.law import DEFAULT_GAINS

from .model import Airframe, LogWind
from .species import get_airframe

OBJECTIVES = ('edot', 'wdot')
MODES = ('lockstep', 'realtime')
MAX_RATE_HZ = 1000.0


@dataclass(frozen=True, kw_only=True)
class ClimbConfig:
    """One windward climb: bird, wind, initial state, ESC tuning, sensor and stepping.

    The defaults are the paper's featured Fig. 2 climb (WAN, J_edot, phi = 10 deg) as read in
    soaring_sim.paper_reading: level start (gamma0 = 0), WAN's Table 2 grid state, the one
    calibrated ESC tuning. Angles in degrees, lengths in m, speeds in m/s, times in s.
    ``m_kg``, ``S_m2`` and ``AR`` of 0 mean "the species' value" (supplement Table 1). Sensor
    faults (all seeded by ``seed``): ``noise_sigma`` and ``bias`` in units of J,
    ``delay_steps`` steps of delay, ``dropout_prob`` the chance a measurement is lost,
    ``quant_step`` the quantisation step (0: none). ``mode`` 'realtime' steps the dynamics node
    on the wall clock at ``rate_hz`` instead of in lockstep.
    """

    species: str = 'WAN'
    m_kg: float = 0.0
    S_m2: float = 0.0
    AR: float = 0.0
    objective: str = 'edot'
    phi_deg: float = 10.0
    VW_ref_mps: float = 10.0
    z_ref_m: float = 31.5
    h0_m: float = 1e-3
    z0_m: float = 1.5
    V0_mps: float = 20.0
    gamma0_deg: float = 0.0
    psi0_deg: float = 90.0
    CL0: float = 1.0
    CL_min: float = 0.0
    CL_max: float = 1.5
    omega_radps: float = DEFAULT_GAINS.omega_radps
    a1: float = DEFAULT_GAINS.a1
    a2: float = DEFAULT_GAINS.a2
    noise_sigma: float = 0.0
    bias: float = 0.0
    delay_steps: int = 0
    dropout_prob: float = 0.0
    quant_step: float = 0.0
    seed: int = 0
    dt_s: float = 0.00125
    t_max_s: float = 30.0
    V_min_mps: float = 4.0
    mode: str = 'lockstep'
    rate_hz: float = 200.0

    def airframe(self) -> Airframe:
        """The species' airframe with any positive overrides applied."""
        base = get_airframe(self.species)
        return dataclasses.replace(
            base,
            m_kg=self.m_kg or base.m_kg,
            S_m2=self.S_m2 or base.S_m2,
            AR=self.AR or base.AR,
        )

    def wind(self) -> LogWind:
        """The logarithmic wind profile of this climb."""
        return LogWind(VW_ref_mps=self.VW_ref_mps, z_ref_m=self.z_ref_m, h0_m=self.h0_m)

    def as_dict(self) -> dict[str, Any]:
        """Plain dict of every field, for ROS parameters, JSON and bag metadata."""
        return dataclasses.asdict(self)


_KIND_NAMES = {float: 'a number', int: 'an integer', str: 'a string'}
_POSITIVE = ('dt_s', 't_max_s', 'omega_radps', 'a1', 'a2', 'z_ref_m', 'h0_m', 'z0_m', 'V0_mps')
_NON_NEGATIVE = ('m_kg', 'S_m2', 'AR', 'VW_ref_mps', 'noise_sigma', 'V_min_mps', 'delay_steps',
                 'quant_step')


def validate(config: ClimbConfig) -> ClimbConfig:
    """Return ``config`` unchanged or raise ValueError with a one-line reason."""
    defaults = ClimbConfig()
    for field in dataclasses.fields(config):
        value = getattr(config, field.name)
        kind = type(getattr(defaults, field.name))
        accepted = (int, float) if kind is float else kind
        if isinstance(value, bool) or not isinstance(value, accepted):
            raise ValueError(f'{field.name} must be {_KIND_NAMES[kind]}, got {value!r}')
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f'{field.name} must be finite, got {value!r}')
    config.airframe()  # unknown species raises here
    if config.objective not in OBJECTIVES:
        raise ValueError(f"objective must be 'edot' or 'wdot', got {config.objective!r}")
    for name in _POSITIVE:
        if getattr(config, name) <= 0.0:
            raise ValueError(f'{name} must be > 0, got {getattr(config, name)!r}')
    for name in _NON_NEGATIVE:
        if getattr(config, name) < 0.0:
            raise ValueError(f'{name} must be >= 0, got {getattr(config, name)!r}')
    if config.z0_m <= config.h0_m:
        raise ValueError(f'z0_m ({config.z0_m}) must be above h0_m ({config.h0_m})')
    if config.z_ref_m <= config.h0_m:
        raise ValueError(f'z_ref_m ({config.z_ref_m}) must be above h0_m ({config.h0_m})')
    if not config.CL_min < config.CL_max:
        raise ValueError(f'CL_min ({config.CL_min}) must be below CL_max ({config.CL_max})')
    if not config.CL_min <= config.CL0 <= config.CL_max:
        raise ValueError(f'CL0 ({config.CL0}) must lie in [CL_min, CL_max]')
    if not -90.0 < config.gamma0_deg < 90.0 or not -90.0 < config.phi_deg < 90.0:
        raise ValueError('gamma0_deg and phi_deg must lie strictly between -90 and 90')
    if config.V0_mps <= config.V_min_mps:
        raise ValueError(f'V0_mps ({config.V0_mps}) must exceed V_min_mps ({config.V_min_mps})')
    if config.t_max_s < config.dt_s:
        raise ValueError(f't_max_s ({config.t_max_s}) must be at least dt_s ({config.dt_s})')
    if config.seed < 0:
        raise ValueError(f'seed must be >= 0, got {config.seed}')
    if not 0.0 <= config.dropout_prob < 1.0:
        raise ValueError(f'dropout_prob must lie in [0, 1), got {config.dropout_prob!r}')
    if config.mode not in MODES:
        raise ValueError(f"mode must be 'lockstep' or 'realtime', got {config.mode!r}")
    if not 0.0 < config.rate_hz <= MAX_RATE_HZ:
        raise ValueError(f'rate_hz must lie in (0, {MAX_RATE_HZ:g}], got {config.rate_hz!r}')
    return config


def config_from_mapping(values: dict[str, Any]) -> ClimbConfig:
    """Build and validate a config from a mapping; unknown keys are refused by name."""
    names = {f.name: f for f in dataclasses.fields(ClimbConfig)}
    unknown = sorted(set(values) - set(names))
    if unknown:
        raise ValueError(f'unknown setting(s): {", ".join(unknown)}')
    typed: dict[str, Any] = {}
    for key, value in values.items():
        kind = type(getattr(ClimbConfig(), key))
        if isinstance(value, str) and kind is not str:
            try:
                value = kind(value)  # text from a command line
            except ValueError:
                raise ValueError(f'{key} must be {_KIND_NAMES[kind]}, got {value!r}') from None
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)  # 20 for 20.0, as ROS parameters and YAML give it
        typed[key] = value
    return validate(ClimbConfig(**typed))
