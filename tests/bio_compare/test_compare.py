"""compare end to end on a small sweep bag made here."""

from __future__ import annotations

import csv
import subprocess
from pathlib import Path

import numpy as np
import pytest
from small_sweep import COMPARE, SMALL

from bio_compare import pennycuick, richardson
from bio_compare.datasets import Dataset, sweep_datasets
from bio_compare.richardson import FIELD_VW_REF_BELOW_MPS, below_reference_wind
from figure_checks import check_figure
from soaring_sim.sweep import run_sweep
from soaring_sim.sweep.config import sweep_config_from_mapping


def _field_csv(path: Path, columns: dict[str, np.ndarray]) -> Path:
    with path.open('w', newline='') as handle:
        writer = csv.writer(handle)
        writer.writerow(['V_a [m/s]', 'V_g [m/s]', 'V_wf [m/s]', 'VW_ref [m/s]'])
        writer.writerows(zip(columns['V_a'], columns['V_g'], columns['V_wf'],
                             columns['VW_ref'], strict=True))
    return path


def test_richardson_compare_against_field_data(sweep_bag: Path, tmp_path: Path) -> None:
    edot = next(d for d in sweep_datasets(sweep_bag) if d.name == 'J_edot')
    field = _field_csv(tmp_path / 'field.csv', edot.columns)  # all ten resamplings
    out = tmp_path / 'cmp'
    result = subprocess.run([*COMPARE, str(sweep_bag), '--field', str(field), '--out', str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert (out / 'fig3.png').stat().st_size > 0
    with (out / 'table3.csv').open() as handle:
        rows = {r['dataset']: r for r in csv.DictReader(handle)}
    assert set(rows) == {'field', 'J_edot', 'J_Wdot'}
    # the field data are J_edot's own samples: lines and distributions nearly agree
    assert float(rows['J_edot']['DW_V_a']) < 0.5
    # (the slope itself is near 0 on this small grid, so its percent error is not small)
    assert abs(float(rows['J_edot']['slope']) - float(rows['field']['slope'])) < 0.05
    assert abs(float(rows['J_edot']['e_b_pct'])) < 10
    e_a = (float(rows['J_edot']['slope']) / float(rows['field']['slope']) - 1) * 100
    assert float(rows['J_edot']['e_a_pct']) == pytest.approx(e_a)  # signed
    assert (out / 'table3.md').read_text().startswith('| dataset |')


def test_the_field_samples_are_cut_at_VW_ref_15_by_default(sweep_bag: Path,
                                                             tmp_path: Path) -> None:
    edot = next(d for d in sweep_datasets(sweep_bag) if d.name == 'J_edot')
    n = len(edot)
    strong = {k: np.asarray(v) for k, v in edot.columns.items()}
    strong['VW_ref'] = np.where(np.arange(n) % 4 == 0, 16.0, strong['VW_ref'])  # 1 in 4 windy
    field = _field_csv(tmp_path / 'field.csv', strong)
    kept = int(np.sum(strong['VW_ref'] < 15.0))
    runs = {}
    for label, extra in (('cut', []), ('all', ['--field-vwref-below', 'none'])):
        result = subprocess.run([*COMPARE, str(sweep_bag), '--field', str(field), '--out',
                                 str(tmp_path / label), *extra],
                                capture_output=True, text=True, timeout=120)
        assert result.returncode == 0, result.stderr
        runs[label] = result.stdout
        with (tmp_path / label / 'table3.csv').open() as handle:
            runs[label + ' field'] = next(csv.DictReader(handle))
    assert f'field samples: {kept:,} of {n:,} with VW_ref < 15 m/s' in runs['cut']
    assert 'field samples' not in runs['all']
    assert float(runs['cut field']['mean_VW_ref']) < float(runs['all field']['mean_VW_ref'])


def test_the_cut_keeps_the_samples_below_the_limit() -> None:
    field = Dataset(name='field', columns={'VW_ref': np.array([3.0, 14.99, 15.0, 17.0]),
                                           'V_g': np.arange(4.0),
                                           'resample': np.zeros(4, dtype=np.int64)})
    assert FIELD_VW_REF_BELOW_MPS == 15.0
    kept = below_reference_wind(field, FIELD_VW_REF_BELOW_MPS)
    assert kept.columns['V_g'].tolist() == [0.0, 1.0] and len(kept) == 2
    assert below_reference_wind(field, None) is field
    with pytest.raises(ValueError, match='no VW_ref column'):
        below_reference_wind(Dataset(name='x', columns={'resample': np.zeros(1)}), 15.0)


def test_the_sampled_quantities_can_be_read_by_either_definition(sweep_bag: Path) -> None:
    default = {d.name: d for d in sweep_datasets(sweep_bag)}
    other = {d.name: d for d in sweep_datasets(sweep_bag, ground_speed_as='3d',
                                                wind_along_as='heading')}
    for name, d in default.items():
        o = other[name]
        np.testing.assert_array_equal(d.columns['V_a'], o.columns['V_a'])
        assert np.all(o.columns['V_g'] >= d.columns['V_g'])  # the 3-D norm adds the climb
        assert np.all(d.columns['V_wf'] < 0)  # upwind filter: dy/dt > 0, a headwind
        assert not np.allclose(o.columns['V_wf'], d.columns['V_wf'])



def test_the_command_takes_the_definitions(sweep_bag: Path, tmp_path: Path) -> None:
    tables = {}
    for label, extra in (('default', []), ('old', ['--ground-speed', '3d', '--wind-along',
                                                   'heading'])):
        result = subprocess.run([*COMPARE, str(sweep_bag), '--reference-dataset', 'J_Wdot',
                                 '--out', str(tmp_path / label), *extra],
                                capture_output=True, text=True, timeout=120)
        assert result.returncode == 0, result.stderr
        with (tmp_path / label / 'table3.csv').open() as handle:
            tables[label] = {r['dataset']: r for r in csv.DictReader(handle)}
    assert float(tables['old']['J_edot']['mean_V_g']) > float(
        tables['default']['J_edot']['mean_V_g'])
    bad = subprocess.run([*COMPARE, str(sweep_bag), '--reference-dataset', 'J_Wdot',
                          '--wind-along', 'course'], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and 'course' in bad.stderr


def _resampled_line(dataset: Dataset, x_of, y_of) -> tuple[float, float]:
    """The paper's line of a dataset, computed here with numpy's closed-form least squares:
    (slope, intercept) of y on x per resampling, averaged over the resamplings."""
    fits = [np.polyfit(x_of(s), y_of(s), 1) for s in map(dataset.resample, dataset.resamples)]
    slope, intercept = np.mean(fits, axis=0)
    return float(slope), float(intercept)


def _richardson_line(dataset: Dataset) -> tuple[float, float]:
    return _resampled_line(dataset, lambda s: s['V_wf'], lambda s: s['V_g'])


def _signed_pct(value: float, reference: float) -> float:
    return 100.0 * (value - reference) / reference


def test_a_field_line_is_recovered_and_the_errors_are_against_it(sweep_bag: Path,
                                                                  tmp_path: Path) -> None:
    """Field samples on V_g = 0.3 V_wf + 12 with noise +-0.05 in pairs at each V_wf (so the
    least-squares line is that line exactly): the field row is (0.3, 12) and J_edot's signed
    errors are 100 (ESC - reference) / reference against 0.3 and 12."""
    v_wf = np.repeat(np.linspace(-10.0, 10.0, 201), 2)
    noise = np.tile([0.05, -0.05], 201)
    n = len(v_wf)
    field = _field_csv(tmp_path / 'line.csv', {
        'V_wf': v_wf, 'V_g': 0.3 * v_wf + 12.0 + noise, 'V_a': np.full(n, 15.0) + noise,
        'VW_ref': np.full(n, 8.0)})
    out = tmp_path / 'cmp'
    result = subprocess.run([*COMPARE, str(sweep_bag), '--field', str(field), '--out', str(out)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    with (out / 'table3.csv').open() as handle:
        rows = {r['dataset']: {k: (v if k == 'dataset' else float(v)) for k, v in r.items()}
                for r in csv.DictReader(handle)}
    assert rows['field']['slope'] == pytest.approx(0.3, abs=1e-9)
    assert rows['field']['intercept'] == pytest.approx(12.0, abs=1e-9)
    assert rows['field']['mean_V_a'] == pytest.approx(15.0, abs=1e-9)
    edot = next(d for d in sweep_datasets(sweep_bag) if d.name == 'J_edot')
    slope, intercept = _richardson_line(edot)
    assert rows['J_edot']['slope'] == pytest.approx(slope, rel=1e-9, abs=1e-12)
    assert rows['J_edot']['intercept'] == pytest.approx(intercept, rel=1e-9)
    assert rows['J_edot']['e_a_pct'] == pytest.approx(_signed_pct(slope, 0.3), rel=1e-6)
    assert rows['J_edot']['e_b_pct'] == pytest.approx(_signed_pct(intercept, 12.0), rel=1e-6)
    # the sign: below the reference is negative
    assert np.sign(rows['J_edot']['e_b_pct']) == np.sign(intercept - 12.0) != 0


def test_dataset_against_dataset(sweep_bag: Path, tmp_path: Path) -> None:
    """J_edot against J_Wdot: each row's line is that dataset's own (fitted here with numpy),
    the reference row has no error, and J_edot's errors are the signed percentages against the
    J_Wdot line."""
    result = subprocess.run([*COMPARE, str(sweep_bag), '--reference-dataset', 'J_Wdot',
                             '--out', str(tmp_path / 'obj')],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    with (tmp_path / 'obj' / 'table3.csv').open() as handle:
        rows = {r['dataset']: r for r in csv.DictReader(handle)}
    assert list(rows) == ['J_Wdot', 'J_edot']  # the reference first
    # the paper's Table 3 beside ours: D_W of VW_ref 0.512 and 1.955 m/s against the same field
    # data put its two datasets at least 1.955 - 0.512 = 1.443 m/s apart (triangle inequality)
    assert 'VW_ref: D_W(J_edot, J_Wdot) >= 1.443 m/s in the paper; ours ' in result.stdout
    assert f"V_a: D_W(J_edot, J_Wdot) >= 0.757 m/s in the paper; ours " \
           f"{float(rows['J_edot']['DW_V_a']):.3f} m/s" in result.stdout
    # and the paper's own rows, with ours against J_Wdot beside them
    assert '| J_edot | field (Richardson et al. 2018) | paper, Table 3 | 4.83 | 2.36 | 0.111 | ' \
           '0.166 | 0.203 | 0.512 | 1.007 | 1.209 |' in result.stdout
    assert '| J_edot | J_Wdot | ours |' in result.stdout
    datasets = {d.name: d for d in sweep_datasets(sweep_bag)}
    ref_slope, ref_intercept = _richardson_line(datasets['J_Wdot'])
    slope, intercept = _richardson_line(datasets['J_edot'])
    assert float(rows['J_Wdot']['slope']) == pytest.approx(ref_slope, rel=1e-9, abs=1e-12)
    assert float(rows['J_Wdot']['intercept']) == pytest.approx(ref_intercept, rel=1e-9)
    assert float(rows['J_Wdot']['e_a_pct']) == float(rows['J_Wdot']['e_b_pct']) == 0.0
    assert float(rows['J_edot']['slope']) == pytest.approx(slope, rel=1e-9, abs=1e-12)
    assert float(rows['J_edot']['e_a_pct']) == pytest.approx(_signed_pct(slope, ref_slope),
                                                             rel=1e-6)
    assert float(rows['J_edot']['e_b_pct']) == pytest.approx(
        _signed_pct(intercept, ref_intercept), rel=1e-6)
    mean_va = np.mean([np.mean(datasets['J_edot'].resample(r)['V_a'])
                       for r in datasets['J_edot'].resamples])
    assert float(rows['J_edot']['mean_V_a']) == pytest.approx(mean_va, rel=1e-12)
    # the reference's mean is a dataset's mean too: over its resamplings, not its samples pooled
    ref_mean_va = np.mean([np.mean(datasets['J_Wdot'].resample(r)['V_a'])
                           for r in datasets['J_Wdot'].resamples])
    assert float(rows['J_Wdot']['mean_V_a']) == pytest.approx(ref_mean_va, rel=1e-12)


def test_the_histogram_reading_reaches_the_table(sweep_bag: Path, tmp_path: Path) -> None:
    """``--bin-width-mps V_a=0.5 --l2 probability``: J_edot's L2_V_a is the mean over its
    resamplings of sqrt(sum((P - Q)^2)) of per-bin probabilities on 0.5 m/s bins whose edges
    are multiples of 0.5 (counted here with numpy), and the command says which reading."""
    result = subprocess.run([*COMPARE, str(sweep_bag), '--reference-dataset', 'J_Wdot',
                             '--out', str(tmp_path / 'h'), '--bin-width-mps', 'V_a=0.5',
                             '--l2', 'probability'], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert 'histograms: bins V_a 0.5, V_g 1, VW_ref 2 m/s; L2 probability:' in result.stdout
    with (tmp_path / 'h' / 'table3.csv').open() as handle:
        rows = {r['dataset']: r for r in csv.DictReader(handle)}
    datasets = {d.name: d for d in sweep_datasets(sweep_bag)}
    ref = datasets['J_Wdot'].columns['V_a']
    by_hand = []
    for r in datasets['J_edot'].resamples:
        mine = datasets['J_edot'].resample(r)['V_a']
        both = np.concatenate([mine, ref])
        lo, hi = np.floor(both.min() * 2) / 2, np.ceil(both.max() * 2) / 2
        edges = np.linspace(lo, hi, int(round((hi - lo) * 2)) + 1)
        p = np.histogram(mine, edges)[0] / len(mine)
        q = np.histogram(ref, edges)[0] / len(ref)
        by_hand.append(np.sqrt(np.sum((p - q) ** 2)))
    assert float(rows['J_edot']['L2_V_a']) == pytest.approx(np.mean(by_hand), rel=1e-6)


def test_pennycuick_style_with_published_lines(sweep_bag: Path, tmp_path: Path) -> None:
    """A supplied line (slope -0.3, intercept 15, mean V_a 15.5 for WAN_b) is the reference of
    every row: e_a% and e_b% are signed percentages against -0.3 and 15, the mean-airspeed
    error is |mean V_a - 15.5|; each row's own line is V_a on V_g - V_a (fitted here)."""
    lines = tmp_path / 'lines.yaml'
    lines.write_text('- {dataset: WAN_b, slope: -0.3, intercept: 15.0, mean_V_a: 15.5, '
                     'source: test line}\n')
    result = subprocess.run([*COMPARE, str(sweep_bag), '--style', 'pennycuick', '--lines',
                             str(lines), '--out', str(tmp_path / 'p')],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / 'p' / 'fig4.png').exists()
    with (tmp_path / 'p' / 'table4.csv').open() as handle:
        rows = {r['dataset']: r for r in csv.DictReader(handle)}
    assert set(rows) == {'J_edot', 'J_Wdot'}
    datasets = {d.name: d for d in sweep_datasets(sweep_bag)}
    for name, row in rows.items():
        assert (row['species'], row['reference']) == ('WAN_b', 'test line')
        assert (float(row['ref_slope']), float(row['ref_intercept'])) == (-0.3, 15.0)
        mine = datasets[name].of_species('WAN_b')
        slope, intercept = _resampled_line(mine, lambda s: s['V_g'] - s['V_a'],
                                           lambda s: s['V_a'])
        assert float(row['slope']) == pytest.approx(slope, rel=1e-9, abs=1e-12)
        assert float(row['intercept']) == pytest.approx(intercept, rel=1e-9)
        assert float(row['e_a_pct']) == pytest.approx(_signed_pct(slope, -0.3), rel=1e-6)
        assert float(row['e_b_pct']) == pytest.approx(_signed_pct(intercept, 15.0), rel=1e-6)
        mean_va = np.mean([np.mean(mine.resample(r)['V_a']) for r in mine.resamples])
        assert float(row['mean_V_a_error_mps']) == pytest.approx(abs(mean_va - 15.5),
                                                                 rel=1e-9)
    # the paper's Table 4, typed from the paper, printed beside every Table 4 comparison (its
    # WAN under the species' one name)
    for paper in ('| WAN_a | J_edot | paper, Table 4 | 10.31 | -1.09 | 1.06 |',
                  '| BBA | J_edot | paper, Table 4 | 6.76 | 2.14 | 1.58 |',
                  '| GHA | J_edot | paper, Table 4 | -6.61 | -0.2 | 1.22 |'):
        assert paper in result.stdout
    assert '| WAN_b | J_edot | ours |' in result.stdout


def test_a_bad_field_file_gets_one_line_naming_the_column(sweep_bag: Path,
                                                          tmp_path: Path) -> None:
    bad = tmp_path / 'bad.csv'
    bad.write_text('V_a,V_g,VW_ref\n1,2,3\n')
    result = subprocess.run([*COMPARE, str(sweep_bag), '--field', str(bad), '--out',
                             str(tmp_path / 'x')], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "'V_wf'" in lines[0], result.stderr


def test_fig3_histograms_are_outlines_and_name_each_mean(sweep_bag: Path, tmp_path: Path,
                                                         kept_figures: list) -> None:
    """Each histogram panel: the reference filled pale, every dataset an outline in its own
    line style, and a mean line per dataset whose value the panel's title gives (one legend
    for the three, below the figure); on its canvas, nothing outside its axes unmarked."""
    from bio_compare.plots import plot_fig3
    from bio_compare.richardson import HISTOGRAM_BIN_MPS
    by_name = {d.name: d for d in sweep_datasets(sweep_bag)}
    datasets = [by_name['J_Wdot'], by_name['J_edot']]
    assert plot_fig3(datasets, tmp_path / 'fig3.png').stat().st_size > 10_000
    (fig,) = kept_figures
    check_figure(fig)
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        'J_Wdot (reference, filled)', 'J_Wdot', 'J_edot', 'mean (dotted)']
    for ax, name in zip(fig.axes[1:], HISTOGRAM_BIN_MPS, strict=True):
        outlines = [p for p in ax.patches if not p.get_fill()]
        assert len(outlines) == 2 and len({p.get_linestyle() for p in outlines}) == 2
        assert len([p for p in ax.patches if p.get_fill()]) >= 1  # the reference's bars
        assert ax.get_legend() is None
        title = ' '.join(ax.get_title().split())
        for d in datasets:
            mean = np.mean([np.mean(d.resample(r)[name]) for r in d.resamples])
            assert f'{d.name} {mean:.2f}' in title


def test_a_regression_on_too_few_distinct_x_names_the_dataset_and_the_count() -> None:
    one = Dataset(name='J_edot', columns={
        'V_a': np.full(4, 17.0), 'V_g': np.arange(4.0), 'V_wf': np.full(4, 3.0),
        'VW_ref': np.full(4, 9.0), 'species': np.full(4, 'WAN_b', dtype=object),
        'resample': np.zeros(4, dtype=np.int64)})
    with pytest.raises(ValueError) as caught:
        richardson.regression(one)
    assert str(caught.value) == ('J_edot: 4 data points with 1 distinct V_wf; a regression '
                                 'line needs at least 2')
    resampled = Dataset(name='J_Wdot', columns=one.columns | {
        'V_wf': np.array([1.0, 2.0, 5.0, 6.0]), 'resample': np.array([0, 0, 1, 2])})
    with pytest.raises(ValueError, match=r'^J_Wdot: 1 data point with 1 distinct V_wf in '
                       r'resampling 1 \(the dataset: 4 over 3 resamplings\); a regression line '
                       r'needs at least 2$'):
        richardson.regression(resampled)
    with pytest.raises(ValueError, match=r'^J_edot WAN_b: 4 data points with 1 distinct '
                       r'V_g - V_a; a regression line needs at least 2$'):
        pennycuick.regression(Dataset(name='J_edot WAN_b',
                                      columns=one.columns | {'V_g': np.full(4, 20.0)}))


def _refused(result: subprocess.CompletedProcess[str]) -> str:
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert 'Traceback' not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    return lines[0]


def test_the_command_refuses_a_regression_on_one_distinct_V_wf(sweep_bag: Path,
                                                                tmp_path: Path) -> None:
    field = _field_csv(tmp_path / 'flat.csv', {'V_a': [17.0, 18.0, 19.0, 20.0],
                                                'V_g': [9.0, 10.0, 11.0, 12.0],
                                                'V_wf': [2.0] * 4, 'VW_ref': [8.0] * 4})
    result = subprocess.run([*COMPARE, str(sweep_bag), '--field', str(field), '--out',
                             str(tmp_path / 'x')], capture_output=True, text=True, timeout=120)
    assert _refused(result) == ('soaring compare: field: 4 data points with 1 distinct V_wf; a '
                                'regression line needs at least 2')


def test_the_command_refuses_a_dataset_without_sampled_instants(tmp_path: Path) -> None:
    """No climb of a sweep is kept (VW_ref below 1 m/s): the first dataset is named, with its
    climbs, and what part of the grid the sweep flew."""
    none_kept = SMALL | {'selection': SMALL['selection'] | {'VW_ref_below_mps': 1.0}}
    outcome = run_sweep(sweep_config_from_mapping(none_kept), tmp_path / 'sweep', limit=4,
                        progress=False)
    result = subprocess.run([*COMPARE, str(outcome.bag), '--reference-dataset', 'J_Wdot',
                             '--out', str(tmp_path / 'x')],
                            capture_output=True, text=True, timeout=120)
    assert _refused(result) == ('soaring compare: J_edot: no sampled instants (0 data points, '
                                '0 of its 4 simulated climbs kept); the sweep flew the first 4 per '
                                'species-objective: fly more of the grid (--sample N)')



@pytest.mark.parametrize('mcap, problem', [
    (True, '{bag} has no metadata.yaml (its recorder was stopped before closing it?); try '
           '`soaring bag recover {bag}`'),
    (False, '{bag} holds no .mcap file (not a rosbag2 MCAP bag)'),
], ids=['mcap-without-metadata', 'no-mcap-file'])
def test_a_folder_that_is_not_a_closed_bag_is_named_in_one_line(
        tmp_path: Path, mcap: bool, problem: str) -> None:
    import shutil

    bag = tmp_path / 'bag'
    if mcap:  # what a recorder killed before it closed the bag leaves
        shutil.copytree(Path(__file__).resolve().parents[1] / 'fixtures' / 'soaring'
                        / 'split_run', bag)
        (bag / 'metadata.yaml').unlink()
    else:
        bag.mkdir()
    result = subprocess.run([*COMPARE, str(bag), '--reference-dataset', 'J_Wdot', '--out',
                             str(tmp_path / 'cmp')], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines == [f'soaring compare: {problem.format(bag=bag)}'], result.stderr


EXAMPLE_LINES = Path(__file__).resolve().parents[2] / 'configs' / 'pennycuick_lines.example.yaml'
EXAMPLE_WAN = (-0.30, 15.5)
"""The example file's line for WAN (typed from configs/pennycuick_lines.example.yaml)."""


@pytest.fixture(scope='module')
def three_species_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small J_edot sweep of the Pennycuick species, under the names its config gives them
    (WAN_a, as configs/pennycuick.yaml does)."""
    mapping = dict(SMALL, name='three', species=['WAN_a', 'BBA', 'GHA'], objectives=['edot'])
    mapping['axes'] = dict(SMALL['axes'], psi0_deg={'min': 90, 'max': 90, 'step': 22.5})
    outcome = run_sweep(sweep_config_from_mapping(mapping), tmp_path_factory.mktemp('three'),
                        progress=False)
    assert outcome.bag is not None
    return outcome.bag


def test_the_documented_pennycuick_comparison_keeps_WAN(three_species_bag: Path,
                                                        tmp_path: Path, kept_figures, capsys,
                                                        recwarn) -> None:
    """docs/comparison.md's command: the example lines say WAN, the sweep WAN_a; each of the
    three species has its row against its own line, the paper's WAN row sits beside ours, and
    each panel of fig4 draws its reference line; no warning."""
    from bio_compare.compare_cli import main

    assert main([str(three_species_bag), '--style', 'pennycuick', '--lines', str(EXAMPLE_LINES),
                 '--out', str(tmp_path / 'p')]) == 0
    out, err = capsys.readouterr()
    assert err == '' and not [w for w in recwarn if issubclass(w.category, UserWarning)]
    with (tmp_path / 'p' / 'table4.csv').open() as handle:
        rows = {r['species']: r for r in csv.DictReader(handle)}
    assert set(rows) == {'WAN_a', 'BBA', 'GHA'}
    assert (float(rows['WAN_a']['ref_slope']), float(rows['WAN_a']['ref_intercept'])) \
        == EXAMPLE_WAN
    paper_wan = out.index('| WAN_a | J_edot | paper, Table 4 | 10.31 | -1.09 | 1.06 |')
    assert out.index('| WAN_a | J_edot | ours |') > paper_wan
    (figure,) = kept_figures
    check_figure(figure)
    titles = [ax.get_title() for ax in figure.axes]
    assert titles == ['BBA', 'GHA', 'WAN_a']
    for ax in figure.axes:
        labels = [line.get_label() for line in ax.get_lines()]
        assert sum(label.startswith('reference: ') for label in labels) == 1, labels
    wan_ref = next(line for line in figure.axes[2].get_lines()
                   if line.get_label().startswith('reference: '))
    x, y = wan_ref.get_data()
    assert np.allclose(y, EXAMPLE_WAN[0] * np.asarray(x) + EXAMPLE_WAN[1])


@pytest.mark.parametrize('species', ['WAN', 'WAN(a)', 'WAN_a'])
def test_every_name_of_WAN_meets_the_sweeps_WAN_a(three_species_bag: Path, tmp_path: Path,
                                                  species: str, capsys) -> None:
    from bio_compare.compare_cli import main

    lines = tmp_path / 'lines.yaml'
    lines.write_text(f'- {{species: "{species}", slope: -0.3, intercept: 15.5}}\n'
                     '- {species: BBA, slope: -0.25, intercept: 13.0}\n'
                     '- {species: GHA, slope: -0.25, intercept: 13.5}\n')
    assert main([str(three_species_bag), '--style', 'pennycuick', '--lines', str(lines),
                 '--out', str(tmp_path / 'p')]) == 0
    assert '| WAN_a | J_edot | ours |' in capsys.readouterr().out


def test_a_line_of_a_species_no_dataset_has_is_refused(three_species_bag: Path,
                                                       tmp_path: Path, capsys) -> None:
    from bio_compare.compare_cli import main

    lines = tmp_path / 'lines.yaml'
    lines.write_text('- {species: WAN_b, slope: -0.3, intercept: 15.5}\n'
                     '- {species: BBA, slope: -0.25, intercept: 13.0}\n')
    assert main([str(three_species_bag), '--style', 'pennycuick', '--lines', str(lines),
                 '--out', str(tmp_path / 'p')]) == 2
    assert capsys.readouterr().err == (
        'soaring compare: no dataset has species WAN_b of the reference lines (the datasets '
        'have BBA, GHA, WAN_a)\n')


def test_field_samples_name_their_species_as_a_sweep_does() -> None:
    from bio_compare.datasets import field_dataset
    from bio_compare.field_data import FieldSamples

    samples = FieldSamples(columns={'V_a': np.ones(3), 'V_g': np.ones(3),
                                    'species': np.array(['WAN', 'BBA', ''], dtype=object)},
                           source='typed here')
    assert field_dataset(samples).columns['species'].tolist() == ['WAN_a', 'BBA', '']


def _table3(sweep_bag: Path, out: Path, reference: str) -> tuple[list[str], dict, str]:
    from bio_compare.compare_cli import main

    assert main([str(sweep_bag), '--reference-dataset', reference, '--out', str(out)]) == 0
    with (out / 'table3.csv').open() as handle:
        reader = csv.DictReader(handle)
        rows = {r['dataset']: r for r in reader}
    with (out / 'table3_paper.csv').open() as handle:
        paper_header = next(csv.reader(handle))
    return list(rows['J_edot']), rows, ','.join(paper_header)


def test_a_datasets_means_are_the_same_whatever_its_role(sweep_bag: Path,
                                                         tmp_path: Path, capsys) -> None:
    """J_Wdot's means as the reference and as a dataset compared with J_edot are one number:
    each resampling's mean averaged over the resamplings (worked out here from the bag's
    columns with numpy, grouping by resample)."""
    _, as_reference, _ = _table3(sweep_bag, tmp_path / 'ref', 'J_Wdot')
    _, as_compared, _ = _table3(sweep_bag, tmp_path / 'cmp', 'J_edot')
    capsys.readouterr()
    wdot = next(d for d in sweep_datasets(sweep_bag) if d.name == 'J_Wdot')
    resample = np.asarray(wdot.columns['resample'])
    for name in ('VW_ref', 'V_g', 'V_a'):
        values = np.asarray(wdot.columns[name], dtype=np.float64)
        by_hand = np.mean([values[resample == r].mean() for r in np.unique(resample)])
        assert float(as_reference['J_Wdot'][f'mean_{name}']) == pytest.approx(by_hand,
                                                                              rel=1e-12)
        assert as_reference['J_Wdot'][f'mean_{name}'] == as_compared['J_Wdot'][f'mean_{name}']


def test_ours_and_the_papers_rows_order_their_columns_alike(sweep_bag: Path, tmp_path: Path,
                                                            capsys) -> None:
    """Table 3's order, VW_ref, V_g, V_a (the paper's), in our table and beside the paper's."""
    header, _, paper = _table3(sweep_bag, tmp_path / 'order', 'J_Wdot')
    capsys.readouterr()
    for kind in ('mean', 'L2', 'DW'):
        assert [c for c in header if c.startswith(f'{kind}_')] == [
            f'{kind}_VW_ref', f'{kind}_V_g', f'{kind}_V_a']
    ours = [c for c in header if c.startswith(('L2_', 'DW_'))]
    assert [c for c in paper.split(',') if c.startswith(('L2_', 'DW_'))] == ours


def test_the_pennycuick_output_names_its_own_units(three_species_bag: Path,
                                                   tmp_path: Path, capsys) -> None:
    from bio_compare.compare_cli import main

    assert main([str(three_species_bag), '--style', 'pennycuick', '--lines',
                 str(EXAMPLE_LINES), '--out', str(tmp_path / 'p')]) == 0
    out = capsys.readouterr().out
    assert "the paper's rows beside ours (signed percent errors; mean airspeed error in m/s):" \
        in out and 'D_W' not in out

