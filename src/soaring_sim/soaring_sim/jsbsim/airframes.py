"""The point-mass Airframe of a JSBSim glider, read and fitted from its model XML.

Mass and wing area are the XML's ``emptywt`` and ``wingarea`` (the area JSBSim's coefficients
multiply, so L = qbar S C_L holds in both models). The drag polar is fitted: along the trimmed
line (pitch moment zero: delta_e = -(Cm_alpha/Cm_de) alpha, so the elevator's lift is counted),
C_L(alpha) and C_D(alpha) are read from the LIFT and DRAG tables, and C_D = C_D0 + k C_L^2 is
fitted by least squares over the climb's C_L range. AR is the XML's span^2 / area; the Oswald
factor is whatever makes 1/(pi AR e) equal the fitted k. For minisgs the XML's area, 42.23 ft^2,
is 9.3 times span x chord (8 ft x 0.568 ft), so span^2/area is 1.5 and e comes out near 3: not a
physical span efficiency, only k in the project's parameters (the model uses the product AR e).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from soaring_sim.core.model import Airframe
from soaring_sim.jsbsim.aircraft import FT_M, aircraft_xml

LB_KG = 0.45359237
FIT_CL_RANGE = (0.3, 1.0)
"""C_L range of the drag-polar fit: the climbs' C_L, below the table's stall (C_L 1.26)."""


@dataclass(frozen=True, kw_only=True)
class PolarFit:
    """The fitted polar and how well it fits."""

    airframe: Airframe
    k_induced: float
    rms_CD: float
    """root-mean-square residual of the fitted C_D over the fit range"""


def _table(root: ET.Element, function_name: str) -> tuple[np.ndarray, np.ndarray]:
    """The 1-D table inside the aerodynamic function ``function_name`` (columns x, y)."""
    for fn in root.iter('function'):
        if fn.get('name') == function_name:
            data = np.array(fn.find('.//tableData').text.split(), dtype=float).reshape(-1, 2)
            return data[:, 0], data[:, 1]
    raise ValueError(f'no table {function_name!r} in the aircraft XML')


def _value(root: ET.Element, function_name: str) -> float:
    """The constant factor of the aerodynamic function ``function_name``."""
    for fn in root.iter('function'):
        if fn.get('name') == function_name:
            return float(fn.find('.//value').text)
    raise ValueError(f'no function {function_name!r} in the aircraft XML')


def identify_minisgs_like(name: str = 'minisgs') -> PolarFit:
    """Mass, area, AR from the XML of ``name`` and C_D0, e fitted along its trimmed polar
    (an aircraft whose aerodynamics are laid out as minisgs': CLwbh, CLDe, CDo, CDwbh, Cmalpha,
    Cmde)."""
    root = ET.parse(aircraft_xml(name)).getroot()
    metrics = root.find('metrics')
    S_m2 = float(metrics.find('wingarea').text) * FT_M**2
    b_m = float(metrics.find('wingspan').text) * FT_M
    m_kg = float(root.find('mass_balance/emptywt').text) * LB_KG
    alpha_CL, CL_table = _table(root, 'aero/coefficient/CLwbh')
    alpha_CD, CD_table = _table(root, 'aero/coefficient/CDwbh')
    trim = -_value(root, 'aero/coefficient/Cmalpha') / _value(root, 'aero/coefficient/Cmde')
    alpha = np.linspace(alpha_CL[0], alpha_CL[np.argmax(CL_table)], 400)
    CL = np.interp(alpha, alpha_CL, CL_table) + _value(root, 'aero/coefficient/CLDe') * (
        -trim * alpha)
    CD = _value(root, 'aero/coefficient/CDo') + np.interp(alpha, alpha_CD, CD_table)
    keep = (CL >= FIT_CL_RANGE[0]) & (CL <= FIT_CL_RANGE[1])
    design = np.column_stack([np.ones(keep.sum()), CL[keep] ** 2])
    (CD0, k), *_ = np.linalg.lstsq(design, CD[keep], rcond=None)
    AR = b_m * b_m / S_m2
    airframe = Airframe(name=name, m_kg=m_kg, S_m2=S_m2, AR=AR, CD0=float(CD0),
                        oswald_e=float(1.0 / (math.pi * AR * k)))
    rms = float(np.sqrt(np.mean((design @ np.array([CD0, k]) - CD[keep]) ** 2)))
    return PolarFit(airframe=airframe, k_induced=float(k), rms_CD=rms)
