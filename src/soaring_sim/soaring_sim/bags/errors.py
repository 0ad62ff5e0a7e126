"""The bag tools' error and how an exception becomes one line (shared by run_bag, inspect and
messages, which import each other's work only through this module)."""

from __future__ import annotations


class BagError(Exception):
    """A bag that cannot be read; the message is one line naming the reason."""


def one_line(exc: BaseException) -> str:
    """The first line of an exception's text (its type name when it has none)."""
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def error_line(exc: BaseException) -> str:
    """``Type: first line`` of an exception, for one-line error messages."""
    text = str(exc).strip().splitlines()
    return f'{type(exc).__name__}: {text[0]}' if text else type(exc).__name__
