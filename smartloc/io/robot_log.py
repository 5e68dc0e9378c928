"""A robot log held in memory, whatever file format it came from, and its summary."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from smartloc.errors import InputFileError
from smartloc.io._text import LineIssues
from smartloc.io.records import LaserScan, OdometryReading, TruePose

__all__ = ["RobotLog", "read_log", "summarize_log"]


@dataclass
class RobotLog:
    """The content of a laser log.

    Attributes:
        path: The file it was read from.
        format: ``"carmen"``, ``"cmu"`` or ``"rosbag"``.
        scans: Front laser scans in file order.
        rear_scans: Rear laser scans (CARMEN ``RLASER``), if any.
        odometry: Odometry readings in file order.
        truth: Ground-truth poses (CARMEN ``TRUEPOS``), if any.
        params: ``PARAM`` name -> value (strings as written).
        message_counts: Message type -> number of lines read successfully.
        issues: Skipped lines and repaired readings, by reason.
    """

    path: str
    format: str
    scans: list[LaserScan] = field(default_factory=list)
    rear_scans: list[LaserScan] = field(default_factory=list)
    odometry: list[OdometryReading] = field(default_factory=list)
    truth: list[TruePose] = field(default_factory=list)
    params: dict[str, str] = field(default_factory=dict)
    message_counts: Counter[str] = field(default_factory=Counter)
    issues: LineIssues = field(default_factory=LineIssues)

    def odometry_track(self) -> np.ndarray:
        """``(N, 3)`` odometry poses: the ODOM lines, or the scans' odometry when there are none."""
        if self.odometry:
            return np.array([o.pose for o in self.odometry], dtype=np.float64)
        poses = [s.odometry for s in self.scans if s.odometry is not None]
        return np.array(poses, dtype=np.float64).reshape(-1, 3)


def read_log(
    path: str | Path,
    *,
    strict: bool = False,
    scan_topic: str | None = None,
    odom_topic: str | None = None,
) -> RobotLog:
    """Read a CARMEN or CMU laser log or a ROS bag, detecting the format.

    ROS bags are recognised by their path (a ``.bag`` file, a ROS 2 bag directory, a ``.db3`` or
    ``.mcap`` file) and read by :func:`smartloc.io.rosbag.read_rosbag`; text logs by content.

    Args:
        path: The log file (plain text or gzip) or bag.
        strict: Raise on the first malformed line instead of skipping and counting it (text
            logs).
        scan_topic: The bag's LaserScan topic (default: the only one, or ``/scan``).
        odom_topic: The bag's Odometry topic (default: the only one, or ``/odom``, else
            ``/tf``).

    Returns:
        The log.

    Raises:
        InputFileError: The file is missing, unreadable, of an unknown format, or (strict) has a
            malformed line.
    """
    from smartloc.io.carmen import read_carmen
    from smartloc.io.cmu import looks_like_cmu, read_cmu
    from smartloc.io.rosbag import looks_like_rosbag, read_rosbag

    if Path(path).exists() and not Path(path).is_file() and not Path(path).is_dir():
        # A pipe or FIFO (``<(zcat log.gz)``, /dev/stdin): the format is detected by reading
        # the first line, and a pipe cannot be read twice - the log would lose its start.
        raise InputFileError.single(
            "a text log cannot be read from a pipe (its format is detected by a first pass)",
            file=str(path),
            hint="save it to a file first; gzip-compressed logs are read directly",
        )
    if looks_like_rosbag(path):
        return read_rosbag(path, scan_topic=scan_topic, odom_topic=odom_topic)
    if looks_like_cmu(path):
        return read_cmu(path, strict=strict)
    return read_carmen(path, strict=strict)


def _rate(stamps: list[float]) -> float | None:
    span = max(stamps) - min(stamps) if stamps else 0.0
    return (len(stamps) - 1) / span if span > 0 else None


def _track_length(poses: np.ndarray) -> float:
    if len(poses) < 2:
        return 0.0
    return float(np.sum(np.hypot(np.diff(poses[:, 0]), np.diff(poses[:, 1]))))


#: A laser pose this far (m, or degrees) from the mounting counts as a different mounting.
_MOUNT_TOLERANCE_M = 0.01
_MOUNT_TOLERANCE_DEG = 0.5


def _mounting_source(log: RobotLog) -> str:
    if log.format == "carmen":
        first = log.scans[0].laser_offset
        robot_laser = any(m.startswith("ROBOTLASER") for m in log.message_counts)
        if robot_laser and any(abs(v) > 0 for v in first):
            return "ROBOTLASER laser and robot poses"
        for name in ("robot_frontlaser_offset", "robot_front_laser_offset"):
            if name in log.params:
                return f"PARAM {name}"
        return "none given: robot centre"
    if log.format == "cmu":
        return "CMU Wean: 25 cm ahead"
    return str(log.params.get("laser_offset_source", "as read"))


def _mounting(log: RobotLog) -> dict[str, Any]:
    """The laser mounting used and, for CARMEN, the one the FLASER laser poses imply."""
    mount = log.scans[0].laser_offset
    out: dict[str, Any] = {
        "x_m": float(mount.x),
        "y_m": float(mount.y),
        "theta_deg": math.degrees(mount.theta),
        "source": _mounting_source(log),
    }
    pairs = [
        (s.odometry, s.laser_pose)
        for s in log.scans
        if s.odometry is not None and s.laser_pose is not None
    ]
    if log.format != "carmen" or not pairs:
        return out
    from smartloc.se2 import between, wrap_angle

    odom = np.array([p[0] for p in pairs], dtype=np.float64)
    lasers = np.array([p[1] for p in pairs], dtype=np.float64)
    rel = between(odom, lasers).reshape(-1, 3)
    implied = np.median(rel, axis=0)
    # the heading relative to the first one, wrapped: a laser facing backwards sits at +-pi
    implied[2] = wrap_angle(rel[0, 2] + np.median(wrap_angle(rel[:, 2] - rel[0, 2])))
    steady = bool(np.all(np.percentile(np.abs(rel[:, :2] - implied[:2]), 90, axis=0) < 0.01))
    shift = float(np.hypot(implied[0] - mount.x, implied[1] - mount.y))
    turn = abs(math.degrees(float(wrap_angle(implied[2] - mount.theta))))
    if steady and (shift > _MOUNT_TOLERANCE_M or turn > _MOUNT_TOLERANCE_DEG):
        out["laser_poses_imply"] = {  # rounded: a median of logged poses, not exact
            "x_m": round(float(implied[0]), 4) + 0.0,
            "y_m": round(float(implied[1]), 4) + 0.0,
            "theta_deg": round(math.degrees(float(implied[2])), 3) + 0.0,
        }
    return out


def summarize_log(log: RobotLog) -> dict[str, Any]:
    """Summarise a log: message counts, laser geometry, duration, path length, skipped lines.

    Returns:
        A JSON-ready mapping (the output of ``smartloc log info --format json``).
    """
    stamps = [s.timestamp for s in log.scans] + [o.timestamp for o in log.odometry]
    stamps += [t.timestamp for t in log.truth]
    duration = (max(stamps) - min(stamps)) if stamps else 0.0
    laser: dict[str, Any] | None = None
    if log.scans:
        beams = Counter(s.n_beams for s in log.scans)
        first = log.scans[0]
        all_ranges = np.concatenate([s.ranges for s in log.scans])
        finite = all_ranges[np.isfinite(all_ranges)]
        at_max = int(np.sum(finite >= first.max_range))
        laser = {
            "scans": len(log.scans),
            "beams": dict(sorted(beams.items())),
            "angle_min_deg": math.degrees(first.angle_min),
            "angular_resolution_deg": math.degrees(first.angle_increment),
            "field_of_view_deg": math.degrees(first.angle_increment * first.n_beams),
            "max_range_m": first.max_range,
            "max_reading_m": float(finite.max()) if finite.size else None,
            "no_return_readings": at_max,
            "scan_rate_hz": _rate([s.timestamp for s in log.scans]),
            "mounting": _mounting(log),
        }
    odo = log.odometry_track()
    truth = np.array([t.pose for t in log.truth], dtype=np.float64).reshape(-1, 3)
    return {
        "file": log.path,
        "format": log.format,
        "messages": dict(sorted(log.message_counts.items())),
        "laser": laser,
        "duration_s": duration,
        "odometry_path_length_m": _track_length(odo),
        "truth_path_length_m": _track_length(truth) if len(truth) else None,
        "params": dict(log.params),
        **log.issues.to_dict(),
    }
