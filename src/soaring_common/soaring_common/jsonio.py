"""Reports as strict JSON: numpy scalars as Python's, and NaN and +-inf (which the json module
writes as the non-standard NaN and Infinity) as null."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np


def strict(value: Any) -> Any:
    """``value`` with every dict, list and tuple walked: numpy scalars and arrays as Python
    values, non-finite floats as None."""
    if isinstance(value, dict):
        return {str(k): strict(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [strict(v) for v in value]
    if isinstance(value, np.ndarray):
        return strict(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(value: Any) -> str:
    """``value`` as indented strict JSON with a final newline."""
    return json.dumps(strict(value), indent=2, allow_nan=False) + '\n'
