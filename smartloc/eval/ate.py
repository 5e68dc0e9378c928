"""Absolute trajectory error (ATE) of a planar trajectory against a reference."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from smartloc.errors import UserError
from smartloc.io.tum import Trajectory
from smartloc.se2 import compose, wrap_angle

__all__ = ["AteResult", "absolute_trajectory_error", "align_se2"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class AteResult:
    """Absolute position errors after association (and optional alignment).

    Attributes:
        poses_used: Estimated poses matched to a reference pose.
        rmse_m: Root mean square position error, metres.
        median_m: Median position error, metres.
        max_m: Largest position error, metres.
        heading_rmse_deg: Root mean square heading error, degrees.
        alignment: The SE(2) transform applied to the estimate ``(x, y, theta)``, if aligned.
    """

    poses_used: int
    rmse_m: float
    median_m: float
    max_m: float
    heading_rmse_deg: float
    alignment: tuple[float, float, float] | None

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape of ``smartloc eval ate --format json``."""
        return {
            "poses_used": self.poses_used,
            "rmse_m": self.rmse_m,
            "median_m": self.median_m,
            "max_m": self.max_m,
            "heading_rmse_deg": self.heading_rmse_deg,
            "alignment": list(self.alignment) if self.alignment is not None else None,
        }


def align_se2(estimate: npt.ArrayLike, reference: npt.ArrayLike) -> FloatArray:
    """The rigid motion ``T`` minimising ``Σ |T ⊕ p_i - q_i|²`` (2-D Kabsch / Umeyama, no scale).

    Args:
        estimate: ``(N, 2+)`` estimated positions.
        reference: ``(N, 2+)`` reference positions.

    Returns:
        ``T`` as ``(x, y, theta)``.
    """
    p = np.asarray(estimate, dtype=np.float64)[:, :2]
    q = np.asarray(reference, dtype=np.float64)[:, :2]
    mp, mq = p.mean(axis=0), q.mean(axis=0)
    a, b = p - mp, q - mq
    theta = np.arctan2(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]), np.sum(a * b))
    c, s = np.cos(theta), np.sin(theta)
    t = mq - np.array([c * mp[0] - s * mp[1], s * mp[0] + c * mp[1]])
    return np.array([t[0], t[1], theta], dtype=np.float64)


def absolute_trajectory_error(
    estimate: Trajectory,
    reference: Trajectory,
    *,
    align: bool = False,
    tolerance: float = 1e-3,
) -> AteResult:
    """Match estimated poses to reference poses by stamp and measure their distance.

    Args:
        estimate: The estimated trajectory.
        reference: The reference trajectory.
        align: First move the estimate by the best rigid motion onto the reference.
        tolerance: Largest stamp difference for a match, seconds.

    Raises:
        UserError: No estimated pose has a reference pose within ``tolerance``.
    """
    idx = reference.index_of(estimate.timestamps, tolerance)
    ok = idx >= 0
    if not ok.any():
        raise UserError(
            f"no estimated pose has a reference pose within {tolerance} s; are both"
            " trajectories stamped with the same clock?"
        )
    est = estimate.poses[ok]
    ref = reference.poses[idx[ok]]
    transform = None
    if align:
        transform = align_se2(est, ref)
        est = compose(transform, est)
    d = np.hypot(est[:, 0] - ref[:, 0], est[:, 1] - ref[:, 1])
    dh = np.degrees(wrap_angle(est[:, 2] - ref[:, 2]))
    return AteResult(
        poses_used=int(ok.sum()),
        rmse_m=float(np.sqrt(np.mean(d**2))),
        median_m=float(np.median(d)),
        max_m=float(d.max()),
        heading_rmse_deg=float(np.sqrt(np.mean(dh**2))),
        alignment=None
        if transform is None
        else (float(transform[0]), float(transform[1]), float(transform[2])),
    )
