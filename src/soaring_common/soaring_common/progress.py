"""Progress of long work on stderr: tqdm's bar on a terminal, a few whole lines anywhere else.

On a terminal, ``bar`` is tqdm's own bar (count, rate, time left). When stderr is not a terminal
(``| tee``, CI, a pipe) tqdm with ``disable=None`` shows nothing, and an enabled bar writes
carriage returns; ``bar`` then prints one line at the start, a line when EVERY_S seconds have
passed or another EVERY_FRACTION of the total is done (never two within MIN_GAP_S), and one at
the end; never a line per item::

    fig2: flying (in-process loop): 30 climbs ...
    fig2: flying (in-process loop): 12/30 climbs, 40 s, about 60 s left
    fig2: flying (in-process loop): 30/30 climbs in 98 s

Both are tqdm objects (iterate them, ``update``, ``close``, ``with``). ``each`` wraps an
iterable for a study's ``progress=`` argument; ``Stages`` serves a ``progress(stage, done,
total)`` callback with one bar per stage; ``say`` prints a line without breaking a bar. Nothing
here imports numpy or ROS (tqdm only).
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Iterable
from typing import Any, TextIO, TypeVar

from tqdm import tqdm

EVERY_S = 30.0
"""Not a terminal: a line at least this often (s) while the work advances."""
EVERY_FRACTION = 0.1
"""Not a terminal: a line each time this much more of the total is done ..."""
MIN_GAP_S = 5.0
"""... but not within this long (s) of the last line."""

T = TypeVar('T')


def is_terminal(stream: Any) -> bool:
    """Whether ``stream`` is a terminal (False for a closed or file-less stream)."""
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def bar(iterable: Iterable[Any] | None = None, *, desc: str, total: float | None = None,
        unit: str = 'item', file: TextIO | None = None, terminal: bool | None = None,
        every_s: float = EVERY_S, every_fraction: float = EVERY_FRACTION,
        min_gap_s: float = MIN_GAP_S, clock: Callable[[], float] | None = None) -> tqdm:
    """A progress bar on ``file`` (default: sys.stderr at the call): tqdm's bar when it is a
    terminal (or ``terminal`` says so), else a ``LineProgress``. ``total`` defaults to
    ``len(iterable)``; ``clock`` (line mode) replaces the wall clock, for tests."""
    stream = sys.stderr if file is None else file
    if is_terminal(stream) if terminal is None else terminal:
        # tqdm draws nothing on a terminal of no size (a pty nobody sized): 80 x 24 there
        sized = min(_size(stream)) > 0
        return tqdm(iterable, desc=desc, total=total, unit=unit, file=stream,
                    dynamic_ncols=sized, ncols=None if sized else 80,
                    nrows=None if sized else 24)
    return LineProgress(iterable, desc=desc, total=total, unit=unit, file=stream,
                        every_s=every_s, every_fraction=every_fraction, min_gap_s=min_gap_s,
                        clock=clock)


def _size(stream: Any) -> tuple[int, int]:
    """(columns, lines) of the terminal ``stream`` is, (0, 0) when unknown."""
    try:
        return tuple(os.get_terminal_size(stream.fileno()))
    except (AttributeError, ValueError, OSError):
        return 0, 0


def each(desc: str, unit: str = 'item', **options: Any
         ) -> Callable[[Iterable[T]], Iterable[T]]:
    """``items -> bar(list(items), desc=desc, unit=unit, ...)``: what a study's ``progress=``
    argument takes (the items are counted first, so the bar knows its total)."""
    return lambda items: bar(list(items), desc=desc, unit=unit, **options)


def say(text: str, file: TextIO | None = None) -> None:
    """``text`` as a line on ``file`` (default: sys.stderr at the call), above any bar drawn
    there (``tqdm.write``), flushed."""
    stream = sys.stderr if file is None else file
    tqdm.write(text, file=stream)
    stream.flush()


def duration(seconds: float) -> str:
    """``seconds`` for a person: 0.4 s, 40 s, 2 min 05 s, 1 h 02 min."""
    if not seconds < 9.95:
        whole = round(seconds)
        if whole < 100:
            return f'{whole} s'
        minutes, s = divmod(whole, 60)
        if minutes < 60:
            return f'{minutes} min {s:02d} s'
        hours, minutes = divmod(minutes, 60)
        return f'{hours} h {minutes:02d} min'
    return f'{max(seconds, 0.0):.1f} s'


def _number(n: float) -> str:
    return f'{int(n):,}' if float(n).is_integer() else f'{n:,.3g}'


class _Discard:
    """Where a LineProgress lets tqdm draw its bar: nowhere."""

    def write(self, _text: str) -> None:
        pass

    def flush(self) -> None:
        pass


class LineProgress(tqdm):
    """tqdm's counting, timing and closing, shown as whole lines (module docstring) on ``file``.

    tqdm calls ``display`` at its start, on every update and at its close; this decides there
    whether a line is due. The item count, total (which may grow, see Stages), elapsed time
    and the time left at the mean rate so far are tqdm's."""

    def __init__(self, iterable: Iterable[Any] | None = None, *, desc: str,
                 total: float | None = None, unit: str = 'item', file: TextIO,
                 every_s: float = EVERY_S, every_fraction: float = EVERY_FRACTION,
                 min_gap_s: float = MIN_GAP_S, clock: Callable[[], float] | None = None
                 ) -> None:
        self._out = file
        self._every_s, self._every_fraction, self._min_gap_s = every_s, every_fraction, min_gap_s
        self._said: tuple[float, float] | None = None  # (time, count) of the last line
        self.growing = False
        """True when ``total`` is what is known so far (Stages): reaching it is not the end."""
        super().__init__(iterable, desc=desc, total=total, unit=unit, file=_Discard(),
                         mininterval=0.0, miniters=1, leave=True, disable=False)
        if clock is not None:
            self._time = clock
            self.start_t = self.last_print_t = clock()
        self._said = (self.start_t, self.n)

    def _count(self, n: float) -> str:
        return f'{_number(n)} {self.unit}{"" if n == 1 else "s"}'

    def _so_far(self) -> str:
        if not self.total or (self.growing and self.n >= self.total):
            return self._count(self.n)
        return f'{_number(self.n)}/{self._count(self.total)}'

    def line(self, kind: str) -> str:
        """The ``start``, ``progress`` or ``end`` line."""
        desc = self.desc or 'progress'
        if kind == 'start':
            return f'{desc}: {self._count(self.total)} ...' if self.total else f'{desc} ...'
        if kind == 'end':  # the time to the last count (a stage's next may have begun since)
            spent = duration(self.last_print_t - self.start_t)
            stopped = ' (stopped)' if self.total and self.n < self.total else ''
            return f'{desc}: {self._so_far()} in {spent}{stopped}'
        elapsed = self._time() - self.start_t
        text = f'{desc}: {self._so_far()}, {duration(elapsed)}'
        if self.total and 0 < self.n < self.total:
            text += f', about {duration(elapsed / self.n * (self.total - self.n))} left'
        return text

    def _due(self) -> bool:
        if self._said is None:
            return False
        said_t, said_n = self._said
        if self.n <= said_n or (self.total and self.n >= self.total and not self.growing):
            return False  # nothing new, or all done: the end line will say so
        since = self._time() - said_t
        step = self._every_fraction * self.total if self.total else math.inf
        return since >= self._every_s or (self.n - said_n >= step and since >= self._min_gap_s)

    def _say(self, text: str) -> None:
        try:
            print(text, file=self._out, flush=True)
        except ValueError:  # the stream was closed under us
            pass

    def display(self, msg: str | None = None, pos: int | None = None) -> bool:
        if msg == '':  # tqdm clearing its bar: a line cannot be taken back
            return True
        if self._said is None and not hasattr(self, 'start_t'):
            self._say(self.line('start'))
        elif self.disable:  # tqdm's close
            self._say(self.line('end'))
        elif self._due():
            self._say(self.line('progress'))
            self._said = (self._time(), self.n)
        return True


def _started_at(progress: tqdm, t: float) -> None:
    """Count ``progress``'s time (and rate) from ``t`` rather than from when it was made."""
    if not progress.disable:
        progress.start_t = progress.last_print_t = t
    if isinstance(progress, LineProgress):
        progress._said = (t, progress.n)


class Stages:
    """``progress(stage, done, total)`` callbacks as one bar per stage, ``desc`` ``prefix``
    ``stage`` (a stage's bar closes when the next stage starts, and at ``close``).

    A stage may run in parts, each counting ``done`` from 0 to its own ``total`` (the
    calibration's per-species runs): a part whose ``done`` falls back or whose ``total``
    changes adds to the stage's bar, whose total grows (then a line at the total so far
    counts the climbs flown, without a time left)."""

    def __init__(self, prefix: str, unit: str = 'item', **options: Any) -> None:
        self.prefix, self.unit, self.options = prefix, unit, options
        self._clock: Callable[[], float] = options.get('clock') or time.time  # tqdm's clock
        self._began = self._clock()
        """When the current stage began: the first report comes once some work is done."""
        self._stage: str | None = None
        self._bar: tqdm | None = None
        self._offset = 0
        self._part = (0, 0)  # (done, total) of the current part

    def __call__(self, stage: str, done: int, total: int) -> None:
        if stage != self._stage or self._bar is None:
            self.close()
            self._stage, self._offset, self._part = stage, 0, (0, total)
            self._bar = bar(desc=f'{self.prefix}{stage}', total=total, unit=self.unit,
                            **self.options)
            _started_at(self._bar, self._began)
        elif 0 < self._part[0] >= done or total != self._part[1]:
            self._offset += self._part[1]
            self._bar.total = self._offset + total
            self._bar.growing = True
        self._part = (done, total)
        self._bar.update(self._offset + done - self._bar.n)

    def close(self) -> None:
        """Close the current stage's bar (its end line when not on a terminal); the next
        stage begins at its last count."""
        if self._bar is not None:
            self._bar.close()
            self._began = getattr(self._bar, 'last_print_t', self._clock())
        self._bar = None

    def __enter__(self) -> Stages:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()
