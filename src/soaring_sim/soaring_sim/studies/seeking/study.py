"""The seeking study: what the ESC's feedback does across its tunings and dither phases, on the
Fig. 2 climbs.

Every tuning (omega, a1, a2) of the grid (``grid``) flies every Fig. 2 climb (each species at
each of its roll angles, from its Fig. 2 grid state) with each objective, at every dither phase
of ``phases``, from every C_L0 of ``adaptation.ADAPTATION_CL0``; the same dither without
feedback (a1 = 0) flies the same climbs, phases and starts, and constant C_L the climbs and
starts. Beside them, per climb: its best constant C_L, the gradient d delta_E / d C_L0 at each
start (three steps), the load factor at each start, and the range of each objective's J along
the climb. The criteria of core.seeking_criteria judge each tuning, climb and phase; a tuning
seeks on a climb only when it passes at every phase, and again with a constant of the size of
J's range added to J and taken from it (``bias_probe``: flown for those candidates only). The
axes are widened where a best tuning lies on an edge. Flown on a batch engine (``fly_grid``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from esc_controller.averaging import dither_amplitude
from soaring_sim.core.adaptation import (
    ADAPTATION_CL0,
    best_constant,
    constant_gradients,
    gradient_sign,
    held_at,
    start_load_factor,
)
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import Outcomes, fly_grid, fly_many
from soaring_sim.core.loop import fly_point_mass
from soaring_sim.core.paper_reading import FIG2_PHI_DEG, fig2_config, fig2_state
from soaring_sim.core.seeking_criteria import (
    CRITERIA,
    DEFAULT_FLOORS,
    Floors,
    StartFigures,
    judge,
    seeks,
)
from soaring_sim.studies.fig2.study import SPECIES, fig2_errors
from soaring_sim.studies.seeking.grid import GAIN_AXES, Axis, as_array, new_tunings, tunings_of
from wind_sensor.measurement import SOURCE_QUANTITY

OBJECTIVES = ('edot', 'wdot')
FEATURED = ('WAN', 10.0)
"""The paper's featured climb: WAN at phi = 10 deg (Fig. 2a, 2g)."""
PHASES_DEG = tuple(float(p) for p in range(0, 360, 45))
"""The dither phases every tuning flies (the paper gives none)."""
BIAS_SCALE = 1.0
"""The bias probe adds and takes J's range along the climb times this."""
CHUNK_CLIMBS = 24_000
MAX_WIDENINGS = 8
ENGINE = 'vector'
FLOWN_FIELDS = ('delta_E_J', 't_f_s', 'complete', 'n_max', 'limit_share', 'J_in_phase')


def fig2_climbs(species: Sequence[str] = SPECIES,
                phi_deg: Sequence[float] = FIG2_PHI_DEG) -> list[tuple[str, float]]:
    """The Fig. 2 climbs as (species, roll angle in deg), the featured one included."""
    return [(s, float(p)) for s in species for p in phi_deg]


@dataclass(kw_only=True)
class Flown:
    """Per tuning (rows), dither phase, climb and start: energy gain (J), duration (s),
    whether the climb ended at its top, its peak load factor, its share of states with C_L on a
    limit and the in-phase part of its J against its dither (units of J)."""

    delta_E_J: np.ndarray
    t_f_s: np.ndarray
    complete: np.ndarray
    n_max: np.ndarray
    limit_share: np.ndarray
    J_in_phase: np.ndarray

    @classmethod
    def empty(cls, phases: int, climbs: int, starts: int) -> Flown:
        shape = (0, phases, climbs, starts)
        return cls(**{name: np.zeros(shape, dtype=bool if name == 'complete' else float)
                      for name in FLOWN_FIELDS})

    @classmethod
    def of(cls, outcomes: Outcomes, shape: tuple[int, ...]) -> Flown:
        """``outcomes`` reshaped to ``shape``."""
        return cls(**{name: getattr(outcomes, name).reshape(shape) for name in FLOWN_FIELDS})

    def extended(self, other: Flown) -> Flown:
        return Flown(**{name: np.concatenate([getattr(self, name), getattr(other, name)])
                        for name in FLOWN_FIELDS})


def fly_tunings(tunings: np.ndarray, phases: Sequence[float], bases: Sequence[ClimbConfig],
                starts: Sequence[float], *, engine: str = ENGINE,
                progress: Callable[[int], None] = lambda n: None) -> Flown:
    """Every tuning (rows omega, a1, a2) at every phase on every base config from every C_L0
    of ``starts``; arrays (tunings, phases, bases, starts)."""
    tunings = np.asarray(tunings, dtype=np.float64).reshape(-1, 3)
    grid = np.meshgrid(np.arange(len(tunings)), np.asarray(phases, dtype=np.float64),
                       np.asarray(starts, dtype=np.float64), indexing='ij')
    index, phase, start = (g.ravel() for g in grid)
    axes = {'omega_radps': tunings[index, 0], 'a1': tunings[index, 1],
            'a2': tunings[index, 2], 'dither_phase_deg': phase, 'CL0': start}
    per_base = []
    for base in bases:
        parts = []
        for first in range(0, len(index), CHUNK_CLIMBS):
            chunk = {name: values[first:first + CHUNK_CLIMBS] for name, values in axes.items()}
            parts.append(fly_grid(base, chunk, engine=engine))
            progress(len(chunk['CL0']))
        per_base.append(_joined(parts))
    shape = (len(tunings), len(phases), len(starts))
    flown = [Flown.of(p, shape) for p in per_base]
    return Flown(**{name: np.stack([getattr(f, name) for f in flown], axis=2)
                    if flown else np.zeros((*shape[:2], 0, shape[2]))
                    for name in FLOWN_FIELDS})


def _joined(parts: Sequence[Outcomes]) -> Outcomes:
    fields = {f.name for f in dataclasses.fields(Outcomes)} - {'end_reasons'}
    return Outcomes(**{name: np.concatenate([getattr(p, name) for p in parts])
                       for name in fields},
                    end_reasons=tuple(r for p in parts for r in p.end_reasons))


@dataclass(frozen=True, kw_only=True)
class ClimbFigures:
    """What the study knows of each climb (arrays over climbs, then starts): its best constant
    C_L and that gain (J), d delta_E / d C_L0 at each start and step (J per unit C_L), the load
    factor at each start, and each objective's J range along the climb at its Fig. 2 state with
    C_L held (units of J)."""

    best_CL: np.ndarray
    best_J: np.ndarray
    gradients_J: np.ndarray
    start_load: np.ndarray
    J_range: dict[str, np.ndarray]


def climb_figures(climbs: Sequence[tuple[str, float]], starts: Sequence[float],
                  overrides: dict[str, Any], engine: str) -> ClimbFigures:
    """The ClimbFigures of ``climbs`` (constant C_L on the batch ``engine``)."""
    bases = bases_of('edot', climbs, **overrides)
    fly = _flyer(engine)
    best_CL, best_J = best_constant(bases, fly=fly)
    ranges: dict[str, list[float]] = {o: [] for o in OBJECTIVES}
    for base in bases:
        held = fly_point_mass(held_at(base, base.CL0))
        for objective in OBJECTIVES:
            J = held.column(SOURCE_QUANTITY[objective])
            ranges[objective].append(float(np.max(J) - np.min(J)))
    return ClimbFigures(
        best_CL=best_CL, best_J=best_J,
        gradients_J=constant_gradients(bases, starts, fly=fly),
        start_load=np.array([[start_load_factor(dataclasses.replace(b, CL0=c)) for c in starts]
                             for b in bases]),
        J_range={o: np.array(v) for o, v in ranges.items()})


def _flyer(engine: str) -> Callable[[Sequence[ClimbConfig]], Outcomes]:
    return lambda configs: fly_many(configs, engine=engine)


@dataclass(kw_only=True)
class Study:
    """What the grid flew. ``esc[objective]`` rows follow ``tunings``; ``dither`` rows follow
    ``dither_keys`` ((omega, a2): the dither alone does not depend on a1 or the objective);
    ``constant`` is C_L held (one row, one phase); axis 1 of each is ``phases``."""

    axes: dict[str, Axis]
    climbs: list[tuple[str, float]]
    starts: tuple[float, ...]
    phases: tuple[float, ...]
    tunings: np.ndarray
    esc: dict[str, Flown]
    dither_keys: list[tuple[float, float]]
    dither: Flown
    constant: Flown
    figures: ClimbFigures
    overrides: dict[str, Any] = field(default_factory=dict)
    engine: str = ENGINE
    widenings: list[str] = field(default_factory=list)
    """What was widened, in order, and why a widening stopped."""
    climbs_flown: int = 0
    """Every climb flown for the study so far (the count the command prints)."""

    @property
    def featured(self) -> int:
        """Index of the featured climb in ``climbs``."""
        return self.climbs.index(FEATURED)

    def fig2_start(self) -> np.ndarray:
        """Per climb, the index in ``starts`` of its Fig. 2 state's C_L0."""
        return np.array([self.starts.index(fig2_state(s).get('CL0', ClimbConfig().CL0))
                         for s, _ in self.climbs])

    def dither_rows(self) -> np.ndarray:
        """Per tuning, the row of ``dither`` with its (omega, a2)."""
        index = {_key(k): i for i, k in enumerate(self.dither_keys)}
        return np.array([index[_key((g[0], g[2]))] for g in self.tunings], dtype=np.int64)


def _key(values: Sequence[float]) -> tuple[float, ...]:
    return tuple(round(math.log(v), 9) for v in values)


def bases_of(objective: str, climbs: Sequence[tuple[str, float]],
             **overrides: Any) -> list[ClimbConfig]:
    """The Fig. 2 config of each climb with ``objective`` (and ``overrides``)."""
    return [fig2_config(s, objective, phi, **overrides) for s, phi in climbs]


def run(axes: dict[str, Axis], *, climbs: Sequence[tuple[str, float]] | None = None,
        starts: Sequence[float] = ADAPTATION_CL0, phases: Sequence[float] = PHASES_DEG,
        floors: Floors = DEFAULT_FLOORS, engine: str = ENGINE, widen: bool = True,
        overrides: dict[str, Any] | None = None,
        progress: Callable[[str, int, int], None] = lambda stage, n, total: None,
        tunings: np.ndarray | None = None) -> Study:
    """Fly the grid of ``axes`` at every phase (then widen it where its best tunings lie on an
    edge), or only ``tunings`` (rows omega, a1, a2) when given."""
    climbs = list(climbs or fig2_climbs())
    starts = tuple(float(c) for c in starts)
    phases = tuple(float(p) for p in phases)
    overrides = overrides or {}
    constant = fly_tunings(np.array([[1.0, 0.0, 0.0]]), (0.0,),
                           bases_of('edot', climbs, **overrides), starts, engine=engine)
    study = Study(axes=dict(axes), climbs=climbs, starts=starts, phases=phases,
                  tunings=as_array([]),
                  esc={o: Flown.empty(len(phases), len(climbs), len(starts)) for o in OBJECTIVES},
                  dither_keys=[], dither=Flown.empty(len(phases), len(climbs), len(starts)),
                  constant=constant, figures=climb_figures(climbs, starts, overrides, engine),
                  overrides=overrides, engine=engine, climbs_flown=constant.delta_E_J.size)
    _fly_more(study, tunings_of(axes) if tunings is None else
              [tuple(float(v) for v in t) for t in tunings], progress, 'grid')
    for round_ in range(1, 1 + (MAX_WIDENINGS if widen else 0)):
        if not _widen(study, floors):
            break
        _fly_more(study, new_tunings(study.axes, [tuple(t) for t in study.tunings]), progress,
                  f'widening {round_}')
    return study


def _fly_more(study: Study, tunings: list[tuple[float, float, float]],
              progress: Callable[[str, int, int], None], stage: str) -> None:
    """Fly ``tunings`` (and the dithers they need) and add them to ``study``."""
    known = {_key(k) for k in study.dither_keys}
    dithers = sorted({(t[0], t[2]) for t in tunings if _key((t[0], t[2])) not in known})
    per_tuning = len(study.phases) * len(study.climbs) * len(study.starts)
    total = per_tuning * (len(dithers) + len(OBJECTIVES) * len(tunings))
    done = [0]

    def tick(n: int) -> None:
        done[0] += n
        progress(stage, done[0], total)
    if dithers:
        flown = fly_tunings(np.array([[w, 0.0, a2] for w, a2 in dithers]), study.phases,
                            bases_of('edot', study.climbs, **study.overrides), study.starts,
                            engine=study.engine, progress=tick)
        study.dither = study.dither.extended(flown)
        study.dither_keys += dithers
    rows = as_array(tunings)
    for objective in OBJECTIVES:
        flown = fly_tunings(rows, study.phases,
                            bases_of(objective, study.climbs, **study.overrides), study.starts,
                            engine=study.engine, progress=tick)
        study.esc[objective] = study.esc[objective].extended(flown)
    study.tunings = np.concatenate([study.tunings, rows])
    study.climbs_flown += done[0]


def start_figures(study: Study, objective: str, *, esc: Flown | None = None,
                  rows: np.ndarray | None = None) -> StartFigures:
    """The figures of core.seeking_criteria for ``objective``, arrays (tunings, phases, climbs,
    starts): the study's own, or ``esc`` flown for the tunings ``rows`` of the study (the
    bias probe's flights)."""
    rows = np.arange(len(study.tunings)) if rows is None else np.asarray(rows)
    esc = study.esc[objective] if esc is None else esc
    if esc is study.esc[objective]:
        esc = Flown(**{name: getattr(esc, name)[rows] for name in FLOWN_FIELDS})
    f = study.figures
    return StartFigures(
        esc_J=esc.delta_E_J, dither_J=study.dither.delta_E_J[study.dither_rows()[rows]],
        constant_J=study.constant.delta_E_J[0, 0], complete=esc.complete,
        limit_share=esc.limit_share, J_in_phase=esc.J_in_phase, start_load=f.start_load,
        gradient_sign=gradient_sign(f.gradients_J), best_J=f.best_J,
        dither_swing=dither_amplitude(study.tunings[rows, 0],
                                      study.tunings[rows, 2])[:, None, None])


@dataclass(frozen=True, kw_only=True)
class Measures:
    """Per tuning, phase and climb for one objective (arrays (tunings, phases, climbs)), at the
    Fig. 2 state unless named otherwise; ``seeks`` and ``seeks_on`` are per tuning and climb
    (tunings, climbs): at every phase (and with the bias probe, where it was flown)."""

    delta_E_J: np.ndarray
    t_f_s: np.ndarray
    complete: np.ndarray
    n_max: np.ndarray
    limit_share: np.ndarray
    J_in_phase: np.ndarray
    dither_J: np.ndarray
    constant_J: np.ndarray
    share: np.ndarray
    """feedback share at the Fig. 2 state"""
    gain_over_constant_J: np.ndarray
    ratio: np.ndarray
    worst_closure: np.ndarray
    """the least gap closure over the poor starts (NaN: none is poor)"""
    worst_feedback_closure: np.ndarray
    checks: dict[str, np.ndarray]
    """each criterion of seeking_criteria.CRITERIA"""
    seeks_at_phase: np.ndarray
    """every criterion, and the climb completes from its Fig. 2 state"""
    seeks: np.ndarray
    """(tunings, climbs): seeks at every phase, and with the bias probe"""


def measures(study: Study, objective: str, floors: Floors = DEFAULT_FLOORS,
             bias_ok: np.ndarray | None = None) -> Measures:
    """The study's per-tuning, per-phase, per-climb figures for ``objective``; ``bias_ok``
    (tunings, climbs) from ``bias_probe`` (every tuning passes it when not given)."""
    figures = start_figures(study, objective)
    esc = study.esc[objective]
    cols = np.arange(len(study.climbs))
    k = study.fig2_start()

    def at_state(values: np.ndarray) -> np.ndarray:
        return values[:, :, cols, k]
    checks = judge(figures, floors)
    complete = at_state(esc.complete)
    at_phase = seeks(checks) & complete
    robust = at_phase.all(axis=1)
    if bias_ok is not None:
        robust &= bias_ok
    E, dither = at_state(esc.delta_E_J), at_state(figures.dither_J)
    constant = study.constant.delta_E_J[0, 0][cols, k]
    with np.errstate(divide='ignore', invalid='ignore'):
        share = np.where(dither != 0.0, (E - dither) / np.abs(dither), np.nan)
    return Measures(
        delta_E_J=E, t_f_s=at_state(esc.t_f_s), complete=complete, n_max=at_state(esc.n_max),
        limit_share=at_state(esc.limit_share), J_in_phase=at_state(esc.J_in_phase),
        dither_J=dither, constant_J=np.broadcast_to(constant, E.shape), share=share,
        gain_over_constant_J=E - constant, ratio=figures.ratio(floors),
        worst_closure=figures.worst_closure(floors),
        worst_feedback_closure=figures.worst_feedback_closure(floors), checks=checks,
        seeks_at_phase=at_phase, seeks=robust)


def candidates(m: Measures) -> np.ndarray:
    """Tunings that seek at every phase on some climb (before the bias probe)."""
    return np.flatnonzero(m.seeks.any(axis=1))


@dataclass(frozen=True, kw_only=True)
class BiasProbe:
    """The bias probe of some tunings (``rows`` of the study) for one objective: per sign of
    the offset ('+', '-'), whether each still seeks at every phase on each climb (rows,
    climbs) and its least gap closure (rows, phases, climbs); ``ok`` both signs."""

    rows: np.ndarray
    offsets: dict[str, np.ndarray]
    """per sign, the offset added to J on each climb (units of J)"""
    seeks: dict[str, np.ndarray]
    worst_closure: dict[str, np.ndarray]

    @property
    def ok(self) -> np.ndarray:
        return np.logical_and.reduce(list(self.seeks.values()))

    def for_all(self, tunings: int, climbs: int) -> np.ndarray:
        """``ok`` for every tuning of the study (tunings, climbs): False where not probed."""
        out = np.zeros((tunings, climbs), dtype=bool)
        out[self.rows] = self.ok
        return out


def bias_probe(study: Study, objective: str, rows: np.ndarray,
               floors: Floors = DEFAULT_FLOORS, *,
               progress: Callable[[int], None] = lambda n: None) -> BiasProbe:
    """The tunings ``rows`` flown again at every phase on every climb with J offset by + and -
    BIAS_SCALE times the climb's J range, and judged as the study judges them."""
    rows = np.asarray(rows, dtype=np.int64)
    climbs = len(study.climbs)
    offsets, ok, worst = {}, {}, {}
    k = study.fig2_start()
    for label, sign in (('+', 1.0), ('-', -1.0)):
        offsets[label] = sign * BIAS_SCALE * study.figures.J_range[objective]
        if not len(rows):
            ok[label] = np.zeros((0, climbs), dtype=bool)
            worst[label] = np.zeros((0, len(study.phases), climbs))
            continue
        flown = [fly_tunings(study.tunings[rows], study.phases,
                             [dataclasses.replace(base, bias=float(offsets[label][c]))],
                             study.starts, engine=study.engine, progress=progress)
                 for c, base in enumerate(bases_of(objective, study.climbs,
                                                   **study.overrides))]
        esc = Flown(**{name: np.concatenate([getattr(f, name) for f in flown], axis=2)
                       for name in FLOWN_FIELDS})
        study.climbs_flown += esc.delta_E_J.size
        figures = start_figures(study, objective, esc=esc, rows=rows)
        complete = esc.complete[:, :, np.arange(climbs), k]
        ok[label] = (seeks(judge(figures, floors)) & complete).all(axis=1)
        worst[label] = figures.worst_closure(floors)
    return BiasProbe(rows=rows, offsets=offsets, seeks=ok, worst_closure=worst)


def criteria_funnel(m: Measures, climb: int) -> dict[str, dict[str, int]]:
    """Per criterion on ``climb``: how many tunings pass it at every phase and at some phase,
    and how many would pass every other criterion at every phase (and complete from the Fig. 2
    state) without it: what the answer owes to that one criterion."""
    complete = m.complete[:, :, climb]
    out: dict[str, dict[str, int]] = {}
    for name in CRITERIA:
        alone = m.checks[name][:, :, climb]
        others = np.logical_and.reduce([m.checks[n][:, :, climb] for n in CRITERIA
                                        if n != name]) & complete
        out[name] = {'every_phase': int(alone.all(axis=1).sum()),
                     'some_phase': int(alone.any(axis=1).sum()),
                     'without_it_every_phase': int(others.all(axis=1).sum()),
                     'without_it_some_phase': int(others.any(axis=1).sum())}
    return out


def fig2_rows(study: Study, tuning: int, phase: int) -> list[dict[str, Any]]:
    """The Fig. 2 rows (the columns ``fig2_errors`` reads) of one tuning at one phase, both
    objectives, at the Fig. 2 states."""
    k = study.fig2_start()
    rows = []
    for objective in OBJECTIVES:
        esc = study.esc[objective]
        for c, (species, phi) in enumerate(study.climbs):
            rows.append({'species': species, 'objective': objective, 'phi_deg': phi,
                         't_f_s': float(esc.t_f_s[tuning, phase, c, k[c]]),
                         'delta_E_J': float(esc.delta_E_J[tuning, phase, c, k[c]]),
                         'n_max': float(esc.n_max[tuning, phase, c, k[c]]),
                         'end_reason': ('climb_end' if esc.complete[tuning, phase, c, k[c]]
                                        else 'other')})
    return rows


def constant_rows(study: Study) -> list[dict[str, Any]]:
    """The Fig. 2 rows of constant C_L (the same for both objectives: there is no ESC)."""
    k = study.fig2_start()
    flown = study.constant
    return [{'species': s, 'objective': o, 'phi_deg': phi,
             't_f_s': float(flown.t_f_s[0, 0, c, k[c]]),
             'delta_E_J': float(flown.delta_E_J[0, 0, c, k[c]]),
             'n_max': float(flown.n_max[0, 0, c, k[c]]),
             'end_reason': 'climb_end' if flown.complete[0, 0, c, k[c]] else 'other'}
            for o in OBJECTIVES for c, (s, phi) in enumerate(study.climbs)]


def worst_fig2_error(rows: list[dict[str, Any]]) -> float:
    """The largest Fig. 2 target error over its tolerance (<= 1: every target met)."""
    return max(fig2_errors(rows))


def best_index(values: np.ndarray, mask: np.ndarray) -> int | None:
    """Index of the largest of ``values`` where ``mask`` holds, or None."""
    if not mask.any():
        return None
    return int(np.flatnonzero(mask)[np.argmax(values[mask])])


def robust_score(m: Measures, climb: int) -> np.ndarray:
    """Per tuning, its least gap closure over every phase and poor start on ``climb``, among
    the tunings nearest to seeking (-inf for the others): those that pass every criterion at
    some phase; where none does, those that close the gap at some phase; where none does,
    every tuning that completes with a dither that perturbs. The nearest miss has the
    largest."""
    worst = np.nanmin(np.where(np.isnan(m.worst_closure[:, :, climb]), -np.inf,
                               m.worst_closure[:, :, climb]), axis=1)
    valid = (m.checks['perturbs'][:, :, climb] & m.checks['completes'][:, :, climb]
             & m.complete[:, :, climb]).all(axis=1)
    for pool in (m.seeks_at_phase[:, :, climb].any(axis=1),
                 (m.checks['closes'][:, :, climb] & m.complete[:, :, climb]).any(axis=1),
                 valid):
        if pool.any():
            return np.where(pool, worst, -np.inf)
    return np.full(len(worst), -np.inf)


def _widen(study: Study, floors: Floors) -> bool:
    """Widen each axis on which a tuning that answers the study (featured climb, per
    objective: the seeker with the most energy at its worst phase, and the nearest miss) lies
    on an edge; False when nothing was widened. (The most energy of any tuning is not chased:
    at its worst phase it is a tuning that barely moves C_L, and its edge is the axis' end.)"""
    f = study.featured
    grown = False
    for objective in OBJECTIVES:
        m = measures(study, objective, floors)
        gain = np.where(m.complete[:, :, f] & m.seeks[:, None, f], m.delta_E_J[:, :, f],
                        -np.inf).min(axis=1)
        for label, values in (('most energy at its worst phase of a seeker', gain),
                              ('nearest miss', robust_score(m, f))):
            i = best_index(values, np.isfinite(values))
            if i is None:
                continue
            for a, name in enumerate(GAIN_AXES):
                axis = study.axes[name]
                side = axis.edge_of(float(study.tunings[i, a]))
                if side is None:
                    continue
                wider = axis.widened(side)
                where = (f'J_{objective} {label} at {name} = {study.tunings[i, a]:g}, the '
                         f'{side} edge')
                if wider is None:
                    note = f'{where}: not widened ({axis.limit_reason})'
                    if note not in study.widenings:
                        study.widenings.append(note)
                    continue
                study.axes[name] = wider
                new = wider.values[0] if side == 'low' else wider.values[-1]
                study.widenings.append(f'{where}: widened to {new:g}')
                grown = True
    return grown


__all__ = ['CRITERIA', 'FEATURED', 'OBJECTIVES', 'PHASES_DEG', 'Flown',
           'Measures', 'Study', 'bias_probe', 'candidates', 'criteria_funnel', 'measures',
           'robust_score', 'run']


def phase_robust_seekers(tunings: np.ndarray, *, objectives: Sequence[str],
                         climbs: Sequence[tuple[str, float]] = (FEATURED,),
                         floors: Floors = DEFAULT_FLOORS, phases: Sequence[float] = PHASES_DEG,
                         overrides: dict[str, Any] | None = None, engine: str = ENGINE,
                         progress: Callable[[str, int, int], None] = lambda s, n, t: None
                         ) -> np.ndarray:
    """Which tunings (rows omega, a1, a2) seek as the study judges it (every criterion at
    every phase, and with the bias probe) on every climb of ``climbs`` with every objective of
    ``objectives`` (``overrides`` set on each climb)."""
    axes = {name: Axis(name=name, values=(1.0,), ratio=2.0, lowest=1.0, highest=1.0,
                       limit_reason='') for name in GAIN_AXES}
    study = run(axes, climbs=list(climbs), phases=phases, floors=floors, engine=engine,
                widen=False, overrides=overrides, progress=progress, tunings=tunings)
    keep = np.ones(len(study.tunings), dtype=bool)
    for objective in objectives:
        first = measures(study, objective, floors)
        rows = candidates(first)
        probe = bias_probe(study, objective, rows, floors)
        final = measures(study, objective, floors,
                         bias_ok=probe.for_all(len(study.tunings), len(study.climbs)))
        keep &= final.seeks.all(axis=1)
    return keep
