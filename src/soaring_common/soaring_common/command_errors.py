"""How every command ends on a known error: one line ``'<prog>: <reason>'`` on stderr and the
documented exit code (soaring_common.exit_codes), written once.

A command's main returns ``run_command(prog, lambda: work(args))``; inside ``work`` a step whose
errors are the user's (a bad option, setting or input file) runs under ``refusing``, one whose
errors are the run's under ``failing``::

    with refusing(ValueError, BagError):
        config = ...
    with failing(GraphError, BagError, prefix='run failed: '):
        runs = ...

and any other ending raises ``CommandEnd(code, reason)``. Ctrl-C (KeyboardInterrupt) ends a
command with 'interrupted' and EXIT_INTERRUPTED; a reader that left (BrokenPipeError) ends it
quietly with EXIT_BROKEN_PIPE, as ``cli.quiet_broken_pipe`` does outside ``run_command``. No ROS
import (the offline analysis uses it too).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager

from .cli import _stdout_to_devnull
from .exit_codes import EXIT_BAD_INPUT, EXIT_BROKEN_PIPE, EXIT_INTERRUPTED, EXIT_RUN_FAILED


class CommandEnd(Exception):
    """Ends a command under ``run_command``: ``reason`` on stderr, exit ``code``."""

    def __init__(self, code: int, reason: str) -> None:
        super().__init__(reason)
        self.code = code
        self.reason = reason


def refusing(*kinds: type[BaseException], prefix: str = '',
             text: Callable[[BaseException], str] = str) -> AbstractContextManager[None]:
    """An error of ``kinds`` raised inside is a refusal: ``prefix`` + ``text(error)``,
    EXIT_BAD_INPUT."""
    return ending(kinds, EXIT_BAD_INPUT, prefix, text)


def failing(*kinds: type[BaseException], prefix: str = '', code: int = EXIT_RUN_FAILED,
            text: Callable[[BaseException], str] = str) -> AbstractContextManager[None]:
    """An error of ``kinds`` raised inside is the run's failure: ``prefix`` + ``text(error)``,
    ``code`` (EXIT_RUN_FAILED unless told)."""
    return ending(kinds, code, prefix, text)


@contextmanager
def ending(kinds: tuple[type[BaseException], ...], code: int, prefix: str,
           text: Callable[[BaseException], str]) -> Iterator[None]:
    """An error of ``kinds`` raised inside ends the command with ``code`` and ``prefix`` +
    ``text(error)``; a CommandEnd raised inside passes (an inner block has decided)."""
    try:
        yield
    except CommandEnd:
        raise
    except kinds as exc:
        raise CommandEnd(code, f'{prefix}{text(exc)}') from exc


_INTERRUPTS: list[int] = []
"""The signals that asked this command to stop (``note_interrupt``)."""


def note_interrupt(signum: int) -> None:
    """Remember that signal ``signum`` asked the command to stop: the KeyboardInterrupt its
    handler raises can be swallowed where Python ignores exceptions (a garbage-collector
    callback, a finaliser), and the command must still end as interrupted."""
    _INTERRUPTS.append(signum)


def run_command(prog: str, work: Callable[[], int]) -> int:
    """``work()``'s exit code, or the code of how it ended (module docstring), its reason
    printed as ``'<prog>: <reason>'`` on stderr; a command a signal asked to stop ends as
    interrupted even when the interrupt was swallowed on the way."""
    try:
        code = work()
        if _INTERRUPTS:
            raise KeyboardInterrupt
        return code
    except CommandEnd as end:
        print(f'{prog}: {end.reason}', file=sys.stderr, flush=True)
        return end.code
    except KeyboardInterrupt:
        print(f'{prog}: interrupted', file=sys.stderr, flush=True)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        _stdout_to_devnull()
        return EXIT_BROKEN_PIPE
    finally:
        _INTERRUPTS.clear()
