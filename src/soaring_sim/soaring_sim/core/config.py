"""Settings of one windward climb, their defaults, and the checks every driver applies.

The same dataclass feeds the in-process loop, the batch engine and (as ROS parameters) every node
of the graph; a bad value is refused with one line naming it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from esc_controller.law import GAIN_SETTINGS, ROLL_GAIN_SETTINGS
from soaring_common.settings import Setting, check_mapping
from soaring_guidance.cycle_esc import CYCLE_ESC_SETTINGS
from soaring_guidance.law import GUIDANCE_SETTINGS
from soaring_sim.core.model import Airframe, LogWind
from soaring_sim.core.species import AIRCRAFT, ALIASES, SPECIES, get_airframe, roll_limits
from wind_sensor.faults import FAULT_SETTINGS, SEED_SETTING
from wind_sensor.measurement import OBJECTIVE_SETTING

OBJECTIVES = OBJECTIVE_SETTING.choices
MODES = ('lockstep', 'realtime')
FLIGHTS = ('climb', 'cycles')
"""A ``climb`` flight is the paper's windward climb: it ends at its top. A ``cycles`` flight
goes on, cycle after cycle under the guidance (soaring_guidance), until a terminal end
(stall, ground strike, divergence) or its horizon t_max_s."""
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
    Setting(name='VW_change_s', kind=float, default=0.0, unit='s', low=0.0,
            doc='a change of the wind: VW_ref_mps becomes VW_after_mps from this time (0: the '
                'wind never changes)'),
    Setting(name='VW_after_mps', kind=float, default=0.0, unit='m/s', low=0.0,
            doc='the wind at z_ref_m after the change'),
    Setting(name='VW_ramp_s', kind=float, default=0.0, unit='s', low=0.0,
            doc='the change ramps over this time (0: a step)'),
    _positive('z_ref_m', 31.5, 'm', 'reference height of the log wind profile'),
    _positive('h0_m', 1e-3, 'm', 'roughness height of the log wind profile (the surface)'),
    Setting(name='z_floor_m', kind=float, default=0.0, unit='m', low=0.0,
            doc='the flight ends (ground strike) at this height; 0: at the surface, h0_m (the '
                'cycles of soar and the least-wind study keep 1 m, the optimum\'s floor)'),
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
    Setting(name='flight', kind=str, default='climb', choices=FLIGHTS,
            doc='climb (the paper\'s: ends at the top of the windward climb) or cycles (dynamic '
                'soaring, cycle after cycle, under the guidance, until t_max_s)'),
    _override('phi_max_deg', 'deg', 'largest bank'),
    _override('roll_rate_max_degps', 'deg/s', 'largest roll rate'),
    *ROLL_GAIN_SETTINGS.values(),
    *GUIDANCE_SETTINGS.values(),
    *CYCLE_ESC_SETTINGS.values(),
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
    VW_change_s: float = _field('VW_change_s')
    VW_after_mps: float = _field('VW_after_mps')
    VW_ramp_s: float = _field('VW_ramp_s')
    z_ref_m: float = _field('z_ref_m')
    h0_m: float = _field('h0_m')
    z_floor_m: float = _field('z_floor_m')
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
    flight: str = _field('flight')
    phi_max_deg: float = _field('phi_max_deg')
    roll_rate_max_degps: float = _field('roll_rate_max_degps')
    roll_omega_radps: float = _field('roll_omega_radps')
    roll_a1: float = _field('roll_a1')
    roll_a2: float = _field('roll_a2')
    roll_dither_phase_deg: float = _field('roll_dither_phase_deg')
    shape: str = _field('shape')
    pullup_heading_deg: float = _field('pullup_heading_deg')
    pullup_bank_deg: float = _field('pullup_bank_deg')
    lower_turn_height_m: float = _field('lower_turn_height_m')
    level_height_m: float = _field('level_height_m')
    top_height_m: float = _field('top_height_m')
    top_bank_deg: float = _field('top_bank_deg')
    upper_turn_max_deg: float = _field('upper_turn_max_deg')
    gamma_gain_per_s: float = _field('gamma_gain_per_s')
    skim_time_s: float = _field('skim_time_s')
    roll_gain_per_s: float = _field('roll_gain_per_s')
    pullout_lead_s: float = _field('pullout_lead_s')
    pullout_arc_share: float = _field('pullout_arc_share')
    schedule_period_s: float = _field('schedule_period_s')
    schedule_bank_c0_deg: float = _field('schedule_bank_c0_deg')
    schedule_bank_c1_deg: float = _field('schedule_bank_c1_deg')
    schedule_bank_s1_deg: float = _field('schedule_bank_s1_deg')
    schedule_bank_c2_deg: float = _field('schedule_bank_c2_deg')
    schedule_bank_s2_deg: float = _field('schedule_bank_s2_deg')
    schedule_bank_c3_deg: float = _field('schedule_bank_c3_deg')
    schedule_bank_s3_deg: float = _field('schedule_bank_s3_deg')
    cycle_esc: str = _field('cycle_esc')
    cycle_esc_objective: str = _field('cycle_esc_objective')
    cycle_esc_CL_amplitude: float = _field('cycle_esc_CL_amplitude')
    cycle_esc_CL_gain: float = _field('cycle_esc_CL_gain')
    cycle_esc_CL_period_cycles: float = _field('cycle_esc_CL_period_cycles')
    cycle_esc_bank_amplitude_deg: float = _field('cycle_esc_bank_amplitude_deg')
    cycle_esc_bank_gain_deg: float = _field('cycle_esc_bank_gain_deg')
    cycle_esc_bank_period_cycles: float = _field('cycle_esc_bank_period_cycles')
    cycle_esc_hold_cycles: int = _field('cycle_esc_hold_cycles')
    cycle_esc_J_offset: float = _field('cycle_esc_J_offset')
    cycle_esc_washout: float = _field('cycle_esc_washout')
    cycle_esc_phase_deg: float = _field('cycle_esc_phase_deg')
    cycle_esc_CL_track_per_s: float = _field('cycle_esc_CL_track_per_s')
    cycle_esc_CL_rate_max_per_s: float = _field('cycle_esc_CL_rate_max_per_s')

    def airframe(self) -> Airframe:
        """The species' airframe with any positive overrides applied."""
        base = get_airframe(self.species)
        return dataclasses.replace(
            base,
            m_kg=self.m_kg or base.m_kg,
            S_m2=self.S_m2 or base.S_m2,
            AR=self.AR or base.AR,
        )

    def roll_limits(self) -> tuple[float, float]:
        """(largest bank in deg, largest roll rate in deg/s): the airframe's
        (core.species.ROLL_LIMITS) unless overridden."""
        phi_max_deg, roll_rate_max_degps = roll_limits(self.species)
        return (self.phi_max_deg or phi_max_deg, self.roll_rate_max_degps or roll_rate_max_degps)

    def guidance(self) -> Any:
        """The guidance law's numbers (soaring_guidance.law.GuidanceParams) for this flight's
        settings and roll limits."""
        from soaring_guidance.law import guidance_params

        phi_max_deg, roll_rate_max_degps = self.roll_limits()
        return guidance_params(self.as_dict(), phi_max_deg=phi_max_deg,
                               roll_rate_max_degps=roll_rate_max_degps)

    def cycle_esc_params(self) -> Any:
        """The cycle ESC's numbers (soaring_guidance.cycle_esc.CycleEscParams) for this
        flight's settings, C_L limits and largest bank."""
        from soaring_guidance.cycle_esc import cycle_esc_params

        return cycle_esc_params(self.as_dict(), CL_min=self.CL_min, CL_max=self.CL_max,
                                phi_max_deg=self.roll_limits()[0])

    @property
    def seeks_cycles(self) -> bool:
        """Whether the cycle ESC flies (a flight of cycles with cycle_esc not off)."""
        return self.flight == 'cycles' and self.cycle_esc != 'off'

    @property
    def wind_changes(self) -> bool:
        """Whether the wind changes during the flight (VW_change_s set)."""
        return self.VW_change_s > 0.0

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
    config.guidance()  # the guidance's own relations (its heights in order)
    config.cycle_esc_params()  # the cycle ESC's (its amplitudes inside the ranges)
    if config.wind_changes and config.vehicle != 'point_mass':
        raise ValueError('a wind change (VW_change_s) is flown by the point mass only')
    if config.seeks_cycles and 'CL0' in config.cycle_esc and (config.a1 or config.a2):
        raise ValueError('cycle_esc seeking CL0 holds C_L itself: the C_L law must be off '
                         '(a1 = a2 = 0)')
    return config


def config_from_mapping(values: dict[str, Any]) -> ClimbConfig:
    """Build and validate a config from a mapping (text, YAML or ROS values); unknown keys
    are refused by name."""
    # Each given value is checked here, the defaults by their declarations: only the relations
    # are left to check.
    return _check_relations(ClimbConfig(**check_mapping(CLIMB_SETTINGS, values)))
