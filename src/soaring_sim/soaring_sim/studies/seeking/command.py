"""``soaring seeking``: where does the ESC's feedback do the work? Wide log grids of omega, a1 and
a2 on the Fig. 2 climbs, each tuning flown with its feedback, with its dither alone and from every
C_L0; the answers, the dither's view of the climb, and the figures.

    soaring seeking --out runs/seeking          # the full grid (a few minutes on 2 cores)
    soaring seeking --quick --out runs/seek-q   # a coarse grid, a fast look
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import math
import sys
import time
from pathlib import Path
from typing import Any

from soaring_common import jsonio, progress
from soaring_common.cli import OneLineParser, add_setting_options, parse_assignments
from soaring_common.command_errors import refusing, run_command
from soaring_common.signals import interrupt_on_signals
from soaring_sim.core.ablation import FLOOR_SETTINGS, Floors, adaptation
from soaring_sim.core.config import CLIMB_SETTINGS, config_from_mapping
from soaring_sim.core.paper_reading import ESC_REGIMES
from soaring_sim.studies.seeking.grid import GAIN_AXES, Axis, default_axes

QUICK_STEP = {'omega_radps': 4.0, 'a1': 8.0, 'a2': 8.0}
"""``--quick``: each axis thinned to one value per this factor."""
REFERENCES = {name: regime.gains for name, regime in ESC_REGIMES.items()}
"""Tunings shown beside the grid's: the named ESC regimes (paper_reading.ESC_REGIMES)."""
CSV_COLUMNS = ('objective', 'omega_radps', 'a1', 'a2', 'dither_swing', 'periods',
               'delta_E_J', 't_f_s', 'complete', 'n_max', 'delta_E_dither_J',
               'delta_E_constant_J', 'feedback_share', 'poor_start_share', 'adaptation_ratio',
               'gain_over_constant_J', 'seeks', 'seeks_on_climbs')


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring seeking', description=__doc__.split('\n')[0].split(': ', 1)[1])
    parser.add_argument('--out', type=Path, default=Path('runs/seeking'),
                        help='output directory (seeking.json, CSV tables, figures)')
    add_setting_options(parser, FLOOR_SETTINGS.values())
    parser.add_argument('--engine', choices=('compiled', 'numpy'), default='compiled',
                        help='batch engine (compiled falls back to numpy without numba)')
    parser.add_argument('--quick', action='store_true',
                        help='a coarse grid (every 4th omega, every 8th a1 and a2 factor)')
    parser.add_argument('--no-widen', action='store_true',
                        help='do not widen an axis whose best tuning lies on its edge')
    parser.add_argument('--no-optimum', action='store_true',
                        help='skip the Fig. 2g optimum at the best seeking tuning\'s t_f')
    parser.add_argument('--no-figures', action='store_true', help='skip the figures')
    parser.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                        help='override a setting of every Fig. 2 climb (not the gains)')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command('soaring seeking', lambda: _checked_run(args))


def _checked_run(args: argparse.Namespace) -> int:
    """``_run`` once the settings of ``args`` are checked (a bad one is refused)."""
    with refusing(ValueError):
        overrides = parse_assignments(args.set)
        fixed = [k for k in overrides if k in GAIN_AXES or k == 'CL0']
        if fixed:
            raise ValueError(f'--set may not set {", ".join(fixed)}: the study varies it')
        config_from_mapping(overrides)  # each value checked by its declaration
        floors = Floors(**{name: getattr(args, name) for name in FLOOR_SETTINGS})
    return _run(args, overrides, floors)


def _axes(quick: bool, dt_s: float) -> dict[str, Axis]:
    axes = default_axes(dt_s)
    if not quick:
        return axes
    thinned = {}
    for name, axis in axes.items():
        every = max(1, round(math.log(QUICK_STEP[name]) / math.log(axis.ratio)))
        thinned[name] = dataclasses.replace(axis, values=axis.values[::every],
                                            ratio=axis.ratio ** every)
    return thinned


def _run(args: argparse.Namespace, overrides: dict[str, Any], floors: Floors) -> int:
    from soaring_sim.studies.seeking import answers as ans
    from soaring_sim.studies.seeking.response import climb_gradient, dither_response
    from soaring_sim.studies.seeking.study import OBJECTIVES, measures, run

    began = time.perf_counter()
    args.out.mkdir(parents=True, exist_ok=True)
    dt_s = float(overrides.get('dt_s', CLIMB_SETTINGS['dt_s'].default))
    axes = _axes(args.quick, dt_s)
    count = math.prod(len(a.values) for a in axes.values())
    print(f'soaring seeking: {count:,} tunings ('
          + ', '.join(f'{n} {a.values[0]:g}-{a.values[-1]:.3g} x{len(a.values)}'
                      for n, a in axes.items())
          + f') x 15 Fig. 2 climbs x 5 C_L0 x 2 objectives, with the dither alone and constant '
            f'C_L; a tuning seeks when its adaptation ratio >= {floors.adaptation_floor:g}, its '
            f'share from C_L0 0.5 >= {floors.share_floor:+.0%} and its dither swing <= '
            f'{floors.dither_swing_max:g}')
    with progress.Stages('soaring seeking: ', unit='climb') as stages:
        study = run(axes, floors=floors, engine=args.engine, widen=not args.no_widen,
                    overrides=overrides, progress=stages)
    flown = len(study.tunings) * 150 + len(study.dither_keys) * 75 + 75
    print(f'flew {flown:,} climbs in {time.perf_counter() - began:.0f} s; '
          + ('axes: ' + '; '.join(study.widenings) if study.widenings
             else 'no best tuning lies on an edge of its axis'))
    report: dict[str, Any] = {
        'floors': dataclasses.asdict(floors), 'overrides': overrides,
        'axes': {n: list(a.values) for n, a in study.axes.items()},
        'limits': {n: a.limit_reason for n, a in study.axes.items()},
        'widenings': study.widenings, 'climbs_flown': flown, 'answers': {}}
    constant_error = ans.constant_fig2_error(study)
    answers = {o: ans.answer(study, o, floors) for o in OBJECTIVES}
    for objective, a in answers.items():
        _print_answer(a, overrides, optimum=not args.no_optimum)
        report['answers'][objective] = dataclasses.asdict(a)
    print(f'Fig. 2 targets with C_L held at C_L0 (no ESC): worst error {constant_error:.2f} '
          f'({"met" if constant_error <= 1.0 else "MISSED"}; <= 1 meets every target)')
    report['constant_fig2_worst_error'] = constant_error
    featured = ans.featured_config('edot', {}, **overrides)
    responses = dither_response(featured, study.axes['omega_radps'].values)
    gradient = climb_gradient(featured)
    print(f'the gradient that matters (featured climb, constant C_L at C_L0 '
          f'{gradient.CL0:g}): d delta_E / d C_L0 = {gradient.dE_dCL0_J:+.1f} J, as a mean '
          f'energy rate {gradient.mean_edot_per_CL:+.3f} m/s per unit C_L')
    print('J\'s response to a 0.02 C_L swing (per unit C_L; in phase I, quadrature Q):')
    print('  omega   periods  J_edot I    Q   phase | J_Wdot I    Q   phase')
    for r in responses:
        (ei, eq), (wi, wq) = r.parts['edot'], r.parts['wdot']
        print(f'  {r.omega_radps:6.3g} {r.periods:7.2f} {ei:+8.3f} {eq:+6.3f} '
              f'{r.phase_deg("edot"):+6.0f} | {wi:+8.3f} {wq:+6.3f} {r.phase_deg("wdot"):+6.0f}')
    report['response'] = [r.row() for r in responses]
    report['climb_gradient'] = dataclasses.asdict(gradient)
    groups = _adaptation_curves(answers, overrides)
    curves = {f'{label} ({where})': c for where, group in groups.items()
              for label, c in group.items()}
    report['adaptation'] = {label: c.rows() for label, c in curves.items()}
    for label, curve in curves.items():
        print(f'{label}: delta_E from C_L0 ' + ', '.join(f'{c:g}' for c in curve.CL0) + ': '
              + ' / '.join(f'{e:.1f}' for e in curve.esc_J) + f' J; ratio {curve.ratio:.2f}, '
              f'share from 0.5 {curve.poor_start_share:+.0%}')
    _write_csv(study, args.out / 'seeking_tunings.csv', floors, measures)
    (args.out / 'seeking.json').write_text(jsonio.dumps(report))
    written = ['seeking.json', 'seeking_tunings.csv']
    if not args.no_figures:
        from soaring_sim.studies.seeking import plot
        for objective in OBJECTIVES:
            plot.plot_maps(study, objective, args.out / f'seeking_maps_{objective}.png', floors)
        marks = {f'{name} tuning': gains for name, gains in REFERENCES.items()}
        marks |= {f'best seeking J_{"edot" if o == "edot" else "Wdot"}': a.best_seeking.gains
                  for o, a in answers.items() if a.best_seeking is not None}
        plot.plot_scatter(study, args.out / 'seeking_scatter.png', floors, marks)
        constant = curves[next(iter(curves))]
        plot.plot_response(responses, gradient, constant.CL0, constant.constant_J,
                           args.out / 'seeking_response.png')
        plot.plot_adaptation(groups, args.out / 'seeking_adaptation.png')
        written += ['seeking_maps_edot.png', 'seeking_maps_wdot.png', 'seeking_scatter.png',
                    'seeking_response.png', 'seeking_adaptation.png']
    print(f'wrote {args.out}/' + ', '.join(written)
          + f' ({time.perf_counter() - began:.0f} s)')
    return 0


def _print_answer(a: Any, overrides: dict[str, Any], *, optimum: bool) -> None:
    """Item 2's answers for one objective; fills ``a.optimum`` and ``a.probes`` for the best
    seeking tuning (or, where none seeks, the most energy passing both floors)."""
    from soaring_sim.studies.seeking import answers as ans
    J = 'J_edot' if a.objective == 'edot' else 'J_Wdot'
    print(f'{J}: {a.seeking_featured} of {a.tunings} tunings seek on the featured climb, '
          f'{a.seeking_everywhere} on every Fig. 2 climb; {a.floored_featured} pass both '
          f'floors on the featured climb whatever their dither\'s swing')
    if a.best_floored is not None and a.best_floored != a.best_seeking:
        print(f'  most energy passing both floors, any swing: {a.best_floored.line()}')
    if a.best_seeking is not None:
        print(f'  most energy of a seeking tuning: {a.best_seeking.line()}')
        if a.best_seeking_fig2 is not None:
            met = a.best_seeking_fig2.fig2_worst_error <= 1.0
            print(f'  closest seeking tuning to Fig. 2: {a.best_seeking_fig2.line()} -> '
                  f'Fig. 2 targets {"met" if met else "MISSED"} at the Fig. 2 states')
    probed = a.best_seeking or a.best_floored
    if probed is not None:
        which = 'it' if probed is a.best_seeking else 'the most energy passing both floors'
        config = ans.featured_config(a.objective, probed.gains, **overrides)
        if optimum:
            gap = a.optimum = ans.optimum_gap(config)
            print(f'  the Fig. 2g optimum at the t_f of {which}, {gap["t_f_s"]:.3f} s: '
                  + '; '.join(f'{r} {gap[r]["delta_E_opt_J"]:.1f} J ({gap[r]["gap_J"]:+.1f} J, '
                              f'{gap[r]["gap_pct"]:+.0f}%, {gap[r]["status"]})'
                              for r in ('fixed-tf', 'caption')))
        a.probes = ans.probes(config)
        for where, probe in a.probes.items():
            bias, phases = probe['bias'], probe['phase_deg']
            print(f'  probes of {which}, {where.replace("_", " ")}: delta_E with J biased by '
                  f'{", ".join(bias)}: ' + ' / '.join(f'{v:.1f}' for v in bias.values())
                  + ' J; dither phase ' + ', '.join(phases) + ' deg: '
                  + ' / '.join(f'{v:.1f}' for v in phases.values()) + ' J')
    print(f'  most energy of any tuning: {a.best.line()}')


def _adaptation_curves(answers: dict[str, Any], overrides: dict[str, Any]
                       ) -> dict[str, dict[str, Any]]:
    """The featured climb from every C_L0, three ways, grouped by the WAN state it starts from
    (title -> label -> Adaptation): each ESC regime from its own state with both objectives,
    and the best seeking tuning of each objective from the Fig. 2 state."""
    from soaring_sim.core.paper_reading import DEFAULT_REGIME, fig2_config, fig2_state
    from soaring_sim.studies.seeking.answers import featured_config

    def title(regime: str) -> str:
        state = fig2_state('WAN', regime)
        return (f'WAN state of {regime}: VW_ref {state["VW_ref_mps"]:g} m/s, z0 '
                f'{state["z0_m"]:g} m, V0 {state["V0_mps"]:g} m/s')
    planned: dict[str, dict[str, Any]] = {}
    for regime in REFERENCES:
        for objective, J in (('edot', 'J_edot'), ('wdot', 'J_Wdot')):
            planned.setdefault(title(regime), {})[f'{regime}, {J}'] = fig2_config(
                'WAN', objective, 10.0, regime=regime, **overrides)
    for objective, a in answers.items():
        if a.best_seeking is not None:
            J = 'J_edot' if objective == 'edot' else 'J_Wdot'
            g = a.best_seeking.gains
            label = (f'best seeking {J} (omega {g["omega_radps"]:.3g}, a1 {g["a1"]:.3g}, a2 '
                     f'{g["a2"]:.3g})')
            planned[title(DEFAULT_REGIME)][label] = featured_config(objective, g, **overrides)
    flat = [c for group in planned.values() for c in group.values()]
    flown = iter(adaptation(flat))
    return {t: {label: next(flown) for label in group} for t, group in planned.items()}


def _write_csv(study: Any, path: Path, floors: Floors, measures: Any) -> None:
    """One row per objective and tuning: its featured-climb figures."""
    from esc_controller.averaging import dither_amplitude
    f = study.featured
    with path.open('w', newline='') as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_COLUMNS)
        for objective in ('edot', 'wdot'):
            m = measures(study, objective, floors)
            for i, (omega, a1, a2) in enumerate(study.tunings):
                writer.writerow([
                    objective, f'{omega:.6g}', f'{a1:.6g}', f'{a2:.6g}',
                    f'{float(dither_amplitude(omega, a2)):.4g}',
                    f'{omega * m.t_f_s[i, f] / (2 * math.pi):.3g}',
                    f'{m.delta_E_J[i, f]:.5g}', f'{m.t_f_s[i, f]:.5g}', int(m.complete[i, f]),
                    f'{m.n_max[i, f]:.4g}', f'{m.dither_J[i, f]:.5g}',
                    f'{m.constant_J[i, f]:.5g}', f'{m.share[i, f]:.4g}',
                    f'{m.poor_share[i, f]:.4g}', f'{m.ratio[i, f]:.4g}',
                    f'{m.gain_over_constant_J[i, f]:.5g}', int(m.seeks[i, f]),
                    int(m.seeks[i].sum())])


if __name__ == '__main__':
    sys.exit(main())
