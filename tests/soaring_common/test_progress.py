"""The shared progress display: tqdm's bar on a terminal; elsewhere a start line, a few progress
lines (every EVERY_S seconds or EVERY_FRACTION of the total, never within MIN_GAP_S) and an
end line, never a line per item. A fake clock stands in for the wall clock."""

from __future__ import annotations

import fcntl
import io
import os
import pty
import select
import struct
import subprocess
import sys
import termios
from collections.abc import Iterator

import pytest

from soaring_common import progress


class FakeClock:
    def __init__(self) -> None:
        self.t = 1000.0

    def __call__(self) -> float:
        return self.t


def _items(n: int) -> Iterator[int]:
    yield from range(n)  # no len(): the total is unknown


def test_not_a_terminal_prints_a_start_line_every_tenth_and_an_end_line() -> None:
    out, clock = io.StringIO(), FakeClock()
    for _ in progress.bar(range(30), desc='fig2: flying', unit='climb', file=out, clock=clock):
        clock.t += 2.0  # 60 s in all: a tenth (3 climbs) every 6 s, past the 5 s gap
    lines = out.getvalue().splitlines()
    assert '\r' not in out.getvalue()
    assert lines[0] == 'fig2: flying: 30 climbs ...'
    assert lines[-1] == 'fig2: flying: 30/30 climbs in 60 s'
    assert lines[4] == 'fig2: flying: 12/30 climbs, 24 s, about 36 s left'
    assert len(lines) == 2 + 9  # a line at 3, 6, ... 27 climbs; the end says 30


def test_a_fast_loop_prints_only_its_start_and_end() -> None:
    out, clock = io.StringIO(), FakeClock()
    for _ in progress.bar(range(1000), desc='quick', unit='climb', file=out, clock=clock):
        clock.t += 0.004  # 4 s in all: never MIN_GAP_S between two tenths
    assert out.getvalue().splitlines() == ['quick: 1,000 climbs ...',
                                           'quick: 1,000/1,000 climbs in 4.0 s']


def test_without_a_total_a_line_every_every_s() -> None:
    out, clock = io.StringIO(), FakeClock()
    for _ in progress.bar(_items(100), desc='runs', unit='run', file=out, clock=clock,
                          every_s=30.0):
        clock.t += 1.0
    assert out.getvalue().splitlines() == [
        'runs ...', 'runs: 30 runs, 30 s', 'runs: 60 runs, 60 s', 'runs: 90 runs, 90 s',
        'runs: 100 runs in 1 min 40 s']


def test_a_loop_left_early_says_so() -> None:
    out, clock = io.StringIO(), FakeClock()
    try:
        for i in progress.bar(range(10), desc='fig2', unit='climb', file=out, clock=clock):
            clock.t += 1.0
            if i == 3:
                raise KeyboardInterrupt
    except KeyboardInterrupt:
        pass
    assert out.getvalue().splitlines()[-1] == 'fig2: 3/10 climbs in 3.0 s (stopped)'


def test_stages_give_one_bar_per_stage_a_stage_in_parts_growing() -> None:
    out, clock = io.StringIO(), FakeClock()
    with progress.Stages('cal: stage ', unit='climb', file=out, clock=clock,
                         min_gap_s=1.5, every_fraction=0.5) as stages:
        for stage, totals in (('1 featured', [4]), ('2 windward', [2, 3])):
            for total in totals:
                for done in range(1, total + 1):
                    clock.t += 1.0
                    stages(stage, done, total)
    assert out.getvalue().splitlines() == [
        'cal: stage 1 featured: 4 climbs ...',  # timed from the Stages' start, not the report
        'cal: stage 1 featured: 2/4 climbs, 2.0 s, about 2.0 s left',
        'cal: stage 1 featured: 4/4 climbs in 4.0 s',
        'cal: stage 2 windward: 2 climbs ...',  # timed from stage 1's last count
        'cal: stage 2 windward: 3/5 climbs, 3.0 s, about 2.0 s left',
        'cal: stage 2 windward: 5 climbs in 5.0 s']


def test_a_stage_of_parts_each_done_at_once_still_reports() -> None:
    """The calibration's stage 3: one batch per species and objective, each reported once,
    done; the total so far is reached at every report, yet more is coming."""
    out, clock = io.StringIO(), FakeClock()
    with progress.Stages('cal: stage ', unit='climb', file=out, clock=clock) as stages:
        for _ in range(6):
            clock.t += 10.0
            stages('3 every roll angle', 340, 340)
    assert out.getvalue().splitlines() == [
        'cal: stage 3 every roll angle: 340 climbs ...',
        *(f'cal: stage 3 every roll angle: {n:,} climbs, {s} s'
          for n, s in ((680, 20), (1020, 30), (1360, 40), (1700, 50), (2040, 60))),
        'cal: stage 3 every roll angle: 2,040 climbs in 60 s']


def test_on_a_terminal_it_is_tqdms_bar() -> None:
    out = io.StringIO()
    bar = progress.bar(range(4), desc='fig2: flying', unit='climb', file=out, terminal=True)
    assert type(bar) is progress.tqdm
    list(bar)
    assert '4/4' in out.getvalue() and 'climb/s' in out.getvalue()


@pytest.mark.parametrize('rows_columns', [(24, 100), (0, 0)], ids=['sized', 'unsized'])
def test_a_terminal_stderr_gets_the_bar_a_pipe_the_lines(rows_columns: tuple[int, int]) -> None:
    """On a pty (sized, or of no size as a CI runner's may be) tqdm's bar; into a pipe,
    lines."""
    code = ('from soaring_common import progress\n'
            'for _ in progress.bar(range(3), desc="demo", unit="climb"): pass\n')
    leader, follower = pty.openpty()
    try:
        fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack('HHHH', *rows_columns, 0, 0))
        subprocess.run([sys.executable, '-c', code], stderr=follower, check=True, timeout=30)
        chunks = []
        while select.select([leader], [], [], 0.5)[0]:
            chunks.append(os.read(leader, 65536))
        drawn = b''.join(chunks).decode()
    finally:
        os.close(leader)
        os.close(follower)
    assert '\r' in drawn and '3/3' in drawn and '%|' in drawn, drawn
    piped = subprocess.run([sys.executable, '-c', code], stderr=subprocess.PIPE, text=True,
                           check=True, timeout=30).stderr
    assert piped.splitlines()[0] == 'demo: 3 climbs ...' and '%|' not in piped, piped


def test_say_prints_a_whole_line() -> None:
    out = io.StringIO()
    progress.say('fig2g: a solve', file=out)
    assert out.getvalue() == 'fig2g: a solve\n'


def test_durations_read_as_a_person_would_say_them() -> None:
    assert [progress.duration(s) for s in (0.42, 9.4, 40.2, 99.4, 125.0, 3720.0)] == [
        '0.4 s', '9.4 s', '40 s', '99 s', '2 min 05 s', '1 h 02 min']


def test_importing_it_brings_in_neither_numpy_nor_ros() -> None:
    code = ('import sys, soaring_common.progress; '
            'print(sorted(m for m in ("numpy", "rclpy") if m in sys.modules))')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip() == '[]'
