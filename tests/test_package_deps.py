"""Every package.xml declares what its package imports, with keys rosdep can resolve: the
``rosdep check --from-paths src`` of this repository, without network.

Each package's modules (``src/<pkg>/<pkg>/**``, ``launch/``) and tests (``test/``) are read with
:mod:`ast`, lazy imports included. A module outside the standard library must come from a key
the package declares: an ``exec_depend`` (or ``depend``) for what the package imports, that or a
``test_depend`` for what its tests import. The module -> key map is ``tools/rosdep_keys.yaml``:
third-party keys (each with its pip distribution, which must be pinned in requirements.lock),
ROS 2 Jazzy packages, and the workspace's own packages. Every key a package.xml names must be
one of those, and every key rosdistro lacks must have its rule in ``tools/rosdep/spacegnc.yaml``.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest
import yaml
from catkin_pkg.package import parse_package
from imports import top_level_imports

REPO = Path(__file__).resolve().parents[1]
KEYS = yaml.safe_load((REPO / 'tools' / 'rosdep_keys.yaml').read_text())
RULES = yaml.safe_load((REPO / 'tools' / 'rosdep' / 'spacegnc.yaml').read_text())
PACKAGES = sorted(path.parent.name for path in REPO.glob('src/*/package.xml'))
#: top-level module -> the key that provides it
PROVIDER = {module: key for key, entry in KEYS['keys'].items() for module in entry['imports']}
PROVIDER.update({name: name for name in KEYS['ros'] + PACKAGES})


def normalise(name: str) -> str:
    """A distribution name as PEP 503 compares them."""
    return re.sub(r'[-_.]+', '-', name).lower()


def imported(files: list[Path]) -> dict[str, str]:
    """Top-level non-stdlib module -> the first ``file:line`` importing it."""
    found: dict[str, str] = {}
    for path in files:
        for top, line in top_level_imports(path):
            if top not in sys.stdlib_module_names and top != '__future__':
                where = path.relative_to(REPO) if path.is_relative_to(REPO) else path
                found.setdefault(top, f'{where}:{line}')
    return found


def sources(package: str) -> tuple[list[Path], list[Path]]:
    """The package's own files and its tests' files."""
    root = REPO / 'src' / package
    own = sorted((root / package).rglob('*.py')) + sorted((root / 'launch').glob('*.py'))
    return own, sorted((root / 'test').rglob('*.py'))


def declared(package: str) -> tuple[set[str], set[str]]:
    """The keys of the package's exec (and plain) depends, and of its test depends."""
    manifest = parse_package(str(REPO / 'src' / package / 'package.xml'))
    run = {d.name for d in manifest.exec_depends + manifest.build_export_depends}
    return run, {d.name for d in manifest.test_depends}


@pytest.mark.parametrize('package', PACKAGES)
def test_the_package_declares_every_module_it_imports(package):
    run, test = declared(package)
    own, tests = sources(package)
    missing = []
    for files, keys, tag in ((own, run, 'exec_depend'), (tests, run | test, 'test_depend')):
        for module, where in sorted(imported(files).items()):
            if module == package:
                continue
            key = PROVIDER.get(module)
            if key is None:
                missing.append(f'{where}: {module} has no key in tools/rosdep_keys.yaml')
            elif key not in keys:
                missing.append(f'{where}: imports {module}: <{tag}>{key}</{tag}> missing')
    assert not missing, '\n'.join(missing)


@pytest.mark.parametrize('package', PACKAGES)
def test_every_key_the_package_declares_resolves(package):
    run, test = declared(package)
    known = set(KEYS['keys']) | set(KEYS['ros']) | set(PACKAGES)
    assert sorted((run | test) - known) == []


def test_every_key_rosdistro_lacks_has_its_rule_here_with_its_pip_package():
    ours = {key: entry['pip'] for key, entry in KEYS['keys'].items()
            if entry['defined_by'] == 'spacegnc'}
    assert set(RULES) == set(ours)
    for key, pip in ours.items():
        for platform, rule in RULES[key].items():
            assert rule == {'pip': {'packages': [pip]}}, (key, platform)
    assert {entry['defined_by'] for entry in KEYS['keys'].values()} == {'rosdistro', 'spacegnc'}


def test_every_keys_pip_distribution_is_pinned():
    lock = {normalise(line.split('==')[0])
            for line in (REPO / 'requirements.lock').read_text().splitlines()
            if '==' in line and not line.startswith('#')}
    unpinned = [key for key, entry in KEYS['keys'].items() if normalise(entry['pip']) not in lock]
    assert unpinned == []


def test_the_scan_sees_lazy_imports_and_leaves_the_standard_library(tmp_path):
    module = tmp_path / 'module.py'
    module.write_text('import os\nfrom __future__ import annotations\n\n\ndef load():\n'
                      '    import torch.nn\n    from yaml import safe_load\n    from . import x\n')
    assert set(imported([module])) == {'torch', 'yaml'}
