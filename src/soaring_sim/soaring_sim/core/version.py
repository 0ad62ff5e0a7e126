"""The code version recorded in every bag: package version plus git commit when run from a clone."""

from __future__ import annotations

import subprocess
from functools import cache
from pathlib import Path

PACKAGE_VERSION = '0.1.0'


@cache
def code_version() -> str:
    """'0.1.0+g<commit>[.dirty]' inside a git checkout, else the package version."""
    here = Path(__file__).resolve().parent

    def git(*args: str) -> str:
        return subprocess.run(['git', '-C', str(here), *args], capture_output=True, text=True,
                              timeout=5, check=True).stdout.strip()

    try:
        commit = git('rev-parse', '--short=12', 'HEAD')
        dirty = git('status', '--porcelain', '--untracked-files=no')
    except (OSError, subprocess.SubprocessError):
        return PACKAGE_VERSION
    return f'{PACKAGE_VERSION}+g{commit}{".dirty" if dirty else ""}'
