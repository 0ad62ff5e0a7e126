"""What the project's commands share: an argument parser whose refusals are one line, and the
argument types they check numbers with."""

from __future__ import annotations

import argparse
import math
import sys
from typing import NoReturn

from .exit_codes import EXIT_BAD_INPUT


class OneLineParser(argparse.ArgumentParser):
    """argparse that refuses bad input in one line (no usage block), exit code 2."""

    def error(self, message: str) -> NoReturn:
        print(f'{self.prog}: {message} (see --help)', file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)


def finite_float(text: str) -> float:
    """An argparse type: a finite number (NaN, inf and text are refused by name)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f'{text!r} is not a finite number')
    return value
