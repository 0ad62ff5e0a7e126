"""The guidance node: /bird/state in, /guidance/command (the roll-rate command) out.

Every state is answered at once by one command (JointState name [phi, phase, cycle], velocity
[u_phi in rad/s, 0, 0], position [the bank target in rad, the phase, the cycles completed],
the state's stamp): soaring_guidance.law, flown from the first state's heading on. A state with
a value it cannot read (missing, NaN, inf) is answered with roll rate 0 (the bank held) and
leaves the law's memory as it was; the count is said on exit. It reads
only what a bird or a UAV senses (its heading against the wind, bank, height, airspeed, flight
path angle, load factor), by name from /bird/state.

With the cycle ESC on (``cycle_esc``, soaring_guidance.cycle_esc), it also sets the top bank
and the held C_L once per cycle, and commands the C_L rate toward the held C_L (the command's
``C_L`` velocity; the ESC node then holds C_L); it reads C_L by name from /bird/state.

Parameters: soaring_guidance.law.GUIDANCE_SETTINGS, cycle_esc.CYCLE_ESC_SETTINGS, the
vehicle's roll and C_L limits (``phi_max_deg``, ``roll_rate_max_degps``, ``CL_min``,
``CL_max``: the launcher gives the vehicle's own) and the link QoS; ``guidance_node --help``
lists them. The node exits once the vehicle has left the graph.
"""

from __future__ import annotations

import math

from soaring_common.contract import GUIDANCE_TOPIC, STATE_TOPIC
from soaring_common.hop import InputMessage
from soaring_common.relay import RelayNode, run_relay
from soaring_common.settings import Setting

from .cycle_esc import CYCLE_ESC_SETTINGS, cycle_esc_params
from .law import GUIDANCE_SETTINGS, guidance_params
from .messages import GuidanceWire, sensed_CL, sensed_values, state_time_s
from .navigator import Navigator

NODE_NAME = 'guidance'
LIMIT_SETTINGS = (
    Setting(name='phi_max_deg', kind=float, default=75.0, unit='deg', low=0.0, low_open=True,
            high=90.0, doc='the vehicle\'s largest bank'),
    Setting(name='roll_rate_max_degps', kind=float, default=90.0, unit='deg/s', low=0.0,
            low_open=True, doc='the vehicle\'s largest roll rate'),
    Setting(name='CL_min', kind=float, default=0.0, doc='the vehicle\'s least C_L'),
    Setting(name='CL_max', kind=float, default=1.5, doc='the vehicle\'s largest C_L'),
)
SETTINGS = (*GUIDANCE_SETTINGS.values(), *CYCLE_ESC_SETTINGS.values(), *LIMIT_SETTINGS)
SUMMARY = ('answers each /bird/state with one roll-rate command on /guidance/command: the '
           'phases of a dynamic-soaring cycle')


class GuidanceNode(RelayNode):
    """One roll-rate command per state, stamped with the state's time."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME, input_topic=STATE_TOPIC, output_topic=GUIDANCE_TOPIC,
                         settings=SETTINGS, role='guidance')
        values = self.parameters
        self.params = guidance_params(values, phi_max_deg=values['phi_max_deg'],
                                      roll_rate_max_degps=values['roll_rate_max_degps'])
        seeker = cycle_esc_params(values, CL_min=values['CL_min'], CL_max=values['CL_max'],
                                  phi_max_deg=values['phi_max_deg'])
        self.guide = Navigator(self.params, seeker)
        self.held = 0
        self.wire = GuidanceWire(seeking=self.guide.seeks)

    def respond(self, state: InputMessage) -> bytes:
        sensed = sensed_values(state)
        CL = sensed_CL(state) if self.guide.seeks else 0.0
        if not (all(math.isfinite(v) for v in sensed) and math.isfinite(CL)):
            # a state it cannot read: the bank and C_L held (rates 0), the memory untouched
            self.held += 1
            return self.wire.command_bytes(state, 0.0, sensed[1], self.guide.phase,
                                           self.guide.cycle, (0.0, math.nan, math.nan))
        nav = self.guide.command(state_time_s(state), *sensed, CL)
        return self.wire.command_bytes(state, nav.u_phi_radps, nav.phi_target_rad,
                                       self.guide.phase, self.guide.cycle,
                                       (nav.u_CL_per_s, nav.CL_set, nav.top_bank_set_rad))

    def farewell(self) -> str:
        cycles = self.guide.cycle
        held = f'; {self.held} unreadable states were held' if self.held else ''
        return f'vehicle gone; guidance exiting after {cycles} cycles{held}'


def main(argv: list[str] | None = None) -> None:
    run_relay(GuidanceNode, NODE_NAME, SETTINGS, SUMMARY, argv)


if __name__ == '__main__':
    main()
