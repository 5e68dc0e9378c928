"""ROS bags: bags written message by message with rosbags itself are read right, and logs
round-trip through :func:`write_rosbag`."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from smartloc.errors import InputFileError
from smartloc.io import read_log
from smartloc.io.records import LaserScan, OdometryReading
from smartloc.io.robot_log import RobotLog
from smartloc.io.rosbag import (
    ODOMETRY_TYPE,
    SCAN_TYPE,
    TF_TYPE,
    looks_like_rosbag,
    read_rosbag,
    write_rosbag,
)
from smartloc.se2 import Pose2D
from smartloc.sources import RecordedSource
from tests.conftest import shared_file


class _Bag:
    """Messages built with the rosbags type store, independent of smartloc's writer."""

    def __init__(self, version: int) -> None:
        self.version = version
        self.store = get_typestore(Stores.ROS1_NOETIC if version == 1 else Stores.ROS2_HUMBLE)
        if TF_TYPE not in self.store.types:
            self.store.register(
                get_types_from_msg("geometry_msgs/TransformStamped[] transforms", TF_TYPE)
            )
        self.t = self.store.types
        self.messages: list[tuple[str, str, float, Any]] = []

    def header(self, stamp: float, frame: str) -> Any:
        sec = math.floor(stamp)
        time = self.t["builtin_interfaces/msg/Time"](sec=sec, nanosec=round((stamp - sec) * 1e9))
        if self.version == 1:
            return self.t["std_msgs/msg/Header"](seq=0, stamp=time, frame_id=frame)
        return self.t["std_msgs/msg/Header"](stamp=time, frame_id=frame)

    def quat(self, yaw: float) -> Any:
        return self.t["geometry_msgs/msg/Quaternion"](
            x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)
        )

    def vec(self, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Any:
        return self.t["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    def scan(self, topic: str, stamp: float, ranges: list[float], frame: str = "laser") -> None:
        msg = self.t[SCAN_TYPE](
            header=self.header(stamp, frame),
            angle_min=-math.pi / 2,
            angle_max=math.pi / 2,
            angle_increment=math.pi / (len(ranges) - 1),
            time_increment=0.0,
            scan_time=0.1,
            range_min=0.1,
            range_max=10.0,
            ranges=np.asarray(ranges, dtype=np.float32),
            intensities=np.zeros(0, dtype=np.float32),
        )
        self.messages.append((topic, SCAN_TYPE, stamp, msg))

    def odom(self, stamp: float, x: float, y: float, yaw: float) -> None:
        t = self.t
        cov = np.zeros(36)
        msg = t[ODOMETRY_TYPE](
            header=self.header(stamp, "odom"),
            child_frame_id="base_link",
            pose=t["geometry_msgs/msg/PoseWithCovariance"](
                pose=t["geometry_msgs/msg/Pose"](
                    position=t["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                    orientation=self.quat(yaw),
                ),
                covariance=cov,
            ),
            twist=t["geometry_msgs/msg/TwistWithCovariance"](
                twist=t["geometry_msgs/msg/Twist"](linear=self.vec(0.5), angular=self.vec()),
                covariance=cov,
            ),
        )
        self.messages.append(("/odom", ODOMETRY_TYPE, stamp, msg))

    def tf(self, topic: str, stamp: float, links: list[tuple[str, str, float, float, float]]):
        t = self.t
        msg = t[TF_TYPE](
            transforms=[
                t["geometry_msgs/msg/TransformStamped"](
                    header=self.header(stamp, parent),
                    child_frame_id=child,
                    transform=t["geometry_msgs/msg/Transform"](
                        translation=self.vec(x, y, 0.3), rotation=self.quat(yaw)
                    ),
                )
                for parent, child, x, y, yaw in links
            ]
        )
        self.messages.append((topic, TF_TYPE, stamp, msg))

    def write(self, path: Path) -> Path:
        serialize = self.store.serialize_ros1 if self.version == 1 else self.store.serialize_cdr
        kinds = sorted({(m[0], m[1]) for m in self.messages})
        writer: Any = Writer1(path) if self.version == 1 else Writer2(path, version=8)
        with writer:
            conns = {k: writer.add_connection(k[0], k[1], typestore=self.store) for k in kinds}
            for topic, msgtype, stamp, msg in sorted(self.messages, key=lambda m: m[2]):
                writer.write(conns[(topic, msgtype)], int(stamp * 1e9), serialize(msg, msgtype))
        return path


def _basic(version: int) -> _Bag:
    bag = _Bag(version)
    # base_link -> mount (0.2 m ahead) -> laser (0.05 m left, turned 0.1 rad)
    bag.tf("/tf_static", 100.0, [("base_link", "mount", 0.2, 0.0, 0.0)])
    bag.tf("/tf_static", 100.0, [("mount", "laser", 0.0, 0.05, 0.1)])
    bag.odom(100.0, 0.0, 0.0, 0.0)
    bag.odom(101.0, 1.0, 0.0, math.radians(170))
    bag.odom(102.0, 2.0, 0.0, math.radians(-170))
    bag.scan("/scan", 100.5, [1.0, float("nan"), 2.0, float("inf"), 0.05])
    bag.scan("/scan", 101.5, [3.0, 3.0, 3.0, 3.0, 3.0])
    return bag


@pytest.mark.parametrize("version", [1, 2])
def test_scans_odometry_and_mounting_are_read(tmp_path: Path, version: int) -> None:
    path = _basic(version).write(tmp_path / ("b.bag" if version == 1 else "b2"))
    assert looks_like_rosbag(path)
    log = read_rosbag(path)
    assert log.format == "rosbag"
    assert [s.timestamp for s in log.scans] == pytest.approx([100.5, 101.5])
    first = log.scans[0]
    # NaN, inf and a reading under range_min mean "no return": stored as range_max, counted
    np.testing.assert_allclose(first.ranges, [1.0, 10.0, 2.0, 10.0, 10.0])
    assert not first.valid[1] and not first.valid[3] and not first.valid[4]
    assert sum(log.issues.repaired.values()) == 3
    assert first.angle_min == pytest.approx(-math.pi / 2)
    assert first.max_range == pytest.approx(10.0)
    # the tf chain base_link -> mount -> laser, projected to the plane
    assert first.laser_offset == pytest.approx((0.2, 0.05, 0.1))
    assert log.params["laser_offset_source"] == "tf_static"
    # odometry interpolated at the scan stamps; the heading the short way through +-180 deg
    assert first.odometry == pytest.approx((0.5, 0.0, math.radians(85)))
    second = log.scans[1].odometry
    assert second is not None and second[:2] == pytest.approx((1.5, 0.0))
    assert abs(abs(second[2]) - math.pi) < 1e-9
    assert [o.timestamp for o in log.odometry] == pytest.approx([100.0, 101.0, 102.0])
    assert log.odometry[0].velocity == pytest.approx(0.5)


def test_odometry_from_tf_when_there_is_no_odometry_topic(tmp_path: Path) -> None:
    bag = _Bag(1)
    bag.tf("/tf", 10.0, [("odom", "base_link", 0.0, 0.0, 0.0), ("base_link", "laser", 0.1, 0, 0)])
    bag.tf("/tf", 11.0, [("odom", "base_link", 2.0, 1.0, 0.5)])
    bag.scan("/scan", 10.25, [1.0, 1.0, 1.0])
    log = read_rosbag(bag.write(tmp_path / "tf.bag"))
    assert log.params["odom_topic"] == "/tf (odom -> base_link)"
    assert len(log.odometry) == 2
    assert log.scans[0].odometry == pytest.approx((0.5, 0.25, 0.125))
    assert log.scans[0].laser_offset == pytest.approx((0.1, 0.0, 0.0))


def test_missing_mounting_is_reported_not_guessed_silently(tmp_path: Path) -> None:
    bag = _Bag(2)
    bag.odom(1.0, 0.0, 0.0, 0.0)
    bag.scan("/scan", 1.0, [1.0, 1.0, 1.0], frame="front_laser")
    log = read_rosbag(bag.write(tmp_path / "nomount"))
    assert log.scans[0].laser_offset == (0.0, 0.0, 0.0)
    assert "front_laser" in log.params["laser_offset_source"]
    assert log.params["laser_offset_source"].startswith("assumed zero")


def test_topic_choice(tmp_path: Path) -> None:
    bag = _Bag(2)
    bag.odom(1.0, 0.0, 0.0, 0.0)
    bag.scan("/front/scan", 1.0, [1.0, 1.0, 1.0])
    bag.scan("/rear/scan", 1.0, [2.0, 2.0, 2.0])
    path = bag.write(tmp_path / "two")
    with pytest.raises(InputFileError) as err:
        read_rosbag(path)
    text = str(err.value)
    assert "/front/scan" in text and "/rear/scan" in text and "scan_topic" in text
    rear = read_log(path, scan_topic="/rear/scan")
    assert rear.scans[0].ranges == pytest.approx([2.0, 2.0, 2.0])
    with pytest.raises(InputFileError, match="no sensor_msgs/msg/LaserScan messages on topic"):
        read_rosbag(path, scan_topic="/scan")


def test_bad_bags_give_located_errors(tmp_path: Path) -> None:
    garbage = tmp_path / "garbage.bag"
    garbage.write_bytes(b"this is not a bag\n" * 10)
    with pytest.raises(InputFileError, match="not a readable ROS bag") as err:
        read_log(garbage)
    assert str(garbage) in str(err.value)
    with pytest.raises(InputFileError, match="file not found"):
        read_rosbag(tmp_path / "absent.bag")
    bag = _Bag(2)
    bag.odom(1.0, 0.0, 0.0, 0.0)
    with pytest.raises(InputFileError, match="no sensor_msgs/msg/LaserScan topic"):
        read_rosbag(bag.write(tmp_path / "noscan"))


def _synthetic_log() -> RobotLog:
    rng = np.random.default_rng(3)
    log = RobotLog(path="synthetic", format="carmen")
    for k in range(12):
        pose = Pose2D(0.1 * k, 0.02 * k, 0.05 * k)
        ranges = rng.uniform(0.2, 8.0, 181)
        ranges[::17] = 8.0  # no returns
        log.scans.append(
            LaserScan(
                timestamp=1000.0 + 0.2 * k,
                ranges=ranges,
                angle_min=-math.pi / 2,
                angle_increment=math.pi / 180,
                max_range=8.0,
                odometry=pose,
                laser_offset=Pose2D(0.25, 0.0, 0.0),
            )
        )
        log.odometry.append(OdometryReading(timestamp=1000.0 + 0.2 * k, pose=pose))
    return log


@pytest.mark.parametrize("version", [1, 2])
def test_write_then_read_round_trip(tmp_path: Path, version: int) -> None:
    log = _synthetic_log()
    path = write_rosbag(log, tmp_path / ("rt.bag" if version == 1 else "rt"), version=version)
    back = read_log(path)
    assert len(back.scans) == len(log.scans)
    for a, b in zip(log.scans, back.scans, strict=True):
        assert b.timestamp == pytest.approx(a.timestamp, abs=1e-6)
        np.testing.assert_allclose(b.ranges, a.ranges, rtol=1e-6)  # float32 in the bag
        assert b.odometry == pytest.approx(a.odometry)
        assert b.laser_offset == pytest.approx((0.25, 0.0, 0.0))
        assert b.n_beams == 181
    with pytest.raises(InputFileError, match="never overwritten"):
        write_rosbag(log, path, version=version)
    if version == 1:
        with pytest.raises(InputFileError, match=r"ending in \.bag"):
            write_rosbag(log, tmp_path / "noext", version=1)
        renamed = tmp_path / "renamed"
        path.rename(renamed)
        with pytest.raises(InputFileError, match=r"rename it to renamed\.bag"):
            read_log(renamed)


def test_a_bag_replays_the_frames_of_its_carmen_log(tmp_path: Path) -> None:
    clf = shared_file("laser/intel-910-raw.clf.gz")
    bag = write_rosbag(read_log(clf), tmp_path / "intel", version=2)
    frames_clf = list(RecordedSource(clf, limit=50).frames())
    source = RecordedSource(bag, limit=50)
    assert source.kind == "rosbag"
    frames_bag = list(source.frames())
    assert len(frames_bag) == len(frames_clf) == 50
    for a, b in zip(frames_clf, frames_bag, strict=True):
        assert b.time == pytest.approx(a.time)
        assert b.odometry == pytest.approx(a.odometry)
        assert a.scan is not None and b.scan is not None
        np.testing.assert_allclose(b.scan.ranges, a.scan.ranges, rtol=1e-6)
