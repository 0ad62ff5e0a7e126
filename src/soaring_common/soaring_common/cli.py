"""What the project's commands share: an argument parser whose refusals are one line."""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn

from .exit_codes import EXIT_BAD_INPUT


class OneLineParser(argparse.ArgumentParser):
    """argparse that refuses bad input in one line (no usage block), exit code 2."""

    def error(self, message: str) -> NoReturn:
        print(f'{self.prog}: {message} (see --help)', file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)
