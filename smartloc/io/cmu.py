"""The CMU Wean Hall log format (the classic global-localization exercise).

Lines (x, y in centimetres, theta in radians, ranges in centimetres):

- ``O x y theta ts`` — odometry;
- ``L x y theta xl yl thetal r1 .. r180 ts`` — a laser scan with the robot's and the laser's
  odometry poses (interpolated). The 180 readings span 180° counter-clockwise, starting from the
  right: beam ``i`` is at ``-90° + i°``. The laser is about 25 cm ahead of the robot centre.

Everything is converted to metres on reading. Readings of 8183 cm (81.83 m) mean no return.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from smartloc.errors import InputFileError
from smartloc.io._text import read_lines
from smartloc.io.carmen import DEFAULT_MAX_RANGE
from smartloc.io.records import LaserScan, OdometryReading
from smartloc.io.robot_log import RobotLog
from smartloc.se2 import Pose2D

__all__ = ["CMU_BEAMS", "CMU_LASER_OFFSET", "looks_like_cmu", "read_cmu"]

#: Readings per CMU laser line.
CMU_BEAMS = 180
#: Mounting of the laser on the robot: 25 cm ahead of the centre, metres.
CMU_LASER_OFFSET = Pose2D(0.25, 0.0, 0.0)

_CM = 0.01


def looks_like_cmu(path: str | Path) -> bool:
    """True when the first data line of the file is a CMU ``O`` or ``L`` line."""
    for _, raw in read_lines(path):
        text = raw.split("#", 1)[0].strip()
        if text:
            return text.split()[0] in ("O", "L")
    return False


def read_cmu(path: str | Path, *, strict: bool = False) -> RobotLog:
    """Read a CMU Wean Hall log (plain or gzip) into memory, in metres and radians.

    Args:
        path: The log file.
        strict: Raise on the first malformed line instead of skipping and counting it.

    Returns:
        The log (format ``"cmu"``); ``log.issues`` counts what was skipped.

    Raises:
        InputFileError: The file is missing or unreadable, or (strict) a line is malformed.
    """
    log = RobotLog(path=str(path), format="cmu")
    for number, raw in read_lines(path):
        text = raw.split("#", 1)[0].strip()
        if not text:
            continue
        fields = text.split()
        kind = fields[0]
        expected = {"O": 5, "L": 8 + CMU_BEAMS}.get(kind)
        problem: tuple[str, str] | None = None
        values: list[float] = []
        if expected is None:
            problem = (f"unknown message {kind}", f"unknown line type {kind!r}")
        elif len(fields) != expected:
            reason = "truncated line" if len(fields) < expected else "wrong reading count"
            problem = (reason, f"{kind} line has {len(fields)} fields, expected {expected}")
        else:
            try:
                values = [float(v) for v in fields[1:]]
            except ValueError as exc:
                problem = ("not a number", f"{kind} line: {exc}")
        if problem is not None:
            if strict:
                raise InputFileError.single(
                    problem[1],
                    file=str(path),
                    line=number,
                    hint="fix or delete the line, or read without strict mode to skip it",
                )
            log.issues.skip(problem[0], number)
            continue
        if kind == "O":
            pose = Pose2D(values[0] * _CM, values[1] * _CM, values[2])
            log.odometry.append(OdometryReading(values[3], pose))
        else:
            r = np.array(values[6 : 6 + CMU_BEAMS], dtype=np.float64) * _CM
            bad = ~np.isfinite(r) | (r < 0.0)
            if bad.any():
                log.issues.repair("NaN or negative range", int(bad.sum()), number)
                r[bad] = np.nan
            log.scans.append(
                LaserScan(
                    timestamp=values[-1],
                    ranges=r,
                    angle_min=-math.pi / 2,
                    angle_increment=math.pi / CMU_BEAMS,
                    max_range=DEFAULT_MAX_RANGE,
                    odometry=Pose2D(values[0] * _CM, values[1] * _CM, values[2]),
                    laser_pose=Pose2D(values[3] * _CM, values[4] * _CM, values[5]),
                    laser_offset=CMU_LASER_OFFSET,
                )
            )
        log.message_counts[kind] += 1
    if not log.message_counts:
        raise InputFileError.single("no CMU log line found", file=str(path))
    return log
