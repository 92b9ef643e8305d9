"""Message backends: one builder code path for rclpy (live) and rosbags (bags, tests).

Builders in every package take a :class:`MessageBackend` and call ``backend.new(...)``,
``backend.array(...)`` and ``backend.byte(...)``; they never import rclpy or rosbags.

* :class:`RosbagsBackend` builds rosbags typestore dataclasses. It fills unset fields with
  ROS defaults and, by default, checks every given field against its declared type the way
  rclpy does with ``ROS_PYTHON_CHECK_FIELDS=1`` (float fields take ``float``, integer fields
  ``int``, never numpy scalars), so a builder that would fail live fails in CI too.
* :class:`RclpyBackend` builds rclpy message classes (imported lazily: ROS 2 only).
"""

from __future__ import annotations

import array
import importlib
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from lakecover_common.errors import LakecoverError

if TYPE_CHECKING:
    from collections.abc import Iterable

    from rosbags.typesys.store import Typestore

# ROS primitive type -> (array.array typecode, numpy dtype)
_PRIMITIVES: dict[str, tuple[str, str]] = {
    'bool': ('B', 'bool'),
    'byte': ('B', 'uint8'),
    'char': ('B', 'uint8'),
    'int8': ('b', 'int8'),
    'uint8': ('B', 'uint8'),
    'int16': ('h', 'int16'),
    'uint16': ('H', 'uint16'),
    'int32': ('i', 'int32'),
    'uint32': ('I', 'uint32'),
    'int64': ('q', 'int64'),
    'uint64': ('Q', 'uint64'),
    'float32': ('f', 'float32'),
    'float64': ('d', 'float64'),
}
_FLOATS = {'float32', 'float64'}


class MessageBackend(Protocol):
    """What a message builder needs from a runtime."""

    def new(self, msgtype: str, **fields: Any) -> Any:
        """A message of type ``pkg/msg/Name`` with the given fields, the rest at defaults."""

    def array(self, primitive: str, values: Iterable[float]) -> Any:
        """A primitive array field (``float32[]``, ``float64[9]``, ...) from plain numbers."""

    def byte(self, value: int) -> Any:
        """A ``byte`` field value (rclpy wants ``bytes``, rosbags an ``int``)."""


class RosbagsBackend:
    """Builds rosbags typestore messages, checking field types as rclpy would."""

    def __init__(self, typestore: Typestore, *, strict: bool = True) -> None:
        self.typestore = typestore
        self.strict = strict

    def new(self, msgtype: str, **fields: Any) -> Any:
        try:
            _consts, fielddefs = self.typestore.fielddefs[msgtype]
        except KeyError:
            raise LakecoverError(f'message type {msgtype} is not in the typestore') from None
        known = {name for name, _ in fielddefs}
        unknown = set(fields) - known
        if unknown:
            raise TypeError(f'{msgtype} has no field(s) {sorted(unknown)}')
        values = {}
        for name, desc in fielddefs:
            if name in fields:
                if self.strict:
                    _check_field(msgtype, name, desc, fields[name])
                values[name] = fields[name]
            else:
                values[name] = self._default(desc)
        return self.typestore.types[msgtype](**values)

    def array(self, primitive: str, values: Iterable[float]) -> np.ndarray:
        return np.asarray(list(values), dtype=_PRIMITIVES[primitive][1])

    def byte(self, value: int) -> int:
        return int(value)

    def _default(self, desc: tuple[Any, Any]) -> Any:
        nodetype, detail = desc
        kind = int(nodetype)
        if kind == 1:  # BASE
            typename = detail[0]
            if typename == 'string':
                return ''
            if typename == 'bool':
                return False
            return 0.0 if typename in _FLOATS else 0
        if kind == 2:  # NAME
            return self.new(detail)
        (subtype, subdetail), length = detail
        if int(subtype) == 1 and subdetail[0] in _PRIMITIVES:
            return np.zeros(length if kind == 3 else 0, dtype=_PRIMITIVES[subdetail[0]][1])
        if kind == 3:
            return [self._default((subtype, subdetail)) for _ in range(length)]
        return []


def _check_field(msgtype: str, name: str, desc: tuple[Any, Any], value: Any) -> None:
    """Raise TypeError where rclpy (ROS_PYTHON_CHECK_FIELDS=1) would reject ``value``."""
    nodetype, detail = desc
    kind = int(nodetype)
    where = f'{msgtype}.{name}'
    if kind == 1:
        typename = detail[0]
        # integers and byte (the backend's byte() already gave an int) take a plain int
        expected = {'string': str, 'bool': bool}.get(typename, float if typename in _FLOATS else int)
        if type(value) is not expected:
            raise TypeError(f'{where} must be a plain {typename}, got {type(value).__name__}')
    elif kind == 2:
        if getattr(value, '__msgtype__', None) != detail:
            raise TypeError(f'{where} must be a {detail}, got {type(value).__name__}')
    else:
        (subtype, subdetail), length = detail
        if int(subtype) == 1 and subdetail[0] in _PRIMITIVES:
            if not isinstance(value, np.ndarray):
                raise TypeError(f'{where} must be built with backend.array()')
        elif not isinstance(value, list):
            raise TypeError(f'{where} must be a list, got {type(value).__name__}')
        if kind == 3 and len(value) != length:
            raise TypeError(f'{where} must have {length} elements, got {len(value)}')


def interface_class(name: str) -> Any:
    """The generated Python class of an interface ``pkg/msg/Name`` or ``pkg/srv/Name``."""
    try:
        package, kind, cls = name.split('/')
    except ValueError:
        raise LakecoverError(f'{name!r} is not an interface name like pkg/msg/Name') from None
    try:
        module = importlib.import_module(f'{package}.{kind}')
    except ModuleNotFoundError:
        debian = 'ros-jazzy-' + package.replace('_', '-')
        raise LakecoverError(f'{name}: interface package {package} is not installed (apt install {debian})') from None
    try:
        return getattr(module, cls)
    except AttributeError:
        raise LakecoverError(f'{package} has no {kind} {cls}') from None


class RclpyBackend:
    """Builds rclpy messages (ROS 2 runtime only)."""

    def __init__(self) -> None:
        self._classes: dict[str, Any] = {}

    def msg_class(self, msgtype: str) -> Any:
        """The rclpy class for ``pkg/msg/Name`` (cached); a LakecoverError naming the package if
        that interface package is not installed."""
        if msgtype not in self._classes:
            self._classes[msgtype] = interface_class(msgtype)
        return self._classes[msgtype]

    def new(self, msgtype: str, **fields: Any) -> Any:
        return self.msg_class(msgtype)(**fields)

    def array(self, primitive: str, values: Iterable[float]) -> array.array:
        code = _PRIMITIVES[primitive][0]
        if primitive in _FLOATS:
            return array.array(code, [float(v) for v in values])
        return array.array(code, [int(v) for v in values])

    def byte(self, value: int) -> bytes:
        return bytes([int(value)])


__all__ = ['MessageBackend', 'RclpyBackend', 'RosbagsBackend', 'interface_class']
