"""The current LEM (CLEM) from range readings accumulated over a short window (ALGORITHMS.md I.2).

Readings taken over the window (sonar ring, optionally laser) are turned into points with the
odometry pose of each reading and expressed in the frame of the *last* pose, so the CLEM is in
the robot's current frame. The points are put in scan order (bearing round the robot), corners
are found with the sliding EVR (:mod:`smartloc_lem.corners`), and the CLEM is drawn like a TLEM:
each corner as its maximum error circle (``c·√a`` of its measurements' scatter), each other
point as the circle of a single measurement at its range, and consecutive points closer than
``max_gap_m`` joined by capsules (the line features) [G], exactly as the ``visible`` TLEMs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.se2 import between, transform_points
from smartloc_lem.corners import CornerOptions, detect_corners, ellipse_axes
from smartloc_lem.lemset import LemOptions, scan_features
from smartloc_lem.template import Features

__all__ = ["ClemOptions", "accumulate", "build_clem"]

FloatArray = npt.NDArray[np.float64]


class ClemOptions(BaseModel):
    """How the current LEM is built [G]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    corners: CornerOptions = Field(default_factory=CornerOptions)


def accumulate(
    readings: Sequence[tuple[npt.ArrayLike, npt.ArrayLike]],
    beam_angles: npt.ArrayLike,
    max_range: float,
) -> tuple[FloatArray, FloatArray]:
    """Points of several readings in the frame of the last reading's pose.

    Args:
        readings: ``(ranges (B,), odometry pose (3,))`` per reading, oldest first.
        beam_angles: ``(B,)`` beam directions in the robot frame, radians.
        max_range: Readings at or beyond this are no return and dropped, metres.

    Returns:
        ``(points (P, 2), ranges (P,))`` in the current robot frame.
    """
    if not readings:
        return np.zeros((0, 2)), np.zeros(0)
    ang = np.asarray(beam_angles, dtype=np.float64)
    last = np.asarray(readings[-1][1], dtype=np.float64)
    pts: list[FloatArray] = []
    rng: list[FloatArray] = []
    for ranges, pose in readings:
        r = np.asarray(ranges, dtype=np.float64)
        ok = np.isfinite(r) & (r < max_range) & (r > 0)
        local = np.column_stack([r[ok] * np.cos(ang[ok]), r[ok] * np.sin(ang[ok])])
        rel = between(last, np.asarray(pose, dtype=np.float64))
        pts.append(transform_points(rel, local))
        rng.append(r[ok])
    return np.vstack(pts), np.concatenate(rng)


def build_clem(
    points: npt.ArrayLike, ranges: npt.ArrayLike, lem: LemOptions, options: ClemOptions
) -> Features:
    """Draw the current LEM from points in the robot frame.

    Args:
        points: ``(P, 2)`` points, metres, robot frame.
        ranges: ``(P,)`` the range each point was measured at (sets its circle), metres.
        lem: Circle model shared with the TLEMs.
        options: Corner detection and line joining.

    Returns:
        The CLEM geometry (empty for no points).
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    r = np.asarray(ranges, dtype=np.float64).reshape(-1)
    if len(p) == 0:
        return Features(np.zeros((0, 3)), np.zeros((0, 6)))
    order = np.argsort(np.arctan2(p[:, 1], p[:, 0]), kind="stable")
    p, r = p[order], r[order]
    corners = detect_corners(p, options.corners)
    cdiscs = np.array(
        [
            [
                c.mean[0],
                c.mean[1],
                max(lem.circle_scale * float(np.sqrt(ellipse_axes(c.cov)[0])), lem.min_radius_m),
            ]
            for c in corners
        ]
    ).reshape(-1, 3)
    discs, caps = scan_features(p, r, lem)
    return Features(np.vstack([discs, cdiscs]), caps)
