"""The compiled batch engines: numba flies a batch of climbs, compiled from the model's own
functions, a climb at a time (the scalar kernel) or a lane per climb (the vector kernel).

- ``twins``: the project's functions compiled from their own code objects (code twinning), in
  a flavor per kernel;
- ``numba_types``: the numba types the twins need (one climb's state, the math namespaces);
- ``kernel``: the scalar kernel: one climb's loop and the parallel loop over climbs;
- ``vector_math``, ``lanes``: the vector kernel: branch-free sin, cos and log, and the climbs
  stepped together in lanes;
- ``flight_kernel``, ``flight_lanes``, ``flight_engine``: the same for guided flights of many
  cycles (``core.flights``), a flight at a time or a lane per flight;
- ``engine``: the API (``fly_batch_compiled``, ``fly_batch_with``, ``warm_up`` ...);
- ``equality``: whether its results equal the numpy engine's bit for bit on this host.

Importing this package does not import numba; the first flown batch does.
"""

from soaring_sim.core.compiled.engine import (
    COMPILE_S,
    ENGINES,
    INLINE_THRESHOLD,
    KERNELS,
    engine_problem,
    fly_batch_compiled,
    fly_batch_with,
    fly_grid_compiled,
    kernel,
    resolve_engine,
    warm_up,
)
from soaring_sim.core.compiled.equality import numpy_math_is_libm

__all__ = ['COMPILE_S', 'ENGINES', 'INLINE_THRESHOLD', 'KERNELS', 'engine_problem',
           'fly_batch_compiled', 'fly_batch_with', 'fly_grid_compiled', 'kernel',
           'numpy_math_is_libm', 'resolve_engine', 'warm_up']
