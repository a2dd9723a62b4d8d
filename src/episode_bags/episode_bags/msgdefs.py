"""Schemas and type hashes of ROS 2 message types, from rosbags' type system.

A bag's schema for ``pkg/msg/Type`` is the ``ros2msg`` complete definition (the type's fields,
then each type it uses after 80 ``=`` and ``MSG: <name>``), and its channel carries the type's
RIHS01 hash. rosbags builds both (``Typestore.generate_msgdef``, ``Typestore.hash_rihs01``); its
writer does the same, and its reader checks each hash against the schema it parses, so our bags
pass the check of the library they are tested with. The text has no comments, unlike the
``.msg`` file that ``ros2 bag record`` copies: only what a decoder needs. The hash is rosidl's
but for ``char`` fields (``std_msgs/msg/Char``), which rosbags hashes as char and rosidl as uint8.

The types are those of rosbags' ROS 2 Jazzy store. A type it lacks (an interface newer than the
store, like ``nav_msgs/msg/Goals``, or a workspace's own) is parsed by rosbags
(``get_types_from_msg``) from its installed ``.msg`` file, with any type it uses that the store
lacks too, and added to the store: the recorder records whatever type the graph has.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Iterator
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, TypesysError, get_types_from_msg, get_typestore

if TYPE_CHECKING:
    from rosbags.interfaces.typing import Fielddefs, Typesdict
    from rosbags.typesys.store import Typestore


class DefinitionNotFoundError(LookupError):
    """Neither rosbags' store nor an installed ``.msg`` file defines a type it needs."""


@cache
def store() -> Typestore:
    """Where definitions and hashes come from: rosbags' Jazzy store, plus the types parsed so
    far. Built on first use (80 ms), not on import: ``spacegnc bag info`` never needs it."""
    return get_typestore(Stores.ROS2_JAZZY)


def message_definition(type_name: str) -> str:
    """The ``ros2msg`` complete definition of ``type_name`` (``pkg/msg/Type``).

    :raises DefinitionNotFoundError: naming the type that is nowhere defined.
    """
    _add_to_store(type_name)
    return store().generate_msgdef(type_name, ros_version=2)[0]


def type_hash(type_name: str) -> str:
    """RIHS01 hash of ``type_name``; ``''`` if the type is nowhere defined."""
    try:
        _add_to_store(type_name)
    except DefinitionNotFoundError:
        return ''
    return store().hash_rihs01(type_name)


def interface_file(type_name: str, suffix: str) -> Path:
    """``share/<pkg>/msg/<Type><suffix>`` of the install prefix of the type's Python package
    (a venv, a colcon install, ``/opt/ros``): where rosidl installs ``.msg`` and ``.json``.

    :raises DefinitionNotFoundError: if the package is not installed.
    """
    parts = type_name.split('/')
    if len(parts) != 3 or not all(parts):
        raise DefinitionNotFoundError(f'{type_name!r} is not a ROS 2 type name (pkg/msg/Type)')
    package, kind, name = parts
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError):
        spec = None
    if spec is None or not spec.origin:
        raise DefinitionNotFoundError(f'{type_name}: package {package} is not installed')
    # <prefix>/lib/pythonX.Y/site-packages/<package>/__init__.py
    return Path(spec.origin).parents[4] / 'share' / package / kind / f'{name}{suffix}'


def _add_to_store(type_name: str) -> None:
    """Parse ``type_name`` and the types it uses into :func:`store` unless it has them."""
    types = store()
    parsed: Typesdict = {}
    pending = [type_name]
    while pending:
        name = pending.pop()
        if name in types.fielddefs or name in parsed:
            continue
        path = interface_file(name, '.msg')
        try:
            parsed.update(get_types_from_msg(path.read_text(encoding='utf-8'), name))
        except OSError:
            raise DefinitionNotFoundError(f'{name}: no {path}') from None
        except TypesysError as exc:
            raise DefinitionNotFoundError(f'{name}: {path} does not parse: {exc}') from None
        pending += _used_types(parsed[name][1])
    if parsed:
        types.register(parsed)


def _used_types(fields: Fielddefs) -> Iterator[str]:
    """Names of the message types of rosbags' parsed ``fields`` (plain, array or sequence)."""
    for _, (node, argument) in fields:
        if node in (Nodetype.ARRAY, Nodetype.SEQUENCE):
            node, argument = argument[0]
        if node == Nodetype.NAME:
            yield argument
