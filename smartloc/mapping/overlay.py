"""How well a built map overlays a given map: SE(2) alignment and the near-wall fraction.

A map built from a log lives in the log's odometry frame; a given map (such as CMU's
``wean.dat``) has its own. :func:`overlay_maps` finds the rigid transform that lays the built
map's occupied cells onto the given map's walls, then reports the fraction of the built map's
occupied cells whose centre lies within ``tolerance`` of the centre of a given wall cell.

The alignment [G] is a global search that needs no initial guess, in three stages:

1. coarse: for every heading in ``coarse_step_deg`` steps over the full turn, the built cells
   (turned) are rasterised at ``coarse_resolution`` and cross-correlated (FFT) with the given
   walls blurred by one coarse cell; the best heading and shift win;
2. fine: the same at the given map's own resolution over headings within one coarse step of
   the winner, in ``fine_step_deg`` steps;
3. refinement: a sub-cell hill climb of the mean ``exp(-d²/2σ²)`` (``d`` the bilinear distance to
   the nearest given wall, ``σ = tolerance``) over shift and heading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage, signal
from scipy.spatial import cKDTree

from smartloc.maps.grid import OccupancyGrid
from smartloc.se2 import Pose2D

__all__ = ["OverlayOptions", "OverlayResult", "overlay_maps", "placed_cells", "render_overlay"]

FloatArray = npt.NDArray[np.float64]


class OverlayOptions(BaseModel):
    """Constants of the overlay metric and its alignment search."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    tolerance: float = Field(
        0.10, gt=0, description="A built cell counts as on a wall within this, metres [S]."
    )
    coarse_resolution: float = Field(
        0.2, gt=0, description="Raster cell of the coarse heading sweep, metres [G]."
    )
    coarse_step_deg: float = Field(2.0, gt=0, description="Coarse heading step, degrees [G].")
    fine_step_deg: float = Field(0.25, gt=0, description="Fine heading step, degrees [G].")
    max_points: int = Field(
        6000, ge=10, description="Built cells used by the search (evenly subsampled) [G]."
    )


@dataclass(frozen=True)
class OverlayResult:
    """The alignment and the metric.

    Attributes:
        transform: The pose of the built map's frame in the given map's frame
            (``given_xy = transform ⊕ built_xy``).
        fraction_within: Fraction of the built map's occupied cells within ``tolerance`` of a
            given wall cell (centre to centre).
        tolerance: The tolerance used, metres.
        built_cells: Occupied cells of the built map.
        median_distance: Median distance of a built occupied cell to the nearest given wall
            cell, metres.
    """

    transform: Pose2D
    fraction_within: float
    tolerance: float
    built_cells: int
    median_distance: float

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "transform": {
                "x": self.transform.x,
                "y": self.transform.y,
                "theta_deg": math.degrees(self.transform.theta),
            },
            "fraction_within": self.fraction_within,
            "tolerance_m": self.tolerance,
            "built_cells": self.built_cells,
            "median_distance_m": self.median_distance,
        }


def _rotate(points: FloatArray, theta: float) -> FloatArray:
    c, s = math.cos(theta), math.sin(theta)
    return np.stack([c * points[:, 0] - s * points[:, 1], s * points[:, 0] + c * points[:, 1]], -1)


def _raster(points: FloatArray, lo: FloatArray, res: float, shape: tuple[int, int]) -> FloatArray:
    """Counts of points per cell of a grid with lower-left corner ``lo`` (rows are y)."""
    ij = np.floor((points - lo) / res).astype(np.int64)
    ok = (ij[:, 0] >= 0) & (ij[:, 1] >= 0) & (ij[:, 0] < shape[1]) & (ij[:, 1] < shape[0])
    image = np.zeros(shape, dtype=np.float64)
    np.add.at(image, (ij[ok, 1], ij[ok, 0]), 1.0)
    return image


def _sweep(
    points: FloatArray,
    walls_xy: FloatArray,
    origin: FloatArray,
    extent: FloatArray,
    res: float,
    headings: FloatArray,
) -> tuple[float, FloatArray, float]:
    """Best heading and shift of ``points`` onto the walls by FFT cross-correlation.

    Returns ``(heading, shift, score)`` with ``given = rotate(points, heading) + shift``.
    """
    shape = (math.ceil(float(extent[1]) / res) + 1, math.ceil(float(extent[0]) / res) + 1)
    score_map = ndimage.gaussian_filter(
        np.minimum(_raster(walls_xy, origin, res, shape), 1.0), sigma=1.0
    )
    best: tuple[float, FloatArray, float] = (0.0, np.zeros(2), -math.inf)
    for theta in headings:
        turned = _rotate(points, float(theta))
        lo = turned.min(axis=0)
        size = np.ceil((turned.max(axis=0) - lo) / res).astype(np.int64) + 1
        kernel = _raster(turned, lo, res, (int(size[1]), int(size[0])))
        corr = signal.fftconvolve(score_map, kernel[::-1, ::-1], mode="full")
        r, c = np.unravel_index(int(np.argmax(corr)), corr.shape)
        value = float(corr[r, c])
        if value > best[2]:
            # full mode: output (r, c) puts the kernel's cell (0, 0) on the score cell
            # (r - kh + 1, c - kw + 1)
            row0 = r - kernel.shape[0] + 1
            col0 = c - kernel.shape[1] + 1
            shift = origin + np.array([col0, row0], dtype=np.float64) * res - lo
            best = (float(theta), shift, value)
    return best


def _refine(
    points: FloatArray,
    distance: FloatArray,
    given: OccupancyGrid,
    theta: float,
    shift: FloatArray,
    sigma: float,
) -> tuple[float, FloatArray]:
    """Sub-cell hill climb of the mean Gaussian of the wall distance over (shift, heading)."""

    def score(th: float, t: FloatArray) -> float:
        uv = given.world_to_grid(_rotate(points, th) + t) - 0.5
        d = ndimage.map_coordinates(distance, [uv[:, 1], uv[:, 0]], order=1, cval=10.0)
        return float(np.mean(np.exp(-0.5 * (d / sigma) ** 2)))

    steps = np.array([given.resolution / 2, given.resolution / 2, math.radians(0.25)])
    best = score(theta, shift)
    for _ in range(200):
        moved = False
        for axis in range(3):
            for sign in (-1.0, 1.0):
                t = shift.copy()
                th = theta
                if axis < 2:
                    t[axis] += sign * steps[axis]
                else:
                    th += sign * steps[2]
                value = score(th, t)
                if value > best:
                    best, theta, shift, moved = value, th, t, True
        if not moved:
            steps = steps / 2
            if steps[0] < 0.002:
                break
    return theta, shift


def placed_cells(built: OccupancyGrid, transform: Pose2D) -> FloatArray:
    """Centres of the built map's occupied cells in the given map's frame, ``(K, 2)``."""
    points = built.cell_to_world(np.argwhere(built.occupied))
    placed = _rotate(points, transform.theta) + np.array([transform.x, transform.y])
    return np.asarray(placed, dtype=np.float64)


def render_overlay(
    built: OccupancyGrid,
    given: OccupancyGrid,
    result: OverlayResult,
    *,
    colours: tuple[tuple[int, int, int], tuple[int, int, int]] = ((30, 160, 30), (220, 30, 30)),
) -> npt.NDArray[np.uint8]:
    """An RGB picture of the given map with the built map's occupied cells laid over it.

    Args:
        built: The built map.
        given: The given map (the picture's grid).
        result: The alignment from :func:`overlay_maps`.
        colours: Colour of a built cell within the tolerance of a given wall, and of one that
            is not.

    Returns:
        ``(H, W, 3)`` uint8, image row 0 at the top (the given map's top row).
    """
    from smartloc.maps.image_map import grid_to_image

    grey = grid_to_image(given)
    image = np.stack([grey] * 3, axis=-1)
    placed = placed_cells(built, result.transform)
    walls = given.cell_to_world(np.argwhere(given.occupied))
    near, _ = cKDTree(walls).query(placed)
    rc = given.world_to_cell(placed)
    inside = given.contains_cell(rc)
    for mask, colour in zip(
        (near <= result.tolerance + 1e-9, near > result.tolerance + 1e-9), colours, strict=True
    ):
        keep = inside & mask
        image[given.height - 1 - rc[keep, 0], rc[keep, 1]] = colour
    return image


def overlay_maps(
    built: OccupancyGrid, given: OccupancyGrid, options: OverlayOptions | None = None
) -> OverlayResult:
    """Align ``built`` onto ``given`` and measure how many of its walls land on given walls.

    Args:
        built: The map built from a log (any frame).
        given: The reference map; its occupied cells are the walls.
        options: Tolerance and search constants.

    Returns:
        The transform and the near-wall fraction.

    Raises:
        ValueError: One of the maps has no occupied cell.
    """
    o = options or OverlayOptions()
    cells = np.argwhere(built.occupied)
    walls = np.argwhere(given.occupied)
    if len(cells) == 0 or len(walls) == 0:
        raise ValueError("both maps need occupied cells to be overlaid")
    all_points = built.cell_to_world(cells)
    walls_xy = given.cell_to_world(walls)
    centre = all_points.mean(axis=0)
    pick = np.unique(np.linspace(0, len(all_points) - 1, o.max_points).astype(np.int64))
    points = all_points[pick] - centre
    origin = walls_xy.min(axis=0) - 2.0
    extent = walls_xy.max(axis=0) + 2.0 - origin
    coarse = np.radians(np.arange(0.0, 360.0, o.coarse_step_deg))
    theta, _, _ = _sweep(points, walls_xy, origin, extent, o.coarse_resolution, coarse)
    span = math.radians(o.coarse_step_deg)
    fine = theta + np.arange(-span, span + 1e-9, math.radians(o.fine_step_deg))
    theta, shift, _ = _sweep(points, walls_xy, origin, extent, given.resolution, fine)
    distance = np.asarray(
        ndimage.distance_transform_edt(~given.occupied), dtype=np.float64
    ) * float(given.resolution)
    theta, shift = _refine(points, distance, given, theta, shift, o.tolerance)
    placed = _rotate(all_points - centre, theta) + shift
    nearest, _ = cKDTree(walls_xy).query(placed)
    # given = R(θ)(p - c) + shift = R(θ)p + (shift - R(θ)c)
    offset = shift - _rotate(centre[None, :], theta)[0]
    return OverlayResult(
        transform=Pose2D(
            float(offset[0]), float(offset[1]), float(math.remainder(theta, math.tau))
        ),
        fraction_within=float(np.mean(nearest <= o.tolerance + 1e-9)),
        tolerance=o.tolerance,
        built_cells=len(all_points),
        median_distance=float(np.median(nearest)),
    )
