"""CARMEN log files: streaming reader and deterministic writer.

Messages read (one per line, fields separated by blanks; ``#`` starts a comment):

- ``PARAM name value [host ts]``
- ``ODOM x y theta tv rv accel timestamp host logger_timestamp``
- ``FLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp``
  (``RLASER`` the same for the rear laser). The first pose is the laser's pose as logged (raw
  odometry in raw logs, corrected in SLAM output), the second the robot's odometry.
- ``ROBOTLASERk type start_angle fov resolution max_range accuracy remission_mode n r1..rn
  m rem1..remm laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fwd_safety
  side_safety turn_axis timestamp host logger_timestamp``
- ``RAWLASERk type start_angle fov resolution max_range accuracy remission_mode n r1..rn m
  rem1..remm timestamp host logger_timestamp``
- ``TRUEPOS x y theta odom_x odom_y odom_theta timestamp host logger_timestamp``

Old-style ``FLASER``/``RLASER`` lines carry no laser geometry. It comes from the ``PARAM``s
``laser_front_laser_fov`` / ``laser_front_laser_resolution`` (degrees) and
``robot_front_laser_max`` when the log has them; otherwise [G] the field of view is 180° centred
on the heading, the resolution is ``fov / n`` for an even beam count (180 beams: 1°, first beam
at −90°, as the Intel and CMU logs) and ``fov / (n - 1)`` for an odd one (181, 361), and the
maximum range is 81.83 m (the SICK LMS "no return" value of the Radish logs).

Malformed lines (unknown numbers, a wrong reading count, truncation) are skipped and counted by
reason, or raise with file and line when ``strict``. NaN and negative ranges keep their scan:
the reading becomes NaN (invalid) and is counted. Message types the reader does not know
(``NEFF``, ``SYNC``, ...) are counted and skipped.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import IO

import numpy as np

from smartloc.errors import InputFileError
from smartloc.io._text import LineIssues, read_lines
from smartloc.io.records import LaserScan, OdometryReading, TruePose
from smartloc.io.robot_log import RobotLog
from smartloc.se2 import Pose2D, between, wrap_angle

__all__ = [
    "DEFAULT_MAX_RANGE",
    "CarmenLine",
    "iter_carmen",
    "read_carmen",
    "write_carmen",
]

#: The "no return" reading of the SICK LMS in the Radish logs, metres [G].
DEFAULT_MAX_RANGE = 81.83

Record = LaserScan | OdometryReading | TruePose


class _MalformedLineError(Exception):
    """A line that cannot be parsed; ``reason`` is the counted skip reason."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(detail)
        self.reason = reason
        self.detail = detail


@dataclass(frozen=True)
class CarmenLine:
    """One parsed line of a CARMEN log.

    Attributes:
        line: 1-based line number.
        message: The message type (``FLASER``, ``ODOM``, ``PARAM``, ...).
        record: The record, or ``None`` for ``PARAM`` lines.
        param: ``(name, value)`` for ``PARAM`` lines.
    """

    line: int
    message: str
    record: Record | None = None
    param: tuple[str, str] | None = None


def _floats(fields: list[str], start: int, count: int, what: str) -> list[float]:
    if len(fields) < start + count:
        raise _MalformedLineError(
            "truncated line", f"{what}: expected {count} numbers, line ends early"
        )
    try:
        return [float(v) for v in fields[start : start + count]]
    except ValueError as exc:
        raise _MalformedLineError("not a number", f"{what}: {exc}") from None


def _count(fields: list[str], index: int, what: str) -> int:
    if len(fields) <= index:
        raise _MalformedLineError("truncated line", f"{what}: line ends before the reading count")
    try:
        n = int(fields[index])
    except ValueError:
        raise _MalformedLineError(
            "bad reading count", f"{what}: {fields[index]!r} is not a count"
        ) from None
    if n < 0:
        raise _MalformedLineError("bad reading count", f"{what}: negative reading count {n}")
    return n


class _Geometry:
    """Laser geometry of old-style FLASER/RLASER lines, from PARAMs or the defaults."""

    def __init__(self, params: Mapping[str, str], prefix: str) -> None:
        self.params = params
        self.prefix = prefix

    def _param(self, *names: str) -> float | None:
        for name in names:
            if name in self.params:
                try:
                    return float(self.params[name].split()[0])
                except (ValueError, IndexError):
                    return None
        return None

    def for_beams(self, n: int) -> tuple[float, float, float, Pose2D]:
        p = self.prefix
        fov_deg = self._param(f"laser_{p}_laser_fov", f"robot_{p}_laser_fov")
        res_deg = self._param(f"laser_{p}_laser_resolution", f"robot_{p}_laser_resolution")
        max_range = self._param(f"robot_{p}_laser_max", f"laser_{p}_laser_max_range")
        offset = self._param(f"robot_{p}laser_offset", f"robot_{p}_laser_offset") or 0.0
        fov = math.radians(fov_deg) if fov_deg else math.pi
        even_split = fov / n if n % 2 == 0 else fov / max(n - 1, 1)
        inc = math.radians(res_deg) if res_deg else even_split
        mount = Pose2D(offset, 0.0, math.pi if p == "rear" else 0.0)
        return -fov / 2.0, inc, max_range or DEFAULT_MAX_RANGE, mount


def _ranges(values: list[float], issues: LineIssues, line: int) -> np.ndarray:
    r = np.array(values, dtype=np.float64)
    bad = ~np.isfinite(r) | (r < 0.0)
    if bad.any():
        issues.repair("NaN or negative range", int(bad.sum()), line)
        r[bad] = np.nan
    return r


def _parse_old_laser(
    fields: list[str], geometry: _Geometry, issues: LineIssues, line: int
) -> LaserScan:
    n = _count(fields, 1, fields[0])
    values = _floats(fields, 2, n, f"{fields[0]} ranges")
    tail = _floats(fields, 2 + n, 7, f"{fields[0]} poses and timestamp")
    if len(fields) < 2 + n + 9:
        raise _MalformedLineError(
            "truncated line", f"{fields[0]}: missing host and logger timestamp"
        )
    if len(fields) > 2 + n + 9:
        raise _MalformedLineError(
            "wrong reading count",
            f"{fields[0]}: {len(fields) - 2 - n - 9} fields more than {n} readings allow",
        )
    angle_min, inc, max_range, mount = geometry.for_beams(n)
    return LaserScan(
        timestamp=tail[6],
        ranges=_ranges(values, issues, line),
        angle_min=angle_min,
        angle_increment=inc,
        max_range=max_range,
        laser_pose=Pose2D(*tail[0:3]),
        odometry=Pose2D(*tail[3:6]),
        laser_offset=mount,
    )


def _parse_new_laser(fields: list[str], issues: LineIssues, line: int) -> LaserScan:
    kind = fields[0]
    head = _floats(fields, 1, 6, f"{kind} geometry")
    start_angle, resolution, max_range = head[1], head[3], head[4]
    # fields: 0 type, 1 laser_type, 2 start, 3 fov, 4 res, 5 max, 6 accuracy, 7 remission_mode
    n = _count(fields, 8, kind)
    values = _floats(fields, 9, n, f"{kind} ranges")
    m = _count(fields, 9 + n, f"{kind} remissions")
    rest = 10 + n + m
    laser_pose: Pose2D | None = None
    odometry: Pose2D | None = None
    if kind.startswith("ROBOTLASER"):
        tail = _floats(fields, rest, 12, f"{kind} poses")
        stamp = _floats(fields, rest + 11, 1, f"{kind} timestamp")[0]
        expected = rest + 14
        laser_pose, odometry = Pose2D(*tail[0:3]), Pose2D(*tail[3:6])
    else:
        stamp = _floats(fields, rest, 1, f"{kind} timestamp")[0]
        expected = rest + 3
    if len(fields) != expected:
        reason = "truncated line" if len(fields) < expected else "wrong reading count"
        raise _MalformedLineError(reason, f"{kind}: {len(fields)} fields, expected {expected}")
    if resolution <= 0:
        raise _MalformedLineError(
            "bad laser geometry", f"{kind}: angular resolution {resolution} <= 0"
        )
    return LaserScan(
        timestamp=stamp,
        ranges=_ranges(values, issues, line),
        angle_min=start_angle,
        angle_increment=resolution,
        max_range=max_range,
        laser_pose=laser_pose,
        odometry=odometry,
    )


#: The PARAMs the laser geometry is read from (:class:`_Geometry`): ``True`` where the value
#: must be positive (field of view, resolution, maximum range), ``False`` for the mounting.
_GEOMETRY_PARAMS: dict[str, bool] = {
    name.format(p=p): positive
    for p in ("front", "rear")
    for name, positive in (
        ("laser_{p}_laser_fov", True),
        ("robot_{p}_laser_fov", True),
        ("laser_{p}_laser_resolution", True),
        ("robot_{p}_laser_resolution", True),
        ("robot_{p}_laser_max", True),
        ("laser_{p}_laser_max_range", True),
        ("robot_{p}laser_offset", False),
        ("robot_{p}_laser_offset", False),
    )
}


def _check_geometry_param(name: str, value: str) -> None:
    """Refuse a laser-geometry PARAM whose value is not a finite (positive) number.

    It was read as absent (a word) or used as it was (``nan``, ``-180``), so a typo put
    every beam of the log at the default geometry, or at NaN angles, without a word.
    """
    positive = _GEOMETRY_PARAMS.get(name)
    if positive is None:
        return
    word = value.split()[0] if value.split() else ""
    try:
        number = float(word)
    except ValueError:
        number = math.nan
    if not math.isfinite(number) or (positive and number <= 0):
        need = "a positive number" if positive else "a finite number (metres)"
        raise _MalformedLineError(
            "bad laser geometry PARAM",
            f"PARAM {name}: {word!r} is not {need}",
        )


def _parse_line(
    fields: list[str], params: dict[str, str], issues: LineIssues, line: int
) -> CarmenLine | None:
    kind = fields[0]
    if kind == "PARAM":
        if len(fields) < 3:
            raise _MalformedLineError("truncated line", "PARAM: needs a name and a value")
        # value is the field after the name; host and timestamp may follow
        value = fields[2] if len(fields) <= 5 else " ".join(fields[2:-2])
        _check_geometry_param(fields[1], value)
        params[fields[1]] = value
        return CarmenLine(line, kind, param=(fields[1], value))
    if kind == "ODOM":
        v = _floats(fields, 1, 7, "ODOM")
        if len(fields) != 10:
            reason = "truncated line" if len(fields) < 10 else "wrong reading count"
            raise _MalformedLineError(reason, f"ODOM: {len(fields)} fields, expected 10")
        return CarmenLine(line, kind, OdometryReading(v[6], Pose2D(*v[0:3]), v[3], v[4]))
    if kind == "TRUEPOS":
        v = _floats(fields, 1, 7, "TRUEPOS")
        if len(fields) != 10:
            reason = "truncated line" if len(fields) < 10 else "wrong reading count"
            raise _MalformedLineError(reason, f"TRUEPOS: {len(fields)} fields, expected 10")
        return CarmenLine(line, kind, TruePose(v[6], Pose2D(*v[0:3])))
    if kind in ("FLASER", "RLASER"):
        geometry = _Geometry(params, "front" if kind == "FLASER" else "rear")
        return CarmenLine(line, kind, _parse_old_laser(fields, geometry, issues, line))
    if kind.startswith(("ROBOTLASER", "RAWLASER")) and kind[-1:].isdigit():
        return CarmenLine(line, kind, _parse_new_laser(fields, issues, line))
    return None


def iter_carmen(
    path: str | Path, *, strict: bool = False, issues: LineIssues | None = None
) -> Iterator[CarmenLine]:
    """Stream the messages of a CARMEN log (plain or gzip), in file order.

    Args:
        path: The log file.
        strict: Raise on the first malformed line instead of skipping it.
        issues: Collects the skipped lines and repaired readings; a fresh one if ``None``.

    Yields:
        One :class:`CarmenLine` per message the reader knows. Unknown message types are
        counted in ``issues`` as "unknown message TYPE".

    Raises:
        InputFileError: The file is missing or unreadable, or (strict) a line is malformed;
            the error names the file and line.
    """
    issues = issues if issues is not None else LineIssues()
    params: dict[str, str] = {}
    for number, raw in read_lines(path):
        text = raw.split("#", 1)[0].strip()
        if not text:
            continue
        fields = text.split()
        try:
            parsed = _parse_line(fields, params, issues, number)
        except _MalformedLineError as exc:
            if strict:
                raise InputFileError.single(
                    exc.detail,
                    file=str(path),
                    line=number,
                    hint="fix or delete the line, or read without strict mode to skip it",
                ) from None
            issues.skip(exc.reason, number)
            continue
        if parsed is None:
            issues.skip(_unknown_reason(fields[0]), number)
            continue
        yield parsed


_NUMBER_FIRST = "a line starting with a number, not a message type"


def _unknown_reason(word: str) -> str:
    """Why a line of an unknown message was skipped; one reason for every numeric first word."""
    try:
        float(word)
    except ValueError:
        return f"unknown message {word}"
    return _NUMBER_FIRST


def _skipped_summary(issues: LineIssues, most: int = 3) -> str:
    """The skipped lines in a few words: the total and the ``most`` commonest reasons."""
    total = issues.total_skipped
    common = issues.skipped.most_common(most)
    parts = [f"{reason} ({n}, first at line {issues.first_line[reason]})" for reason, n in common]
    rest = len(issues.skipped) - len(common)
    if rest:
        parts.append(f"{rest} more reason{'s' if rest != 1 else ''}")
    return f"{total} line{'s' if total != 1 else ''} skipped: " + "; ".join(parts)


def read_carmen(path: str | Path, *, strict: bool = False) -> RobotLog:
    """Read a whole CARMEN log into memory.

    Args:
        path: The log file (plain or gzip).
        strict: Raise on the first malformed line instead of skipping and counting it.

    Returns:
        The log; ``log.issues`` says which lines were skipped and why.

    Raises:
        InputFileError: The file is missing, unreadable, has no CARMEN message at all, or
            (strict) has a malformed line.
    """
    log = RobotLog(path=str(path), format="carmen")
    robot_lasers: list[int] = []  # indices in log.scans of ROBOTLASER lines
    for item in iter_carmen(path, strict=strict, issues=log.issues):
        log.message_counts[item.message] += 1
        if item.param is not None:
            log.params[item.param[0]] = item.param[1]
        rec = item.record
        if isinstance(rec, LaserScan):
            if item.message.startswith("ROBOTLASER"):
                robot_lasers.append(len(log.scans))
            (log.rear_scans if item.message == "RLASER" else log.scans).append(rec)
        elif isinstance(rec, OdometryReading):
            log.odometry.append(rec)
        elif isinstance(rec, TruePose):
            log.truth.append(rec)
    _mount_robot_lasers(log, robot_lasers)
    if not log.message_counts:
        hint = "a CARMEN log has lines like 'FLASER 180 ...' or 'ODOM x y theta ...'"
        if _NUMBER_FIRST in log.issues.skipped:
            hint += (
                "; lines of numbers only look like a trajectory (TUM 't x y z qx qy qz qw'),"
                " not a laser log"
            )
        raise InputFileError.single(
            "no CARMEN message found"
            + (f" ({_skipped_summary(log.issues)})" if log.issues.skipped else ""),
            file=str(path),
            hint=hint,
        )
    return log


#: ROBOTLASER laser poses within this of one offset from the robot poses give the mounting.
_STEADY_M = 1e-3
_STEADY_RAD = 1e-3


def _mount_robot_lasers(log: RobotLog, indices: list[int]) -> None:
    """Give ROBOTLASER scans the mounting their laser and robot poses imply.

    A ROBOTLASER line carries the laser's pose and the robot's (CARMEN: laser = robot ⊕
    offset). When every such line implies the same offset (within 1 mm and 1 mrad, the
    precision of a written log) it is the laser's mounting, as ``write_carmen`` writes it; a
    varying one (a laser pose corrected apart from the odometry) is left alone.
    """
    scans = [log.scans[i] for i in indices]
    paired = [s for s in scans if s.laser_pose is not None and s.odometry is not None]
    if not paired or len(paired) != len(scans):
        return
    rel = between(
        np.array([s.odometry for s in paired], dtype=np.float64),
        np.array([s.laser_pose for s in paired], dtype=np.float64),
    ).reshape(-1, 3)
    # headings relative to the first one, wrapped: a laser facing backwards sits at +-pi
    turns = wrap_angle(rel[:, 2] - rel[0, 2])
    mount = np.median(rel, axis=0)
    mount[2] = wrap_angle(rel[0, 2] + np.median(turns))
    spread = np.abs(rel - mount).max(axis=0)
    spread[2] = np.abs(wrap_angle(rel[:, 2] - mount[2])).max()
    if spread[0] > _STEADY_M or spread[1] > _STEADY_M or spread[2] > _STEADY_RAD:
        return
    if not np.any(np.abs(mount) > np.array([_STEADY_M, _STEADY_M, _STEADY_RAD])):
        return
    offset = Pose2D(*(round(float(v), 6) + 0.0 for v in mount))
    for i in indices:
        log.scans[i] = replace(log.scans[i], laser_offset=offset)


def _fmt(values: Iterable[float], digits: int) -> str:
    return " ".join(f"{v:.{digits}f}" if math.isfinite(v) else "nan" for v in values)


def _is_flaser_geometry(scan: LaserScan) -> bool:
    n = scan.n_beams
    inc = math.pi / n if n % 2 == 0 else math.pi / max(n - 1, 1)
    return (
        math.isclose(scan.angle_min, -math.pi / 2, abs_tol=1e-9)
        and math.isclose(scan.angle_increment, inc, rel_tol=1e-9)
        and math.isclose(scan.max_range, DEFAULT_MAX_RANGE)
    )


def write_carmen(
    out: str | Path | IO[str],
    records: Iterable[Record],
    *,
    params: Mapping[str, str] | None = None,
    comment: str | None = None,
    host: str = "smartloc",
) -> int:
    """Write records as a CARMEN log, deterministically (same records, same bytes).

    Scans with the default FLASER geometry (180° field of view centred on the heading,
    81.83 m maximum range) are written as ``FLASER``; any other geometry as ``ROBOTLASER1``
    so it survives a round trip. ``TRUEPOS`` lines carry the latest odometry written before
    them. Ranges are written in millimetres precision, poses and stamps with 6 decimals.

    Args:
        out: A path or an open text stream.
        records: Scans, odometry readings and true poses, in the order to write.
        params: ``PARAM`` lines written first.
        comment: A comment written at the top (each line prefixed by ``#``).
        host: The host name field.

    Returns:
        The number of message lines written.
    """
    if isinstance(out, str | Path):
        with Path(out).open("w", encoding="utf-8", newline="\n") as fh:
            return write_carmen(fh, records, params=params, comment=comment, host=host)
    written = 0
    if comment:
        for line in comment.splitlines():
            out.write(f"# {line}\n")
    out.write("# message formats defined: PARAM ODOM FLASER ROBOTLASER1 TRUEPOS\n")
    for name, value in (params or {}).items():
        out.write(f"PARAM {name} {value} {host} 0\n")
        written += 1
    last_odom = Pose2D(0.0, 0.0, 0.0)
    for rec in records:
        if isinstance(rec, OdometryReading):
            last_odom = rec.pose
            tv = rec.velocity or 0.0
            rv = rec.angular_velocity or 0.0
            out.write(
                f"ODOM {_fmt(rec.pose, 6)} {_fmt((tv, rv, 0.0), 6)} "
                f"{rec.timestamp:.6f} {host} {rec.timestamp:.6f}\n"
            )
        elif isinstance(rec, TruePose):
            out.write(
                f"TRUEPOS {_fmt(rec.pose, 6)} {_fmt(last_odom, 6)} "
                f"{rec.timestamp:.6f} {host} {rec.timestamp:.6f}\n"
            )
        else:
            odom = rec.odometry or last_odom
            laser = rec.laser_pose or odom
            ranges = _fmt(rec.ranges, 3)
            if _is_flaser_geometry(rec):
                out.write(
                    f"FLASER {rec.n_beams} {ranges} {_fmt(laser, 6)} {_fmt(odom, 6)} "
                    f"{rec.timestamp:.6f} {host} {rec.timestamp:.6f}\n"
                )
            else:
                geometry = _fmt(
                    (rec.angle_min, rec.angle_increment * rec.n_beams, rec.angle_increment), 9
                )
                out.write(
                    f"ROBOTLASER1 0 {geometry} {rec.max_range:.3f} 0.01 0 {rec.n_beams} {ranges}"
                    f" 0 {_fmt(laser, 6)} {_fmt(odom, 6)} 0 0 0 0 0 "
                    f"{rec.timestamp:.6f} {host} {rec.timestamp:.6f}\n"
                )
        written += 1
    return written
