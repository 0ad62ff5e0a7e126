"""A wind that changes during a flight: VW_ref stepped or ramped to another speed.

From ``VW_change_s`` on, the wind at z_ref_m goes from VW_ref_mps to VW_after_mps, at once
(``VW_ramp_s`` 0) or linearly over VW_ramp_s. Each integration step flies the wind of its
start (held over the step). The point-mass vehicle and the numpy flight engine both call
``VW_at``: one wind for the graph and the batch.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def VW_at(t_s: Any, VW_ref_mps: Any, VW_change_s: Any, VW_after_mps: Any, VW_ramp_s: Any
          ) -> Any:
    """The wind at z_ref_m (m/s) at time ``t_s``; VW_ref_mps where VW_change_s is 0."""
    ramp = np.asarray(VW_ramp_s, dtype=np.float64)
    ramped = np.clip((t_s - VW_change_s) / np.where(ramp > 0.0, ramp, 1.0), 0.0, 1.0)
    share = np.where(ramp > 0.0, ramped, np.where(t_s >= VW_change_s, 1.0, 0.0))
    return np.where(np.asarray(VW_change_s) > 0.0,
                    VW_ref_mps + (VW_after_mps - VW_ref_mps) * share, VW_ref_mps)
