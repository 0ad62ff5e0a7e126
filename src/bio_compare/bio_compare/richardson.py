"""The Richardson-style comparison (paper Fig. 3, Table 3): V_g against V_wf, and the
distributions of V_a, V_g and VW_ref."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .datasets import Dataset, resampled_lines
from .histograms import Histograms, default_widths
from .metrics import (
    Line,
    common_edges,
    l2_distance,
    mean_line,
    percent_error,
    wasserstein,
)
from .published_tables import VARIABLES

HISTOGRAM_BIN_MPS = default_widths()
"""Default bin widths of the histograms, m/s (declared in ``histograms.BIN_WIDTH_MPS``)."""
FIELD_VW_REF_BELOW_MPS = 15.0
"""The supplement: "For the comparison with [Richardson et al.] ... we isolate the data-points
for which V_Wref < 15 m/s, since about 97.5% of the data falls within this range": the cut the
comparison applies to the field samples (the ESC sweep makes its own:
selection.VW_ref_below_mps)."""


def below_reference_wind(dataset: Dataset, below_mps: float | None) -> Dataset:
    """The samples of ``dataset`` with VW_ref < ``below_mps`` (m/s; None: all of them);
    ValueError if the dataset has no VW_ref column."""
    if below_mps is None:
        return dataset
    if 'VW_ref' not in dataset.columns:
        raise ValueError(f'{dataset.name} has no VW_ref column to cut at {below_mps:g} m/s')
    keep = np.asarray(dataset.columns['VW_ref'], dtype=np.float64) < below_mps
    return Dataset(name=dataset.name, columns={k: v[keep] for k, v in dataset.columns.items()})


def regression(dataset: Dataset) -> Line:
    """V_g on V_wf, averaged over the resamplings (ValueError in one line naming the dataset
    when a resampling has fewer than 2 distinct V_wf)."""
    lines = resampled_lines(dataset, 'V_wf', lambda s: s['V_wf'], lambda s: s['V_g'])
    return mean_line(lines, source=dataset.name)


@dataclass(frozen=True, kw_only=True)
class RichardsonRow:
    """One row of Table 3: a dataset against the reference."""

    dataset: str
    line: Line
    e_a_pct: float
    e_b_pct: float
    means: dict[str, float]
    l2: dict[str, float]
    wasserstein: dict[str, float]


def compare(dataset: Dataset, reference: Dataset,
            histograms: Histograms | None = None) -> RichardsonRow:
    """Line errors, and per quantity: mean (over resamplings), L2 and Wasserstein distance
    (each the mean over the dataset's resamplings against the whole reference); the L2 on the
    bins and by the definition of ``histograms`` (default: ``Histograms()``)."""
    histograms = histograms or Histograms()
    line, ref_line = regression(dataset), regression(reference)
    means, l2, dw = {}, {}, {}
    ref_all = reference.columns
    for name, width in histograms.widths.items():
        per = [dataset.resample(r)[name] for r in dataset.resamples]
        means[name] = dataset.mean(name)
        l2[name] = float(np.mean([l2_distance(v, ref_all[name],
                                              common_edges(v, ref_all[name], width),
                                              histograms.l2)
                                  for v in per]))
        dw[name] = float(np.mean([wasserstein(v, ref_all[name]) for v in per]))
    return RichardsonRow(dataset=dataset.name, line=line,
                         e_a_pct=percent_error(line.slope, ref_line.slope),
                         e_b_pct=percent_error(line.intercept, ref_line.intercept),
                         means=means, l2=l2, wasserstein=dw)


def table_rows(rows: list[RichardsonRow], reference: Dataset) -> list[dict[str, object]]:
    """Table 3 as flat rows (reference first, with its own line and means), each quantity's
    columns in the paper's order (published_tables.VARIABLES: VW_ref, V_g, V_a)."""
    ref_line = regression(reference)
    out = [{'dataset': reference.name, 'slope': ref_line.slope,
            'intercept': ref_line.intercept, 'e_a_pct': 0.0, 'e_b_pct': 0.0}
           | {f'mean_{n}': reference.mean(n) for n in VARIABLES}
           | {f'L2_{n}': 0.0 for n in VARIABLES}
           | {f'DW_{n}': 0.0 for n in VARIABLES}]
    for row in rows:
        out.append({'dataset': row.dataset, 'slope': row.line.slope,
                    'intercept': row.line.intercept, 'e_a_pct': row.e_a_pct,
                    'e_b_pct': row.e_b_pct}
                   | {f'mean_{n}': row.means[n] for n in VARIABLES}
                   | {f'L2_{n}': row.l2[n] for n in VARIABLES}
                   | {f'DW_{n}': row.wasserstein[n] for n in VARIABLES})
    return out
