"""The guidance law: the four phases of a dynamic-soaring cycle turned into roll-rate commands.

A cycle is a windward climb, an upper turn, a leeward descent and a lower turn (the paper's
Fig. 1), linked again and again. The guidance senses only what a bird or a UAV can: its heading
against the wind (psi; 90 deg flies straight upwind, 0 across it), its bank phi, height z,
airspeed V_a, flight path angle gamma (its climb rate over its airspeed) and load factor n (the
lift it feels over its weight). It holds no model of the bird or of the wind.

The bank is scheduled on height, as it is on the cycle of least wind (optimal.cycle_ocp: its
bank is nearly one function of height, climbing or descending). Per phase, each end sensed:

- **lower turn**: skims the sea at ``lower_turn_height_m``, holding gamma at the angle that
  brings the height there in ``skim_time_s`` (the bank whose vertical lift gives
  d gamma/dt = ``gamma_gain_per_s`` (gamma_target - gamma): cos(phi) = (cos(gamma) + V_a
  gamma_gain (gamma_target - gamma) / g) / n, the wind's own term left out), turning toward the
  wind; it ends when the heading reaches ``pullup_heading_deg`` with the descent arrested
  (gamma above FAILED_CLIMB_RAD / 2): a new cycle begins;
- **windward climb**: rolls out of the turn with the height, from ``pullup_bank_deg`` at the
  skim height to wings level at ``level_height_m``, where it ends (or fails: turned down
  below it, FAILED_CLIMB_RAD, a descent);
- **upper turn**: above the level height, banks the other way (travelling) with the height, up
  to ``top_bank_deg`` at ``top_height_m`` and beyond; it ends descending through the level
  height, or having turned ``upper_turn_max_deg``;
- **leeward descent**: below the level height, banks back toward the lower turn's sense as it
  sinks (the climb's schedule); it ends, as the upper turn may, when the pull-out must begin:
  when its height in ``pullout_lead_s`` at its present sink rate, less ``pullout_arc_share`` of
  the height a wings-level pull-out at its sensed load factor loses (``pullout_height``),
  reaches the skim height.

The roll-rate command tracks the bank: u_phi = ``roll_gain_per_s`` (phi_target - phi), within
the vehicle's roll-rate and bank limits. Shapes (``SHAPES``): ``travelling`` (S-shaped, net
across the wind: the lower turn toward the wind, the upper turn away from it), ``periodic``
(closed loops: both turns the same sense, 360 deg a cycle) and ``loitering`` (loops whose sense
alternates every cycle). With ``schedule_period_s`` set, the bank follows the clock instead (a
Fourier series of three harmonics, ``schedule_bank_*``, e.g. a reference flight's mean cycle),
while the phases are still sensed and counted: the roll schedule held fixed, an ablation.

Pure functions on numpy arrays or floats (``np.where``, no branches on values), so the batch
engines fly the same law as the guidance node.
"""

from __future__ import annotations

import math
import types
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_common.settings import Setting, check_mapping

SHAPES = ('travelling', 'periodic', 'loitering')
PHASES = ('windward_climb', 'upper_turn', 'leeward_descent', 'lower_turn')
CLIMB, UPPER, DESCENT, LOWER = range(4)
G_MPS2 = 9.81
N_FLOOR = 0.05
"""The load factor the skim's bank law divides by at the least (a bird in free fall feels
none)."""
PAST_RAD = math.pi / 2.0
"""A turn whose end heading lies behind it by less than this when it begins is done at once
(its bank schedule turned it past: no turn of nearly 360 deg to reach it again)."""
FAILED_CLIMB_RAD = math.radians(-5.0)
"""A climb that turns down this steeply below the level height has failed: a descent (the
lower turn ends only with its descent arrested, gamma at least half this, so the two cannot
chatter)."""
PULLOUT_EXCESS_MIN = 0.2
"""The least lift over weight beyond cos(gamma) at which the pull-out height is estimated."""
SCHEDULE_HARMONICS = 3


def _angle(name: str, default: float, doc: str, low: float = -90.0, high: float = 90.0
           ) -> Setting:
    return Setting(name=name, kind=float, default=default, unit='deg', low=low, high=high,
                   doc=doc)


def _height(name: str, default: float, doc: str) -> Setting:
    return Setting(name=name, kind=float, default=default, unit='m', low=0.0, low_open=True,
                   doc=doc)


def _schedule_terms() -> tuple[Setting, ...]:
    terms = [_angle('schedule_bank_c0_deg', 0.0, 'held schedule: the mean bank', -90.0, 90.0)]
    for k in range(1, SCHEDULE_HARMONICS + 1):
        for kind in ('c', 's'):
            wave = 'cos' if kind == 'c' else 'sin'
            terms.append(_angle(f'schedule_bank_{kind}{k}_deg', 0.0,
                                f'held schedule: the bank\'s {wave}(2 pi {k} t / period) term',
                                -180.0, 180.0))
    return tuple(terms)


GUIDANCE_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='shape', kind=str, default='travelling', choices=SHAPES,
            doc='travelling (S-shaped, across the wind), periodic (closed loops) or loitering '
                '(loops of alternating sense)'),
    _angle('pullup_heading_deg', 18.0, 'the lower turn ends, and the windward climb begins, '
           'at this heading (deg from across the wind toward it)', -180.0, 180.0),
    _angle('pullup_bank_deg', 39.0, 'the bank of the climb and the descent at the skim '
           'height, in the lower turn\'s sense (wings level at the level height)', 0.0),
    _height('lower_turn_height_m', 1.25, 'the height the lower turn skims at'),
    _height('level_height_m', 4.0, 'the climb rolls wings level, and the upper turn begins, '
            'at this height'),
    _height('top_height_m', 13.0, 'the upper turn banks at top_bank_deg from this height up'),
    _angle('top_bank_deg', 70.0, 'the bank of the upper turn at its top', 0.0),
    _angle('upper_turn_max_deg', 150.0, 'the upper turn ends, at the latest, having turned '
           'this much (no circling aloft)', 10.0, 360.0),
    Setting(name='gamma_gain_per_s', kind=float, default=2.3, unit='1/s', low=0.0,
            low_open=True, doc='the skim: how fast the bank brings gamma to its target'),
    Setting(name='skim_time_s', kind=float, default=1.0, unit='s', low=0.0, low_open=True,
            doc='the skim: the time its flight path angle takes to bring the height back'),
    Setting(name='roll_gain_per_s', kind=float, default=9.0, unit='1/s', low=0.0,
            low_open=True, doc='roll rate commanded per radian of bank error'),
    Setting(name='pullout_lead_s', kind=float, default=1.4, unit='s', low=0.0,
            doc='the pull-out begins when its height in this time at its present sink rate '
                '(z + lead * dz/dt), less the height the pull-out loses, reaches the skim '
                'height'),
    Setting(name='pullout_arc_share', kind=float, default=1.2, low=0.0,
            doc='the share of the estimated pull-out height (pullout_height: an arc at the '
                'present load factor, which grows in the dive) the pull-out allows for'),
    Setting(name='schedule_period_s', kind=float, default=0.0, unit='s', low=0.0,
            doc='held schedule: its period (0: the bank is scheduled on height, sensed)'),
    *_schedule_terms(),
)}
"""Every setting of the guidance, declared once (ROS parameters of the guidance node,
``--set`` of the verbs that fly cycles, the batch engines' flights)."""

SCHEDULE_NAMES = tuple(n for n in GUIDANCE_SETTINGS if n.startswith('schedule_bank_'))


@dataclass(frozen=True, kw_only=True)
class GuidanceParams:
    """The law's numbers, from the settings and the vehicle's roll limits (angles in rad,
    rates in rad/s, heights in m): the senses of the turns, the schedule on height, the skim,
    the gains, and the held schedule (period 0: none)."""

    pullup_heading: float
    upper_sign: float
    """the upper turn's sense over the lower's: -1 travelling, +1 loops"""
    flip: float
    """1: the senses flip every cycle (loitering), else 0"""
    pullup_bank: float
    skim_height: float
    level_height: float
    top_height: float
    top_bank: float
    upper_turn_max: float
    gamma_gain: float
    skim_time: float
    roll_gain: float
    pullout_lead: float
    pullout_arc_share: float
    phi_max: float
    roll_rate_max: float
    sched_omega: float
    """2 pi / schedule_period_s, rad/s (0: no held schedule)"""
    c0: float
    c1: float
    s1: float
    c2: float
    s2: float
    c3: float
    s3: float


def guidance_params(settings: Mapping[str, Any], *, phi_max_deg: float,
                    roll_rate_max_degps: float) -> GuidanceParams:
    """The GuidanceParams of ``settings`` (every GUIDANCE_SETTINGS name; each checked by its
    declaration) for a vehicle banking at most ``phi_max_deg`` at ``roll_rate_max_degps``."""
    s = check_mapping(GUIDANCE_SETTINGS, {n: settings[n] for n in GUIDANCE_SETTINGS})
    heights = (s['lower_turn_height_m'], s['level_height_m'], s['top_height_m'])
    if not heights[0] < heights[1] < heights[2]:
        raise ValueError('lower_turn_height_m < level_height_m < top_height_m is needed, got '
                         + ' < '.join(f'{h:g}' for h in heights))
    rad = math.radians
    period = s['schedule_period_s']
    return GuidanceParams(
        pullup_heading=rad(s['pullup_heading_deg']),
        upper_sign=-1.0 if s['shape'] == 'travelling' else 1.0,
        flip=1.0 if s['shape'] == 'loitering' else 0.0,
        pullup_bank=rad(s['pullup_bank_deg']), skim_height=heights[0],
        level_height=heights[1], top_height=heights[2], top_bank=rad(s['top_bank_deg']),
        upper_turn_max=rad(s['upper_turn_max_deg']),
        gamma_gain=s['gamma_gain_per_s'], skim_time=s['skim_time_s'],
        roll_gain=s['roll_gain_per_s'], pullout_lead=s['pullout_lead_s'],
        pullout_arc_share=s['pullout_arc_share'],
        phi_max=rad(phi_max_deg), roll_rate_max=rad(roll_rate_max_degps),
        sched_omega=2.0 * math.pi / period if period > 0.0 else 0.0,
        **{n.removeprefix('schedule_bank_').removesuffix('_deg'): rad(s[n])
           for n in SCHEDULE_NAMES})


def default_settings() -> dict[str, Any]:
    """Every guidance setting at its default."""
    return {name: s.default for name, s in GUIDANCE_SETTINGS.items()}


GUIDANCE_STATE = ('phase', 'cycle', 'lower_sign', 'psi_start', 'turn_target')
"""The law's memory, as floats: the phase (CLIMB ... LOWER), the cycles completed, the sense of
the lower turn (+1: toward the wind, psi growing), the heading at the start of the present
turn and the heading change the lower turn must make (rad)."""


def initial_guidance(psi_rad: Any, p: GuidanceParams) -> tuple:
    """The law's memory at the start of a flight: a lower turn begins, toward the pull-up
    heading (at once a climb if the heading is there or just past it)."""
    zero = psi_rad * 0.0
    return (zero + LOWER, zero, zero + 1.0, psi_rad + zero,
            _turn_to(p.pullup_heading, psi_rad, 1.0) + zero)


def _turn_to(psi_target: Any, psi: Any, sense: Any) -> Any:
    """The heading change (rad, in [0, 2 pi - PAST_RAD)) that takes ``psi`` to ``psi_target``
    turning in ``sense`` (+-1); a target behind by less than PAST_RAD needs none."""
    change = np.mod((psi_target - psi) * sense, 2.0 * np.pi)
    return np.where(change > 2.0 * np.pi - PAST_RAD, 0.0, change)


def _mirrored(psi: Any, sense: Any) -> Any:
    """The heading ``psi`` of a cycle turning in ``sense`` (-1: mirrored about the wind's
    axis, psi -> 180 deg - psi; +1: itself)."""
    return 0.5 * np.pi + (psi - 0.5 * np.pi) * sense


def pullout_height(V_a: Any, gamma: Any, n: Any) -> Any:
    """The height (m) a wings-level pull-out from flight path angle ``gamma`` (rad, < 0) at
    airspeed ``V_a`` (m/s) and load factor ``n`` loses before it flies level: the arc of radius
    V_a^2 / (g (n - cos gamma)), kinematics of what is sensed. 0 when not descending, or
    while the lift is no more than PULLOUT_EXCESS_MIN above what holds the path straight (just
    past the top: the dive is still gathering speed, and the arc would be no estimate)."""
    excess = n - np.cos(gamma)
    return np.where((gamma < 0.0) & (excess > PULLOUT_EXCESS_MIN),
                    V_a * V_a * (1.0 - np.cos(gamma)) / (G_MPS2 * np.maximum(excess, N_FLOOR)),
                    0.0)


def _ramp(value: Any, low: float, high: float) -> Any:
    """(value - low) / (high - low) within [0, 1]."""
    return np.minimum(np.maximum((value - low) / (high - low), 0.0), 1.0)


def _held_schedule(t_s: Any, p: GuidanceParams) -> Any:
    """The held schedule's bank at the clock's ``t_s`` (rad, signed)."""
    w = p.sched_omega * t_s
    return (p.c0 + p.c1 * np.cos(w) + p.s1 * np.sin(w) + p.c2 * np.cos(2.0 * w)
            + p.s2 * np.sin(2.0 * w) + p.c3 * np.cos(3.0 * w) + p.s3 * np.sin(3.0 * w))


def guidance_step(g: tuple, psi: Any, phi: Any, z: Any, V_a: Any, gamma: Any, n: Any,
                  t_s: Any, p: GuidanceParams) -> tuple:
    """One step of the law at the sensed state: (its memory after it, u_phi in rad/s, the bank
    target in rad, whether a new cycle begins here (the lower turn ended): 1.0 or 0.0)."""
    phase, cycle, low, psi_start, turn_target = g
    zdot = V_a * np.sin(gamma)
    # -- the phase, from its sensed end ------------------------------------------------------
    turned = (psi - psi_start) * np.where(phase == UPPER, low * p.upper_sign, low)
    pulled_up = (phase == LOWER) & (turned >= turn_target) & (gamma >= 0.5 * FAILED_CLIMB_RAD)
    foreseen_low = (zdot < 0.0) & (
        z + p.pullout_lead * zdot - p.pullout_arc_share * pullout_height(V_a, gamma, n)
        <= p.skim_height)
    topped = ((phase == UPPER) & (((z < p.level_height) & (zdot < 0.0)) | (
        turned >= p.upper_turn_max))) | ((phase == CLIMB) & (gamma < FAILED_CLIMB_RAD))
    nxt = np.where(pulled_up, CLIMB, np.where(
        ((phase == UPPER) | (phase == DESCENT)) & foreseen_low, LOWER, np.where(
            (phase == CLIMB) & (z >= p.level_height), UPPER, np.where(topped, DESCENT,
                                                                       phase))))
    new_cycle = np.where(pulled_up, 1.0, 0.0)
    # -- memory: the cycle count, the senses, the lower turn begun ----------------------------
    cycle = cycle + new_cycle
    low = np.where(new_cycle * p.flip > 0.5, -low, low)
    enters_lower = (nxt == LOWER) & (phase != LOWER)
    psi_start = np.where(enters_lower | ((nxt == UPPER) & (phase != UPPER)), psi, psi_start)
    turn_target = np.where(enters_lower, _turn_to(_mirrored(p.pullup_heading, low), psi, low),
                           turn_target)
    # -- the bank: the skim's flight path angle, else the schedule on height ------------------
    gamma_target = (p.skim_height - z) / (np.maximum(V_a, 1.0) * p.skim_time)
    cos_bank = (np.cos(gamma) + V_a * p.gamma_gain * (gamma_target - gamma) / G_MPS2) / \
        np.maximum(n, N_FLOOR)
    skim = np.arccos(np.minimum(np.maximum(cos_bank, np.cos(p.phi_max)), 1.0))
    rolled_out = p.pullup_bank * (1.0 - _ramp(z, p.skim_height, p.level_height))
    upper = p.top_bank * _ramp(z, p.level_height, p.top_height)
    bank = np.where(nxt == LOWER, skim, np.where(nxt == UPPER, upper, rolled_out))
    sense = np.where(nxt == UPPER, low * p.upper_sign, low)
    target = np.where(p.sched_omega > 0.0, _held_schedule(t_s, p) * low, sense * bank)
    target = np.minimum(np.maximum(target, -p.phi_max), p.phi_max)
    u_phi = np.minimum(np.maximum(p.roll_gain * (target - phi), -p.roll_rate_max),
                       p.roll_rate_max)
    return (nxt + 0.0, cycle, low, psi_start, turn_target), u_phi, target, new_cycle


FLOAT_NUMPY = types.SimpleNamespace(
    where=lambda condition, a, b: a if condition else b, mod=lambda a, b: a % b,
    sin=math.sin, cos=math.cos, arccos=math.acos, minimum=min, maximum=max, pi=math.pi)
"""What the law calls of numpy, on one state's Python floats: the same operations (Python's
float ``%`` is numpy's mod; libm's sin, cos and acos), without numpy's per-call cost."""


def on_floats(func: Any) -> Any:
    """``func``'s own code with ``np`` (and this module's functions it calls) bound to
    FLOAT_NUMPY: the law on one state's floats, about ten times faster than through numpy."""
    scope = dict(func.__globals__)
    scope['np'] = FLOAT_NUMPY
    for name in ('_turn_to', '_mirrored', 'pullout_height', '_ramp', '_held_schedule'):
        scope[name] = types.FunctionType(globals()[name].__code__, scope, name)
    return types.FunctionType(func.__code__, scope, func.__name__, func.__defaults__)


class Guide:
    """The law flown one state at a time, as the guidance node and the in-process loop fly it:
    its memory kept between states (on Python floats: ``on_floats``)."""

    _step = staticmethod(on_floats(guidance_step))

    def __init__(self, params: GuidanceParams, psi0_rad: float) -> None:
        self.params = params
        self.memory = tuple(float(v) for v in initial_guidance(psi0_rad, params))

    @property
    def phase(self) -> int:
        """The present phase (CLIMB ... LOWER)."""
        return int(self.memory[0])

    @property
    def cycle(self) -> int:
        """The cycles completed."""
        return int(self.memory[1])

    def command(self, t_s: float, psi: float, phi: float, z: float, V_a: float, gamma: float,
                n: float) -> tuple[float, float]:
        """(u_phi in rad/s, the bank target in rad) at one sensed state (angles in rad)."""
        memory, u_phi, target, _ = self._step(self.memory, psi, phi, z, V_a, gamma, n, t_s,
                                              self.params)
        self.memory = tuple(float(v) for v in memory)
        return float(u_phi), float(target)
