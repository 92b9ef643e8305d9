"""rosbag2 bags in MCAP storage (with metadata.yaml), written and read through rosbags.

Bags written here are read by ``ros2 bag info/play`` on Jazzy and by rosbags. Each topic is
recorded with the QoS it is published with, so ``ros2 bag play`` offers transient-local
topics (paths, datum) as transient-local.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

from rosbags.highlevel import AnyReader
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

from lakecover_common.errors import LakecoverError
from lakecover_common.types import typestore

QosName = Literal['default', 'sensor', 'latched']

_UNSET = QosTime(0, 0)


def _qos(reliability: QosReliability, durability: QosDurability, depth: int) -> Qos:
    return Qos(
        QosHistory.KEEP_LAST,
        depth,
        reliability,
        durability,
        _UNSET,
        _UNSET,
        QosLiveliness.AUTOMATIC,
        _UNSET,
        False,
    )


QOS: dict[str, Qos] = {
    'default': _qos(QosReliability.RELIABLE, QosDurability.VOLATILE, 10),
    'sensor': _qos(QosReliability.BEST_EFFORT, QosDurability.VOLATILE, 5),
    'latched': _qos(QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL, 1),
}


@dataclass(frozen=True)
class BagMessage:
    """One recorded message: topic, type, receive time (ns) and the decoded message."""

    topic: str
    msgtype: str
    stamp: int
    msg: Any


class BagWriter:
    """Writes messages to a new bag directory; topics are registered on first write.

    The bag is written under ``.PATH.partial/`` and moved to ``PATH`` when closed without error,
    so a failed run never leaves a half-written bag under the final name. With ``compress`` the
    storage file is zstd-compressed whole (rosbag2 ``compression_mode: file``), as the bags
    committed to the repository are.
    """

    def __init__(self, path: str | Path, *, compress: bool = False) -> None:
        self.path = Path(path)
        if self.path.exists():
            raise LakecoverError(f'{self.path} already exists; choose a new bag directory')
        self._scratch = self.path.with_name(f'.{self.path.name}.partial')
        if self._scratch.exists():
            shutil.rmtree(self._scratch)
        self._scratch.mkdir(parents=True)
        self._store = typestore()
        self._writer = Writer(self._scratch / self.path.name, version=8, storage_plugin=StoragePlugin.MCAP)
        if compress:
            self._writer.set_compression(CompressionMode.FILE, CompressionFormat.ZSTD)
        self._connections: dict[str, Any] = {}

    def __enter__(self) -> BagWriter:
        self._writer.open()
        return self

    def __exit__(self, etype: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None) -> None:
        self._writer.close()
        if etype is None:
            (self._scratch / self.path.name).rename(self.path)
        shutil.rmtree(self._scratch, ignore_errors=True)

    def write(self, topic: str, msg: Any, stamp: int, qos: QosName = 'default') -> None:
        """Serialise ``msg`` (a rosbags message) onto ``topic`` at receive time ``stamp`` ns."""
        msgtype = msg.__msgtype__
        conn = self._connections.get(topic)
        if conn is None:
            conn = self._writer.add_connection(topic, msgtype, typestore=self._store, offered_qos_profiles=[QOS[qos]])
            self._connections[topic] = conn
        elif conn.msgtype != msgtype:
            raise LakecoverError(f'topic {topic} already carries {conn.msgtype}, not {msgtype}')
        self._writer.write(conn, int(stamp), self._store.serialize_cdr(msg, msgtype))


@dataclass(frozen=True)
class RawMessage:
    """One recorded message as stored: topic, type, receive time (ns), CDR bytes, and whether
    the topic was offered transient-local (latched) or best-effort (sensor data)."""

    topic: str
    msgtype: str
    stamp: int
    data: bytes
    qos: QosName


def read_bag(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[BagMessage]:
    """Every message of ``topics`` (all when None) in receive-time order."""
    for m in read_raw(path, topics):
        yield BagMessage(m.topic, m.msgtype, m.stamp, typestore().deserialize_cdr(m.data, m.msgtype))


def read_raw(path: str | Path, topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
    """Every message of ``topics`` (all when None) in receive-time order, still serialised."""
    path = _bag_path(path)
    wanted = None if topics is None else set(topics)
    try:
        with AnyReader([path], default_typestore=typestore()) as reader:
            conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
            qos = {c.id: _qos_name(c) for c in conns}
            for conn, stamp, raw in reader.messages(connections=conns):
                yield RawMessage(conn.topic, conn.msgtype, stamp, bytes(raw), qos[conn.id])
    except (OSError, ValueError) as exc:
        raise LakecoverError(f'cannot read bag {path}: {exc}') from exc


def bag_topics(path: str | Path) -> dict[str, str]:
    """Topic → message type of every connection of a bag (nothing is read but the index)."""
    path = _bag_path(path)
    try:
        with AnyReader([path], default_typestore=typestore()) as reader:
            return {c.topic: c.msgtype for c in reader.connections}
    except (OSError, ValueError) as exc:
        raise LakecoverError(f'cannot read bag {path}: {exc}') from exc


def _bag_path(path: str | Path) -> Path:
    path = Path(path)
    if not (path / 'metadata.yaml').exists() and not path.is_file():
        raise LakecoverError(f'{path} is not a rosbag2 bag (no metadata.yaml)')
    return path


def _qos_name(conn: Any) -> QosName:
    """The QoS class a bag connection was offered with (default when the bag does not say)."""
    profiles = getattr(conn.ext, 'offered_qos_profiles', None) or []
    if not profiles or isinstance(profiles, str):
        return 'default'
    first = profiles[0]
    if first.durability == QosDurability.TRANSIENT_LOCAL:
        return 'latched'
    return 'sensor' if first.reliability == QosReliability.BEST_EFFORT else 'default'
