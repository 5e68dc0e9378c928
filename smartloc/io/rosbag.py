"""ROS bags as robot logs: ROS 1 ``.bag`` files and ROS 2 bags (``sqlite3`` or ``mcap``).

Read with `rosbags <https://gitlab.com/ternaris/rosbags>`_ (pure Python, no ROS install). What
is taken from a bag:

- **scans**: ``sensor_msgs/msg/LaserScan`` on one topic (``scan_topic``; by default the only
  LaserScan topic, or ``/scan`` when there are several). Times are the header stamps. Ranges that
  are not finite or lie outside ``[range_min, range_max]`` mean "no return" (REP 117) and are
  stored as ``range_max``; they are counted in ``log.issues.repaired``.
- **odometry**: ``nav_msgs/msg/Odometry`` on one topic (``odom_topic``; by default the only one,
  or ``/odom``); without one, the ``odom_frame -> base_frame`` transforms of ``/tf``. Each scan
  gets the odometry pose interpolated at its stamp (linear in x, y, shortest way in heading)
  when odometry brackets it; otherwise the latest earlier reading is used downstream
  (:func:`smartloc.sources.frames_from_records`).
- **laser mounting**: the chain of ``/tf_static`` (and static-looking ``/tf``) transforms from
  ``base_frame`` to the scan's ``header.frame_id``, projected to the plane. Without it the laser
  is taken to sit at the robot centre, and ``log.params["laser_offset_source"]`` says so.

ROS conventions (REP 103/105): metres, radians, counter-clockwise angles, ``odom`` and
``base_link`` frames.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from smartloc.errors import InputFileError
from smartloc.io.records import LaserScan, OdometryReading
from smartloc.io.robot_log import RobotLog
from smartloc.io.tum import Trajectory
from smartloc.se2 import Pose2D, compose

__all__ = [
    "ODOMETRY_TYPE",
    "SCAN_TYPE",
    "TF_TYPE",
    "looks_like_rosbag",
    "read_rosbag",
    "write_rosbag",
]

#: Message type of laser scans.
SCAN_TYPE = "sensor_msgs/msg/LaserScan"
#: Message type of odometry.
ODOMETRY_TYPE = "nav_msgs/msg/Odometry"
#: Message type of transforms (``/tf``, ``/tf_static``).
TF_TYPE = "tf2_msgs/msg/TFMessage"

_ROS2_SUFFIXES = (".db3", ".mcap")
_ROS1_MAGIC = b"#ROSBAG V2.0\n"
_NO_RETURN = "range not finite or outside [range_min, range_max]"


def looks_like_rosbag(path: str | Path) -> bool:
    """True for a ROS 2 bag directory, a ``.bag``/``.db3``/``.mcap`` file, or ROS 1 bag content."""
    p = Path(path)
    if p.is_dir():
        return (p / "metadata.yaml").is_file()
    if p.suffix in (".bag", *_ROS2_SUFFIXES):
        return True
    try:
        with p.open("rb") as fh:
            return fh.read(len(_ROS1_MAGIC)) == _ROS1_MAGIC
    except OSError:
        return False


def _bag_path(path: Path) -> Path:
    """The path rosbags opens: a ROS 2 storage file is read through its bag directory."""
    if path.suffix in _ROS2_SUFFIXES and (path.parent / "metadata.yaml").is_file():
        return path.parent
    return path


def _stamp(header: Any) -> float:
    return float(header.stamp.sec) + 1e-9 * float(header.stamp.nanosec)


def _yaw(q: Any) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _planar(transform: Any) -> Pose2D:
    t = transform.translation
    return Pose2D(float(t.x), float(t.y), _yaw(transform.rotation))


def _pick_topic(
    connections: Iterable[Any], msgtype: str, wanted: str | None, default: str, file: str
) -> str | None:
    topics: list[str] = sorted({str(c.topic) for c in connections if c.msgtype == msgtype})
    if wanted is not None:
        if wanted not in topics:
            listed = ", ".join(topics) or "none"
            raise InputFileError.single(
                f"no {msgtype} messages on topic {wanted!r} (topics of that type: {listed})",
                file=file,
                hint="pass one of the listed topics",
            )
        return wanted
    if not topics:
        return None
    if len(topics) == 1:
        return topics[0]
    if default in topics:
        return default
    raise InputFileError.single(
        f"several {msgtype} topics ({', '.join(topics)}) and none is {default!r}",
        file=file,
        hint="choose one with the topic option (e.g. scan_topic='/front/scan')",
    )


def _chain(statics: dict[str, tuple[str, Pose2D]], base: str, frame: str) -> Pose2D | None:
    """The pose of ``frame`` in ``base`` through the parent links of ``statics``, or None."""
    pose = np.zeros(3)
    current = frame
    for _ in range(len(statics) + 1):
        if current == base:
            return Pose2D.from_array(pose)
        link = statics.get(current)
        if link is None:
            return None
        parent, rel = link
        pose = compose(np.asarray(rel, dtype=np.float64), pose)
        current = parent
    return None


def read_rosbag(
    path: str | Path,
    *,
    scan_topic: str | None = None,
    odom_topic: str | None = None,
    base_frame: str = "base_link",
    odom_frame: str = "odom",
) -> RobotLog:
    """Read the laser scans and odometry of a ROS 1 or ROS 2 bag (see the module docstring).

    Args:
        path: A ``.bag`` file, a ROS 2 bag directory, or its ``.db3``/``.mcap`` file.
        scan_topic: The LaserScan topic (default: the only one, or ``/scan``).
        odom_topic: The Odometry topic (default: the only one, or ``/odom``; none: ``/tf``).
        base_frame: The robot's frame (REP 105 ``base_link``).
        odom_frame: The odometry frame (REP 105 ``odom``), for odometry from ``/tf``.

    Returns:
        The log (format ``"rosbag"``), scans and odometry in time order.

    Raises:
        InputFileError: The bag is missing or unreadable, has no LaserScan topic, or a topic
            choice is ambiguous or wrong.
    """
    from rosbags.highlevel import AnyReader, AnyReaderError
    from rosbags.typesys import Stores, get_typestore

    p = Path(path)
    file = str(path)
    if not p.exists():
        raise InputFileError.single("file not found", file=file, hint="check the path")
    if p.is_file() and p.suffix != ".bag" and p.suffix not in _ROS2_SUFFIXES:
        raise InputFileError.single(
            "a ROS 1 bag whose name does not end in .bag",
            file=file,
            hint=f"rename it to {p.name}.bag (rosbags opens ROS 1 bags by their suffix)",
        )
    log = RobotLog(path=file, format="rosbag")
    try:
        reader = AnyReader([_bag_path(p)], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except (AnyReaderError, OSError, ValueError, KeyError) as exc:
        raise InputFileError.single(
            f"not a readable ROS bag: {exc}",
            file=file,
            hint="give a ROS 1 .bag file or a ROS 2 bag directory (with metadata.yaml)",
        ) from None
    try:
        connections = list(reader.connections)
        scan_t = _pick_topic(connections, SCAN_TYPE, scan_topic, "/scan", file)
        if scan_t is None:
            topics = ", ".join(sorted(f"{c.topic} ({c.msgtype})" for c in connections)) or "none"
            raise InputFileError.single(
                f"the bag has no {SCAN_TYPE} topic (topics: {topics})",
                file=file,
                hint="smartloc localizes with planar laser scans; record the scan topic",
            )
        odom_t = _pick_topic(connections, ODOMETRY_TYPE, odom_topic, "/odom", file)
        wanted = [
            c
            for c in connections
            if c.topic in (scan_t, odom_t)
            or (c.msgtype == TF_TYPE and c.topic in ("/tf", "/tf_static"))
        ]
        statics: dict[str, tuple[str, Pose2D]] = {}
        tf_odometry: list[OdometryReading] = []
        raw_scans: list[tuple[float, Any, str]] = []
        for conn, _, raw in reader.messages(connections=wanted):
            msg: Any = reader.deserialize(raw, conn.msgtype)
            if conn.topic == scan_t:
                raw_scans.append((_stamp(msg.header), msg, str(msg.header.frame_id).lstrip("/")))
            elif conn.topic == odom_t:
                log.message_counts["odometry"] += 1
                pose = msg.pose.pose
                pos = pose.position
                reading = OdometryReading(
                    timestamp=_stamp(msg.header),
                    pose=Pose2D(float(pos.x), float(pos.y), _yaw(pose.orientation)),
                    velocity=float(msg.twist.twist.linear.x),
                    angular_velocity=float(msg.twist.twist.angular.z),
                )
                log.odometry.append(reading)
            else:
                for tf in msg.transforms:
                    parent = str(tf.header.frame_id).lstrip("/")
                    child = str(tf.child_frame_id).lstrip("/")
                    if conn.topic == "/tf_static":
                        statics[child] = (parent, _planar(tf.transform))
                    elif odom_t is None and parent == odom_frame and child == base_frame:
                        tf_odometry.append(
                            OdometryReading(timestamp=_stamp(tf.header), pose=_planar(tf.transform))
                        )
                    elif child not in statics and parent != odom_frame:
                        statics[child] = (parent, _planar(tf.transform))
    except InputFileError:
        raise
    except Exception as exc:  # rosbags raises many types on a corrupt bag
        raise InputFileError.single(
            f"the bag could not be read to the end: {type(exc).__name__}: {exc}",
            file=file,
            hint="check it with `ros2 bag info` or `rosbag info`; a truncated bag needs reindexing",
        ) from None
    finally:
        reader.close()

    if odom_t is None and tf_odometry:
        log.odometry.extend(tf_odometry)
        log.message_counts["odometry_tf"] = len(tf_odometry)
    log.odometry.sort(key=lambda o: o.timestamp)
    raw_scans.sort(key=lambda s: s[0])
    # each scan's odometry: interpolated where odometry brackets its stamp, else none
    stamps = np.array([s[0] for s in raw_scans], dtype=np.float64)
    scan_odometry: list[Pose2D | None] = [None] * len(raw_scans)
    if log.odometry:
        track = Trajectory(
            np.array([o.timestamp for o in log.odometry], dtype=np.float64),
            np.array([o.pose for o in log.odometry], dtype=np.float64).reshape(-1, 3),
        )
        at = track.interpolate(stamps)
        inside = (stamps >= track.timestamps[0]) & (stamps <= track.timestamps[-1])
        scan_odometry = [Pose2D.from_array(at[i]) if inside[i] else None for i in range(len(at))]

    offsets: dict[str, Pose2D | None] = {}
    for number, (stamp, msg, frame) in enumerate(raw_scans, start=1):
        if frame not in offsets:
            offsets[frame] = _chain(statics, base_frame, frame)
        offset = offsets[frame]
        ranges = np.asarray(msg.ranges, dtype=np.float64)
        max_range = float(msg.range_max)
        bad = ~np.isfinite(ranges) | (ranges < float(msg.range_min)) | (ranges > max_range)
        log.issues.repair(_NO_RETURN, int(bad.sum()), number)
        ranges = np.where(bad, max_range, ranges)
        log.scans.append(
            LaserScan(
                timestamp=stamp,
                ranges=ranges,
                angle_min=float(msg.angle_min),
                angle_increment=float(msg.angle_increment),
                max_range=max_range,
                odometry=scan_odometry[number - 1],
                laser_offset=offset if offset is not None else Pose2D(0.0, 0.0, 0.0),
            )
        )
    log.message_counts["scan"] = len(log.scans)
    log.params["scan_topic"] = scan_t
    log.params["odom_topic"] = (
        odom_t if odom_t is not None else f"/tf ({odom_frame} -> {base_frame})"
    )
    found = [f for f, o in offsets.items() if o is not None]
    log.params["laser_offset_source"] = (
        "tf_static"
        if found and len(found) == len(offsets)
        else "assumed zero (no tf from "
        f"{base_frame} to {', '.join(sorted(f for f, o in offsets.items() if o is None))})"
    )
    return log


def write_rosbag(
    log: RobotLog,
    path: str | Path,
    *,
    version: int = 2,
    scan_topic: str = "/scan",
    odom_topic: str = "/odom",
    base_frame: str = "base_link",
    laser_frame: str = "laser",
    odom_frame: str = "odom",
) -> Path:
    """Write a log's scans, odometry and laser mounting as a ROS bag (ROS 1 or ROS 2).

    Scans become ``sensor_msgs/msg/LaserScan`` on ``scan_topic`` (``range_min`` 0, ranges at the
    maximum written as they are), odometry ``nav_msgs/msg/Odometry`` on ``odom_topic`` (the log's
    odometry readings, or the scans' odometry poses when it has none, as CARMEN logs), and the
    first scan's laser offset one ``/tf_static`` transform ``base_frame -> laser_frame``.

    Args:
        log: The log (e.g. from :func:`smartloc.io.read_log`).
        path: The ``.bag`` file (version 1) or the bag directory to create (version 2).
        version: 1 for ROS 1 (Noetic types), 2 for ROS 2 (Humble types, sqlite3 storage).
        scan_topic: Topic of the scans.
        odom_topic: Topic of the odometry.
        base_frame: The robot frame.
        laser_frame: The laser frame.
        odom_frame: The odometry frame.

    Returns:
        The path written.

    Raises:
        InputFileError: ``path`` exists already (nothing is overwritten) or ``version`` is not
            1 or 2.
    """
    from rosbags.typesys import Stores, get_typestore

    out = Path(path)
    if out.exists():
        raise InputFileError.single(
            "exists already; a bag is never overwritten", file=str(out), hint="choose a new path"
        )
    if version not in (1, 2):
        raise InputFileError.single(f"ROS bag version {version}: use 1 or 2", file=str(out))
    if version == 1 and out.suffix != ".bag":
        raise InputFileError.single(
            "a ROS 1 bag must be a file ending in .bag", file=str(out), hint=f"use {out}.bag"
        )
    store = get_typestore(Stores.ROS1_NOETIC if version == 1 else Stores.ROS2_HUMBLE)
    if TF_TYPE not in store.types:  # the Noetic store lacks tf2_msgs; its definition is one line
        from rosbags.typesys import get_types_from_msg

        store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", TF_TYPE))
    t = store.types
    serialize = store.serialize_ros1 if version == 1 else store.serialize_cdr

    def header(stamp: float, frame: str) -> Any:
        sec = math.floor(stamp)
        nsec = min(round((stamp - sec) * 1e9), 999_999_999)
        time = t["builtin_interfaces/msg/Time"](sec=int(sec), nanosec=int(nsec))
        if version == 1:
            return t["std_msgs/msg/Header"](seq=0, stamp=time, frame_id=frame)
        return t["std_msgs/msg/Header"](stamp=time, frame_id=frame)

    def quat(theta: float) -> Any:
        return t["geometry_msgs/msg/Quaternion"](
            x=0.0, y=0.0, z=math.sin(theta / 2), w=math.cos(theta / 2)
        )

    def vec(x: float, y: float, z: float = 0.0) -> Any:
        return t["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    records: list[tuple[float, str, Any, str]] = []
    for scan in log.scans:
        msg = t[SCAN_TYPE](
            header=header(scan.timestamp, laser_frame),
            angle_min=scan.angle_min,
            angle_max=scan.angle_min + scan.angle_increment * (scan.n_beams - 1),
            angle_increment=scan.angle_increment,
            time_increment=0.0,
            scan_time=0.0,
            range_min=0.0,
            range_max=scan.max_range,
            ranges=scan.ranges.astype(np.float32),
            intensities=np.zeros(0, dtype=np.float32),
        )
        records.append((scan.timestamp, scan_topic, msg, SCAN_TYPE))
    cov = np.zeros(36, dtype=np.float64)
    odometry = log.odometry or [
        OdometryReading(timestamp=s.timestamp, pose=s.odometry)
        for s in log.scans
        if s.odometry is not None
    ]
    for odo in odometry:
        pose = t["geometry_msgs/msg/Pose"](
            position=t["geometry_msgs/msg/Point"](x=odo.pose[0], y=odo.pose[1], z=0.0),
            orientation=quat(odo.pose[2]),
        )
        twist = t["geometry_msgs/msg/Twist"](
            linear=vec(odo.velocity or 0.0, 0.0), angular=vec(0.0, 0.0, odo.angular_velocity or 0.0)
        )
        msg = t[ODOMETRY_TYPE](
            header=header(odo.timestamp, odom_frame),
            child_frame_id=base_frame,
            pose=t["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=cov),
            twist=t["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=cov),
        )
        records.append((odo.timestamp, odom_topic, msg, ODOMETRY_TYPE))
    records.sort(key=lambda r: r[0])
    first = records[0][0] if records else 0.0
    offset = log.scans[0].laser_offset if log.scans else Pose2D(0.0, 0.0, 0.0)
    static = t[TF_TYPE](
        transforms=[
            t["geometry_msgs/msg/TransformStamped"](
                header=header(first, base_frame),
                child_frame_id=laser_frame,
                transform=t["geometry_msgs/msg/Transform"](
                    translation=vec(offset[0], offset[1]), rotation=quat(offset[2])
                ),
            )
        ]
    )
    records.insert(0, (first, "/tf_static", static, TF_TYPE))

    if version == 1:
        from rosbags.rosbag1 import Writer as Writer1

        with Writer1(out) as writer1:
            conns1 = {
                topic: writer1.add_connection(topic, msgtype, typestore=store)
                for topic, msgtype in sorted({(r[1], r[3]) for r in records})
            }
            for stamp, topic, msg, msgtype in records:
                writer1.write(conns1[topic], int(stamp * 1e9), serialize(msg, msgtype))
    else:
        from rosbags.rosbag2 import Writer as Writer2

        with Writer2(out, version=Writer2.VERSION_LATEST) as writer2:
            conns2 = {
                topic: writer2.add_connection(topic, msgtype, typestore=store)
                for topic, msgtype in sorted({(r[1], r[3]) for r in records})
            }
            for stamp, topic, msg, msgtype in records:
                writer2.write(conns2[topic], int(stamp * 1e9), serialize(msg, msgtype))
    return out
