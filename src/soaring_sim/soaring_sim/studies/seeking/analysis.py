"""After the grid has flown: the bias probe, the answers, the dither's view of the climb, the
featured climb from every start, the optimum, the CSV and the figures; printed, and returned
as the report ``soaring seeking`` writes to seeking.json."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from soaring_sim.core.adaptation import Adaptation, adaptation
from soaring_sim.core.seeking_criteria import Floors
from soaring_sim.studies.seeking import answers as ans
from soaring_sim.studies.seeking import output
from soaring_sim.studies.seeking.response import climb_gradient, dither_response
from soaring_sim.studies.seeking.study import (
    OBJECTIVES,
    Study,
    bias_probe,
    candidates,
    measures,
    robust_score,
)

REFERENCE_PHASE_DEG = 0.0
"""The phase of the single-climb figures (the response, the optimum): the default's."""


def analyse(study: Study, floors: Floors, *, out: Path, optimum: bool = True,
            figures: bool = True,
            progress: Callable[[str, int, int], None] = lambda stage, n, total: None
            ) -> dict[str, Any]:
    """Probe, answer, print and write (``out``: the CSV and, with ``figures``, the PNGs)."""
    report: dict[str, Any] = {
        'floors': dataclasses.asdict(floors), 'overrides': study.overrides,
        'phases_deg': list(study.phases),
        'axes': {n: list(a.values) for n, a in study.axes.items()},
        'limits': {n: a.limit_reason for n, a in study.axes.items()},
        'widenings': study.widenings, 'answers': {}}
    final, answers = {}, {}
    for objective in OBJECTIVES:
        first = measures(study, objective, floors)
        rows = set(candidates(first).tolist())
        score = robust_score(first, study.featured)
        if np.isfinite(score).any():
            rows.add(int(np.argmax(score)))
        total = 2 * len(rows) * len(study.phases) * len(study.climbs) * len(study.starts)
        probe = bias_probe(study, objective, np.array(sorted(rows), dtype=np.int64), floors,
                           progress=_counter(f'bias probe (J_{objective})', total, progress))
        final[objective] = measures(study, objective, floors,
                                    bias_ok=probe.for_all(len(study.tunings), len(study.climbs)))
        answers[objective] = ans.answer(study, objective, final[objective], probe, floors)
    print(output.phase_table(answers))
    for objective, a in answers.items():
        for line in output.answer_lines(a):
            print(line)
        if optimum and a.nearest_miss is not None:
            config = ans.with_phase(ans.featured_config(objective, a.nearest_miss.gains,
                                                        **study.overrides), REFERENCE_PHASE_DEG)
            gap = a.optimum = ans.optimum_gap(config)
            print(f'  the Fig. 2g optimum at the t_f of the nearest miss (phase '
                  f'{REFERENCE_PHASE_DEG:g} deg), {gap["t_f_s"]:.3f} s: '
                  + '; '.join(f'{r} {gap[r]["delta_E_opt_J"]:.1f} J, {gap[r]["gap_J"]:+.1f} J '
                              f'more than the ESC ({gap[r]["gap_pct"]:+.0f}% of its '
                              f'{gap["delta_E_ESC_J"]:.1f} J; {gap[r]["status"]})'
                              for r in ('fixed-tf', 'caption')))
        report['answers'][objective] = dataclasses.asdict(a)
    report['phase_table'] = ans.seeking_table(answers)
    constant_error = ans.constant_fig2_error(study)
    print(f'Fig. 2 targets with C_L held at C_L0 (no ESC): worst error {constant_error:.2f} '
          f'({"met" if constant_error <= 1.0 else "MISSED"}; <= 1 meets every target)')
    report['constant_fig2_worst_error'] = constant_error
    for line in output.gradient_lines(study):
        print(line)
    report['floor_evidence'] = output.floor_evidence(study, final)
    for line in output.evidence_lines(report['floor_evidence']):
        print(line)
    report['climb_figures'] = {
        'climbs': study.climbs, 'starts': study.starts,
        'best_constant_CL': study.figures.best_CL.tolist(),
        'best_constant_J': study.figures.best_J.tolist(),
        'gradients_J': study.figures.gradients_J.tolist(),
        'start_load': study.figures.start_load.tolist(),
        'J_range': {o: v.tolist() for o, v in study.figures.J_range.items()}}
    featured = ans.with_phase(ans.featured_config('edot', {}, **study.overrides),
                              REFERENCE_PHASE_DEG)
    responses = dither_response(featured, study.axes['omega_radps'].values)
    gradient = climb_gradient(featured)
    for line in output.response_lines(responses):
        print(line)
    report['response'] = [r.row() for r in responses]
    report['climb_gradient'] = dataclasses.asdict(gradient)
    groups = adaptation_curves(answers, study.overrides)
    report['adaptation'] = {f'{label} ({where})': c.rows() for where, group in groups.items()
                            for label, c in group.items()}
    for where, group in groups.items():
        for label, curve in group.items():
            print(output.curve_line(f'{label} ({where})', curve, floors))
    output.write_csv(study, out / 'seeking_tunings.csv', final)
    report['figures'] = []
    if figures:
        from soaring_sim.studies.seeking import plot
        report['figures'] = plot.draw_all(study, final, answers, responses, gradient, groups,
                                          floors, out)
    report['climbs_flown'] = study.climbs_flown
    return report


def _counter(stage: str, total: int, progress: Callable[[str, int, int], None]
             ) -> Callable[[int], None]:
    """A ``progress(n)`` that adds ``n`` climbs to ``stage``'s count out of ``total``."""
    done = [0]

    def tick(n: int) -> None:
        done[0] += n
        progress(stage, done[0], total)
    return tick


def adaptation_curves(answers: dict[str, ans.ObjectiveAnswer], overrides: dict[str, Any]
                      ) -> dict[str, dict[str, Adaptation]]:
    """The featured climb from every C_L0, grouped by the WAN state it starts from (title ->
    label -> Adaptation): each ESC regime from its own state with both objectives (phase 0),
    and each objective's nearest miss from the Fig. 2 state at phase 0 and at its worst."""
    from soaring_sim.core.paper_reading import DEFAULT_REGIME, ESC_REGIMES, fig2_config, fig2_state

    def title(regime: str) -> str:
        state = fig2_state('WAN', regime)
        return (f'WAN state of {regime}: VW_ref {state["VW_ref_mps"]:g} m/s, z0 '
                f'{state["z0_m"]:g} m, V0 {state["V0_mps"]:g} m/s')
    planned: dict[str, dict[str, Any]] = {}
    for regime in ESC_REGIMES:
        for objective in OBJECTIVES:
            planned.setdefault(title(regime), {})[f'{regime}, {output.J_NAME[objective]}'] = \
                fig2_config('WAN', objective, 10.0, regime=regime, **overrides)
    for objective, a in answers.items():
        if a.nearest_miss is None:
            continue
        miss = a.nearest_miss
        config = ans.featured_config(objective, miss.gains, **overrides)
        for phase in dict.fromkeys((REFERENCE_PHASE_DEG, miss.worst_phase())):
            label = (f'nearest miss {output.J_NAME[objective]} ({ans.gains_text(miss.gains)}), '
                     f'phase {phase:g} deg')
            planned[title(DEFAULT_REGIME)][label] = ans.with_phase(config, phase)
    flat = [c for group in planned.values() for c in group.values()]
    flown = iter(adaptation(flat))
    return {t: {label: next(flown) for label in group} for t, group in planned.items()}
