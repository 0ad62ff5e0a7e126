"""Helpers of the multi-process tests: run the graph command and wait on it without hanging."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

GRAPH_COMMAND = [sys.executable, '-m', 'soaring_sim.graph.command']


def start_graph(out: Path, *settings: str) -> subprocess.Popen[str]:
    """Start the graph command in a session of its own (as a terminal would run it)."""
    argv = [*GRAPH_COMMAND, '--out', str(out)]
    for item in settings:
        argv += ['--set', item]
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def wait_for_file(path: Path, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while not path.exists():
        if time.monotonic() > deadline:
            raise AssertionError(f'{path} did not appear within {timeout_s} s')
        time.sleep(0.05)


def wait_for_steps(out: Path, timeout_s: float = 30.0) -> dict[str, int]:
    """Wait until the nodes run and the vehicle is stepping; return the node pids."""
    pids_file = out / 'logs' / 'pids.json'
    wait_for_file(pids_file, timeout_s)
    pids = json.loads(pids_file.read_text())
    log = out / 'logs' / 'dynamics.log'
    deadline = time.monotonic() + timeout_s
    while 'stepping' not in (log.read_text() if log.exists() else ''):
        if time.monotonic() > deadline:
            raise AssertionError(f'the vehicle did not start stepping within {timeout_s} s')
        time.sleep(0.05)
    time.sleep(1.0)  # some hundreds of steps
    return pids


def finish(proc: subprocess.Popen[str], timeout_s: float) -> tuple[int, str, str, float]:
    """(exit code, stdout, stderr, seconds waited); kills the session if it overstays."""
    started = time.monotonic()
    try:
        stdout, stderr = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        stdout, stderr = proc.communicate()
        raise AssertionError(
            f'graph command still running after {timeout_s} s:\n{stderr}') from None
    return proc.returncode, stdout, stderr, time.monotonic() - started


def kill_session(proc: subprocess.Popen[str]) -> None:
    """Make sure nothing of a test's graph outlives it."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()
