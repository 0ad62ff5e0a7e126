"""The offline analysis runs on a machine without ROS wheels: its modules import, and
``compare`` and ``run_table`` run, in a Python where rclpy and the ROS message packages cannot be
imported."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from bag_factory import write_run_bag
from soaring_sim.core.config import ClimbConfig

NO_ROS = '''
import importlib.abc
import sys

ROS = {'rclpy', 'rcl_interfaces', 'builtin_interfaces', 'std_msgs', 'sensor_msgs', 'nav_msgs',
       'rosgraph_msgs', 'geometry_msgs', 'rmw', 'rpyutils', 'rosidl_runtime_py',
       'rosidl_parser', 'ament_index_python'}


class NoRos(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ROS:
            raise ModuleNotFoundError(f'No module named {name!r} (ROS made unimportable)')
        return None


sys.meta_path.insert(0, NoRos())
try:
    import rclpy  # noqa: F401
except ModuleNotFoundError:
    pass
else:
    raise SystemExit('rclpy is still importable')
'''
ANALYSIS_MODULES = ['bio_compare.compare_cli', 'bio_compare.run_table', 'bio_compare.datasets',
                    'bio_compare.field_data', 'bio_compare.histograms', 'bio_compare.metrics',
                    'bio_compare.richardson', 'bio_compare.pennycuick', 'bio_compare.plots',
                    'bio_compare.movebank', 'bio_compare.reference_lines',
                    'bio_compare.published_tables',
                    'soaring_common.cli', 'soaring_common.exit_codes', 'soaring_common.topics',
                    'soaring_sim.bags.run_bag', 'soaring_sim.sweep.bag']


def _without_ros(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, '-c', NO_ROS + code], capture_output=True,
                          text=True, timeout=120)


def test_the_analysis_modules_import_without_ros() -> None:
    result = _without_ros(f'''
import importlib
for name in {ANALYSIS_MODULES!r}:
    importlib.import_module(name)
loaded = sorted(m for m in sys.modules if m.split('.')[0] in ROS)
print('loaded ROS modules:', loaded)
assert not loaded
''')
    assert result.returncode == 0, result.stderr
    assert 'loaded ROS modules: []' in result.stdout


def test_compare_and_run_table_run_without_ros(sweep_bag: Path, tmp_path: Path) -> None:
    write_run_bag(tmp_path / 'run', ClimbConfig(species='BBA'))
    out = tmp_path / 'cmp'
    result = _without_ros(f'''
from bio_compare import compare_cli, run_table
code = compare_cli.main([{str(sweep_bag)!r}, '--reference-dataset', 'J_Wdot',
                         '--out', {str(out)!r}])
assert code == 0, code
assert run_table.main([{str(tmp_path / 'run')!r}, '--format', 'csv']) == 0
''')
    assert result.returncode == 0, result.stderr
    assert (out / 'fig3.png').stat().st_size > 0 and (out / 'table3.csv').exists()
    assert 'bag,vehicle,species,objective' in result.stdout and ',BBA,' in result.stdout


@pytest.mark.parametrize('package', ['bio_compare'])
def test_setup_declares_what_the_analysis_imports(package: str) -> None:
    setup = (Path(__file__).resolve().parents[2] / 'src' / package / 'setup.py').read_text()
    assert "'soaring_common'" in setup and "'soaring_sim'" in setup
