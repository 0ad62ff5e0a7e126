"""The extremum-seeking controller: /sensor/measurement in, /esc/command (dC_L/dt) out.

Every measurement (sensor_msgs/JointState, first ``position`` value = J, stamped with the time
of the state measured) is answered at once by one command (JointState, name ``C_L``,
``velocity[0]`` = dC_L/dt in 1/s, the measurement's stamp). The dither phase is taken from the
stamp, so the same measurements always give the same commands.

Parameters (defaults in brackets):
- ``omega_radps`` dither angular frequency, rad/s [10]
- ``a1`` gain of the J-weighted dither sin(omega t), 1/(units of J) [0.05]
- ``a2`` amplitude of the plain dither cos(omega t), dimensionless [1]
- ``qos_reliability`` 'reliable' | 'best_effort' ['reliable']
- ``qos_durability`` 'transient_local' | 'volatile' ['transient_local']
- ``qos_depth`` keep-last depth, >= 1 [10000]

Topics are remapped the usual way, e.g. against a vehicle that publishes its energy rate on
``/uav/edot``::

    esc_node --ros-args -r /sensor/measurement:=/uav/edot -r /esc/command:=/uav/cl_rate \
        -p qos_reliability:=best_effort -p qos_durability:=volatile -p qos_depth:=1

A non-finite measurement is replaced by the last finite one (0 before any) and counted, so a NaN
never becomes a NaN command. The node exits once the sensor it listens to has left the graph.
"""

from __future__ import annotations

from sensor_msgs.msg import JointState

from soaring_common.contract import COMMAND_TOPIC, MEASUREMENT_TOPIC
from soaring_common.relay import RelayNode, run_relay

from .law import DEFAULT_GAINS, EscGains, LiftRateController
from .messages import CommandWire, measured_value, measurement_time_s

NODE_NAME = 'esc_controller'
DEFAULTS = {'omega_radps': DEFAULT_GAINS.omega_radps, 'a1': DEFAULT_GAINS.a1,
            'a2': DEFAULT_GAINS.a2}
DOCS = {
    'omega_radps': 'dither angular frequency, rad/s',
    'a1': 'gain of the J-weighted dither sin(omega t)',
    'a2': 'amplitude of the plain dither cos(omega t)',
}


class EscNode(RelayNode):
    """One command per measurement, stamped with the measured state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME, input_topic=MEASUREMENT_TOPIC, output_topic=COMMAND_TOPIC,
                         defaults=DEFAULTS, docs=DOCS)
        try:
            gains = EscGains(**{k: float(self.parameters[k]) for k in DEFAULTS})
        except TypeError:
            raise ValueError(f'ESC gains must be numbers, got {self.parameters}') from None
        self.law = LiftRateController(gains)
        self.wire = CommandWire()

    def respond(self, measurement: JointState) -> bytes:
        u = self.law.command(measurement_time_s(measurement), measured_value(measurement))
        return self.wire.command_bytes(measurement, u)

    def farewell(self) -> str:
        held_count = self.law.non_finite_count
        held = f'; {held_count} non-finite measurements were held' if held_count else ''
        return f'sensor gone; ESC exiting{held}'


def main(argv: list[str] | None = None) -> None:
    run_relay(EscNode, NODE_NAME, argv)


if __name__ == '__main__':
    main()
