"""The birds' aircraft numbers against hand calculations from the paper's Table 1 and the
textbook formulas their spec names, and the file JSBSim loads."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import pytest

from soaring_sim.jsbsim.aircraft import FT_M, SLUG_KG, aircraft_xml, load_fdm
from soaring_sim.jsbsim.birds.spec import BIRDS, bird_spec, lift_slope_per_rad


def test_span_chord_and_lift_slope_by_hand() -> None:
    """WAN (a): m 8.73 kg, S 0.611 m^2, AR 15 (Table 1): b = sqrt(15 x 0.611) = 3.0274 m,
    c = 0.611 / 3.0274 = 0.20182 m; Helmbold at AR 15, kappa 0.95: 2 pi 15 / (2 + sqrt(4 +
    (15/0.95)^2)) = 94.248 / (2 + 15.915) = 5.2609 /rad (a 2-D section's 2 pi x 0.95 = 5.97
    as AR grows)."""
    wan = bird_spec('WAN')
    assert wan.span_m == pytest.approx(3.0274, abs=1e-4)
    assert wan.chord_m == pytest.approx(0.20182, abs=1e-5)
    assert wan.CL_alpha == pytest.approx(5.2609, abs=1e-3)
    assert lift_slope_per_rad(1e6) == pytest.approx(2 * math.pi * 0.95, rel=1e-4)


def test_the_lift_curve_tops_at_the_papers_limit() -> None:
    for name in BIRDS:
        table = bird_spec(name).lift_table()
        alphas = [a for a, _ in table]
        assert alphas == sorted(alphas)
        assert max(cl for _, cl in table) == pytest.approx(1.5)


def test_jsbsim_loads_the_written_file_with_the_papers_mass_and_area() -> None:
    for name, species in BIRDS.items():
        root = ET.parse(aircraft_xml(name)).getroot()
        assert root.get('name') == name
        fdm = load_fdm(name, 0.01)
        m = {'WAN_a': 8.73, 'BBA': 3.79, 'GHA': 3.79, 'WAN_b': 12.0}[species]
        S = {'WAN_a': 0.611, 'BBA': 0.356, 'GHA': 0.352, 'WAN_b': 0.84}[species]
        assert fdm['inertia/mass-slugs'] * SLUG_KG == pytest.approx(m, rel=1e-6)
        assert fdm['metrics/Sw-sqft'] * FT_M ** 2 == pytest.approx(S, rel=1e-6)
