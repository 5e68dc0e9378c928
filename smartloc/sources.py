"""Input sources: where the runtime's sensor frames come from.

A source yields one :class:`Frame` per sensor cycle: the time, the robot's cumulative odometry
pose, the laser scan and sonar ranges of that cycle and, when known, the true pose. The runtime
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

from smartloc.errors import InputFileError
from smartloc.io.records import LaserScan, OdometryReading, TruePose
from smartloc.se2 import Pose2D

__all__ = [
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
    "write_frames_jsonl",
]

FloatArray = npt.NDArray[np.float64]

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
        sonar: ``(S,)`` sonar ranges in metres (e.g. a 16-sonar ring), or ``None``.
        truth: The true (or reference) pose in the map frame, when the source knows it; never
            used by localizers or monitors, only recorded for evaluation.
    """

    time: float
    odometry: Pose2D
    scan: LaserScan | None = None
    sonar: FloatArray | None = None
    truth: Pose2D | None = None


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


def frame_to_json(frame: Frame) -> dict[str, Any]:
    """Encode a frame as a JSON-ready mapping (non-finite ranges become ``null``).

    Args:
        frame: The frame.

    Returns:
        ``{"time", "odometry": [x, y, theta], "scan": {...} | null, "sonar": [...] | null,
        "truth": [x, y, theta] | null}``.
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
        "sonar": None if frame.sonar is None else _finite_or_none(frame.sonar),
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


def frame_from_json(data: Mapping[str, Any]) -> Frame:
    """Decode a frame written by :func:`frame_to_json`.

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
        unknown = set(raw_scan) - _SCAN_KEYS
        if unknown:
            raise _FrameFormatError(
                f"scan.{sorted(unknown)[0]}",
                f"unknown key(s) {sorted(unknown)}; allowed: {sorted(_SCAN_KEYS)}",
            )
        for key in ("ranges", "angle_min", "angle_increment", "max_range"):
            if key not in raw_scan:
                raise _FrameFormatError(f"scan.{key}", f"missing required key {key!r}")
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
    sonar = data.get("sonar")
    truth = data.get("truth")
    return Frame(
        time=time,
        odometry=odometry,
        scan=scan,
        sonar=None if sonar is None else _ranges(sonar, "sonar"),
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
            hint="check the path in the config's source block",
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
    """

    path: Path
    start: int = 0
    limit: int | None = None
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
