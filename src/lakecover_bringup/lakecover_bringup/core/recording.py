"""Every drive recorded: serialized messages → rosbag2 MCAP bags that rotate by size into a folder,
with a disk-space floor that stops the recording (an ERROR status) before the disk fills.

ROS-free: the node hands over the CDR bytes rclpy received (``raw=True``), tests hand over bytes
serialized by rosbags. Each rotated bag is a complete rosbag2 bag of its own
(``FOLDER/PREFIX_YYYYmmddTHHMMSSZ_NNN/``, metadata.yaml + .mcap) that ``read_bag`` and
``ros2 bag`` read as it is; the latest transient-local messages (path, datum, navigable grid,
the progress node's seen grid, progress and remainder) are written again at the start of every
bag, so each bag can be replayed alone.

With ``compression: zstd`` (the default) each MCAP chunk (1 MiB of messages, rosbags' chunk size)
is zstd-compressed inside the .mcap (rosbag2's storage compression, which ``ros2 bag``, rosbags
and the ``mcap`` library read); a repeated seen grid shrinks by two orders of magnitude. A bag's
size is counted on disk: the bytes of its file so far plus the open chunk at its uncompressed size
(it reaches the disk, compressed, when it closes). Each chunk is flushed to the file as it closes,
so a killed recorder loses the open chunk and its bag's summary, compressed or not: the ``mcap``
stream reader still reads every chunk before it.
"""

from __future__ import annotations

import contextlib
import shutil
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

from dragonfly_radar_driver.messages import FRAMES_TOPIC, SCAN_TOPIC, TARGETS_TOPIC
from lakecover_common.bag import QOS, QosName
from lakecover_common.errors import LakecoverError
from lakecover_common.messages import DIAG_ERROR, DIAG_OK, DIAG_WARN
from lakecover_common.params import ParamSpec
from lakecover_common.types import typestore
from lakecover_progress.messages import PROGRESS_TOPIC, REMAINING_TOPIC, SEEN_TOPIC
from obstacle_monitor.messages import (
    DATUM_TOPIC,
    NAVIGABLE_TOPIC,
    PATH_TOPIC,
    SAFE_TOPIC,
    STOP_TOPIC,
    TF_STATIC_TOPIC,
    TF_TOPIC,
)
from wit_gps_driver.messages import FIX_TOPIC, IMU_TOPIC, RAW_TOPIC, TIME_TOPIC, VEL_TOPIC

MB = 1_000_000
NS_PER_S = 1_000_000_000
MESSAGE_OVERHEAD = 31  # bytes an MCAP message record adds to its payload (opcode, length, channel, seq, 2 stamps)
DIAGNOSTICS_TOPIC = '/diagnostics'
NODE_NAME = 'lakecover_recorder'
DIAGNOSTIC_NAME = f'{NODE_NAME}: drive bags'
# keys of the recorder's diagnostic values that the preflight reads
FREE_MB, MIN_FREE_MB, RATE_MB_PER_S = 'free_mb', 'min_free_mb', 'rate_mb_per_s'
COMPRESSIONS = ('zstd', 'none')


@dataclass(frozen=True)
class RecordedTopic:
    """A topic the recorder subscribes: name, type, the QoS it is published with, queue depth."""

    name: str
    msgtype: str
    qos: QosName
    depth: int = 10


RECORDED: tuple[RecordedTopic, ...] = (
    RecordedTopic(RAW_TOPIC, 'std_msgs/msg/UInt8MultiArray', 'sensor', 100),
    RecordedTopic(FIX_TOPIC, 'sensor_msgs/msg/NavSatFix', 'sensor'),
    RecordedTopic(VEL_TOPIC, 'geometry_msgs/msg/TwistStamped', 'sensor'),
    RecordedTopic(TIME_TOPIC, 'sensor_msgs/msg/TimeReference', 'sensor'),
    RecordedTopic(IMU_TOPIC, 'sensor_msgs/msg/Imu', 'sensor', 50),
    RecordedTopic(FRAMES_TOPIC, 'can_msgs/msg/Frame', 'sensor', 256),
    RecordedTopic(SCAN_TOPIC, 'sensor_msgs/msg/LaserScan', 'sensor', 50),
    RecordedTopic(TARGETS_TOPIC, 'radar_msgs/msg/RadarScan', 'sensor', 50),
    RecordedTopic(PATH_TOPIC, 'nav_msgs/msg/Path', 'latched', 1),
    RecordedTopic(SAFE_TOPIC, 'nav_msgs/msg/Path', 'latched', 1),
    RecordedTopic(DATUM_TOPIC, 'sensor_msgs/msg/NavSatFix', 'latched', 1),
    RecordedTopic(NAVIGABLE_TOPIC, 'nav_msgs/msg/OccupancyGrid', 'latched', 1),
    RecordedTopic(SEEN_TOPIC, 'nav_msgs/msg/OccupancyGrid', 'latched', 1),
    RecordedTopic(PROGRESS_TOPIC, 'std_msgs/msg/String', 'latched', 1),
    RecordedTopic(REMAINING_TOPIC, 'nav_msgs/msg/Path', 'latched', 1),
    RecordedTopic(STOP_TOPIC, 'std_msgs/msg/Bool', 'default'),
    RecordedTopic(TF_TOPIC, 'tf2_msgs/msg/TFMessage', 'default', 100),
    RecordedTopic(TF_STATIC_TOPIC, 'tf2_msgs/msg/TFMessage', 'latched', 1),
    RecordedTopic(DIAGNOSTICS_TOPIC, 'diagnostic_msgs/msg/DiagnosticArray', 'default', 50),
)
_QOS_OF = {t.name: t.qos for t in RECORDED}

PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec('folder', '~/bags', 'directory the drive bags are written into (created if missing; ~ expanded)'),
    ParamSpec('prefix', 'drive', 'bag names: PREFIX_YYYYmmddTHHMMSSZ_NNN (UTC start of the drive, split number)'),
    ParamSpec(
        'max_bag_mb',
        512.0,
        'a bag is closed and the next begun once its file reaches this size on disk, its open chunk counted '
        'uncompressed (MB; the closing summary adds about 0.3 kB a chunk, metadata.yaml a few kB)',
        low=0.001,
        high=1e6,
    ),
    ParamSpec(
        'compression',
        'zstd',
        'zstd: each MCAP chunk zstd-compressed inside the bag (rosbag2 storage compression); none: stored as received',
        choices=COMPRESSIONS,
    ),
    ParamSpec(
        'min_free_mb', 2000.0, 'recording stops with an ERROR when less disk than this is free (MB)', low=0.0, high=1e9
    ),
    ParamSpec('check_interval', 1.0, 'seconds of messages between free-space checks', low=0.01, high=60.0),
)


def free_bytes(path: Path) -> int:
    """Bytes free for an unprivileged user on the file system holding ``path``."""
    return shutil.disk_usage(path).free


def bag_name(prefix: str, start_ns: int, index: int) -> str:
    """``PREFIX_YYYYmmddTHHMMSSZ_NNN`` for the drive that began at ``start_ns`` (UTC) and split ``index``."""
    start = datetime.fromtimestamp(start_ns // NS_PER_S, tz=timezone.utc)
    return f'{prefix}_{start:%Y%m%dT%H%M%SZ}_{index:03d}'


@dataclass(frozen=True)
class RecorderStatus:
    """One diagnostic status of the recorder: level, one-line message, key/values."""

    level: int
    message: str
    values: dict[str, str]


def disk_bytes(bag: Path) -> int:
    """Bytes the files of a closed bag folder take (.mcap and metadata.yaml)."""
    return sum(f.stat().st_size for f in bag.iterdir() if f.is_file())


class _Bag:
    """One open rosbag2 MCAP bag: connections registered on first write, its size on disk counted.

    Reads two attributes of rosbags' MCAP storage writer (``storage.bio``, the .mcap file, and
    ``storage.chunks``, the chunks written to it), as rosbags 0.10 and 0.11 have them; the rotation
    and kill tests of test_recording fail if a later rosbags renames them."""

    def __init__(self, path: Path, compression: str) -> None:
        self.path = path
        self._writer = Writer(path, version=8, storage_plugin=StoragePlugin.MCAP)
        if compression == 'zstd':
            self._writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self._writer.open()
        self._storage = self._writer.storage
        self._chunks = 0
        self._pending = 0  # message bytes of the open chunk, not in the file yet
        self._connections: dict[str, Any] = {}

    @property
    def bytes(self) -> int:
        """Size on disk so far: the file written, plus the open chunk uncompressed."""
        return self._storage.bio.tell() + self._pending

    def write(self, topic: str, msgtype: str, data: bytes, stamp: int) -> None:
        conn = self._connections.get(topic)
        if conn is None:
            qos = QOS[_QOS_OF.get(topic, 'default')]
            conn = self._writer.add_connection(topic, msgtype, typestore=typestore(), offered_qos_profiles=[qos])
            self._connections[topic] = conn
        elif conn.msgtype != msgtype:
            raise LakecoverError(f'topic {topic} already carries {conn.msgtype}, not {msgtype}')
        self._writer.write(conn, int(stamp), data)
        self._pending += len(data) + MESSAGE_OVERHEAD
        if len(self._storage.chunks) != self._chunks:  # this message closed a chunk: to the disk now
            self._chunks = len(self._storage.chunks)
            self._storage.bio.flush()
            self._pending = 0

    def close(self) -> int:
        """Finish the bag (summary, metadata.yaml); its bytes on disk."""
        self._writer.close()
        return disk_bytes(self.path)


class DriveRecorder:
    """Writes serialized messages into size-rotated bags under ``folder`` until closed, or until
    free space falls below ``min_free_bytes`` (then the open bag is closed, nothing more is
    written and :meth:`status` is an ERROR). ``free`` is the free-space function (tests fake it);
    it is asked when a bag opens and every ``check_interval_ns`` of message time."""

    def __init__(
        self,
        folder: str | Path,
        *,
        prefix: str = 'drive',
        max_bag_bytes: int,
        min_free_bytes: int,
        check_interval_ns: int = NS_PER_S,
        compression: str = 'zstd',
        free: Callable[[Path], int] = free_bytes,
    ) -> None:
        if compression not in COMPRESSIONS:
            raise LakecoverError(f'compression must be one of {", ".join(COMPRESSIONS)}, got {compression!r}')
        self.compression = compression
        self.folder = Path(folder).expanduser()
        self.prefix = prefix
        self.max_bag_bytes = int(max_bag_bytes)
        self.min_free_bytes = int(min_free_bytes)
        self.check_interval_ns = int(check_interval_ns)
        self._free = free
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise LakecoverError(f'cannot create the bag folder {self.folder}: {exc.strerror or exc}') from exc
        self.bags: list[Path] = []  # closed bags, oldest first
        self.stopped: str | None = None  # why recording stopped, once it has
        self.messages = 0
        self.dropped = 0
        self.recorded_bytes = 0  # message bytes as received (MCAP records, uncompressed)
        self.closed_disk_bytes = 0  # bytes on disk of the closed bags
        self.free_at_check: int | None = None
        self._bag: _Bag | None = None
        self._start_ns: int | None = None
        self._first_ns: int | None = None
        self._last_ns: int | None = None
        self._last_check_ns: int | None = None
        self._index = 0
        self._latched: dict[str, tuple[str, bytes, int]] = {}

    @classmethod
    def from_params(cls, values: dict[str, Any], free: Callable[[Path], int] = free_bytes) -> DriveRecorder:
        """A recorder configured by checked :data:`PARAMS` values."""
        return cls(
            values['folder'],
            prefix=values['prefix'],
            max_bag_bytes=round(values['max_bag_mb'] * MB),
            min_free_bytes=round(values['min_free_mb'] * MB),
            check_interval_ns=round(values['check_interval'] * NS_PER_S),
            compression=values['compression'],
            free=free,
        )

    @property
    def current(self) -> Path | None:
        """The bag being written, if any."""
        return None if self._bag is None else self._bag.path

    @property
    def disk_bytes(self) -> int:
        """Bytes on disk of every bag of this drive: the closed ones, and the open one as :class:`_Bag` counts it."""
        return self.closed_disk_bytes + (0 if self._bag is None else self._bag.bytes)

    def write(self, topic: str, msgtype: str, data: bytes, stamp: int) -> bool:
        """Record one serialized message received at ``stamp`` ns; whether it was recorded."""
        if _QOS_OF.get(topic) == 'latched':
            self._latched[topic] = (msgtype, bytes(data), stamp)
        if self.stopped is not None:
            self.dropped += 1
            return False
        if self._first_ns is None:
            self._first_ns = stamp
        self._last_ns = max(stamp, self._last_ns or stamp)
        try:
            due = self._last_check_ns is None or stamp - self._last_check_ns >= self.check_interval_ns
            if (self._bag is None or due) and not self._enough_space(stamp):
                self.dropped += 1
                return False
            bag = self._bag or self._open(stamp, skip=topic)
            bag.write(topic, msgtype, data, stamp)
            self.messages += 1
            self.recorded_bytes += len(data) + MESSAGE_OVERHEAD
            if bag.bytes >= self.max_bag_bytes:
                self._close_bag()
        except OSError as exc:
            self._stop(f'writing {self.current or self.folder} failed: {exc.strerror or exc}')
            self.dropped += 1
            return False
        return True

    def close(self) -> None:
        """Close the open bag (call on shutdown; a bag is only complete once closed)."""
        try:
            self._close_bag()
        except OSError as exc:
            self._stop(f'closing the bag failed: {exc.strerror or exc}')

    def status(self, missing: Sequence[str] = ()) -> RecorderStatus:
        """The recorder's diagnostic status; ``missing`` lists topics it cannot subscribe (WARN)."""
        span_s = 0.0 if self._first_ns is None or self._last_ns is None else (self._last_ns - self._first_ns) / NS_PER_S
        rate = self.disk_bytes / MB / span_s if span_s > 0 else 0.0
        values = {
            'folder': str(self.folder),
            'bag': '' if self.current is None else self.current.name,
            'bags_closed': str(len(self.bags)),
            'messages': str(self.messages),
            'dropped': str(self.dropped),
            'recorded_mb': f'{self.recorded_bytes / MB:.3f}',
            'disk_mb': f'{self.disk_bytes / MB:.3f}',
            'compression': self.compression,
            FREE_MB: '?' if self.free_at_check is None else f'{self.free_at_check / MB:.1f}',
            MIN_FREE_MB: f'{self.min_free_bytes / MB:.1f}',
            RATE_MB_PER_S: f'{rate:.6f}',
        }
        if missing:
            values['not_recorded'] = ', '.join(missing)
        if self.stopped is not None:
            return RecorderStatus(DIAG_ERROR, f'recording stopped: {self.stopped}', values)
        where = self.current.name if self.current is not None else 'waiting for messages'
        if missing:
            return RecorderStatus(DIAG_WARN, f'recording {where}; cannot record {", ".join(missing)}', values)
        return RecorderStatus(DIAG_OK, f'recording {where}', values)

    def _enough_space(self, stamp: int) -> bool:
        self._last_check_ns = stamp
        self.free_at_check = int(self._free(self.folder))
        if self.free_at_check >= self.min_free_bytes:
            return True
        self._stop(
            f'{self.free_at_check / MB:.0f} MB free in {self.folder}, below the {self.min_free_bytes / MB:.0f} MB floor'
        )
        return False

    def _stop(self, why: str) -> None:
        self.stopped = why
        # a bag that cannot be finished (its summary does not fit) keeps what reached the disk
        with contextlib.suppress(OSError):
            self._close_bag()

    def _open(self, stamp: int, skip: str) -> _Bag:
        if self._start_ns is None:
            self._start_ns = stamp
        path = self.folder / bag_name(self.prefix, self._start_ns, self._index)
        while path.exists():  # a restart within the same second: keep the older bags
            self._index += 1
            path = self.folder / bag_name(self.prefix, self._start_ns, self._index)
        self._index += 1
        self._bag = _Bag(path, self.compression)
        for topic, (msgtype, data, latched_stamp) in self._latched.items():
            if topic != skip:
                self._bag.write(topic, msgtype, data, latched_stamp)
        return self._bag

    def _close_bag(self) -> None:
        bag, self._bag = self._bag, None
        if bag is not None:
            self.closed_disk_bytes += bag.close()
            self.bags.append(bag.path)
