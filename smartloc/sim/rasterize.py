"""Rasterise a world into an :class:`~smartloc.maps.grid.OccupancyGrid` for the localizers.

The geometric world stays the truth for the simulated sensors; the grid is the *map* a
localizer is given. A cell is occupied when a wall passes through it (walls are sampled every
quarter cell, so every cell a wall crosses is marked) or when its centre lies inside a solid
obstacle (disc or polygon). Free cells that cannot be reached from the robot's start (the
outside of the building, the inside of closed partitions) are marked unknown, so a localizer
never spreads particles there. People are not in the map: they are the dynamic obstacles.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from smartloc.maps.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import point_in_polygon
from smartloc.sim.world import SimWorld

__all__ = ["rasterize_world"]

FloatArray = npt.NDArray[np.float64]


def _wall_samples(world: SimWorld, step: float) -> FloatArray:
    pts: list[FloatArray] = []
    for x0, y0, x1, y1 in world.shapes.segments:
        n = max(2, math.ceil(math.hypot(x1 - x0, y1 - y0) / step) + 1)
        t = np.linspace(0.0, 1.0, n)[:, None]
        pts.append(np.array([x0, y0]) + t * np.array([x1 - x0, y1 - y0]))
    for cx, cy, r, start, sweep in world.shapes.arcs:
        n = max(2, math.ceil(r * sweep / step) + 1)
        a = start + np.linspace(0.0, sweep, n)
        pts.append(np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=1))
    for cx, cy, r in world.shapes.discs:
        n = max(8, math.ceil(2 * math.pi * r / step) + 1)
        a = np.linspace(0.0, 2 * math.pi, n)
        pts.append(np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=1))
    return np.vstack(pts) if pts else np.zeros((0, 2))


def rasterize_world(
    world: SimWorld,
    resolution: float | None = None,
    *,
    margin: float = 0.5,
    unknown_unreachable: bool = True,
) -> OccupancyGrid:
    """The world's static map as an occupancy grid.

    Args:
        world: The world.
        resolution: Cell size, metres (default: the world's ``grid_resolution_m``).
        margin: Free border added around the walls' bounding box, metres.
        unknown_unreachable: Mark free cells not connected to the robot's start as unknown.

    Returns:
        A trinary grid (free 0, occupied 100, unknown -1) with its origin at the lower-left
        corner of the padded bounding box, axis-aligned with the world.
    """
    res = float(resolution if resolution is not None else world.model.grid_resolution_m)
    xmin, ymin, xmax, ymax = world.bounds
    # the origin on a multiple of the cell size, so cell edges fall on round coordinates
    ox = math.floor((xmin - margin) / res + 1e-9) * res
    oy = math.floor((ymin - margin) / res + 1e-9) * res
    width = math.ceil((xmax + margin - ox) / res - 1e-9)
    height = math.ceil((ymax + margin - oy) / res - 1e-9)
    occupied = np.zeros((height, width), dtype=bool)
    samples = _wall_samples(world, res / 4.0)
    cols = np.floor((samples[:, 0] - ox) / res).astype(np.int64)
    rows = np.floor((samples[:, 1] - oy) / res).astype(np.int64)
    ok = (rows >= 0) & (rows < height) & (cols >= 0) & (cols < width)
    occupied[rows[ok], cols[ok]] = True
    # solid obstacles: cell centres inside a disc or polygon
    for cx, cy, r in world.shapes.discs:
        c0, c1 = int((cx - r - ox) / res) - 1, int((cx + r - ox) / res) + 2
        r0, r1 = int((cy - r - oy) / res) - 1, int((cy + r - oy) / res) + 2
        c0, r0 = max(c0, 0), max(r0, 0)
        c1, r1 = min(c1, width), min(r1, height)
        cc, rr = np.meshgrid(np.arange(c0, c1), np.arange(r0, r1))
        inside = np.hypot(ox + (cc + 0.5) * res - cx, oy + (rr + 0.5) * res - cy) <= r
        occupied[rr[inside], cc[inside]] = True
    for poly in world.solid_polygons:
        c0 = max(int((poly[:, 0].min() - ox) / res) - 1, 0)
        c1 = min(int((poly[:, 0].max() - ox) / res) + 2, width)
        r0 = max(int((poly[:, 1].min() - oy) / res) - 1, 0)
        r1 = min(int((poly[:, 1].max() - oy) / res) + 2, height)
        cc, rr = np.meshgrid(np.arange(c0, c1), np.arange(r0, r1))
        centres = np.stack([ox + (cc.ravel() + 0.5) * res, oy + (rr.ravel() + 0.5) * res], axis=1)
        inside = point_in_polygon(centres, poly).reshape(cc.shape)
        occupied[rr[inside], cc[inside]] = True
    values = np.where(occupied, OCCUPIED, FREE).astype(np.int8)
    if unknown_unreachable:
        labels, _ = ndimage.label(~occupied)
        sx, sy, _ = world.model.robot.start
        sc, sr = int((sx - ox) / res), int((sy - oy) / res)
        if 0 <= sr < height and 0 <= sc < width and labels[sr, sc] > 0:
            reachable = labels == labels[sr, sc]
            values[~occupied & ~reachable] = UNKNOWN
    return OccupancyGrid(values=values, resolution=res, origin=Pose2D(ox, oy, 0.0))
