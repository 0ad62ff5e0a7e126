"""The Pennycuick-style comparison (paper Fig. 4, Table 4): V_a against V_g - V_a per species."""

from __future__ import annotations

from collections.abc import Sequence

from .datasets import Dataset, resampled_lines
from .metrics import Line, mean_line, percent_error


def regression(dataset: Dataset) -> Line:
    """V_a on (V_g - V_a), averaged over the resamplings (ValueError in one line naming the
    dataset when a resampling has fewer than 2 distinct V_g - V_a)."""
    lines = resampled_lines(dataset, 'V_g - V_a', lambda s: s['V_g'] - s['V_a'],
                            lambda s: s['V_a'])
    return mean_line(lines, source=dataset.name)


def species_rows(dataset: Dataset, reference_lines: dict[str, Line],
                 reference_mean_Va: dict[str, float]) -> list[dict[str, object]]:
    """Table 4: per species of ``dataset`` with a reference line, the line, its percent errors
    and the mean-airspeed error (m/s, where the reference mean is known)."""
    rows = []
    for species in sorted(set(dataset.columns['species'].tolist())):
        if species not in reference_lines:
            continue
        mine = dataset.of_species(species)
        line, ref = regression(mine), reference_lines[species]
        mean_va = mine.mean('V_a')
        ref_mean = reference_mean_Va.get(species)
        rows.append({
            'species': species, 'dataset': dataset.name, 'slope': line.slope,
            'intercept': line.intercept, 'ref_slope': ref.slope, 'ref_intercept': ref.intercept,
            'e_a_pct': percent_error(line.slope, ref.slope),
            'e_b_pct': percent_error(line.intercept, ref.intercept),
            'mean_V_a': mean_va,
            'mean_V_a_error_mps': abs(mean_va - ref_mean) if ref_mean is not None else float('nan'),
            'reference': ref.source})
    return rows


def check_species(reference_lines: dict[str, Line], datasets: Sequence[Dataset]) -> None:
    """ValueError, one line naming the species the datasets have, when a reference line is of
    a species no dataset has (the names compared as species_name gives them)."""
    have = sorted({s for d in datasets for s in d.columns['species'].tolist() if s})
    missing = sorted(set(reference_lines) - set(have))
    if missing:
        raise ValueError(f'no dataset has species {", ".join(missing)} of the reference lines '
                         f'(the datasets have {", ".join(have) or "no species"})')


def lines_by_species(dataset: Dataset) -> tuple[dict[str, Line], dict[str, float]]:
    """Reference lines and mean airspeeds of a sample dataset, per species."""
    lines, means = {}, {}
    for species in sorted(set(dataset.columns['species'].tolist())):
        sub = dataset.of_species(species)
        if len(sub) >= 2:
            lines[species] = regression(sub)
            means[species] = sub.mean('V_a')
    return lines, means
