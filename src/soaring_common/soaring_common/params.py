"""ROS parameters of the project's nodes: declare them from a defaults mapping, read them back,
and refuse bad ones with one line and a non-zero exit."""

from __future__ import annotations

import sys
from collections.abc import Mapping
from typing import Any, NoReturn

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node

from .exit_codes import (  # noqa: F401  (the codes live in the ROS-free .exit_codes)
    EXIT_BAD_INPUT,
    EXIT_INTERRUPTED,
    EXIT_PEER_LOST,
    EXIT_RUN_FAILED,
)


def declare_all(node: Node, defaults: Mapping[str, Any], docs: Mapping[str, str]) -> dict[str, Any]:
    """Declare each parameter with its default and description; return the values in force.

    Typing is dynamic so that ``-p phi_deg:=20`` (an integer literal) is accepted for a float;
    the caller converts and checks the values.
    """
    values: dict[str, Any] = {}
    for name, default in defaults.items():
        descriptor = ParameterDescriptor(description=docs.get(name, ''), dynamic_typing=True)
        values[name] = node.declare_parameter(name, default, descriptor).value
    return values


def fail(node_name: str, reason: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    """Print ``node_name: reason`` on stderr, shut ROS down and exit with ``code``."""
    print(f'{node_name}: {reason}', file=sys.stderr, flush=True)
    if rclpy.ok():
        rclpy.try_shutdown()
    sys.exit(code)
