"""An occupancy grid from laser scans taken at known poses (e.g. a SLAM trajectory).

Counting model ("reflection map", Thrun, Burgard & Fox, *Probabilistic Robotics* §9.2 and
Hähnel et al.) [R]: every returned beam adds a *hit* to the cell of its endpoint (taken
``hit_offset_cells`` beyond the measured range [G], because a ray cast into the grid stops at
the border of the first occupied cell) and a *miss* to every cell it crosses before that (exact
grid traversal from the sensor); a cell's occupancy is ``hits / (hits + misses)``. Cells
observed fewer than ``min_observations`` times are unknown. Beams with no return (at or above
the sensor's maximum range) or longer than ``max_usable_range`` are skipped; with
``free_on_no_return`` they instead mark free space up to ``max_usable_range`` [G]. The grid
is stored in percent and classified with ``occupied_thresh`` and ``free_thresh`` (defaults
[G], chosen for this model: a wall cell is crossed by grazing beams about as often as it is
hit).

The grid covers every sensor position and every returned endpoint plus ``margin`` metres,
axis-aligned in the map frame; free space cleared by no-return beams is kept inside it only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from numba import njit
from pydantic import BaseModel, ConfigDict, Field, model_validator

from smartloc.io.records import LaserScan
from smartloc.maps.grid import UNKNOWN, OccupancyGrid
from smartloc.se2 import Pose2D, compose

__all__ = [
    "ScanCounts",
    "ScanMapOptions",
    "align_to_first",
    "endpoint_agreement",
    "grid_from_scans",
    "scan_counts",
]

F64 = npt.NDArray[np.float64]
I32 = npt.NDArray[np.int32]


class ScanMapOptions(BaseModel):
    """How scans at known poses become a grid."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    resolution: float = Field(0.05, gt=0, description="Cell size, metres.")
    max_usable_range: float = Field(
        30.0, gt=0, description="Returns longer than this are not used, metres [G]."
    )
    free_on_no_return: bool = Field(
        False, description="Beams without a return mark free space up to max_usable_range [G]."
    )
    min_observations: int = Field(
        1, ge=1, description="Hits + misses a cell needs to be known [G]."
    )
    occupied_thresh: float = Field(
        0.25, gt=0, le=1, description="Hit ratio at or above which a cell is occupied [G]."
    )
    free_thresh: float = Field(
        0.1, ge=0, lt=1, description="Hit ratio at or below which a cell is free [G]."
    )
    margin: float = Field(1.0, ge=0, description="Border around the data, metres.")
    hit_offset_cells: float = Field(
        0.5,
        ge=0,
        description="The hit is counted this many cells beyond the measured range, so a surface "
        "on a cell border lands in the obstacle cell and ray casting into the map is unbiased "
        "on average, as the HIMM builder does (cells) [G].",
    )

    @model_validator(mode="after")
    def _ordered(self) -> ScanMapOptions:
        if self.free_thresh >= self.occupied_thresh:
            raise ValueError("free_thresh must be below occupied_thresh")
        return self


@dataclass(frozen=True, eq=False)
class ScanCounts:
    """Hit and miss counts of every cell, and the grid geometry they live on.

    Attributes:
        hits: ``(H, W)`` beams that ended in the cell.
        misses: ``(H, W)`` beams that crossed the cell before ending.
        resolution: Metres per cell.
        origin_xy: World position of the lower-left corner of cell ``(0, 0)``, metres.
        beams_used: Beams counted (returns and, if asked, no-returns).
        beams_skipped: Beams skipped (no return, too long, not finite).
    """

    hits: I32
    misses: I32
    resolution: float
    origin_xy: tuple[float, float]
    beams_used: int
    beams_skipped: int

    def to_grid(self, options: ScanMapOptions) -> OccupancyGrid:
        """Occupancy ``hits / (hits + misses)`` in percent; unknown below min_observations."""
        total = self.hits + self.misses
        with np.errstate(invalid="ignore", divide="ignore"):
            p = np.where(total > 0, self.hits / np.maximum(total, 1), 0.0)
        values = np.rint(100.0 * p).astype(np.int8)
        values[total < options.min_observations] = UNKNOWN
        return OccupancyGrid(
            values=values,
            resolution=self.resolution,
            origin=Pose2D(self.origin_xy[0], self.origin_xy[1], 0.0),
            occupied_thresh=options.occupied_thresh,
            free_thresh=options.free_thresh,
        )


@njit(cache=True, nogil=True)
def _accumulate(
    hits: I32,
    misses: I32,
    start: F64,
    end: F64,
    is_hit: npt.NDArray[np.bool_],
) -> None:
    """Traverse each beam's cells exactly; misses before the end cell, a hit in it."""
    h, w = hits.shape
    for k in range(start.shape[0]):
        u0 = start[k, 0]
        v0 = start[k, 1]
        u1 = end[k, 0]
        v1 = end[k, 1]
        ix = math.floor(u0)
        iy = math.floor(v0)
        ex = math.floor(u1)
        ey = math.floor(v1)
        du = u1 - u0
        dv = v1 - v0
        length = math.sqrt(du * du + dv * dv)
        if length > 0.0:
            dx = du / length
            dy = dv / length
        else:
            dx = 1.0
            dy = 0.0
        sx = 1 if dx > 0.0 else -1
        sy = 1 if dy > 0.0 else -1
        tdx = abs(1.0 / dx) if dx != 0.0 else 1e300
        tdy = abs(1.0 / dy) if dy != 0.0 else 1e300
        if dx > 0.0:
            tmx = (ix + 1 - u0) / dx
        elif dx < 0.0:
            tmx = (ix - u0) / dx
        else:
            tmx = 1e300
        if dy > 0.0:
            tmy = (iy + 1 - v0) / dy
        elif dy < 0.0:
            tmy = (iy - v0) / dy
        else:
            tmy = 1e300
        # At most |ex - ix| + |ey - iy| steps reach the end cell.
        steps = abs(ex - ix) + abs(ey - iy)
        for _ in range(steps):
            if 0 <= ix < w and 0 <= iy < h:
                misses[iy, ix] += 1
            if tmx < tmy:
                ix += sx
                tmx += tdx
            else:
                iy += sy
                tmy += tdy
        if 0 <= ex < w and 0 <= ey < h:
            if is_hit[k]:
                hits[ey, ex] += 1
            else:
                misses[ey, ex] += 1


def _beams(
    scans: Sequence[LaserScan], poses: F64, options: ScanMapOptions
) -> tuple[F64, F64, npt.NDArray[np.bool_], int]:
    """Sensor positions, beam end points (world) and whether each is a hit."""
    starts: list[F64] = []
    ends: list[F64] = []
    hit_flags: list[npt.NDArray[np.bool_]] = []
    skipped = 0
    for scan, pose in zip(scans, poses, strict=True):
        sensor = compose(pose, np.asarray(scan.laser_offset, dtype=np.float64))
        r = np.asarray(scan.ranges, dtype=np.float64)
        finite = np.isfinite(r) & (r > 0.0)
        returned = finite & (r < scan.max_range) & (r <= options.max_usable_range)
        use = returned.copy()
        length = np.where(returned, r + options.hit_offset_cells * options.resolution, 0.0)
        if options.free_on_no_return:
            no_return = finite & (r >= scan.max_range)
            use |= no_return
            length = np.where(no_return, options.max_usable_range, length)
        skipped += int((~use).sum())
        a = sensor[2] + scan.angles[use]
        d = length[use]
        ends.append(np.column_stack([sensor[0] + d * np.cos(a), sensor[1] + d * np.sin(a)]))
        starts.append(np.broadcast_to(sensor[:2], (len(d), 2)))
        hit_flags.append(returned[use])
    if not ends:
        empty = np.zeros((0, 2))
        return empty, empty, np.zeros(0, dtype=bool), skipped
    return np.concatenate(starts), np.concatenate(ends), np.concatenate(hit_flags), skipped


def scan_counts(
    scans: Sequence[LaserScan], poses: npt.ArrayLike, options: ScanMapOptions | None = None
) -> ScanCounts:
    """Count hits and misses of scans taken at known robot poses.

    Args:
        scans: The scans (their ``laser_offset`` places the sensor on the robot).
        poses: ``(len(scans), 3)`` robot poses in the map frame, metres and radians.
        options: Resolution, range limits, margin; defaults when omitted.

    Returns:
        The counts on a grid covering the data.

    Raises:
        ValueError: The numbers of scans and poses differ, or no beam can be used.
    """
    o = options or ScanMapOptions()
    p = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    if len(p) != len(scans):
        raise ValueError(f"{len(scans)} scans but {len(p)} poses")
    starts, ends, is_hit, skipped = _beams(scans, p, o)
    if len(ends) == 0:
        raise ValueError("no usable beam: every reading is a no-return or beyond the range limit")
    pts = np.concatenate([p[:, :2], ends[is_hit]]) if is_hit.any() else p[:, :2]
    lo = pts.min(axis=0) - o.margin
    hi = pts.max(axis=0) + o.margin
    res = o.resolution
    lo = np.floor(lo / res) * res
    w = math.ceil((hi[0] - lo[0]) / res)
    h = math.ceil((hi[1] - lo[1]) / res)
    hits = np.zeros((h, w), dtype=np.int32)
    misses = np.zeros((h, w), dtype=np.int32)
    _accumulate(
        hits,
        misses,
        np.ascontiguousarray((starts - lo) / res),
        np.ascontiguousarray((ends - lo) / res),
        np.ascontiguousarray(is_hit),
    )
    return ScanCounts(
        hits=hits,
        misses=misses,
        resolution=res,
        origin_xy=(float(lo[0]), float(lo[1])),
        beams_used=len(ends),
        beams_skipped=skipped,
    )


def grid_from_scans(
    scans: Sequence[LaserScan], poses: npt.ArrayLike, options: ScanMapOptions | None = None
) -> OccupancyGrid:
    """Build an occupancy grid from scans at known poses (see the module docstring).

    Example:
        >>> import numpy as np
        >>> from smartloc.io.records import LaserScan
        >>> scan = LaserScan(timestamp=0.0, ranges=np.array([2.0]), angle_min=0.0,
        ...                  angle_increment=0.0, max_range=10.0)
        >>> g = grid_from_scans([scan], [[0.0, 0.0, 0.0]], ScanMapOptions(resolution=0.5))
        >>> g.occupied.sum(), g.free.sum()
        (np.int64(1), np.int64(4))
    """
    o = options or ScanMapOptions()
    return scan_counts(scans, poses, o).to_grid(o)


def align_to_first(poses: npt.ArrayLike, reference: npt.ArrayLike) -> F64:
    """Move a trajectory rigidly so its first pose equals the reference's first pose.

    Used to replay raw odometry (in its own odom frame) in the map frame of a reference map.

    Args:
        poses: ``(N, 3)`` poses in their own frame.
        reference: ``(M, 3)`` poses in the map frame (only the first is used).
    """
    from smartloc.se2 import inverse

    p = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    r0 = np.asarray(reference, dtype=np.float64).reshape(-1, 3)[0]
    return np.asarray(compose(compose(r0, inverse(p[0])), p), dtype=np.float64)


def endpoint_agreement(
    grid: OccupancyGrid,
    scans: Sequence[LaserScan],
    poses: npt.ArrayLike,
    *,
    within: float = 0.1,
) -> F64:
    """For each scan, the fraction of its returns that end within ``within`` m of an obstacle.

    A scan replayed at the right pose agrees with its map (most endpoints lie on walls); a
    drifting pose makes the fraction fall. Distances come from the likelihood field's
    distance transform of the grid's occupied cells.

    Args:
        grid: The map.
        scans: The scans.
        poses: ``(len(scans), 3)`` robot poses in the map frame.
        within: Distance to the nearest occupied cell centre that counts as agreeing, metres.

    Returns:
        ``(len(scans),)`` fractions in [0, 1] (NaN for a scan without any return).
    """
    from smartloc.maps.likelihood import LikelihoodFieldOptions, likelihood_field

    field = likelihood_field(grid, LikelihoodFieldOptions(max_distance=max(2.0, 2 * within)))
    p = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    if len(p) != len(scans):
        raise ValueError(f"{len(scans)} scans but {len(p)} poses")
    out = np.full(len(scans), np.nan)
    for k, (scan, pose) in enumerate(zip(scans, p, strict=True)):
        sensor = compose(pose, np.asarray(scan.laser_offset, dtype=np.float64))
        v = scan.valid
        if not v.any():
            continue
        a = sensor[2] + scan.angles[v]
        r = scan.ranges[v]
        ends = np.column_stack([sensor[0] + r * np.cos(a), sensor[1] + r * np.sin(a)])
        out[k] = float(np.mean(field.distance_at(ends) <= within))
    return out
