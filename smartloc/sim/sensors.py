"""Simulated range sensors: a planar laser and a ring of sonars, ray-cast against the world.

Both sensors see the geometric world (walls, arcs, obstacles) *and* the people (discs), so
people really occlude beams.

Laser (:class:`LaserOptions`): ``beams`` rays evenly spread over ``fov_deg`` centred on the
laser's heading, exact ray casting to ``max_range``; each valid return gets Gaussian range noise;
with probability ``dropout`` a beam returns nothing (reported as ``max_range``, the CARMEN
"no return" convention), and beams that hit nothing read ``max_range`` too. Defaults mimic the
SICK LMS of seed 001 and the Intel log (181 beams over 180°, 81.83 m no-return value) [G].

Sonar ring (:class:`SonarOptions`): ``count`` sonars evenly spaced round the body (16 [S]),
each a cone of ``cone_deg`` sampled by ``rays_per_cone`` rays; a ray whose incidence angle on
the surface exceeds ``specular_deg`` is lost to specular reflection; the reading is the nearest
non-specular ray's range (plus noise), or ``max_range`` (5 m [S]) when every ray is lost.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.se2 import Pose2D
from smartloc.sim.geometry import Shapes, cast_rays

__all__ = ["LaserOptions", "SonarOptions", "laser_angles", "simulate_laser", "simulate_sonar"]

FloatArray = npt.NDArray[np.float64]


class LaserOptions(BaseModel):
    """The simulated laser scanner."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    beams: int = Field(181, ge=2, description="Number of beams.")
    fov_deg: float = Field(180.0, gt=0, le=360, description="Field of view, degrees.")
    max_range_m: float = Field(81.83, gt=0, description="No-return range, metres.")
    range_noise_m: float = Field(0.01, ge=0, description="Range noise standard deviation, m.")
    dropout: float = Field(0.002, ge=0, le=1, description="Probability a beam returns nothing.")
    rate_hz: float = Field(10.0, gt=0, description="Scans per second [G].")
    offset: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="Mounting pose on the robot (x m, y m, heading deg)."
    )


class SonarOptions(BaseModel):
    """The simulated sonar ring."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    enabled: bool = Field(True, description="Simulate the sonar ring.")
    count: int = Field(16, ge=1, description="Number of sonars round the body [S].")
    max_range_m: float = Field(5.0, gt=0, description="Maximum range, metres [S].")
    cone_deg: float = Field(15.0, gt=0, description="Full cone width, degrees [G].")
    rays_per_cone: int = Field(5, ge=1, description="Rays sampling each cone [G].")
    specular_deg: float = Field(
        60.0, gt=0, le=90, description="Incidence above this angle is a specular miss [G]."
    )
    range_noise_m: float = Field(0.02, ge=0, description="Range noise standard deviation, m.")
    rate_hz: float = Field(24.0, gt=0, description="Ring readings per second [S].")


def laser_angles(options: LaserOptions) -> FloatArray:
    """``(B,)`` beam angles in the laser frame, radians (first beam at ``-fov/2``)."""
    fov = math.radians(options.fov_deg)
    k = np.arange(options.beams, dtype=np.float64)
    if math.isclose(options.fov_deg, 360.0):
        return np.asarray(-math.pi + fov / options.beams * k, dtype=np.float64)
    return np.asarray(-fov / 2 + fov / (options.beams - 1) * k, dtype=np.float64)


def simulate_laser(
    options: LaserOptions,
    laser_pose: Pose2D,
    shapes: Shapes,
    people: FloatArray,
    rng: np.random.Generator,
    angles: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray]:
    """One laser scan.

    Args:
        options: The laser.
        laser_pose: The laser's true pose in the world.
        shapes: Static geometry.
        people: ``(P, 3)`` people discs.
        rng: The laser's generator (noise and dropouts).
        angles: Precomputed :func:`laser_angles` (optional).

    Returns:
        ``(ranges, true_ranges)``: the measured ranges (noise, dropouts, max range) and the
        noise-free ranges, both ``(B,)`` metres.
    """
    a = laser_angles(options) if angles is None else angles
    true, _cos = cast_rays(
        (laser_pose.x, laser_pose.y), a + laser_pose.theta, shapes, options.max_range_m, people
    )
    noise = rng.standard_normal(a.shape[0]) * options.range_noise_m
    drop = rng.random(a.shape[0]) < options.dropout
    hit = true < options.max_range_m
    ranges = np.where(hit, np.clip(true + noise, 0.0, options.max_range_m), options.max_range_m)
    ranges = np.where(drop, options.max_range_m, ranges)
    return ranges, true


def simulate_sonar(
    options: SonarOptions,
    robot_pose: Pose2D,
    shapes: Shapes,
    people: FloatArray,
    rng: np.random.Generator,
) -> FloatArray:
    """One reading of the sonar ring.

    Args:
        options: The ring.
        robot_pose: The robot's true pose (sonars sit at its centre, facing outwards).
        shapes: Static geometry.
        people: ``(P, 3)`` people discs.
        rng: The sonar's generator.

    Returns:
        ``(count,)`` ranges in metres, sonar 0 facing forward, counter-clockwise.
    """
    n, k = options.count, options.rays_per_cone
    centres = 2 * math.pi * np.arange(n) / n
    half = math.radians(options.cone_deg) / 2
    spread = np.linspace(-half, half, k) if k > 1 else np.zeros(1)
    angles = (centres[:, None] + spread[None, :]).ravel() + robot_pose.theta
    rng_true, cos_inc = cast_rays(
        (robot_pose.x, robot_pose.y), angles, shapes, options.max_range_m, people
    )
    specular = cos_inc < math.cos(math.radians(options.specular_deg))
    usable = np.where(specular | (rng_true >= options.max_range_m), np.inf, rng_true)
    nearest = usable.reshape(n, k).min(axis=1)
    noise = rng.standard_normal(n) * options.range_noise_m
    out = np.where(
        np.isfinite(nearest),
        np.clip(nearest + noise, 0.0, options.max_range_m),
        options.max_range_m,
    )
    return np.asarray(out, dtype=np.float64)
