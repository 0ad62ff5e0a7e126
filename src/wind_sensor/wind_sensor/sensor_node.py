"""The sensor: measures J_edot or J_Wdot from each /bird/state and publishes /sensor/measurement.

Parameters: ``objective`` (edot | wdot), ``noise_sigma`` (units of J: m/s for edot, m/s^2 for
Wdot), ``seed`` (int, seeds the noise). The node exits once the vehicle it measures is gone.
"""

from __future__ import annotations

import numpy as np
from sensor_msgs.msg import JointState

from soaring_common.contract import MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_common.relay import RelayNode, run_relay

from .measurement import MEASUREMENT_NAMES, SOURCE_QUANTITY, NoiseModel, check_objective, measure
from .messages import measurement_msg, quantity_from_state

NODE_NAME = 'wind_sensor'
DEFAULTS = {'objective': 'edot', 'noise_sigma': 0.0, 'seed': 0}
DOCS = {
    'objective': "'edot' (energy rate, m/s) or 'wdot' (wind shear rate, m/s^2)",
    'noise_sigma': 'standard deviation of additive Gaussian noise, units of J',
    'seed': 'seed of the noise generator (int >= 0)',
}


class SensorNode(RelayNode):
    """One measurement per state, stamped with the state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME, input_topic=STATE_TOPIC, output_topic=MEASUREMENT_TOPIC,
                         defaults=DEFAULTS, docs=DOCS)
        values = self.parameters
        self.objective = check_objective(str(values['objective']))
        self.noise = NoiseModel(sigma=float(values['noise_sigma']))
        if not isinstance(values['seed'], int) or values['seed'] < 0:
            raise ValueError(f"seed must be an integer >= 0, got {values['seed']!r}")
        self.rng = np.random.default_rng(values['seed'])
        self.quantity = SOURCE_QUANTITY[self.objective]
        self.name = MEASUREMENT_NAMES[self.objective]

    def respond(self, state: JointState) -> JointState:
        J = float(measure(quantity_from_state(state, self.quantity), self.noise, self.rng))
        return measurement_msg(state, self.name, J)

    def farewell(self) -> str:
        return 'vehicle gone; sensor exiting'


def main(argv: list[str] | None = None) -> None:
    run_relay(SensorNode, NODE_NAME, argv)


if __name__ == '__main__':
    main()
