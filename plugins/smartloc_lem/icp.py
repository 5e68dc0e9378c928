"""The paper's comparison: point-to-point ICP of the current scan against each reference scan.

Seed 000 compares LEM with ICP scan matching. Here every subdivision has a reference scan (a
noise-free 360° scan from its centroid, built with the LEM set). The current points (robot
frame) are registered to each reference by point-to-point ICP: nearest neighbours with
:class:`scipy.spatial.cKDTree`, pairs farther than ``max_pair_m`` rejected, a closed-form 2-D
Kabsch step, stopping once no start moves more than ``tolerance``. It starts at the
subdivision's centroid with ``headings`` evenly spaced initial headings [G]. A subdivision
scores the best inlier fraction (points within ``inlier_m`` of the reference after
convergence) over its starts; ties go to the smaller RMS [G]. All starts of a subdivision are
iterated together in one vectorised loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field
from scipy.spatial import cKDTree

from smartloc_lem.lemset import LemSet

__all__ = ["IcpOptions", "IcpResult", "icp_localize", "icp_register"]

FloatArray = npt.NDArray[np.float64]


class IcpOptions(BaseModel):
    """ICP baseline [G]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    iterations: int = Field(20, ge=1, description="ICP iterations per start.")
    headings: int = Field(8, ge=1, description="Initial headings per subdivision.")
    max_pair_m: float = Field(1.0, gt=0, description="Reject pairs farther than this, metres.")
    inlier_m: float = Field(0.2, gt=0, description="A point within this is an inlier, metres.")
    tolerance: float = Field(
        1e-4, gt=0, description="Stop when no start moves more than this (m or rad)."
    )


@dataclass(frozen=True)
class IcpResult:
    """ICP against every subdivision.

    Attributes:
        score: ``(m,)`` best inlier fraction per subdivision.
        rms: ``(m,)`` RMS distance of the inliers at the best start, metres.
        pose: ``(m, 3)`` registered robot pose per subdivision.
    """

    score: FloatArray
    rms: FloatArray
    pose: FloatArray

    @property
    def best(self) -> int:
        """The subdivision ICP picks (highest score, then lowest RMS)."""
        order = np.lexsort((self.rms, -self.score))
        return int(order[0])


def icp_register(
    points: npt.ArrayLike, tree: cKDTree, starts: npt.ArrayLike, options: IcpOptions
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Register points to a reference from several starts at once.

    Args:
        points: ``(P, 2)`` current points, robot frame.
        tree: KD-tree of the reference points (world frame).
        starts: ``(H, 3)`` initial robot poses.
        options: Iterations and thresholds.

    Returns:
        ``(poses (H, 3), inlier fraction (H,), inlier RMS (H,))``.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    pose = np.array(starts, dtype=np.float64).reshape(-1, 3)
    h = len(pose)
    if len(p) == 0:
        return pose, np.zeros(h), np.full(h, np.inf)
    ref = np.asarray(tree.data)
    for _ in range(options.iterations):
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        world = np.stack(
            [
                pose[:, None, 0] + c[:, None] * p[None, :, 0] - s[:, None] * p[None, :, 1],
                pose[:, None, 1] + s[:, None] * p[None, :, 0] + c[:, None] * p[None, :, 1],
            ],
            axis=-1,
        )  # (H, P, 2)
        dist, idx = tree.query(world.reshape(-1, 2))
        dist = dist.reshape(h, -1)
        w = (dist <= options.max_pair_m).astype(np.float64)
        q = ref[idx].reshape(h, -1, 2)
        n = np.maximum(w.sum(axis=1), 1.0)
        mp = (w[..., None] * world).sum(axis=1) / n[:, None]
        mq = (w[..., None] * q).sum(axis=1) / n[:, None]
        a = world - mp[:, None, :]
        b = q - mq[:, None, :]
        sxx = (w * (a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1])).sum(axis=1)
        sxy = (w * (a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0])).sum(axis=1)
        dth = np.arctan2(sxy, sxx)
        cd, sd = np.cos(dth), np.sin(dth)
        # new world point = R(dth)(x - mp) + mq, applied to the robot position
        px = pose[:, 0] - mp[:, 0]
        py = pose[:, 1] - mp[:, 1]
        new = np.column_stack(
            [cd * px - sd * py + mq[:, 0], sd * px + cd * py + mq[:, 1], pose[:, 2] + dth]
        )
        moved = float(np.abs(new - pose).max())
        pose = new
        if moved < options.tolerance:
            break
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    world = np.stack(
        [
            pose[:, None, 0] + c[:, None] * p[None, :, 0] - s[:, None] * p[None, :, 1],
            pose[:, None, 1] + s[:, None] * p[None, :, 0] + c[:, None] * p[None, :, 1],
        ],
        axis=-1,
    )
    dist, _ = tree.query(world.reshape(-1, 2))
    dist = dist.reshape(h, -1)
    inl = dist <= options.inlier_m
    frac = inl.mean(axis=1)
    with np.errstate(invalid="ignore"):
        rms = np.sqrt(np.where(inl, dist**2, 0.0).sum(axis=1) / np.maximum(inl.sum(axis=1), 1))
    pose[:, 2] = (pose[:, 2] + np.pi) % (2 * np.pi) - np.pi
    return pose, frac, np.where(inl.any(axis=1), rms, np.inf)


def icp_localize(
    lemset: LemSet,
    points: npt.ArrayLike,
    options: IcpOptions | None = None,
    trees: list[cKDTree] | None = None,
) -> IcpResult:
    """Score the current points against every subdivision's reference scan.

    Args:
        lemset: Holds the reference scans and centroids.
        points: ``(P, 2)`` current points, robot frame.
        options: ICP settings.
        trees: Prebuilt KD-trees of the reference scans (built here when absent).

    Returns:
        Scores, RMS and registered poses per subdivision.
    """
    options = options or IcpOptions()
    trees = trees or [cKDTree(s) for s in lemset.reference_scans]
    m = len(lemset)
    score = np.zeros(m)
    rms = np.full(m, np.inf)
    poses = np.zeros((m, 3))
    heads = 2 * np.pi * np.arange(options.headings) / options.headings
    for j in range(m):
        if len(lemset.reference_scans[j]) == 0:
            continue
        cx, cy = lemset.centroids[j]
        starts = np.column_stack([np.full_like(heads, cx), np.full_like(heads, cy), heads])
        pose, frac, err = icp_register(points, trees[j], starts, options)
        best = int(np.lexsort((err, -frac))[0])
        score[j], rms[j], poses[j] = frac[best], err[best], pose[best]
    return IcpResult(score, rms, poses)
