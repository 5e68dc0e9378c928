"""Planar rigid motions SE(2): poses ``(x, y, theta)`` in metres and radians (ROS REP 103).

Every function works on a single pose (shape ``(3,)``) or on stacks of poses (shape
``(..., 3)``) with numpy broadcasting, so a particle filter can move thousands of samples in
one call.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

__all__ = [
    "Pose2D",
    "between",
    "compose",
    "inverse",
    "transform_points",
    "wrap_angle",
]

FloatArray = npt.NDArray[np.float64]


class Pose2D(NamedTuple):
    """A planar pose.

    Attributes:
        x: Position along x, metres.
        y: Position along y, metres.
        theta: Heading, radians, counter-clockwise from the x axis.
    """

    x: float
    y: float
    theta: float

    def as_array(self) -> FloatArray:
        """The pose as a ``(3,)`` float array."""
        return np.array([self.x, self.y, self.theta], dtype=np.float64)

    @classmethod
    def from_array(cls, a: npt.ArrayLike) -> Pose2D:
        """Build from any 3-element sequence."""
        v = np.asarray(a, dtype=np.float64).reshape(3)
        return cls(float(v[0]), float(v[1]), float(v[2]))


def wrap_angle(angle: npt.ArrayLike) -> FloatArray:
    """Wrap angles to ``[-pi, pi)``."""
    a = np.asarray(angle, dtype=np.float64)
    return np.asarray((a + np.pi) % (2.0 * np.pi) - np.pi, dtype=np.float64)


def compose(a: npt.ArrayLike, b: npt.ArrayLike) -> FloatArray:
    """``a ⊕ b``: the pose ``b`` (expressed in frame ``a``) expressed in the world frame."""
    pa = np.asarray(a, dtype=np.float64)
    pb = np.asarray(b, dtype=np.float64)
    c, s = np.cos(pa[..., 2]), np.sin(pa[..., 2])
    x = pa[..., 0] + c * pb[..., 0] - s * pb[..., 1]
    y = pa[..., 1] + s * pb[..., 0] + c * pb[..., 1]
    t = wrap_angle(pa[..., 2] + pb[..., 2])
    return np.stack(np.broadcast_arrays(x, y, t), axis=-1)


def inverse(a: npt.ArrayLike) -> FloatArray:
    """The inverse motion ``⊖a``, so that a composed with it is the identity."""
    pa = np.asarray(a, dtype=np.float64)
    c, s = np.cos(pa[..., 2]), np.sin(pa[..., 2])
    x = -c * pa[..., 0] - s * pa[..., 1]
    y = s * pa[..., 0] - c * pa[..., 1]
    return np.stack([x, y, wrap_angle(-pa[..., 2])], axis=-1)


def between(a: npt.ArrayLike, b: npt.ArrayLike) -> FloatArray:
    """``a⁻¹ ⊕ b``: the pose of ``b`` seen from ``a`` (the relative motion from a to b)."""
    return compose(inverse(a), b)


def transform_points(pose: npt.ArrayLike, points: npt.ArrayLike) -> FloatArray:
    """Map points ``(..., 2)`` from the frame of ``pose`` into the world frame."""
    p = np.asarray(pose, dtype=np.float64)
    q = np.asarray(points, dtype=np.float64)
    c, s = np.cos(p[2]), np.sin(p[2])
    x = p[0] + c * q[..., 0] - s * q[..., 1]
    y = p[1] + s * q[..., 0] + c * q[..., 1]
    return np.stack([x, y], axis=-1)
