"""``soaring report``: every claim of the paper with its evidence and a verdict computed from
the runs (soaring_sim.report.claims), as report/index.html and report/report.md.

Each study runs into <out>/runs/<study>, or is read from there when the same code version ran
it with the same command line (soaring_sim.report.runs). The data each claim read is kept in
<out>/data/<study>.json; the figures are copied beside the pages.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import shutil
import sys
import time
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from soaring_common.cli import OneLineParser
from soaring_common.command_errors import CommandEnd, run_command
from soaring_common.outputs import output_dir
from soaring_common.signals import interrupt_on_signals


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring report',
        description='A reproduction report of the paper: runs (or reads, when already run by '
                    'this code version) every study that carries one of its claims, and writes '
                    'report/index.html and report/report.md: a table of every claim and its '
                    'verdict, then a section per claim (the paper\'s number beside the '
                    'project\'s, the ablation, the figure, the command), the readings, and '
                    'the runs.',
        epilog='Examples: soaring report --quick; soaring report --out report-full. '
               'Verdicts: soaring_sim/report/verdicts.py.')
    parser.add_argument('--out', type=Path, default=Path('report'),
                        help='report folder (default: report)')
    parser.add_argument('--quick', action='store_true',
                        help='reduced grids (each reduction stated in the report; about '
                             '10 minutes)')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    interrupt_on_signals()
    return run_command('soaring report', lambda: _report(args, argv))


def _report(args: argparse.Namespace, argv: list[str] | None) -> int:
    from soaring_sim.core.paper_reading import readings_markdown
    from soaring_sim.core.version import code_version
    from soaring_sim.report.claims import findings
    from soaring_sim.report.render import markdown, page
    from soaring_sim.report.runs import ensure_run
    from soaring_sim.report.studies import STUDIES

    out = output_dir(args.out)
    started = time.perf_counter()

    def say(text: str) -> None:
        print(f'report: {text} ({time.perf_counter() - started:.0f} s so far)',
              file=sys.stderr, flush=True)

    runs, results = [], {}
    for study in STUDIES:
        try:
            run = ensure_run(study, out / 'runs', quick=args.quick, say=say)
        except RuntimeError as exc:
            raise CommandEnd(1, str(exc)) from None
        runs.append(run)
        results[study.name] = run.load()
    data = out / 'data'
    data.mkdir(exist_ok=True)
    for name, value in results.items():
        (data / f'{name}.json').write_text(json.dumps(value, indent=1, default=str) + '\n')
    found = _copy_figures(findings(results), out)
    meta: dict[str, Any] = {
        'version': code_version(), 'quick': args.quick,
        'written': datetime.now(UTC).isoformat(timespec='seconds'),
        'command': 'soaring report ' + ' '.join(sys.argv[1:] if argv is None else argv),
        'readings_md': readings_markdown(),
        'commands': {r.study.name: r.command for r in runs},
        'runs': [{'study': r.study.name, 'command': r.command, 'version': r.version,
                  'wall_s': r.wall_s, 'reused': r.reused, 'reduced': r.study.reduced}
                 for r in runs]}
    (out / 'report.md').write_text(markdown(found, meta))
    (out / 'index.html').write_text(page(found, meta))
    (out / 'verdicts.json').write_text(json.dumps(
        [{'key': f.key, 'title': f.title, 'verdict': f.verdict} for f in found], indent=1) + '\n')
    say(f'done -> {out}/index.html, {out}/report.md')
    width = max(len(f.title) for f in found)
    for f in found:
        print(f'{f.title:<{width}}  {f.verdict}')
    return 0


def _copy_figures(found: list[Any], out: Path) -> list[Any]:
    """Each figure a section names, copied from its run folder (runs/<study>/<file>) to
    <out>/<study>/<file>, the path the pages link; the sections keep only the figures that
    exist."""
    kept = []
    for f in found:
        figures = []
        for fig in f.figures:
            source = out / 'runs' / fig
            if source.is_file():
                target = out / fig
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(source, target)
                figures.append(fig)
        kept.append(dataclasses.replace(f, figures=tuple(figures)))
    return kept


if __name__ == '__main__':
    sys.exit(main())
