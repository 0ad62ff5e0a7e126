"""The sensor: measures J_edot or J_Wdot from each /bird/state and publishes /sensor/measurement.

Parameters: ``objective`` (edot | wdot), the faults of ``wind_sensor.faults`` (``noise_sigma``,
``bias`` and ``quant_step`` in units of J: m/s for edot, m/s^2 for Wdot; ``delay_steps`` in
steps; ``dropout_prob`` in [0, 1)) and ``seed`` (int, seeds the noise and the dropouts). A dropped
measurement is published as NaN, so the ESC still gets one message per state. The node exits
once the vehicle it measures is gone.
"""

from __future__ import annotations

import numpy as np
from sensor_msgs.msg import JointState

from soaring_common.contract import MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_common.relay import RelayNode, run_relay

from .faults import FAULT_DOCS, FaultySensor, SensorFaults
from .measurement import MEASUREMENT_NAMES, SOURCE_QUANTITY, check_objective
from .messages import MeasurementWire, quantity_from_state

NODE_NAME = 'wind_sensor'
DEFAULTS = {'objective': 'edot', 'noise_sigma': 0.0, 'bias': 0.0, 'delay_steps': 0,
            'dropout_prob': 0.0, 'quant_step': 0.0, 'seed': 0}
DOCS = {
    'objective': "'edot' (energy rate, m/s) or 'wdot' (wind shear rate, m/s^2)",
    **FAULT_DOCS,
    'seed': 'seed of the noise and dropout generator (int >= 0)',
}


class SensorNode(RelayNode):
    """One measurement per state, stamped with the state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME, input_topic=STATE_TOPIC, output_topic=MEASUREMENT_TOPIC,
                         defaults=DEFAULTS, docs=DOCS)
        values = self.parameters
        self.objective = check_objective(str(values['objective']))
        faults = SensorFaults.from_mapping(values)
        seed = values['seed']
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f'seed must be an integer >= 0, got {seed!r}')
        self.sensor = FaultySensor(faults, np.random.default_rng(seed))
        self.quantity = SOURCE_QUANTITY[self.objective]
        self.wire = MeasurementWire(MEASUREMENT_NAMES[self.objective])

    def respond(self, state: JointState) -> bytes:
        J = self.sensor.measure(quantity_from_state(state, self.quantity))
        return self.wire.measurement_bytes(state, J)

    def farewell(self) -> str:
        dropped = self.sensor.dropped_count
        return 'vehicle gone; sensor exiting' + (f'; {dropped} measurements dropped'
                                                 if dropped else '')


def main(argv: list[str] | None = None) -> None:
    run_relay(SensorNode, NODE_NAME, argv)


if __name__ == '__main__':
    main()
