"""The records a robot log holds, independent of the file format they came from."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from smartloc.se2 import Pose2D

__all__ = ["LaserScan", "OdometryReading", "TruePose"]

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
