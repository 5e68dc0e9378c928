"""Simulated range sensors: a planar laser and a ring of sonars, ray-cast against the world.

Both sensors see the geometric world (walls, arcs, obstacles) *and* the people (discs), so
people really occlude beams.

Laser (:class:`LaserOptions`): ``beams`` rays evenly spread over ``fov_deg`` centred on the
laser's heading, exact ray casting to ``max_range``; each valid return gets Gaussian range noise;
with probability ``dropout`` a beam returns nothing (reported as ``max_range``, the CARMEN
"no return" convention), and beams that hit nothing read ``max_range`` too. Defaults mimic the
SICK LMS of seed 001 and the Intel log (181 beams over 180°, 81.83 m no-return value) [G].

Sonar ring (:class:`SonarOptions`): by default ``count`` sonars evenly spaced round the body
(16 [S]) at ``ring_radius_m`` from the centre (0 [G]), or any list of ``mounts`` (each sonar's
``x_m, y_m, theta_deg`` in the robot frame, e.g. a Pioneer's front and back arrays on the body
outline). Each sonar is a cone of ``cone_deg`` round its mounting heading, cast from its
mounting point and sampled by ``rays_per_cone`` rays; a ray whose incidence angle on the
surface exceeds ``specular_deg`` is lost to specular reflection; the reading is the nearest
non-specular ray's range from the sonar (plus noise), or ``max_range`` (5 m [S]) when every
ray is lost.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from smartloc.io.records import even_sonar_ring
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import Shapes, cast_rays, cast_rays_from

__all__ = [
    "LaserOptions",
    "SonarMount",
    "SonarOptions",
    "laser_angles",
    "simulate_laser",
    "simulate_sonar",
]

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


class SonarMount(BaseModel):
    """Where one sonar sits on the robot and which way it faces (robot frame, base_link)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    x_m: float = Field(
        ..., allow_inf_nan=False, description="Forward offset from the centre, metres."
    )
    y_m: float = Field(..., allow_inf_nan=False, description="Leftward offset, metres.")
    theta_deg: float = Field(
        ...,
        allow_inf_nan=False,
        ge=-360,
        le=360,
        description="Heading of the sonar's axis, degrees counter-clockwise from forward.",
    )


class SonarOptions(BaseModel):
    """The simulated sonar ring."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    enabled: bool = Field(True, description="Simulate the sonar ring.")
    count: int = Field(
        16,
        ge=1,
        description=(
            "Number of sonars of the default even ring [S] (sonar 0 forward, counter-clockwise);"
            " with 'mounts' leave it out or give the number of mounts."
        ),
    )
    ring_radius_m: float = Field(
        0.0,
        ge=0,
        allow_inf_nan=False,
        description="Distance of the default even ring's sonars from the centre, metres [G].",
    )
    mounts: tuple[SonarMount, ...] | None = Field(
        None,
        description=(
            "Each sonar's mounting pose {x_m, y_m, theta_deg} in the robot frame, in reading"
            " order (replaces the even ring of 'count' sonars at 'ring_radius_m')."
        ),
    )
    max_range_m: float = Field(5.0, gt=0, description="Maximum range, metres [S].")
    cone_deg: float = Field(15.0, gt=0, description="Full cone width, degrees [G].")
    rays_per_cone: int = Field(5, ge=1, description="Rays sampling each cone [G].")
    specular_deg: float = Field(
        60.0, gt=0, le=90, description="Incidence above this angle is a specular miss [G]."
    )
    range_noise_m: float = Field(0.02, ge=0, description="Range noise standard deviation, m.")
    rate_hz: float = Field(24.0, gt=0, description="Ring readings per second [S].")

    @model_validator(mode="before")
    @classmethod
    def _count_from_mounts(cls, data: Any) -> Any:
        if (
            isinstance(data, dict)
            and isinstance(data.get("mounts"), list | tuple)
            and data["mounts"]
            and "count" not in data
        ):
            return {**data, "count": len(data["mounts"])}
        return data

    @field_validator("mounts")
    @classmethod
    def _mounts_agree(
        cls, mounts: tuple[SonarMount, ...] | None, info: ValidationInfo
    ) -> tuple[SonarMount, ...] | None:
        if mounts is None:
            return None
        if not mounts:
            raise ValueError(
                "mounts lists no sonars; give at least one {x_m, y_m, theta_deg}, or leave"
                " mounts out for the even ring of 'count' sonars"
            )
        count = info.data.get("count")
        if count is not None and count != len(mounts):
            raise ValueError(
                f"count is {count} but mounts lists {len(mounts)} sonars; leave count out when"
                " giving mounts (it is their number)"
            )
        if info.data.get("ring_radius_m", 0.0) != 0.0:
            raise ValueError(
                "ring_radius_m places the default even ring; with mounts give each sonar's"
                " x_m and y_m instead"
            )
        return mounts

    def mount_poses(self) -> FloatArray:
        """``(count, 3)`` mounting poses in the robot frame: ``x, y`` (m), heading (rad)."""
        if self.mounts is None:
            return even_sonar_ring(self.count, self.ring_radius_m)
        out = np.array(
            [(m.x_m, m.y_m, math.radians(m.theta_deg)) for m in self.mounts], dtype=np.float64
        )
        out.flags.writeable = False
        return out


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
    mounts: FloatArray | None = None,
) -> FloatArray:
    """One reading of the sonar ring.

    Args:
        options: The ring.
        robot_pose: The robot's true pose.
        shapes: Static geometry.
        people: ``(P, 3)`` people discs.
        rng: The sonar's generator.
        mounts: Precomputed :meth:`SonarOptions.mount_poses` (optional).

    Returns:
        ``(count,)`` ranges in metres from each sonar's mounting point, in mounting order (for
        the default ring: sonar 0 facing forward, counter-clockwise).
    """
    m = options.mount_poses() if mounts is None else mounts
    n, k = m.shape[0], options.rays_per_cone
    half = math.radians(options.cone_deg) / 2
    spread = np.linspace(-half, half, k) if k > 1 else np.zeros(1)
    angles = (m[:, 2][:, None] + spread[None, :]).ravel() + robot_pose.theta
    c, s = math.cos(robot_pose.theta), math.sin(robot_pose.theta)
    ox = robot_pose.x + c * m[:, 0] - s * m[:, 1]
    oy = robot_pose.y + s * m[:, 0] + c * m[:, 1]
    if np.all(m[:, :2] == m[0, :2]):  # one mounting point (the default ring at the centre)
        rng_true, cos_inc = cast_rays(
            (float(ox[0]), float(oy[0])), angles, shapes, options.max_range_m, people
        )
    else:  # each sonar's k rays from its own mounting point, all in one call
        origins = np.repeat(np.column_stack([ox, oy]), k, axis=0)
        rng_true, cos_inc = cast_rays_from(origins, angles, shapes, options.max_range_m, people)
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
