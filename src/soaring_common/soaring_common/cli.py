"""What the project's commands share: an argument parser whose refusals are one line, the
argument types they check numbers with, and the parsing of their ``--set KEY=VALUE`` items."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Iterable
from typing import Any, NoReturn

import yaml

from .exit_codes import EXIT_BAD_INPUT
from .settings import Setting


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


def positive_float(text: str) -> float:
    """An argparse type: a finite number > 0."""
    value = finite_float(text)
    if not value > 0.0:
        raise argparse.ArgumentTypeError(f'{text!r} is not > 0')
    return value


def whole_number(low: int) -> Callable[[str], int]:
    """An argparse type: an integer >= ``low``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'{text!r} is not a whole number') from None
        if value < low:
            raise argparse.ArgumentTypeError(f'{text!r} must be >= {low}')
        return value
    return parse


def parse_assignments(items: list[str]) -> dict[str, Any]:
    """``KEY=VALUE`` items (values parsed as YAML scalars) as a dict; later items win."""
    values: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition('=')
        if not sep or not key.strip():
            raise ValueError(f'--set expects KEY=VALUE, got {item!r}')
        values[key.strip()] = yaml.safe_load(text)
    return values


def add_setting_options(parser: argparse.ArgumentParser, settings: Iterable[Setting],
                        help_prefix: str = '') -> None:
    """One ``--name-with-dashes`` option per setting, its value checked by the setting's own
    declaration (a refusal names the setting and its range), its default the setting's."""
    for setting in settings:
        def check(text: str, setting: Setting = setting) -> Any:
            try:
                return setting.check(text)
            except ValueError as exc:
                raise argparse.ArgumentTypeError(str(exc)) from None
        check.__name__ = setting.name  # argparse names a refused value by its type's name
        parser.add_argument(f'--{setting.name.replace("_", "-")}', dest=setting.name,
                            type=check, default=setting.default,
                            help=f'{help_prefix}{setting.doc}')
