"""Message contents in and out of the monitor, for both runtimes."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from lakecover_common.backend import MessageBackend
from lakecover_common.messages import (
    Pose2D,
    fix_fields,
    header,
    imu_orientation,
    path_msg,
    quaternion_yaw,
    stamp_ns,
    yaw_quaternion,
)
from obstacle_monitor.core.monitor import Monitor, ScanData, Update
from obstacle_monitor.core.obstacles import Obstacle

PATH_TOPIC = '/lakecover/path'
DATUM_TOPIC = '/lakecover/datum'
NAVIGABLE_TOPIC = '/lakecover/navigable'
SCAN_TOPIC = '/radar/scan'
FIX_TOPIC = '/gps/fix'
IMU_TOPIC = '/imu/data'
VEL_TOPIC = '/gps/vel'
SAFE_TOPIC = '/lakecover/path_safe'
STOP_TOPIC = '/obstacle_monitor/stop'
TF_TOPIC = '/tf'
TF_STATIC_TOPIC = '/tf_static'
MARKERS_TOPIC = '/obstacle_monitor/markers'
CYLINDER, SPHERE, ADD, DELETEALL = 3, 2, 0, 3


def scan_data(msg: Any) -> ScanData:
    return ScanData(
        stamp_ns(msg.header.stamp),
        float(msg.angle_min),
        float(msg.angle_increment),
        float(msg.range_min),
        float(msg.range_max),
        [float(r) for r in msg.ranges],
    )


def imu_yaw(msg: Any) -> tuple[int, float] | None:
    """(stamp, ENU yaw) of an Imu, None when it carries no orientation (REP 145: cov[0] = −1)."""
    stamp, orientation = imu_orientation(msg)
    return None if orientation is None else (stamp, quaternion_yaw(msg.orientation))


def velocity(msg: Any) -> tuple[int, float, float]:
    return stamp_ns(msg.header.stamp), float(msg.twist.linear.x), float(msg.twist.linear.y)


def map_frame(plan: Any) -> str:
    """The frame the monitor's outputs are in: the plan's (``map`` before any plan arrives)."""
    return (plan.header.frame_id if plan is not None else '') or 'map'


def safe_path_msg(backend: MessageBackend, monitor: Monitor, plan: Any, stamp: int) -> Any:
    """lakecover/path_safe: the plan's own message, bit for bit, while nothing is rerouted; else
    the rerouted poses in the plan's frame, stamped ``stamp`` (ns)."""
    if monitor.result.untouched:
        return plan
    return path_msg(backend, stamp, map_frame(plan), monitor.safe)


def _transform(backend: MessageBackend, stamp: int, parent: str, child: str, pose: Pose2D) -> Any:
    """geometry_msgs/TransformStamped placing ``child`` at a planar ``pose`` in ``parent``."""
    return backend.new(
        'geometry_msgs/msg/TransformStamped',
        header=header(backend, stamp, parent),
        child_frame_id=child,
        transform=backend.new(
            'geometry_msgs/msg/Transform',
            translation=backend.new('geometry_msgs/msg/Vector3', x=float(pose.x), y=float(pose.y), z=0.0),
            rotation=yaw_quaternion(backend, pose.yaw),
        ),
    )


def boat_tf_msg(backend: MessageBackend, monitor: Monitor, stamp: int, frame: str, pose: Pose2D) -> Any:
    """/tf: the boat (base_frame) in the map frame ``frame`` at ``stamp`` (ns), so RViz can draw
    the scan and the boat over the plan."""
    child = monitor.options['base_frame']
    return backend.new('tf2_msgs/msg/TFMessage', transforms=[_transform(backend, stamp, frame, child, pose)])


def mount_tf_msg(backend: MessageBackend, monitor: Monitor, stamp: int) -> Any:
    """/tf_static: the radar (radar_frame) on the boat, from the radar_x/y/yaw mount parameters."""
    o = monitor.options
    mount = Pose2D(o['radar_x'], o['radar_y'], o['radar_yaw'])
    return backend.new(
        'tf2_msgs/msg/TFMessage', transforms=[_transform(backend, stamp, o['base_frame'], o['radar_frame'], mount)]
    )


def bool_msg(backend: MessageBackend, value: bool) -> Any:
    return backend.new('std_msgs/msg/Bool', data=bool(value))


def _color(backend: MessageBackend, r: float, g: float, b: float, a: float) -> Any:
    return backend.new('std_msgs/msg/ColorRGBA', r=float(r), g=float(g), b=float(b), a=float(a))


def _marker(
    backend: MessageBackend,
    stamp: int,
    frame: str,
    ns: str,
    i: int,
    kind: int,
    x: float,
    y: float,
    diameter: float,
    height: float,
    color: Any,
) -> Any:
    pose = backend.new(
        'geometry_msgs/msg/Pose',
        position=backend.new('geometry_msgs/msg/Point', x=float(x), y=float(y), z=0.0),
        orientation=yaw_quaternion(backend, 0.0),
    )
    return backend.new(
        'visualization_msgs/msg/Marker',
        header=header(backend, stamp, frame),
        ns=ns,
        id=int(i),
        type=kind,
        action=ADD,
        pose=pose,
        scale=backend.new('geometry_msgs/msg/Vector3', x=float(diameter), y=float(diameter), z=float(height)),
        color=color,
    )


def markers_msg(
    backend: MessageBackend,
    stamp: int,
    frame: str,
    obstacles: Sequence[Obstacle],
    clearance: float,
    skipped: Sequence[Pose2D],
) -> Any:
    """Obstacles (red), their keep-outs (translucent orange) and skipped stations (grey)."""
    items = [backend.new('visualization_msgs/msg/Marker', header=header(backend, stamp, frame), action=DELETEALL)]
    red, orange, grey = (
        _color(backend, 1, 0, 0, 0.9),
        _color(backend, 1, 0.5, 0, 0.25),
        _color(backend, 0.5, 0.5, 0.5, 0.9),
    )
    for i, o in enumerate(obstacles):
        items.append(_marker(backend, stamp, frame, 'obstacles', i, CYLINDER, o.x, o.y, 2 * o.radius, 2.0, red))
        items.append(
            _marker(backend, stamp, frame, 'keep_out', i, CYLINDER, o.x, o.y, 2 * (o.radius + clearance), 0.2, orange)
        )
    for i, p in enumerate(skipped):
        items.append(_marker(backend, stamp, frame, 'skipped_stations', i, SPHERE, p.x, p.y, 1.5, 1.5, grey))
    return backend.new('visualization_msgs/msg/MarkerArray', markers=items)


def apply_input(monitor: Monitor, topic: str, msg: Any) -> Update | None:
    """Hand one sensor message (datum, fix, IMU, velocity or scan topic) to the monitor;
    a scan returns the monitor's update."""
    if topic == DATUM_TOPIC:
        monitor.on_datum(msg.latitude, msg.longitude, msg.altitude)
    elif topic == FIX_TOPIC:
        monitor.tracker.on_fix(*fix_fields(msg))
    elif topic == IMU_TOPIC:
        yaw = imu_yaw(msg)
        if yaw is not None:
            monitor.tracker.on_imu_yaw(*yaw)
    elif topic == VEL_TOPIC:
        monitor.tracker.on_velocity(*velocity(msg))
    elif topic == SCAN_TOPIC:
        return monitor.on_scan(scan_data(msg))
    return None
