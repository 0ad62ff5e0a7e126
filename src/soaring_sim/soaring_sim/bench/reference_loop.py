"""The in-process loop's steps per second: a yardstick of the machine's speed that day.

The demo climb (the default ClimbConfig) flown one step at a time by ``fly_climb``, in this
process, on Python floats: the figure other benchmarks print beside theirs, so that one read on
a slow day can be told from a slow program (the machines here move about 2x within hours).
"""

from __future__ import annotations

import time

from soaring_sim.core.config import ClimbConfig
from soaring_sim.vehicles import fly_climb


def in_process_steps_per_s(config: ClimbConfig | None = None, min_wall_s: float = 2.0) -> float:
    """Steps per wall second of fly_climb flying ``config`` (default: the demo climb) again and
    again for at least ``min_wall_s`` and three climbs."""
    config = config or ClimbConfig()
    started = time.perf_counter()
    loops = steps = 0
    while time.perf_counter() - started < min_wall_s or loops < 3:
        steps += len(fly_climb(config).t_s) - 1
        loops += 1
    return steps / (time.perf_counter() - started)
