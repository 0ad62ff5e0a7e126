"""The command-line options that pose one optimal-climb study (species, roll angle, t_f_max
bounds, collocation intervals), shared by ``fig2g`` and ``bench_optimal``. Imports neither
CasADi nor ROS, so that a command refuses bad input before either loads."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any


def add_ocp_arguments(parser: argparse.ArgumentParser, *, species_help: str = 'species',
                      number: Callable[[str], Any] = float,
                      bound_s: Callable[[str], Any] = float,
                      intervals: Callable[[str], Any] = int) -> None:
    """Add --species (default WAN), --phi-deg (10), --t-f-max-s (1 2 6) and --intervals (left
    unset by default: climb_ocp.N_INTERVALS) to ``parser``; ``number``, ``bound_s`` and
    ``intervals`` are the argparse types of the roll angle, the bounds and the intervals."""
    parser.add_argument('--species', default='WAN', help=species_help)
    parser.add_argument('--phi-deg', type=number, default=10.0, help='fixed roll angle')
    parser.add_argument('--t-f-max-s', nargs='+', type=bound_s, default=[1.0, 2.0, 6.0],
                        metavar='S', help="final-time bounds (the ESC's t_f is always added)")
    parser.add_argument('--intervals', type=intervals, default=argparse.SUPPRESS,
                        help='Hermite-Simpson intervals (default: climb_ocp.N_INTERVALS, 60)')
