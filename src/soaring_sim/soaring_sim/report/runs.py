"""The runs a report reads: each study a verb of ``soaring``, run into a folder of its own, or
read from that folder when it was run by the same code version with the same command line.

Each folder gets ``report_run.json`` (the code version, the command line, the wall time and
when it ran) once its run has ended well; a folder without it, or with another version or
command line, is run again.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from soaring_sim.core.version import code_version

STAMP = 'report_run.json'


@dataclass(frozen=True, kw_only=True)
class Study:
    """One run the report reads: its name (its folder), the ``soaring`` verb and arguments
    (without --out) of the full and the quick report, what --quick reduces (said in the
    report), and the file the claims read."""

    name: str
    verb: str
    full: tuple[str, ...]
    quick: tuple[str, ...]
    reduced: str
    reads: str
    """the file of the run folder that says it ran ('stdout.txt': what it printed)"""
    load: Callable[[Path], Any]
    """the run folder -> the data its claims read (a JSON-like dict)"""
    out_flag: str | None = '--out'
    """how the verb is told its folder (None: it writes none; its stdout is kept)"""

    def argv(self, quick: bool) -> list[str]:
        return [self.verb, *(self.quick if quick else self.full)]


@dataclass(frozen=True, kw_only=True)
class Run:
    """A study's run folder and how it came to be."""

    study: Study
    folder: Path
    argv: list[str]
    version: str
    wall_s: float
    reused: bool

    @property
    def command(self) -> str:
        tail = [self.study.out_flag, str(self.folder)] if self.study.out_flag else []
        return 'soaring ' + ' '.join([*self.argv, *tail])

    def load(self) -> Any:
        """The data the claims read."""
        return self.study.load(self.folder)


def ensure_run(study: Study, root: Path, *, quick: bool,
               say: Callable[[str], None] = lambda text: None) -> Run:
    """The run of ``study`` under ``root``: reused when its stamp matches, else flown now
    (RuntimeError, one line, when the verb fails)."""
    folder = root / study.name
    argv = study.argv(quick)
    version = code_version()
    stamp_path = folder / STAMP
    if stamp_path.is_file():
        stamp = json.loads(stamp_path.read_text())
        if stamp.get('version') == version and stamp.get('argv') == argv and (
                folder / study.reads).is_file():
            say(f'{study.name}: reusing {folder} (same version and command line)')
            return Run(study=study, folder=folder, argv=argv, version=version,
                       wall_s=float(stamp['wall_s']), reused=True)
    say(f'{study.name}: soaring {" ".join(argv)} ...')
    started = time.perf_counter()
    folder.parent.mkdir(parents=True, exist_ok=True)
    stamp_path.unlink(missing_ok=True)
    log = folder.parent / f'{study.name}.log'
    tail_args = [study.out_flag, str(folder)] if study.out_flag else []
    folder.mkdir(parents=True, exist_ok=True)  # every verb takes an existing --out folder
    with log.open('w') as stream, (folder / 'stdout.txt').open('w') as out:
        result = subprocess.run([sys.executable, '-m', 'soaring_sim.command', *argv,
                                 *tail_args], stdout=out, stderr=stream,
                                env=os.environ.copy(), check=False)
    wall_s = time.perf_counter() - started
    if result.returncode != 0 or not (folder / study.reads).is_file():
        tail = log.read_text().strip().splitlines()[-1:] or ['(no message)']
        raise RuntimeError(f'{study.name} failed (exit {result.returncode}, log {log}): '
                           f'{tail[0]}')
    stamp_path.write_text(json.dumps({
        'version': version, 'argv': argv, 'wall_s': wall_s,
        'ran_at': datetime.now(UTC).isoformat(timespec='seconds')}, indent=1) + '\n')
    say(f'{study.name}: done in {wall_s:.0f} s')
    return Run(study=study, folder=folder, argv=argv, version=version, wall_s=wall_s,
               reused=False)
