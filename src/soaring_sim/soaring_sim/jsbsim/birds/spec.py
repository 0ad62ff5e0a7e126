"""One small spec per bird of the paper: every number of its JSBSim aircraft, each with its
source (the paper, a textbook formula, or a stated choice of the project).

From the paper (supplement Table 1 and its text; soaring_sim.core.species): mass m, wing area S
and aspect ratio AR; C_D0 = 0.02 and e = 0.9, so C_D = C_D0 + C_L^2/(pi AR e) exactly over the
attached-flow range; the C_L limit 1.5; rho = 1.24 kg/m^3 (JSBSim's air is biased to it).
Derived: span b = sqrt(AR S) and mean chord c = S/b.

Textbook formulas:
- lift-curve slope of the wing, Helmbold's (DATCOM's, unswept): a = 2 pi AR / (2 + sqrt(4 +
  (AR/kappa)^2)), kappa = 0.95 the section's slope over 2 pi (Raymer, Aircraft Design, eq. 12.6);
  the tail's by the same formula at its own aspect ratio;
- pitch, from a tail of volume V_H at arm l_t (Etkin & Reid, Dynamics of Flight, ch. 3 and 5):
  Cm_alpha = -a SM (static margin SM), Cm_q = -2 eta a_t V_H l_t/c, Cm_de = -eta a_t V_H (an
  all-moving tail); the tail's lift is left out of C_L (so C_L is the wing's and the polar is
  the paper's), its moment is not;
- roll damping by strip theory, Cl_p = -(a/12)(1 + 3 lambda)/(1 + lambda) for taper lambda, and
  the rate cross terms Cl_r = C_L/4, Cn_p = -C_L/8 (Etkin & Reid, ch. 5).

Choices of the project (birds have no published values of these): zero-lift angle -3 deg (a
cambered wing); the lift curve bends from C_L 1.3 to its maximum 1.5 and falls past it; static
margin 0.10; tail volume 0.30 at an arm of 2.5 chords, tail aspect ratio 3, tail efficiency
0.9, tail travel +-20 deg; taper 0.5; Cl_beta -0.05, Cn_beta 0.02 (a bird has no fin: a weak
weathercock), Cy_beta -0.3, Cn_r -0.05 per rad; wing-twist roll control Cl_da 0.25 with
adverse yaw Cn_da -0.02 per rad, travel +-15 deg; inertias from radii of gyration r_x = 0.14 b
(the wings' mass spread along the span), r_y = 0.04 b (a compact body), r_z^2 = r_x^2 + r_y^2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from soaring_sim.core.model import Airframe
from soaring_sim.core.species import SPECIES

KAPPA = 0.95
ALPHA_ZERO_LIFT_DEG = -3.0
CL_LINEAR_TO = 1.3
CL_LIMIT = 1.5
"""The paper's upper C_L limit: the maximum of the lift curve."""
STATIC_MARGIN = 0.10
TAIL_VOLUME = 0.30
TAIL_ARM_CHORDS = 2.5
TAIL_AR = 3.0
TAIL_EFFICIENCY = 0.9
TAPER = 0.5
ROLL_RADIUS_SPANS, PITCH_RADIUS_SPANS = 0.14, 0.04
ELEVATOR_TRAVEL_DEG, AILERON_TRAVEL_DEG = 20.0, 15.0
LATERAL = {'Cl_beta': -0.05, 'Cn_beta': 0.02, 'Cy_beta': -0.3, 'Cn_r': -0.05, 'Cl_da': 0.25,
           'Cn_da': -0.02}
"""Per rad: the lateral-directional derivatives the project chose (see the module text)."""
BIRDS = {'WAN': 'WAN_a', 'BBA': 'BBA', 'GHA': 'GHA', 'WAN_b': 'WAN_b'}
"""Aircraft name -> the species of soaring_sim.core.species it is built from."""


def lift_slope_per_rad(AR: float, kappa: float = KAPPA) -> float:
    """Helmbold's finite-wing lift-curve slope (unswept), 1/rad."""
    return 2.0 * math.pi * AR / (2.0 + math.sqrt(4.0 + (AR / kappa) ** 2))


@dataclass(frozen=True, kw_only=True)
class BirdSpec:
    """Everything the aircraft template needs, in SI units and radians."""

    name: str
    airframe: Airframe

    @property
    def span_m(self) -> float:
        return math.sqrt(self.airframe.AR * self.airframe.S_m2)

    @property
    def chord_m(self) -> float:
        return self.airframe.S_m2 / self.span_m

    @property
    def CL_alpha(self) -> float:
        return lift_slope_per_rad(self.airframe.AR)

    @property
    def tail_CL_alpha(self) -> float:
        return lift_slope_per_rad(TAIL_AR)

    @property
    def alpha_zero_lift_rad(self) -> float:
        return math.radians(ALPHA_ZERO_LIFT_DEG)

    @property
    def Cm_alpha(self) -> float:
        return -self.CL_alpha * STATIC_MARGIN

    @property
    def Cm_q(self) -> float:
        return -2.0 * TAIL_EFFICIENCY * self.tail_CL_alpha * TAIL_VOLUME * TAIL_ARM_CHORDS

    @property
    def Cm_de(self) -> float:
        return -TAIL_EFFICIENCY * self.tail_CL_alpha * TAIL_VOLUME

    @property
    def Cm_0(self) -> float:
        """Zero pitching moment at zero lift and zero elevator."""
        return self.Cm_alpha * -self.alpha_zero_lift_rad

    @property
    def K_e_per_rad(self) -> float:
        """Trimmed C_L per unit (negative) elevator, CL_alpha Cm_de / Cm_alpha, 1/rad."""
        return self.CL_alpha * self.Cm_de / self.Cm_alpha

    @property
    def Cl_p(self) -> float:
        return -(self.CL_alpha / 12.0) * (1.0 + 3.0 * TAPER) / (1.0 + TAPER)

    @property
    def inertia_kgm2(self) -> tuple[float, float, float]:
        """(Ixx, Iyy, Izz) from the radii of gyration."""
        m, b = self.airframe.m_kg, self.span_m
        r_x, r_y = ROLL_RADIUS_SPANS * b, PITCH_RADIUS_SPANS * b
        return m * r_x * r_x, m * r_y * r_y, m * (r_x * r_x + r_y * r_y)

    def lift_table(self) -> list[tuple[float, float]]:
        """(alpha rad, C_L): straight at CL_alpha to CL_LINEAR_TO, a parabola to CL_LIMIT, then
        falling to 1.0 at 10 deg past the maximum and 0.8 at 40 deg; and the mirror below."""
        a, a0 = self.CL_alpha, self.alpha_zero_lift_rad
        knee, top = a0 + CL_LINEAR_TO / a, self.alpha_stall_rad
        width = top - knee
        rows = [(math.radians(-40.0), -0.8), (a0 - 1.0 / a, -1.0)]
        rows += [(a0, 0.0), (knee, CL_LINEAR_TO)]
        for f in (0.25, 0.5, 0.75):
            da = f * width
            rows.append((knee + da, CL_LINEAR_TO + a * da - a * da * da / (2.0 * width)))
        rows += [(top, CL_LIMIT), (top + math.radians(10.0), 1.0), (math.radians(40.0), 0.8)]
        return rows

    @property
    def alpha_stall_rad(self) -> float:
        """The angle of attack of the maximum C_L: past the straight part, a parabola from the
        knee (slope CL_alpha) to the top (slope 0) raises C_L by CL_alpha w / 2 over its width w."""
        return (self.alpha_zero_lift_rad + CL_LINEAR_TO / self.CL_alpha
                + 2.0 * (CL_LIMIT - CL_LINEAR_TO) / self.CL_alpha)


def bird_spec(name: str) -> BirdSpec:
    """The spec of bird aircraft ``name`` (a key of BIRDS); ValueError naming the known."""
    if name not in BIRDS:
        raise ValueError(f'unknown bird aircraft {name!r} (known: {", ".join(BIRDS)})')
    airframe = SPECIES[BIRDS[name]]
    return BirdSpec(name=name, airframe=airframe)
