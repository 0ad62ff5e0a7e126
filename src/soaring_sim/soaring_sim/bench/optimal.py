"""Benchmark of the optimal windward climb against the ESC climb of the same config.

Prints the wall time of one optimal climb (transcription and IPOPT) for each t_f_max under the
reading named (``soaring_sim.optimal.readings``; default esc-warm: warm-started from the ESC
climb, which is flown beforehand and not counted, C_L boxed; fig2g's own default is caption),
beside the wall time of the ESC climb (``fly_climb``), all measured in one run so a noisy
shared machine affects both alike. The paper's GPOPS-II took 20-30 s per trajectory.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from soaring_common.cli import OneLineParser
from soaring_common.command_errors import refusing, run_command
from soaring_sim.core.config import config_from_mapping
from soaring_sim.optimal.ocp_args import add_ocp_arguments
from soaring_sim.optimal.readings import DEFAULT_READING, ESC_WARM, READINGS
from soaring_sim.vehicles import fly_climb

PAPER_GPOPS_S = (20.0, 30.0)


def main(argv: list[str] | None = None) -> int:
    parser = OneLineParser(prog='soaring bench_optimal', description=__doc__.split('\n')[0])
    parser.add_argument('--repeats', type=int, default=3, help='solves per t_f_max')
    add_ocp_arguments(parser)
    parser.add_argument('--reading', choices=tuple(READINGS), default=ESC_WARM.name,
                        help='how the optimal climb is posed (soaring_sim.optimal.readings); '
                             f'fig2g\'s default is {DEFAULT_READING}')
    parser.add_argument('--target-s', type=float, default=2.0,
                        help='wall time per optimal trajectory to stay under')
    args = parser.parse_args(argv)
    return run_command('soaring bench_optimal', lambda: _bench(args))


def _bench(args: argparse.Namespace) -> int:
    """Time the solves of ``args`` and print them; bad input (or no CasADi) is refused."""
    with refusing(ValueError, ImportError):
        if args.repeats < 1:
            raise ValueError(f'--repeats must be >= 1, got {args.repeats}')
        if getattr(args, 'intervals', 4) < 4:
            raise ValueError(f'--intervals must be >= 4, got {args.intervals}')
        config = config_from_mapping({'species': args.species, 'phi_deg': args.phi_deg})
        from soaring_sim.optimal.climb_ocp import N_INTERVALS, solve_climb
    n = getattr(args, 'intervals', None) or N_INTERVALS
    esc_walls = []
    for _ in range(max(3, args.repeats)):
        started = time.perf_counter()
        esc = fly_climb(config)
        esc_walls.append(time.perf_counter() - started)
    esc_wall = statistics.median(esc_walls)
    t_f_esc = float(esc.t_s[-1])
    reading = READINGS[args.reading]
    print(f'climb: {config.species}, phi {config.phi_deg:g} deg, ESC t_f {t_f_esc:.4g} s '
          f'({len(esc.t_s) - 1} steps of {config.dt_s * 1e3:g} ms); collocation: {n} '
          f'Hermite-Simpson intervals; reading {reading.name}: {reading.summary}', flush=True)
    print(f'{"t_f_max (s)":<14}{"solve (s, med.)":>16}{"IPOPT (s)":>11}{"iter.":>7}'
          f'{"delta_E (J)":>13}  status', flush=True)
    worst = 0.0
    failures = 0
    for t_f_max in sorted({*args.t_f_max_s, t_f_esc}):
        runs = [solve_climb(config, t_f_max, esc=esc, n_intervals=n, reading=reading)
                for _ in range(args.repeats)]
        solve_s = statistics.median(r.solution.solve_s for r in runs)
        ipopt_s = statistics.median(r.solution.ipopt_s for r in runs)
        last = runs[-1].solution
        failures += not last.success
        worst = max(worst, solve_s)
        label = f'{t_f_max:.4g}' + (' (ESC)' if t_f_max == t_f_esc else '')
        print(f'{label:<14}{solve_s:>16.3f}{ipopt_s:>11.3f}{last.iterations:>7d}'
              f'{runs[-1].delta_E_J:>13.2f}  {last.status}', flush=True)
    print(f'{"ESC fly_climb":<14}{esc_wall:>16.3f}{"":>11}{"":>7}'
          f'{float(esc.derived[-1, 0] - esc.derived[0, 0]):>13.2f}  {esc.end_reason}')
    print(f'optimal / ESC wall-time ratio (slowest t_f_max): {worst / esc_wall:.1f}; '
          f'GPOPS-II in the paper: {PAPER_GPOPS_S[0]:g}-{PAPER_GPOPS_S[1]:g} s per trajectory')
    verdict = 'met' if worst < args.target_s and not failures else 'MISSED'
    print(f'target: every optimal trajectory under {args.target_s:g} s, IPOPT success: {verdict}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
