"""Input sources: where the runtime's sensor frames come from.

A source yields one :class:`Frame` per sensor cycle: the time, the robot's cumulative odometry
pose, the laser scan of that cycle, every sonar reading since the previous frame (each with its
own time, odometry and ring geometry) and, when known, the true pose. The runtime
only ever sees this interface, so a recorded log, the simulator and a real robot adapter plug in
without changes to the runtime:

- :class:`InputSource` — anything with ``frames()`` and ``close()`` (a recorded log);
- :class:`ClosedLoopSource` — a source that also accepts a :class:`MotionCommand` after each
  cycle (the simulator, a robot): the net's motion mode then moves the robot.

Recorded sequences are read by :class:`RecordedSource`: a JSON-lines file of frames
(:func:`frame_to_json` / :func:`frame_from_json`, the format ``smartloc run`` can also write) or a
CARMEN log through :func:`smartloc.io.carmen.iter_carmen`. :func:`frames_from_records` turns any
time-ordered stream of log records (scans, odometry, true poses) into frames, whatever file
format they came from.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from smartloc.errors import Diagnostic, InputFileError
from smartloc.io.records import LaserScan, OdometryReading, SonarReading, TruePose, even_sonar_ring
from smartloc.se2 import Pose2D

__all__ = [
    "FRAME_FORMAT",
    "LEGACY_SONAR_MAX_RANGE_M",
    "ClosedLoopSource",
    "Frame",
    "InputSource",
    "MapSource",
    "MotionCommand",
    "MotionMode",
    "RecordedSource",
    "frame_from_json",
    "frame_to_json",
    "frames_from_records",
    "frames_in_memory",
    "read_frames_jsonl",
    "sonar_to_json",
    "write_frames_jsonl",
]

FloatArray = npt.NDArray[np.float64]

#: Version of the JSON frame form written by :func:`frame_to_json`. Version 2 stores ``sonar``
#: as a list of reading objects (time, odometry, ranges, max range, mounting poses); version 1
#: stored the ranges of one ring as a list of numbers. Both are read (the shape tells them
#: apart, so lines carry no version key).
FRAME_FORMAT = 2

#: The no-return range given to the sonar ranges of a version-1 frame, which did not store one:
#: the seed's 5 m sonar [S] (what the simulator wrote those files with).
LEGACY_SONAR_MAX_RANGE_M = 5.0

#: The motion modes a behaviour can ask a closed-loop source for.
MotionMode = Literal["random", "planned", "stop"]


@dataclass(frozen=True, eq=False)
class Frame:
    """Everything the robot sensed in one cycle.

    Attributes:
        time: Time of the frame, seconds (epoch or run-relative, as the source has it).
        odometry: The robot's cumulative odometry pose (odom frame; metres, radians). The
            runtime derives the motion of each cycle as the relative pose between consecutive
            frames' odometry.
        scan: The planar laser scan of this cycle, or ``None`` when the laser gave none.
        sonar: Every sonar ring reading taken since the previous frame, oldest first, each with
            its own time, odometry pose and ring geometry (empty when the sonars gave none).
            A 24 Hz ring seen through 10 Hz laser frames gives two or three per frame.
        truth: The true (or reference) pose in the map frame, when the source knows it; never
            used by localizers or monitors, only recorded for evaluation.

    Raises:
        TypeError: ``sonar`` is not a sequence of :class:`~smartloc.io.records.SonarReading`
            (for example a bare array of ranges, the form before frame format 2).
    """

    time: float
    odometry: Pose2D
    scan: LaserScan | None = None
    sonar: tuple[SonarReading, ...] = ()
    truth: Pose2D | None = None

    def __post_init__(self) -> None:
        """Keep ``sonar`` a tuple of readings; refuse bare ranges with the way to wrap them."""
        readings: object = self.sonar
        if isinstance(readings, list):
            readings = tuple(readings)
        if not isinstance(readings, tuple) or not all(
            isinstance(r, SonarReading) for r in readings
        ):
            raise TypeError(
                "Frame.sonar is a tuple of smartloc.io.records.SonarReading (time, ranges, "
                "mounting poses, max range, odometry), not bare ranges; wrap a ring's ranges "
                "as SonarReading(time, ranges, even_sonar_ring(len(ranges)), max_range, odometry)"
            )
        object.__setattr__(self, "sonar", readings)


@dataclass(frozen=True)
class MotionCommand:
    """What the behaviours ask the robot to do next.

    Attributes:
        mode: ``random`` (collision-avoiding exploration), ``planned`` (follow a path through
            ``goals``) or ``stop``.
        goals: Goal poses in the map frame for ``planned`` (metres, radians); may be empty,
            in which case the source keeps its own goal list.
        speed: Requested translational speed, m/s, or ``None`` for the source's default.
    """

    mode: MotionMode
    goals: tuple[Pose2D, ...] = ()
    speed: float | None = None

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "mode": self.mode,
            "goals": [list(g) for g in self.goals],
            "speed": self.speed,
        }


@runtime_checkable
class InputSource(Protocol):
    """A stream of sensor frames (a recorded log, a simulator, a robot)."""

    def frames(self) -> Iterator[Frame]:
        """Yield the frames in time order; the iterator ends when the source is exhausted."""
        ...

    def close(self) -> None:
        """Release files, sockets or simulator state; safe to call twice."""
        ...


@runtime_checkable
class ClosedLoopSource(InputSource, Protocol):
    """A source that the robot's behaviour drives: it accepts a motion command each cycle.

    The runtime calls :meth:`command` after each cycle, before asking for the next frame, with
    the motion the stable marking requests (for example ``random`` while the localizer has not
    succeeded, ``planned`` once it has).
    """

    def command(self, command: MotionCommand) -> None:
        """Apply ``command`` from the next frame on."""
        ...


@runtime_checkable
class MapSource(Protocol):
    """A source that knows the static map of its world (a simulator, a robot with a map server).

    When the robot config names no ``map``, the runtime asks the source for it, so localizers
    get the map of the simulated world without a map file.
    """

    def world_map(self) -> Any:
        """The static map (a :class:`smartloc.maps.grid.OccupancyGrid`), or ``None``."""
        ...


# --------------------------------------------------------------------------- JSON frames


def _pose_json(p: Pose2D | None) -> list[float] | None:
    return None if p is None else [float(p.x), float(p.y), float(p.theta)]


def _finite_or_none(values: FloatArray) -> list[float | None]:
    return [float(v) if math.isfinite(v) else None for v in values.tolist()]


def sonar_to_json(reading: SonarReading) -> dict[str, Any]:
    """Encode one sonar reading as a JSON-ready mapping (non-finite ranges become ``null``).

    Args:
        reading: The reading.

    Returns:
        ``{"time", "odometry": [x, y, theta] | null, "ranges": [...], "max_range",
        "mounts": [[x, y, theta], ...]}`` (metres, radians; one mount per range).
    """
    return {
        "time": reading.timestamp,
        "odometry": _pose_json(reading.odometry),
        "ranges": _finite_or_none(reading.ranges),
        "max_range": reading.max_range,
        "mounts": [[float(v) for v in row] for row in reading.mounts.tolist()],
    }


def frame_to_json(frame: Frame) -> dict[str, Any]:
    """Encode a frame as a JSON-ready mapping (frame format :data:`FRAME_FORMAT`).

    Non-finite ranges become ``null``.

    Args:
        frame: The frame.

    Returns:
        ``{"time", "odometry": [x, y, theta], "scan": {...} | null, "sonar": [reading, ...],
        "truth": [x, y, theta] | null}``, each sonar reading as :func:`sonar_to_json`.
    """
    scan: dict[str, Any] | None = None
    if frame.scan is not None:
        s = frame.scan
        scan = {
            "ranges": _finite_or_none(s.ranges),
            "angle_min": s.angle_min,
            "angle_increment": s.angle_increment,
            "max_range": s.max_range,
            "laser_offset": _pose_json(s.laser_offset),
        }
    return {
        "time": frame.time,
        "odometry": _pose_json(frame.odometry),
        "scan": scan,
        "sonar": [sonar_to_json(r) for r in frame.sonar],
        "truth": _pose_json(frame.truth),
    }


class _FrameFormatError(ValueError):
    def __init__(self, key: str, message: str) -> None:
        self.key = key
        super().__init__(message)


def _pose_from(value: Any, key: str) -> Pose2D:
    if (
        not isinstance(value, list)
        or len(value) != 3
        or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
    ):
        raise _FrameFormatError(key, f"expected [x, y, theta] (3 numbers), got {value!r}")
    pose = Pose2D(float(value[0]), float(value[1]), float(value[2]))
    if not all(math.isfinite(v) for v in pose):
        raise _FrameFormatError(key, f"pose must be finite, got {value!r}")
    return pose


def _number(value: Any, key: str) -> float:
    if not isinstance(value, int | float) or isinstance(value, bool) or not math.isfinite(value):
        raise _FrameFormatError(key, f"expected a finite number, got {value!r}")
    return float(value)


def _ranges(value: Any, key: str) -> FloatArray:
    if not isinstance(value, list) or not value:
        raise _FrameFormatError(key, "expected a non-empty list of ranges in metres")
    out = np.empty(len(value), dtype=np.float64)
    for i, v in enumerate(value):
        if v is None:
            out[i] = np.nan
        elif isinstance(v, int | float) and not isinstance(v, bool):
            out[i] = float(v)
        else:
            raise _FrameFormatError(f"{key}[{i}]", f"expected a range in metres, got {v!r}")
    return out


_FRAME_KEYS = frozenset({"time", "odometry", "scan", "sonar", "truth"})
_SCAN_KEYS = frozenset({"ranges", "angle_min", "angle_increment", "max_range", "laser_offset"})
_SONAR_KEYS = frozenset({"time", "odometry", "ranges", "max_range", "mounts"})


def _check_keys(
    value: dict[str, Any], key: str, allowed: frozenset[str], required: tuple[str, ...]
) -> None:
    """Refuse an object of a frame with unknown keys or without a required one."""
    unknown = set(value) - allowed
    if unknown:
        raise _FrameFormatError(
            f"{key}.{sorted(unknown)[0]}",
            f"unknown key(s) {sorted(unknown)}; allowed: {sorted(allowed)}",
        )
    for name in required:
        if name not in value:
            raise _FrameFormatError(f"{key}.{name}", f"missing required key {name!r}")


def _sonar_from(value: Any, key: str) -> SonarReading:
    if not isinstance(value, dict):
        raise _FrameFormatError(key, f"expected a sonar reading object, got {value!r}")
    _check_keys(value, key, _SONAR_KEYS, ("time", "ranges", "max_range", "mounts"))
    ranges = _ranges(value["ranges"], f"{key}.ranges")
    raw_mounts = value["mounts"]
    if not isinstance(raw_mounts, list) or len(raw_mounts) != len(ranges):
        raise _FrameFormatError(
            f"{key}.mounts",
            f"expected {len(ranges)} mounting poses [x, y, theta] (one per range), got "
            f"{len(raw_mounts) if isinstance(raw_mounts, list) else repr(raw_mounts)}",
        )
    mounts = np.array(
        [_pose_from(m, f"{key}.mounts[{i}]") for i, m in enumerate(raw_mounts)], dtype=np.float64
    ).reshape(-1, 3)
    max_range = _number(value["max_range"], f"{key}.max_range")
    if max_range <= 0:
        raise _FrameFormatError(f"{key}.max_range", f"expected a positive range, got {max_range}")
    odometry = value.get("odometry")
    return SonarReading(
        timestamp=_number(value["time"], f"{key}.time"),
        ranges=ranges,
        mounts=mounts,
        max_range=max_range,
        odometry=None if odometry is None else _pose_from(odometry, f"{key}.odometry"),
    )


def _sonar_readings(value: Any, time: float, odometry: Pose2D) -> tuple[SonarReading, ...]:
    """The ``sonar`` of a frame: reading objects (format 2) or one ring's ranges (format 1)."""
    if value is None:
        return ()
    if not isinstance(value, list):
        raise _FrameFormatError("sonar", "expected a list of sonar readings")
    if not value:
        return ()
    if all(v is None or (isinstance(v, int | float) and not isinstance(v, bool)) for v in value):
        # frame format 1: the ranges of one even ring at the robot's centre, read at the frame
        ranges = _ranges(value, "sonar")
        return (
            SonarReading(
                timestamp=time,
                ranges=ranges,
                mounts=even_sonar_ring(len(ranges)),
                max_range=LEGACY_SONAR_MAX_RANGE_M,
                odometry=odometry,
            ),
        )
    readings = tuple(_sonar_from(v, f"sonar[{i}]") for i, v in enumerate(value))
    for i in range(1, len(readings)):
        if readings[i].timestamp < readings[i - 1].timestamp:
            raise _FrameFormatError(
                f"sonar[{i}].time",
                f"sonar readings must be oldest first ({readings[i].timestamp} after "
                f"{readings[i - 1].timestamp})",
            )
    if readings and readings[-1].timestamp > time + 1e-9:
        raise _FrameFormatError(
            f"sonar[{len(readings) - 1}].time",
            f"a sonar reading at {readings[-1].timestamp} s is later than its frame ({time} s)",
        )
    return readings


def frame_from_json(data: Mapping[str, Any]) -> Frame:
    """Decode a frame written by :func:`frame_to_json` (frame format 2 or 1).

    A format-1 ``sonar`` (a list of ranges) becomes one reading at the frame's time and
    odometry, of the even ring of that many sonars at the robot's centre (sonar 0 forward,
    counter-clockwise) with the no-return range :data:`LEGACY_SONAR_MAX_RANGE_M`. ``null``
    or a missing ``sonar`` means no readings.

    Args:
        data: The decoded JSON object.

    Returns:
        The frame.

    Raises:
        ValueError: A key is missing, unknown or has the wrong type; the message names it.
    """
    unknown = set(data) - _FRAME_KEYS
    if unknown:
        raise _FrameFormatError(
            sorted(unknown)[0],
            f"unknown key(s) {sorted(unknown)}; allowed: {sorted(_FRAME_KEYS)}",
        )
    for key in ("time", "odometry"):
        if key not in data:
            raise _FrameFormatError(key, f"missing required key {key!r}")
    time = _number(data["time"], "time")
    odometry = _pose_from(data["odometry"], "odometry")
    scan: LaserScan | None = None
    raw_scan = data.get("scan")
    if raw_scan is not None:
        if not isinstance(raw_scan, dict):
            raise _FrameFormatError("scan", "expected an object with ranges, angle_min, ...")
        _check_keys(
            raw_scan, "scan", _SCAN_KEYS, ("ranges", "angle_min", "angle_increment", "max_range")
        )
        offset = raw_scan.get("laser_offset")
        scan = LaserScan(
            timestamp=time,
            ranges=_ranges(raw_scan["ranges"], "scan.ranges"),
            angle_min=_number(raw_scan["angle_min"], "scan.angle_min"),
            angle_increment=_number(raw_scan["angle_increment"], "scan.angle_increment"),
            max_range=_number(raw_scan["max_range"], "scan.max_range"),
            odometry=odometry,
            laser_offset=(
                Pose2D(0.0, 0.0, 0.0) if offset is None else _pose_from(offset, "scan.laser_offset")
            ),
        )
    truth = data.get("truth")
    return Frame(
        time=time,
        odometry=odometry,
        scan=scan,
        sonar=_sonar_readings(data.get("sonar"), time, odometry),
        truth=None if truth is None else _pose_from(truth, "truth"),
    )


def read_frames_jsonl(path: str | Path) -> Iterator[Frame]:
    """Yield the frames of a JSON-lines file (one :func:`frame_to_json` object per line).

    Blank lines and lines starting with ``#`` are skipped.

    Args:
        path: The file.

    Yields:
        The frames, in file order.

    Raises:
        InputFileError: The file is missing, a line is not JSON or not a valid frame; the
            error names the file, line, column and key.
    """
    name = str(path)
    try:
        handle = open(path, encoding="utf-8")  # noqa: SIM115 - closed in finally
    except OSError as exc:
        raise InputFileError.single(
            f"cannot read the frame file: {exc.strerror or exc}",
            file=name,
            hint="check the path (a robot config's source block reads a relative path from"
            " the config file's folder)",
        ) from exc
    try:
        last_time = -math.inf
        for lineno, line in enumerate(handle, start=1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            try:
                data = json.loads(text)
            except json.JSONDecodeError as exc:
                raise InputFileError.single(
                    f"not valid JSON: {exc.msg}", file=name, line=lineno, column=exc.colno
                ) from exc
            if not isinstance(data, dict):
                raise InputFileError.single(
                    "expected one JSON object per line", file=name, line=lineno, column=1
                )
            try:
                frame = frame_from_json(data)
            except _FrameFormatError as exc:
                raise InputFileError.single(
                    str(exc),
                    file=name,
                    line=lineno,
                    path=tuple(exc.key.split(".")),
                    hint="see docs/runtime.md, 'Recorded frames'",
                ) from exc
            if frame.time < last_time:
                raise InputFileError.single(
                    f"time goes backwards ({frame.time} after {last_time})",
                    file=name,
                    line=lineno,
                    path=("time",),
                    hint="frames must be in time order",
                )
            last_time = frame.time
            yield frame
    finally:
        handle.close()


def write_frames_jsonl(path: str | Path, frames: Iterable[Frame]) -> int:
    """Write frames as JSON lines.

    Args:
        path: The file to write (replaced).
        frames: The frames.

    Returns:
        The number of frames written.
    """
    n = 0
    with open(path, "w", encoding="utf-8") as out:
        for frame in frames:
            out.write(json.dumps(frame_to_json(frame), allow_nan=False) + "\n")
            n += 1
    return n


# --------------------------------------------------------------------------- log records


def frames_from_records(
    records: Iterable[LaserScan | OdometryReading | TruePose | object],
) -> Iterator[Frame]:
    """Turn a time-ordered stream of log records into one frame per laser scan.

    The odometry of a frame is the scan's own odometry pose when the log stores one with the
    scan (CARMEN ``FLASER``), otherwise the latest :class:`OdometryReading` seen before it. The
    truth is the latest :class:`TruePose` at or before the scan. Scans before any odometry is
    known are skipped (there is no motion to predict from). Other record types are ignored.

    Args:
        records: Records in time order, from any log reader.

    Yields:
        One frame per usable scan.
    """
    odometry: Pose2D | None = None
    truth: Pose2D | None = None
    for rec in records:
        if isinstance(rec, OdometryReading):
            odometry = rec.pose
        elif isinstance(rec, TruePose):
            truth = rec.pose
        elif isinstance(rec, LaserScan):
            odo = rec.odometry if rec.odometry is not None else odometry
            if odo is None:
                continue
            yield Frame(time=rec.timestamp, odometry=odo, scan=rec, truth=truth)


@dataclass
class RecordedSource:
    """Frames replayed from a recorded file: JSON lines of frames, a laser log, or a ROS bag.

    The format: ``.jsonl`` files hold the frame format of :func:`read_frames_jsonl`; CMU Wean
    logs (``robotdata*.log``, recognised by content) are read with
    :func:`smartloc.io.cmu.read_cmu`; ROS bags (``.bag``, a ROS 2 bag directory, ``.db3``,
    ``.mcap``) with :func:`smartloc.io.rosbag.read_rosbag`; anything else (``.log``, ``.clf``,
    ``.gz``) is read as CARMEN (streamed by :func:`smartloc.io.carmen.iter_carmen`; rear lasers
    are ignored).

    Attributes:
        path: The recorded file.
        start: Index of the first frame to replay (skip the ones before).
        limit: Replay at most this many frames (``None``: all).
        missing: The problem reported when ``path`` is not there, raised by ``frames()``
            (the ``recorded`` source names the option and the config folder a relative path
            was read from); ``None``: each reader's own "not found" message.
    """

    path: Path
    start: int = 0
    limit: int | None = None
    missing: Diagnostic | None = None
    _closed: bool = field(default=False, init=False, repr=False)

    @property
    def kind(self) -> Literal["jsonl", "carmen", "cmu", "rosbag"]:
        """``jsonl`` (by name), ``rosbag`` (by path), ``cmu`` (by content) or ``carmen``."""
        if self.path.name.endswith(".jsonl"):
            return "jsonl"
        from smartloc.io.cmu import looks_like_cmu
        from smartloc.io.rosbag import looks_like_rosbag

        if looks_like_rosbag(self.path):
            return "rosbag"

        return "cmu" if self.path.is_file() and looks_like_cmu(self.path) else "carmen"

    def _all_frames(self) -> Iterator[Frame]:
        if self.missing is not None and not self.path.exists():  # a ROS 2 bag is a folder
            raise InputFileError([self.missing])
        kind = self.kind
        if kind == "jsonl":
            return read_frames_jsonl(self.path)
        if kind in ("cmu", "rosbag"):
            from smartloc.io.robot_log import read_log

            log = read_log(self.path)
            stream: list[LaserScan | OdometryReading] = [*log.odometry, *log.scans]
            stream.sort(key=lambda r: r.timestamp)  # stable: odometry first at equal times
            return frames_from_records(stream)
        from smartloc.io.carmen import iter_carmen  # only CARMEN replays need the parser

        records = (
            line.record
            for line in iter_carmen(self.path)
            if line.record is not None and line.message != "RLASER"
        )
        return frames_from_records(records)

    def frames(self) -> Iterator[Frame]:
        """Yield the recorded frames from ``start``, at most ``limit`` of them."""
        count = 0
        for i, frame in enumerate(self._all_frames()):
            if self._closed:
                return
            if i < self.start:
                continue
            if self.limit is not None and count >= self.limit:
                return
            count += 1
            yield frame

    def close(self) -> None:
        """Stop replaying; a running ``frames()`` iterator ends at its next step."""
        self._closed = True


def frames_in_memory(frames: Sequence[Frame]) -> InputSource:
    """An input source over frames already in memory (tests, notebooks, benchmarks)."""
    return _MemorySource(tuple(frames))


@dataclass
class _MemorySource:
    items: tuple[Frame, ...]

    def frames(self) -> Iterator[Frame]:
        return iter(self.items)

    def close(self) -> None:
        return None
