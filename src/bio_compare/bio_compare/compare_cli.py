"""``compare``: sweep bags against field data (or against each other), as the paper's
Fig. 3 / Table 3 (Richardson) and Fig. 4 / Table 4 (Pennycuick).

    compare SWEEP_BAG --field birds.csv --out runs/cmp                 # Richardson style
    compare SWEEP_BAG --style pennycuick --lines pennycuick.yaml --out runs/cmp4
    compare SWEEP_BAG --reference-dataset J_Wdot --out runs/cmp_obj   # J_edot against J_Wdot
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path
from typing import Any

from soaring_common.params import EXIT_BAD_INPUT
from soaring_sim.bag_io import BagError

from . import pennycuick, richardson
from .datasets import Dataset, field_dataset, sweep_datasets
from .field_data import FieldDataError, read_lines, read_samples
from .plots import plot_fig3, plot_fig4


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='compare', description='Compare ESC sweep datasets with field data or with each '
        'other, as the paper does (Fig. 3/Table 3, Fig. 4/Table 4).',
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split('\n\n')[1])
    parser.add_argument('bags', nargs='+', type=Path, metavar='SWEEP_BAG',
                        help='sweep bag(s) written by `sweep` (one dataset per objective)')
    parser.add_argument('--style', choices=('richardson', 'pennycuick'), default='richardson',
                        help='which comparison (default richardson)')
    ref = parser.add_mutually_exclusive_group(required=True)
    ref.add_argument('--field', type=Path, help='field samples CSV (see README)')
    ref.add_argument('--lines', type=Path, help='published lines YAML (pennycuick style)')
    ref.add_argument('--reference-dataset', metavar='NAME',
                     help='compare against one of the bags\' datasets, e.g. J_Wdot')
    parser.add_argument('--out', type=Path, default=Path('runs/compare'),
                        help='output directory (default runs/compare)')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        datasets = [d for bag in args.bags for d in sweep_datasets(bag)]
        reference, lines, means = _reference(args, datasets)
        if reference is not None:
            datasets = [d for d in datasets if d is not reference]
        if not datasets:
            raise ValueError('nothing left to compare with the reference')
        args.out.mkdir(parents=True, exist_ok=True)
        if args.style == 'richardson':
            if reference is None:
                raise ValueError('the richardson style needs --field or --reference-dataset')
            rows = richardson.table_rows([richardson.compare(d, reference) for d in datasets],
                                         reference)
            plot_fig3([reference, *datasets], args.out / 'fig3.png')
            _write(rows, args.out / 'table3')
        else:
            if reference is not None:
                lines, means = pennycuick.lines_by_species(reference)
            rows = [r for d in datasets for r in pennycuick.species_rows(d, lines, means)]
            if not rows:
                raise ValueError('no species in common between the datasets and the reference')
            plot_fig4(datasets, lines, args.out / 'fig4.png')
            _write(rows, args.out / 'table4')
    except (FieldDataError, BagError, ValueError) as exc:
        print(f'compare: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    print(_markdown(rows))
    print(f'wrote {args.out}')
    return 0


def _reference(args: argparse.Namespace, datasets: list[Dataset]):
    if args.field is not None:
        return field_dataset(read_samples(args.field, args.style)), {}, {}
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
    with stem.with_suffix('.csv').open('w', newline='') as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    stem.with_suffix('.md').write_text(_markdown(rows))


def _markdown(rows: list[dict[str, Any]]) -> str:
    columns = list(rows[0])

    def cell(v: Any) -> str:
        return f'{v:.4g}' if isinstance(v, float) else str(v)
    lines = ['| ' + ' | '.join(columns) + ' |', '|' + '---|' * len(columns)]
    lines += ['| ' + ' | '.join(cell(r[c]) for c in columns) + ' |' for r in rows]
    return '\n'.join(lines) + '\n'


if __name__ == '__main__':
    sys.exit(main())
