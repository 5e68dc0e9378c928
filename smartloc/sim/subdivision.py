"""Convex subdivision of a polygonal free space by reflex-corner cuts (ALGORITHMS.md I.1).

The free space is a simple polygon (its vertices are the map's corners). Every reflex corner
(interior angle above 180° seen from free space) is removed by extending one of its two walls
into the free space until the extension meets the boundary or an earlier cut; the polygon is
split along that chord and the pieces are cut again until all are convex. Neighbouring cells
whose union is convex are then merged (a Hertel–Mehlhorn-style clean-up). Cells are named
``E1..Em`` in reading order (top row first, left to right), as in seed 000's figure.

Items: reflex-corner cut [S outline, source [15] not found]; which wall to extend
(``"shortest"`` chord, or always the ``"incoming"`` wall) and the merge pass [G]; polygons with
holes are not supported (an error says so).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
from scipy.spatial import ConvexHull

from smartloc.sim.geometry import is_convex, polygon_area, polygon_centroid

__all__ = ["Cell", "convex_subdivision", "reflex_corners"]

FloatArray = npt.NDArray[np.float64]
CutRule = Literal["shortest", "incoming"]


@dataclass(frozen=True, eq=False)
class Cell:
    """One convex subdivision.

    Attributes:
        id: ``E1``, ``E2``, ...
        polygon: ``(K, 2)`` vertices, counter-clockwise, metres.
        centroid: ``(x, y)`` area centroid, metres.
        area: Area, square metres.
    """

    id: str
    polygon: FloatArray
    centroid: tuple[float, float]
    area: float


def _clean(poly: FloatArray, tol: float) -> FloatArray:
    """Drop repeated and collinear vertices; orient counter-clockwise."""
    p = np.asarray(poly, dtype=np.float64).reshape(-1, 2)
    if polygon_area(p) < 0:
        p = p[::-1]
    changed = True
    while changed and len(p) > 3:
        changed = False
        prev = np.roll(p, 1, axis=0)
        nxt = np.roll(p, -1, axis=0)
        a = p - prev
        b = nxt - p
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        dup = np.hypot(a[:, 0], a[:, 1]) < tol
        lengths = np.hypot(a[:, 0], a[:, 1]) * np.hypot(b[:, 0], b[:, 1])
        dot = a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1]
        collinear = (np.abs(cross) <= tol * np.maximum(lengths, tol)) & (dot > 0)
        drop = dup | collinear
        if drop.any():
            idx = int(np.flatnonzero(drop)[0])
            p = np.delete(p, idx, axis=0)
            changed = True
    return np.ascontiguousarray(p)


def reflex_corners(polygon: npt.ArrayLike, tol: float = 1e-9) -> npt.NDArray[np.intp]:
    """Indices of the reflex vertices of a simple polygon (any orientation)."""
    p = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    sign = 1.0 if polygon_area(p) >= 0 else -1.0
    a = p - np.roll(p, 1, axis=0)
    b = np.roll(p, -1, axis=0) - p
    cross = sign * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    scale = np.hypot(a[:, 0], a[:, 1]) * np.hypot(b[:, 0], b[:, 1])
    return np.flatnonzero(cross < -tol * np.maximum(scale, tol))


def _ray_hit(
    poly: FloatArray, i: int, direction: FloatArray, tol: float
) -> tuple[float, int, float] | None:
    """Nearest boundary hit of the ray from vertex ``i``: ``(distance, edge index, t on edge)``."""
    n = len(poly)
    o = poly[i]
    best: tuple[float, int, float] | None = None
    for j in range(n):
        if j == i or (j + 1) % n == i:
            continue
        a = poly[j]
        e = poly[(j + 1) % n] - a
        denom = direction[0] * e[1] - direction[1] * e[0]
        if abs(denom) < 1e-15:
            continue
        w = a - o
        s = (w[0] * e[1] - w[1] * e[0]) / denom
        t = (w[0] * direction[1] - w[1] * direction[0]) / denom
        if s <= tol or t < -1e-12 or t > 1.0 + 1e-12:
            continue
        if best is None or s < best[0] - 1e-12:
            best = (s, j, min(max(t, 0.0), 1.0))
    return best


def _split(poly: FloatArray, i: int, rule: CutRule, tol: float) -> tuple[FloatArray, FloatArray]:
    n = len(poly)
    v = poly[i]
    candidates = []
    incoming = v - poly[(i - 1) % n]
    outgoing = v - poly[(i + 1) % n]
    directions = [incoming] if rule == "incoming" else [incoming, outgoing]
    for d in directions:
        unit = d / np.hypot(d[0], d[1])
        hit = _ray_hit(poly, i, unit, tol)
        if hit is not None:
            candidates.append((hit[0], hit[1], hit[2], unit))
    if not candidates:  # pragma: no cover - impossible for a simple polygon
        raise ValueError("a reflex corner's extension does not meet the boundary")
    s, j, _t, unit = min(candidates, key=lambda c: c[0])
    h = v + s * unit
    # piece one: v, v+1, ..., P[j], h ; piece two: h, P[j+1], ..., v
    one = [poly[(i + k) % n] for k in range(((j - i) % n) + 1)] + [h]
    two = [h] + [poly[(j + 1 + k) % n] for k in range(((i - j - 1) % n) + 1)]
    return _clean(np.array(one), tol), _clean(np.array(two), tol)


def _shares_edge(a: FloatArray, b: FloatArray, tol: float) -> bool:
    """Whether two polygons share a boundary piece of positive length (collinear overlap)."""
    for k in range(len(a)):
        p0, p1 = a[k], a[(k + 1) % len(a)]
        d = p1 - p0
        length = float(np.hypot(d[0], d[1]))
        if length < tol:
            continue
        u = d / length
        for m in range(len(b)):
            q0, q1 = b[m], b[(m + 1) % len(b)]
            # both ends of q on the line of p
            c0 = u[0] * (q0[1] - p0[1]) - u[1] * (q0[0] - p0[0])
            c1 = u[0] * (q1[1] - p0[1]) - u[1] * (q1[0] - p0[0])
            if abs(c0) > tol or abs(c1) > tol:
                continue
            t0 = u @ (q0 - p0)
            t1 = u @ (q1 - p0)
            lo, hi = min(t0, t1), max(t0, t1)
            if min(hi, length) - max(lo, 0.0) > tol:
                return True
    return False


def _try_merge(a: FloatArray, b: FloatArray, tol: float) -> FloatArray | None:
    if not _shares_edge(a, b, tol):
        return None
    pts = np.vstack([a, b])
    hull = ConvexHull(pts)
    area = abs(polygon_area(a)) + abs(polygon_area(b))
    if abs(hull.volume - area) > 1e-7 * max(area, 1.0):
        return None
    merged = _clean(pts[hull.vertices], tol)
    return merged


def convex_subdivision(
    polygon: npt.ArrayLike,
    *,
    rule: CutRule = "shortest",
    merge: bool = True,
    tol: float = 1e-7,
) -> list[Cell]:
    """Cut a simple free-space polygon into convex cells.

    Args:
        polygon: ``(N, 2)`` vertices of the free space, metres, either orientation.
        rule: Which wall of a reflex corner is extended: the one giving the shorter cut, or
            always the incoming wall (in counter-clockwise order) [G].
        merge: Merge neighbouring cells whose union is convex [S step 3].
        tol: Geometric tolerance, metres.

    Returns:
        The cells ``E1..Em`` in reading order (decreasing centroid y, then increasing x).

    Raises:
        ValueError: The polygon has fewer than three distinct vertices or no area.
    """
    start = _clean(np.asarray(polygon, dtype=np.float64), tol)
    if len(start) < 3 or abs(polygon_area(start)) < tol:
        raise ValueError("the free-space polygon needs at least three corners and an area")
    todo = [start]
    done: list[FloatArray] = []
    guard = 0
    while todo:
        guard += 1
        if guard > 100_000:  # pragma: no cover - defensive; each split removes a reflex corner
            raise ValueError("subdivision did not terminate; is the polygon self-intersecting?")
        poly = todo.pop()
        reflex = reflex_corners(poly, tol)
        if len(reflex) == 0:
            done.append(poly)
            continue
        one, two = _split(poly, int(reflex[0]), rule, tol)
        todo.extend([two, one])
    if merge:
        changed = True
        while changed:
            changed = False
            for x in range(len(done)):
                for y in range(x + 1, len(done)):
                    merged = _try_merge(done[x], done[y], tol)
                    if merged is not None:
                        done[x] = merged
                        del done[y]
                        changed = True
                        break
                if changed:
                    break
    cells = [(polygon_centroid(p), p) for p in done]
    cells.sort(key=lambda c: (-round(c[0][1], 6), round(c[0][0], 6)))
    out = []
    for k, (centroid, p) in enumerate(cells, start=1):
        if not is_convex(p):  # pragma: no cover - guaranteed by construction
            raise ValueError(f"cell E{k} is not convex")
        out.append(Cell(id=f"E{k}", polygon=p, centroid=centroid, area=abs(polygon_area(p))))
    return out
