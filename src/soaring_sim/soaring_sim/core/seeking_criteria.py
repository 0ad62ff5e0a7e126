"""What counts as a seeking ESC: its criteria, declared once, judged on arrays of starts.

A tuning is tested on a climb from several starts C_L0 (``adaptation.ADAPTATION_CL0``), each
flown with the ESC, its dither alone (a1 = 0) and constant C_L (a1 = a2 = 0); beside them the
climb's best constant C_L (its gain dE_best) and, at each start, the sign of the gradient that
matters, d delta_E / d C_L0 of constant C_L (0 where finite differences of several steps
disagree). A start is *scored* when it is a climb (its load factor at least
``start_load_floor``: less lift than weight is a descent, not a start), and *poor* when it is
scored and its gap dE_best - dE_start is at least ``poor_gap_min`` of |dE_best| (from a start
near the best there is no gap to close, and a ratio over it means nothing).

The criteria, in CRITERIA order, each a boolean per tuning and climb:

- ``completes``: from every scored start the climb reaches its top (climb_end);
- ``adapts``: the worst ESC gain over the best across the scored starts is at least
  ``adaptation_floor``;
- ``closes``: from every poor start the gap closure (dE_ESC - dE_start) / (dE_best - dE_start)
  is at least ``closure_floor``;
- ``feedback_closes``: from every poor start the feedback's own closure (dE_ESC - dE_dither) /
  (dE_best - dE_start) is at least ``feedback_closure_floor`` (a dither alone that closes the
  gap is not extremum seeking);
- ``right_sign``: from every poor start whose gradient has a sign, the in-phase part of J the
  ESC demodulates against its own dither has that sign (it climbs the gradient that matters;
  ``sign_test`` false passes it always, to see what the test removes);
- ``off_limits``: from every scored start C_L sits on a limit in at most ``limit_share_max`` of
  the states (on a limit the law does not steer);
- ``perturbs``: the dither's C_L swing a2 / sqrt(omega) is at most ``dither_swing_max``.

A climb with no poor start is not scored: every criterion fails there. The averaged law is
blind to the dither's phase and to a constant added to J, so a gradient seeker must pass at
every phase and with J offset (the seeking study makes both criteria too).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from soaring_common.settings import Setting, check_mapping

CRITERIA = ('completes', 'adapts', 'closes', 'feedback_closes', 'right_sign', 'off_limits',
            'perturbs')
"""The criteria of a seeking tuning, in the order a report lists them."""

FLOOR_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='adaptation_floor', kind=float, default=0.75, high=1.0,
            doc='least worst-over-best ESC gain across the scored starts of a seeking tuning'),
    Setting(name='closure_floor', kind=float, default=0.5, high=1.0,
            doc='least gap closure (dE_ESC - dE_start) / (dE_best - dE_start) of a seeking '
                'tuning from every poor start'),
    Setting(name='feedback_closure_floor', kind=float, default=0.25, high=1.0,
            doc='least feedback closure (dE_ESC - dE_dither) / (dE_best - dE_start) of a '
                'seeking tuning from every poor start'),
    Setting(name='poor_gap_min', kind=float, default=0.1, low=0.0, low_open=True,
            doc='least gap (dE_best - dE_start) / abs(dE_best) of a poor start'),
    Setting(name='start_load_floor', kind=float, default=1.0, low=0.0,
            doc='least load factor at a scored start (below it the start is a descent)'),
    Setting(name='limit_share_max', kind=float, default=0.05, low=0.0, high=1.0,
            doc='largest share of a seeking climb\'s states with C_L on a limit'),
    Setting(name='dither_swing_max', kind=float, default=0.75, low=0.0, low_open=True,
            doc='largest C_L swing a2 / sqrt(omega) of a seeking tuning\'s dither (0.75: half '
                'the paper\'s C_L range 0-1.5)'),
    Setting(name='sign_test', kind=bool, default=True,
            doc='require the in-phase part of J the ESC demodulates to have the sign of '
                'd delta_E / d C_L0 from every poor start (right_sign; false: always passed)'),
    Setting(name='share_floor', kind=float, default=0.25,
            doc='least feedback share (dE_ESC - dE_dither) / abs(dE_dither) of a Fig. 2 '
                'target met by the ESC (reported beside the closures, not a criterion)'),
)}
"""The floors of a seeking ESC (docs/seeking.md: the defaults and why)."""


@dataclass(frozen=True, kw_only=True)
class Floors:
    """What a tuning must pass to count as seeking (FLOOR_SETTINGS)."""

    adaptation_floor: float = FLOOR_SETTINGS['adaptation_floor'].field()
    closure_floor: float = FLOOR_SETTINGS['closure_floor'].field()
    feedback_closure_floor: float = FLOOR_SETTINGS['feedback_closure_floor'].field()
    poor_gap_min: float = FLOOR_SETTINGS['poor_gap_min'].field()
    start_load_floor: float = FLOOR_SETTINGS['start_load_floor'].field()
    limit_share_max: float = FLOOR_SETTINGS['limit_share_max'].field()
    dither_swing_max: float = FLOOR_SETTINGS['dither_swing_max'].field()
    sign_test: bool = FLOOR_SETTINGS['sign_test'].field()
    share_floor: float = FLOOR_SETTINGS['share_floor'].field()

    def __post_init__(self) -> None:
        check_mapping(FLOOR_SETTINGS, dataclasses.asdict(self))


DEFAULT_FLOORS = Floors()


@dataclass(frozen=True, kw_only=True)
class StartFigures:
    """A tuning's figures on climbs from each start: arrays broadcasting to (..., starts), the
    last axis the starts (``best_J`` and ``dither_swing`` broadcast to (...)).

    Gains in J; ``complete`` whether the ESC climb reached its top; ``limit_share`` the share
    of its states with C_L on a limit; ``J_in_phase`` the in-phase part of its J against its
    dither (units of J); ``start_load`` the load factor at the start; ``gradient_sign`` the
    sign of d delta_E / d C_L0 there (+1, -1, or 0 where undetermined)."""

    esc_J: np.ndarray
    dither_J: np.ndarray
    constant_J: np.ndarray
    complete: np.ndarray
    limit_share: np.ndarray
    J_in_phase: np.ndarray
    start_load: np.ndarray
    gradient_sign: np.ndarray
    best_J: np.ndarray
    dither_swing: np.ndarray

    def scored(self, floors: Floors = DEFAULT_FLOORS) -> np.ndarray:
        """Starts that are climbs: load factor at the start at least the floor."""
        return np.asarray(self.start_load) >= floors.start_load_floor

    def gap_J(self) -> np.ndarray:
        """dE_best - dE_start per start (J)."""
        return np.asarray(self.best_J)[..., None] - self.constant_J

    def poor(self, floors: Floors = DEFAULT_FLOORS) -> np.ndarray:
        """Scored starts with a gap of at least ``poor_gap_min`` of |dE_best|."""
        best = np.abs(np.asarray(self.best_J))[..., None]
        return self.scored(floors) & (self.gap_J() >= floors.poor_gap_min * best)

    def closure(self) -> np.ndarray:
        """(dE_ESC - dE_start) / (dE_best - dE_start) per start (NaN where the gap is 0)."""
        return _over_gap(self.esc_J - self.constant_J, self.gap_J())

    def feedback_closure(self) -> np.ndarray:
        """(dE_ESC - dE_dither) / (dE_best - dE_start) per start (NaN where the gap is 0)."""
        return _over_gap(self.esc_J - self.dither_J, self.gap_J())

    def ratio(self, floors: Floors = DEFAULT_FLOORS) -> np.ndarray:
        """Worst over best ESC gain across the scored starts (-inf when none gains)."""
        scored = np.broadcast_to(self.scored(floors), np.shape(self.esc_J))
        worst = np.where(scored, self.esc_J, np.inf).min(axis=-1)
        best = np.where(scored, self.esc_J, -np.inf).max(axis=-1)
        with np.errstate(divide='ignore', invalid='ignore'):
            return np.where(best > 0.0, worst / np.where(best > 0.0, best, 1.0), -np.inf)

    def worst_closure(self, floors: Floors = DEFAULT_FLOORS) -> np.ndarray:
        """The least gap closure over the poor starts (NaN where none is poor)."""
        return _worst(self.closure(), self.poor(floors))

    def worst_feedback_closure(self, floors: Floors = DEFAULT_FLOORS) -> np.ndarray:
        """The least feedback closure over the poor starts (NaN where none is poor)."""
        return _worst(self.feedback_closure(), self.poor(floors))

    def sign_agrees(self) -> np.ndarray:
        """Per start: the demodulated J has the gradient's sign (True where it has none)."""
        sign = np.asarray(self.gradient_sign)
        return (sign == 0) | (np.sign(self.J_in_phase) == sign)


def _over_gap(numerator: np.ndarray, gap: np.ndarray) -> np.ndarray:
    with np.errstate(divide='ignore', invalid='ignore'):
        return np.where(gap != 0.0, numerator / np.where(gap != 0.0, gap, 1.0), np.nan)


def _worst(values: np.ndarray, where: np.ndarray) -> np.ndarray:
    where = np.broadcast_to(where, np.shape(values))
    worst = np.where(where, values, np.inf).min(axis=-1)
    return np.where(where.any(axis=-1), worst, np.nan)


def judge(figures: StartFigures, floors: Floors = DEFAULT_FLOORS) -> dict[str, np.ndarray]:
    """Each criterion of CRITERIA per tuning and climb (boolean arrays of shape (...)); all
    False where no start is poor."""
    shape = np.broadcast_shapes(*(np.shape(getattr(figures, f.name)) for f in
                                  dataclasses.fields(figures) if f.name not in
                                  ('best_J', 'dither_swing')))
    scored = np.broadcast_to(figures.scored(floors), shape)
    poor = np.broadcast_to(figures.poor(floors), shape)

    def everywhere(ok: np.ndarray, where: np.ndarray) -> np.ndarray:
        return np.where(where, np.broadcast_to(ok, shape), True).all(axis=-1)
    with np.errstate(invalid='ignore'):
        checks = {
            'completes': everywhere(figures.complete, scored),
            'adapts': figures.ratio(floors) >= floors.adaptation_floor,
            'closes': everywhere(figures.closure() >= floors.closure_floor, poor),
            'feedback_closes': everywhere(
                figures.feedback_closure() >= floors.feedback_closure_floor, poor),
            'right_sign': (everywhere(figures.sign_agrees(), poor) if floors.sign_test
                           else np.ones(shape[:-1], dtype=bool)),
            'off_limits': everywhere(figures.limit_share <= floors.limit_share_max, scored),
            'perturbs': np.broadcast_to(figures.dither_swing <= floors.dither_swing_max,
                                        shape[:-1]),
        }
    any_poor = poor.any(axis=-1)
    return {name: np.asarray(ok & any_poor) for name, ok in checks.items()}


def seeks(checks: dict[str, np.ndarray]) -> np.ndarray:
    """Passes every criterion of ``checks`` (``judge``'s)."""
    return np.logical_and.reduce([checks[name] for name in CRITERIA])
