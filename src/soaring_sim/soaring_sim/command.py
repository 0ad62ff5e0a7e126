"""``soaring``: the project's one command, with a verb for each job, as ``ros2 <verb>`` does.

    soaring demo --species BBA          # one climb through the ROS 2 graph, recorded
    soaring fig2 --out runs/fig2        # the paper's Fig. 2
    soaring bag info BAG                # bags: info, play, recover, esc-loop
    soaring --version

Each verb is a module's ``main`` (loaded only when that verb runs, so ``soaring --help`` and a
typo answer at once); ``soaring VERB --help`` is that command's own help. The scripts in
``scripts/`` are the same verbs (``./scripts/fig2`` runs ``soaring fig2``).
"""

from __future__ import annotations

import difflib
import importlib
import sys
from collections.abc import Sequence

from soaring_common.cli import quiet_broken_pipe

VERBS: dict[str, tuple[str, str]] = {
    'demo': ('soaring_sim.graph.command', 'fly one windward climb through the ROS 2 graph, '
             'record it to a bag and summarise it'),
    'soar': ('soaring_sim.soar.command', 'dynamic soaring cycle after cycle through the ROS 2 '
             'graph (guidance node too), recorded, a row per cycle'),
    'least_wind': ('soaring_sim.studies.least_wind.command', 'the least wind that sustains '
                   'soaring, per species and controller, against the periodic optimum'),
    'cycle_esc': ('soaring_sim.studies.cycle_esc.command', 'the cycle-scale ESC: C_L and the '
                  'top bank seeked once per cycle, from poor starts, at every phase'),
    'report': ('soaring_sim.report.command', 'the reproduction report: every claim of the '
               'paper, its evidence and a verdict computed from the runs'),
    'fig2': ('soaring_sim.studies.fig2.command', 'the paper\'s Fig. 2: WAN, BBA, GHA at fixed '
             'roll angles, three ways and from five C_L0'),
    'fig2g': ('soaring_sim.optimal.command', 'the optimal-control baseline of Fig. 2g beside '
              'the ESC climb'),
    'seeking': ('soaring_sim.studies.seeking.command', 'where the ESC\'s feedback seeks: wide '
                'grids of its gains on the Fig. 2 climbs'),
    'calibrate': ('soaring_sim.studies.calibration.command', 'choose the Fig. 2 set-up and '
                  'the ESC tuning on the batch engine'),
    'robustness': ('soaring_sim.studies.robustness.command', 'delta_E against one sensor '
                   'fault over several seeds'),
    'sweep': ('soaring_sim.sweep.command', 'a Table 2 sweep on the batch engine, to a bag'),
    'compare': ('bio_compare.compare_cli', 'sweep datasets against field data or each other '
                '(Fig. 3, Fig. 4, Tables 3-4)'),
    'compare_vehicles': ('soaring_sim.jsbsim.command', 'one climb flown by the point mass and '
                         'by a JSBSim glider'),
    'bag': ('soaring_sim.bags.command', 'bags: info, play, recover, esc-loop'),
    'run_table': ('bio_compare.run_table', 'one summary row per run bag'),
    'bench_graph': ('soaring_sim.bench.graph', 'steps per wall second of the lockstep graph'),
    'bench_realtime': ('soaring_sim.bench.realtime', 'real-time mode: deadlines and latency'),
    'bench_sweep': ('soaring_sim.bench.sweep', 'the batch engines and both full sweeps, timed'),
    'bench_optimal': ('soaring_sim.bench.optimal', 'solve time per optimal climb'),
}
"""verb -> (module whose ``main(argv)`` runs it, one line of what it does)."""
PROG = 'soaring'


def usage() -> str:
    width = max(map(len, VERBS))
    lines = [f'usage: {PROG} [--version] VERB [ARGS...]', '',
             'The extremum-seeking soaring tools. Verbs (`soaring VERB --help` for each):', '']
    lines += [f'  {verb:<{width}}  {text}' for verb, (_, text) in VERBS.items()]
    return '\n'.join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    quiet_broken_pipe()  # its own usage and version, too, end quietly when the reader leaves
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] in ('-h', '--help'):
        print(usage())
        return 0 if args else 2
    if args[0] == '--version':
        from soaring_sim.core.version import code_version
        print(f'{PROG} {code_version()}')
        return 0
    verb, rest = args[0], args[1:]
    if verb not in VERBS:
        close = difflib.get_close_matches(verb, VERBS, n=1)
        hint = f' (did you mean {close[0]}?)' if close else ''
        print(f'{PROG}: unknown verb {verb!r}{hint}; `{PROG} --help` lists them',
              file=sys.stderr)
        return 2
    module = importlib.import_module(VERBS[verb][0])
    sys.argv = [f'{PROG} {verb}', *rest]
    code = module.main(rest)
    return int(code or 0)


if __name__ == '__main__':
    sys.exit(main())
