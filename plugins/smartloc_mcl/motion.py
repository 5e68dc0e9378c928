"""Sampling the odometry motion model for every particle at once."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from smartloc.se2 import wrap_angle
from smartloc_mcl.options import MotionNoise

__all__ = ["sample_odometry_motion"]

FloatArray = npt.NDArray[np.float64]


def sample_odometry_motion(
    particles: FloatArray,
    motion: npt.ArrayLike,
    noise: MotionNoise,
    rng: np.random.Generator,
) -> FloatArray:
    """Move every particle by a noisy copy of the odometry motion.

    The motion is decomposed into a first rotation, a translation and a second rotation, and
    each is perturbed with variances ``alpha1 rot² + alpha2 trans²`` (rotations) and
    ``alpha3 trans² + alpha4 (rot1² + rot2²)`` (translation), as Thrun et al. Table 5.6.
    Backward motion is handled by turning the first rotation by π and negating the translation,
    so reversing does not look like two half turns.

    Args:
        particles: ``(N, 3)`` poses.
        motion: Relative odometry motion ``(dx, dy, dtheta)`` in the previous robot frame.
        noise: The alpha parameters and per-cycle floors.
        rng: The run's generator.

    Returns:
        ``(N, 3)`` moved poses (a new array).
    """
    dx, dy, dth = (float(v) for v in np.asarray(motion, dtype=np.float64))
    trans = float(np.hypot(dx, dy))
    rot1 = float(np.arctan2(dy, dx)) if trans > 1e-6 else 0.0
    if abs(rot1) > np.pi / 2:  # moving backwards
        rot1 = float(wrap_angle(rot1 - np.pi))
        trans = -trans
    rot2 = float(wrap_angle(dth - rot1))
    a = noise
    n = particles.shape[0]
    sd_rot1 = np.sqrt(a.alpha1 * rot1**2 + a.alpha2 * trans**2) + a.min_rotation_std
    sd_trans = np.sqrt(a.alpha3 * trans**2 + a.alpha4 * (rot1**2 + rot2**2))
    sd_trans += a.min_translation_std
    sd_rot2 = np.sqrt(a.alpha1 * rot2**2 + a.alpha2 * trans**2) + a.min_rotation_std
    r1 = rot1 + rng.normal(0.0, sd_rot1, n)
    t = trans + rng.normal(0.0, sd_trans, n)
    r2 = rot2 + rng.normal(0.0, sd_rot2, n)
    heading = particles[:, 2] + r1
    out = np.empty_like(particles)
    out[:, 0] = particles[:, 0] + t * np.cos(heading)
    out[:, 1] = particles[:, 1] + t * np.sin(heading)
    out[:, 2] = wrap_angle(heading + r2)
    return out
