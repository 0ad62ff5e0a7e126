"""sensitivity.png: each gain's sweep brackets the chosen value (marked), the axes carry the
gains' units, the title says the state each species flies from; on its canvas, nothing outside
its axes unmarked (tests/figure_checks.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from figure_checks import check_figure
from soaring_sim.core.paper_reading import fig2_config
from soaring_sim.studies.calibration.sensitivity_plot import plot_sensitivity

CHOSEN = {'omega_radps': 2.0, 'a1': 1.024, 'a2': 0.32}
"""A tuning whose omega (2 rad/s) lay below the old fixed sweep's 5-160 rad/s."""
STATE = {'VW_ref_mps': 14.0, 'z0_m': 2.5, 'V0_mps': 20.0, 'CL0': 1.0}
UNITS = {'omega_radps': 'omega_radps (rad/s)', 'a1': 'a1 (1/(units of J))',
         'a2': 'a2 (no unit)'}
"""The gains' units as their settings declare them (core/config.py, typed here)."""


def test_each_sweep_brackets_its_chosen_gain(tmp_path: Path, kept_figures) -> None:
    base = dataclasses.replace(fig2_config('WAN'), dt_s=0.01, **CHOSEN)
    plot_sensitivity(base, {'WAN': STATE}, tmp_path / 'sensitivity.png', species=('WAN',))
    (figure,) = kept_figures
    check_figure(figure)
    for ax, (name, chosen) in zip(figure.axes, CHOSEN.items(), strict=True):
        (edot, wdot, marked) = ax.get_lines()
        values = edot.get_xdata()
        assert min(values) < chosen < max(values), (name, values)
        assert list(marked.get_xdata()) == [chosen, chosen]  # the chosen value's line
        assert ax.get_xlabel() == UNITS[name]
    title = ' '.join(figure.texts[0].get_text().split())
    assert 'WAN VW_ref 14 m/s, z0 2.5 m, V0 20 m/s, C_L0 1' in title
    assert 'omega_radps 2, a1 1.024, a2 0.32' in title and 'phi = 10 deg' in title
