"""The sensor: measures J_edot or J_Wdot from each /bird/state and publishes /sensor/measurement.

Parameters: ``objective``, the faults of ``wind_sensor.faults`` (units of J: m/s for edot,
m/s^2 for Wdot) and ``seed``; ``sensor_node --help`` lists them with units, ranges and
defaults. A dropped measurement is published as NaN, so the ESC still gets one message per
state. The node exits once the vehicle it measures is gone.
"""

from __future__ import annotations

import numpy as np

from soaring_common.contract import MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_common.hop import InputMessage
from soaring_common.relay import RelayNode, run_relay

from .faults import FAULT_SETTINGS, SEED_SETTING, FaultySensor, SensorFaults
from .measurement import MEASUREMENT_NAMES, OBJECTIVE_SETTING, SOURCE_QUANTITY
from .messages import MeasurementWire, quantity_from_state

NODE_NAME = 'wind_sensor'
SETTINGS = (OBJECTIVE_SETTING, *FAULT_SETTINGS.values(), SEED_SETTING)
SUMMARY = 'measures J_edot or J_Wdot from each /bird/state and publishes /sensor/measurement'


class SensorNode(RelayNode):
    """One measurement per state, stamped with the state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME, input_topic=STATE_TOPIC, output_topic=MEASUREMENT_TOPIC,
                         settings=SETTINGS, role='sensor')
        values = self.parameters
        self.objective = values['objective']
        self.sensor = FaultySensor(SensorFaults.from_mapping(values),
                                   np.random.default_rng(values['seed']))
        self.quantity = SOURCE_QUANTITY[self.objective]
        self.wire = MeasurementWire(MEASUREMENT_NAMES[self.objective])

    def respond(self, state: InputMessage) -> bytes:
        J = self.sensor.measure(quantity_from_state(state, self.quantity))
        return self.wire.measurement_bytes(state, J)

    def farewell(self) -> str:
        dropped = self.sensor.dropped_count
        return 'vehicle gone; sensor exiting' + (f'; {dropped} measurements dropped'
                                                 if dropped else '')


def main(argv: list[str] | None = None) -> None:
    run_relay(SensorNode, NODE_NAME, SETTINGS, SUMMARY, argv)


if __name__ == '__main__':
    main()
