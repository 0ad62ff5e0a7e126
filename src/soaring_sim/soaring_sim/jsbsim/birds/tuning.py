"""The inner-loop gains of each bird aircraft, beside its own trimmed elevator gain K_e.

The birds' short period lies near the ESC's 10 rad/s dither (WAN: 10.3 rad/s at C_L 0.8,
damping 0.41: Iyy is small against Cm_alpha q S c), so an elevator loop on the C_L error alone
rings there (measured on WAN with minisgs' k_p 4, k_i 10: the elevator beats from stop to stop
in a held glide). The birds' loops add a pitch damper (elevator per pitch rate) and a longer
lead on the commanded dC_L/dt. Each bird's gains were chosen on a held glide at C_L 0.8 whose
C_L target swings by 0.1 at 10 rad/s, as the rms tracking error over 4-8 s, among k_p 0.2, 0.4,
0.8 rad, k_i 1, 2, 4 rad/s, lead 0.2, 0.3, 0.4 s and k_q 0.1, 0.15, 0.2 s, with k_i then taken
at 4 rad/s, which costs at most 0.3% of the swing at 10 rad/s and follows the slower swings of
the ESC's feedback better (WAN at 1 rad/s: 13% against 36% with k_i 1). Each bird also holds its
glides at C_L 0.5 and 1.0 and flies its featured climb off the elevator stops
(``soaring compare_vehicles --species NAME`` prints its tracking).
"""

from __future__ import annotations

from soaring_sim.jsbsim.inner_loops import InnerLoopGains

BIRD_LOOPS = {
    'WAN': {'tau_lead_s': 0.4, 'k_p_rad': 0.8, 'k_i_radps': 4.0, 'k_q_s': 0.2},
    'BBA': {'tau_lead_s': 0.3, 'k_p_rad': 0.8, 'k_i_radps': 4.0, 'k_q_s': 0.1},
    'GHA': {'tau_lead_s': 0.3, 'k_p_rad': 0.8, 'k_i_radps': 4.0, 'k_q_s': 0.1},
    'WAN_b': {'tau_lead_s': 0.3, 'k_p_rad': 0.8, 'k_i_radps': 4.0, 'k_q_s': 0.1},
}
"""Per bird: the elevator loop's gains (the bank hold is minisgs')."""


def bird_gains(name: str, K_e_per_rad: float) -> InnerLoopGains:
    """The inner loops of bird ``name`` whose trimmed elevator gain is ``K_e_per_rad``."""
    return InnerLoopGains(K_e_per_rad=K_e_per_rad, **BIRD_LOOPS[name])
