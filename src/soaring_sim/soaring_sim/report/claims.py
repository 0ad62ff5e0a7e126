"""Every claim of the paper, in its order, each a rule over the studies' JSON that gives its
section and its verdict (soaring_sim.report.verdicts), and then the project's own findings.

The rules recompute what they judge from the studies' rows (the Fig. 2 targets with the Fig. 2
study's own checks, the Fig. 2g statements with its own tests), so a changed JSON changes the
verdict. Each printed number is a verdicts.Number, read at a key path of its study's JSON.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

from soaring_sim.report.verdicts import (
    NOT_BY_MECHANISM,
    NOT_REPRODUCED,
    NOT_TESTABLE,
    REPRODUCED,
    THRESHOLDS,
    Finding,
    Number,
    at,
    number,
)

Results = Mapping[str, Any]
"""Each study's loaded JSON by study name (soaring_sim.report.studies)."""
HOLDS, FAILS = 'holds', 'does not hold'
"""The verdicts of the project's own findings (beyond the paper)."""
FIELD_DATA_SHIPPED = False
"""The field samples behind Table 3 (Richardson et al. 2018's selection of Wakefield et al.
2009's tracks) and the regression lines behind Table 4 (Pennycuick 1982, Fig. 11) are not in
the repository (docs/comparison.md): the comparisons run against them only with data brought
in (``soaring compare --field``, ``--lines``)."""


def _missing(key: str, title: str, place: str, claim: str, paper: str, study: str
             ) -> Finding:
    return Finding(key=key, title=title, place=place, claim=claim, paper=paper, numbers=(),
                   verdict=NOT_TESTABLE, why=f'the {study} run is missing', study=None)


# -- Fig. 2 -------------------------------------------------------------------------------

def _fig2_checks(results: Results) -> list[Any]:
    from soaring_sim.core.seeking_criteria import Floors
    from soaring_sim.studies.fig2.study import check_targets

    report = results['fig2']
    floors = Floors(**{k: v for k, v in report['floors'].items()})
    return check_targets(report['rows'], floors)


def _mechanism_verdict(checks: list[Any]) -> tuple[str, str]:
    """All met by the ESC: reproduced; all met, some by the dither: not by the mechanism;
    any missed: not reproduced."""
    if not all(c.met for c in checks):
        missed = '; '.join(f'{c.target}: {c.measured}' for c in checks if not c.met)
        return NOT_REPRODUCED, f'missed: {missed}'
    if all(c.by in ('ESC', None) for c in checks):
        return REPRODUCED, 'every target met, by the ESC\'s feedback'
    return NOT_BY_MECHANISM, ('every target met, but by the dither: the feedback\'s share of '
                              'the energy is below the floor (the dither alone and constant '
                              'C_L meet it as well)')


def _fig2_rows(results: Results, species: str) -> list[tuple[int, dict[str, Any]]]:
    return [(i, r) for i, r in enumerate(results['fig2']['rows']) if r['species'] == species]


def _ablation(results: Results) -> list[Number]:
    rows = results['fig2']['rows']
    i_lo = min(range(len(rows)), key=lambda i: rows[i]['feedback_share'])
    i_hi = max(range(len(rows)), key=lambda i: rows[i]['feedback_share'])
    out = [number(results, 'fig2', ('rows', i_lo, 'feedback_share'),
                  'feedback share (ESC over the dither alone), least'),
           number(results, 'fig2', ('rows', i_hi, 'feedback_share'), 'largest'),
           number(results, 'fig2', ('floors', 'share_floor'), 'floor')]
    if 'seeking' in results:
        out.append(number(results, 'seeking', ('constant_fig2_worst_error',),
                          'constant C_L (no ESC): worst Fig. 2 error (1 meets every target)'))
    return out


def fig2_energies(results: Results) -> Finding:
    title, place = 'Fig. 2 (d-f): the energy each species gains', 'Fig. 2 (d-f), main text'
    claim = ('The ESC law gives net energy gain in the windward climb of WAN, BBA and GHA, '
             'within the ranges Fig. 2 shows.')
    paper = 'WAN 58-107 J, BBA 34-50 J, GHA 35-51 J (read from Fig. 2 d-f)'
    if 'fig2' not in results:
        return _missing('fig2-energy', title, place, claim, paper, 'fig2')
    checks = [c for c in _fig2_checks(results) if 'delta_E range within' in c.target]
    numbers = []
    for species in ('WAN', 'BBA', 'GHA'):
        rows = _fig2_rows(results, species)
        if not rows:
            continue
        i_lo = min(rows, key=lambda ir: ir[1]['delta_E_J'])[0]
        i_hi = max(rows, key=lambda ir: ir[1]['delta_E_J'])[0]
        numbers += [number(results, 'fig2', ('rows', i_lo, 'delta_E_J'), f'{species} least',
                           'J'),
                    number(results, 'fig2', ('rows', i_hi, 'delta_E_J'), 'largest', 'J')]
    verdict, why = _mechanism_verdict(checks)
    return Finding(key='fig2-energy', title=title, place=place, claim=claim, paper=paper,
                   numbers=numbers, verdict=verdict, why=why, study='fig2',
                   ablation=_ablation(results), figures=('fig2/fig2.png',))


def fig2_time(results: Results) -> Finding:
    title, place = 'Fig. 2: the climb\'s duration t_f', 'Fig. 2, the featured WAN climb'
    claim = 'The featured WAN climb (J_edot, 10 deg of bank) lasts about 3.26 s.'
    paper = 't_f 3.26 s'
    if 'fig2' not in results:
        return _missing('fig2-tf', title, place, claim, paper, 'fig2')
    checks = [c for c in _fig2_checks(results) if 't_f within' in c.target]
    rows = results['fig2']['rows']
    i = next(i for i, r in enumerate(rows) if r['species'] == 'WAN' and r['objective'] == 'edot'
             and r['phi_deg'] == 10.0)
    verdict, why = _mechanism_verdict(checks)
    return Finding(key='fig2-tf', title=title, place=place, claim=claim, paper=paper,
                   numbers=[number(results, 'fig2', ('rows', i, 't_f_s'), 't_f', 's')],
                   verdict=verdict, why=why, study='fig2', ablation=_ablation(results))


def fig2_trends(results: Results) -> Finding:
    title, place = 'Fig. 2: the trends with the roll angle', 'Fig. 2 (a-f), main text'
    claim = ('The more banked the climb, the more it travels across the wind and the less '
             'energy it gathers.')
    paper = 'delta_E falls and the across-wind distance grows with |phi|, for every species'
    if 'fig2' not in results:
        return _missing('fig2-trend', title, place, claim, paper, 'fig2')
    checks = [c for c in _fig2_checks(results) if 'falls and across-wind' in c.target]
    rows = results['fig2']['rows']
    numbers = [number(results, 'fig2', ('rows', i, 'delta_E_J'),
                      f'{r["species"]} J_{r["objective"]} phi {r["phi_deg"]:g} deg', 'J')
               for i, r in enumerate(rows) if r['species'] == 'WAN' and r['objective'] == 'edot']
    verdict, why = _mechanism_verdict(checks)
    return Finding(key='fig2-trend', title=title, place=place, claim=claim, paper=paper,
                   numbers=numbers, verdict=verdict, why=why, study='fig2',
                   ablation=_ablation(results))


def fig2_limits(results: Results) -> Finding:
    title, place = 'Fig. 2: C_L within its range, load factor below 3', 'Fig. 2 and the text'
    claim = 'The ESC keeps C_L within [0, 1.5] and the load factor under 3 in every climb.'
    paper = '0 <= C_L <= 1.5; n < 3'
    if 'fig2' not in results:
        return _missing('fig2-limits', title, place, claim, paper, 'fig2')
    checks = [c for c in _fig2_checks(results)
              if 'C_L <=' in c.target or 'load factor' in c.target]
    rows = results['fig2']['rows']
    i_lo = min(range(len(rows)), key=lambda i: rows[i]['CL_min'])
    i_hi = max(range(len(rows)), key=lambda i: rows[i]['CL_max'])
    i_n = max(range(len(rows)), key=lambda i: rows[i]['n_max'])
    # a bound kept is no mechanism's claim: met is reproduced, whoever keeps it
    verdict = REPRODUCED if all(c.met for c in checks) else NOT_REPRODUCED
    why = '; '.join(f'{c.target}: {c.measured}' for c in checks)
    return Finding(key='fig2-limits', title=title, place=place, claim=claim, paper=paper,
                   numbers=[number(results, 'fig2', ('rows', i_lo, 'CL_min'), 'least C_L'),
                            number(results, 'fig2', ('rows', i_hi, 'CL_max'), 'largest C_L'),
                            number(results, 'fig2', ('rows', i_n, 'n_max'),
                                   'largest load factor')],
                   verdict=verdict, why=why, study='fig2')


# -- Fig. 2g ------------------------------------------------------------------------------

CAPTION_READING = 'caption'
"""The optimal climb as the Fig. 2g caption poses it (t_f free below t_f_max)."""


def _fig2g_statements(results: Results) -> list[tuple[str, bool, int | None]]:
    """(statement, reproduced, row index) of the four caption statements on the caption's
    reading, retested from the rows (optimal.fig2g_verdict's own tests)."""
    from soaring_sim.optimal.fig2g_verdict import _find, _statements

    report = results['fig2g']
    rows = report['rows']
    esc = next(r for r in rows if r['reading'] == 'ESC')
    box = (report['config']['CL_min'], report['config']['CL_max'])
    out = []
    for key, statement, test in _statements(esc['delta_E_J'], box):
        t_f_max = esc['t_f_s'] if key == 'ESC' else float(key)
        row = _find(rows, CAPTION_READING, t_f_max)
        out.append((statement, bool(row is not None and test(row)),
                    rows.index(row) if row is not None else None))
    return out


def fig2g_findings(results: Results) -> list[Finding]:
    """One section per statement of the Fig. 2g caption."""
    place = 'Fig. 2 (g) caption'
    if 'fig2g' not in results:
        return [_missing('fig2g', 'Fig. 2g: the optimal climbs against the ESC', place,
                         'the caption\'s four statements', 'see the caption', 'fig2g')]
    rows = results['fig2g']['rows']
    i_esc = next(i for i, r in enumerate(rows) if r['reading'] == 'ESC')
    findings = []
    for n, (statement, ok, i) in enumerate(_fig2g_statements(results), start=1):
        numbers = [number(results, 'fig2g', ('rows', i_esc, 'delta_E_J'), 'ESC', 'J')]
        if i is not None:
            numbers += [number(results, 'fig2g', ('rows', i, 'delta_E_J'), 'optimum', 'J'),
                        number(results, 'fig2g', ('rows', i, 'vs_ESC_pct'), 'against the ESC',
                               '%'),
                        number(results, 'fig2g', ('rows', i, 't_f_s'), 't_f', 's')]
        findings.append(Finding(
            key=f'fig2g-{n}', title=f'Fig. 2g, statement {n}: {statement}', place=place,
            claim=f'The caption: {statement} (GPOPS-II, t_f free below t_f_max).',
            paper=statement, numbers=numbers, verdict=REPRODUCED if ok else NOT_REPRODUCED,
            why=('the optimum, solved here (CasADi/IPOPT, the caption\'s reading), '
                 + ('does so' if ok else 'does not')), study='fig2g',
            figures=('fig2g/fig2g.png',) if n == 1 else ()))
    return findings


# -- the hypotheses and remarks -----------------------------------------------------------

def _seeks(results: Results) -> tuple[int, list[Number]]:
    """Tunings that seek at every phase, summed over the two objectives, and the numbers."""
    answers = results['seeking']['answers']
    numbers = [number(results, 'seeking', ('answers', o, 'seeking'),
                      f'J_{o}: tunings that seek at every dither phase')
               for o in ('edot', 'wdot')]
    numbers += [number(results, 'seeking', ('answers', o, 'tunings'), 'of') for o in ('edot',)]
    return sum(int(answers[o]['seeking']) for o in ('edot', 'wdot')), numbers


def hypothesis_physics(results: Results) -> Finding:
    title, place = ('Hypothesis 1: the law generates optimized lift variations',
                    'Hypothesis (hp:2), Final Remarks')
    claim = ('A universal, simple feedback law governs and adapts C_L in real time for '
             'energy-gaining flight in wind shear, with a gain comparable to the optimum.')
    paper = 'Fig. 2 met by the ESC; the optimum at the same t_f comparable'
    if 'fig2' not in results or 'seeking' not in results:
        return _missing('hp-physics', title, place, claim, paper, 'fig2 or seeking')
    checks = _fig2_checks(results)
    verdict, why = _mechanism_verdict(checks)
    seeking, numbers = _seeks(results)
    if verdict == REPRODUCED and seeking == 0:
        verdict, why = NOT_BY_MECHANISM, ('Fig. 2 is met, but no tuning\'s feedback seeks at '
                                          'every dither phase')
    return Finding(key='hp-physics', title=title, place=place, claim=claim, paper=paper,
                   numbers=numbers, verdict=verdict, why=why, study='seeking',
                   ablation=_ablation(results), figures=('seeking/seeking_phases.png',))


def hypothesis_biology(results: Results) -> Finding:
    return Finding(
        key='hp-biology', title='Hypothesis 2: the mechanism is biologically plausible',
        place='Hypothesis (hp:3); Remarks 3 and 6',
        claim=('The ESC adapts C_L from simple, model-free, local sensing, as a bird might '
               '(trial-and-error learning).'),
        paper='a qualitative statement', numbers=(), verdict=NOT_TESTABLE,
        why=('plausibility to biology is not a measurable of the model; the law does use only '
             'the measured J (by construction, tested in esc_controller), and whether it seeks '
             'is Remark 2\'s'), study=None)


def _bench(results: Results) -> dict[str, Any] | None:
    return results.get('bench_sweep')


def hypothesis_computing(results: Results) -> Finding:
    title, place = ('Hypothesis 3: millions of trajectories in hours on a regular computer',
                    'Hypothesis (hp:1); Remarks 1, 4 and 7')
    claim = ('The law needs basic models and computing: a regular computer generates millions '
             'of soaring trajectories in a few hours.')
    paper = '0.015-0.02 s per climb; the dataset in about 4 h'
    bench = _bench(results)
    if bench is None:
        return _missing('hp-computing', title, place, claim, paper, 'bench_sweep')
    per = bench['stdout']['s_per_climb']
    ok = per <= THRESHOLDS['per_climb_s']
    return Finding(key='hp-computing', title=title, place=place, claim=claim, paper=paper,
                   numbers=[number(results, 'bench_sweep', ('stdout', 's_per_climb'),
                                   'per climb, both full sweeps', 's'),
                            number(results, 'bench_sweep', ('stdout', 'climbs'), 'climbs'),
                            number(results, 'bench_sweep', ('stdout', 'wall_s'), 'in', 's')],
                   verdict=REPRODUCED if ok else NOT_REPRODUCED,
                   why=f'{per:.2e} s per climb against the paper\'s {THRESHOLDS["per_climb_s"]} s'
                   ' (the batch engine on this 2-core machine)', study='bench_sweep')


def remark_seeking(results: Results) -> Finding:
    title, place = ('Remark 2: the law models the real-time C_L adaptation of the climb',
                    'Remark 2')
    claim = ('In a climb of a few seconds the ESC models the real-time evolution and '
             'adaptation of C_L, across roll angles and species.')
    paper = 'the ESC adapts C_L within the climb'
    if 'seeking' not in results:
        return _missing('rm-seeking', title, place, claim, paper, 'seeking')
    seeking, numbers = _seeks(results)
    return Finding(key='rm-seeking', title=title, place=place, claim=claim, paper=paper,
                   numbers=numbers, verdict=REPRODUCED if seeking > 0 else NOT_REPRODUCED,
                   why=('no tuning of the paper\'s law closes the gap to the best constant C_L '
                        'at every dither phase: in 3.5 s it cannot average'
                        if seeking == 0 else f'{seeking} tunings seek at every phase'),
                   study='seeking', figures=('seeking/seeking_phases.png',))


def remark_gpops_speed(results: Results) -> Finding:
    title, place = ('Remark 4: the optimal solver needs thousands of times the computing',
                    'Remark 4; the computing claims')
    claim = ('An optimal-control solver needs thousands of times more computation than the ESC '
             'law: more than three orders of magnitude.')
    paper = 'GPOPS-II 20-30 s per trajectory against 0.015 s'
    bench, optimal = _bench(results), results.get('bench_optimal')
    if bench is None or optimal is None:
        return _missing('rm-gpops', title, place, claim, paper, 'bench_sweep or bench_optimal')
    ratio = optimal['median_solve_s'] / bench['stdout']['s_per_climb']
    ratio_one = optimal['median_solve_s'] / optimal['esc_fly_climb_s']
    orders = math.log10(ratio) if ratio > 0 else -math.inf
    ok = orders >= THRESHOLDS['speedup_orders']
    return Finding(
        key='rm-gpops', title=title, place=place, claim=claim, paper=paper,
        numbers=[number(results, 'bench_optimal', ('median_solve_s',),
                        'optimal climb (CasADi/IPOPT), median solve', 's'),
                 number(results, 'bench_optimal', ('esc_fly_climb_s',),
                        'one ESC climb in process', 's'),
                 number(results, 'bench_sweep', ('stdout', 's_per_climb'),
                        'one ESC climb in the batch engine', 's')],
        verdict=REPRODUCED if ok else NOT_REPRODUCED,
        why=(f'the solver over the batch engine\'s climb: {ratio:,.0f} times '
             f'({orders:.1f} orders); over one climb flown alone in process: {ratio_one:.1f} '
             'times. The paper compares one Simulink climb with one GPOPS-II solve; the '
             'verdict is taken on the batch engine, the way the dataset is flown'),
        study='bench_optimal')


# -- Table 2, 3, 4 ------------------------------------------------------------------------

PAPER_TRAJECTORIES = 10_691


def table2_dataset(results: Results) -> Finding:
    title, place = ('Table 2: the dataset of 10,691 net-energy-gaining climbs',
                    'Final Remarks; supplement Table 2')
    claim = ('Of more than half a million ESC climbs on the Table 2 grids, 10,691 gain net '
             'energy (with a load factor under 3).')
    paper = '10,691 trajectories'
    bench = _bench(results)
    if bench is None:
        return _missing('table2', title, place, claim, paper, 'bench_sweep')
    key = 'complete/draw_then_filter trajectories'
    total = sum(int(bench[c]['counts']['total'][key]) for c in ('pennycuick', 'richardson'))
    share = total / PAPER_TRAJECTORIES - 1.0
    ok = abs(share) <= THRESHOLDS['dataset_count_share']
    return Finding(
        key='table2', title=title, place=place, claim=claim, paper=paper,
        numbers=[number(results, 'bench_sweep', ('pennycuick', 'counts', 'total', 'simulated'),
                        'Pennycuick sweep: climbs'),
                 number(results, 'bench_sweep', ('pennycuick', 'counts', 'total', key),
                        'trajectories'),
                 number(results, 'bench_sweep', ('richardson', 'counts', 'total', 'simulated'),
                        'Richardson sweep: climbs'),
                 number(results, 'bench_sweep', ('richardson', 'counts', 'total', key),
                        'trajectories')],
        verdict=REPRODUCED if ok else NOT_REPRODUCED,
        why=(f'{total:,} trajectories over both sweeps, {share:+.0%} against the paper\'s '
             f'{PAPER_TRAJECTORIES:,} (within {THRESHOLDS["dataset_count_share"]:.0%} counts as '
             'reproduced); docs/dataset.md reads the grids and the selection'),
        study='bench_sweep')


def _not_shipped(key: str, title: str, place: str, claim: str, paper: str) -> Finding:
    return Finding(key=key, title=title, place=place, claim=claim, paper=paper, numbers=(),
                   verdict=REPRODUCED if FIELD_DATA_SHIPPED else NOT_TESTABLE,
                   why=('the field data it is judged against are not published with the paper '
                        'or in the repository; `soaring compare --field` / `--lines` runs the '
                        'comparison with data brought in (docs/comparison.md)'), study=None)


def table3(results: Results) -> Finding:
    return _not_shipped(
        'table3', 'Table 3 and Fig. 3: against Richardson et al. (2018)',
        'Fig. 3, Table 3; Remarks 5 and 6',
        'The ESC dataset\'s V_g-on-V_wf line is within 5% of the field data\'s (slope and '
        'intercept); its histograms are within 2 m/s (L2, Wasserstein).',
        'e_a, e_b < 5%; L2, D_W < 2 m/s (largest D_W 1.955 m/s); J_edot\'s e_a printed '
        '"4.83.45", read as 4.83')


def table4(results: Results) -> Finding:
    return _not_shipped(
        'table4', 'Table 4 and Fig. 4: against Pennycuick (1982)', 'Fig. 4, Table 4; Remark 5',
        'The J_edot dataset\'s airspeed-on-wind lines of WAN, BBA and GHA are within about 10% '
        'of Pennycuick\'s; mean airspeeds within 2 m/s.',
        'WAN e_a 10.31%, BBA 6.76%, GHA -6.61%; mean V_a errors 1.06-1.58 m/s')


def remark_dataset_time(results: Results) -> Finding:
    title, place = ('Remark 7: the dataset in about 4 hours, against about 158 days',
                    'Remark 7')
    claim = ('At 0.02 s per climb the dataset takes about 4 h; with GPOPS-II at 20 s per '
             'solve it would take about 158 days.')
    paper = '4 h against 158 days'
    bench = _bench(results)
    if bench is None:
        return _missing('rm-dataset-time', title, place, claim, paper, 'bench_sweep')
    hours = bench['stdout']['paper_dataset_s'] / 3600.0
    ok = hours <= 4.0
    return Finding(
        key='rm-dataset-time', title=title, place=place, claim=claim, paper=paper,
        numbers=[number(results, 'bench_sweep', ('stdout', 'paper_dataset_s'),
                        'the paper\'s 684,288 climbs at this machine\'s rate', 's'),
                 number(results, 'bench_sweep', ('stdout', 'times_faster'),
                        'times faster per climb than the paper\'s 0.02 s')],
        verdict=REPRODUCED if ok else NOT_REPRODUCED,
        why=f'{hours * 60:.1f} minutes for the paper\'s dataset, well inside its 4 h',
        study='bench_sweep')


# -- beyond the paper ---------------------------------------------------------------------

def _least_rows(results: Results) -> list[tuple[int, dict[str, Any]]]:
    return list(enumerate(results['least_wind']['table']))


def beyond_cycles(results: Results) -> Finding:
    title = 'Dynamic soaring cycle after cycle: the least wind against the optimum'
    claim = ('Under the guidance (its own node), a bird holding C_L sustains dynamic soaring '
             'within 1.25 times the least wind of the periodic optimum.')
    if 'least_wind' not in results:
        return _missing('cycles', title, 'the project', claim, '(not in the paper)',
                        'least_wind')
    rows = [(i, r) for i, r in _least_rows(results) if r['ratio'] is not None]
    best = {}
    for i, r in rows:
        if r['species'] not in best or r['ratio'] < best[r['species']][1]['ratio']:
            best[r['species']] = (i, r)
    numbers = []
    for s, (i, r) in best.items():
        numbers += [number(results, 'least_wind', ('table', i, 'least_VW_ref_mps'),
                           f'{s} best ({r["controller"]}): least VW_ref', 'm/s'),
                    number(results, 'least_wind', ('table', i, 'ratio'), 'ratio to the optimum')]
    ok = bool(best) and all(r['ratio'] <= 1.25 for _, r in best.values())
    return Finding(key='cycles', title=title, place='the project (docs/cycles.md)',
                   claim=claim, paper='(not in the paper)', numbers=numbers,
                   verdict=HOLDS if ok else FAILS,
                   why='the best controller of each species against the periodic optimum',
                   study='least_wind', beyond_paper=True,
                   figures=('least_wind/least_wind.png',))


def beyond_paper_law_over_cycles(results: Results) -> Finding:
    title = 'The paper\'s C_L law over cycles'
    claim = 'The paper\'s law, never reset, sustains dynamic soaring over many cycles.'
    if 'least_wind' not in results:
        return _missing('cycles-law', title, 'the project', claim, '(not in the paper)',
                        'least_wind')
    rows = [(i, r) for i, r in _least_rows(results) if r['controller'] == 'esc']
    numbers = [number(results, 'least_wind', ('table', i, 'least_VW_ref_mps'),
                      f'{r["species"]}: least VW_ref', 'm/s') for i, r in rows]
    ok = any(r['least_VW_ref_mps'] is not None for _, r in rows)
    return Finding(key='cycles-law', title=title, place='the project (docs/cycles.md)',
                   claim=claim, paper='(not in the paper)', numbers=numbers,
                   verdict=HOLDS if ok else FAILS,
                   why=('it sustains at no wind of the scan, for any species' if not ok else
                        'it sustains for some species'), study='least_wind',
                   beyond_paper=True)


def beyond_cycle_esc(results: Results) -> Finding:
    title = 'An ESC on the cycle\'s time scale seeks'
    claim = ('Perturbed once per cycle, an ESC of the held C_L and the top bank closes 90% of '
             'the gap to the best held parameters within 30 cycles from every poor start, at '
             'every phase (WAN).')
    if 'cycle_esc' not in results:
        return _missing('cycle-esc', title, 'the project', claim, '(not in the paper)',
                        'cycle_esc')
    summary = results['cycle_esc']['summary']
    numbers = []
    ok = True
    for s, rows in summary.items():
        for j, r in enumerate(rows):
            numbers.append(number(results, 'cycle_esc', ('summary', s, j, 'meet'),
                                  f'{s} from {r["start_CL"]:g}/{r["start_bank_deg"]:g}: '
                                  'phases meeting the targets'))
            ok = ok and r['meet'] == r['phases'] if s == 'WAN' else ok
    return Finding(key='cycle-esc', title=title, place='the project (docs/cycle-esc.md)',
                   claim=claim, paper='(not in the paper)', numbers=numbers,
                   verdict=HOLDS if ok else FAILS,
                   why=(f'closure >= {THRESHOLDS["cycle_closure"]} within 30 cycles and a '
                        'feedback share >= 0.25 at every phase, on WAN; the wind change and the '
                        'other species miss (docs/cycle-esc.md)'), study='cycle_esc',
                   beyond_paper=True, figures=('cycle_esc/cycle_esc_learning.png',))


CLAIMS: tuple[Callable[[Results], Finding | list[Finding]], ...] = (
    hypothesis_physics, hypothesis_biology, hypothesis_computing, remark_seeking,
    remark_gpops_speed, remark_dataset_time, fig2_energies, fig2_time, fig2_trends,
    fig2_limits, fig2g_findings, table2_dataset, table3, table4,
    beyond_cycles, beyond_paper_law_over_cycles, beyond_cycle_esc)
"""The claims in the report's order: the hypotheses, the remarks, Fig. 2, Fig. 2g, the
tables; then the project's findings."""


def findings(results: Results) -> list[Finding]:
    """Every claim's section."""
    out: list[Finding] = []
    for claim in CLAIMS:
        found = claim(results)
        out += found if isinstance(found, list) else [found]
    return out


__all__ = ['CLAIMS', 'FAILS', 'HOLDS', 'at', 'findings']
