"""``compare``: sweep bags against field data (or against each other), as the paper's
Fig. 3 / Table 3 (Richardson) and Fig. 4 / Table 4 (Pennycuick).

    compare SWEEP_BAG --field birds.csv --out runs/cmp                 # Richardson style
    compare SWEEP_BAG --field movebank:tracks.csv.gz --out runs/cmp    # GPS tracks + wind
    compare SWEEP_BAG --style pennycuick --lines pennycuick.yaml --out runs/cmp4
    compare SWEEP_BAG --reference-dataset J_Wdot --out runs/cmp_obj   # J_edot against J_Wdot
    compare SWEEP_BAG --reference-dataset J_Wdot --bin-width-mps 0.5 --l2 probability
"""

from __future__ import annotations

import argparse
import sys
import textwrap
from pathlib import Path
from typing import Any

from soaring_common.cli import OneLineParser, parse_assignments
from soaring_common.command_errors import refusing, run_command
from soaring_common.jsonio import dumps
from soaring_common.outputs import output_dir
from soaring_common.tables import markdown_table, write_csv, write_csv_and_markdown
from soaring_sim.bags.inspect import bag_problem
from soaring_sim.bags.run_bag import BagError
from soaring_sim.core.sample_quantities import (
    DEFAULT_GROUND_SPEED,
    DEFAULT_WIND_ALONG,
    GROUND_SPEEDS,
    WIND_ALONG,
)

from . import histograms, pennycuick, richardson
from .datasets import Dataset, sweep_datasets
from .field_data import FieldDataError
from .field_reference import MOVEBANK_PREFIX, FieldReference, movebank_settings, read_field
from .metrics import L2_DEFINITIONS
from .movebank import SETTINGS as MOVEBANK_SETTINGS
from .plots import plot_fig3, plot_fig4
from .published_tables import TABLE3_NOTE, objective_lines, table3_rows, table4_rows
from .reference_lines import SCHEMA_TEXT, read_lines


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring compare', description='Compare ESC sweep datasets with field data or with '
        'each other, as the paper does (Fig. 3/Table 3, Fig. 4/Table 4).',
        epilog=__doc__.split('\n\n')[1] + '\n' + _field_set_help() + '\n\n' + SCHEMA_TEXT)
    parser.add_argument('bags', nargs='+', type=Path, metavar='SWEEP_BAG',
                        help='sweep bag(s) written by `sweep` (one dataset per objective)')
    parser.add_argument('--style', choices=('richardson', 'pennycuick'), default='richardson',
                        help='which comparison (default richardson)')
    ref = parser.add_mutually_exclusive_group(required=True)
    ref.add_argument('--field', metavar='PATH|movebank:PATH',
                     help='field samples: a CSV of V_a, V_g, V_wf, VW_ref columns, or '
                          'movebank:PATH, a Movebank export (CSV or .csv.gz) of GPS tracks with '
                          'a wind annotation, read by Richardson et al.\'s (2018) definitions '
                          '(docs/comparison.md)')
    ref.add_argument('--lines', type=Path, help='published lines YAML (pennycuick style; its '
                                                'schema below)')
    ref.add_argument('--reference-dataset', metavar='NAME',
                     help='compare against one of the bags\' datasets, e.g. J_Wdot')
    parser.add_argument('--field-set', action='append', default=[], metavar='KEY=VALUE',
                        help='a setting of the Movebank reading (listed below); repeatable')
    parser.add_argument('--out', type=Path, default=Path('runs/compare'),
                        help='output directory (default runs/compare)')
    parser.add_argument('--ground-speed', choices=GROUND_SPEEDS, default=DEFAULT_GROUND_SPEED,
                        help='V_g of the sweep samples: horizontal, as GPS measures it '
                             '(Richardson et al. 2018; default), or 3d, the norm of the '
                             'inertial velocity; used by both styles')
    parser.add_argument('--wind-along', choices=WIND_ALONG, default=DEFAULT_WIND_ALONG,
                        help='V_wf of the sweep samples: VW_ref times the cosine of the angle '
                             'between the wind and the ground track (Richardson et al. 2018; '
                             'default) or the air-relative heading')
    parser.add_argument('--field-vwref-below', type=_wind_limit,
                        default=richardson.FIELD_VW_REF_BELOW_MPS, metavar='MPS',
                        help='richardson style: keep the field samples with VW_ref below MPS '
                             f'(default {richardson.FIELD_VW_REF_BELOW_MPS:g}, the supplement\'s '
                             'cut; "none" keeps them all)')
    widths = ','.join(f'{n}={w:g}' for n, w in histograms.default_widths().items())
    parser.add_argument('--bin-width-mps', type=_bin_widths, default=histograms.default_widths(),
                        metavar='NAME=MPS,...|MPS',
                        help='richardson style: histogram bin widths in m/s per variable '
                             f'({", ".join(histograms.BIN_WIDTH_MPS)}; default {widths}, '
                             'a variable not named keeps its default), or one width for all; '
                             'edges lie on multiples of the width')
    parser.add_argument('--l2', choices=histograms.L2.choices, default=histograms.L2.default,
                        help='richardson style: which L2 distance between the histograms '
                             f'(default {histograms.L2.default}): '
                             + '; '.join(f'{n}: {d}' for n, (_, d) in L2_DEFINITIONS.items()))
    return parser


def _field_set_help() -> str:
    """The Movebank settings, for the epilog."""
    lines = ['settings of --field movebank:PATH (--field-set KEY=VALUE):']
    for setting in MOVEBANK_SETTINGS.values():
        default = 'none' if setting.default is None else repr(setting.default)
        lines.append(textwrap.fill(f'{setting.name} (default {default}; '
                                   f'{setting.range_text()}): {setting.doc}', width=96,
                                   initial_indent='  ', subsequent_indent='      '))
    return '\n'.join(lines)


def _bin_widths(text: str) -> dict[str, float]:
    """``--bin-width-mps``, checked (histograms.parse_widths)."""
    try:
        return histograms.parse_widths(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _wind_limit(text: str) -> float | None:
    """A wind speed limit in m/s (> 0), or None for 'none'."""
    if text.strip().lower() == 'none':
        return None
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a wind speed in m/s or none') \
            from None
    if not value > 0.0 or value == float('inf'):
        raise argparse.ArgumentTypeError(f'{text!r} is not a finite wind speed > 0')
    return value


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return run_command('soaring compare', lambda: _compare(args))


def _compare(args: argparse.Namespace) -> int:
    """Compare the datasets of ``args``, write the table and figure and print the table; a
    bad bag, field file or option is refused."""
    after: list[str] = []
    with refusing(FieldDataError, BagError, ValueError):
        if args.field_set and not (args.field or '').startswith(MOVEBANK_PREFIX):
            raise ValueError('--field-set is for --field movebank:PATH')
        datasets = [d for bag in args.bags for d in _sweep_datasets(bag, args)]
        field = _field(args)
        reference, lines, means = _reference(args, datasets, field)
        if reference is not None:
            datasets = [d for d in datasets if d is not reference]
        if not datasets:
            raise ValueError('nothing left to compare with the reference')
        output_dir(args.out)
        if field is not None and field.summary.get('source'):
            _write_field_summary(field, args.out)
        if args.style == 'richardson':
            if reference is None:
                raise ValueError('the richardson style needs --field or --reference-dataset')
            reading = histograms.Histograms(widths=args.bin_width_mps, l2=args.l2)
            print(reading.describe())
            compared = [richardson.compare(d, reference, reading) for d in datasets]
            rows = richardson.table_rows(compared, reference)
            plot_fig3([reference, *datasets], args.out / 'fig3.png', reading.widths)
            _write(rows, args.out / 'table3')
            paper = table3_rows(rows, reference.name)
            _write(paper, args.out / 'table3_paper')
            objectives = {'J_edot', 'J_Wdot'}
            if args.field is None and {reference.name, *(r.dataset for r in compared)} \
                    == objectives:
                row = next(r for r in compared if r.dataset in objectives)
                after = objective_lines({n: (row.l2[n], row.wasserstein[n]) for n in row.l2})
        else:
            if reference is not None:
                lines, means = pennycuick.lines_by_species(reference)
            pennycuick.check_species(lines, datasets)
            rows = [r for d in datasets for r in pennycuick.species_rows(d, lines, means)]
            if not rows:
                raise ValueError('no species in common between the datasets and the reference')
            plot_fig4(datasets, lines, args.out / 'fig4.png')
            _write(rows, args.out / 'table4')
            paper = table4_rows(rows)
            _write(paper, args.out / 'table4_paper')
    print(_markdown(rows))
    units = 'D_W in m/s' if args.style == 'richardson' else 'mean airspeed error in m/s'
    print(f'the paper\'s rows beside ours (signed percent errors; {units}):')
    print(_markdown(paper))
    if args.style == 'richardson':
        print(f'({TABLE3_NOTE})')
    for line in after:
        print(line)
    print(f'wrote {args.out}')
    return 0


def _sweep_datasets(bag: Path, args: argparse.Namespace) -> list[Dataset]:
    """The datasets of one sweep bag; a bag that cannot be read is refused in the words of
    ``soaring bag info`` (with the ``soaring bag recover`` hint where it would help)."""
    try:
        return sweep_datasets(bag, ground_speed_as=args.ground_speed,
                              wind_along_as=args.wind_along)
    except BagError as exc:
        raise BagError(bag_problem(bag) or str(exc)) from None


def _field(args: argparse.Namespace) -> FieldReference | None:
    """The field reference of ``--field`` (read and printed), or None without one."""
    if args.field is None:
        return None
    settings = movebank_settings(parse_assignments(args.field_set))
    field = read_field(args.field, args.style, settings, args.field_vwref_below)
    for line in field.lines:
        print(line)
    return field


def _write_field_summary(field: FieldReference, out: Path) -> None:
    """field_summary.json (what was read and left out) and field_tracks.csv (per track)."""
    (out / 'field_summary.json').write_text(dumps(field.summary))
    write_csv(field.tracks, out / 'field_tracks.csv', list(field.tracks[0]))


def _reference(args: argparse.Namespace, datasets: list[Dataset],
               field: FieldReference | None):
    if field is not None:
        return field.dataset, {}, {}
    if args.lines is not None:
        if args.style != 'pennycuick':
            raise ValueError('--lines is for the pennycuick style (use --field for richardson)')
        lines, means = read_lines(args.lines)
        return None, lines, means
    chosen = [d for d in datasets if d.name == args.reference_dataset]
    if not chosen:
        names = ', '.join(d.name for d in datasets)
        raise ValueError(f'no dataset {args.reference_dataset!r} in the bags (have: {names})')
    return chosen[0], {}, {}


def _write(rows: list[dict[str, Any]], stem: Path) -> None:
    write_csv_and_markdown(rows, list(rows[0]), stem.with_suffix('.csv'),
                           stem.with_suffix('.md'))


def _markdown(rows: list[dict[str, Any]]) -> str:
    return markdown_table(rows, list(rows[0]))


if __name__ == '__main__':
    sys.exit(main())
