"""The offline LEM set: one target LEM (TLEM) per convex subdivision (ALGORITHMS.md I.2–I.5).

For every subdivision ``E_j`` of a polygonal map:

1. **Features** [G]: the subdivision's vertices and the vertices of the solid obstacles inside
   it (a round obstacle becomes a 12-gon); an edge is a *wall* when it lies on the map's walls
   (an edge that is a cut or a door opening is not drawn).
2. **Error ellipses** [S Eq. (1)]: each vertex gets ``n`` simulated measurements from poses
   drawn uniformly in the subdivision (range noise along the line of sight, bearing noise across
   it, only poses within sensor range) [G sensor model]; ``a`` is the larger eigenvalue of their
   scatter matrix, and the maximum error circle has radius ``c·√a`` [G].
3. **Connections** [G]: a capsule along every wall edge, radius interpolated between the two
   end circles.
4. **Template** [S]: the LEM rasterised in the D×D template with its centre (centroid of the
   occupied cells) on ``P_b``; the RPT ring profile, the 2DSM row/column profiles at the K
   rotations, and the four EVR vectors of the walls (points every ``wall_step_m``) for
   orientation matching, all precomputed so that an online step is only correlations.
5. **Reference scan** (for the ICP baseline): a noise-free 360° range scan from the
   subdivision's centroid, cut at the sensor range.
6. **Matched templates** (:mod:`smartloc_lem.views`): with ``tlem_source="viewpoints"`` (the
   default) every subdivision gets one template per viewpoint (what the sonar sees from a grid
   of poses inside it, drawn like a CLEM) [G]; with ``walls`` (the paper's TLEM) or
   ``visible`` its single TLEM is the one template.

The set is stored as a compressed ``.npz`` of plain arrays (read back with ``allow_pickle=False``).
"""

from __future__ import annotations

import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from smartloc.errors import Diagnostic, LemSetFileError
from smartloc.sim.sensors import SonarMount
from smartloc_lem.orientation import OrientationOptions, evr_vectors
from smartloc_lem.rpt import ring_profile
from smartloc_lem.template import Features, TemplateOptions, centred_raster, rasterize
from smartloc_lem.twodsm import profiles
from smartloc_lem.views import (
    ViewTemplates,
    grid_viewpoints,
    view_templates,
    views_per_viewpoint,
)

__all__ = [
    "FORMAT_VERSION",
    "LemOptions",
    "LemSet",
    "MapGeometry",
    "build_lemset",
    "load_lemset",
    "measurement_radius",
    "reference_scan",
    "save_lemset",
    "scan_features",
]

FloatArray = npt.NDArray[np.float64]

#: Version of the ``.npz`` layout; bump it when the arrays change.
FORMAT_VERSION = 3


class LemOptions(BaseModel):
    """How LEMs are built (shared by the offline TLEMs and the online CLEM)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    template: TemplateOptions = Field(default_factory=TemplateOptions)
    circle_scale: float = Field(
        1.0, gt=0, description="c in r = c·√a (0.5 literal-on-√a, 2.45 ≈ 95 %) [G]."
    )
    min_radius_m: float = Field(0.05, gt=0, description="Smallest circle radius, metres [G].")
    samples: int = Field(30, ge=3, description="n, simulated measurements per corner [G].")
    sensor_range_m: float = Field(5.0, gt=0, description="Sonar range, metres [S].")
    range_noise_m: float = Field(0.02, ge=0, description="Range noise σ, metres [G].")
    bearing_noise_deg: float = Field(
        4.33, ge=0, description="Bearing noise σ, degrees (15° cone / √12) [G]."
    )
    rotations: int = Field(72, ge=4, description="K, 2DSM rotations (5° steps; even) [G].")
    wall_step_m: float = Field(0.05, gt=0, description="Wall point spacing for EVR, metres [G].")
    wall_tolerance_m: float = Field(
        1e-3, gt=0, description="An edge within this of a wall is a wall, metres [G]."
    )
    reference_rays: int = Field(360, ge=8, description="Rays of the ICP reference scan [G].")
    tlem_source: Literal["viewpoints", "walls", "visible"] = Field(
        "viewpoints",
        description=(
            "The matched templates: one per viewpoint of a grid in the subdivision (what the "
            "sonar sees from there, drawn like a CLEM) [G]; or the paper's one TLEM per "
            "subdivision from its own walls and obstacles ('walls' [S]); or one TLEM from the "
            "union of sensor views inside it ('visible' [G])."
        ),
    )
    viewpoint_spacing_m: float = Field(
        0.3, gt=0, description="Grid pitch of the viewpoints, metres [G]."
    )
    viewpoint_clearance_m: float = Field(
        0.3, ge=0, description="A viewpoint is at least this far from any wall, metres [G]."
    )
    view_beams: int = Field(360, ge=8, description="Beam directions of a view's sweep [G].")
    view_cone_deg: float = Field(
        15.0, ge=0, description="Sonar cone of a view's beams, degrees [G, simulator's]."
    )
    view_rays_per_cone: int = Field(5, ge=1, description="Rays sampling each cone [G].")
    view_specular_deg: float = Field(
        60.0, gt=0, le=90, description="Returns beyond this incidence are lost, degrees [G]."
    )
    view_mounts: tuple[SonarMount, ...] | None = Field(
        None,
        description=(
            "The sonar ring the viewpoint sweeps are drawn with: each sonar's mounting pose"
            " {x_m, y_m, theta_deg} in the robot frame (as the simulator's sonar.mounts);"
            " none: view_beams even beam directions from the robot's centre [G]."
        ),
    )
    view_headings: int = Field(
        24,
        ge=1,
        description=(
            "With view_mounts: robot headings, evenly spread, whose sweeps of the ring are"
            " pooled into a viewpoint's one template (an uneven ring is not"
            " rotation-invariant) [G, measured: docs/lem.md]."
        ),
    )
    view_heading_pooling: Literal["union", "separate"] = Field(
        "union",
        description=(
            "With view_mounts: one template per viewpoint from the union of the sweeps at"
            " view_headings headings, or one template per heading ('separate', view_headings"
            " times the templates and memory) [G, measured: docs/lem.md]."
        ),
    )
    view_pooling: Literal["max", "mean"] = Field(
        "max",
        description="A subdivision's matching rate: best view, or mean over its views [G].",
    )
    visible_poses: int = Field(40, ge=1, description="Sample poses for 'visible' [G].")
    visible_rays: int = Field(180, ge=8, description="Rays per sample pose for 'visible' [G].")
    max_gap_m: float = Field(
        0.5, gt=0, description="Join scan neighbours closer than this, metres [G]."
    )
    orientation: OrientationOptions = Field(default_factory=OrientationOptions)

    @field_validator("view_mounts")
    @classmethod
    def _some_mounts(cls, v: tuple[SonarMount, ...] | None) -> tuple[SonarMount, ...] | None:
        if v is not None and not v:
            raise ValueError(
                "view_mounts lists no sonars; give at least one {x_m, y_m, theta_deg}, or"
                " leave it out for the even ring at the robot's centre"
            )
        return v

    def view_mount_poses(self) -> FloatArray | None:
        """``(S, 3)`` the sweep's mounting poses (``x, y`` m, heading rad); ``None``: default."""
        if self.view_mounts is None:
            return None
        return np.array(
            [(m.x_m, m.y_m, math.radians(m.theta_deg)) for m in self.view_mounts],
            dtype=np.float64,
        )

    @field_validator("rotations")
    @classmethod
    def _even_rotations(cls, v: int) -> int:
        if v % 2:
            raise ValueError(
                f"K (rotations) must be even so that θ + 180° is one of the rotations, got {v}"
            )
        return v


@dataclass(frozen=True, eq=False)
class MapGeometry:
    """A polygonal map as plain arrays.

    Attributes:
        name: Map name.
        segments: ``(S, 4)`` wall segments ``x0, y0, x1, y1``, metres.
        cells: ``(id, (K, 2) polygon)`` of each convex subdivision.
        solids: Solid polygon obstacles ``(K, 2)``.
        discs: ``(C, 3)`` round obstacles ``x, y, r``.
    """

    name: str
    segments: FloatArray
    cells: tuple[tuple[str, FloatArray], ...]
    solids: tuple[FloatArray, ...] = ()
    discs: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))


@dataclass(frozen=True, eq=False)
class LemSet:
    """The TLEMs of a map's subdivisions (all arrays indexed by subdivision ``j``).

    Attributes:
        name: Map name.
        options: How the set was built.
        ids: Subdivision names.
        polygons: Subdivision outlines.
        centroids: ``(m, 2)`` area centroids (world), metres.
        centres: ``(m, 2)`` LEM centres ``P_t`` (world), metres.
        features: Each TLEM's discs and capsules (world frame).
        rasters: ``(m, D, D)`` TLEMs centred on ``P_b``.
        ring: ``(m, D/2 + 1)`` RPT duty ratios.
        rows: ``(m, K, D)`` 2DSM row profiles at ``θ_i = i·2π/K``.
        cols: ``(m, K, D)`` column profiles.
        evr: Per subdivision, its four EVR vectors.
        reference_scans: Per subdivision, ``(R, 2)`` reference-scan points (world frame).
        distances: ``(m, m)`` centroid distances, metres.
        views: The templates the online step matches (per viewpoint, or the TLEMs).
    """

    name: str
    options: LemOptions
    ids: tuple[str, ...]
    polygons: tuple[FloatArray, ...]
    centroids: FloatArray
    centres: FloatArray
    features: tuple[Features, ...]
    rasters: npt.NDArray[np.bool_]
    ring: FloatArray
    rows: FloatArray
    cols: FloatArray
    evr: tuple[tuple[FloatArray, ...], ...]
    reference_scans: tuple[FloatArray, ...]
    distances: FloatArray
    views: ViewTemplates

    def __len__(self) -> int:
        return len(self.ids)

    def index(self, name: str) -> int:
        """Position of subdivision ``name``."""
        return self.ids.index(name)


def measurement_radius(distance: npt.ArrayLike, options: LemOptions) -> FloatArray:
    """Circle radius ``c·√a`` of a single measurement at ``distance`` from the sensor."""
    d = np.asarray(distance, dtype=np.float64)
    across = d * math.radians(options.bearing_noise_deg)
    a = np.maximum(options.range_noise_m**2, across**2)
    return np.asarray(np.maximum(options.circle_scale * np.sqrt(a), options.min_radius_m))


def _inside(points: FloatArray, poly: FloatArray) -> npt.NDArray[np.bool_]:
    x, y = points[:, 0:1], points[:, 1:2]
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return np.asarray(np.count_nonzero(crosses & (x < xi), axis=1) % 2 == 1)


def _dist_to_segments(points: FloatArray, segs: FloatArray) -> FloatArray:
    if len(segs) == 0:
        return np.full(len(points), np.inf)
    a = segs[None, :, 0:2]
    d = segs[None, :, 2:4] - a
    ll = np.maximum((d * d).sum(-1), 1e-18)
    t = np.clip(((points[:, None, :] - a) * d).sum(-1) / ll, 0.0, 1.0)
    q = a + t[..., None] * d
    return np.asarray(np.hypot(*(points[:, None, :] - q).transpose(2, 0, 1)).min(axis=1))


def _sample_in(poly: FloatArray, n: int, rng: np.random.Generator) -> FloatArray:
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    got: list[FloatArray] = []
    count = 0
    for _ in range(200):
        cand = lo + (hi - lo) * rng.random((4 * n, 2))
        keep = cand[_inside(cand, poly)]
        got.append(keep)
        count += len(keep)
        if count >= n:
            break
    pts = np.vstack(got) if got else np.zeros((0, 2))
    if len(pts) < n:  # degenerate sliver: fall back to the vertices' mean
        pts = np.vstack([pts, np.repeat(poly.mean(axis=0)[None], n - len(pts), axis=0)])
    return pts[:n]


def _circle_radii(
    vertices: FloatArray, poly: FloatArray, options: LemOptions, rng: np.random.Generator
) -> FloatArray:
    """Maximum-error-circle radius of each vertex from simulated measurements (Eq. 1)."""
    poses = _sample_in(poly, options.samples * 4, rng)
    rel = vertices[:, None, :] - poses[None, :, :]  # (V, P, 2)
    dist = np.hypot(rel[..., 0], rel[..., 1])
    u = rel / np.maximum(dist, 1e-9)[..., None]
    perp = np.stack([-u[..., 1], u[..., 0]], axis=-1)
    e_r = rng.standard_normal(dist.shape) * options.range_noise_m
    e_b = rng.standard_normal(dist.shape) * dist * math.radians(options.bearing_noise_deg)
    meas = vertices[:, None, :] + u * e_r[..., None] + perp * e_b[..., None]
    radii = np.empty(len(vertices))
    for v in range(len(vertices)):
        ok = dist[v] <= options.sensor_range_m
        pts = meas[v][ok][: options.samples]
        if len(pts) < 3:
            order = np.argsort(dist[v])[: options.samples]
            pts = meas[v][order]
        d = pts - pts.mean(axis=0)
        cov = d.T @ d / len(pts)
        a = float(np.linalg.eigvalsh(cov)[-1])
        radii[v] = max(options.circle_scale * math.sqrt(a), options.min_radius_m)
    return radii


def _ring_polygon(x: float, y: float, r: float, sides: int = 12) -> FloatArray:
    t = 2 * np.pi * np.arange(sides) / sides
    return np.column_stack([x + r * np.cos(t), y + r * np.sin(t)])


def _wall_runs(
    poly: FloatArray, segments: FloatArray, step: float, tol: float
) -> list[tuple[FloatArray, FloatArray]]:
    """The pieces of a polygon's edges that lie on walls (door openings and cuts left out)."""
    out: list[tuple[FloatArray, FloatArray]] = []
    for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        length = float(np.hypot(*(b - a)))
        k = max(3, math.ceil(length / step) + 1)
        t = np.linspace(0.0, 1.0, k)
        pts = a + t[:, None] * (b - a)
        on = _dist_to_segments(pts, segments) <= tol
        # a run of covered samples is a wall piece; its ends are the last covered samples
        edges = np.diff(np.concatenate([[0], on.astype(np.int8), [0]]))
        for s0, s1 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1, strict=True):
            if s1 > s0:
                out.append((pts[s0], pts[s1]))
    return out


def _cell_features(
    poly: FloatArray, geometry: MapGeometry, options: LemOptions, rng: np.random.Generator
) -> Features:
    pieces = _wall_runs(poly, geometry.segments, options.wall_step_m, options.wall_tolerance_m)
    loops = [poly]
    for solid in geometry.solids:
        if _inside(solid.mean(axis=0)[None], poly)[0]:
            loops.append(solid)
    for x, y, r in geometry.discs:
        if _inside(np.array([[x, y]]), poly)[0]:
            loops.append(_ring_polygon(float(x), float(y), float(r)))
    for obstacle in loops[1:]:
        pieces.extend(zip(obstacle, np.roll(obstacle, -1, axis=0), strict=True))
    if not pieces:
        return Features(np.zeros((0, 3)), np.zeros((0, 6)))
    ends = np.array([[p[0], p[1], q[0], q[1]] for p, q in pieces])
    verts, inverse = np.unique(np.round(ends.reshape(-1, 2), 6), axis=0, return_inverse=True)
    radii = _circle_radii(verts, poly, options, rng)
    idx = inverse.reshape(-1, 2)
    discs = np.column_stack([verts, radii])
    caps = np.column_stack([verts[idx[:, 0]], radii[idx[:, 0]], verts[idx[:, 1]], radii[idx[:, 1]]])
    return Features(discs, caps)


def scan_features(
    points: npt.ArrayLike, ranges: npt.ArrayLike, options: LemOptions
) -> tuple[FloatArray, FloatArray]:
    """Circles and joins of one scan's points (in scan order).

    Each point is the circle of a single measurement at its range; consecutive points closer
    than ``max_gap_m`` are joined by a capsule (the line features) [G].

    Returns:
        ``(discs (P, 3), capsules (J, 6))``.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    r = measurement_radius(np.asarray(ranges, dtype=np.float64).reshape(-1), options)
    if len(p) < 2:
        return np.column_stack([p, r]).reshape(-1, 3), np.zeros((0, 6))
    nxt = np.roll(np.arange(len(p)), -1)
    gap = np.hypot(*(p[nxt] - p).T)
    join = np.flatnonzero(gap <= options.max_gap_m)
    caps = np.column_stack([p[join], r[join], p[nxt[join]], r[nxt[join]]]).reshape(-1, 6)
    return np.column_stack([p, r]), caps


def _visible_features(
    poly: FloatArray, segments: FloatArray, options: LemOptions, rng: np.random.Generator
) -> Features:
    poses = _sample_in(poly, options.visible_poses, rng)
    discs: list[FloatArray] = []
    caps: list[FloatArray] = []
    for x, y in poses:
        pts = reference_scan(
            segments, (float(x), float(y)), options.visible_rays, options.sensor_range_m
        )
        d, c = scan_features(pts, np.hypot(pts[:, 0] - x, pts[:, 1] - y), options)
        discs.append(d)
        caps.append(c)
    return Features(np.vstack(discs), np.vstack(caps))


def _wall_points(features: Features, step: float) -> FloatArray:
    out: list[FloatArray] = []
    for x0, y0, _r0, x1, y1, _r1 in features.capsules:
        length = math.hypot(x1 - x0, y1 - y0)
        k = max(2, int(length / step) + 1)
        t = np.linspace(0.0, 1.0, k)
        out.append(np.column_stack([x0 + t * (x1 - x0), y0 + t * (y1 - y0)]))
    return np.vstack(out) if out else np.zeros((0, 2))


def reference_scan(
    segments: npt.ArrayLike, origin: tuple[float, float], rays: int, max_range: float
) -> FloatArray:
    """Noise-free 360° scan points (world frame) from ``origin``; rays hitting nothing dropped."""
    segs = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    ang = 2 * np.pi * np.arange(rays) / rays
    d = np.column_stack([np.cos(ang), np.sin(ang)])  # (R, 2)
    a = segs[:, 0:2] - np.asarray(origin)
    e = segs[:, 2:4] - segs[:, 0:2]
    denom = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (a[None, :, 0] * e[None, :, 1] - a[None, :, 1] * e[None, :, 0]) / denom
        t = (a[None, :, 0] * d[:, None, 1] - a[None, :, 1] * d[:, None, 0]) / denom
    ok = (np.abs(denom) > 1e-12) & (s > 1e-9) & (t >= 0) & (t <= 1)
    s = np.where(ok, s, np.inf).min(axis=1)
    hit = s < max_range
    return np.asarray(np.asarray(origin) + d[hit] * s[hit, None], dtype=np.float64)


def _disc_segments(discs: FloatArray, sides: int = 24) -> FloatArray:
    out = []
    for x, y, r in discs:
        ring = _ring_polygon(float(x), float(y), float(r), sides)
        out.append(np.column_stack([ring, np.roll(ring, -1, axis=0)]))
    return np.vstack(out) if out else np.zeros((0, 4))


def build_lemset(geometry: MapGeometry, options: LemOptions, rng: np.random.Generator) -> LemSet:
    """Build every TLEM of a map (see the module text).

    Args:
        geometry: The map's walls and subdivisions.
        options: How LEMs are built.
        rng: Draws the simulated corner measurements.

    Returns:
        The LEM set.

    Raises:
        ValueError: The map has no subdivisions.
    """
    if not geometry.cells:
        raise ValueError(f"map {geometry.name!r} has no convex subdivisions to build LEMs for")
    t = options.template
    k = options.rotations
    angles = 2 * np.pi * (np.arange(k) + 1) / k
    all_segments = np.vstack([geometry.segments, _disc_segments(geometry.discs)])
    ids, polys, feats, rasters, rings, rows, cols, evrs, scans = ([] for _ in range(9))
    centroids, centres = [], []
    v_owner, v_points, v_ring, v_rows, v_cols = ([] for _ in range(5))
    mounts = options.view_mount_poses()
    # the robot's centre is no closer to a wall than its farthest sonar (which is on its body)
    reach = 0.0 if mounts is None else float(np.hypot(mounts[:, 0], mounts[:, 1]).max())
    clearance = max(options.viewpoint_clearance_m, reach)
    for cid, poly_in in geometry.cells:
        poly = np.asarray(poly_in, dtype=np.float64)
        if options.tlem_source == "visible":
            f = _visible_features(poly, all_segments, options, rng)
        else:
            f = _cell_features(poly, geometry, options, rng)
        centroid = poly.mean(axis=0) if len(poly) else np.zeros(2)
        area_c = _area_centroid(poly)
        raster, centre = centred_raster(f, t, (float(area_c[0]), float(area_c[1])))
        rot = np.stack([rasterize(f, t, centre, float(a)) for a in angles])
        r_prof, c_prof = profiles(rot)
        wall_pts = _wall_points(f, options.wall_step_m) - np.asarray(centre)
        ids.append(cid)
        polys.append(poly)
        feats.append(f)
        rasters.append(raster)
        rings.append(ring_profile(raster))
        rows.append(r_prof)
        cols.append(c_prof)
        evrs.append(tuple(evr_vectors(wall_pts, options.orientation)))
        scans.append(
            reference_scan(
                all_segments,
                (float(area_c[0]), float(area_c[1])),
                options.reference_rays,
                options.sensor_range_m,
            )
        )
        centroids.append(area_c)
        centres.append(centre)
        del centroid
        j = len(ids) - 1
        if options.tlem_source == "viewpoints":
            vps = grid_viewpoints(poly, all_segments, options.viewpoint_spacing_m, clearance)
            vr, vrows, vcols = view_templates(vps, all_segments, options)
            vps = np.repeat(vps, views_per_viewpoint(options), axis=0)
        else:  # the subdivision's TLEM is its one template
            vps = np.asarray(centre, dtype=np.float64)[None, :]
            vr = np.rint(rings[-1] * _ring_cells(t.size))[None].astype(np.uint16)
            half = k // 2  # θ + π is the reversed profile (views module)
            vrows = np.count_nonzero(rot[:half], axis=2).astype(np.uint16)[None]
            vcols = np.count_nonzero(rot[:half], axis=1).astype(np.uint16)[None]
        v_owner.append(np.full(len(vps), j, dtype=np.intp))
        v_points.append(vps)
        v_ring.append(vr)
        v_rows.append(vrows)
        v_cols.append(vcols)
    cen = np.asarray(centroids, dtype=np.float64)
    dist = np.hypot(*(cen[:, None, :] - cen[None, :, :]).transpose(2, 0, 1))
    return LemSet(
        name=geometry.name,
        options=options,
        ids=tuple(ids),
        polygons=tuple(polys),
        centroids=cen,
        centres=np.asarray(centres, dtype=np.float64),
        features=tuple(feats),
        rasters=np.stack(rasters),
        ring=np.stack(rings),
        rows=np.stack(rows),
        cols=np.stack(cols),
        evr=tuple(evrs),
        reference_scans=tuple(scans),
        distances=np.asarray(dist, dtype=np.float64),
        views=ViewTemplates.from_counts(
            np.concatenate(v_owner),
            np.vstack(v_points),
            np.vstack(v_ring),
            np.concatenate(v_rows),
            np.concatenate(v_cols),
        ),
    )


def _ring_cells(size: int) -> FloatArray:
    from smartloc_lem.rpt import ring_index

    return ring_index(size)[1]


def _area_centroid(poly: FloatArray) -> FloatArray:
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2.0
    if abs(area) < 1e-12:
        return np.asarray(poly.mean(axis=0), dtype=np.float64)
    cx = ((x + xn) * cross).sum() / (6.0 * area)
    cy = ((y + yn) * cross).sum() / (6.0 * area)
    return np.array([cx, cy])


# --------------------------------------------------------------------------- file format


def _pack(arrays: list[FloatArray], width: int) -> tuple[FloatArray, npt.NDArray[np.int64]]:
    offsets = np.cumsum([0] + [len(a) for a in arrays]).astype(np.int64)
    flat = np.vstack([np.asarray(a).reshape(-1, width) for a in arrays]) if arrays else None
    return (np.zeros((0, width)) if flat is None else flat), offsets


def _unpack(flat: FloatArray, offsets: npt.NDArray[np.int64]) -> list[FloatArray]:
    return [np.asarray(flat[offsets[i] : offsets[i + 1]]) for i in range(len(offsets) - 1)]


def _savez(path: Path, **arrays: npt.ArrayLike) -> None:
    """``numpy.savez_compressed`` with the fastest deflate level.

    The same ``.npz`` (a zip of ``.npy`` files, read by ``numpy.load``), written with deflate
    level 1 instead of zlib's default: office_floor's set is 15.1 MB instead of 14.2 MB and is
    written in about a tenth of the time (0.6 s against 4.8 s, measured under load).
    """
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
        for name, value in arrays.items():
            with zf.open(f"{name}.npy", "w", force_zip64=True) as fh:
                np.lib.format.write_array(fh, np.asanyarray(value), allow_pickle=False)


def save_lemset(lemset: LemSet, path: str | Path) -> None:
    """Write a LEM set as a compressed ``.npz`` of plain arrays.

    Args:
        lemset: The set.
        path: Output file (``.npz`` is added when missing, as numpy does).
    """
    poly, poly_off = _pack(list(lemset.polygons), 2)
    discs, discs_off = _pack([f.discs for f in lemset.features], 3)
    caps, caps_off = _pack([f.capsules for f in lemset.features], 6)
    evr_flat = [v.reshape(-1, 1) for vecs in lemset.evr for v in vecs]
    evr, evr_off = _pack(evr_flat, 1)
    scans, scans_off = _pack(list(lemset.reference_scans), 2)
    meta = {
        "format": "smartloc-lemset",
        "version": FORMAT_VERSION,
        "name": lemset.name,
        "ids": list(lemset.ids),
        "options": lemset.options.model_dump(mode="json"),
    }
    _savez(
        Path(path),
        meta=np.array(json.dumps(meta)),
        polygons=poly,
        polygons_offsets=poly_off,
        discs=discs,
        discs_offsets=discs_off,
        capsules=caps,
        capsules_offsets=caps_off,
        evr=evr,
        evr_offsets=evr_off,
        scans=scans,
        scans_offsets=scans_off,
        centroids=lemset.centroids,
        centres=lemset.centres,
        rasters=np.packbits(lemset.rasters, axis=-1),
        ring=lemset.ring,
        rows=lemset.rows.astype(np.float32),
        cols=lemset.cols.astype(np.float32),
        distances=lemset.distances,
        view_owner=lemset.views.owner.astype(np.int32),
        view_points=lemset.views.points,
        view_ring=lemset.views.ring_counts,
        view_rows=lemset.views.row_counts,
        view_cols=lemset.views.col_counts,
    )


_KEYS = (
    *("meta", "polygons", "polygons_offsets", "discs", "discs_offsets", "capsules"),
    *("capsules_offsets", "evr", "evr_offsets", "scans", "scans_offsets", "centroids"),
    *("centres", "rasters", "ring", "rows", "cols", "distances"),
    *("view_owner", "view_points", "view_ring", "view_rows", "view_cols"),
)


def _fail(path: Path, message: str) -> LemSetFileError:
    return LemSetFileError(
        [Diagnostic(message=message, file=str(path))],
        f"{path}: not a usable LEM set ({message}); rebuild it with 'smartloc lem build'",
    )


def load_lemset(path: str | Path) -> LemSet:
    """Read a LEM set written by :func:`save_lemset` (no pickle).

    Raises:
        LemSetFileError: The file is missing, not an ``.npz``, of another version or damaged.
    """
    p = Path(path)
    if p.is_dir():
        raise _fail(p, "a folder, not a LEM set file")
    if not p.is_file():
        raise _fail(p, "no such file")
    try:
        with np.load(p, allow_pickle=False) as z:
            missing = [k for k in _KEYS if k not in z.files]
            if missing:
                raise _fail(p, f"missing arrays {', '.join(missing)}")
            data = {k: z[k] for k in _KEYS}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:  # EOFError: empty file
        raise _fail(p, f"cannot read it as .npz: {exc or type(exc).__name__}") from exc
    try:
        meta = json.loads(str(data["meta"]))
        if meta.get("format") != "smartloc-lemset":
            raise _fail(p, "its 'meta' is not a smartloc LEM set header")
        if meta.get("version") != FORMAT_VERSION:
            raise _fail(p, f"format version {meta.get('version')}, expected {FORMAT_VERSION}")
        options = LemOptions.model_validate(meta["options"])
        ids = tuple(str(i) for i in meta["ids"])
        m = len(ids)
        size = options.template.size
        rasters = np.unpackbits(data["rasters"], axis=-1, count=size).astype(np.bool_)
        discs = _unpack(data["discs"], data["discs_offsets"])
        caps = _unpack(data["capsules"], data["capsules_offsets"])
        evr_all = [v.ravel() for v in _unpack(data["evr"], data["evr_offsets"])]
        shapes_ok = (
            rasters.shape == (m, size, size)
            and data["rows"].shape == (m, options.rotations, size)
            and data["cols"].shape == data["rows"].shape
            and data["ring"].shape == (m, size // 2 + 1)
            and len(discs) == m
            and len(caps) == m
            and len(evr_all) == 4 * m
            and data["distances"].shape == (m, m)
            and _views_ok(data, m, options)
        )
        if not shapes_ok:
            raise _fail(p, "array shapes disagree with its header")
    except (KeyError, TypeError, json.JSONDecodeError, ValidationError) as exc:
        raise _fail(p, f"bad header: {exc}") from exc
    return LemSet(
        name=str(meta["name"]),
        options=options,
        ids=ids,
        polygons=tuple(_unpack(data["polygons"], data["polygons_offsets"])),
        centroids=np.asarray(data["centroids"], dtype=np.float64),
        centres=np.asarray(data["centres"], dtype=np.float64),
        features=tuple(Features(d, c) for d, c in zip(discs, caps, strict=True)),
        rasters=rasters,
        ring=np.asarray(data["ring"], dtype=np.float64),
        rows=np.asarray(data["rows"], dtype=np.float64),
        cols=np.asarray(data["cols"], dtype=np.float64),
        evr=tuple(tuple(evr_all[4 * j : 4 * j + 4]) for j in range(m)),
        reference_scans=tuple(_unpack(data["scans"], data["scans_offsets"])),
        distances=np.asarray(data["distances"], dtype=np.float64),
        views=ViewTemplates.from_counts(
            data["view_owner"],
            data["view_points"],
            data["view_ring"],
            data["view_rows"],
            data["view_cols"],
        ),
    )


def _views_ok(data: dict[str, npt.NDArray[np.generic]], m: int, options: LemOptions) -> bool:
    owner = data["view_owner"]
    v = len(owner)
    size = options.template.size
    return bool(
        owner.ndim == 1
        and v >= m
        and np.issubdtype(owner.dtype, np.integer)
        and np.array_equal(np.unique(owner), np.arange(m))
        and bool(np.all(np.diff(owner) >= 0))
        and data["view_points"].shape == (v, 2)
        and data["view_ring"].shape == (v, size // 2 + 1)
        and data["view_rows"].shape == (v, options.rotations // 2, size)
        and data["view_cols"].shape == (v, options.rotations // 2, size)
        and data["view_rows"].dtype == np.uint16
        and data["view_cols"].dtype == np.uint16
        and data["view_ring"].dtype == np.uint16
    )
