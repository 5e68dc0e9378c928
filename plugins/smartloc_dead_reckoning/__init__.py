"""Dead reckoning: odometry composition with covariance growth, the fallback pose source.

The pose follows the odometry by SE(2) composition (``pose ⊕ motion``). The covariance grows
by the standard odometry motion model of Thrun, Burgard and Fox (*Probabilistic Robotics*,
§5.4 and the EKF of Table 7.3) [R]: the motion of a cycle is decomposed into a first rotation
``rot1``, a translation ``trans`` and a second rotation ``rot2`` with variances

- ``var(rot1) = alpha1·rot1² + alpha2·trans²``,
- ``var(trans) = alpha3·trans² + alpha4·(rot1² + rot2²)``,
- ``var(rot2) = alpha1·rot2² + alpha2·trans²``,

and ``Σ' = G Σ Gᵀ + V M Vᵀ`` with the Jacobians ``G`` (state) and ``V`` (motion). The alphas
are [G] defaults; configure them per robot.

The runtime *anchors* this localizer at every absolute fix of the primary localizer, so when
the marking says ``pose_source: odometry`` the published pose is the odometry chained from the
last absolute fix and its covariance grows while the robot stays on odometry.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.hookspecs import Estimate, LocalizerSpec, SampleMode, SetupContext, hookimpl
from smartloc.io.records import LaserScan
from smartloc.se2 import Pose2D, compose
from smartloc.sources import Frame

__all__ = [
    "DeadReckoning",
    "DeadReckoningOptions",
    "decompose_motion",
    "propagate",
    "smartloc_localizers",
]

FloatArray = npt.NDArray[np.float64]


class DeadReckoningOptions(BaseModel):
    """Options of the ``dead_reckoning`` localizer."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    alpha1: float = Field(0.05, ge=0, description="Rotation noise from rotation (rad²/rad²) [G].")
    alpha2: float = Field(0.01, ge=0, description="Rotation noise from translation (rad²/m²) [G].")
    alpha3: float = Field(0.05, ge=0, description="Translation noise from translation (m²/m²) [G].")
    alpha4: float = Field(0.01, ge=0, description="Translation noise from rotation (m²/rad²) [G].")
    initial_pose: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="Start pose [x m, y m, theta rad] in the map frame."
    )
    initial_sigma: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0),
        description="Start standard deviations [x m, y m, theta rad] (diagonal covariance).",
    )


def decompose_motion(motion: Sequence[float]) -> tuple[float, float, float]:
    """Split a relative motion ``(dx, dy, dtheta)`` into ``(rot1, trans, rot2)``.

    Args:
        motion: The motion in the robot frame at its start (metres, radians).

    Returns:
        First rotation (rad), translation (m) and second rotation (rad); ``rot1`` is 0 for a
        pure rotation (translation below 1 µm).
    """
    dx, dy, dth = float(motion[0]), float(motion[1]), float(motion[2])
    trans = math.hypot(dx, dy)
    rot1 = math.atan2(dy, dx) if trans > 1e-6 else 0.0
    rot2 = math.remainder(dth - rot1, 2.0 * math.pi)
    return rot1, trans, rot2


def propagate(
    pose: Sequence[float],
    covariance: FloatArray,
    motion: Sequence[float],
    alphas: tuple[float, float, float, float],
) -> tuple[Pose2D, FloatArray]:
    """One dead-reckoning step: the composed pose and the grown covariance.

    Args:
        pose: The pose before the motion (map frame).
        covariance: ``(3, 3)`` covariance before the motion.
        motion: The odometry motion in the robot frame.
        alphas: ``(alpha1, alpha2, alpha3, alpha4)`` of the odometry noise model.

    Returns:
        The pose after the motion and its ``(3, 3)`` covariance (symmetric, PSD).
    """
    a1, a2, a3, a4 = alphas
    rot1, trans, rot2 = decompose_motion(motion)
    theta = float(pose[2])
    heading = theta + rot1
    s, c = math.sin(heading), math.cos(heading)
    G = np.array([[1.0, 0.0, -trans * s], [0.0, 1.0, trans * c], [0.0, 0.0, 1.0]])
    V = np.array([[-trans * s, c, 0.0], [trans * c, s, 0.0], [1.0, 0.0, 1.0]])
    M = np.diag(
        [
            a1 * rot1**2 + a2 * trans**2,
            a3 * trans**2 + a4 * (rot1**2 + rot2**2),
            a1 * rot2**2 + a2 * trans**2,
        ]
    )
    cov = G @ covariance @ G.T + V @ M @ V.T
    cov = 0.5 * (cov + cov.T)
    new_pose = Pose2D.from_array(compose(np.asarray(pose, dtype=np.float64), np.asarray(motion)))
    return new_pose, cov


class DeadReckoning:
    """A localizer that integrates odometry and grows its covariance."""

    def __init__(self, options: DeadReckoningOptions) -> None:
        self.options = options
        self._alphas = (options.alpha1, options.alpha2, options.alpha3, options.alpha4)
        self._pose = Pose2D(*options.initial_pose)
        self._cov = np.diag(np.square(np.asarray(options.initial_sigma, dtype=np.float64)))
        self._travel = 0.0

    def predict(self, motion: Pose2D, frame: Frame) -> None:
        """Compose the odometry motion and grow the covariance."""
        self._pose, self._cov = propagate(self._pose, self._cov, motion, self._alphas)
        self._travel += math.hypot(motion.x, motion.y)

    def update(self, scan: LaserScan, world_map: Any) -> None:
        """Dead reckoning ignores sensor updates."""

    def estimate(self) -> Estimate:
        """The chained pose; figures: distance travelled since the last anchor (m)."""
        return Estimate(
            pose=self._pose,
            covariance=self._cov.copy(),
            figures={
                "dr_travel_m": self._travel,
                "dr_sigma_xy_m": math.sqrt(max(self._cov[0, 0] + self._cov[1, 1], 0.0)),
            },
        )

    def set_sample_mode(self, mode: SampleMode) -> None:
        """Dead reckoning has no samples; nothing to switch."""

    def anchor(self, pose: Pose2D, covariance: FloatArray) -> None:
        """Restart from an absolute fix."""
        self._pose = Pose2D(*pose)
        self._cov = np.array(covariance, dtype=np.float64).reshape(3, 3)
        self._travel = 0.0


def _create(options: DeadReckoningOptions, context: SetupContext) -> DeadReckoning:
    return DeadReckoning(options)


@hookimpl
def smartloc_localizers() -> list[LocalizerSpec[Any]]:
    """The ``dead_reckoning`` localizer."""
    return [
        LocalizerSpec(
            name="dead_reckoning",
            options_model=DeadReckoningOptions,
            create=_create,
            description="odometry composition with alpha1..alpha4 covariance growth",
        )
    ]
