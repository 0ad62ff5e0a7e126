"""What a claim's section holds, and the verdicts: each computed by a rule over the studies'
JSON, its thresholds declared once (THRESHOLDS)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

REPRODUCED = 'reproduced'
NOT_BY_MECHANISM = 'reproduced, but not by the mechanism claimed'
NOT_REPRODUCED = 'not reproduced'
NOT_TESTABLE = 'not testable here'
VERDICTS = (REPRODUCED, NOT_BY_MECHANISM, NOT_REPRODUCED, NOT_TESTABLE)

THRESHOLDS: dict[str, float] = {
    'fig2_worst_error': 1.0,
    'fig2_shift': 0.15,
    'feedback_share_floor': 0.25,
    'fig2g_optimum_over_esc': 0.05,
    'regression_error_pct': 5.0,
    'distance_mps': 2.0,
    'pennycuick_error_pct': 10.0,
    'dataset_count_share': 0.15,
    'speedup_orders': 3.0,
    'per_climb_s': 0.02,
    'cycle_closure': 0.9,
}
"""Every threshold a verdict uses, declared once:

- ``fig2_worst_error``: the Fig. 2 misfit (each target's error over its half range, worst of
  all) at or below which Fig. 2's energies and times are met;
- ``fig2_shift``: a Fig. 2 energy range within this share of the paper's;
- ``feedback_share_floor``: the least share of the gap the ESC's feedback must close, over the
  dither alone, for a result to be the ESC's (the seeking study's floor);
- ``fig2g_optimum_over_esc``: the optimum gaining more than this share above the ESC is not
  "comparable";
- ``regression_error_pct``: the slope and intercept errors of Table 3 (the paper: under 5%);
- ``distance_mps``: the L2 and Wasserstein distances of Table 3 (the paper: under 2 m/s);
- ``pennycuick_error_pct``: Table 4's slope and intercept errors (the paper: about 10%);
- ``dataset_count_share``: the net-energy-gaining count within this share of the paper's;
- ``speedup_orders``: "more than three orders of magnitude";
- ``per_climb_s``: the paper's conservative 0.02 s per climb;
- ``cycle_closure``: the cycle ESC's gap closure target.
"""


@dataclass(frozen=True, kw_only=True)
class Number:
    """A number the report prints: its label, value and where it comes from (the study and
    the key path in its JSON), so a test can hold the two equal."""

    label: str
    value: float | int | str | None
    study: str
    path: tuple[str | int, ...]
    unit: str = ''

    def text(self) -> str:
        v = self.value
        if isinstance(v, float):
            return f'{v:.4g}{(" " + self.unit) if self.unit else ""}'
        return f'{v}{(" " + self.unit) if self.unit and v is not None else ""}'


@dataclass(frozen=True, kw_only=True)
class Finding:
    """One claim's section: the claim, its place in the paper, the paper's number, the
    project's numbers, the ablation where a mechanism is claimed, the figures, the study (its
    command line is the run's), the verdict and why."""

    key: str
    title: str
    place: str
    claim: str
    paper: str
    numbers: Sequence[Number]
    verdict: str
    why: str
    study: str | None
    ablation: Sequence[Number] = ()
    figures: Sequence[str] = ()
    beyond_paper: bool = False
    notes: Sequence[str] = field(default_factory=tuple)


def at(data: Any, path: Sequence[str | int]) -> Any:
    """The value at a key path of nested dicts and lists (KeyError / IndexError if absent)."""
    for key in path:
        data = data[key]
    return data


def number(results: Mapping[str, Any], study: str, path: Sequence[str | int], label: str,
           unit: str = '') -> Number:
    """A Number read from ``results[study]`` at ``path``."""
    return Number(label=label, value=at(results[study], path), study=study, path=tuple(path),
                  unit=unit)
