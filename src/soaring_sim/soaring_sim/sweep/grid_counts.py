"""What a sweep grid counts (combinations, simulations) beside the figures the paper states,
and where the two disagree, in words."""

from __future__ import annotations

from fractions import Fraction

from soaring_sim.sweep.config import SweepConfig


def count_lines(config: SweepConfig) -> list[str]:
    """How many combinations and simulations the grid gives, beside the paper's figures."""
    groups = config.groups()
    shape = ' x '.join(f'{a.n} {a.name}' for a in config.axes)
    lines = [f'{config.name}: {shape} = {config.combinations():,} combinations per '
             f'species-objective; {len(groups)} species-objective(s) '
             f'({", ".join(f"{s} {o}" for s, o in groups)}) -> {config.simulations():,} '
             'simulations']
    stated = (('combinations', config.paper_combinations, config.combinations()),
              ('simulations', config.paper_simulations, config.simulations()))
    for label, paper, ours in stated:
        if paper is None:
            continue
        verdict = 'same' if paper == ours else f'paper/grid = {_ratio(paper, ours)}'
        lines.append(f'  {label}: grid {ours:,}, paper states {paper:,} ({verdict})')
    if config.paper_combinations and config.paper_combinations != config.combinations():
        lines.append('  ' + _discrepancy(config))
    return lines


def _ratio(a: int, b: int) -> str:
    frac = Fraction(a, b)
    return f'{frac.numerator}/{frac.denominator}' if frac.denominator != 1 else str(frac)


def _discrepancy(config: SweepConfig) -> str:
    paper, ours = config.paper_combinations or 0, config.combinations()
    frac = Fraction(paper, ours)
    word = 'fewer' if ours < paper else 'more'
    text = (f'the table as printed gives {ours:,} combinations, {word} than the {paper:,} it '
            f'states ({_ratio(paper, ours)} as many')
    fits = [(a.name, a.n, a.n * frac) for a in config.axes if (a.n * frac).denominator == 1]
    if fits:
        options = ' or '.join(f'{name} had {int(n_as)} values instead of {n}'
                              for name, n, n_as in fits)
        text += f', as if {options}'
    return text + '); the sweep flies the table as printed'
