"""What ``soaring seeking`` prints and writes: the answers' lines, the per-tuning CSV."""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from esc_controller.averaging import dither_amplitude
from soaring_common.tables import markdown_table
from soaring_sim.core.adaptation import GRADIENT_STEPS
from soaring_sim.core.seeking_criteria import CRITERIA
from soaring_sim.studies.seeking.answers import ObjectiveAnswer, gains_text, seeking_table
from soaring_sim.studies.seeking.study import OBJECTIVES, Measures, Study

J_NAME = {'edot': 'J_edot', 'wdot': 'J_Wdot'}
CSV_COLUMNS = ('objective', 'phase_deg', 'omega_radps', 'a1', 'a2', 'dither_swing', 'periods',
               'delta_E_J', 't_f_s', 'complete', 'n_max', 'limit_share', 'J_in_phase',
               'delta_E_dither_J', 'delta_E_constant_J', 'feedback_share',
               'gain_over_constant_J', 'adaptation_ratio', 'worst_closure',
               'worst_feedback_closure', *CRITERIA, 'seeks_at_phase', 'seeks',
               'seeks_on_climbs')
"""One row per objective, dither phase and tuning, on the featured climb (its Fig. 2 state
unless named otherwise): ``seeks_at_phase`` passes every criterion at that phase and completes
from the Fig. 2 state; ``seeks`` (the same in each of a tuning's rows) at every phase and with
the bias probe: the study's answer; ``seeks_on_climbs`` how many Fig. 2 climbs it seeks on."""


def answer_lines(a: ObjectiveAnswer) -> list[str]:
    """The answers for one objective, as printed."""
    J = J_NAME[a.objective]
    per_phase = ', '.join(f'{p} deg {n}' for p, n in a.seeking_per_phase.items())
    lines = [f'{J}: tunings that pass every criterion on the featured climb, by dither phase: '
             f'{per_phase}; at every phase {a.seeking_every_phase} of {a.tunings:,}; and with J '
             f'offset by its range {a.seeking} (the phase-robust answer); on every Fig. 2 climb '
             f'{a.seeking_everywhere}']
    alone = ', '.join(f'{name} {a.funnel[name]["every_phase"]:,} / '
                      f'{a.funnel[name]["some_phase"]:,}' for name in CRITERIA)
    without = ', '.join(f'{name} {a.funnel[name]["without_it_every_phase"]:,} / '
                        f'{a.funnel[name]["without_it_some_phase"]:,}' for name in CRITERIA)
    lines.append(f'  each criterion passed at every phase / at some phase, featured climb: '
                 f'{alone}')
    lines.append(f'  seeking without one criterion, at every phase / at some phase: {without}')
    if a.best_seeking is not None:
        lines.append(f'  most energy at its worst phase of a seeking tuning: '
                     f'{a.best_seeking.line()}')
    if a.closest_fig2 is not None:
        met = max(a.closest_fig2.fig2_worst_error) <= 1.0
        lines.append(f'  closest seeking tuning to Fig. 2: {a.closest_fig2.line()} -> Fig. 2 '
                     f'targets {"met" if met else "MISSED"} at every phase')
    if a.nearest_miss is not None:
        miss = a.nearest_miss
        closures = ', '.join(f'{p:g} {c:+.2f}' for p, c in zip(miss.phases, miss.worst_closure,
                                                               strict=True))
        lines.append(f'  nearest to seeking (the largest least gap closure over the phases): '
                     f'{miss.line()}; least gap closure by phase (deg): {closures}')
        for sign, probe in a.probe.items():
            if sign == 'tuning':
                continue
            worst = min(probe['least_closure_per_phase'], default=math.nan)
            lines.append(f'    with J offset by {probe["offset_J_units"]:+.3g}: '
                         f'{"seeks" if probe["seeks"] else "does not seek"}, least gap '
                         f'closure over the phases {worst:+.2f}')
    if a.most_robust_closure:
        r = a.most_robust_closure
        lines.append(f'  the largest least gap closure over the phases of any tuning: '
                     f'{r["least_closure"]:+.3f} ({gains_text(r["gains"])}, dither swing '
                     f'{r["dither_swing"]:.3g})')
    lines.append(f'  most energy at its worst phase of any tuning: {a.best_worst_phase.line()}')
    best = '; '.join(f'{p} deg {gains_text(b["gains"])} {b["delta_E_J"]:.1f} J'
                     + (' (seeks there)' if b['seeks_at_this_phase'] else '')
                     for p, b in a.best_per_phase.items())
    lines.append(f'  most energy at each phase: {best}')
    return lines


def phase_table(answers: dict[str, ObjectiveAnswer]) -> str:
    """The eight-phase table as Markdown."""
    rows = seeking_table(answers)
    return markdown_table(rows, tuple(rows[0]))


def gradient_lines(study: Study) -> list[str]:
    """d delta_E / d C_L0 of constant C_L on the featured climb at each start and step."""
    f = study.featured
    g = study.figures.gradients_J[f]
    lines = [f'the gradient that matters, d delta_E / d C_L0 of constant C_L on the featured '
             f'climb (J per unit C_L; best constant C_L {study.figures.best_CL[f]:.3f}: '
             f'{study.figures.best_J[f]:.1f} J), by finite-difference step:']
    for s, c0 in enumerate(study.starts):
        steps = ', '.join(f'+-{h:g}: {g[s, i]:+.1f}' for i, h in enumerate(GRADIENT_STEPS))
        lines.append(f'  C_L0 {c0:g} (load factor {study.figures.start_load[f, s]:.2f}): {steps}')
    return lines


def write_csv(study: Study, path: Path, measures: dict[str, Measures]) -> None:
    """CSV_COLUMNS for every objective, phase and tuning."""
    f = study.featured
    swing = dither_amplitude(study.tunings[:, 0], study.tunings[:, 2])
    with path.open('w', newline='') as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_COLUMNS)
        for objective in OBJECTIVES:
            m = measures[objective]
            on_climbs = m.seeks.sum(axis=1)
            for p, phase in enumerate(study.phases):
                for i, (omega, a1, a2) in enumerate(study.tunings):
                    writer.writerow([
                        objective, f'{phase:g}', f'{omega:.6g}', f'{a1:.6g}', f'{a2:.6g}',
                        f'{swing[i]:.4g}', f'{omega * m.t_f_s[i, p, f] / (2 * math.pi):.3g}',
                        f'{m.delta_E_J[i, p, f]:.5g}', f'{m.t_f_s[i, p, f]:.5g}',
                        int(m.complete[i, p, f]), f'{m.n_max[i, p, f]:.4g}',
                        f'{m.limit_share[i, p, f]:.4g}', f'{m.J_in_phase[i, p, f]:.4g}',
                        f'{m.dither_J[i, p, f]:.5g}', f'{m.constant_J[i, p, f]:.5g}',
                        f'{m.share[i, p, f]:.4g}', f'{m.gain_over_constant_J[i, p, f]:.5g}',
                        f'{m.ratio[i, p, f]:.4g}', f'{m.worst_closure[i, p, f]:.4g}',
                        f'{m.worst_feedback_closure[i, p, f]:.4g}',
                        *(int(m.checks[name][i, p, f]) for name in CRITERIA),
                        int(m.seeks_at_phase[i, p, f]), int(m.seeks[i, f]),
                        int(on_climbs[i])])


def count_seeking_in_csv(path: Path, objective: str) -> int:
    """How many tunings the CSV at ``path`` says seek with ``objective`` (the printed count)."""
    with path.open(newline='') as handle:
        return len({(r['omega_radps'], r['a1'], r['a2']) for r in csv.DictReader(handle)
                    if r['objective'] == objective and r['seeks'] == '1'})


def axes_line(study_axes: dict[str, Any], phases: Sequence[float], climbs: int,
              starts: int) -> str:
    """What the grid is, from its own axes."""
    count = int(np.prod([len(a.values) for a in study_axes.values()]))
    axes = ', '.join(f'{n} {a.values[0]:g}-{a.values[-1]:.3g} x{len(a.values)}'
                     for n, a in study_axes.items())
    return (f'{count:,} tunings ({axes}) x {len(phases)} dither phases '
            f'({", ".join(f"{p:g}" for p in phases)} deg) x {climbs} Fig. 2 climbs x {starts} '
            f'C_L0 x {len(OBJECTIVES)} objectives, with the dither alone and constant C_L')


def response_lines(responses: Sequence[Any]) -> list[str]:
    """J's response to a small C_L swing per omega (response.dither_response's)."""
    lines = ['J\'s response to a 0.02 C_L swing on the featured climb at dither phase 0 (per '
             'unit C_L; in phase I, quadrature Q):',
             '  omega   periods  J_edot I    Q   phase | J_Wdot I    Q   phase']
    for r in responses:
        (ei, eq), (wi, wq) = r.parts['edot'], r.parts['wdot']
        lines.append(f'  {r.omega_radps:6.3g} {r.periods:7.2f} {ei:+8.3f} {eq:+6.3f} '
                     f'{r.phase_deg("edot"):+6.0f} | {wi:+8.3f} {wq:+6.3f} '
                     f'{r.phase_deg("wdot"):+6.0f}')
    return lines


def curve_line(label: str, curve: Any, floors: Any) -> str:
    """One adaptation curve: its gains from each start, ratio, closures and failed criteria."""
    fails = curve.failed(floors)
    return (f'{label}: delta_E from C_L0 ' + ', '.join(f'{c:g}' for c in curve.CL0) + ': '
            + ' / '.join(f'{e:.1f}' for e in curve.esc_J) + f' J; ratio {curve.ratio(floors):.2f}'
            f', least gap closure {curve.worst_closure(floors):+.2f}, least feedback closure '
            f'{curve.worst_feedback_closure(floors):+.2f}; '
            + (f'fails {", ".join(fails)}' if fails else 'passes every criterion')
            + ' at this phase')


NEGLIGIBLE_A1 = 0.004
"""A feedback too weak to matter: a1 at most this (under 1% of the dither's weight)."""


def floor_evidence(study: Study, measures: dict[str, Measures]) -> dict[str, Any]:
    """The figures behind the floors' defaults (docs/seeking.md), on the featured climb: each
    start's load factor and gap, the feedback closures of negligible feedbacks (how far a
    closure moves when the feedback cannot matter), and the share of states on a C_L limit of
    the tunings whose dither perturbs."""
    f = study.featured
    fig = study.figures
    constant = study.constant.delta_E_J[0, 0, f]
    out: dict[str, Any] = {'starts': [
        {'CL0': c, 'start_load': float(fig.start_load[f, s]),
         'gap_J': float(fig.best_J[f] - constant[s]),
         'gap_share': float((fig.best_J[f] - constant[s]) / abs(fig.best_J[f]))}
        for s, c in enumerate(study.starts)]}
    weak = study.tunings[:, 1] <= NEGLIGIBLE_A1
    for objective, m in measures.items():
        closures = np.abs(m.worst_feedback_closure[weak, :, f])
        closures = closures[np.isfinite(closures)]
        perturbing = m.checks['perturbs'][:, :, f] & m.complete[:, :, f]
        limits = m.limit_share[:, :, f][perturbing]
        out[objective] = {
            'negligible_feedback_closure_p99': float(np.percentile(closures, 99))
            if len(closures) else None,
            'negligible_feedback_closure_max': float(closures.max()) if len(closures) else None,
            'limit_share_median': float(np.median(limits)) if len(limits) else None,
            'limit_share_p90': float(np.percentile(limits, 90)) if len(limits) else None}
    return out


def evidence_lines(evidence: dict[str, Any]) -> list[str]:
    """``floor_evidence`` as printed."""
    starts = ', '.join(f'{s["CL0"]:g}: load factor {s["start_load"]:.2f}, gap {s["gap_J"]:.1f} J '
                       f'({s["gap_share"]:.0%})' for s in evidence['starts'])
    lines = [f'the floors\' evidence, featured climb: starts {starts}']
    for objective in OBJECTIVES:
        e = {k: 'n/a' if v is None else f'{v:.3f}' for k, v in evidence[objective].items()}
        lines.append(f'  {J_NAME[objective]}: feedback closure of negligible feedbacks (a1 <= '
                     f'{NEGLIGIBLE_A1:g}) 99th percentile {e["negligible_feedback_closure_p99"]}, '
                     f'largest {e["negligible_feedback_closure_max"]}; share of states on a C_L '
                     f'limit of tunings whose dither perturbs: median {e["limit_share_median"]}, '
                     f'90th percentile {e["limit_share_p90"]}')
    return lines
