"""numba kernels of the ray casters, in grid units (cells), single-threaded.

All kernels take poses already expressed in the grid frame: ``(u, v, heading)`` with ``u``
along columns and ``v`` along rows in cells (cell ``(j, i)`` spans ``i <= u < i+1``,
``j <= v < j+1``) and the heading relative to the grid's x axis. ``blocked`` is a ``(H, W)``
uint8 array (1 stops a beam). Space outside the grid is free: a beam that leaves the grid never
comes back (the grid is convex) and reads ``max_range``. A beam starting inside a blocked cell
reads 0. Ranges are distances from the pose to the point where the beam enters the first
blocked cell (a corner touch counts). Every kernel returns metres (``cells * resolution``).

``parallel=False`` on purpose: the benchmarks and the filter run one core per process.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit

__all__ = [
    "LUT_NO_HIT",
    "dda_ranges",
    "edt_ranges",
    "lut_build",
    "lut_ranges",
]

#: Table entry meaning "no blocked cell within the table's maximum range".
LUT_NO_HIT = 65535

_SQRT2 = math.sqrt(2.0)
_HALF_SQRT2 = 0.5 * math.sqrt(2.0)
#: Shortest jump worth taking, cells; below it the ray steps cell by cell.
_MIN_JUMP = 2.0
#: Distance (cells, at a cell centre) above which cell-by-cell stepping hands back to jumps.
_LEAVE_TRAVERSAL = 4.0 + _SQRT2
_BIG = 1e300


@njit(cache=True, nogil=True)
def _enter_grid(u: float, v: float, dx: float, dy: float, w: int, h: int) -> float:
    """Distance along the ray at which it enters the box ``[0, w] x [0, h]``; -1 if never."""
    t0 = 0.0
    t1 = _BIG
    if dx != 0.0:
        a = (0.0 - u) / dx
        b = (w - u) / dx
        if a > b:
            a, b = b, a
        t0 = max(t0, a)
        t1 = min(t1, b)
    elif u < 0.0 or u >= w:
        return -1.0
    if dy != 0.0:
        a = (0.0 - v) / dy
        b = (h - v) / dy
        if a > b:
            a, b = b, a
        t0 = max(t0, a)
        t1 = min(t1, b)
    elif v < 0.0 or v >= h:
        return -1.0
    if t0 >= t1:
        return -1.0
    return t0


@njit(cache=True, nogil=True)
def _dda_ray(
    blocked: npt.NDArray[np.uint8], u: float, v: float, dx: float, dy: float, max_cells: float
) -> float:
    """Exact Amanatides-Woo traversal of one ray; range in cells."""
    h, w = blocked.shape
    t = 0.0
    ix = math.floor(u)
    iy = math.floor(v)
    if ix < 0 or iy < 0 or ix >= w or iy >= h:
        t = _enter_grid(u, v, dx, dy, w, h)
        if t < 0.0 or t >= max_cells:
            return max_cells
        ix = min(max(math.floor(u + t * dx), 0), w - 1)
        iy = min(max(math.floor(v + t * dy), 0), h - 1)
    if blocked[iy, ix]:
        return t
    if dx > 0.0:
        sx = 1
        tdx = 1.0 / dx
        tmx = (ix + 1 - u) / dx
    elif dx < 0.0:
        sx = -1
        tdx = -1.0 / dx
        tmx = (ix - u) / dx
    else:
        sx = 0
        tdx = _BIG
        tmx = _BIG
    if dy > 0.0:
        sy = 1
        tdy = 1.0 / dy
        tmy = (iy + 1 - v) / dy
    elif dy < 0.0:
        sy = -1
        tdy = -1.0 / dy
        tmy = (iy - v) / dy
    else:
        sy = 0
        tdy = _BIG
        tmy = _BIG
    while True:
        if tmx < tmy:
            t = tmx
            ix += sx
            tmx += tdx
        else:
            t = tmy
            iy += sy
            tmy += tdy
        if t >= max_cells:
            return max_cells
        if ix < 0 or iy < 0 or ix >= w or iy >= h:
            return max_cells
        if blocked[iy, ix]:
            return t


@njit(cache=True, nogil=True)
def dda_ranges(
    blocked: npt.NDArray[np.uint8],
    poses: npt.NDArray[np.float64],
    angles: npt.NDArray[np.float64],
    max_cells: float,
    resolution: float,
) -> npt.NDArray[np.float32]:
    """Exact ranges (metres) of every pose x beam by grid traversal (the reference)."""
    n = poses.shape[0]
    nb = angles.shape[0]
    out = np.empty((n, nb), dtype=np.float32)
    for i in range(n):
        u = poses[i, 0]
        v = poses[i, 1]
        th = poses[i, 2]
        for b in range(nb):
            a = th + angles[b]
            out[i, b] = _dda_ray(blocked, u, v, math.cos(a), math.sin(a), max_cells) * resolution
    return out


@njit(cache=True, nogil=True)
def _edt_ray(
    blocked: npt.NDArray[np.uint8],
    dist: npt.NDArray[np.float32],
    u: float,
    v: float,
    dx: float,
    dy: float,
    max_cells: float,
) -> float:
    """One ray by sphere tracing on the distance transform, finished by exact traversal.

    ``dist[j, i]`` is the distance (cells) from the centre of cell ``(j, i)`` to the centre of
    the nearest blocked cell. From any point of that cell no blocked cell is nearer than
    ``dist - sqrt(2)``, so the ray can jump that far safely; near obstacles it steps cell by
    cell exactly like :func:`_dda_ray`, so the result equals the exact range.
    """
    h, w = blocked.shape
    t = 0.0
    if u < 0.0 or v < 0.0 or u >= w or v >= h:
        t = _enter_grid(u, v, dx, dy, w, h)
        if t < 0.0 or t >= max_cells:
            return max_cells
        ix = min(max(math.floor(u + t * dx), 0), w - 1)
        iy = min(max(math.floor(v + t * dy), 0), h - 1)
    else:
        ix = math.floor(u)
        iy = math.floor(v)
    if blocked[iy, ix]:
        return t
    sx = 1 if dx > 0.0 else (-1 if dx < 0.0 else 0)
    sy = 1 if dy > 0.0 else (-1 if dy < 0.0 else 0)
    tdx = abs(1.0 / dx) if dx != 0.0 else _BIG
    tdy = abs(1.0 / dy) if dy != 0.0 else _BIG
    while True:
        pu = u + t * dx
        pv = v + t * dy
        cu = pu - (ix + 0.5)
        cv = pv - (iy + 0.5)
        safe = dist[iy, ix] - math.sqrt(cu * cu + cv * cv) - _HALF_SQRT2
        if safe > _MIN_JUMP:
            # Jump through empty space.
            t += safe
            if t >= max_cells:
                return max_cells
            pu = u + t * dx
            pv = v + t * dy
            if pu < 0.0 or pv < 0.0 or pu >= w or pv >= h:
                return max_cells
            ix = math.floor(pu)
            iy = math.floor(pv)
            continue
        # Exact traversal until the beam is clear of obstacles again.
        if sx > 0:
            tmx = (ix + 1 - u) / dx
        elif sx < 0:
            tmx = (ix - u) / dx
        else:
            tmx = _BIG
        if sy > 0:
            tmy = (iy + 1 - v) / dy
        elif sy < 0:
            tmy = (iy - v) / dy
        else:
            tmy = _BIG
        while True:
            if tmx < tmy:
                t = max(t, tmx)
                ix += sx
                tmx += tdx
            else:
                t = max(t, tmy)
                iy += sy
                tmy += tdy
            if t >= max_cells:
                return max_cells
            if ix < 0 or iy < 0 or ix >= w or iy >= h:
                return max_cells
            if blocked[iy, ix]:
                return float(t)
            if dist[iy, ix] > _LEAVE_TRAVERSAL:
                break


@njit(cache=True, nogil=True)
def edt_ranges(
    blocked: npt.NDArray[np.uint8],
    dist: npt.NDArray[np.float32],
    poses: npt.NDArray[np.float64],
    angles: npt.NDArray[np.float64],
    max_cells: float,
    resolution: float,
) -> npt.NDArray[np.float32]:
    """Ranges (metres) by distance-transform ray marching with an exact finish."""
    n = poses.shape[0]
    nb = angles.shape[0]
    out = np.empty((n, nb), dtype=np.float32)
    for i in range(n):
        u = poses[i, 0]
        v = poses[i, 1]
        th = poses[i, 2]
        for b in range(nb):
            a = th + angles[b]
            r = _edt_ray(blocked, dist, u, v, math.cos(a), math.sin(a), max_cells)
            out[i, b] = r * resolution
    return out


@njit(cache=True, nogil=True)
def lut_build(
    blocked: npt.NDArray[np.uint8],
    dist: npt.NDArray[np.float32],
    cells: npt.NDArray[np.int32],
    n_bins: int,
    max_cells: float,
    units_per_cell: float,
) -> npt.NDArray[np.uint16]:
    """The ``(n_cells, n_bins)`` table of ranges from each listed cell centre.

    Args:
        blocked: ``(H, W)`` 1 where a beam stops.
        dist: Distance transform of ``blocked`` (cells).
        cells: ``(n_cells, 2)`` ``(row, col)`` of the free cells the table covers.
        n_bins: Number of heading bins over a full turn; bin ``k`` is heading ``2 pi k / n``.
        max_cells: Longest range stored; beyond it the entry is :data:`LUT_NO_HIT`.
        units_per_cell: Fixed-point scale of the stored ranges.
    """
    n = cells.shape[0]
    table = np.empty((n, n_bins), dtype=np.uint16)
    cs = np.empty(n_bins)
    sn = np.empty(n_bins)
    for k in range(n_bins):
        a = 2.0 * math.pi * k / n_bins
        cs[k] = math.cos(a)
        sn[k] = math.sin(a)
    for c in range(n):
        u = cells[c, 1] + 0.5
        v = cells[c, 0] + 0.5
        for k in range(n_bins):
            r = _edt_ray(blocked, dist, u, v, cs[k], sn[k], max_cells)
            if r >= max_cells:
                table[c, k] = LUT_NO_HIT
            else:
                table[c, k] = min(int(r * units_per_cell + 0.5), LUT_NO_HIT - 1)
    return table


@njit(cache=True, nogil=True)
def lut_ranges(
    index: npt.NDArray[np.int32],
    table: npt.NDArray[np.uint16],
    bin_cos: npt.NDArray[np.float64],
    bin_sin: npt.NDArray[np.float64],
    blocked: npt.NDArray[np.uint8],
    dist: npt.NDArray[np.float32],
    poses: npt.NDArray[np.float64],
    angle_bins: npt.NDArray[np.float64],
    max_cells: float,
    cells_per_unit: float,
    resolution: float,
) -> npt.NDArray[np.float32]:
    """Ranges (metres) read from the lookup table.

    The beam heading is rounded to the nearest table bin; the table holds the range from the
    cell centre, corrected to first order for the pose's offset from the centre along the beam.
    Poses outside the grid fall back to :func:`_edt_ray` (exact).

    Args:
        index: ``(H, W)`` row of each cell in ``table``, -1 for blocked cells.
        table: ``(n_cells, n_bins)`` fixed-point ranges.
        bin_cos: ``(n_bins,)`` cosines of the bin headings.
        bin_sin: ``(n_bins,)`` sines of the bin headings.
        blocked: ``(H, W)`` 1 where a beam stops (for the fallback).
        dist: Distance transform (for the fallback).
        poses: ``(N, 3)`` grid-frame poses with the heading in ``[0, 2 pi)``.
        angle_bins: ``(B,)`` beam angles in bins (``angle * n_bins / 2 pi``), in
            ``[-n_bins/2, n_bins/2]``.
        max_cells: Query maximum range, cells.
        cells_per_unit: Inverse of the fixed-point scale.
        resolution: Metres per cell.
    """
    n = poses.shape[0]
    nb = angle_bins.shape[0]
    h, w = index.shape
    n_bins = table.shape[1]
    to_bins = n_bins / (2.0 * math.pi)
    out = np.empty((n, nb), dtype=np.float32)
    max_m = max_cells * resolution
    for i in range(n):
        u = poses[i, 0]
        v = poses[i, 1]
        th = poses[i, 2]
        fu = math.floor(u)
        fv = math.floor(v)
        ix = int(fu)
        iy = int(fv)
        if ix < 0 or iy < 0 or ix >= w or iy >= h:
            for b in range(nb):
                a = th + angle_bins[b] / to_bins
                r = _edt_ray(blocked, dist, u, v, math.cos(a), math.sin(a), max_cells)
                out[i, b] = r * resolution
            continue
        row = index[iy, ix]
        if row < 0:
            for b in range(nb):
                out[i, b] = 0.0
            continue
        ou = u - fu - 0.5
        ov = v - fv - 0.5
        base = th * to_bins + 0.5 + n_bins
        for b in range(nb):
            k = int(base + angle_bins[b])
            if k >= n_bins:
                k -= n_bins
                if k >= n_bins:
                    k -= n_bins
            raw = table[row, k]
            if raw == LUT_NO_HIT:
                out[i, b] = max_m
                continue
            r = raw * cells_per_unit - (ou * bin_cos[k] + ov * bin_sin[k])
            if r < 0.0:
                r = 0.0
            elif r > max_cells:
                r = max_cells
            out[i, b] = r * resolution
    return out
