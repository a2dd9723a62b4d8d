"""What ``spacegnc --help`` and ``spacegnc bag info`` import: none of torch, Pinocchio or
matplotlib (their subcommands' handlers import them only when they run).

The installed console script runs in a subprocess under a wrapper that writes ``sys.modules`` at
exit (``-X importtime`` would miss what entry points load: ``importlib.import_module`` bypasses
its timer).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from episode_bags import BagWriter
from episode_loop.graph import executable

HEAVY = ('torch', 'pinocchio', 'matplotlib')
#: ``python -c WRAPPER MODULES SCRIPT ARGS...``: run SCRIPT as ``__main__``, then write the names
#: of every imported module to the file MODULES.
WRAPPER = """
import atexit, runpy, sys
modules = sys.argv.pop(1)
atexit.register(lambda: open(modules, 'w').write('\\n'.join(sorted(sys.modules))))
sys.argv.pop(0)
runpy.run_path(sys.argv[0], run_name='__main__')
"""


def spacegnc(tmp_path: Path, *args: str) -> tuple[subprocess.CompletedProcess, set[str]]:
    """Run the console script; its result and the names of the modules it imported."""
    modules = tmp_path / 'modules.txt'
    done = subprocess.run([sys.executable, '-c', WRAPPER, str(modules),
                           str(executable('spacegnc', 'spacegnc')), *args],
                          capture_output=True, text=True, timeout=120)
    return done, set(modules.read_text().split())


def heavy(imported: set[str]) -> list[str]:
    return sorted(name for name in imported if name.split('.')[0] in HEAVY)


@pytest.fixture
def bag(tmp_path: Path) -> Path:
    """A bag of ten /clock messages, 10 ms apart."""
    path = tmp_path / 'clock'
    with BagWriter(path) as writer:
        writer.add_topic('/clock', 'rosgraph_msgs/msg/Clock')
        for i in range(10):
            # CDR: the little-endian encapsulation header, then sec and nanosec
            writer.write('/clock', b'\x00\x01\x00\x00' + i.to_bytes(4, 'little') + bytes(4),
                         i * 10_000_000)
    return path


def test_help_lists_every_subcommand_and_imports_nothing_heavy(tmp_path):
    done, imported = spacegnc(tmp_path, '--help')
    assert done.returncode == 0, done.stderr
    for command in ('bag', 'episode', 'launch', 'mc', 'report', 'run', 'train'):
        assert command in done.stdout
    assert 'spacegnc.cli' in imported      # the list is the real command's
    assert heavy(imported) == []


def test_bag_info_imports_nothing_heavy(bag, tmp_path):
    done, imported = spacegnc(tmp_path, 'bag', 'info', str(bag))
    assert done.returncode == 0, done.stderr
    assert 'Messages:    10' in done.stdout and '/clock' in done.stdout
    assert 'episode_bags.reader' in imported
    assert heavy(imported) == []


def test_a_bad_bag_exits_2_with_one_error_line(tmp_path):
    garbage = tmp_path / 'garbage'
    garbage.mkdir()
    (garbage / 'garbage_0.mcap').write_bytes(b'not a bag at all' * 100)
    done, imported = spacegnc(tmp_path, 'bag', 'info', str(garbage))
    assert done.returncode == 2
    assert done.stderr.count('\n') == 1 and done.stderr.startswith('spacegnc: error:')
    assert str(garbage) in done.stderr
    assert heavy(imported) == []
