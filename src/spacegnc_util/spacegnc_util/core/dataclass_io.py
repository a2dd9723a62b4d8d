"""Frozen config dataclasses <-> plain dicts (YAML), strictly: the bad field is always named.

Used for scenario, episode, noise and training files: ``from_dict`` rejects unknown keys, wrong
types and (through each dataclass's ``__post_init__``) impossible values, with the dotted path of
the field; :func:`load_yaml` reads such a file, naming the setting that gave its path.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

import yaml

T = TypeVar('T')


def to_dict(obj: Any) -> Any:
    """Nested dataclasses -> dicts, tuples -> lists, numpy scalars -> Python numbers."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_dict(getattr(obj, f.name))
                for f in dataclasses.fields(obj) if f.init}
    if isinstance(obj, (tuple, list)):
        return [to_dict(item) for item in obj]
    if hasattr(obj, 'tolist'):
        return obj.tolist()
    return obj


def read_yaml(path: str | Path, field: str) -> Any:
    """The YAML document in ``path`` (``None`` for an empty file).

    :raises ValueError: ``'<field>: cannot read <path>: <reason>'`` for a missing or unreadable
        file or invalid YAML; ``field`` is the setting the path came from.
    """
    file = Path(path)
    try:
        return yaml.safe_load(file.read_text())
    except OSError as exc:
        raise ValueError(f'{field}: cannot read {file}: {exc.strerror or exc}') from None
    except yaml.YAMLError as exc:
        raise ValueError(f'{field}: cannot read {file}: {exc}') from None


def load_yaml(cls: type[T], path: str | Path, field: str) -> T:
    """``cls`` from the YAML file ``path`` (an empty file gives the defaults); errors name
    ``field`` for the file itself and the file name and dotted key for a bad value."""
    data = read_yaml(path, field)
    return from_dict(cls, {} if data is None else data, Path(path).name)


def from_dict(cls: type[T], data: Any, path: str = '') -> T:
    """Build ``cls`` from ``data``; missing keys keep their defaults.

    :raises ValueError: ``'<path>: <reason>'`` for an unknown key, a wrong type or a value the
        dataclass rejects.
    """
    return _convert(cls, data, path or cls.__name__)


def _convert(tp: Any, value: Any, path: str) -> Any:
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ValueError(f'{path}: expected a mapping, got {type(value).__name__}')
        hints = typing.get_type_hints(tp)
        fields = {f.name: f for f in dataclasses.fields(tp) if f.init}
        unknown = sorted(set(value) - set(fields))
        if unknown:
            raise ValueError(f'{path}.{unknown[0]}: unknown key (expected one of '
                             f'{", ".join(sorted(fields))})')
        kwargs = {name: _convert(hints[name], item, f'{path}.{name}')
                  for name, item in value.items()}
        try:
            return tp(**kwargs)
        except ValueError as exc:      # __post_init__ names the field; add where it sits
            raise ValueError(f'{path}: {exc}') from None
    if origin in (typing.Union, types.UnionType):
        options = typing.get_args(tp)
        if value is None and type(None) in options:
            return None
        (inner,) = [option for option in options if option is not type(None)]
        return _convert(inner, value, path)
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ValueError(f'{path}: expected a list, got {type(value).__name__}')
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], item, f'{path}[{i}]') for i, item in enumerate(value))
        if len(value) != len(args):
            raise ValueError(f'{path}: expected {len(args)} values, got {len(value)}')
        return tuple(_convert(arg, item, f'{path}[{i}]')
                     for i, (arg, item) in enumerate(zip(args, value, strict=True)))
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f'{path}: expected a number, got {value!r}')
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f'{path}: expected an integer, got {value!r}')
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ValueError(f'{path}: expected true or false, got {value!r}')
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ValueError(f'{path}: expected a string, got {value!r}')
        return value
    raise TypeError(f'{path}: unsupported field type {tp!r}')
