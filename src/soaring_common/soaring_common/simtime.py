"""Simulation time: step k is stamped k*dt rounded to the nanosecond, and every driver reads time
back from that stamp, so the graph and the in-process loop see bit-identical times."""

from __future__ import annotations

from typing import Protocol

NS_PER_S = 1_000_000_000


def step_stamp_ns(k: int, dt_s: float) -> int:
    """Stamp of step k in integer nanoseconds."""
    return round(k * dt_s * NS_PER_S)


def stamp_seconds(stamp_ns: int) -> float:
    """Time in s of a nanosecond stamp (the one conversion all drivers use)."""
    return stamp_ns / NS_PER_S


def step_time_s(k: int, dt_s: float) -> float:
    """Time in s of step k, read back from its stamp as every driver reads it."""
    return stamp_seconds(step_stamp_ns(k, dt_s))


class Stamp(Protocol):
    """builtin_interfaces/Time, as rclpy or rosbags gives it."""

    sec: int
    nanosec: int


def stamp_ns_of(stamp: Stamp) -> int:
    """Nanosecond stamp of a builtin_interfaces/Time."""
    return stamp.sec * NS_PER_S + stamp.nanosec


def split_stamp(stamp_ns: int) -> tuple[int, int]:
    """(sec, nanosec) of a nanosecond stamp, as builtin_interfaces/Time holds it."""
    return divmod(stamp_ns, NS_PER_S)
