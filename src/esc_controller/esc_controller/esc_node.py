"""The extremum-seeking controller: /sensor/measurement in, /esc/command (dC_L/dt) out.

Every measurement (sensor_msgs/JointState, first ``position`` value = J, stamped with the time
of the state measured) is answered at once by one command (JointState, name ``C_L``,
``velocity[0]`` = dC_L/dt in 1/s, the measurement's stamp). The dither phase is taken from the
stamp, so the same measurements always give the same commands.

Parameters: ``esc_controller.law.GAIN_SETTINGS`` and the link QoS (``soaring_common.contract``);
``esc_node --help`` lists them with units, ranges and defaults.

Topics are remapped the usual way, e.g. against a vehicle that publishes its energy rate on
``/uav/edot``::

    esc_node --ros-args -r /sensor/measurement:=/uav/edot -r /esc/command:=/uav/cl_rate \
        -p qos_reliability:=best_effort -p qos_durability:=volatile -p qos_depth:=1

A non-finite measurement is replaced by the last finite one (0 before any) and counted, so a NaN
never becomes a NaN command. The node exits once the sensor it listens to has left the graph.
"""

from __future__ import annotations

from soaring_common.contract import COMMAND_TOPIC, MEASUREMENT_TOPIC
from soaring_common.hop import InputMessage
from soaring_common.relay import RelayNode, run_relay

from .law import GAIN_SETTINGS, ROLL_GAIN_SETTINGS, EscGains, LiftRateController
from .messages import CommandWire, measured_value, measurement_time_s

NODE_NAME = 'esc_controller'
SETTINGS = (*GAIN_SETTINGS.values(), *ROLL_GAIN_SETTINGS.values())
SUMMARY = ('answers each /sensor/measurement with one dC_L/dt command on /esc/command (and '
           'the roll ESC\'s roll rate, when it flies)')


class EscNode(RelayNode):
    """One command per measurement, stamped with the measured state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME, input_topic=MEASUREMENT_TOPIC, output_topic=COMMAND_TOPIC,
                         settings=SETTINGS, role='esc')
        gains = EscGains(**{name: self.parameters[name] for name in GAIN_SETTINGS})
        self.law = LiftRateController(gains)
        roll = EscGains(**{name: self.parameters[f'roll_{name}'] for name in GAIN_SETTINGS})
        self.roll_law = LiftRateController(roll) if roll.acts else None
        self.wire = CommandWire(roll=self.roll_law is not None)

    def respond(self, measurement: InputMessage) -> bytes:
        t_s, J = measurement_time_s(measurement), measured_value(measurement)
        u = self.law.command(t_s, J)
        if self.roll_law is None:
            return self.wire.command_bytes(measurement, u)
        return self.wire.command_bytes(measurement, u, self.roll_law.command(t_s, J))

    def farewell(self) -> str:
        held_count = self.law.non_finite_count
        held = f'; {held_count} non-finite measurements were held' if held_count else ''
        return f'sensor gone; ESC exiting{held}'


def main(argv: list[str] | None = None) -> None:
    run_relay(EscNode, NODE_NAME, SETTINGS, SUMMARY, argv)


if __name__ == '__main__':
    main()
