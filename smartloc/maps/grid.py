"""The occupancy grid: a numpy array of cells placed in the world by a resolution and an origin.

Conventions (ROS REP 103 and the ROS ``nav_msgs/OccupancyGrid`` message):

* Units are metres and radians. The grid frame is the frame of the ``origin`` pose: cell
  ``(row 0, column 0)`` has its lower-left corner at the origin, columns grow along the grid
  frame's x axis and rows along its y axis (so row 0 is the *bottom* row, unlike an image).
* A cell value is ``-1`` (unknown) or an occupancy probability in percent, ``0`` (certainly
  free) to ``100`` (certainly occupied), stored as ``int8``.
* A cell is *occupied* when its probability is at least ``occupied_thresh``, *free* when it is
  at most ``free_thresh`` and *unknown* otherwise (ROS map_server semantics).

The grid is immutable: its array is read-only and every "change" returns a new grid.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from smartloc.se2 import Pose2D

__all__ = [
    "FREE",
    "OCCUPIED",
    "UNKNOWN",
    "OccupancyGrid",
]

#: Cell value of a certainly free cell.
FREE = 0
#: Cell value of a certainly occupied cell.
OCCUPIED = 100
#: Cell value of a cell whose state is unknown.
UNKNOWN = -1

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


def _readonly(a: npt.NDArray[Any]) -> npt.NDArray[Any]:
    out = np.array(a, copy=True)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class OccupancyGrid:
    """A 2-D occupancy grid map.

    Attributes:
        values: ``(H, W)`` int8 cell values: ``-1`` unknown, else P(occupied) in percent
            (0..100). Row ``j`` covers grid-frame y in ``[j, j+1) * resolution``.
        resolution: Cell side length, metres per cell.
        origin: Pose of the lower-left corner of cell ``(0, 0)`` in the world (map) frame,
            metres and radians; a non-zero ``theta`` rotates the whole grid.
        occupied_thresh: Probability (0..1) at or above which a cell counts as occupied.
        free_thresh: Probability (0..1) at or below which a cell counts as free.
    """

    values: npt.NDArray[np.int8]
    resolution: float
    origin: Pose2D = field(default_factory=lambda: Pose2D(0.0, 0.0, 0.0))
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196

    def __post_init__(self) -> None:
        values = np.asarray(self.values)
        if values.ndim != 2 or values.shape[0] < 1 or values.shape[1] < 1:
            raise ValueError(f"grid values must be a non-empty 2-D array, got shape {values.shape}")
        if values.dtype != np.int8:
            if values.size and (values.min() < -1 or values.max() > 100):
                raise ValueError("grid values must be -1 (unknown) or 0..100 (percent occupied)")
            values = values.astype(np.int8)
        elif values.size and (values.min() < -1 or values.max() > 100):
            raise ValueError("grid values must be -1 (unknown) or 0..100 (percent occupied)")
        if not (np.isfinite(self.resolution) and self.resolution > 0.0):
            raise ValueError(f"resolution must be positive (metres), not {self.resolution}")
        if not 0.0 <= self.free_thresh < self.occupied_thresh <= 1.0:
            raise ValueError(
                "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1, got "
                f"free_thresh={self.free_thresh}, occupied_thresh={self.occupied_thresh}"
            )
        object.__setattr__(self, "values", _readonly(values))
        object.__setattr__(self, "resolution", float(self.resolution))
        object.__setattr__(self, "origin", Pose2D(*(float(v) for v in self.origin)))

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_masks(
        cls,
        occupied: npt.ArrayLike,
        resolution: float,
        origin: Pose2D | tuple[float, float, float] = (0.0, 0.0, 0.0),
        *,
        unknown: npt.ArrayLike | None = None,
    ) -> OccupancyGrid:
        """Build a trinary grid from boolean masks (rows along y, row 0 at the bottom).

        Args:
            occupied: ``(H, W)`` True where the cell is occupied.
            resolution: Metres per cell.
            origin: World pose of the lower-left corner of cell ``(0, 0)``.
            unknown: Optional ``(H, W)`` True where the cell is unknown (occupied wins).

        Returns:
            A grid holding ``OCCUPIED``, ``FREE`` and ``UNKNOWN`` cells.
        """
        occ = np.asarray(occupied, dtype=bool)
        values = np.full(occ.shape, FREE, dtype=np.int8)
        if unknown is not None:
            unk = np.asarray(unknown, dtype=bool)
            if unk.shape != occ.shape:
                raise ValueError(f"unknown mask shape {unk.shape} differs from {occ.shape}")
            values[unk] = UNKNOWN
        values[occ] = OCCUPIED
        return cls(values=values, resolution=resolution, origin=Pose2D(*origin))

    @classmethod
    def empty(
        cls,
        width_m: float,
        height_m: float,
        resolution: float,
        origin: Pose2D | tuple[float, float, float] = (0.0, 0.0, 0.0),
        *,
        fill: int = FREE,
    ) -> OccupancyGrid:
        """A grid covering ``width_m`` x ``height_m`` metres, every cell set to ``fill``."""
        w = int(np.ceil(width_m / resolution - 1e-9))
        h = int(np.ceil(height_m / resolution - 1e-9))
        return cls(
            values=np.full((h, w), fill, dtype=np.int8),
            resolution=resolution,
            origin=Pose2D(*origin),
        )

    def with_values(self, values: npt.ArrayLike) -> OccupancyGrid:
        """A copy of this grid (same geometry and thresholds) holding other cell values."""
        v = np.asarray(values)
        if v.shape != self.shape:
            raise ValueError(f"values shape {v.shape} differs from the grid shape {self.shape}")
        return OccupancyGrid(
            values=v,
            resolution=self.resolution,
            origin=self.origin,
            occupied_thresh=self.occupied_thresh,
            free_thresh=self.free_thresh,
        )

    # ------------------------------------------------------------------ geometry
    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)`` in cells."""
        h, w = self.values.shape
        return int(h), int(w)

    @property
    def height(self) -> int:
        """Number of rows (cells along the grid's y axis)."""
        return self.shape[0]

    @property
    def width(self) -> int:
        """Number of columns (cells along the grid's x axis)."""
        return self.shape[1]

    @property
    def size_m(self) -> tuple[float, float]:
        """``(width, height)`` of the grid in metres."""
        return self.width * self.resolution, self.height * self.resolution

    def world_to_grid(self, xy: npt.ArrayLike) -> FloatArray:
        """Continuous grid coordinates (in cells) of world points.

        Args:
            xy: ``(..., 2)`` world points, metres.

        Returns:
            ``(..., 2)`` ``(u, v)`` with ``u`` along columns and ``v`` along rows, in cells;
            cell ``(row j, column i)`` spans ``i <= u < i+1``, ``j <= v < j+1``.
        """
        p = np.asarray(xy, dtype=np.float64)
        ox, oy, oth = self.origin
        dx = p[..., 0] - ox
        dy = p[..., 1] - oy
        c, s = np.cos(oth), np.sin(oth)
        u = (c * dx + s * dy) / self.resolution
        v = (-s * dx + c * dy) / self.resolution
        return np.stack([u, v], axis=-1)

    def grid_to_world(self, uv: npt.ArrayLike) -> FloatArray:
        """World points (metres) of continuous grid coordinates ``(u, v)`` in cells."""
        q = np.asarray(uv, dtype=np.float64) * self.resolution
        ox, oy, oth = self.origin
        c, s = np.cos(oth), np.sin(oth)
        x = ox + c * q[..., 0] - s * q[..., 1]
        y = oy + s * q[..., 0] + c * q[..., 1]
        return np.stack([x, y], axis=-1)

    def world_to_cell(self, xy: npt.ArrayLike) -> IntArray:
        """Integer cell indices ``(row, col)`` of world points (may lie outside the grid)."""
        uv = np.floor(self.world_to_grid(xy)).astype(np.int64)
        return np.stack([uv[..., 1], uv[..., 0]], axis=-1)

    def cell_to_world(self, rc: npt.ArrayLike) -> FloatArray:
        """World coordinates (metres) of the centres of cells ``(row, col)``."""
        a = np.asarray(rc, dtype=np.float64)
        uv = np.stack([a[..., 1] + 0.5, a[..., 0] + 0.5], axis=-1)
        return self.grid_to_world(uv)

    def contains_cell(self, rc: npt.ArrayLike) -> BoolArray:
        """True where the cell indices ``(row, col)`` lie inside the grid."""
        a = np.asarray(rc)
        rows_ok = (a[..., 0] >= 0) & (a[..., 0] < self.height)
        return np.asarray(rows_ok & (a[..., 1] >= 0) & (a[..., 1] < self.width))

    def world_poses_to_grid(self, poses: npt.ArrayLike) -> FloatArray:
        """Poses ``(x, y, theta)`` in the world expressed in grid cells and grid-frame heading.

        Args:
            poses: ``(..., 3)`` world poses, metres and radians.

        Returns:
            ``(..., 3)`` ``(u, v, heading)``: cell coordinates and heading relative to the
            grid's x axis.
        """
        p = np.asarray(poses, dtype=np.float64)
        uv = self.world_to_grid(p[..., :2])
        return np.concatenate([uv, (p[..., 2] - self.origin.theta)[..., None]], axis=-1)

    # ------------------------------------------------------------------ cell states
    @property
    def occupied(self) -> BoolArray:
        """``(H, W)`` True where the cell counts as occupied."""
        return np.asarray(self.values >= self.occupied_thresh * 100.0)

    @property
    def free(self) -> BoolArray:
        """``(H, W)`` True where the cell counts as free."""
        return np.asarray((self.values >= 0) & (self.values <= self.free_thresh * 100.0))

    @property
    def unknown(self) -> BoolArray:
        """``(H, W)`` True where the cell is neither free nor occupied."""
        return np.asarray(~(self.occupied | self.free))

    def blocked(self, *, unknown_is_occupied: bool = True) -> BoolArray:
        """``(H, W)`` cells that stop a laser beam.

        Args:
            unknown_is_occupied: Whether unknown cells stop beams too (the safe default for
                localization: a particle outside the known map sees a wall).
        """
        if unknown_is_occupied:
            return np.asarray(~self.free)
        return self.occupied

    def probability(self) -> FloatArray:
        """``(H, W)`` P(occupied) in 0..1, NaN for unknown cells."""
        p = self.values.astype(np.float64) / 100.0
        p[self.values < 0] = np.nan
        return p

    def counts(self) -> dict[str, int]:
        """Number of free, occupied and unknown cells."""
        return {
            "free": int(self.free.sum()),
            "occupied": int(self.occupied.sum()),
            "unknown": int(self.unknown.sum()),
        }

    def describe(self) -> dict[str, Any]:
        """A JSON-ready summary: size, resolution, origin, thresholds and cell counts."""
        w_m, h_m = self.size_m
        return {
            "width_cells": self.width,
            "height_cells": self.height,
            "resolution_m": self.resolution,
            "width_m": w_m,
            "height_m": h_m,
            "origin": {"x": self.origin.x, "y": self.origin.y, "theta": self.origin.theta},
            "occupied_thresh": self.occupied_thresh,
            "free_thresh": self.free_thresh,
            "cells": self.counts(),
        }
