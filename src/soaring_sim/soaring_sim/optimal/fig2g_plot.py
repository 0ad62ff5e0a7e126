"""The Fig. 2g layout: E(t) above C_L(t) for each t_f_max of one reading, the ESC climb overlaid.

Each optimum's legend entry gives t_f_max, the solve time t_comp, delta_E and the C_L range;
a vertical dotted line marks the ESC's t_f. The legend sits below both panels, off every curve
(the longest bounds run to the right edge), and the reading's summary is set in math text.
"""

from __future__ import annotations

import re
from pathlib import Path

from matplotlib import colormaps
from matplotlib.figure import Figure

from soaring_sim.optimal.fig2g import Fig2gStudy
from soaring_sim.optimal.readings import get_reading

MATH_WORDS = ((r'\bt_f_max\b', r'$t_{f,max}$'), (r'\bt_f\b', r'$t_f$'),
              (r'\bCL_min\b', r'$C_{L,min}$'), (r'\bCL_max\b', r'$C_{L,max}$'),
              (r'\bC_L\b', r'$C_L$'))
"""The names of a reading's summary (readings.Reading.summary) and their math text."""


def math_text(text: str) -> str:
    """``text`` with its t_f_max, t_f, CL_min, CL_max and C_L in math text, as the rest of
    the figure writes them."""
    for word, math in MATH_WORDS:
        text = re.sub(word, lambda _match, math=math: math, text)
    return text


def plot_fig2g(study: Fig2gStudy, path: Path, reading: str | None = None) -> Path:
    """Write the figure of ``reading`` (default: the first reading of the study) to ``path``."""
    reading = next(iter(study.optima)) if reading is None else reading
    optima = study.optima[reading]
    fig = Figure(figsize=(8.0, 8.2), constrained_layout=True)
    ax_e, ax_c = fig.subplots(2, 1, sharex=True)
    colors = colormaps['viridis']
    count = max(1, len(optima) - 1)
    esc_t_f = study.esc.t_f_s
    for i, optimum in enumerate(optima):
        s = optimum.solution
        star = '*' if abs(optimum.t_f_max_s - esc_t_f) < 1e-12 else ''
        label = (f'$t_{{f,max}}$ = {optimum.t_f_max_s:.3g} s{star}: $t_{{comp}}$ '
                 f'{s.solve_s:.2f} s, $\\Delta E$ {optimum.delta_E_J:.1f} J, '
                 f'$C_L$ {optimum.CL.max():.2f}/{optimum.CL.min():.2f}'
                 + ('' if s.success else f' ({s.status})'))
        # later (longer-bound) curves thinner, so identical optima stay visible
        style = dict(color=colors(0.85 * i / count), lw=3.2 - 2.0 * i / count,
                     ls=':' if star else '-', zorder=3 if star else 2)
        ax_e.plot(s.t_s, optimum.E_J, label=label, **style)
        ax_c.plot(s.t_s, optimum.CL, **style)
    esc = study.esc
    CL = esc.trajectory.x[:, -1]
    esc_label = (f'ESC $J_{{\\dot e}}$ ({esc.wall_s:.2f} s wall): $\\Delta E$ '
                 f'{esc.delta_E_J:.1f} J, $C_L$ {CL.max():.2f}/{CL.min():.2f}')
    ax_e.plot(esc.trajectory.t_s, esc.E_J, color='tab:red', lw=1.2, label=esc_label)
    ax_c.plot(esc.trajectory.t_s, CL, color='tab:red', lw=0.9)
    for ax in (ax_e, ax_c):
        ax.axvline(esc_t_f, color='tab:red', ls=':', lw=1.0)
        ax.grid(alpha=0.3)
    c = study.config
    ax_c.axhline(c.CL_min, color='grey', lw=0.8, ls='--')
    ax_c.axhline(c.CL_max, color='grey', lw=0.8, ls='--')
    ax_e.set_ylabel('E (J)')
    ax_c.set_ylabel('$C_L$')
    ax_c.set_xlabel('t (s)')
    fig.legend(*ax_e.get_legend_handles_labels(), fontsize=7, ncol=2, loc='outside lower center',
               title='$t_{f,max}$: $t_{comp}$, $\\Delta E$, $C_{L,max}$/$C_{L,min}$',
               title_fontsize=7)
    ax_e.set_title(f'(g) {c.species}, $\\phi$ = {c.phi_deg:g}°: direct collocation (CasADi + '
                   f'IPOPT) for several $t_{{f,max}}$ (* = ESC $t_f$, red dotted line)\n'
                   f'reading "{reading}": {math_text(get_reading(reading).summary)}; dashed: '
                   f'$C_L$ in [{c.CL_min:g}, {c.CL_max:g}]', fontsize=9)
    fig.savefig(path, dpi=120)
    return path
