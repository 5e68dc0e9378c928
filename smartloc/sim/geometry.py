"""Planar geometry of simulated worlds: segments, arcs, discs, polygons and ray casting.

A world's static geometry is held in :class:`Shapes`: line segments ``(S, 4)`` as
``x0, y0, x1, y1``; circular arcs ``(A, 5)`` as ``cx, cy, r, start, sweep`` (radians,
counter-clockwise, ``0 < sweep <= 2*pi``; an arc is a thin curved wall); solid discs ``(C, 3)``
as ``cx, cy, r``. Moving people are extra discs passed next to the static shapes.

Ray casting (:func:`cast_rays`: many beams from one point; :func:`cast_rays_from`: each ray
from its own point, as a sonar ring's mounts) is a numba kernel looping over beams × shapes,
exact for every shape kind, returning the range and the cosine of the incidence angle (for
specular sonar misses). :func:`cast_rays_reference` is a plain numpy version used to test the
kernel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
import numpy.typing as npt

__all__ = [
    "Shapes",
    "cast_rays",
    "cast_rays_from",
    "cast_rays_reference",
    "clearance",
    "distance_to_shapes",
    "inside_polygon",
    "is_convex",
    "point_in_polygon",
    "polygon_area",
    "polygon_centroid",
    "segments_from_polyline",
]

FloatArray = npt.NDArray[np.float64]

_EPS = 1e-9
_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True, eq=False)
class Shapes:
    """Static geometry as flat float arrays (metres, radians).

    Attributes:
        segments: ``(S, 4)`` segments ``x0, y0, x1, y1``.
        arcs: ``(A, 5)`` arcs ``cx, cy, r, start, sweep`` (counter-clockwise from ``start``).
        discs: ``(C, 3)`` solid discs ``cx, cy, r``.
    """

    segments: FloatArray
    arcs: FloatArray
    discs: FloatArray

    @classmethod
    def empty(cls) -> Shapes:
        """No shapes at all."""
        return cls(np.zeros((0, 4)), np.zeros((0, 5)), np.zeros((0, 3)))

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of every shape (arcs and discs by their full circle)."""
        xs: list[FloatArray] = [self.segments[:, 0], self.segments[:, 2]]
        ys: list[FloatArray] = [self.segments[:, 1], self.segments[:, 3]]
        c = self.discs
        xs += [c[:, 0] - c[:, 2], c[:, 0] + c[:, 2]]
        ys += [c[:, 1] - c[:, 2], c[:, 1] + c[:, 2]]
        for cx, cy, r, start, sweep in self.arcs:
            # the two ends and every axis direction the arc sweeps through
            extra = np.arange(4) * (np.pi / 2)
            rel = np.mod(extra - start, _TWO_PI)
            angles = np.concatenate([[start, start + sweep], extra[rel <= sweep]])
            xs.append(cx + r * np.cos(angles))
            ys.append(cy + r * np.sin(angles))
        x = np.concatenate(xs)
        y = np.concatenate(ys)
        if x.size == 0:
            return (0.0, 0.0, 0.0, 0.0)
        return (float(x.min()), float(y.min()), float(x.max()), float(y.max()))


def segments_from_polyline(points: npt.ArrayLike, closed: bool) -> FloatArray:
    """The ``(S, 4)`` segments joining consecutive points (and the last to the first if closed)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    q = np.roll(p, -1, axis=0) if closed else p[1:]
    a = p if closed else p[:-1]
    return np.ascontiguousarray(np.hstack([a, q]))


def polygon_area(points: npt.ArrayLike) -> float:
    """Signed area (positive when the vertices run counter-clockwise), square metres."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    x, y = p[:, 0], p[:, 1]
    return float(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def polygon_centroid(points: npt.ArrayLike) -> tuple[float, float]:
    """Area centroid of a simple polygon."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    x, y = p[:, 0], p[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * float(np.sum(cross))
    if abs(area) < _EPS:
        return (float(x.mean()), float(y.mean()))
    cx = float(np.sum((x + xn) * cross)) / (6.0 * area)
    cy = float(np.sum((y + yn) * cross)) / (6.0 * area)
    return (cx, cy)


def is_convex(points: npt.ArrayLike, tol: float = 1e-9) -> bool:
    """Whether a simple polygon is convex (collinear vertices allowed)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(p) < 3:
        return False
    e = np.roll(p, -1, axis=0) - p
    en = np.roll(e, -1, axis=0)
    cross = e[:, 0] * en[:, 1] - e[:, 1] * en[:, 0]
    scale = max(1.0, float(np.abs(e).max()) ** 2)
    return bool(np.all(cross >= -tol * scale) or np.all(cross <= tol * scale))


def point_in_polygon(points: npt.ArrayLike, polygon: npt.ArrayLike) -> npt.NDArray[np.bool_]:
    """``(N,)`` True for the points ``(N, 2)`` strictly inside ``polygon`` (even-odd rule)."""
    q = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    poly = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    x, y = q[:, 0:1], q[:, 1:2]
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    hit = crosses & (x < xi)
    return np.asarray(np.count_nonzero(hit, axis=1) % 2 == 1)


def _angle_in_arc(angle: FloatArray, start: FloatArray, sweep: FloatArray) -> npt.NDArray[np.bool_]:
    rel = np.mod(angle - start, _TWO_PI)
    return np.asarray(rel <= sweep + 1e-12)


def distance_to_shapes(points: npt.ArrayLike, shapes: Shapes) -> FloatArray:
    """``(N,)`` Euclidean distance from each point to the nearest shape (0 inside a disc)."""
    q = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    best = np.full(len(q), np.inf)
    s = shapes.segments
    if len(s):
        a = s[None, :, 0:2]
        d = s[None, :, 2:4] - a
        w = q[:, None, :] - a
        dd = np.maximum(np.sum(d * d, axis=2), _EPS)
        t = np.clip(np.sum(w * d, axis=2) / dd, 0.0, 1.0)
        diff = w - t[..., None] * d
        best = np.minimum(best, np.sqrt(np.sum(diff * diff, axis=2)).min(axis=1))
    c = shapes.discs
    if len(c):
        dist = np.hypot(q[:, None, 0] - c[None, :, 0], q[:, None, 1] - c[None, :, 1])
        dist = dist - c[None, :, 2]
        best = np.minimum(best, np.maximum(dist, 0.0).min(axis=1))
    arc = shapes.arcs
    if len(arc):
        dx = q[:, None, 0] - arc[None, :, 0]
        dy = q[:, None, 1] - arc[None, :, 1]
        rho = np.hypot(dx, dy)
        inside = _angle_in_arc(np.arctan2(dy, dx), arc[None, :, 3], arc[None, :, 4])
        radial = np.abs(rho - arc[None, :, 2])
        ends = []
        for ang in (arc[:, 3], arc[:, 3] + arc[:, 4]):
            ex = arc[:, 0] + arc[:, 2] * np.cos(ang)
            ey = arc[:, 1] + arc[:, 2] * np.sin(ang)
            ends.append(np.hypot(q[:, None, 0] - ex[None, :], q[:, None, 1] - ey[None, :]))
        dist = np.where(inside, radial, np.minimum(ends[0], ends[1]))
        best = np.minimum(best, dist.min(axis=1))
    return best


@numba.njit(cache=True, nogil=True)
def _inside_kernel(x: float, y: float, poly: FloatArray) -> bool:  # pragma: no cover - compiled
    inside = False
    n = poly.shape[0]
    for i in range(n):
        x0, y0 = poly[i, 0], poly[i, 1]
        x1, y1 = poly[(i + 1) % n, 0], poly[(i + 1) % n, 1]
        if (y0 > y) != (y1 > y):
            xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if x < xi:
                inside = not inside
    return inside


@numba.njit(cache=True, nogil=True)
def _clearance_kernel(
    points: FloatArray,
    segments: FloatArray,
    arcs: FloatArray,
    discs: FloatArray,
    poly_xy: FloatArray,
    poly_start: npt.NDArray[np.int64],
    out: FloatArray,
) -> None:  # pragma: no cover - compiled; tested against distance_to_shapes
    for k in range(points.shape[0]):
        x = points[k, 0]
        y = points[k, 1]
        best = np.inf
        for i in range(segments.shape[0]):
            ax = segments[i, 0]
            ay = segments[i, 1]
            dx = segments[i, 2] - ax
            dy = segments[i, 3] - ay
            dd = dx * dx + dy * dy
            t = 0.0
            if dd > 1e-18:
                t = ((x - ax) * dx + (y - ay) * dy) / dd
                t = min(1.0, max(0.0, t))
            ex = x - ax - t * dx
            ey = y - ay - t * dy
            d = np.sqrt(ex * ex + ey * ey)
            if d < best:
                best = d
        for i in range(discs.shape[0]):
            d = np.sqrt((x - discs[i, 0]) ** 2 + (y - discs[i, 1]) ** 2) - discs[i, 2]
            d = max(d, 0.0)
            if d < best:
                best = d
        for i in range(arcs.shape[0]):
            cx, cy, r, start, sweep = arcs[i, 0], arcs[i, 1], arcs[i, 2], arcs[i, 3], arcs[i, 4]
            rel = (np.arctan2(y - cy, x - cx) - start) % (2.0 * np.pi)
            if rel <= sweep + 1e-12:
                d = abs(np.sqrt((x - cx) ** 2 + (y - cy) ** 2) - r)
            else:
                e0x = cx + r * np.cos(start)
                e0y = cy + r * np.sin(start)
                e1x = cx + r * np.cos(start + sweep)
                e1y = cy + r * np.sin(start + sweep)
                d = min(
                    np.sqrt((x - e0x) ** 2 + (y - e0y) ** 2),
                    np.sqrt((x - e1x) ** 2 + (y - e1y) ** 2),
                )
            if d < best:
                best = d
        for j in range(poly_start.shape[0] - 1):
            if _inside_kernel(x, y, poly_xy[poly_start[j] : poly_start[j + 1]]):
                best = -best
                break
        out[k] = best


def clearance(
    points: npt.ArrayLike,
    shapes: Shapes,
    solid_xy: FloatArray | None = None,
    solid_start: npt.NDArray[np.int64] | None = None,
) -> FloatArray:
    """``(N,)`` distance to the nearest shape, negated inside a solid polygon (compiled).

    Args:
        points: ``(N, 2)`` query points, metres.
        shapes: Static geometry.
        solid_xy: ``(M, 2)`` vertices of all solid polygons, one after the other.
        solid_start: ``(K + 1,)`` where each polygon starts in ``solid_xy`` (and the end).

    Returns:
        The signed clearance of every point, metres.
    """
    q = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    xy = np.zeros((0, 2)) if solid_xy is None else np.ascontiguousarray(solid_xy)
    start = np.zeros(1, dtype=np.int64) if solid_start is None else solid_start
    out = np.empty(q.shape[0])
    _clearance_kernel(
        q, shapes.segments, shapes.arcs, shapes.discs, xy, np.ascontiguousarray(start), out
    )
    return out


def inside_polygon(x: float, y: float, polygon: FloatArray) -> bool:
    """Whether one point lies inside a polygon ``(K, 2)`` (even-odd rule, compiled)."""
    return bool(_inside_kernel(float(x), float(y), polygon))


@numba.njit(cache=True, fastmath=False, nogil=True)
def _cast_kernel(
    origins: FloatArray,
    angles: FloatArray,
    segments: FloatArray,
    arcs: FloatArray,
    discs: FloatArray,
    extra_discs: FloatArray,
    max_range: float,
    out_range: FloatArray,
    out_cos: FloatArray,
) -> None:  # pragma: no cover - compiled; tested through cast_rays against the reference
    n_beams = angles.shape[0]
    for b in range(n_beams):
        ox = origins[b, 0]  # each ray from its own point
        oy = origins[b, 1]
        dx = np.cos(angles[b])
        dy = np.sin(angles[b])
        best = max_range
        best_cos = 1.0
        for i in range(segments.shape[0]):
            px = segments[i, 0]
            py = segments[i, 1]
            ex = segments[i, 2] - px
            ey = segments[i, 3] - py
            denom = dx * ey - dy * ex
            if abs(denom) < 1e-12:
                continue
            wx = px - ox
            wy = py - oy
            s = (wx * ey - wy * ex) / denom
            if s < 0.0 or s >= best:
                continue
            t = (wx * dy - wy * dx) / denom
            if t < 0.0 or t > 1.0:
                continue
            best = s
            best_cos = abs(denom) / np.sqrt(ex * ex + ey * ey)
        for k in range(2):
            circ = discs if k == 0 else extra_discs
            for i in range(circ.shape[0]):
                fx = ox - circ[i, 0]
                fy = oy - circ[i, 1]
                r = circ[i, 2]
                bb = fx * dx + fy * dy
                cc = fx * fx + fy * fy - r * r
                if cc <= 0.0:
                    best = 0.0
                    best_cos = 1.0
                    continue
                disc = bb * bb - cc
                if disc < 0.0:
                    continue
                s = -bb - np.sqrt(disc)
                if s < 0.0 or s >= best:
                    continue
                best = s
                hx = fx + s * dx
                hy = fy + s * dy
                best_cos = abs(hx * dx + hy * dy) / r
        for i in range(arcs.shape[0]):
            fx = ox - arcs[i, 0]
            fy = oy - arcs[i, 1]
            r = arcs[i, 2]
            bb = fx * dx + fy * dy
            cc = fx * fx + fy * fy - r * r
            disc = bb * bb - cc
            if disc < 0.0:
                continue
            sq = np.sqrt(disc)
            for root in range(2):
                s = -bb - sq if root == 0 else -bb + sq
                if s < 0.0 or s >= best:
                    continue
                hx = fx + s * dx
                hy = fy + s * dy
                rel = (np.arctan2(hy, hx) - arcs[i, 3]) % (2.0 * np.pi)
                if rel <= arcs[i, 4] + 1e-12:
                    best = s
                    best_cos = abs(hx * dx + hy * dy) / r
                    break
        out_range[b] = best
        out_cos[b] = best_cos


def _extra(extra_discs: npt.ArrayLike | None) -> FloatArray:
    if extra_discs is None:
        return np.zeros((0, 3))
    return np.ascontiguousarray(extra_discs, dtype=np.float64).reshape(-1, 3)


def cast_rays(
    origin: tuple[float, float],
    angles: npt.ArrayLike,
    shapes: Shapes,
    max_range: float,
    extra_discs: npt.ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Cast rays from one point against every shape.

    Args:
        origin: ``(x, y)`` of the sensor in the world, metres.
        angles: ``(B,)`` world-frame beam directions, radians.
        shapes: The static geometry.
        max_range: Rays that hit nothing closer return this range, metres.
        extra_discs: ``(P, 3)`` moving discs (people) ``cx, cy, r``.

    Returns:
        ``(ranges, cos_incidence)``, each ``(B,)``: the distance to the first hit (``max_range``
        when none) and ``|cos|`` of the angle between the ray and the surface normal there
        (1 for a head-on hit and for no hit).
    """
    ang = np.ascontiguousarray(angles, dtype=np.float64).reshape(-1)
    org = np.empty((ang.shape[0], 2))
    org[:, 0] = float(origin[0])
    org[:, 1] = float(origin[1])
    return cast_rays_from(org, ang, shapes, max_range, extra_discs)


def cast_rays_from(
    origins: npt.ArrayLike,
    angles: npt.ArrayLike,
    shapes: Shapes,
    max_range: float,
    extra_discs: npt.ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Cast rays, each from its own point, against every shape, in one compiled call.

    Ray ``b`` starts at ``origins[b]`` along ``angles[b]``; its result is bit for bit what
    :func:`cast_rays` gives for it from that origin (both run the same compiled kernel), so a
    sonar ring whose sonars sit at different mounting points is cast in one call instead of
    one per mount.

    Args:
        origins: ``(B, 2)`` ``(x, y)`` of each ray's start in the world, metres.
        angles: ``(B,)`` world-frame ray directions, radians.
        shapes: The static geometry.
        max_range: Rays that hit nothing closer return this range, metres.
        extra_discs: ``(P, 3)`` moving discs (people) ``cx, cy, r``.

    Returns:
        ``(ranges, cos_incidence)``, each ``(B,)``, as :func:`cast_rays` returns them.

    Raises:
        ValueError: ``origins`` does not hold one ``(x, y)`` per angle.
    """
    ang = np.ascontiguousarray(angles, dtype=np.float64).reshape(-1)
    org = np.ascontiguousarray(origins, dtype=np.float64)
    if org.shape != (ang.shape[0], 2):
        raise ValueError(f"origins must be ({ang.shape[0]}, 2), one per angle; got {org.shape}")
    out_r = np.empty(ang.shape[0])
    out_c = np.empty(ang.shape[0])
    _cast_kernel(
        org,
        ang,
        np.ascontiguousarray(shapes.segments),
        np.ascontiguousarray(shapes.arcs),
        np.ascontiguousarray(shapes.discs),
        _extra(extra_discs),
        float(max_range),
        out_r,
        out_c,
    )
    return out_r, out_c


def cast_rays_reference(
    origin: tuple[float, float],
    angles: npt.ArrayLike,
    shapes: Shapes,
    max_range: float,
    extra_discs: npt.ArrayLike | None = None,
) -> FloatArray:
    """Numpy version of :func:`cast_rays` (ranges only), vectorised over beams × shapes."""
    ang = np.asarray(angles, dtype=np.float64).reshape(-1)
    ox, oy = float(origin[0]), float(origin[1])
    dx, dy = np.cos(ang)[:, None], np.sin(ang)[:, None]
    best = np.full(ang.shape[0], float(max_range))
    s = shapes.segments
    if len(s):
        ex, ey = (s[:, 2] - s[:, 0])[None, :], (s[:, 3] - s[:, 1])[None, :]
        wx, wy = (s[:, 0] - ox)[None, :], (s[:, 1] - oy)[None, :]
        denom = dx * ey - dy * ex
        ok = np.abs(denom) >= 1e-12
        safe = np.where(ok, denom, 1.0)
        t_ray = (wx * ey - wy * ex) / safe
        t_seg = (wx * dy - wy * dx) / safe
        hit = ok & (t_ray >= 0.0) & (t_seg >= 0.0) & (t_seg <= 1.0)
        best = np.minimum(best, np.where(hit, t_ray, np.inf).min(axis=1))
    discs = shapes.discs
    if extra_discs is not None:
        discs = np.vstack([discs, np.asarray(extra_discs, dtype=np.float64).reshape(-1, 3)])
    if len(discs):
        fx, fy, r = (ox - discs[:, 0])[None, :], (oy - discs[:, 1])[None, :], discs[None, :, 2]
        bb = fx * dx + fy * dy
        cc = fx * fx + fy * fy - r * r
        disc = bb * bb - cc
        root = -bb - np.sqrt(np.maximum(disc, 0.0))
        hit = (disc >= 0.0) & (root >= 0.0)
        dist = np.where(cc <= 0.0, 0.0, np.where(hit, root, np.inf))
        best = np.minimum(best, dist.min(axis=1))
    arcs = shapes.arcs
    if len(arcs):
        fx, fy, r = (ox - arcs[:, 0])[None, :], (oy - arcs[:, 1])[None, :], arcs[None, :, 2]
        bb = fx * dx + fy * dy
        cc = fx * fx + fy * fy - r * r
        disc = bb * bb - cc
        sq = np.sqrt(np.maximum(disc, 0.0))
        for root in (-bb - sq, -bb + sq):
            hx, hy = fx + root * dx, fy + root * dy
            on = _angle_in_arc(np.arctan2(hy, hx), arcs[None, :, 3], arcs[None, :, 4])
            hit = (disc >= 0.0) & (root >= 0.0) & on
            best = np.minimum(best, np.where(hit, root, np.inf).min(axis=1))
    return best
