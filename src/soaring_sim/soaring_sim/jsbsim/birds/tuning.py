"""The inner-loop gains of each bird aircraft (a bird not listed flies these defaults with its
own trimmed elevator gain K_e).

The birds' short period lies near the ESC's 10 rad/s dither (WAN: about 8-12 rad/s over 15-21
m/s, lightly damped: Iyy is small against Cm_alpha q S c), so an elevator loop on the C_L error
alone rings there (measured on WAN with minisgs' k_p 4, k_i 10: the elevator beats from stop to
stop in a held glide). The birds' loops add a pitch damper (elevator per pitch rate) and a
longer lead on the commanded dC_L/dt. Chosen on a held glide at C_L 0.8 whose C_L target swings
by 0.1 at 10 rad/s, among k_p 0.1-0.4 rad, k_i 1-2 rad/s, lead 0.1-0.3 s and k_q 0.05-0.15 s:
the gains below make the flown C_L follow the target with gain 0.97 and a phase of -5 deg at
10 rad/s (rms error 10% of the swing's), hold glides at C_L 0.3-1.3 and stay off the elevator
stops (``soaring compare_vehicles --modes`` prints the figures of each bird).
"""

from __future__ import annotations

from soaring_sim.jsbsim.inner_loops import InnerLoopGains

BIRD_LOOP = {'tau_lead_s': 0.3, 'k_p_rad': 0.4, 'k_i_radps': 2.0, 'k_q_s': 0.15}
"""The birds' elevator-loop gains beside their own K_e (the bank hold is minisgs')."""


def bird_gains(K_e_per_rad: float) -> InnerLoopGains:
    """The inner loops of a bird whose trimmed elevator gain is ``K_e_per_rad``."""
    return InnerLoopGains(K_e_per_rad=K_e_per_rad, **BIRD_LOOP)
