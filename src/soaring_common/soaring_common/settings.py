"""One declaration per setting: name, type, unit, range, default and a one-line doc.

Everything else is derived from a ``Setting``: the check of a value from ``--set``, a YAML file
or a ROS parameter (``Setting.check``, one-line ValueError), the field of the dataclass that
holds it (``Setting.field``), the ROS parameter descriptor with its range
(soaring_common.params.declare_settings) and the parameter tables of docs/nodes.md
(``markdown_table``). Plain dataclasses with this small schema were chosen over pydantic or
attrs: the settings are flat numbers and names, the dataclasses already exist and are used on
hot paths (``dataclasses.replace`` per climb of a sweep), and no new dependency is needed.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

_KIND_WORDS = {float: 'a number', int: 'an integer', str: 'text', bool: 'true or false'}


@dataclass(frozen=True, kw_only=True)
class Setting:
    """A setting: ``kind`` is float, int, str or bool; bounds are inclusive unless ``*_open``;
    ``choices`` lists the allowed names of a str; ``nullable`` admits None (YAML ``null``)."""

    name: str
    kind: type
    default: Any
    doc: str
    unit: str = ''
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[str, ...] = ()
    nullable: bool = False

    def __post_init__(self) -> None:
        if self.default is not None or not self.nullable:
            self.check(self.default)  # a declaration whose default breaks its own range

    def check(self, value: Any, where: str | None = None) -> Any:
        """``value`` in this setting's type (text and integers taken for numbers), or
        ValueError naming ``where`` (default: the setting's name) and what is allowed."""
        where = where or self.name
        if value is None and self.nullable:
            return None
        value = self._typed(value, where)
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f'{where} must be finite, got {value!r}')
        if self.choices and value not in self.choices:
            raise ValueError(f'unknown {where} {value!r} (known: {", ".join(self.choices)})')
        if not self._in_range(value):
            raise ValueError(f'{where} must {self.requirement()}, got {value!r}')
        return value

    def requirement(self) -> str:
        """What a value must do, in words: 'be >= 0', 'lie in [0, 1)', 'be an integer >= 1'."""
        if self.choices:
            return 'be one of ' + ', '.join(self.choices)
        bounds = self.range_text()
        if self.kind is int:
            return 'be ' + (_KIND_WORDS[int] if bounds == _KIND_WORDS[int]
                            else f'{_KIND_WORDS[int]} {bounds}')
        return ('lie ' if bounds.startswith('in ') else 'be ') + bounds

    def _typed(self, value: Any, where: str) -> Any:
        kind = self.kind
        if kind is not str and isinstance(value, str):  # text from a command line or YAML
            try:
                value = {'true': True, 'false': False}[value.lower()] if kind is bool \
                    else kind(value)
            except (KeyError, ValueError):
                raise self._wrong_type(value, where) from None
        if not isinstance(value, bool):
            if kind is float and isinstance(value, numbers.Real):
                value = float(value)  # 20 for 20.0, as ROS parameters and YAML give it
            elif kind is int and isinstance(value, numbers.Integral):
                value = int(value)  # numpy integers
        if (kind is not bool and isinstance(value, bool)) or not isinstance(value, kind):
            raise self._wrong_type(value, where)
        return value

    def _wrong_type(self, value: Any, where: str) -> ValueError:
        need = self.requirement() if self.kind is int else 'be ' + _KIND_WORDS[self.kind]
        return ValueError(f'{where} must {need}, got {value!r}')

    def _in_range(self, value: Any) -> bool:
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def range_text(self) -> str:
        """What the setting accepts, e.g. '> 0', 'in [0, 1)', 'one of edot, wdot'."""
        if self.choices:
            return 'one of ' + ', '.join(self.choices)
        low = None if self.low is None else ('>' if self.low_open else '>=') + f' {self.low:g}'
        high = None if self.high is None else ('<' if self.high_open else '<=') + f' {self.high:g}'
        if low and high:
            return (f'in {"(" if self.low_open else "["}{self.low:g}, {self.high:g}'
                    f'{")" if self.high_open else "]"}')
        return low or high or _KIND_WORDS[self.kind]

    def field(self, default: Any = dataclasses.MISSING) -> Any:
        """A dataclass field of this setting (its default unless another is given)."""
        return dataclasses.field(default=self.default if default is dataclasses.MISSING
                                 else default, metadata={'setting': self})


def declared(cls: type) -> dict[str, Setting]:
    """The settings of a dataclass, by field name, from the fields made with Setting.field."""
    return {f.name: f.metadata['setting'] for f in dataclasses.fields(cls)
            if 'setting' in f.metadata}


def check_mapping(settings: Mapping[str, Setting], values: Mapping[str, Any],
                  where: str = '') -> dict[str, Any]:
    """Every value checked by its setting; unknown names refused, naming them."""
    unknown = sorted(str(k) for k in set(values) - set(settings))
    if unknown:
        raise ValueError(f'{where}unknown setting(s): {with_suggestions(unknown, settings)}')
    return {name: settings[name].check(value, f'{where}{name}') for name, value in values.items()}


def with_suggestions(unknown: Iterable[str], known: Iterable[str], quote: bool = False) -> str:
    """Unknown names joined by commas, each followed by "(did you mean X?)" when ``known``
    holds close names (difflib), e.g. 'a_1 (did you mean a1?), zzz'; ``quote`` writes each
    unknown name in quotes (``'a_1'``)."""
    choices = sorted(known)
    parts = []
    for name in unknown:
        shown = repr(name) if quote else name
        close = difflib.get_close_matches(name, choices, n=3)
        parts.append(f'{shown} (did you mean {" or ".join(close)}?)' if close else shown)
    return ', '.join(parts)


def markdown_table(settings: Iterable[Setting]) -> str:
    """The Markdown table (docs/nodes.md) of some settings: name, unit, default, range and
    meaning."""
    lines = ['| setting | unit | default | range | meaning |', '| --- | --- | --- | --- | --- |']
    for s in settings:
        lines.append(f'| `{s.name}` | {s.unit or "-"} | {_default_text(s.default)} | '
                     f'{s.range_text()} | {s.doc} |')
    return '\n'.join(lines)


def _default_text(value: Any) -> str:
    if value is None:
        return 'none'
    if value == '':
        return "''"
    if isinstance(value, bool):
        return f'`{str(value).lower()}`'
    return f'`{value:g}`' if isinstance(value, float) else f'`{value}`'
