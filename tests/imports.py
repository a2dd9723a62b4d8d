"""The absolute imports of a Python file, read with :mod:`ast` (lazy ones included), for the
tests that check who imports what (``test_layout.py``, ``test_package_deps.py``)."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path


def top_level_imports(path: Path) -> Iterator[tuple[str, int]]:
    """``(top-level module, line)`` of every absolute import in ``path``, in file order."""
    for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'), filename=str(path))):
        if isinstance(node, ast.Import):
            modules = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            modules = [node.module]
        else:
            continue
        for module in modules:
            yield module.split('.')[0], node.lineno
