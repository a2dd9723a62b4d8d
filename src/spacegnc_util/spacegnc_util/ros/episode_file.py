"""Read one node's section of the episode file written by ``spacegnc launch``."""

from __future__ import annotations

from pathlib import Path
from typing import TypeVar

from ..core.dataclass_io import from_dict, read_yaml

T = TypeVar('T')


def load_section(path: str, section: str, cls: type[T]) -> T:
    """``cls`` built from ``section`` of the YAML file at ``path``.

    :raises ValueError: naming the file, the section or the bad field.
    """
    if not path:
        raise ValueError('episode_file: parameter not set (spacegnc launch sets it)')
    file = Path(path)
    data = read_yaml(file, 'episode_file')
    if not isinstance(data, dict) or section not in data:
        raise ValueError(f'episode_file: {file} has no {section!r} section')
    return from_dict(cls, data[section], f'{file.name}:{section}')
