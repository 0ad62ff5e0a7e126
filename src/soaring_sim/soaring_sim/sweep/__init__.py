"""The Table 2 sweeps: a config (config), its chunks of climbs flown by the batch engine
(chunks), here or on Dask (run), the selection of the kept climbs (selection), and the sweep
bag they are assembled into (assembly, bag); step_study checks the step; command is ``sweep``.

The package exposes the engine's entry points, so that ``from soaring_sim.sweep import
read_sweep, run_sweep`` is the documented way in.
"""

from soaring_sim.sweep import run as _run
from soaring_sim.sweep.run import *  # noqa: F403  (the engine's public names, its __all__)

__all__ = _run.__all__
