"""The seeking study's answers, phase by phase: how many tunings seek at each dither phase and
at every one, which criteria bind, the tunings nearest to seeking, how much they gain, whether
they meet Fig. 2, and how far they are from the optimum.

A tuning seeks on a climb when it passes every criterion of core.seeking_criteria at every
dither phase of the study, and again with J offset by its range (study.bias_probe). The answers
are read on the featured climb (WAN, phi = 10 deg), per objective, and over all the Fig. 2
climbs.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from esc_controller.averaging import dither_amplitude
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import fig2_config
from soaring_sim.core.seeking_criteria import CRITERIA, Floors
from soaring_sim.studies.fig2.study import PAPER_DELTA_E_J
from soaring_sim.studies.seeking.grid import GAIN_AXES
from soaring_sim.studies.seeking.study import (
    FEATURED,
    OBJECTIVES,
    BiasProbe,
    Measures,
    Study,
    best_index,
    constant_rows,
    criteria_funnel,
    fig2_rows,
    robust_score,
    worst_fig2_error,
)
from soaring_sim.vehicles import fly_climb

FIG2_STATE_END = 'completes at the Fig. 2 state'
"""Beside the criteria: the climb from its own Fig. 2 state must reach its top."""
FAILURES = (*CRITERIA, FIG2_STATE_END)


def tuning_dict(values: Sequence[float]) -> dict[str, float]:
    return {name: float(v) for name, v in zip(GAIN_AXES, values, strict=True)}


def gains_text(gains: dict[str, float]) -> str:
    return (f'omega {gains["omega_radps"]:.3g} rad/s, a1 {gains["a1"]:.3g}, '
            f'a2 {gains["a2"]:.3g}')


@dataclass(frozen=True, kw_only=True)
class Pick:
    """One tuning's figures on the featured climb at each phase of the study (tuples in the
    order of ``phases``), and over the Fig. 2 climbs."""

    gains: dict[str, float]
    dither_amplitude: float
    phases: tuple[float, ...]
    delta_E_J: tuple[float, ...]
    t_f_s: tuple[float, ...]
    complete: tuple[bool, ...]
    worst_closure: tuple[float, ...]
    worst_feedback_closure: tuple[float, ...]
    ratio: tuple[float, ...]
    share: tuple[float, ...]
    limit_share: tuple[float, ...]
    failed: tuple[tuple[str, ...], ...]
    """the criteria failed at each phase"""
    seeks_on: int
    """how many of the study's climbs it seeks on (every phase and the bias probe)"""
    climbs: int
    """how many climbs the study flew"""
    species_range_J: dict[str, tuple[float, float]]
    """delta_E at the Fig. 2 states over the roll angles and phases"""
    fig2_worst_error: tuple[float, ...]

    @property
    def phases_passed(self) -> int:
        return sum(not f for f in self.failed)

    def worst_phase(self) -> float:
        """The phase of its least gap closure."""
        values = [v if math.isfinite(v) else -math.inf for v in self.worst_closure]
        return self.phases[int(np.argmin(values))]

    def line(self) -> str:
        closures = [v for v in self.worst_closure if math.isfinite(v)]
        lowest = min(closures) if closures else math.nan
        fails = sorted({name for f in self.failed for name in f}, key=FAILURES.index)
        ranges = ', '.join(f'{s} {lo:.1f}-{hi:.1f} J' for s, (lo, hi) in
                           self.species_range_J.items())
        return (f'{gains_text(self.gains)} (dither swing {self.dither_amplitude:.2f}): '
                f'featured delta_E {min(self.delta_E_J):.1f}-{max(self.delta_E_J):.1f} J over '
                f'the phases; least gap closure {lowest:+.2f} (at {self.worst_phase():g} deg); '
                f'passes every criterion at {self.phases_passed} of {len(self.phases)} phases'
                + (f' (fails {", ".join(fails)})' if fails else '')
                + f'; seeks on {self.seeks_on} of {self.climbs} climbs; Fig. 2 states: {ranges}; '
                  f'Fig. 2 worst error {min(self.fig2_worst_error):.2f}-'
                  f'{max(self.fig2_worst_error):.2f} over the phases')


def pick_of(study: Study, tuning: int, m: Measures) -> Pick:
    """The figures of one tuning."""
    f = study.featured
    ranges: dict[str, tuple[float, float]] = {}
    for c, (species, _) in enumerate(study.climbs):
        lo, hi = ranges.get(species, (math.inf, -math.inf))
        gains = m.delta_E_J[tuning, :, c]
        ranges[species] = (min(lo, float(gains.min())), max(hi, float(gains.max())))
    omega, _, a2 = study.tunings[tuning]

    def per_phase(values: np.ndarray) -> tuple[float, ...]:
        return tuple(float(v) for v in values[tuning, :, f])
    failed = tuple(tuple(name for name in CRITERIA if not m.checks[name][tuning, p, f])
                   + (() if m.complete[tuning, p, f] else (FIG2_STATE_END,))
                   for p in range(len(study.phases)))
    return Pick(gains=tuning_dict(study.tunings[tuning]),
                dither_amplitude=float(dither_amplitude(omega, a2)), phases=study.phases,
                delta_E_J=per_phase(m.delta_E_J), t_f_s=per_phase(m.t_f_s),
                complete=tuple(bool(v) for v in m.complete[tuning, :, f]),
                worst_closure=per_phase(m.worst_closure),
                worst_feedback_closure=per_phase(m.worst_feedback_closure),
                ratio=per_phase(m.ratio), share=per_phase(m.share),
                limit_share=per_phase(m.limit_share), failed=failed,
                seeks_on=int(m.seeks[tuning].sum()), climbs=len(study.climbs),
                species_range_J=ranges,
                fig2_worst_error=tuple(worst_fig2_error(fig2_rows(study, tuning, p))
                                       for p in range(len(study.phases))))


@dataclass(kw_only=True)
class ObjectiveAnswer:
    """The answers for one objective."""

    objective: str
    tunings: int
    phases: tuple[float, ...]
    seeking_per_phase: dict[str, int]
    """tunings passing every criterion on the featured climb, per phase (deg as text)"""
    everywhere_per_phase: dict[str, int]
    """... on every Fig. 2 climb at that phase"""
    seeking_every_phase: int
    """on the featured climb at every phase (before the bias probe)"""
    seeking: int
    """... and with the bias probe: the phase-robust answer"""
    seeking_everywhere: int
    """on every Fig. 2 climb, at every phase and with the bias probe"""
    funnel: dict[str, dict[str, int]]
    """per criterion on the featured climb: tunings passing it at every phase and at some
    phase, and passing every other criterion at every phase (at some phase) without it"""
    nearest_miss: Pick | None
    """the largest least gap closure over the phases among tunings that complete and perturb"""
    best_seeking: Pick | None
    """the seeker with the most energy at its worst phase"""
    best_worst_phase: Pick
    """the most energy at its worst phase of any tuning that completes at every phase"""
    best_per_phase: dict[str, dict[str, Any]]
    """per phase, the tuning with the most energy on the featured climb at that phase"""
    closest_fig2: Pick | None
    """the seeker closest to the Fig. 2 targets"""
    most_robust_closure: dict[str, Any] = field(default_factory=dict)
    """the largest least gap closure over the phases of any tuning that completes at every
    phase: its value, gains and dither swing (a tuning that does not lose from any phase)"""
    probe: dict[str, Any] = field(default_factory=dict)
    optimum: dict[str, Any] = field(default_factory=dict)


def answer(study: Study, objective: str, m: Measures, probe: BiasProbe,
           floors: Floors) -> ObjectiveAnswer:
    """The answers for ``objective`` from its measures (with the bias probe applied)."""
    f = study.featured
    phases = {f'{p:g}': i for i, p in enumerate(study.phases)}
    gain = np.where(m.complete[:, :, f], m.delta_E_J[:, :, f], -np.inf)
    worst_gain = gain.min(axis=1)
    finite = np.isfinite(worst_gain)
    seeking = m.seeks[:, f]
    best_seek = best_index(worst_gain, seeking & finite)
    miss = best_index(robust_score(m, f), np.isfinite(robust_score(m, f)))
    seekers = np.flatnonzero(seeking & finite)
    errors = {int(i): max(worst_fig2_error(fig2_rows(study, int(i), p))
                          for p in range(len(study.phases))) for i in seekers}
    closest = min(errors, key=errors.__getitem__) if errors else None
    best_per_phase = {}
    for label, p in phases.items():
        i = best_index(gain[:, p], np.isfinite(gain[:, p]))
        if i is not None:
            best_per_phase[label] = {'gains': tuning_dict(study.tunings[i]),
                                     'delta_E_J': float(gain[i, p]),
                                     'seeks_at_this_phase': bool(m.seeks_at_phase[i, p, f])}
    answer_ = ObjectiveAnswer(
        objective=objective, tunings=len(study.tunings), phases=study.phases,
        seeking_per_phase={label: int(m.seeks_at_phase[:, p, f].sum())
                           for label, p in phases.items()},
        everywhere_per_phase={label: int(m.seeks_at_phase[:, p, :].all(axis=1).sum())
                              for label, p in phases.items()},
        seeking_every_phase=int(m.seeks_at_phase[:, :, f].all(axis=1).sum()),
        seeking=int(seeking.sum()), seeking_everywhere=int(m.seeks.all(axis=1).sum()),
        funnel=criteria_funnel(m, f),
        nearest_miss=None if miss is None else pick_of(study, miss, m),
        best_seeking=None if best_seek is None else pick_of(study, best_seek, m),
        best_worst_phase=pick_of(study, int(best_index(worst_gain, finite) or 0), m),
        best_per_phase=best_per_phase,
        closest_fig2=None if closest is None else pick_of(study, closest, m))
    least = np.nanmin(np.where(np.isnan(m.worst_closure[:, :, f]), -np.inf,
                               m.worst_closure[:, :, f]), axis=1)
    robust = best_index(least, np.isfinite(least) & m.complete[:, :, f].all(axis=1))
    if robust is not None:
        answer_.most_robust_closure = {
            'least_closure': float(least[robust]), 'gains': tuning_dict(study.tunings[robust]),
            'dither_swing': float(dither_amplitude(study.tunings[robust, 0],
                                                   study.tunings[robust, 2]))}
    if miss is not None and miss in probe.rows:
        at = int(np.flatnonzero(probe.rows == miss)[0])
        answer_.probe = {'tuning': tuning_dict(study.tunings[miss]),
                         **{sign: {'offset_J_units': float(probe.offsets[sign][f]),
                                   'seeks': bool(probe.seeks[sign][at, f]),
                                   'least_closure_per_phase': [
                                       float(v) for v in probe.worst_closure[sign][at, :, f]]}
                            for sign in probe.seeks}}
    return answer_


def seeking_table(answers: dict[str, ObjectiveAnswer]) -> list[dict[str, Any]]:
    """The eight-phase table: per phase, per objective, tunings that seek on the featured
    climb and on every Fig. 2 climb; then at every phase, and with the bias probe."""
    first = next(iter(answers.values()))
    rows = []
    for label in first.seeking_per_phase:
        row: dict[str, Any] = {'dither phase': f'{label} deg'}
        for objective, a in answers.items():
            J = 'J_edot' if objective == 'edot' else 'J_Wdot'
            row[f'{J}, featured climb'] = f'{a.seeking_per_phase[label]:,} of {a.tunings:,}'
            row[f'{J}, all 15 climbs'] = f'{a.everywhere_per_phase[label]:,}'
        rows.append(row)
    for title, featured, everywhere in (
            ('every phase', lambda a: a.seeking_every_phase, None),
            ('every phase, and J offset by its range', lambda a: a.seeking,
             lambda a: a.seeking_everywhere)):
        row = {'dither phase': title}
        for objective, a in answers.items():
            J = 'J_edot' if objective == 'edot' else 'J_Wdot'
            row[f'{J}, featured climb'] = f'{featured(a):,} of {a.tunings:,}'
            row[f'{J}, all 15 climbs'] = f'{everywhere(a):,}' if everywhere else '-'
        rows.append(row)
    return rows


def constant_fig2_error(study: Study) -> float:
    """The Fig. 2 worst error of C_L held at each state's C_L0 (no ESC)."""
    return worst_fig2_error(constant_rows(study))


def optimum_gap(config: ClimbConfig) -> dict[str, Any]:
    """The featured climb under ``config``'s tuning against the Fig. 2g optimum at its t_f:
    t_f fixed at the ESC's (``fixed-tf``) and t_f free below it (``caption``); the optimum's
    excess over the ESC in J and as a share of the ESC's gain."""
    from soaring_sim.optimal.climb_ocp import solve_climb

    esc = fly_climb(config)
    E = esc.column('E')
    gain, t_f = float(E[-1] - E[0]), float(esc.t_s[-1])
    out: dict[str, Any] = {'t_f_s': t_f, 'delta_E_ESC_J': gain,
                           'dither_phase_deg': config.dither_phase_deg}
    for reading in ('fixed-tf', 'caption'):
        optimum = solve_climb(config, t_f, esc=esc, reading=reading)
        out[reading] = {'delta_E_opt_J': float(optimum.delta_E_J),
                        'gap_J': float(optimum.delta_E_J) - gain,
                        'gap_pct': 100.0 * (float(optimum.delta_E_J) - gain) / abs(gain),
                        'status': optimum.solution.status}
    return out


def featured_config(objective: str, gains: dict[str, float], **overrides: Any) -> ClimbConfig:
    """The featured climb with ``objective`` and ``gains``."""
    species, phi = FEATURED
    return fig2_config(species, objective, phi, **(gains | overrides))


def paper_ranges() -> str:
    return ', '.join(f'{s} {lo:g}-{hi:g} J' for s, (lo, hi) in PAPER_DELTA_E_J.items())


def with_phase(config: ClimbConfig, phase_deg: float) -> ClimbConfig:
    return dataclasses.replace(config, dither_phase_deg=float(phase_deg))


__all__ = ['OBJECTIVES', 'ObjectiveAnswer', 'Pick', 'answer', 'constant_fig2_error',
           'featured_config', 'optimum_gap', 'paper_ranges', 'seeking_table', 'with_phase']
