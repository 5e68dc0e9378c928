"""The records a robot log holds, independent of the file format they came from."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from smartloc.se2 import Pose2D

__all__ = ["LaserScan", "OdometryReading", "SonarReading", "TruePose", "even_sonar_ring"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LaserScan:
    """One planar laser scan.

    Attributes:
        timestamp: Time of the scan, seconds (epoch or log-relative, as the log has it).
        ranges: ``(B,)`` measured ranges, metres; readings at or above ``max_range`` mean
            "no return".
        angle_min: Angle of the first beam in the laser frame, radians (e.g. ``-pi/2``).
        angle_increment: Angle between consecutive beams, radians.
        max_range: The sensor's maximum range, metres.
        odometry: The robot's odometry pose when the scan was taken, if the log has it.
        laser_pose: The laser's pose in the world at the scan, as recorded (e.g. the first
            pose of a CARMEN FLASER line, which may be corrected), if the log has it.
        laser_offset: The laser's mounting pose on the robot (base_link -> laser).
    """

    timestamp: float
    ranges: FloatArray
    angle_min: float
    angle_increment: float
    max_range: float
    odometry: Pose2D | None = None
    laser_pose: Pose2D | None = None
    laser_offset: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))

    @property
    def n_beams(self) -> int:
        """Number of beams."""
        return int(self.ranges.shape[0])

    @property
    def angles(self) -> FloatArray:
        """``(B,)`` beam angles in the laser frame, radians."""
        return self.angle_min + self.angle_increment * np.arange(self.n_beams, dtype=np.float64)

    @property
    def valid(self) -> npt.NDArray[np.bool_]:
        """``(B,)`` True where the beam returned (finite, positive, below max range)."""
        r = self.ranges
        return np.isfinite(r) & (r > 0.0) & (r < self.max_range)


@dataclass(frozen=True)
class OdometryReading:
    """The robot's cumulative odometry pose at a time.

    Attributes:
        timestamp: Seconds.
        pose: Odometry pose (x, y in metres, theta in radians) in the odom frame.
        velocity: Translational velocity, m/s, if recorded.
        angular_velocity: Rotational velocity, rad/s, if recorded.
    """

    timestamp: float
    pose: Pose2D
    velocity: float | None = None
    angular_velocity: float | None = None


@dataclass(frozen=True)
class TruePose:
    """A ground-truth (or reference) pose at a time.

    Attributes:
        timestamp: Seconds.
        pose: The true pose in the map frame.
    """

    timestamp: float
    pose: Pose2D


def even_sonar_ring(count: int, radius: float = 0.0) -> FloatArray:
    """The mounting poses of ``count`` sonars evenly spaced round a circle.

    Sonar 0 faces forward (+x) and the others follow counter-clockwise, each facing straight
    out from the centre: sonar ``k`` sits at ``radius·(cos a_k, sin a_k)`` with heading
    ``a_k = 2πk / count``.

    Args:
        count: Number of sonars (at least 1).
        radius: Distance of each sonar from the robot's centre, metres (0: all at the centre).

    Returns:
        ``(count, 3)`` read-only array of ``x, y`` (m) and heading (rad) in the robot frame.

    Raises:
        ValueError: ``count`` is below 1 or ``radius`` is negative or not finite.
    """
    if count < 1:
        raise ValueError(f"a sonar ring needs at least one sonar, not {count}")
    if not (math.isfinite(radius) and radius >= 0.0):
        raise ValueError(f"the ring radius must be a finite distance >= 0 m, not {radius}")
    heading = 2 * np.pi * np.arange(count) / count
    mounts = np.zeros((count, 3))
    if radius > 0.0:
        mounts[:, 0] = radius * np.cos(heading)
        mounts[:, 1] = radius * np.sin(heading)
    mounts[:, 2] = heading
    mounts.flags.writeable = False
    return mounts


@dataclass(frozen=True, eq=False)
class SonarReading:
    """One reading of a sonar ring (or any set of single-beam range sensors on the robot).

    Every sonar measures along its own mounting heading from its own mounting point, so a
    return of sonar ``i`` lies at ``mounts[i] ⊕ (ranges[i], 0)`` in the robot frame (the
    mounting pose composed with the range along its x axis), see :meth:`points`.

    Attributes:
        timestamp: Time of the reading, seconds (the same clock as the frames).
        ranges: ``(S,)`` measured ranges, metres, from each sonar's mounting point; readings
            at or above ``max_range`` (and non-finite or non-positive ones) mean "no return".
        mounts: ``(S, 3)`` each sonar's mounting pose in the robot frame (base_link): ``x, y``
            in metres, heading in radians. Readings of the same ring may share one array.
        max_range: The sonars' maximum range (the no-return value), metres.
        odometry: The robot's cumulative odometry pose (odom frame) at ``timestamp``, if known.

    Raises:
        ValueError: ``ranges`` is not one-dimensional, ``mounts`` is not ``(S, 3)`` for the
            ``S`` ranges or not finite, or ``max_range`` is not a positive number.
    """

    timestamp: float
    ranges: FloatArray
    mounts: FloatArray
    max_range: float
    odometry: Pose2D | None = None

    def __post_init__(self) -> None:
        """Check the shapes: one range per mounted sonar."""
        r = np.asarray(self.ranges, dtype=np.float64)
        m = np.asarray(self.mounts, dtype=np.float64)
        if r.ndim != 1 or r.shape[0] == 0:
            raise ValueError(f"sonar ranges must be a non-empty (S,) array, got shape {r.shape}")
        if m.shape != (r.shape[0], 3):
            raise ValueError(
                f"sonar mounts must be ({r.shape[0]}, 3) (x m, y m, heading rad per sonar) for"
                f" {r.shape[0]} ranges, got shape {m.shape}"
            )
        if not np.all(np.isfinite(m)):
            raise ValueError("sonar mounting poses must be finite")
        if not (math.isfinite(self.max_range) and self.max_range > 0.0):
            raise ValueError(f"sonar max_range must be a positive distance, not {self.max_range}")
        object.__setattr__(self, "ranges", r)
        object.__setattr__(self, "mounts", m)

    @classmethod
    def even_ring(
        cls,
        timestamp: float,
        ranges: npt.ArrayLike,
        max_range: float,
        odometry: Pose2D | None = None,
        radius: float = 0.0,
    ) -> SonarReading:
        """A reading of the even ring of ``len(ranges)`` sonars (:func:`even_sonar_ring`).

        Args:
            timestamp: Time of the reading, seconds.
            ranges: ``(S,)`` ranges, metres, sonar 0 forward, counter-clockwise.
            max_range: The no-return range, metres.
            odometry: The odometry pose at ``timestamp``, if known.
            radius: The ring's mounting radius, metres.

        Returns:
            The reading.
        """
        r = np.asarray(ranges, dtype=np.float64)
        mounts = even_sonar_ring(int(r.shape[0]) if r.ndim == 1 else 0, radius)
        return cls(timestamp, r, mounts, max_range, odometry)

    @property
    def n_sonars(self) -> int:
        """Number of sonars in the reading."""
        return int(self.ranges.shape[0])

    def valid(self, max_range: float | None = None) -> npt.NDArray[np.bool_]:
        """``(S,)`` True where the sonar returned (finite, positive, below the max range).

        Args:
            max_range: A tighter no-return range to apply as well, metres (``None``: only the
                reading's own ``max_range``).
        """
        limit = self.max_range if max_range is None else min(self.max_range, max_range)
        r = self.ranges
        return np.isfinite(r) & (r > 0.0) & (r < limit)

    def points(self, max_range: float | None = None) -> tuple[FloatArray, FloatArray]:
        """The returns as points in the robot frame.

        Args:
            max_range: A tighter no-return range to apply as well, metres.

        Returns:
            ``(points (P, 2), ranges (P,))`` for the ``P`` valid sonars, in sonar order:
            ``mount_xy + range·(cos θ_mount, sin θ_mount)``.
        """
        ok = self.valid(max_range)
        r = self.ranges[ok]
        m = self.mounts[ok]
        pts = np.column_stack([m[:, 0] + r * np.cos(m[:, 2]), m[:, 1] + r * np.sin(m[:, 2])])
        return pts, r
