"""HIMM grids: the original Histogramic In-Motion Mapping and the KIST unbounded variant.

**Original** [R] (Borenstein & Koren 1991, as in Murphy, *Introduction to AI Robotics* §11.5):
for every beam, the cell at the measured range gains ``increment`` (+3) and every cell between
the sensor and it loses ``decrement`` (−1); values are clamped to ``[0, max_value]`` (15) after
each change, and after each increment the growth-rate operator (GRO) replaces the hit cell by
``min(15, 1.0·g + 0.5·Σ neighbours)``, so a cell next to other occupied cells grows quickly.
Beams are applied one after the other, exactly as the sequential method.

**Modified** [S] (seed 001: "each grid value is not limited"): no clamping and no GRO [G], so the
value is ``CV = 3·n_hit − n_miss`` over the whole history. A cell free for most of the run and
occupied only in its last seconds stays free (its long free history is not forgotten), which
is what makes the map robust to people walking by.

**Decision** [G], both configurable: modified — occupied iff ``CV > occupied_above`` (0: a hit
ratio above 25 %); original — occupied iff ``CV >= occupied_at_least`` (8, over half of 15).
A cell no beam touched is unknown; a touched cell that is not occupied is free.

Beams that did not return (at or beyond the sensor's maximum range) clear cells up to
``free_range_limit`` metres and mark no hit.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.maps import _himm_kernels as kernels
from smartloc.maps.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from smartloc.se2 import Pose2D

__all__ = ["HimmGrid", "HimmOptions"]

FloatArray = npt.NDArray[np.float64]


class HimmOptions(BaseModel):
    """Options of a HIMM grid (defaults from ALGORITHMS II.4)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    method: Literal["original", "modified"] = Field(
        "modified", description="original (clamped, GRO) or modified (unbounded) [S]."
    )
    resolution: float = Field(0.05, gt=0, description="Cell size, metres.")
    increment: int = Field(3, ge=1, description="Added at the hit cell (count) [R].")
    decrement: int = Field(1, ge=1, description="Removed along the beam (count) [R].")
    max_value: int = Field(15, ge=1, description="original: upper clamp of a cell [R].")
    growth_rate_operator: bool = Field(True, description="original: apply the GRO [R].")
    gro_centre_weight: float = Field(1.0, ge=0, description="GRO weight of the cell [R].")
    gro_neighbour_weight: float = Field(0.5, ge=0, description="GRO weight of neighbours [R].")
    occupied_above: int = Field(0, description="modified: occupied iff CV > this [G].")
    occupied_at_least: int = Field(8, ge=1, description="original: occupied iff CV >= this [G].")
    hit_offset_cells: float = Field(
        0.5,
        ge=0,
        description="The hit cell is taken this many cells beyond the measured range, so a "
        "surface on a cell border lands in the obstacle cell and ray casting into the map is "
        "unbiased on average (cells) [G].",
    )
    free_range_limit: float = Field(
        20.0, gt=0, description="No-return beams clear cells up to this range, metres [G]."
    )
    growth_margin: float = Field(
        10.0, gt=0, description="Extra border added when the grid must grow, metres."
    )


class HimmGrid:
    """A growing HIMM accumulator; integrate scans, then read an occupancy grid.

    The accumulator is the one mutable object of map building; :meth:`to_occupancy_grid`
    returns an immutable :class:`OccupancyGrid` snapshot.

    Args:
        options: Method and constants.
        origin: World position of the lower-left corner of cell (0, 0) at the start, metres.
        size: Initial ``(width, height)``, metres; the grid grows as scans need.
    """

    def __init__(
        self,
        options: HimmOptions | None = None,
        *,
        origin: tuple[float, float] = (-10.0, -10.0),
        size: tuple[float, float] = (20.0, 20.0),
    ) -> None:
        self.options = options or HimmOptions()
        res = self.options.resolution
        w = max(1, int(np.ceil(size[0] / res)))
        h = max(1, int(np.ceil(size[1] / res)))
        self._origin = np.array(origin, dtype=np.float64)
        self._cv = np.zeros((h, w), dtype=np.int32)
        self._seen = np.zeros((h, w), dtype=bool)
        self.scans_integrated = 0

    @property
    def values(self) -> npt.NDArray[np.int32]:
        """A read-only view of the cell values (CV), rows along y from the bottom."""
        view = self._cv.view()
        view.setflags(write=False)
        return view

    @property
    def seen(self) -> npt.NDArray[np.bool_]:
        """A read-only view: True where some beam touched the cell."""
        view = self._seen.view()
        view.setflags(write=False)
        return view

    @property
    def origin(self) -> Pose2D:
        """World pose of the lower-left corner of cell (0, 0)."""
        return Pose2D(float(self._origin[0]), float(self._origin[1]), 0.0)

    def _grow_to(self, points: FloatArray) -> None:
        res = self.options.resolution
        h, w = self._cv.shape
        lo = self._origin
        hi = lo + np.array([w, h], dtype=np.float64) * res
        pmin, pmax = points.min(axis=0), points.max(axis=0)
        if np.all(pmin >= lo) and np.all(pmax < hi):
            return
        margin = self.options.growth_margin
        new_lo = np.where(pmin < lo, np.floor((pmin - margin - lo) / res) * res + lo, lo)
        new_hi = np.where(pmax >= hi, pmax + margin, hi)
        shift = np.round((lo - new_lo) / res).astype(int)
        new_w = int(np.ceil((new_hi[0] - new_lo[0]) / res))
        new_h = int(np.ceil((new_hi[1] - new_lo[1]) / res))
        cv = np.zeros((new_h, new_w), dtype=np.int32)
        seen = np.zeros((new_h, new_w), dtype=bool)
        cv[shift[1] : shift[1] + h, shift[0] : shift[0] + w] = self._cv
        seen[shift[1] : shift[1] + h, shift[0] : shift[0] + w] = self._seen
        self._cv, self._seen, self._origin = cv, seen, new_lo

    def integrate(
        self,
        sensor_pose: npt.ArrayLike,
        ranges: npt.ArrayLike,
        angles: npt.ArrayLike,
        max_range: float,
    ) -> None:
        """Add one scan taken from ``sensor_pose`` (the laser's world pose).

        Args:
            sensor_pose: ``(x, y, theta)`` of the laser in the world, metres and radians.
            ranges: ``(B,)`` measured ranges, metres; NaN or non-positive readings are ignored.
            angles: ``(B,)`` beam angles in the laser frame, radians.
            max_range: Readings at or above this are "no return", metres.
        """
        pose = np.asarray(sensor_pose, dtype=np.float64)
        r = np.asarray(ranges, dtype=np.float64)
        a = np.asarray(angles, dtype=np.float64)
        usable = np.isfinite(r) & (r > 0.0)
        r, a = r[usable], a[usable]
        hit = r < max_range
        extra = self.options.hit_offset_cells * self.options.resolution
        reach = np.where(hit, r + extra, np.minimum(max_range, self.options.free_range_limit))
        heading = pose[2] + a
        ends = pose[:2] + np.stack([reach * np.cos(heading), reach * np.sin(heading)], axis=-1)
        self._grow_to(np.vstack([ends, pose[None, :2]]))
        res = self.options.resolution
        origin_uv = (pose[:2] - self._origin) / res
        ends_uv = (ends - self._origin) / res
        o = self.options
        kernels.integrate_scan(
            self._cv,
            self._seen,
            origin_uv,
            ends_uv,
            hit,
            o.increment,
            o.decrement,
            o.method == "original",
            o.max_value,
            o.growth_rate_operator,
            o.gro_centre_weight,
            o.gro_neighbour_weight,
        )
        self.scans_integrated += 1

    def _decide(
        self, cv: npt.NDArray[np.int32], seen: npt.NDArray[np.bool_]
    ) -> npt.NDArray[np.bool_]:
        o = self.options
        if o.method == "modified":
            return np.asarray(seen & (cv > o.occupied_above))
        return np.asarray(seen & (cv >= o.occupied_at_least))

    def occupied_mask(self) -> npt.NDArray[np.bool_]:
        """``(H, W)`` True where the decision rule calls the cell occupied."""
        return self._decide(self._cv, self._seen)

    def window(self, centre: npt.ArrayLike, half_size: float) -> OccupancyGrid:
        """The occupied cells within ``half_size`` metres of ``centre``, as a small grid.

        Cells outside the accumulated extent are free; the window is the local reference map
        scan registration ray-casts into.
        """
        res = self.options.resolution
        c = np.asarray(centre, dtype=np.float64)[:2]
        n = int(np.ceil(half_size / res))
        col0 = int(np.floor((c[0] - self._origin[0]) / res)) - n
        row0 = int(np.floor((c[1] - self._origin[1]) / res)) - n
        occ = np.zeros((2 * n, 2 * n), dtype=bool)
        h, w = self._cv.shape
        r_lo, r_hi = max(row0, 0), min(row0 + 2 * n, h)
        c_lo, c_hi = max(col0, 0), min(col0 + 2 * n, w)
        if r_lo < r_hi and c_lo < c_hi:
            occ[r_lo - row0 : r_hi - row0, c_lo - col0 : c_hi - col0] = self._decide(
                self._cv[r_lo:r_hi, c_lo:c_hi], self._seen[r_lo:r_hi, c_lo:c_hi]
            )
        origin = (self._origin[0] + col0 * res, self._origin[1] + row0 * res, 0.0)
        return OccupancyGrid.from_masks(occ, res, origin)

    def to_occupancy_grid(self) -> OccupancyGrid:
        """A trinary snapshot: occupied (100), free (0) or unknown (−1) per the decision rule."""
        values = np.full(self._cv.shape, UNKNOWN, dtype=np.int8)
        values[self._seen] = FREE
        values[self.occupied_mask()] = OCCUPIED
        return OccupancyGrid(values=values, resolution=self.options.resolution, origin=self.origin)
