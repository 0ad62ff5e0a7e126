"""The controllers of a flight of cycles, each one switch away (``soaring soar --controller``):
what each sets of the ESC's two channels and of the guidance. The guidance always flies the
phases; the controllers differ in C_L and in what they add to the roll.

- ``constant``: C_L held at C_L0 (no ESC);
- ``esc``: the paper's C_L law (the regime's gains), never reset, through every phase;
- ``dither``: the C_L law's dither alone (a1 = 0: its feedback removed);
- ``roll-esc``: the roll-angle ESC of Pokhrel & Eisa 2023 (ROLL_ESC_GAINS, added to the
  guidance's roll rate), C_L held;
- ``both``: the C_L law and the roll ESC together;
- ``schedule``: C_L held and the guidance's bank replaced by the bank a ``constant`` flight of
  the same settings flew, as a function of the clock (soar.schedule): the roll schedule held
  fixed, no sensing;
- ``cycle-esc``: the cycle-scale ESC (soaring_guidance.cycle_esc) seeking the held C_L and the
  top bank once per cycle, from C_L0 and top_bank_deg;
- ``cycle-perturbation``: its perturbations alone (its gains 0: the feedback removed).
"""

from __future__ import annotations

from typing import Any

from soaring_sim.core.paper_reading import DEFAULT_REGIME, esc_regime

CONTROLLERS = ('constant', 'esc', 'dither', 'roll-esc', 'both', 'schedule', 'cycle-esc',
               'cycle-perturbation')
ROLL_ESC_GAINS: dict[str, float] = {'roll_omega_radps': 10.0, 'roll_a1': 0.005,
                                    'roll_a2': 0.05}
"""The roll ESC's first tuning, at the paper's dither frequency: a roll-rate dither of
sqrt(10) 0.05 = 0.16 rad/s (a bank swing of about 0.9 deg) and a J-weighted one a tenth of the
C_L law's (J_edot is metres per second, a roll rate radians per second)."""
OFF = {'a1': 0.0, 'a2': 0.0}
CYCLE_ESC = {'cycle_esc': 'CL0+top_bank'}
CYCLE_OFF = {'cycle_esc': 'off'}
ROLL_OFF = {'roll_a1': 0.0, 'roll_a2': 0.0}


def controller_settings(name: str, regime: str = DEFAULT_REGIME) -> dict[str, Any]:
    """The settings controller ``name`` (CONTROLLERS) sets, the C_L law's gains from the ESC
    regime ``regime`` (paper_reading.ESC_REGIMES); ``schedule``'s held bank is added by
    soar.schedule.held_schedule once its reference is flown."""
    gains = {k: v for k, v in esc_regime(regime).gains.items()
             if k in ('omega_radps', 'a1', 'a2', 'dither_phase_deg')}
    table: dict[str, dict[str, Any]] = {
        'constant': OFF | ROLL_OFF | CYCLE_OFF,
        'esc': gains | ROLL_OFF | CYCLE_OFF,
        'dither': gains | {'a1': 0.0} | ROLL_OFF | CYCLE_OFF,
        'roll-esc': OFF | ROLL_ESC_GAINS | CYCLE_OFF,
        'both': gains | ROLL_ESC_GAINS | CYCLE_OFF,
        'schedule': OFF | ROLL_OFF | CYCLE_OFF,
        'cycle-esc': OFF | ROLL_OFF | CYCLE_ESC,
        'cycle-perturbation': OFF | ROLL_OFF | CYCLE_ESC | {'cycle_esc_CL_gain': 0.0,
                                                            'cycle_esc_bank_gain_deg': 0.0},
    }
    if name not in table:
        raise ValueError(f'unknown controller {name!r} (known: {", ".join(CONTROLLERS)})')
    return dict(table[name])


ABLATIONS: dict[str, tuple[str, ...]] = {
    'constant': ('schedule',),
    'esc': ('dither', 'constant'),
    'dither': ('constant',),
    'roll-esc': ('constant',),
    'both': ('esc', 'roll-esc', 'constant'),
    'schedule': ('constant',),
    'cycle-esc': ('cycle-perturbation', 'constant'),
    'cycle-perturbation': ('constant',),
}
"""What each controller is compared with, to say what its parts contribute: each is the
controller with one part taken away (the feedback, the dither, a channel, the sensing)."""
