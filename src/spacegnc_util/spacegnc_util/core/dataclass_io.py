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


#: The largest YAML file read, bytes (an episode file is ~10 KiB).
MAX_YAML_BYTES = 16 << 20
#: The most values a YAML document may hold once its aliases are followed: far above any
#: spacegnc file (an episode file holds ~2 000), far below an alias bomb's 10^9.
MAX_YAML_VALUES = 1_000_000


def read_yaml(path: str | Path, field: str) -> Any:
    """The YAML document in ``path`` (``None`` for an empty file).

    Hostile files are refused before they cost much: not a regular file (a device or a FIFO
    would be read forever), over :data:`MAX_YAML_BYTES`, not UTF-8, nested deeper than the
    parser recurses, an alias bomb or a document that holds itself (:func:`parse_yaml`).

    :raises ValueError: ``'<field>: cannot read <path>: <reason>'`` for a missing or unreadable
        file or invalid YAML; ``field`` is the setting the path came from.
    """
    file = Path(path)
    where = f'{field}: cannot read {file}'
    try:
        if not file.is_file():
            raise ValueError(f'{where}: ' + ('not a regular file' if file.exists()
                                             else 'no such file'))
        with file.open('rb') as stream:
            raw = stream.read(MAX_YAML_BYTES + 1)
    except OSError as exc:
        raise ValueError(f'{where}: {exc.strerror or exc}') from None
    if len(raw) > MAX_YAML_BYTES:
        raise ValueError(f'{where}: larger than {MAX_YAML_BYTES >> 20} MiB')
    try:
        text = raw.decode()
    except UnicodeDecodeError as exc:
        raise ValueError(f'{where}: not UTF-8 text (byte {exc.start})') from None
    return parse_yaml(text, where)


def parse_yaml(text: str, where: str) -> Any:
    """The YAML document ``text``; a ValueError ``'<where>: <reason>'`` for invalid YAML, one
    nested too deep to parse, or one whose aliases expand past :data:`MAX_YAML_VALUES` values
    or make it hold itself (every reader of it would walk forever)."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError(f'{where}: {yaml_reason(exc)}') from None
    except RecursionError:
        raise ValueError(f'{where}: nested too deeply') from None
    check_expansion(data, where)
    return data


def error_line(exc: BaseException) -> str:
    """A configuration error as one line: the message of a ValueError (it names the field), the
    file and the reason of an OSError (a path that cannot be used: too long, a loop, no right)."""
    if isinstance(exc, OSError) and exc.filename is not None:
        text = f'{exc.filename}: {exc.strerror or exc}'
    else:
        text = str(exc) or type(exc).__name__
    return ' '.join(text.split())


def yaml_reason(exc: yaml.YAMLError) -> str:
    """PyYAML's error on one line: what it was doing, what it found, where (its own text spans
    several lines, with the offending one quoted)."""
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        parts = [part for part in (exc.context, exc.problem) if part]
        where = f' (line {mark.line + 1}, column {mark.column + 1})' if mark else ''
        return ': '.join(parts) + where
    return ' '.join(str(exc).split())


def check_expansion(data: Any, where: str, limit: int = MAX_YAML_VALUES) -> None:
    """A ValueError ``'<where>: ...'`` when ``data`` (nested dicts, lists, tuples, as YAML or a
    weights-only pickle builds them: shared parts are one object) holds more than ``limit``
    values with each shared part counted every time it appears (what any walk of it, a JSON
    dump, a digest, visits), or holds itself; counted without walking a part twice."""
    sizes: dict[int, int] = {}
    open_: set[int] = set()
    stack: list[tuple[Any, bool]] = [(data, False)]
    while stack:
        node, closing = stack.pop()
        if not isinstance(node, (dict, list, tuple)):
            continue
        children = list(node.values()) if isinstance(node, dict) else node
        if closing:
            open_.discard(id(node))
            sizes[id(node)] = 1 + sum(sizes.get(id(c), 1) for c in children)
            if sizes[id(node)] > limit:
                raise ValueError(f'{where}: its shared parts (YAML aliases) expand to more '
                                 f'than {limit} values (an alias bomb?)')
            continue
        if id(node) in sizes:
            continue
        open_.add(id(node))
        stack.append((node, True))
        for child in children:
            if isinstance(child, (dict, list, tuple)):
                if id(child) in open_:
                    raise ValueError(f'{where}: an alias makes it hold itself')
                stack.append((child, False))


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
        unknown = sorted(set(value) - set(fields), key=str)     # keys of any type
        if unknown:
            raise ValueError(f'{path}.{unknown[0]}: unknown key (expected one of '
                             f'{", ".join(sorted(fields))})')
        kwargs = {name: _convert(hints[name], item, f'{path}.{name}')
                  for name, item in value.items()}
        try:
            return tp(**kwargs)
        except ValueError as exc:      # __post_init__ names the field; add where it sits
            raise ValueError(f'{path}: {exc}') from None
        except ArithmeticError as exc:     # a number so large that a check overflows
            extreme = [name for name, item in kwargs.items()
                       if isinstance(item, float) and not abs(item) < 1e12]
            where = f'{path}.{extreme[0]}: {kwargs[extreme[0]]!r}' if extreme else path
            raise ValueError(f'{where}: out of range ({exc})') from None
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
