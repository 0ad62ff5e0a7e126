"""The extremum-seeking controller: /sensor/measurement in, /esc/command (dC_L/dt) out.

Parameters (all doubles, > 0): ``omega_radps`` dither angular frequency in rad/s, ``a1`` gain on
the J-weighted dither, ``a2`` amplitude of the plain dither. A non-finite measurement is replaced
by the last finite one (0 before any), so a NaN never becomes a NaN command. The node exits once
the sensor it listens to has left the graph.
"""

from __future__ import annotations

from sensor_msgs.msg import JointState

from soaring_common.contract import COMMAND_TOPIC, MEASUREMENT_TOPIC
from soaring_common.relay import RelayNode, run_relay

from .law import DEFAULT_GAINS, EscGains, LiftRateController
from .messages import command_msg, measured_value, measurement_time_s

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
            gains = EscGains(**{k: float(v) for k, v in self.parameters.items()})
        except TypeError:
            raise ValueError(f'ESC gains must be numbers, got {self.parameters}') from None
        self.law = LiftRateController(gains)

    def respond(self, measurement: JointState) -> JointState:
        u = self.law.command(measurement_time_s(measurement), measured_value(measurement))
        return command_msg(measurement, u)

    def farewell(self) -> str:
        held_count = self.law.non_finite_count
        held = f'; {held_count} non-finite measurements were held' if held_count else ''
        return f'sensor gone; ESC exiting{held}'


def main(argv: list[str] | None = None) -> None:
    run_relay(EscNode, NODE_NAME, argv)


if __name__ == '__main__':
    main()
