"""What the project's commands share: an argument parser whose refusals are one line (and
which makes a closed standard output end the command quietly), the argument types they check
numbers with, and the parsing of their ``--set KEY=VALUE`` items."""

from __future__ import annotations

import argparse
import atexit
import math
import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from types import TracebackType
from typing import Any, NoReturn

import yaml

from .exit_codes import EXIT_BAD_INPUT, EXIT_BROKEN_PIPE
from .settings import Setting


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Help that shows an option's default only when it says something: not for a switch
    (False), an empty list or None, nor when the option's help already names its default; the
    description and epilog keep their own line breaks."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ''
        default = action.default
        quiet = (default is None or default is False or default == [] or default == ''
                 or default is argparse.SUPPRESS or 'default' in text.lower()
                 or action.option_strings == [] or '%(default)' in text)
        return text if quiet else f'{text} (default: %(default)s)'


class OneLineParser(argparse.ArgumentParser):
    """argparse that refuses bad input in one line (no usage block), exit code 2; parsing also
    installs ``quiet_broken_pipe``, so that every command ends quietly when its reader leaves.
    Its help is ``HelpFormatter``'s unless another is given."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault('formatter_class', HelpFormatter)
        super().__init__(*args, **kwargs)

    def parse_known_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                         namespace: argparse.Namespace | None = None,
                         ) -> tuple[argparse.Namespace, list[str]]:
        quiet_broken_pipe()
        return super().parse_known_args(args, namespace)

    def error(self, message: str) -> NoReturn:
        print(f'{self.prog}: {message} (see --help)', file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)


_quiet_pipe = False


def quiet_broken_pipe() -> None:
    """Make a reader that stops early (``soaring bag info BAG | head -1``) end the command
    quietly, Python's recipe (docs: signal, "Note on SIGPIPE"): standard output is pointed at
    devnull and the command exits with EXIT_BROKEN_PIPE (141), no traceback. Output that only
    fails at the final flush (the command had finished) is dropped the same way, and the
    command keeps its own exit code. Idempotent; OneLineParser calls it when it parses."""
    global _quiet_pipe
    if _quiet_pipe:
        return
    _quiet_pipe = True
    previous = sys.excepthook

    def hook(kind: type[BaseException], value: BaseException,
             traceback: TracebackType | None) -> None:
        if not issubclass(kind, BrokenPipeError):
            previous(kind, value, traceback)
            return
        _stdout_to_devnull()
        # A SystemExit raised by sys.excepthook is honoured as the exit status (CPython's
        # PyErr_Print), and the interpreter then shuts down as usual (atexit handlers run).
        raise SystemExit(EXIT_BROKEN_PIPE)

    sys.excepthook = hook
    atexit.register(_flush_stdout_at_exit)


def _flush_stdout_at_exit() -> None:
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        _stdout_to_devnull()  # else the interpreter's own last flush says "Exception ignored"


def _stdout_to_devnull() -> None:
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # stdout replaced (a test's capture) or gone
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, fd)
    os.close(devnull)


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


def refuse_set_of_options(assignments: Mapping[str, Any], options: Mapping[str, str]) -> None:
    """Refuse (ValueError, one line) a ``--set`` of a setting that an option of the command
    sets, which would win without a word: ``options`` maps each setting the command's options
    set on this command line to its option (``{'phi_deg': '--phi-deg'}``)."""
    for name, option in options.items():
        if name in assignments:
            raise ValueError(f'{name} is set by {option} here: give it there, not with '
                             f'--set {name}={assignments[name]}')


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
