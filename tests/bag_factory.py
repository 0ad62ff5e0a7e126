"""Real run bags for tests that need one without a graph: an in-process climb written by the
project's recorder code, with the settings reports the graph's three nodes would make and the
vehicle's end report. Messages are serialized with rosbags (rclpy's serialize_message pads the
CDR payload in a way rosbags' strict reader refuses; DDS delivers it unpadded)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from soaring_common.contract import (
    COMMAND_TOPIC,
    END_TOPIC,
    MEASUREMENT_TOPIC,
    SETTINGS_TOPIC,
    STATE_TOPIC,
)
from soaring_common.run_settings import SETTINGS_MSGTYPE, report_text
from soaring_common.simtime import split_stamp
from soaring_sim.bags.run_bag import RUN_KEY, TYPESTORE, BagRecorder, reliable_qos
from soaring_sim.bags.run_meta import node_reports, run_metadata
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import PUBLISHED_NAMES
from soaring_sim.core.loop import Trajectory
from soaring_sim.vehicles import fly_climb

JOINT_STATE = 'sensor_msgs/msg/JointState'
REPORT_MESSAGES = 4
"""What a factory bag holds beside its three streams: three settings reports and one end."""


def write_run_bag(path: Path, config: ClimbConfig, *, reports: bool = True,
                  end: bool = True, **recorder: Any) -> Trajectory:
    """Fly ``config`` in process and record state, measurement and command streams to ``path``
    with the nodes' settings reports and the end report (``reports``/``end`` False: a bag of
    a graph that makes none; ``recorder``: BagRecorder's options, e.g. compress=False,
    max_bag_size_bytes=...)."""
    trajectory = fly_climb(config)
    said = node_reports(config.as_dict()) if reports else []
    bag = BagRecorder(path, {RUN_KEY: json.dumps(run_metadata(said))} if reports else {},
                      **recorder)
    qos = reliable_qos(depth=10, transient_local=True)
    for topic in (STATE_TOPIC, MEASUREMENT_TOPIC, COMMAND_TOPIC):
        bag.add_topic(topic, JOINT_STATE, qos)
    if reports:
        bag.add_topic(SETTINGS_TOPIC, SETTINGS_MSGTYPE, qos)
        for report in said:
            bag.write(SETTINGS_TOPIC, 0, _string_cdr(report_text(
                report['node'], report['role'], report['settings'])))
    if end:
        bag.add_topic(END_TOPIC, SETTINGS_MSGTYPE, qos)
    for k, t_s in enumerate(trajectory.t_s):
        stamp_ns = round(t_s * 1e9)
        state = np.concatenate([trajectory.x[k], trajectory.derived[k]])
        rows = ((STATE_TOPIC, list(PUBLISHED_NAMES), state, []),
                (MEASUREMENT_TOPIC, ['J_edot'], [trajectory.J[k]], []),
                (COMMAND_TOPIC, ['C_L'], [], [trajectory.u_CL_per_s[k]]))
        for topic, names, position, velocity in rows:
            bag.write(topic, stamp_ns, _joint_state_cdr(stamp_ns, names, position, velocity))
    if end:
        bag.write(END_TOPIC, round(trajectory.t_s[-1] * 1e9), _string_cdr(json.dumps({
            'reason': trajectory.end_reason, 'steps': len(trajectory.t_s) - 1,
            't_f_s': float(trajectory.t_s[-1])})))
    bag.close()
    return trajectory


def _string_cdr(text: str) -> bytes:
    msg = TYPESTORE.types[SETTINGS_MSGTYPE](data=text)
    return bytes(TYPESTORE.serialize_cdr(msg, SETTINGS_MSGTYPE))


def _joint_state_cdr(stamp_ns: int, names: list[str], position, velocity) -> bytes:
    types = TYPESTORE.types
    sec, nanosec = split_stamp(stamp_ns)
    header = types['std_msgs/msg/Header'](
        stamp=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=nanosec), frame_id='world')
    msg = types[JOINT_STATE](header=header, name=names,
                             position=np.asarray(position, dtype=np.float64),
                             velocity=np.asarray(velocity, dtype=np.float64),
                             effort=np.zeros(0))
    return bytes(TYPESTORE.serialize_cdr(msg, JOINT_STATE))
