"""How the least-wind study flies its batches: on a batch engine, here or on Dask (as the
sweeps do: soaring_sim.sweep.run.dask_client), in chunks whose results are joined in order."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.flights import FlightResult, concat_results

CHUNK_FLIGHTS = 24
"""Flights per Dask task (each a few seconds of kernel time)."""


def batch_flyer(engine: str, client: Any = None):
    """A study's ``Fly``: ``engine``'s flights of a batch, here (the kernel's own threads) or
    as CHUNK_FLIGHTS-flight tasks on the Dask ``client`` (one kernel thread each: the workers
    are the parallelism)."""
    from soaring_sim.core.compiled.flight_engine import fly_flights_with

    def fly(configs: Sequence[ClimbConfig]) -> FlightResult:
        if client is None or len(configs) <= CHUNK_FLIGHTS:
            return fly_flights_with(engine, configs)
        chunks = [list(configs[i:i + CHUNK_FLIGHTS])
                  for i in range(0, len(configs), CHUNK_FLIGHTS)]
        futures = [client.submit(fly_flights_with, engine, chunk, threads=1, pure=False)
                   for chunk in chunks]
        try:
            return concat_results(client.gather(futures))
        finally:
            client.cancel(futures, force=True)
    return fly
