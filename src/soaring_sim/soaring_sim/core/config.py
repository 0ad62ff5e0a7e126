"""Settings of one windward climb, their defaults, and the checks every driver applies.

The same dataclass feeds the in-process loop, the batch engine and (as ROS parameters) every node
of the graph; a bad value is refused with one line naming it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from esc_controller.law import GAIN_SETTINGS
from soaring_common.settings import Setting, check_mapping
from soaring_sim.core.model import Airframe, LogWind
from soaring_sim.core.species import AIRCRAFT, ALIASES, SPECIES, get_airframe
from wind_sensor.faults import FAULT_SETTINGS, SEED_SETTING
from wind_sensor.measurement import OBJECTIVE_SETTING

OBJECTIVES = OBJECTIVE_SETTING.choices
MODES = ('lockstep', 'realtime')
MAX_RATE_HZ = 1000.0


def _positive(name: str, default: float, unit: str, doc: str) -> Setting:
    return Setting(name=name, kind=float, default=default, unit=unit, low=0.0, low_open=True,
                   doc=doc)


def _override(name: str, unit: str, what: str) -> Setting:
    return Setting(name=name, kind=float, default=0.0, unit=unit, low=0.0,
                   doc=f'{what} override; 0 = the species value')


def _angle(name: str, default: float, doc: str) -> Setting:
    return Setting(name=name, kind=float, default=default, unit='deg', low=-90.0, high=90.0,
                   low_open=True, high_open=True, doc=doc)


CLIMB_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='species', kind=str, default='WAN', choices=(*SPECIES, *AIRCRAFT, *ALIASES),
            doc='bird (supplement Table 1; WAN = WAN_a) or aircraft: the point-mass airframe'),
    Setting(name='vehicle', kind=str, default='point_mass',
            doc='what flies the climb: point_mass or jsbsim:<aircraft> (soaring_sim.vehicles)'),
    _override('m_kg', 'kg', 'mass'),
    _override('S_m2', 'm^2', 'wing area'),
    _override('AR', '', 'aspect ratio'),
    OBJECTIVE_SETTING,
    _angle('phi_deg', 10.0, 'fixed roll angle'),
    Setting(name='VW_ref_mps', kind=float, default=10.0, unit='m/s', low=0.0,
            doc='wind speed at z_ref_m'),
    _positive('z_ref_m', 31.5, 'm', 'reference height of the log wind profile'),
    _positive('h0_m', 1e-3, 'm', 'roughness height of the log wind profile (the surface)'),
    _positive('z0_m', 1.5, 'm', 'initial height'),
    _positive('V0_mps', 20.0, 'm/s', 'initial airspeed'),
    _angle('gamma0_deg', 0.0, 'initial flight path angle'),
    Setting(name='psi0_deg', kind=float, default=90.0, unit='deg',
            doc='initial heading (90 = straight upwind)'),
    Setting(name='CL0', kind=float, default=1.0, doc='initial lift coefficient'),
    Setting(name='CL_min', kind=float, default=0.0, doc='lower limit of C_L'),
    Setting(name='CL_max', kind=float, default=1.5, doc='upper limit of C_L'),
    *GAIN_SETTINGS.values(),
    *FAULT_SETTINGS.values(),
    SEED_SETTING,
    _positive('dt_s', 0.00125, 's', 'integration step (lockstep; real time steps 1 / rate_hz)'),
    _positive('t_max_s', 30.0, 's', 'time limit of a climb'),
    Setting(name='V_min_mps', kind=float, default=4.0, unit='m/s', low=0.0,
            doc='airspeed at which the climb counts as stalled'),
    Setting(name='mode', kind=str, default='lockstep', choices=MODES,
            doc='lockstep (wait for each command) or realtime (step on the wall clock)'),
    Setting(name='rate_hz', kind=float, default=200.0, unit='Hz', low=0.0, low_open=True,
            high=MAX_RATE_HZ, doc='real time: steps per wall second (the step is 1 / rate_hz)'),
)}
"""Every setting of a climb, declared once: ClimbConfig's fields, ``--set``, the sweep YAML's
``fixed`` and axes, and the nodes' ROS parameters are all checked by these."""


def _field(name: str) -> Any:
    return CLIMB_SETTINGS[name].field()


@dataclass(frozen=True, kw_only=True)
class ClimbConfig:
    """One windward climb: bird, wind, initial state, ESC tuning, sensor and stepping.

    The defaults are the paper's featured Fig. 2 climb (WAN, J_edot, phi = 10 deg) as read in
    soaring_sim.core.paper_reading: level start (gamma0 = 0), WAN's Table 2 grid state, the one
    calibrated ESC tuning. Units, ranges and meanings: CLIMB_SETTINGS (the table in docs/nodes.md).
    Sensor faults are seeded by ``seed``; ``mode`` 'realtime' steps the dynamics node on the
    wall clock at ``rate_hz`` instead of in lockstep.
    """

    species: str = _field('species')
    vehicle: str = _field('vehicle')
    m_kg: float = _field('m_kg')
    S_m2: float = _field('S_m2')
    AR: float = _field('AR')
    objective: str = _field('objective')
    phi_deg: float = _field('phi_deg')
    VW_ref_mps: float = _field('VW_ref_mps')
    z_ref_m: float = _field('z_ref_m')
    h0_m: float = _field('h0_m')
    z0_m: float = _field('z0_m')
    V0_mps: float = _field('V0_mps')
    gamma0_deg: float = _field('gamma0_deg')
    psi0_deg: float = _field('psi0_deg')
    CL0: float = _field('CL0')
    CL_min: float = _field('CL_min')
    CL_max: float = _field('CL_max')
    omega_radps: float = _field('omega_radps')
    a1: float = _field('a1')
    a2: float = _field('a2')
    dither_phase_deg: float = _field('dither_phase_deg')
    noise_sigma: float = _field('noise_sigma')
    bias: float = _field('bias')
    delay_steps: int = _field('delay_steps')
    dropout_prob: float = _field('dropout_prob')
    quant_step: float = _field('quant_step')
    seed: int = _field('seed')
    dt_s: float = _field('dt_s')
    t_max_s: float = _field('t_max_s')
    V_min_mps: float = _field('V_min_mps')
    mode: str = _field('mode')
    rate_hz: float = _field('rate_hz')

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


def validate(config: ClimbConfig) -> ClimbConfig:
    """Return ``config`` unchanged or raise ValueError with a one-line reason: each setting
    by its declaration, then the ones that bound each other."""
    for name, setting in CLIMB_SETTINGS.items():
        setting.check(getattr(config, name))
    return _check_relations(config)


def _check_relations(config: ClimbConfig) -> ClimbConfig:
    """The settings that bound each other (each one already valid by itself)."""
    if config.z0_m <= config.h0_m:
        raise ValueError(f'z0_m ({config.z0_m}) must be above h0_m ({config.h0_m})')
    if config.z_ref_m <= config.h0_m:
        raise ValueError(f'z_ref_m ({config.z_ref_m}) must be above h0_m ({config.h0_m})')
    if not config.CL_min < config.CL_max:
        raise ValueError(f'CL_min ({config.CL_min}) must be below CL_max ({config.CL_max})')
    if not config.CL_min <= config.CL0 <= config.CL_max:
        raise ValueError(f'CL0 ({config.CL0}) must lie in [CL_min, CL_max]')
    if config.V0_mps <= config.V_min_mps:
        raise ValueError(f'V0_mps ({config.V0_mps}) must exceed V_min_mps ({config.V_min_mps})')
    if config.t_max_s < config.dt_s:
        raise ValueError(f't_max_s ({config.t_max_s}) must be at least dt_s ({config.dt_s})')
    return config


def config_from_mapping(values: dict[str, Any]) -> ClimbConfig:
    """Build and validate a config from a mapping (text, YAML or ROS values); unknown keys
    are refused by name."""
    # Each given value is checked here, the defaults by their declarations: only the relations
    # are left to check.
    return _check_relations(ClimbConfig(**check_mapping(CLIMB_SETTINGS, values)))
