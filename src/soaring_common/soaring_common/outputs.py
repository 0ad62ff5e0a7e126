"""Where a command writes: its ``--out`` checked before any work, so that a bad one is refused
in one line (``'<prog>: cannot use --out PATH: <reason>'``, EXIT_BAD_INPUT, through
``command_errors.run_command``) instead of a traceback after the work. No ROS import.

    out = output_dir(args.out)          # a folder the command fills
    bag = new_output(args.out)          # a new path (a bag) in a folder it can write into

Whether a folder can be written into is asked of the OS by making a file there (an unnamed
one, gone when closed): permission bits alone do not say it (root, read-only mounts, /sys).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from .command_errors import CommandEnd
from .exit_codes import EXIT_BAD_INPUT


def output_dir(path: Path, option: str = '--out') -> Path:
    """``path`` as a folder this command can write into, made with its parents when missing;
    else CommandEnd(EXIT_BAD_INPUT, 'cannot use OPTION PATH: REASON')."""
    path = Path(path)
    reason = _unwritable(path)
    if reason:
        raise CommandEnd(EXIT_BAD_INPUT, f'cannot use {option} {path}: {reason}')
    return path


def new_output(path: Path, option: str = '--out') -> Path:
    """``path`` when nothing is there yet and its folder can be written into (made when
    missing); else CommandEnd(EXIT_BAD_INPUT, ...) as ``output_dir`` words it."""
    path = Path(path)
    if path.exists() or path.is_symlink():
        raise CommandEnd(EXIT_BAD_INPUT, f'{path} already exists; choose another {option}')
    reason = _unwritable(path.parent)
    if reason:
        raise CommandEnd(EXIT_BAD_INPUT, f'cannot use {option} {path}: {reason}')
    return path


def _unwritable(folder: Path) -> str:
    """Why no file can be made in ``folder`` (made first when missing); '' when one can."""
    try:
        blocker = next((p for p in (folder, *folder.parents) if p.exists() and not p.is_dir()),
                       None)
        if blocker is not None:
            return f'{blocker} is a file, not a folder'
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        return exc.strerror or str(exc)
    return ''
