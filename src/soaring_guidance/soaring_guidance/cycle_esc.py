"""The cycle-scale ESC: parameters of the cycle perturbed once per cycle, the energy the cycle
gains as the objective. The discrete-time extremum seeker of Choi, Krstic, Ariyur & Lee (2002).

Each parameter seeked (``SEEKABLE``: the held C_L, the upper turn's top bank) is held over a
cycle at its estimate plus a sinusoidal perturbation of its own period in cycles; the cycle's
objective J_k (the specific energy e = g z + V_a^2 / 2 the cycle gained, in J/kg, or that over
the cycle's duration, W/kg) is high-passed by a washout, demodulated by the perturbation the
cycle flew, and integrated:

    hp_k      = J_k - eta_{k-1}                       (eta: the washout's low-passed J)
    eta_k     = eta_{k-1} + h (J_k - eta_{k-1})
    theta^_{k+1} = theta^_k + gain hp_k sin(2 pi k / period + phase)
    theta_{k+1}  = theta^_{k+1} + amplitude sin(2 pi (k + 1) / period + phase)

Cycle k is the guidance's (soaring_guidance.law: it begins where the lower turn ends). Cycle 0,
from the start to the first pull-up, is not a whole cycle: the first J is of cycle 1, and it
only primes the washout (eta = J_1). The estimates stay within their bounds less the amplitude.

Averaging (Choi et al. 2002): on a static map J(theta), the estimate moves per cycle by about
gain amplitude Re(H) / 2 dJ/dtheta, H the washout's transfer at the perturbation's frequency,
whatever the phase (``averaged_step``); a cycle map is static only once the flight has settled
between perturbations, which its period in cycles buys.

What it senses is what a bird or a UAV does: height and airspeed (the energy, as a total-energy
variometer), its C_L (angle of attack) where C_L is seeked, and the guidance's cycle count. It
holds no model. Pure functions on numpy arrays or floats, as the guidance law is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_common.settings import Setting, check_mapping

G_MPS2 = 9.81
SEEKABLE = ('CL0', 'top_bank')
"""What the cycle ESC can seek: the held C_L and the upper turn's top bank."""
MODES = ('off', 'CL0', 'top_bank', 'CL0+top_bank')
OBJECTIVES = ('gain', 'rate')

CYCLE_ESC_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='cycle_esc', kind=str, default='off', choices=MODES,
            doc='the cycle-scale ESC: what it seeks, once per cycle (off: none)'),
    Setting(name='cycle_esc_objective', kind=str, default='gain', choices=OBJECTIVES,
            doc='J of a cycle: gain (the specific energy it gained, J/kg) or rate (that over '
                'its duration, W/kg)'),
    Setting(name='cycle_esc_CL_amplitude', kind=float, default=0.04, low=0.0, low_open=True,
            doc='the held C_L\'s perturbation amplitude'),
    Setting(name='cycle_esc_CL_gain', kind=float, default=0.02, unit='1/(J/kg)', low=0.0,
            doc='the held C_L\'s step per unit of demodulated J'),
    Setting(name='cycle_esc_CL_period_cycles', kind=float, default=4.0, low=3.0,
            doc='the held C_L\'s perturbation period, in cycles'),
    Setting(name='cycle_esc_bank_amplitude_deg', kind=float, default=4.0, unit='deg', low=0.0,
            low_open=True, doc='the top bank\'s perturbation amplitude'),
    Setting(name='cycle_esc_bank_gain_deg', kind=float, default=2.0, unit='deg/(J/kg)',
            low=0.0, doc='the top bank\'s step per unit of demodulated J'),
    Setting(name='cycle_esc_bank_period_cycles', kind=float, default=6.0, low=3.0,
            doc='the top bank\'s perturbation period, in cycles (apart from the C_L\'s when '
                'both are seeked)'),
    Setting(name='cycle_esc_hold_cycles', kind=int, default=4, low=0,
            doc='cycles flown at the start parameters, unperturbed, before the seeking begins '
                '(the flight settles from its start first)'),
    Setting(name='cycle_esc_J_offset', kind=float, default=0.0, unit='units of J',
            doc='a constant added to every J (a probe: the washout removes it)'),
    Setting(name='cycle_esc_washout', kind=float, default=0.5, low=0.0, low_open=True,
            high=1.0, doc='the washout\'s share h of each new J (1: hp is the change of J)'),
    Setting(name='cycle_esc_phase_deg', kind=float, default=0.0, unit='deg', low=-360.0,
            high=360.0, doc='the perturbations\' phase at cycle 0'),
    Setting(name='cycle_esc_CL_track_per_s', kind=float, default=5.0, unit='1/s', low=0.0,
            low_open=True, doc='the C_L rate commanded per unit of C_L off its target'),
    Setting(name='cycle_esc_CL_rate_max_per_s', kind=float, default=0.5, unit='1/s', low=0.0,
            low_open=True, doc='the largest C_L rate the cycle ESC commands'),
)}
"""Every setting of the cycle ESC, declared once (the guidance node's parameters, ``--set``,
the batch engine's flights)."""


@dataclass(frozen=True, kw_only=True)
class CycleEscParams:
    """The cycle ESC's numbers (angles in rad): per parameter (C_L, bank) whether it is seeked,
    its amplitude, gain, angular frequency per cycle and bounds; the washout, the phase, the
    objective (1: rate, 0: gain) and the C_L tracking."""

    seek_CL: float
    seek_bank: float
    CL_amplitude: float
    CL_gain: float
    CL_omega: float
    CL_low: float
    CL_high: float
    bank_amplitude: float
    bank_gain: float
    bank_omega: float
    bank_low: float
    bank_high: float
    washout: float
    hold: float
    J_offset: float
    phase: float
    rate: float
    CL_track: float
    CL_rate_max: float


def cycle_esc_params(settings: Mapping[str, Any], *, CL_min: float, CL_max: float,
                     phi_max_deg: float) -> CycleEscParams:
    """The CycleEscParams of ``settings`` (every CYCLE_ESC_SETTINGS name, each checked by its
    declaration) for C_L within [CL_min, CL_max] and a bank of at most ``phi_max_deg``."""
    s = check_mapping(CYCLE_ESC_SETTINGS, {n: settings[n] for n in CYCLE_ESC_SETTINGS})
    mode = s['cycle_esc']
    a_CL, a_bank = s['cycle_esc_CL_amplitude'], math.radians(s['cycle_esc_bank_amplitude_deg'])
    if mode != 'off' and 'CL0' in mode and not 2.0 * a_CL < CL_max - CL_min:
        raise ValueError(f'cycle_esc_CL_amplitude ({a_CL:g}) must be under half of CL_max - '
                         f'CL_min ({CL_max - CL_min:g})')
    if mode != 'off' and 'top_bank' in mode and not 2.0 * a_bank < math.radians(phi_max_deg):
        raise ValueError(f'cycle_esc_bank_amplitude_deg must be under half of phi_max_deg '
                         f'({phi_max_deg:g})')
    return CycleEscParams(
        seek_CL=1.0 if mode in ('CL0', 'CL0+top_bank') else 0.0,
        seek_bank=1.0 if mode in ('top_bank', 'CL0+top_bank') else 0.0,
        CL_amplitude=a_CL, CL_gain=s['cycle_esc_CL_gain'],
        CL_omega=2.0 * math.pi / s['cycle_esc_CL_period_cycles'],
        CL_low=CL_min + a_CL, CL_high=CL_max - a_CL,
        bank_amplitude=a_bank, bank_gain=math.radians(s['cycle_esc_bank_gain_deg']),
        bank_omega=2.0 * math.pi / s['cycle_esc_bank_period_cycles'],
        bank_low=a_bank, bank_high=math.radians(phi_max_deg) - a_bank,
        washout=s['cycle_esc_washout'], hold=float(s['cycle_esc_hold_cycles']),
        J_offset=s['cycle_esc_J_offset'], phase=math.radians(s['cycle_esc_phase_deg']),
        rate=1.0 if s['cycle_esc_objective'] == 'rate' else 0.0,
        CL_track=s['cycle_esc_CL_track_per_s'], CL_rate_max=s['cycle_esc_CL_rate_max_per_s'])


CYCLE_ESC_STATE = ('cycles', 'e_start', 't_start', 'primed', 'eta', 'CL_hat', 'bank_hat',
                   'CL', 'bank', 'J')
"""The seeker's memory, as floats: the cycles it has seen begin, the specific energy (J/kg) and
time at the present cycle's start, whether the washout is primed (1) and its eta, the two
estimates, the two parameters the present cycle flies and the last J (NaN before any)."""


def specific_energy(z_m: Any, V_a_mps: Any) -> Any:
    """g z + V_a^2 / 2 in J/kg: the energy per unit mass a total-energy variometer senses."""
    return G_MPS2 * z_m + 0.5 * V_a_mps * V_a_mps


def _perturbation(omega: Any, k: Any, phase: Any) -> Any:
    return np.sin(omega * k + phase)


def _clip(value: Any, low: Any, high: Any) -> Any:
    return np.minimum(np.maximum(value, low), high)


def initial_cycle_esc(CL0: Any, top_bank_rad: Any, e0: Any, p: CycleEscParams) -> tuple:
    """The seeker's memory at the start of a flight (cycle 0 flies the estimates plus their
    perturbations at k = 0)."""
    zero = np.zeros_like(np.asarray(e0, dtype=np.float64))  # not e0 * 0: e0 may be inf
    CL_hat = np.where(p.seek_CL > 0.5, _clip(CL0 + zero, p.CL_low, p.CL_high), CL0 + zero)
    bank_hat = np.where(p.seek_bank > 0.5, _clip(top_bank_rad + zero, p.bank_low, p.bank_high),
                        top_bank_rad + zero)
    on = np.where(p.hold > 0.0, 0.0, 1.0)
    CL = CL_hat + on * p.seek_CL * p.CL_amplitude * _perturbation(p.CL_omega, zero, p.phase)
    bank = bank_hat + on * p.seek_bank * p.bank_amplitude * _perturbation(p.bank_omega, zero,
                                                                          p.phase)
    return (zero, e0 + zero, zero, zero, zero, CL_hat, bank_hat, CL, bank, zero + math.nan)


def cycle_esc_step(m: tuple, e: Any, t_s: Any, new_cycle: Any, p: CycleEscParams) -> tuple:
    """The seeker at one state of specific energy ``e`` (J/kg) at ``t_s``, where the guidance
    says whether a new cycle begins (1.0 or 0.0): its memory after it. At a new cycle the
    cycle that ended gives its J and the estimates step; the new cycle's parameters are the
    memory's ``CL`` and ``bank``."""
    cycles, e_start, t_start, primed, eta, CL_hat, bank_hat, CL, bank, J_last = m
    begun = new_cycle > 0.5
    ended = cycles  # the index of the cycle that ends here
    gained = e - e_start
    J = np.where(p.rate > 0.5, gained / np.maximum(t_s - t_start, 1e-9), gained) + p.J_offset
    scores = begun & (ended >= np.maximum(p.hold, 1.0))  # cycle 0 is not a whole cycle
    hp = np.where(primed > 0.5, J - eta, 0.0)
    CL_hat_next = _clip(CL_hat + p.seek_CL * p.CL_gain * hp
                        * _perturbation(p.CL_omega, ended, p.phase), p.CL_low, p.CL_high)
    bank_hat_next = _clip(bank_hat + p.seek_bank * p.bank_gain * hp
                          * _perturbation(p.bank_omega, ended, p.phase), p.bank_low,
                          p.bank_high)
    CL_hat = np.where(scores & (p.seek_CL > 0.5), CL_hat_next, CL_hat)
    bank_hat = np.where(scores & (p.seek_bank > 0.5), bank_hat_next, bank_hat)
    eta = np.where(scores, np.where(primed > 0.5, eta + p.washout * (J - eta), J), eta)
    primed = np.where(scores, 1.0, primed)
    cycles = np.where(begun, cycles + 1.0, cycles)
    on = np.where(cycles >= p.hold, 1.0, 0.0)  # no perturbation while the start is held
    CL = np.where(begun, CL_hat + on * p.seek_CL * p.CL_amplitude
                  * _perturbation(p.CL_omega, cycles, p.phase), CL)
    bank = np.where(begun, bank_hat + on * p.seek_bank * p.bank_amplitude
                    * _perturbation(p.bank_omega, cycles, p.phase), bank)
    e_start = np.where(begun, e, e_start)
    t_start = np.where(begun, t_s, t_start)
    J_last = np.where(scores, J, J_last)
    return (cycles, e_start, t_start, primed, eta, CL_hat, bank_hat, CL, bank, J_last)


def lift_rate_to_target(CL_target: Any, CL: Any, p: CycleEscParams) -> Any:
    """The C_L rate (1/s) that brings C_L to the cycle's held value, within the largest rate;
    0 where C_L is not seeked."""
    return p.seek_CL * _clip(p.CL_track * (CL_target - CL), -p.CL_rate_max, p.CL_rate_max)


def washout_in_phase(period_cycles: float, washout: float) -> float:
    """Re H(exp(i 2 pi / period)), H(z) = (1 - z^-1) / (1 - (1 - h) z^-1): the share of a
    perturbation-frequency sinusoid in J that the washout passes in phase."""
    z_inv = complex(math.cos(2.0 * math.pi / period_cycles),
                    -math.sin(2.0 * math.pi / period_cycles))
    return ((1.0 - z_inv) / (1.0 - (1.0 - washout) * z_inv)).real


def averaged_step(gradient: Any, gain: float, amplitude: float, period_cycles: float,
                  washout: float) -> Any:
    """The averaged estimate's step per cycle on a static map of slope ``gradient``
    (dJ/dtheta): gain amplitude Re(H) / 2 dJ/dtheta, whatever the phase (the mean of sin^2
    over a period of 3 cycles or more is 1/2); it holds as the gain goes to 0."""
    return 0.5 * gain * amplitude * washout_in_phase(period_cycles, washout) * np.asarray(
        gradient)


class CycleSeeker:
    """The cycle ESC flown one state at a time, as the guidance node and the in-process loop
    fly it (on numpy scalars; a flight has tens of cycles, so its cost is the per-state
    bookkeeping)."""

    def __init__(self, params: CycleEscParams, CL0: float, top_bank_rad: float,
                 e0_J_per_kg: float) -> None:
        self.params = params
        self.memory = tuple(float(v) for v in initial_cycle_esc(CL0, top_bank_rad,
                                                                e0_J_per_kg, params))

    @property
    def CL(self) -> float:
        """The held C_L the present cycle flies."""
        return self.memory[CYCLE_ESC_STATE.index('CL')]

    @property
    def top_bank_rad(self) -> float:
        """The top bank the present cycle flies (rad)."""
        return self.memory[CYCLE_ESC_STATE.index('bank')]

    def observe(self, t_s: float, z_m: float, V_a_mps: float, new_cycle: bool) -> None:
        """Take one state (its height and airspeed) and whether the guidance began a cycle
        at it."""
        if not new_cycle:
            return  # nothing of the memory moves between cycle starts
        self.memory = tuple(float(v) for v in cycle_esc_step(
            self.memory, specific_energy(z_m, V_a_mps), t_s, 1.0, self.params))

    def lift_rate(self, CL: float) -> float:
        """The C_L rate command (1/s) toward the cycle's held C_L."""
        return float(lift_rate_to_target(self.CL, CL, self.params))
