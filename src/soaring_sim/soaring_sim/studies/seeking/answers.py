"""The seeking study's answers: is there a tuning that seeks, how much it gains, whether it meets
Fig. 2, how far it is from the optimum, and what its feedback works through.

A tuning seeks on a climb when it adapts (worst over best ESC gain across C_L0 0.5-1.5 at the
adaptation floor) and its feedback adds energy from the poor start (feedback share from
C_L0 = 0.5 at the share floor): ``ablation.Floors``. The answers are read on the featured climb
(WAN, phi = 10 deg), per objective, and over all the Fig. 2 climbs.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from esc_controller.averaging import dither_amplitude
from soaring_sim.core.ablation import Floors
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import fig2_config
from soaring_sim.studies.fig2.study import PAPER_DELTA_E_J
from soaring_sim.studies.seeking.grid import GAIN_AXES
from soaring_sim.studies.seeking.study import (
    FEATURED,
    OBJECTIVES,
    Measures,
    Study,
    best_index,
    constant_rows,
    fig2_rows,
    measures,
    worst_fig2_error,
)
from soaring_sim.vehicles import fly_climb

PROBE_BIAS = 0.25
"""The constant (units of J) added to the measurement by the level probe."""
PROBE_PHASES_DEG = (0.0, 90.0, 180.0, 270.0)


def tuning_dict(values: Sequence[float]) -> dict[str, float]:
    return {name: float(v) for name, v in zip(GAIN_AXES, values, strict=True)}


@dataclass(frozen=True, kw_only=True)
class Pick:
    """One tuning's figures on the featured climb and over the Fig. 2 climbs."""

    gains: dict[str, float]
    delta_E_J: float
    t_f_s: float
    ratio: float
    poor_share: float
    share: float
    gain_over_constant_J: float
    dither_amplitude: float
    seeks_on: int
    """how many Fig. 2 climbs it seeks on"""
    species_range_J: dict[str, tuple[float, float]]
    fig2_worst_error: float

    def line(self) -> str:
        g = self.gains
        ranges = ', '.join(f'{s} {lo:.1f}-{hi:.1f} J' for s, (lo, hi) in
                           self.species_range_J.items())
        return (f'omega {g["omega_radps"]:.3g} rad/s, a1 {g["a1"]:.3g}, a2 {g["a2"]:.3g} '
                f'(dither swing {self.dither_amplitude:.2f}): featured delta_E '
                f'{self.delta_E_J:.1f} J, t_f {self.t_f_s:.2f} s, adaptation ratio '
                f'{self.ratio:.2f}, share from C_L0 0.5 {self.poor_share:+.0%}, share at the '
                f'Fig. 2 state {self.share:+.0%}, over constant C_L '
                f'{self.gain_over_constant_J:+.1f} J; seeks on {self.seeks_on} of 15 climbs; '
                f'Fig. 2 states: {ranges}; Fig. 2 worst error {self.fig2_worst_error:.2f}')


def pick_of(study: Study, objective: str, tuning: int, m: Measures) -> Pick:
    """The figures of one tuning for ``objective``."""
    f = study.featured
    ranges: dict[str, tuple[float, float]] = {}
    for c, (species, _) in enumerate(study.climbs):
        lo, hi = ranges.get(species, (math.inf, -math.inf))
        gain = float(m.delta_E_J[tuning, c])
        ranges[species] = (min(lo, gain), max(hi, gain))
    omega, _, a2 = study.tunings[tuning]
    return Pick(gains=tuning_dict(study.tunings[tuning]), delta_E_J=float(m.delta_E_J[tuning, f]),
                t_f_s=float(m.t_f_s[tuning, f]), ratio=float(m.ratio[tuning, f]),
                poor_share=float(m.poor_share[tuning, f]), share=float(m.share[tuning, f]),
                gain_over_constant_J=float(m.gain_over_constant_J[tuning, f]),
                dither_amplitude=float(dither_amplitude(omega, a2)),
                seeks_on=int(m.seeks[tuning].sum()), species_range_J=ranges,
                fig2_worst_error=worst_fig2_error(fig2_rows(study, tuning)))


@dataclass(kw_only=True)
class ObjectiveAnswer:
    """Item 2's answers for one objective."""

    objective: str
    tunings: int
    seeking_featured: int
    seeking_everywhere: int
    floored_featured: int
    """tunings that pass both floors on the featured climb whatever their dither's swing"""
    best_seeking: Pick | None
    best_floored: Pick | None
    """the most energy among those passing both floors whatever their dither's swing"""
    best: Pick
    best_seeking_fig2: Pick | None
    """the seeking tuning closest to the Fig. 2 targets"""
    optimum: dict[str, Any] = field(default_factory=dict)
    probes: dict[str, Any] = field(default_factory=dict)


def answer(study: Study, objective: str, floors: Floors) -> ObjectiveAnswer:
    """How many tunings seek, the best of them and the best of all, on the featured climb."""
    m = measures(study, objective, floors)
    f = study.featured
    gain = np.where(m.complete[:, f], m.delta_E_J[:, f], -np.inf)
    seeking = m.seeks[:, f] & np.isfinite(gain)
    floored = m.floored[:, f] & np.isfinite(gain)
    best_seek = best_index(gain, seeking)
    best_floor = best_index(gain, floored)
    best_all = best_index(gain, np.isfinite(gain))
    errors = {int(i): worst_fig2_error(fig2_rows(study, int(i))) for i in np.flatnonzero(seeking)}
    closest = min(errors, key=errors.__getitem__) if errors else None
    return ObjectiveAnswer(
        objective=objective, tunings=len(study.tunings), seeking_featured=int(seeking.sum()),
        seeking_everywhere=int(m.seeks.all(axis=1).sum()),
        floored_featured=int(floored.sum()),
        best_seeking=None if best_seek is None else pick_of(study, objective, best_seek, m),
        best_floored=None if best_floor is None else pick_of(study, objective, best_floor, m),
        best=pick_of(study, objective, int(best_all), m),
        best_seeking_fig2=None if closest is None else pick_of(study, objective, closest, m))


def constant_fig2_error(study: Study) -> float:
    """The Fig. 2 worst error of C_L held at each state's C_L0 (no ESC)."""
    return worst_fig2_error(constant_rows(study))


def optimum_gap(config: ClimbConfig) -> dict[str, Any]:
    """The featured climb under ``config``'s tuning against the Fig. 2g optimum at its t_f:
    t_f fixed at the ESC's (``fixed-tf``) and t_f free below it (``caption``)."""
    from soaring_sim.optimal.climb_ocp import solve_climb

    esc = fly_climb(config)
    E = esc.column('E')
    gain, t_f = float(E[-1] - E[0]), float(esc.t_s[-1])
    out: dict[str, Any] = {'t_f_s': t_f, 'delta_E_ESC_J': gain}
    for reading in ('fixed-tf', 'caption'):
        optimum = solve_climb(config, t_f, esc=esc, reading=reading)
        out[reading] = {'delta_E_opt_J': float(optimum.delta_E_J),
                        'gap_J': float(optimum.delta_E_J) - gain,
                        'gap_pct': 100.0 * (float(optimum.delta_E_J) - gain) / abs(gain),
                        'status': optimum.solution.status}
    return out


def probes(config: ClimbConfig, *, poor_CL0: float = 0.5) -> dict[str, Any]:
    """What the feedback works through, from the poor start and at the Fig. 2 state: delta_E
    with a constant ``PROBE_BIAS`` added to and taken from the measurement (the averaged law
    ignores it; the level term does not) and with the dither started at each phase of
    ``PROBE_PHASES_DEG`` (the averaged law ignores it too)."""
    def gain(c: ClimbConfig) -> float:
        E = fly_climb(c).column('E')
        return float(E[-1] - E[0])
    out: dict[str, Any] = {}
    for label, CL0 in (('poor_start', poor_CL0), ('fig2_state', config.CL0)):
        start = dataclasses.replace(config, CL0=CL0)
        out[label] = {
            'bias': {f'{b:+g}': gain(dataclasses.replace(start, bias=b))
                     for b in (-PROBE_BIAS, 0.0, PROBE_BIAS)},
            'phase_deg': {f'{p:g}': gain(dataclasses.replace(start, dither_phase_deg=p))
                          for p in PROBE_PHASES_DEG}}
    return out


def featured_config(objective: str, gains: dict[str, float], **overrides: Any) -> ClimbConfig:
    """The featured climb with ``objective`` and ``gains``."""
    species, phi = FEATURED
    return fig2_config(species, objective, phi, **(gains | overrides))


def paper_ranges() -> str:
    return ', '.join(f'{s} {lo:g}-{hi:g} J' for s, (lo, hi) in PAPER_DELTA_E_J.items())


__all__ = ['OBJECTIVES', 'ObjectiveAnswer', 'Pick', 'answer', 'constant_fig2_error',
           'featured_config', 'optimum_gap', 'paper_ranges', 'probes']
