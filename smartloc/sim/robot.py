"""The simulated robot: differential-drive kinematics and odometry with noise and drift.

Motion: a command ``(v, ω)`` held for ``dt`` moves the robot along the exact circular arc. The
robot does not enter walls or people: when the end of a step would come within its radius of
an obstacle it only turns in place (a bumper stop), and the odometry sees only what the wheels
did.

Odometry (:class:`Odometry`): the true motion of each odometry period (``1 / rate_hz``, 10 Hz
[G]) is split into ``rot1, trans, rot2`` (Thrun, Burgard, Fox, *Probabilistic Robotics*,
Table 5.6, the "odometry motion model") and corrupted with zero-mean Gaussian noise of variance
``α1 rot1² + α2 trans²`` (rotations) and ``α3 trans² + α4 (rot1² + rot2²)`` (translation)
[R]; on top, a slow systematic drift: a wheel scale error (``trans × (1 + scale_error)``) and a
heading bias per metre driven [G]. Inside a period the odometry follows the wheels exactly from
the last noisy update, so the noise does not depend on the sensor rates. The odometry pose is
the chain of the noisy increments, so it drifts away from the truth like a real robot's, and a
kidnapping (teleport) is invisible to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from smartloc.se2 import Pose2D, between, compose, wrap_angle

__all__ = ["DiffDrive", "Odometry", "OdometryNoise", "arc_motion"]


class OdometryNoise(BaseModel):
    """Odometry noise model parameters (alphas [R] from Probabilistic Robotics; drift [G])."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    alpha1: float = Field(0.02, ge=0, description="Rotation noise from rotation, rad²/rad².")
    alpha2: float = Field(0.005, ge=0, description="Rotation noise from translation, rad²/m².")
    alpha3: float = Field(0.01, ge=0, description="Translation noise from translation, m²/m².")
    alpha4: float = Field(0.001, ge=0, description="Translation noise from rotation, m²/rad².")
    scale_error: float = Field(0.01, description="Systematic wheel scale error (0.01 = +1 %).")
    heading_drift_rad_per_m: float = Field(
        0.004, description="Systematic heading bias per metre driven, rad/m."
    )
    rate_hz: float = Field(
        10.0,
        gt=0,
        description=(
            "Noisy odometry updates per second [G]: the noise model is applied to each "
            "period's motion, so its size does not depend on the sensor rates."
        ),
    )


def arc_motion(pose: Pose2D, v: float, omega: float, dt: float) -> Pose2D:
    """The pose after driving ``(v, ω)`` for ``dt`` seconds along the exact arc.

    Args:
        pose: Start pose.
        v: Translational velocity, m/s.
        omega: Rotational velocity, rad/s.
        dt: Duration, seconds.

    Returns:
        The end pose (heading wrapped to ``[-pi, pi)``).
    """
    x, y, th = pose
    if abs(omega) < 1e-9:
        nx = x + v * dt * math.cos(th)
        ny = y + v * dt * math.sin(th)
    else:
        r = v / omega
        nx = x + r * (math.sin(th + omega * dt) - math.sin(th))
        ny = y - r * (math.cos(th + omega * dt) - math.cos(th))
    return Pose2D(nx, ny, float(wrap_angle(th + omega * dt)))


@dataclass
class Odometry:
    """Dead-reckoning pose built from noisy increments of the true motion.

    Attributes:
        noise: Noise and drift parameters.
        rng: The odometry's own generator.
        pose: The current odometry pose (odom frame; starts at the origin).
    """

    noise: OdometryNoise
    rng: np.random.Generator
    pose: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))
    _anchor_truth: Pose2D | None = None
    _anchor_pose: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))
    _anchor_time: float = 0.0

    def rebase(self, truth: Pose2D, t: float) -> None:
        """Start a new odometry period at ``truth`` (the start, or after a kidnapping)."""
        self._anchor_truth = truth
        self._anchor_pose = self.pose
        self._anchor_time = t

    def advance(self, t: float, truth: Pose2D) -> Pose2D:
        """The odometry pose at time ``t`` for the true pose ``truth``.

        The motion of each odometry period (``1 / noise.rate_hz``) gets one noisy update;
        inside a period the pose follows the true motion exactly from the last update.

        Args:
            t: Time, seconds (non-decreasing).
            truth: The true pose at ``t``.

        Returns:
            The odometry pose.
        """
        if self._anchor_truth is None:
            self.rebase(truth, t)
            return self.pose
        if t - self._anchor_time >= 1.0 / self.noise.rate_hz - 1e-9:
            self.pose = self._anchor_pose
            self.update(self._anchor_truth, truth)
            self.rebase(truth, t)
        else:
            rel = between(self._anchor_truth.as_array(), truth.as_array())
            self.pose = Pose2D.from_array(compose(self._anchor_pose.as_array(), rel))
        return self.pose

    def update(self, before: Pose2D, after: Pose2D) -> Pose2D:
        """Add the motion from ``before`` to ``after`` (true poses) with noise.

        Args:
            before: True pose at the start of the step.
            after: True pose at the end of the step.

        Returns:
            The new odometry pose.
        """
        dx, dy = after.x - before.x, after.y - before.y
        trans = math.hypot(dx, dy)
        rot1 = 0.0 if trans < 1e-9 else float(wrap_angle(math.atan2(dy, dx) - before.theta))
        if abs(rot1) > math.pi / 2 and trans >= 1e-9:
            # driving backwards: keep rot1 small and make the translation negative
            rot1 = float(wrap_angle(rot1 + math.pi))
            trans = -trans
        rot2 = float(wrap_angle(after.theta - before.theta - rot1))
        n = self.noise
        sd_rot1 = math.sqrt(n.alpha1 * rot1**2 + n.alpha2 * trans**2)
        sd_trans = math.sqrt(n.alpha3 * trans**2 + n.alpha4 * (rot1**2 + rot2**2))
        sd_rot2 = math.sqrt(n.alpha1 * rot2**2 + n.alpha2 * trans**2)
        draws = self.rng.standard_normal(3)
        r1 = rot1 + sd_rot1 * float(draws[0]) + 0.5 * n.heading_drift_rad_per_m * abs(trans)
        tr = trans * (1.0 + n.scale_error) + sd_trans * float(draws[1])
        r2 = rot2 + sd_rot2 * float(draws[2]) + 0.5 * n.heading_drift_rad_per_m * abs(trans)
        inc = np.array([tr * math.cos(r1), tr * math.sin(r1), r1 + r2])
        self.pose = Pose2D.from_array(compose(self.pose.as_array(), inc))
        return self.pose


@dataclass
class DiffDrive:
    """A differential-drive robot's true state.

    Attributes:
        pose: True pose in the map frame.
        radius: Body radius, metres.
        max_speed: Largest translational speed, m/s.
        max_turn_rate: Largest rotational speed, rad/s.
    """

    pose: Pose2D
    radius: float
    max_speed: float = 1.0
    max_turn_rate: float = math.radians(90.0)
    v: float = 0.0
    omega: float = 0.0
    bumped: bool = False

    def command(self, v: float, omega: float) -> None:
        """Set the wheel command, clipped to the robot's limits."""
        self.v = max(-self.max_speed, min(self.max_speed, v))
        self.omega = max(-self.max_turn_rate, min(self.max_turn_rate, omega))

    def propose(self, dt: float) -> Pose2D:
        """Where the current command would take the robot in ``dt`` seconds."""
        return arc_motion(self.pose, self.v, self.omega, dt)

    def turn_only(self, dt: float) -> Pose2D:
        """Where turning in place at the current rate would take the robot."""
        return arc_motion(self.pose, 0.0, self.omega, dt)
