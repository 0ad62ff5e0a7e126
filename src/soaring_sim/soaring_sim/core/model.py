"""Point-mass soaring model of Martini, Kunwar & Eisa (2026), eq. (1)-(5), in SI units.

Every function works on one state (shape ``(8,)``) or a batch (shape ``(8, N)``): the state
index is the first axis, so ``x[Z]`` is a scalar or a length-N array with the same code.

``state_derivative``, ``wind_rate_mps2``, ``energy_rate_mps``, ``ground_velocity_rows`` and
``LogWind.speed_mps``/``rate_mps2`` take a math namespace ``xp`` (default ``NUMPY_MATH``), so the
same equations also run on Python floats (``SCALAR_MATH``, for one state: the step of the
dynamics node) and build symbolic expressions for the optimal-control baseline
(``soaring_sim.optimal.casadi_math.CASADI_MATH``); ``lift_drag_N``, ``load_factor`` and
``total_energy_J`` are plain arithmetic and need none.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

G_MPS2 = 9.81
RHO_KGPM3 = 1.24
CD0 = 0.02
OSWALD_E = 0.9

STATE_NAMES: tuple[str, ...] = ('x', 'y', 'z', 'V_a', 'gamma', 'psi', 'phi', 'C_L')
"""State order; angles in rad, positions in m, airspeed in m/s."""
X, Y, Z, VA, GAMMA, PSI, PHI, CL = range(8)
N_STATES = len(STATE_NAMES)


@dataclass(frozen=True, kw_only=True)
class MathNamespace:
    """The few elementwise functions the model needs, and how it assembles a state derivative.

    ``stack_state(rows, like)`` builds the derivative from its 8 rows (scalars broadcast) in the
    type and shape of the state ``like``.
    """

    sin: Callable[[Any], Any]
    cos: Callable[[Any], Any]
    log: Callable[[Any], Any]
    sqrt: Callable[[Any], Any]
    maximum: Callable[[Any, Any], Any]
    asarray: Callable[[Any], Any]
    stack_state: Callable[[Sequence[Any], Any], Any]


def _numpy_stack_state(rows: Sequence[Any], like: FloatArray) -> FloatArray:
    dx = np.empty_like(like)
    dx[X], dx[Y], dx[Z], dx[VA], dx[GAMMA], dx[PSI], dx[PHI], dx[CL] = rows  # unrolled: fast
    return dx


NUMPY_MATH = MathNamespace(sin=np.sin, cos=np.cos, log=np.log, sqrt=np.sqrt, maximum=np.maximum,
                           asarray=np.asarray, stack_state=_numpy_stack_state)
"""The default namespace: numpy on one state or a batch."""


def _scalar_maximum(a: float, b: float) -> float:
    return b if b > a else a  # a NaN ``a`` comes through, as with np.maximum


def _scalar_stack_state(rows: Sequence[float], like: Any) -> list[float]:
    return list(rows)


SCALAR_MATH = MathNamespace(sin=math.sin, cos=math.cos, log=math.log, sqrt=math.sqrt,
                            maximum=_scalar_maximum, asarray=float, stack_state=_scalar_stack_state)
"""Python floats, for one state given as a list (``x.tolist()``): the same IEEE double arithmetic
as numpy, several times faster than numpy on a single state of shape (8,). Where numpy returns
inf or NaN, ``math`` raises one of SCALAR_MATH_ERRORS instead."""
SCALAR_MATH_ERRORS = (ArithmeticError, ValueError)


def on_one_state(rows_of: Callable[..., Sequence[float]], x: FloatArray, n_rows: int,
                 *args: Any) -> FloatArray:
    """``rows_of(x, *args, xp=SCALAR_MATH)`` for one state ``x`` of shape (8,), worked out on its
    Python floats, as a float64 array of ``n_rows``; NaN rows where math raises (where numpy
    would have given inf or NaN)."""
    try:
        return np.array(rows_of(x.tolist(), *args, xp=SCALAR_MATH), dtype=np.float64)
    except SCALAR_MATH_ERRORS:
        return np.full(n_rows, np.nan)


@dataclass(frozen=True, kw_only=True)
class Airframe:
    """Mass and wing geometry of one bird or vehicle."""

    name: str
    m_kg: float
    S_m2: float
    AR: float
    CD0: float = CD0
    oswald_e: float = OSWALD_E

    @property
    def k_induced(self) -> float:
        """Induced-drag factor 1/(pi AR e)."""
        return 1.0 / (np.pi * self.AR * self.oswald_e)


@dataclass(frozen=True, kw_only=True)
class LogWind:
    """Logarithmic shear W(z) = VW_ref ln(z/h0)/ln(z_ref/h0), blowing toward -y."""

    VW_ref_mps: float
    z_ref_m: float
    h0_m: float
    shear_scale_mps: Any = field(init=False, repr=False, compare=False)
    """VW_ref / ln(z_ref/h0), the wind gained per e-fold of height (per climb when the
    settings are arrays of a batch; else a Python float, so that SCALAR_MATH stays on floats);
    worked out once here, not in every wind speed and rate."""

    def __post_init__(self) -> None:
        scale = self.VW_ref_mps / np.log(self.z_ref_m / self.h0_m)
        object.__setattr__(self, 'shear_scale_mps',
                           float(scale) if np.ndim(scale) == 0 else scale)

    def speed_mps(self, z_m: FloatArray | float, xp: MathNamespace = NUMPY_MATH) -> FloatArray:
        """Wind speed W at height z (z is clipped to h0, below which the log law is void)."""
        return self.shear_scale_mps * xp.log(xp.maximum(z_m, self.h0_m) / self.h0_m)

    def rate_mps2(self, z_m: FloatArray | float, zdot_mps: FloatArray | float,
                  xp: MathNamespace = NUMPY_MATH) -> FloatArray:
        """Wind rate Wdot = VW_ref zdot / (z ln(z_ref/h0)) seen by a body moving at zdot; 0 at
        and below h0, where ``speed_mps`` holds W at 0 (the rate of the wind the body meets)."""
        z = xp.maximum(z_m, self.h0_m)
        return self.shear_scale_mps * xp.asarray(zdot_mps) / z * ((z - self.h0_m) > 0.0)


def lift_drag_N(
    x: FloatArray, airframe: Airframe, rho_kgpm3: float = RHO_KGPM3
) -> tuple[FloatArray, FloatArray]:
    """Lift and drag in N, eq. (3) (arithmetic only: any backend; squares as products, which
    are exact in every backend, where ``** 2`` on a Python float may round differently)."""
    q_S = 0.5 * rho_kgpm3 * (x[VA] * x[VA]) * airframe.S_m2
    lift = q_S * x[CL]
    drag = q_S * (airframe.CD0 + airframe.k_induced * (x[CL] * x[CL]))
    return lift, drag


def wind_rate_mps2(x: FloatArray, wind: LogWind, xp: MathNamespace = NUMPY_MATH) -> FloatArray:
    """Wdot along the trajectory, from the state alone."""
    zdot = x[VA] * xp.sin(x[GAMMA])
    return wind.rate_mps2(x[Z], zdot, xp)


def state_derivative(
    x: FloatArray,
    u_phi_radps: FloatArray | float,
    u_CL_per_s: FloatArray | float,
    airframe: Airframe,
    wind: LogWind,
    g_mps2: float = G_MPS2,
    rho_kgpm3: float = RHO_KGPM3,
    xp: MathNamespace = NUMPY_MATH,
) -> FloatArray:
    """Right-hand side xdot = f(x) + b1 u1 + b2 u2 of eq. (1)-(2), in the math namespace ``xp``
    (pass g, rho and xp by keyword; numba cannot bind keyword-only arguments)."""
    phi = x[PHI]
    return rolled_state_derivative(x, xp.cos(phi), xp.sin(phi), u_phi_radps, u_CL_per_s,
                                   airframe, wind, g_mps2, rho_kgpm3, xp)


def rolled_state_derivative(
    x: FloatArray,
    cos_phi: FloatArray | float,
    sin_phi: FloatArray | float,
    u_phi_radps: FloatArray | float,
    u_CL_per_s: FloatArray | float,
    airframe: Airframe,
    wind: LogWind,
    g_mps2: float = G_MPS2,
    rho_kgpm3: float = RHO_KGPM3,
    xp: MathNamespace = NUMPY_MATH,
) -> FloatArray:
    """``state_derivative`` with the roll angle's cosine and sine given: where the roll rate is
    0 (the paper's climbs) every RK4 stage has the step's phi, so a caller may take them once
    per climb (the vector kernel does)."""
    va, gamma, psi = x[VA], x[GAMMA], x[PSI]
    m = airframe.m_kg
    lift, drag = lift_drag_N(x, airframe, rho_kgpm3)
    wdot = wind_rate_mps2(x, wind, xp)
    cos_g, sin_g = xp.cos(gamma), xp.sin(gamma)
    cos_p, sin_p = xp.cos(psi), xp.sin(psi)
    rows = (  # in STATE_NAMES order (a tuple: the compiled engine types it)
        va * cos_g * cos_p,  # x
        va * cos_g * sin_p - wind.speed_mps(x[Z], xp),  # y
        va * sin_g,  # z
        (-drag - m * g_mps2 * sin_g + m * wdot * cos_g * sin_p) / m,  # V_a
        (lift * cos_phi - m * g_mps2 * cos_g - m * wdot * sin_g * sin_p) / (m * va),  # gamma
        (lift * sin_phi + m * wdot * cos_p) / (m * va * cos_g),  # psi
        u_phi_radps,  # phi
        u_CL_per_s,  # C_L
    )
    return xp.stack_state(rows, x)


def specific_energy_m(x: FloatArray, g_mps2: float = G_MPS2) -> FloatArray:
    """Specific energy e = z + V_a^2/(2g), eq. (6), in m."""
    return x[Z] + (x[VA] * x[VA]) / (2.0 * g_mps2)


def energy_rate_mps(
    x: FloatArray, airframe: Airframe, wind: LogWind, g_mps2: float = G_MPS2,
    xp: MathNamespace = NUMPY_MATH,
) -> FloatArray:
    """edot = -D V_a/(m g) + V_a Wdot cos(gamma) sin(psi)/g, eq. (7), in m/s."""
    _, drag = lift_drag_N(x, airframe)
    return energy_rate_of_mps(x, drag, airframe.m_kg, wind_rate_mps2(x, wind, xp), g_mps2, xp)


def energy_rate_of_mps(x: FloatArray, drag_N: FloatArray, m_kg: FloatArray, wdot_mps2: FloatArray,
                       g_mps2: float = G_MPS2, xp: MathNamespace = NUMPY_MATH) -> FloatArray:
    """edot of eq. (7) for a body of mass ``m_kg`` meeting drag ``drag_N`` and the wind rate
    ``wdot_mps2``: the model's own drag above, or a six-degree-of-freedom vehicle's."""
    return (
        -drag_N * x[VA] / (m_kg * g_mps2)
        + x[VA] * wdot_mps2 * xp.cos(x[GAMMA]) * xp.sin(x[PSI]) / g_mps2
    )


def load_factor(x: FloatArray, airframe: Airframe, g_mps2: float = G_MPS2) -> FloatArray:
    """Load factor n = L/(m g)."""
    lift, _ = lift_drag_N(x, airframe)
    return lift / (airframe.m_kg * g_mps2)


def ground_velocity_rows(x: FloatArray, wind: LogWind,
                         xp: MathNamespace = NUMPY_MATH) -> tuple[Any, Any, Any]:
    """The inertial velocity components (xdot, ydot, zdot) in m/s."""
    cos_g = xp.cos(x[GAMMA])
    return (
        x[VA] * cos_g * xp.cos(x[PSI]),
        x[VA] * cos_g * xp.sin(x[PSI]) - wind.speed_mps(x[Z], xp),
        x[VA] * xp.sin(x[GAMMA]),
    )


def ground_velocity_mps(x: FloatArray, wind: LogWind) -> FloatArray:
    """Inertial velocity (xdot, ydot, zdot), shape (3,) or (3, N)."""
    return np.stack(ground_velocity_rows(x, wind))


def ground_speed_mps(x: FloatArray, wind: LogWind, xp: MathNamespace = NUMPY_MATH) -> FloatArray:
    """Magnitude of the inertial velocity, in m/s."""
    vx, vy, vz = ground_velocity_rows(x, wind, xp)
    return xp.sqrt(vx * vx + vy * vy + vz * vz)


def total_energy_J(x: FloatArray, airframe: Airframe, g_mps2: float = G_MPS2) -> FloatArray:
    """Total mechanical energy E = m g e in J."""
    return airframe.m_kg * g_mps2 * specific_energy_m(x, g_mps2)
