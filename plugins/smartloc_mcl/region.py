"""Samples uniform inside a map region (a LEM subdivision's polygon), uniform heading.

Rejection sampling over the polygon's bounding box: a candidate is kept when it lies inside
the polygon and, when the region holds free map cells, on a free cell (samples in walls carry
no information). Candidates are drawn in vectorised batches from the given generator, so a
seed replays exactly.

A region may also come as weighted parts (:class:`WeightedRegions`: a global localizer's
posterior over several subdivisions, the ``lem`` localizer's ``region: posterior``); then
:func:`uniform_in_parts` shares the samples among the parts in proportion to their weights
(a multinomial draw) and places each part's share uniformly inside it - the global
localizer's posterior as MCL's proposal, as in Mixture-MCL (Thrun et al. 2001) and
sensor-resetting localization (Lenser & Veloso 2000).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from smartloc.errors import PluginError
from smartloc.hookspecs import Region, WeightedRegions
from smartloc.maps.grid import OccupancyGrid
from smartloc.sim.geometry import point_in_polygon

__all__ = [
    "RegionParts",
    "WeightedRegions",
    "region_parts",
    "uniform_in_parts",
    "uniform_in_polygon",
]

FloatArray = npt.NDArray[np.float64]

#: Rejection rounds before giving up on a region (each draws a batch of candidates).
_MAX_ROUNDS = 64


def _on_free(grid: OccupancyGrid, xy: FloatArray) -> npt.NDArray[np.bool_]:
    rc = grid.world_to_cell(xy)
    ok = grid.contains_cell(rc)
    free = np.zeros(len(xy), dtype=bool)
    free[ok] = grid.free[rc[ok, 0], rc[ok, 1]]
    return free


def uniform_in_polygon(
    polygon: npt.ArrayLike, n: int, rng: np.random.Generator, grid: OccupancyGrid | None = None
) -> FloatArray:
    """``(n, 3)`` poses uniform inside ``polygon`` (on free cells of ``grid`` when it has some).

    Args:
        polygon: ``(K, 2)`` vertices of a simple polygon, map frame, metres (K >= 3).
        n: Number of poses (>= 1).
        rng: The generator to draw from.
        grid: The map; when given and the polygon covers free cells, only those are used.

    Returns:
        ``(n, 3)`` poses ``[x m, y m, theta rad]``, heading uniform in ``[-pi, pi)``.

    Raises:
        PluginError: The polygon is malformed or has (almost) no area.
    """
    poly = np.asarray(polygon, dtype=np.float64)
    if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3 or not np.isfinite(poly).all():
        raise PluginError(f"region polygon must be (K >= 3, 2) finite vertices, got {poly.shape}")
    if n < 1:
        raise PluginError(f"region seeding needs at least one sample, got {n}")
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
    if area <= 1e-9:
        raise PluginError("region polygon has no area; check the LEM set's subdivisions")
    box = float(np.prod(hi - lo))
    batch = max(64, math.ceil(2.0 * n * box / area))
    need_free = grid is not None
    kept: list[FloatArray] = []
    count = 0
    for round_ in range(_MAX_ROUNDS):
        cand = lo + rng.random((batch, 2)) * (hi - lo)
        ok = point_in_polygon(cand, poly)
        if need_free and grid is not None:
            on_free = ok & _on_free(grid, cand)
            if round_ == 0 and not on_free.any() and ok.any():
                need_free = False  # the region covers no free cell: use the whole polygon
            else:
                ok = on_free
        kept.append(cand[ok])
        count += int(ok.sum())
        if count >= n:
            break
    xy = np.vstack(kept)[:n]
    if len(xy) < n:
        raise PluginError(
            f"could not place {n} samples inside the region (placed {len(xy)}); the polygon"
            " covers too little free space"
        )
    theta = rng.uniform(-math.pi, math.pi, n)
    return np.column_stack([xy, theta])


#: ``(polygons, weights)``: a seeding's parts, weights normalised to sum 1.
RegionParts = tuple[tuple[FloatArray, ...], FloatArray]


def region_parts(region: Region) -> RegionParts:
    """A region's parts and normalised weights (a plain region: itself, weight 1).

    Raises:
        PluginError: The parts and weights disagree in number, or the weights are negative,
            not finite or all zero.
    """
    if not isinstance(region, WeightedRegions) or not region.parts:
        return (np.asarray(region.polygon, dtype=np.float64),), np.ones(1)
    polygons = tuple(np.asarray(p.polygon, dtype=np.float64) for p in region.parts)
    w = np.asarray(region.part_weights, dtype=np.float64).reshape(-1)
    if len(w) != len(polygons):
        raise PluginError(f"region {region.id!r}: {len(polygons)} parts but {len(w)} part weights")
    if not np.isfinite(w).all() or (w < 0).any() or w.sum() <= 0:
        raise PluginError(
            f"region {region.id!r}: part weights must be finite, >= 0 and not all 0, got {w}"
        )
    return polygons, w / w.sum()


def uniform_in_parts(
    parts: RegionParts, n: int, rng: np.random.Generator, grid: OccupancyGrid | None = None
) -> FloatArray:
    """``(n, 3)`` poses shared among weighted polygons, uniform inside each.

    Each pose's part is drawn with the parts' weights (one multinomial draw for all ``n``),
    then every part's poses are placed by :func:`uniform_in_polygon`, parts in order.

    Args:
        parts: ``(polygons, weights)`` as :func:`region_parts` returns them.
        n: Number of poses (>= 1).
        rng: The generator to draw from.
        grid: The map (free cells only, as :func:`uniform_in_polygon`).

    Returns:
        ``(n, 3)`` poses ``[x m, y m, theta rad]``.

    Raises:
        PluginError: A polygon is malformed, or ``n`` < 1.
    """
    polygons, weights = parts
    if len(polygons) == 1:
        return uniform_in_polygon(polygons[0], n, rng, grid)
    if n < 1:
        raise PluginError(f"region seeding needs at least one sample, got {n}")
    counts = rng.multinomial(n, weights)
    out = [
        uniform_in_polygon(p, int(c), rng, grid)
        for p, c in zip(polygons, counts, strict=True)
        if c > 0
    ]
    return np.vstack(out)
