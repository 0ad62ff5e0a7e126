"""Topic names and frames of the message contract, free of ROS imports (``contract`` adds the
QoS and the stamp helpers, which need rclpy).

Frames (REP 103 / REP 105): ``world`` is the fixed ENU frame (x east, y north, z up; the wind
blows toward -y, heading psi = 90 deg flies upwind along +y); ``bird`` is the body frame, FLU
(x forward along the airspeed vector, y out of the left wing, z up through the back), rotated
from ``world`` by yaw psi, pitch -gamma, roll phi (ZYX).
"""

from __future__ import annotations

CLOCK_TOPIC = '/clock'
STATE_TOPIC = '/bird/state'
ODOM_TOPIC = '/bird/odom'
MEASUREMENT_TOPIC = '/sensor/measurement'
COMMAND_TOPIC = '/esc/command'
INNER_LOOP_TOPIC = '/bird/inner_loop'
"""A vehicle with inner loops (the JSBSim glider): JointState of their values in ``position``,
named by the vehicle (C_L target and flown, angle of attack, surfaces), one per state."""
SETTINGS_TOPIC = '/run/settings'
"""std_msgs/String, latched (transient local): one JSON report per node of the settings it flies
with (``soaring_common.run_settings``); the recorder records it and writes the run's settings
from it."""
END_TOPIC = '/run/end'
"""std_msgs/String, latched: the vehicle's JSON report of how its run ended (``reason``,
``steps``, ``t_f_s``; reason ``interrupted`` when stopped by a signal)."""
GUIDANCE_TOPIC = '/guidance/command'
"""A flight of cycles: the guidance's JointState, name [phi, phase, cycle], velocity [the
roll-rate command in rad/s, 0, 0], position [its bank target in rad, its phase
(soaring_guidance.law.PHASES index), the cycles it has completed], one per state. With the
cycle ESC (soaring_guidance.cycle_esc), name [phi, phase, cycle, C_L, top_bank]: the C_L rate it
commands toward the cycle's held C_L (velocity; 0 unless C_L is seeked) and the held C_L and
top bank (rad) the cycle flies (positions; the held C_L NaN unless seeked)."""
COMMAND_NAME = 'C_L'
"""/esc/command is a JointState with name [C_L] and velocity [dC_L/dt in 1/s] (and, when the
roll ESC acts, name [C_L, phi], velocity [dC_L/dt, its roll rate in rad/s])."""
ROLL_NAME = 'phi'
"""The roll channel's name in a command (its velocity: a roll rate in rad/s)."""
GUIDANCE_NAMES = (ROLL_NAME, 'phase', 'cycle')
SEEKING_GUIDANCE_NAMES = (*GUIDANCE_NAMES, 'C_L', 'top_bank')
WORLD_FRAME = 'world'
"""frame_id of /bird/state and /bird/odom, which the sensor and the ESC copy into theirs."""
BODY_FRAME = 'bird'
"""child_frame_id of /bird/odom: its twist is expressed in this frame."""
