"""The node processes of a run: started with their logs, watched until they are done, stopped.

The launcher (soaring_sim.graph.launcher) and the bag-in-the-loop test
(soaring_sim.bags.esc_loop) both supervise their processes with this one class.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

STOP_GRACE_S = 5.0
"""How long the others may go on after the lead process ends, and a signalled one may take."""


class GraphError(Exception):
    """The graph could not run to the end; the message names the node and the reason."""


Refusal = Callable[[str, int, str], Exception | None]
"""(process name, exit code, its last line) -> the error to raise instead of a GraphError, or
None."""


class Supervisor:
    """The running node processes, their logs, and how to stop them."""

    def __init__(self, log_dir: Path, env: dict[str, str]) -> None:
        self.log_dir = log_dir
        self.env = env
        self.procs: dict[str, subprocess.Popen[bytes]] = {}

    def start(self, name: str, argv: list[str], *, niceness: int = 0,
              cpus: frozenset[int] | None = None) -> None:
        """Start node ``name`` at ``niceness``, pinned to ``cpus`` when given."""
        def set_up_child() -> None:
            if niceness:
                os.nice(niceness)
            if cpus:
                os.sched_setaffinity(0, cpus)
        log = open(self.log_dir / f'{name}.log', 'wb')
        self.procs[name] = subprocess.Popen(
            argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=self.env,
            preexec_fn=set_up_child if niceness or cpus else None)
        log.close()

    def log_text(self, name: str) -> str:
        return (self.log_dir / f'{name}.log').read_text(errors='replace')

    def wait_for_line(self, name: str, text: str, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while text not in self.log_text(name):
            if self.procs[name].poll() is not None:
                raise GraphError(f'{name} exited with code {self.procs[name].returncode} at start: '
                                 f'{self.last_line(name)}')
            if time.monotonic() > deadline:
                raise GraphError(f'{name} not ready after {timeout_s:g} s')
            time.sleep(0.02)

    def last_line(self, name: str) -> str:
        lines = [ln for ln in self.log_text(name).splitlines() if ln.strip()]
        return lines[-1] if lines else '(no output)'

    def stop(self, names: list[str], sig: int = signal.SIGTERM, *,
             wait_first_s: float = 0.0) -> None:
        """Give the named nodes ``wait_first_s`` to exit by themselves, signal those left, wait,
        then kill any that remain."""
        deadline = time.monotonic() + wait_first_s
        while time.monotonic() < deadline and any(self.procs[n].poll() is None for n in names):
            time.sleep(0.02)
        for name in names:
            if self.procs[name].poll() is None:
                self.procs[name].send_signal(sig)
        deadline = time.monotonic() + STOP_GRACE_S
        for name in names:
            try:
                self.procs[name].wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                self.procs[name].kill()
                self.procs[name].wait()

    def codes(self) -> dict[str, int | None]:
        return {name: proc.poll() for name, proc in self.procs.items()}

    def wait_all(self, timeout_s: float, *, lead: str | None = None, what: str = 'run',
                 refusal: Refusal | None = None,
                 lead_done: Callable[[], None] | None = None,
                 while_waiting: Callable[[], None] | None = None) -> None:
        """Return when every process has exited cleanly; raise GraphError naming one that
        failed (or ``refusal``'s error for it), or when ``timeout_s`` has passed.

        With a ``lead`` process (the vehicle), the others may exit only after it: they get
        STOP_GRACE_S to finish by themselves once it is done, and are then stopped; one that
        exits first is a failure. ``lead_done`` is called once, when the lead has exited
        cleanly and others are still running; ``while_waiting`` at every look (a progress
        report, say).
        """
        deadline = time.monotonic() + timeout_s
        drain_deadline: float | None = None
        while True:
            codes = self.codes()
            for name, code in codes.items():
                if code in (None, 0):
                    continue
                error = refusal(name, code, self.last_line(name)) if refusal else None
                raise error or GraphError(f'node {name} died (exit code {code}): '
                                          f'{self.last_line(name)}')
            if all(code == 0 for code in codes.values()):
                return
            if lead is not None and codes[lead] == 0 and drain_deadline is None:
                drain_deadline = time.monotonic() + STOP_GRACE_S
                if lead_done is not None:
                    lead_done()
            elif lead is not None and codes[lead] is None:
                early = [n for n, c in codes.items() if c == 0]
                if early:
                    raise GraphError(f'node {early[0]} exited before the {lead} node: '
                                     f'{self.last_line(early[0])}')
            if drain_deadline is not None and time.monotonic() > drain_deadline:
                self.stop([n for n, c in codes.items() if c is None])
                return
            if time.monotonic() > deadline:
                raise GraphError(f'{what} did not finish within {timeout_s:g} s')
            if while_waiting is not None:
                while_waiting()
            time.sleep(0.05)
