"""The guidance's answer to one state: the phase law (soaring_guidance.law) and, when it
seeks, the cycle-scale ESC (soaring_guidance.cycle_esc) that sets the law's top bank and the
held C_L once per cycle. The guidance node, the in-process loop and a bag's replay all fly this
one class, so their commands agree.

The seeker is hosted here because the cycle's boundaries are the guidance's own: a seeker in
another process would have to join the guidance's cycle count to the states by stamp.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from .cycle_esc import CycleEscParams, CycleSeeker, specific_energy
from .law import GuidanceParams, Guide


@dataclass(frozen=True, kw_only=True)
class NavCommand:
    """The guidance's commands at one state: roll rate (rad/s) and bank target (rad); the C_L
    rate (1/s, 0 unless the seeker holds C_L) and the parameters the present cycle flies (the
    held C_L, NaN unless seeked; the top bank in rad)."""

    u_phi_radps: float
    phi_target_rad: float
    u_CL_per_s: float = 0.0
    CL_set: float = math.nan
    top_bank_set_rad: float = math.nan


class Navigator:
    """The phase law and its cycle ESC, one state at a time. Both start at the first state
    (its heading, unless ``psi0_rad`` is given; its C_L and energy for the seeker)."""

    def __init__(self, params: GuidanceParams, seeker: CycleEscParams | None = None, *,
                 psi0_rad: float | None = None) -> None:
        self.params = params
        self.seeker_params = seeker if seeker is not None and (
            seeker.seek_CL > 0.5 or seeker.seek_bank > 0.5) else None
        self.psi0_rad = psi0_rad
        self.guide: Guide | None = None
        self.seeker: CycleSeeker | None = None

    @property
    def seeks(self) -> bool:
        """Whether a cycle ESC flies (the commands then carry its parameters)."""
        return self.seeker_params is not None

    @property
    def phase(self) -> int:
        return self.guide.phase if self.guide is not None else 0

    @property
    def cycle(self) -> int:
        return self.guide.cycle if self.guide is not None else 0

    def command(self, t_s: float, psi: float, phi: float, z: float, V_a: float, gamma: float,
                n: float, CL: float = math.nan) -> NavCommand:
        """The commands at one sensed state (angles in rad; ``CL`` the sensed lift
        coefficient, needed only when C_L is seeked)."""
        if self.guide is None:
            self.guide = Guide(self.params, psi if self.psi0_rad is None else self.psi0_rad)
            if self.seeker_params is not None:
                self.seeker = CycleSeeker(self.seeker_params, CL, self.params.top_bank,
                                          specific_energy(z, V_a))
        before = self.guide.cycle
        u_phi, target = self.guide.command(t_s, psi, phi, z, V_a, gamma, n)
        if self.seeker is None:
            return NavCommand(u_phi_radps=u_phi, phi_target_rad=target)
        began = self.guide.cycle != before
        self.seeker.observe(t_s, z, V_a, began)
        if began and self.seeker_params.seek_bank > 0.5:
            self.guide.params = dataclasses.replace(self.guide.params,
                                                    top_bank=self.seeker.top_bank_rad)
        seeks_CL = self.seeker_params.seek_CL > 0.5
        return NavCommand(u_phi_radps=u_phi, phi_target_rad=target,
                          u_CL_per_s=self.seeker.lift_rate(CL) if seeks_CL else 0.0,
                          CL_set=self.seeker.CL if seeks_CL else math.nan,
                          top_bank_set_rad=self.seeker.top_bank_rad)
