"""ROS parameters of the project's nodes: declared from their settings (soaring_common.settings)
with descriptors that carry the range, read back and checked, and refused with one line and a
non-zero exit."""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Iterable, Mapping
from typing import Any, NoReturn

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterValueException
from rclpy.node import Node

from .exit_codes import (  # noqa: F401  (the codes live in the ROS-free .exit_codes)
    EXIT_BAD_INPUT,
    EXIT_INTERRUPTED,
    EXIT_PEER_LOST,
    EXIT_RUN_FAILED,
)
from .settings import Setting, markdown_table

_INT64 = (-2**63, 2**63 - 1)


def descriptor(setting: Setting) -> ParameterDescriptor:
    """The ROS descriptor of a setting: its doc and unit, the range rclpy enforces and
    ``ros2 param describe`` shows (inclusive bounds; an open bound is refused by the check
    after declaration), and what it accepts in words.

    Typing is dynamic so that ``-p phi_deg:=20`` (an integer literal) is accepted for a float.
    """
    unit = f' [{setting.unit}]' if setting.unit else ''
    out = ParameterDescriptor(name=setting.name, description=setting.doc + unit,
                              additional_constraints=setting.range_text(), dynamic_typing=True)
    bounded = setting.low is not None or setting.high is not None
    if bounded and setting.kind is float:
        out.floating_point_range = [FloatingPointRange(
            from_value=-math.inf if setting.low is None else float(setting.low),
            to_value=math.inf if setting.high is None else float(setting.high))]
    elif bounded and setting.kind is int:
        out.integer_range = [IntegerRange(
            from_value=_INT64[0] if setting.low is None else int(setting.low),
            to_value=_INT64[1] if setting.high is None else int(setting.high))]
    return out


def declare_settings(node: Node, settings: Iterable[Setting],
                     defaults: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Declare each setting as a parameter (default: the setting's, or ``defaults[name]``);
    return the checked values in force, or raise ValueError with one line."""
    values: dict[str, Any] = {}
    for setting in settings:
        default = (defaults or {}).get(setting.name, setting.default)
        try:
            value = node.declare_parameter(setting.name, default, descriptor(setting)).value
        except InvalidParameterValueException as exc:
            got = re.search(r'value \((.*?)\)', str(exc))
            raise ValueError(f'{setting.name} must {setting.requirement()}'
                             + (f', got {got.group(1)}' if got else '')) from None
        values[setting.name] = setting.check(value)
    return values


def exit_on_help(node_name: str, argv: list[str], settings: Iterable[Setting],
                 summary: str) -> None:
    """``-h``/``--help`` (before ``--ros-args``): print what the node does and its parameters
    (from their declarations), then exit 0."""
    own = argv[1:argv.index('--ros-args')] if '--ros-args' in argv else argv[1:]
    if '-h' in own or '--help' in own:
        print(f'{node_name}: {summary}\n\nParameters (--ros-args -p NAME:=VALUE):\n')
        print(markdown_table(settings))
        sys.exit(0)


def fail(node_name: str, reason: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    """Print ``node_name: reason`` on stderr, shut ROS down and exit with ``code``."""
    print(f'{node_name}: {reason}', file=sys.stderr, flush=True)
    if rclpy.ok():
        rclpy.try_shutdown()
    sys.exit(code)
