"""STYLE principle 1, made mechanical: ``target_sim.core`` imports no ROS or bag library."""

import ast
from pathlib import Path

import pytest

CORE = Path(__file__).resolve().parents[2] / 'target_sim' / 'core'
FORBIDDEN = ('rclpy', 'rosbag2_py', 'rosbags', 'mcap', 'mcap_ros2', 'launch', 'launch_ros')


def _imports(path: Path) -> list[str]:
    names = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.append(node.module)
    return names


def _forbidden(name: str) -> bool:
    top = name.split('.')[0]
    if top in FORBIDDEN or top.endswith(('_msgs', '_interfaces')):
        return True
    # Another package may be used only through its own pure core.
    return top == 'space_manipulator_dynamics' and not name.startswith(
        'space_manipulator_dynamics.core')


def _violations(names: list[str]) -> list[str]:
    return [name for name in names if _forbidden(name)]


def test_core_modules_found():
    assert {p.name for p in CORE.glob('*.py')} >= {
        '__init__.py', 'geometry.py', 'dynamics.py', 'grasp.py', 'post_grasp.py'}


@pytest.mark.parametrize('path', sorted(CORE.glob('*.py')), ids=lambda p: p.name)
def test_core_module_imports_no_ros(path):
    assert _violations(_imports(path)) == []


def test_checker_catches_forbidden_imports():
    assert _violations(['rclpy.node', 'geometry_msgs.msg', 'numpy', 'rosbags.rosbag2',
                        'spacegnc_util.ros.conversions',
                        'space_manipulator_dynamics.core.integrator']) == [
        'rclpy.node', 'geometry_msgs.msg', 'rosbags.rosbag2',
        'spacegnc_util.ros.conversions']
