"""What ``soaring soar`` writes of a flight: cycles.csv (a row per cycle, core.cycles'
columns) and summary.json (the settings that differ from the defaults, how it ended, the flight
summary over its cycles, wall time and real-time factor, what each part contributes)."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from soaring_sim.core.cycles import CYCLE_COLUMNS


def write_cycles_csv(path: Path, rows: Sequence[dict[str, Any]]) -> Path:
    """cycles.csv: CYCLE_COLUMNS, one row per cycle (floats to 6 significant digits)."""
    with path.open('w', newline='') as stream:
        writer = csv.DictWriter(stream, fieldnames=list(CYCLE_COLUMNS))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f'{v:.6g}' if isinstance(v, float) else v)
                             for k, v in row.items()})
    return path


def read_cycles_csv(path: Path) -> list[dict[str, Any]]:
    """The rows of a cycles.csv, typed back (cycle int, complete bool, the rest float)."""
    with path.open(newline='') as stream:
        return [{k: (int(v) if k == 'cycle' else v == 'True' if k == 'complete' else float(v))
                 for k, v in row.items()} for row in csv.DictReader(stream)]


def json_safe(value: Any) -> Any:
    """``value`` with NaN and infinities as None (JSON has neither)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


def write_summary(path: Path, summary: dict[str, Any]) -> Path:
    path.write_text(json.dumps(json_safe(summary), indent=2) + '\n')
    return path
