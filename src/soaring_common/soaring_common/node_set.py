"""The nodes a flight needs, as data: which process each is, what it publishes on the loop,
and which of its topics carry commands the vehicle joins per stamp (no ROS import: the launcher,
the vehicle, the recorder and the tests read the same table).

A ``climb`` flight is the paper's four processes (recorder, sensor, ESC, vehicle); a ``cycles``
flight adds the guidance, whose roll-rate commands the vehicle joins with the ESC's lift-rate
commands. A new node of a flight is one more entry here.
"""

from __future__ import annotations

from dataclasses import dataclass

from .topics import (
    CLOCK_TOPIC,
    COMMAND_TOPIC,
    GUIDANCE_TOPIC,
    MEASUREMENT_TOPIC,
    ODOM_TOPIC,
    STATE_TOPIC,
)

ALL_LOOP_TOPICS = '*'
"""In ``subscribes``: every loop topic of the flight (the recorder)."""


@dataclass(frozen=True, kw_only=True)
class NodeSpec:
    """One node of a flight: its process name (logs, exit codes), the module it runs, its
    /run/settings role (None: the recorder reports none), the loop topics it publishes, those
    the vehicle joins per stamp among them (``commands``), and those it reads."""

    name: str
    module: str
    role: str | None
    publishes: tuple[str, ...]
    commands: tuple[str, ...] = ()
    subscribes: tuple[str, ...] = ()


NODES: dict[str, NodeSpec] = {n.name: n for n in (
    NodeSpec(name='recorder', module='soaring_sim.nodes.recorder_node', role=None,
             publishes=(), subscribes=(ALL_LOOP_TOPICS,)),
    NodeSpec(name='wind_sensor', module='wind_sensor.sensor_node', role='sensor',
             publishes=(MEASUREMENT_TOPIC,), subscribes=(STATE_TOPIC,)),
    NodeSpec(name='esc_controller', module='esc_controller.esc_node', role='esc',
             publishes=(COMMAND_TOPIC,), commands=(COMMAND_TOPIC,),
             subscribes=(MEASUREMENT_TOPIC,)),
    NodeSpec(name='guidance', module='soaring_guidance.guidance_node', role='guidance',
             publishes=(GUIDANCE_TOPIC,), commands=(GUIDANCE_TOPIC,), subscribes=(STATE_TOPIC,)),
    NodeSpec(name='dynamics', module='soaring_sim.nodes.dynamics_node', role='vehicle',
             publishes=(CLOCK_TOPIC, STATE_TOPIC, ODOM_TOPIC), subscribes=(COMMAND_TOPIC,
                                                                          GUIDANCE_TOPIC)),
)}
FLIGHT_NODES: dict[str, tuple[str, ...]] = {
    'climb': ('recorder', 'wind_sensor', 'esc_controller', 'dynamics'),
    'cycles': ('recorder', 'wind_sensor', 'esc_controller', 'guidance', 'dynamics'),
}
"""Each flight's nodes in start order: the recorder first (it must hear everything), the
vehicle last (it starts stepping once the others are heard)."""
VEHICLE = 'dynamics'
RECORDER = 'recorder'


def nodes_of(flight: str) -> tuple[NodeSpec, ...]:
    """The nodes of a ``flight`` (FLIGHT_NODES' key), in start order."""
    if flight not in FLIGHT_NODES:
        raise ValueError(f'unknown flight {flight!r} (known: {", ".join(FLIGHT_NODES)})')
    return tuple(NODES[name] for name in FLIGHT_NODES[flight])


def command_topics(flight: str) -> tuple[str, ...]:
    """The command topics the vehicle of a ``flight`` joins per stamp."""
    return tuple(t for n in nodes_of(flight) for t in n.commands)


def loop_topics(flight: str) -> tuple[str, ...]:
    """Every loop topic of a ``flight`` (what the recorder records from the start)."""
    return tuple(t for n in nodes_of(flight) for t in n.publishes)


def readers_of(topic: str, flight: str) -> int:
    """How many nodes of a ``flight`` read ``topic`` (the vehicle waits for its state's)."""
    return sum(topic in n.subscribes or ALL_LOOP_TOPICS in n.subscribes
               for n in nodes_of(flight))
