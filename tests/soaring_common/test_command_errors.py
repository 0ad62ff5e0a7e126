"""Each known way a command ends: its one line on stderr and its exit code (the codes typed
here from soaring_common/exit_codes.py's documentation, not taken from the helper)."""

from __future__ import annotations

import pytest

from soaring_common.command_errors import CommandEnd, failing, refusing, run_command


class GraphTrouble(Exception):
    """Stands in for a run's own error type (GraphError, BagError ...)."""


def _ending(work, capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = run_command('soaring test', work)
    out, err = capsys.readouterr()
    return code, out, err


def test_work_that_returns_keeps_its_code_and_says_nothing(capsys) -> None:
    assert _ending(lambda: 0, capsys) == (0, '', '')
    assert _ending(lambda: 1, capsys) == (1, '', '')


def test_a_refused_value_error_is_one_line_and_exit_2(capsys) -> None:
    def work() -> int:
        with refusing(ValueError):
            raise ValueError('phi_deg must be in [0, 60], got 99')
    assert _ending(work, capsys) == (
        2, '', 'soaring test: phi_deg must be in [0, 60], got 99\n')


def test_a_refused_missing_file_is_exit_2_with_its_prefix(capsys) -> None:
    def work() -> int:
        with refusing(FileNotFoundError, prefix='cannot use runs/x: ',
                      text=lambda exc: exc.strerror):
            raise FileNotFoundError(2, 'No such file or directory')
    assert _ending(work, capsys) == (
        2, '', 'soaring test: cannot use runs/x: No such file or directory\n')


def test_a_failed_run_is_exit_3_with_its_prefix(capsys) -> None:
    def work() -> int:
        with failing(GraphTrouble, prefix='run failed: '):
            raise GraphTrouble('dynamics_node exited with 3')
    assert _ending(work, capsys) == (
        3, '', 'soaring test: run failed: dynamics_node exited with 3\n')


def test_a_command_end_carries_its_own_code_and_reason(capsys) -> None:
    def work() -> int:
        raise CommandEnd(2, 'runs/a/bag already exists; choose another --out')
    assert _ending(work, capsys) == (
        2, '', 'soaring test: runs/a/bag already exists; choose another --out\n')


def test_ctrl_c_is_interrupted_and_exit_130(capsys) -> None:
    def work() -> int:
        raise KeyboardInterrupt
    assert _ending(work, capsys) == (130, '', 'soaring test: interrupted\n')


def test_a_reader_that_left_ends_quietly_with_exit_141(capsys) -> None:
    def work() -> int:
        raise BrokenPipeError
    assert _ending(work, capsys) == (141, '', '')


def test_an_inner_decision_passes_an_outer_catch_all(capsys) -> None:
    def work() -> int:
        with failing(Exception, prefix='sweep failed: '), failing(GraphTrouble):
            raise GraphTrouble('lost a worker')
    assert _ending(work, capsys) == (3, '', 'soaring test: lost a worker\n')


def test_an_error_of_no_mapped_kind_is_not_swallowed(capsys) -> None:
    def work() -> int:
        with refusing(ValueError):
            raise RuntimeError('a bug')
    with pytest.raises(RuntimeError, match='a bug'):
        run_command('soaring test', work)
    assert capsys.readouterr().err == ''


@pytest.mark.filterwarnings('ignore::pytest.PytestUnraisableExceptionWarning')
def test_an_interrupt_swallowed_in_a_gc_callback_still_ends_the_command_as_interrupted(
        capsys) -> None:
    """A real SIGINT delivered while the garbage collector runs a callback (as distributed's
    GC diagnosis does in a sweep): Python ignores the KeyboardInterrupt raised there, yet the
    command ends interrupted, exit 130, and the next command is not."""
    import gc
    import os
    import signal
    import time

    from soaring_common.signals import interrupt_on_signals

    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    fired = []

    def callback(phase: str, info: dict) -> None:
        if phase == 'start' and not fired:
            fired.append(True)
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)  # the handler runs here, inside the callback

    def work() -> int:
        gc.callbacks.append(callback)
        try:
            gc.collect()
        finally:
            gc.callbacks.remove(callback)
        return 0
    try:
        interrupt_on_signals()
        assert run_command('soaring x', work) == 130
        assert fired and capsys.readouterr().err.strip().endswith('soaring x: interrupted')
        assert run_command('soaring x', lambda: 0) == 0
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
