"""The seeking study: what the ESC's feedback does across its tunings, on the Fig. 2 climbs.

Every tuning (omega, a1, a2) of the grid (``grid``) flies every Fig. 2 climb (each species at
each of its roll angles, from its Fig. 2 grid state) with each objective, from every C_L0 of
``ablation.ADAPTATION_CL0``; the same dither without feedback (a1 = 0) and constant C_L fly
the same climbs and starts. From those energy gains, per tuning and climb: the gain at the Fig. 2
state, the feedback share there and from the poor start (C_L0 = 0.5), the gain over constant
C_L, and the adaptation ratio (worst over best ESC gain across the starts); a tuning seeks on a
climb when it passes both floors (``ablation.Floors``). The axes are widened where the best
tuning lies on an edge. Flown on the batch engine (``core.fly_many``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from esc_controller.averaging import dither_amplitude
from soaring_sim.core.ablation import ADAPTATION_CL0, DEFAULT_FLOORS, Floors
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import fly_many
from soaring_sim.core.paper_reading import FIG2_PHI_DEG, fig2_config, fig2_state
from soaring_sim.studies.fig2.study import SPECIES, fig2_errors
from soaring_sim.studies.seeking.grid import GAIN_AXES, Axis, as_array, new_tunings, tunings_of

OBJECTIVES = ('edot', 'wdot')
FEATURED = ('WAN', 10.0)
"""The paper's featured climb: WAN at phi = 10 deg (Fig. 2a, 2g)."""
CHUNK_CLIMBS = 12_000
MAX_WIDENINGS = 8
Progress = Callable[[int], None]


def fig2_climbs(species: Sequence[str] = SPECIES,
                phi_deg: Sequence[float] = FIG2_PHI_DEG) -> list[tuple[str, float]]:
    """The Fig. 2 climbs as (species, roll angle in deg), the featured one included."""
    return [(s, float(p)) for s in species for p in phi_deg]


@dataclass(kw_only=True)
class Flown:
    """Per tuning (rows of ``tunings``), climb and start: energy gain (J), duration (s),
    whether the climb ended at its top, and its peak load factor."""

    delta_E_J: np.ndarray
    t_f_s: np.ndarray
    complete: np.ndarray
    n_max: np.ndarray

    @classmethod
    def empty(cls, climbs: int, starts: int) -> Flown:
        shape = (0, climbs, starts)
        return cls(delta_E_J=np.zeros(shape), t_f_s=np.zeros(shape),
                   complete=np.zeros(shape, dtype=bool), n_max=np.zeros(shape))

    def extended(self, other: Flown) -> Flown:
        return Flown(**{f.name: np.concatenate([getattr(self, f.name), getattr(other, f.name)])
                        for f in dataclasses.fields(self)})


def fly_tunings(tunings: np.ndarray, bases: Sequence[ClimbConfig], starts: Sequence[float], *,
                engine: str = 'compiled', progress: Progress = lambda n: None) -> Flown:
    """Every tuning (rows omega, a1, a2) on every base config from every C_L0 of ``starts``;
    arrays (tunings, bases, starts)."""
    plan = [dataclasses.replace(base, omega_radps=float(g[0]), a1=float(g[1]), a2=float(g[2]),
                                CL0=float(c0))
            for g in tunings for base in bases for c0 in starts]
    parts = []
    for i in range(0, len(plan), CHUNK_CLIMBS):
        parts.append(fly_many(plan[i:i + CHUNK_CLIMBS], engine=engine))
        progress(len(parts[-1]))
    shape = (len(tunings), len(bases), len(starts))

    def column(get: Callable[[Any], np.ndarray]) -> np.ndarray:
        return (np.concatenate([get(p) for p in parts]) if parts else np.zeros(0)).reshape(shape)
    return Flown(delta_E_J=column(lambda p: p.delta_E_J), t_f_s=column(lambda p: p.t_f_s),
                 complete=column(lambda p: np.array(p.end_reasons) == 'climb_end'),
                 n_max=column(lambda p: p.n_max))


@dataclass(kw_only=True)
class Study:
    """What the grid flew. ``esc[objective]`` rows follow ``tunings``; ``dither`` rows follow
    ``dither_keys`` ((omega, a2): the dither alone does not depend on a1 or the objective);
    ``constant`` is C_L held (one row)."""

    axes: dict[str, Axis]
    climbs: list[tuple[str, float]]
    starts: tuple[float, ...]
    tunings: np.ndarray
    esc: dict[str, Flown]
    dither_keys: list[tuple[float, float]]
    dither: Flown
    constant: Flown
    widenings: list[str] = field(default_factory=list)
    """What was widened, in order, and why a widening stopped."""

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
        starts: Sequence[float] = ADAPTATION_CL0, floors: Floors = DEFAULT_FLOORS,
        engine: str = 'compiled', widen: bool = True, overrides: dict[str, Any] | None = None,
        progress: Callable[[str, int, int], None] = lambda stage, n, total: None) -> Study:
    """Fly the grid of ``axes`` (then widen it where its best tunings lie on an edge)."""
    climbs = list(climbs or fig2_climbs())
    starts = tuple(float(c) for c in starts)
    overrides = overrides or {}
    per_tuning = len(climbs) * len(starts)
    constant = fly_tunings(np.array([[1.0, 0.0, 0.0]]), bases_of('edot', climbs, **overrides),
                           starts, engine=engine)
    study = Study(axes=dict(axes), climbs=climbs, starts=starts, tunings=as_array([]),
                  esc={o: Flown.empty(len(climbs), len(starts)) for o in OBJECTIVES},
                  dither_keys=[], dither=Flown.empty(len(climbs), len(starts)),
                  constant=constant)
    _fly_more(study, tunings_of(axes), engine, overrides, progress, per_tuning, 'grid')
    for _ in range(MAX_WIDENINGS if widen else 0):
        grown = _widen(study, floors)
        if not grown:
            break
        fresh = new_tunings(study.axes, [tuple(t) for t in study.tunings])
        _fly_more(study, fresh, engine, overrides, progress, per_tuning, 'widening')
    return study


def _fly_more(study: Study, tunings: list[tuple[float, float, float]], engine: str,
              overrides: dict[str, Any], progress: Callable[[str, int, int], None],
              per_tuning: int, stage: str) -> None:
    """Fly ``tunings`` (and the dithers they need) and add them to ``study``."""
    known = {_key(k) for k in study.dither_keys}
    dithers = sorted({(t[0], t[2]) for t in tunings if _key((t[0], t[2])) not in known})
    total = per_tuning * (len(dithers) + len(OBJECTIVES) * len(tunings))
    done = [0]

    def tick(n: int) -> None:
        done[0] += n
        progress(stage, done[0], total)
    if dithers:
        flown = fly_tunings(np.array([[w, 0.0, a2] for w, a2 in dithers]),
                            bases_of('edot', study.climbs, **overrides), study.starts,
                            engine=engine, progress=tick)
        study.dither = study.dither.extended(flown)
        study.dither_keys += dithers
    rows = as_array(tunings)
    for objective in OBJECTIVES:
        flown = fly_tunings(rows, bases_of(objective, study.climbs, **overrides), study.starts,
                            engine=engine, progress=tick)
        study.esc[objective] = study.esc[objective].extended(flown)
    study.tunings = np.concatenate([study.tunings, rows])


@dataclass(frozen=True, kw_only=True)
class Measures:
    """Per tuning and climb, for one objective (arrays (tunings, climbs))."""

    delta_E_J: np.ndarray
    """at the Fig. 2 state"""
    t_f_s: np.ndarray
    complete: np.ndarray
    n_max: np.ndarray
    share: np.ndarray
    """feedback share at the Fig. 2 state"""
    poor_share: np.ndarray
    """feedback share from the lowest C_L0"""
    gain_over_constant_J: np.ndarray
    ratio: np.ndarray
    """worst over best ESC gain across the starts (-inf when none gains)"""
    dither_J: np.ndarray
    constant_J: np.ndarray
    floored: np.ndarray
    """passes both floors (whatever its dither's swing)"""
    seeks: np.ndarray
    """passes both floors with a dither that is a perturbation (ablation.Floors)"""


def measures(study: Study, objective: str, floors: Floors = DEFAULT_FLOORS) -> Measures:
    """The study's per-tuning, per-climb figures for ``objective``."""
    esc = study.esc[objective]
    cols = np.arange(len(study.climbs))
    k = study.fig2_start()
    dither = study.dither.delta_E_J[study.dither_rows()]
    E = esc.delta_E_J
    best = E.max(axis=2)
    with np.errstate(divide='ignore', invalid='ignore'):
        ratio = np.where(best > 0.0, E.min(axis=2) / best, -np.inf)
        share = _share(E[:, cols, k], dither[:, cols, k])
        poor = _share(E[:, :, int(np.argmin(study.starts))],
                      dither[:, :, int(np.argmin(study.starts))])
    constant = study.constant.delta_E_J[0, cols, k]
    swing = dither_amplitude(study.tunings[:, 0], study.tunings[:, 2])[:, None]
    floored = (ratio >= floors.adaptation_floor) & (poor >= floors.share_floor)
    seeks = floored & (swing <= floors.dither_swing_max)
    return Measures(delta_E_J=E[:, cols, k], t_f_s=esc.t_f_s[:, cols, k],
                    complete=esc.complete[:, cols, k], n_max=esc.n_max[:, cols, k],
                    share=share, poor_share=poor,
                    gain_over_constant_J=E[:, cols, k] - constant[None, :], ratio=ratio,
                    dither_J=dither[:, cols, k], constant_J=np.broadcast_to(constant, E.shape[:2]),
                    floored=floored, seeks=seeks)


def _share(esc_J: np.ndarray, dither_J: np.ndarray) -> np.ndarray:
    """ablation.feedback_share over arrays (NaN where the dither alone gains exactly 0)."""
    return np.where(dither_J != 0.0, (esc_J - dither_J) / np.abs(dither_J), np.nan)


def fig2_rows(study: Study, tuning: int) -> list[dict[str, Any]]:
    """The Fig. 2 rows (the columns ``fig2_errors`` reads) of one tuning, both objectives, at
    the Fig. 2 states."""
    k = study.fig2_start()
    rows = []
    for objective in OBJECTIVES:
        esc = study.esc[objective]
        for c, (species, phi) in enumerate(study.climbs):
            rows.append({'species': species, 'objective': objective, 'phi_deg': phi,
                         't_f_s': float(esc.t_f_s[tuning, c, k[c]]),
                         'delta_E_J': float(esc.delta_E_J[tuning, c, k[c]]),
                         'n_max': float(esc.n_max[tuning, c, k[c]]),
                         'end_reason': ('climb_end' if esc.complete[tuning, c, k[c]]
                                        else 'other')})
    return rows


def constant_rows(study: Study) -> list[dict[str, Any]]:
    """The Fig. 2 rows of constant C_L (the same for both objectives: there is no ESC)."""
    k = study.fig2_start()
    flown = study.constant
    return [{'species': s, 'objective': o, 'phi_deg': phi,
             't_f_s': float(flown.t_f_s[0, c, k[c]]),
             'delta_E_J': float(flown.delta_E_J[0, c, k[c]]),
             'n_max': float(flown.n_max[0, c, k[c]]),
             'end_reason': 'climb_end' if flown.complete[0, c, k[c]] else 'other'}
            for o in OBJECTIVES for c, (s, phi) in enumerate(study.climbs)]


def worst_fig2_error(rows: list[dict[str, Any]]) -> float:
    """The largest Fig. 2 target error over its tolerance (<= 1: every target met)."""
    return max(fig2_errors(rows))


def best_index(values: np.ndarray, mask: np.ndarray) -> int | None:
    """Index of the largest of ``values`` where ``mask`` holds, or None."""
    if not mask.any():
        return None
    return int(np.flatnonzero(mask)[np.argmax(values[mask])])


def _widen(study: Study, floors: Floors) -> bool:
    """Widen each axis on which a best tuning (featured climb: the best seeking one and the
    best of all, per objective) lies on an edge; False when nothing was widened."""
    f = study.featured
    grown = False
    for objective in OBJECTIVES:
        m = measures(study, objective, floors)
        gain = np.where(m.complete[:, f], m.delta_E_J[:, f], -np.inf)
        for label, mask in (('best seeking', m.seeks[:, f]), ('best', np.isfinite(gain))):
            i = best_index(gain, mask)
            if i is None:
                continue
            for a, name in enumerate(GAIN_AXES):
                axis = study.axes[name]
                side = axis.edge_of(float(study.tunings[i, a]))
                if side is None:
                    continue
                wider = axis.widened(side)
                where = (f'J_{objective} {label} tuning at {name} = '
                         f'{study.tunings[i, a]:g}, the {side} edge')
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
