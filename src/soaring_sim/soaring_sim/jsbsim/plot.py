"""The comparison figure: the same climb flown by the point mass and by the JSBSim aircraft;
the energy panel shows each vehicle's three flights (ESC, dither alone, constant C_L), the
others the ESC flights; the last row, the two drag polars (the point mass's C_D0 + k C_L^2 and
the one JSBSim computes, soaring_sim.jsbsim.polar) and JSBSim's lift curve with the angles of
attack and C_L the ESC climb flew, over every angle it reached. Colour is the vehicle in every
panel; line style tells the rest (the part flown, as in every figure: soaring_sim.figures;
C_L target against flown, alpha against elevator). The energy panel's title gives what the
ESC's feedback adds over its dither alone, which the curves alone may not show."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from soaring_sim.core.ablation import PART_LABELS
from soaring_sim.core.model import Airframe
from soaring_sim.figures import ABLATION_STYLES, ABLATION_TEXT
from soaring_sim.jsbsim.compare import Flights, inner_loop_of
from soaring_sim.jsbsim.polar import jsbsim_polar

VEHICLE_COLOURS = ('tab:blue', 'tab:orange')
PANELS = [('t (s)', 'E - E0 (J)'), ('t (s)', 'C_L: flown (wide), target (dashed)'),
          ('t (s)', 'alpha, elevator (deg)'), ('t (s)', 'load factor n'),
          ('y upwind (m)', 'z (m)'), ('x across wind (m)', 'y upwind (m)'),
          ('C_D', 'C_L'), ('alpha (deg)', 'C_L')]
DRAG_POLAR_ALPHA_MAX_DEG = 20.0
"""The drag polar up to this angle of attack (past the stall, before C_D runs away)."""
LIFT_CURVE_ALPHA_DEG = (-6.0, 30.0)
"""The lift curve's angles of attack, widened to every angle the ESC climb flew."""
ANGLE_STYLES = {'alpha_rad': ('-', 'alpha'), 'elevator_rad': ('-.', 'elevator')}
"""Line style and name of each angle of the JSBSim inner loop."""


def plot_comparison(flights: Flights, path: Path, airframe: Airframe, aircraft: str) -> Path:
    """Energy of all flights; C_L flown (wide, pale) under its target (dashed, on top), alpha
    (solid) and elevator (dash-dot) of the vehicles that report them, load factor, the path
    of the ESC flights; the polars of the point mass (``airframe``) and of JSBSim's
    ``aircraft``, and its lift curve under the climb; one colour per vehicle throughout."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 13))
    axes = fig.subplots(4, 2)
    _polars(axes[3], airframe, aircraft, flights)
    for i, (colour, (name, parts)) in enumerate(zip(VEHICLE_COLOURS, flights.items(),
                                                    strict=False)):
        for part, tr in parts.items():
            E = tr.column('E')
            axes[0, 0].plot(tr.t_s, E - E[0], ABLATION_STYLES[part], color=colour,
                            label=f'{name} {PART_LABELS[part]}: {E[-1] - E[0]:.1f} J')
        tr = parts['esc']
        inner, t = inner_loop_of(tr), tr.t_s
        axes[0, 1].plot(t, inner['C_L_flown'], color=colour, lw=4, alpha=0.35,
                        label=f'{name} flown')
        # interleaved dashes: where the two targets coincide both colours still show
        axes[0, 1].plot(t, inner['C_L_target'], ls=(4 * i, (4, 4)), color=colour, lw=1.4,
                        zorder=3, label=f'{name} target')
        for key, (style, angle) in ANGLE_STYLES.items():
            if key in inner:
                axes[1, 0].plot(t, np.degrees(inner[key]), style, color=colour,
                                label=f'{name} {angle}')
        axes[1, 1].plot(t, tr.column('n'), color=colour, label=name)
        axes[2, 0].plot(tr.x[:, 1], tr.x[:, 2], color=colour, label=name)
        axes[2, 1].plot(tr.x[:, 0], tr.x[:, 1], color=colour, label=name)
    for ax, (x_label, y_label) in zip(axes.flat, PANELS, strict=True):
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.grid(True)
        ax.legend(fontsize=7)
    axes[0, 0].set_title(f'{ABLATION_TEXT}\n{_feedback_text(flights)}', fontsize=9)
    axes[1, 0].set_title('alpha (solid), elevator (dash-dot)', fontsize=9)
    low, high = axes[0, 1].get_ylim()  # head room: the legend above the curves, not on them
    axes[0, 1].set_ylim(low, high + 0.4 * (high - low))
    axes[0, 1].legend(fontsize=7, ncol=2, loc='upper center')
    fig.suptitle('The same climb and ESC: point mass against JSBSim (other panels: the ESC '
                 'flights; last row: the drag polars\nand JSBSim\'s lift curve under the '
                 'angles of attack and $C_L$ of the ESC climb)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def _feedback_text(flights: Flights) -> str:
    """What each vehicle's ESC gains over its dither alone, in J, in words."""
    gains = []
    for name, parts in flights.items():
        esc, dither = (parts[p].column('E') for p in ('esc', 'dither'))
        gains.append(f'{name} {(esc[-1] - esc[0]) - (dither[-1] - dither[0]):+.1f} J')
    return f'ESC minus dither alone: {", ".join(gains)}'


def _polars(axes, airframe: Airframe, aircraft: str, flights: Flights) -> None:
    """The two drag polars, and JSBSim's lift curve under the (alpha, C_L) the ESC climb flew,
    over every angle of attack it reached."""
    inners = [inner_loop_of(parts['esc']) for parts in flights.values()]
    flown = [float(np.degrees(np.min(i['alpha_rad']))) for i in inners if 'alpha_rad' in i]
    low = min([LIFT_CURVE_ALPHA_DEG[0], *(a - 2.0 for a in flown)])
    alphas = np.arange(np.floor(low), LIFT_CURVE_ALPHA_DEG[1] + 0.25, 0.5)
    polar = jsbsim_polar(aircraft, alphas)
    CL = np.linspace(0.0, 1.5, 61)
    axes[0].plot(airframe.CD0 + airframe.k_induced * CL * CL, CL, color=VEHICLE_COLOURS[0],
                 lw=3, alpha=0.5, label=f'point mass {airframe.name}: C_D0 {airframe.CD0:g}, '
                 f'e {airframe.oswald_e:g}')
    drag = polar[polar[:, 0] <= DRAG_POLAR_ALPHA_MAX_DEG]
    axes[0].plot(drag[:, 2], drag[:, 1], '.-', color=VEHICLE_COLOURS[1], ms=3,
                 label=f'JSBSim {aircraft} (from its forces, alpha up to '
                       f'{DRAG_POLAR_ALPHA_MAX_DEG:g} deg)')
    axes[1].plot(polar[:, 0], polar[:, 1], color=VEHICLE_COLOURS[1], label='JSBSim lift curve')
    for name, parts in flights.items():
        inner = inner_loop_of(parts['esc'])
        if 'alpha_rad' in inner:
            axes[1].plot(np.degrees(inner['alpha_rad']), inner['C_L_flown'], '.', ms=2,
                         color='black', label=f'{name} ESC climb')
