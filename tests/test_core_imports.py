"""The core layer is plain Python: no ROS, message or bag library in any ``core`` module.

Walks every ``src/<pkg>/<pkg>/core/**/*.py`` (and the episode loop's ``tasks``, pure too),
parses it with :mod:`ast` (nothing is imported) and fails naming the file, line and module of
each forbidden import.  Catches ``import x``, ``from x import y`` and literal
``importlib.import_module('x')`` / ``__import__('x')``, at any depth (inside functions and
``if TYPE_CHECKING:`` blocks too).  Another spacegnc package is reached only through its own
pure modules (``core``, ``tasks``), never its nodes or ROS adapters.  See STYLE.md, principle 1.
"""

import ast
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

# Top-level modules a core module must not import; any top-level module ending in a suffix of
# FORBIDDEN_SUFFIXES (the ROS interface packages: sensor_msgs, nav_msgs, ...) is forbidden too.
FORBIDDEN = (
    'rclpy',
    'rosbag2_py',
    'rosbags',
    'mcap',
    'mcap_ros2',
    'launch',
    'launch_ros',
    'ament_index_python',
)
FORBIDDEN_SUFFIXES = ('_msgs', '_interfaces')
#: The pure subpackages of a spacegnc package, the only ones a core module may import.
PURE = ('core', 'tasks')
PACKAGES = {path.parent.name for path in REPO.glob('src/*/package.xml')}


def core_files() -> list[Path]:
    """Every Python file of every package's pure subpackages, sorted."""
    return sorted(path for package in PACKAGES for pure in PURE
                  for path in REPO.glob(f'src/{package}/{package}/{pure}/**/*.py'))


def is_forbidden(module: str) -> bool:
    top, _, rest = module.partition('.')
    if top in PACKAGES:
        return rest.split('.')[0] not in PURE
    return top in FORBIDDEN or top.endswith(FORBIDDEN_SUFFIXES)


def imported_modules(source: str, filename: str = '<core>') -> list[tuple[int, str]]:
    """``(line, module)`` for each absolute import in ``source``.

    Relative imports (``from . import x``) stay inside the package and are skipped.
    """
    found = []
    for node in ast.walk(ast.parse(source, filename=filename)):
        if isinstance(node, ast.Import):
            found.extend((node.lineno, alias.name) for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
        elif (
            isinstance(node, ast.Call)
            and _call_name(node.func) in ('import_module', '__import__')
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            found.append((node.lineno, node.args[0].value))
    return found


def _call_name(func: ast.expr) -> str | None:
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        return func.attr
    return None


def violations(path: Path) -> list[str]:
    rel = path.relative_to(REPO)
    return [
        f'{rel}:{line}: imports {module!r}'
        for line, module in imported_modules(path.read_text(encoding='utf-8'), str(rel))
        if is_forbidden(module)
    ]


def test_core_modules_import_no_ros_or_bag_library():
    files = core_files()
    assert files, 'found no core module (src/*/*/core/**/*.py): this test would pass vacuously'
    problems = [v for path in files for v in violations(path)]
    assert not problems, 'core modules must not import ROS, message or bag libraries:\n' + (
        '\n'.join(problems)
    )


def test_checker_flags_every_form_of_forbidden_import():
    source = '\n'.join(
        [
            'import numpy as np',
            'import rclpy',
            'from rclpy.node import Node',
            'from sensor_msgs.msg import JointState',
            'import geometry_msgs.msg',
            'from mcap_ros2.writer import Writer',
            'from . import helpers',
            'from .ros import conversions',
            'import importlib',
            "importlib.import_module('launch_ros')",
            'def f():',
            '    import ament_index_python',
            "    return __import__('rosbags')",
            'import launchpad',
            'import msgs_tools',
            'from rcl_interfaces.msg import Parameter',
            'from spacegnc_util.ros.conversions import pose_msg',
            'from spacegnc_util.core.validation import require',
            'from episode_loop.tasks.motion_sync import Q_M0_DEG',
            'import episode_loop.graph',
        ]
    )
    flagged = sorted(module for _, module in imported_modules(source) if is_forbidden(module))
    assert flagged == sorted(
        [
            'rclpy',
            'rclpy.node',
            'sensor_msgs.msg',
            'geometry_msgs.msg',
            'mcap_ros2.writer',
            'launch_ros',
            'ament_index_python',
            'rosbags',
            'rcl_interfaces.msg',
            'spacegnc_util.ros.conversions',
            'episode_loop.graph',
        ]
    )
