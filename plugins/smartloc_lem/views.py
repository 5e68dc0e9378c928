"""Per-viewpoint target LEMs: what the sonar sees from poses inside each subdivision [G].

The paper draws one target LEM per subdivision from the subdivision's own corners and walls.
A 5 m sonar window, however, sees *part* of a room plus walls beyond its door, so the current
LEM's centre (the coincident point of RPT and 2DSM) and its profiles rarely line up with that
TLEM (docs/lem.md). This module gives each subdivision several templates instead, one per
*viewpoint*: the viewpoints lie on a square grid (``viewpoint_spacing_m``) inside the
subdivision, at least ``viewpoint_clearance_m`` from every wall (its centroid when no grid
point qualifies); from each a noise-free sonar sweep is simulated (``view_beams`` beam
directions, each the nearest return within its ``view_cone_deg`` cone sampled by
``view_rays_per_cone`` rays, returns at incidence beyond ``view_specular_deg`` lost, cut at
the sensor range), and the sweep is drawn *exactly like a CLEM*
(:func:`smartloc_lem.clem.build_clem`) and centred on its own LEM centre.

The sweep's ring geometry is the robot's when ``view_mounts`` is given: each sonar is cast
from its own mounting point along its own heading, as the simulator and the ``lem`` localizer
place it. The robot's heading at a viewpoint is unknown and an uneven ring (a Pioneer's front
and back arrays) is not rotation-invariant, so the template pools the sweeps of the ring at
``view_headings`` headings evenly spread round the viewpoint (their union) [G, chosen by
measurement: docs/lem.md]; the default (``view_mounts`` ``None``) is ``view_beams`` even beam
directions from the viewpoint itself, an even ring at the robot's centre, which needs no
pooling. :func:`ring_mismatch` tells whether a reading's ring is the one a set was drawn with.

Everything the online step needs is precomputed and vectorised: the RPT ring vectors and the
2DSM row/column profiles of every view at the ``K`` rotations ``θ_i`` (as the paper
precomputes its rotated TLEMs), stored as counts and, in memory, as zero-mean unit-norm rows
so that Eq. (3) against all views and rotations is one ``(V·K, D)·(D,)`` product. Turning a
centred LEM by ``θ + π`` reverses its row and column profiles (the template's cell centres
are symmetric about ``P_b``), so the file and the build hold only ``θ_1..θ_{K/2}`` and the
other half is mirrored when the set is loaded [R, exact]. A view's rotated profiles are the
projections of its turned occupied cells (:func:`rotated_profiles`) [G] rather than ``K``
re-rasterisations. (Turning the *current* LEM by ``−θ_i`` instead would store ``K`` times
less, but measured 1–5 points lower top-1 on office_floor, docs/lem.md.)

For the paper's own TLEMs (``tlem_source`` ``walls`` or ``visible``) the same arrays hold one
view per subdivision: its TLEM.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numba
import numpy as np
import numpy.typing as npt

from smartloc_lem.template import centred_raster

if TYPE_CHECKING:
    from smartloc_lem.lemset import LemOptions

__all__ = [
    "SUBCELLS",
    "ViewTemplates",
    "describe_ring",
    "grid_viewpoints",
    "normalise",
    "ring_mismatch",
    "rotated_profiles",
    "sonar_view",
    "view_templates",
    "views_per_viewpoint",
]

FloatArray = npt.NDArray[np.float64]
F32Array = npt.NDArray[np.float32]
IntArray = npt.NDArray[np.intp]


def normalise(a: npt.ArrayLike) -> F32Array:
    """Zero-mean, unit-norm rows (last axis) as float32; a constant row becomes zeros.

    The dot product of two such rows is the normalised cross-correlation of Eq. (3).
    """
    x = np.array(a, dtype=np.float32)
    x -= x.mean(axis=-1, keepdims=True)
    n = np.sqrt(np.einsum("...i,...i->...", x, x))[..., None]
    x /= np.where(n > 1e-12, n, np.inf)
    return x


@dataclass(frozen=True, eq=False)
class ViewTemplates:
    """The templates matched online, ``V`` of them over ``m`` subdivisions.

    Attributes:
        owner: ``(V,)`` subdivision index of each view (non-decreasing).
        points: ``(V, 2)`` viewpoint positions (world), metres; for a paper TLEM its LEM centre.
        ring_counts: ``(V, D/2 + 1)`` occupied cells per RPT ring.
        row_counts: ``(V, K/2, D)`` occupancy per template row at ``θ_i = i·2π/K``,
            ``i = 1..K/2`` (:func:`rotated_profiles` units; the paper's TLEMs: cells). The
            profile at ``θ_i + π`` is this one reversed, so only half is stored.
        col_counts: ``(V, K/2, D)`` the same per template column.
        ring: ``(V, D/2 + 1)`` normalised ring duty ratios (see :func:`normalise`).
        rows: ``(V, K, D)`` normalised row profiles at all ``K`` rotations (the second half
            mirrored from the first when loaded).
        cols: ``(V, K, D)`` normalised column profiles.
    """

    owner: IntArray
    points: FloatArray
    ring_counts: npt.NDArray[np.uint16]
    row_counts: npt.NDArray[np.uint16]
    col_counts: npt.NDArray[np.uint16]
    ring: F32Array
    rows: F32Array
    cols: F32Array

    def __len__(self) -> int:
        return len(self.owner)

    @classmethod
    def from_counts(
        cls,
        owner: npt.ArrayLike,
        points: npt.ArrayLike,
        ring_counts: npt.ArrayLike,
        row_counts: npt.ArrayLike,
        col_counts: npt.ArrayLike,
    ) -> ViewTemplates:
        """Build the normalised arrays from the stored counts."""
        from smartloc_lem.rpt import ring_index

        rc = np.asarray(ring_counts, dtype=np.uint16)
        rows = np.asarray(row_counts, dtype=np.uint16)
        cols = np.asarray(col_counts, dtype=np.uint16)
        size = rows.shape[-1]
        _ring, per_ring = ring_index(size)
        return cls(
            owner=np.asarray(owner, dtype=np.intp),
            points=np.asarray(points, dtype=np.float64).reshape(-1, 2),
            ring_counts=rc,
            row_counts=rows,
            col_counts=cols,
            ring=normalise(rc / np.maximum(per_ring, 1.0)),
            rows=normalise(np.concatenate([rows, rows[..., ::-1]], axis=1)),
            cols=normalise(np.concatenate([cols, cols[..., ::-1]], axis=1)),
        )


def _cast(
    segments: FloatArray, origin: FloatArray, angles: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Range and |cos incidence| of each ray (``inf`` and 0 when nothing is hit)."""
    d = np.column_stack([np.cos(angles), np.sin(angles)])
    a = segments[:, 0:2] - origin
    e = segments[:, 2:4] - segments[:, 0:2]
    denom = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (a[None, :, 0] * e[None, :, 1] - a[None, :, 1] * e[None, :, 0]) / denom
        t = (a[None, :, 0] * d[:, None, 1] - a[None, :, 1] * d[:, None, 0]) / denom
    ok = (np.abs(denom) > 1e-12) & (s > 1e-9) & (t >= 0) & (t <= 1)
    s = np.where(ok, s, np.inf)
    if s.shape[1] == 0:
        return np.full(len(angles), np.inf), np.zeros(len(angles))
    j = np.argmin(s, axis=1)
    rng = s[np.arange(len(angles)), j]
    length = np.maximum(np.hypot(e[:, 0], e[:, 1]), 1e-12)
    normal = np.column_stack([-e[:, 1], e[:, 0]]) / length[:, None]
    cos_inc = np.abs((d * normal[j]).sum(axis=1))
    return np.asarray(rng), np.asarray(cos_inc)


def _cast_from(
    segments: FloatArray, origins: FloatArray, angles: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """:func:`_cast` with one origin per ray: ``origins (R, 2)``, ``angles (R,)``."""
    d = np.column_stack([np.cos(angles), np.sin(angles)])
    if len(segments) == 0:
        return np.full(len(angles), np.inf), np.zeros(len(angles))
    a = segments[None, :, 0:2] - origins[:, None, :]
    e = segments[None, :, 2:4] - segments[None, :, 0:2]
    denom = d[:, None, 0] * e[..., 1] - d[:, None, 1] * e[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (a[..., 0] * e[..., 1] - a[..., 1] * e[..., 0]) / denom
        t = (a[..., 0] * d[:, None, 1] - a[..., 1] * d[:, None, 0]) / denom
    ok = (np.abs(denom) > 1e-12) & (s > 1e-9) & (t >= 0) & (t <= 1)
    s = np.where(ok, s, np.inf)
    j = np.argmin(s, axis=1)
    rng = s[np.arange(len(angles)), j]
    seg_e = segments[:, 2:4] - segments[:, 0:2]
    length = np.maximum(np.hypot(seg_e[:, 0], seg_e[:, 1]), 1e-12)
    normal = np.column_stack([-seg_e[:, 1], seg_e[:, 0]]) / length[:, None]
    cos_inc = np.abs((d * normal[j]).sum(axis=1))
    return np.asarray(rng), np.asarray(cos_inc)


def sonar_view(
    segments: npt.ArrayLike,
    origin: tuple[float, float],
    *,
    beams: int,
    cone_deg: float,
    rays_per_cone: int,
    specular_deg: float,
    max_range: float,
    mounts: npt.ArrayLike | None = None,
    headings: int = 1,
) -> tuple[FloatArray, FloatArray]:
    """A noise-free sonar sweep from ``origin`` (frame: world axes, origin at ``origin``).

    Without ``mounts``, each of ``beams`` evenly spaced beam directions is cast from
    ``origin`` itself (an even ring at the robot's centre). With ``mounts`` (``(S, 3)``: each
    sonar's ``x, y`` in metres and heading in radians in the robot frame), the robot stands
    at ``origin`` with each of ``headings`` headings ``ψ_h = 2πh/headings`` in turn, and every
    sonar's beam is cast from its mounting point ``origin + R(ψ_h)·(x, y)`` along ``ψ_h + θ``;
    the sweep is the union of those ``S·headings`` beams (``beams`` is then unused). Each beam
    reports the nearest return among ``rays_per_cone`` rays across its cone; a ray meeting a
    wall at more than ``specular_deg`` incidence is lost (specular reflection) and ranges at or
    beyond ``max_range`` are no return [G: the simulator's sonar model]. A range is measured
    from the beam's own mounting point, as a sonar reading's.

    Returns:
        ``(points (P, 2), ranges (P,))`` of the beams that returned, in beam order (with
        ``mounts``: heading by heading, sonar by sonar).
    """
    segs = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    o = np.asarray(origin, dtype=np.float64)
    half = math.radians(cone_deg) / 2
    spread = np.linspace(-half, half, rays_per_cone) if rays_per_cone > 1 else np.zeros(1)
    if mounts is not None:
        return _mounted_view(segs, o, np.asarray(mounts, dtype=np.float64), headings, spread,
                             specular_deg, max_range)  # fmt: skip
    # only segments that come within range can be seen
    near = _segment_distance(o, segs) < max_range
    segs = segs[near]
    centres = 2 * np.pi * np.arange(beams) / beams
    angles = (centres[:, None] + spread[None, :]).ravel()
    rng, cos_inc = _cast(segs, o, angles)
    lost = (cos_inc < math.cos(math.radians(specular_deg))) | (rng >= max_range)
    nearest = np.where(lost, np.inf, rng).reshape(beams, -1).min(axis=1)
    ok = np.isfinite(nearest)
    r = nearest[ok]
    pts = np.column_stack([r * np.cos(centres[ok]), r * np.sin(centres[ok])])
    return np.asarray(pts, dtype=np.float64), np.asarray(r, dtype=np.float64)


def _mounted_view(
    segs: FloatArray,
    o: FloatArray,
    mounts: FloatArray,
    headings: int,
    spread: FloatArray,
    specular_deg: float,
    max_range: float,
) -> tuple[FloatArray, FloatArray]:
    """The sweep of a mounted ring at ``headings`` robot headings (see :func:`sonar_view`)."""
    m = mounts.reshape(-1, 3)
    if headings < 1:
        raise ValueError(f"a mounted sweep needs at least one heading, not {headings}")
    psi = 2 * np.pi * np.arange(headings) / headings
    c, s = np.cos(psi)[:, None], np.sin(psi)[:, None]
    ox = o[0] + c * m[None, :, 0] - s * m[None, :, 1]  # (H, S) mounting points, world
    oy = o[1] + s * m[None, :, 0] + c * m[None, :, 1]
    centres = (psi[:, None] + m[None, :, 2]).ravel()  # (H·S,) beam axes
    starts = np.column_stack([ox.ravel(), oy.ravel()])
    reach = max_range + float(np.hypot(m[:, 0], m[:, 1]).max())
    segs = segs[_segment_distance(o, segs) < reach]
    k = len(spread)
    angles = (centres[:, None] + spread[None, :]).ravel()
    rng, cos_inc = _cast_from(segs, np.repeat(starts, k, axis=0), angles)
    lost = (cos_inc < math.cos(math.radians(specular_deg))) | (rng >= max_range)
    nearest = np.where(lost, np.inf, rng).reshape(len(centres), k).min(axis=1)
    ok = np.isfinite(nearest)
    r = nearest[ok]
    pts = starts[ok] - o + r[:, None] * np.column_stack([np.cos(centres[ok]), np.sin(centres[ok])])
    return np.asarray(pts, dtype=np.float64), np.asarray(r, dtype=np.float64)


def _segment_distance(point: FloatArray, segs: FloatArray) -> FloatArray:
    a = segs[:, 0:2]
    d = segs[:, 2:4] - a
    ll = np.maximum((d * d).sum(axis=1), 1e-18)
    t = np.clip(((point - a) * d).sum(axis=1) / ll, 0.0, 1.0)
    q = a + t[:, None] * d
    return np.asarray(np.hypot(*(point - q).T))


def grid_viewpoints(
    polygon: npt.ArrayLike, segments: npt.ArrayLike, spacing_m: float, clearance_m: float
) -> FloatArray:
    """Viewpoints of a subdivision: a square grid inside it, clear of the walls.

    The grid has pitch ``spacing_m`` and starts half a pitch inside the bounding box; points
    outside the polygon or closer than ``clearance_m`` to a wall segment are dropped. When
    none is left, the polygon's area centroid is the only viewpoint.

    Returns:
        ``(V, 2)`` viewpoints, ``V >= 1``.
    """
    from smartloc_lem.lemset import _area_centroid, _dist_to_segments, _inside

    poly = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    segs = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    xs = np.arange(lo[0] + spacing_m / 2, hi[0], spacing_m)
    ys = np.arange(lo[1] + spacing_m / 2, hi[1], spacing_m)
    grid = np.array(np.meshgrid(xs, ys, indexing="ij")).reshape(2, -1).T
    if len(grid):
        grid = grid[_inside(grid, poly)]
    if len(grid):
        grid = grid[_dist_to_segments(grid, segs) >= clearance_m]
    if len(grid) == 0:
        return np.asarray(_area_centroid(poly)[None, :], dtype=np.float64)
    return np.asarray(grid, dtype=np.float64)


#: Each occupied cell is turned as ``SUBCELLS x SUBCELLS`` sample points (a projection
#: without aliasing at oblique angles); counts are in units of ``1/SUBCELLS²`` cell [G].
SUBCELLS = 2


@numba.njit(cache=True)
def _rotated_counts(
    cells: npt.NDArray[np.float64],
    size: int,
    rotations: int,
    first: int,
    sign: float,
    sub: int,
    rows: npt.NDArray[np.int64],
    cols: npt.NDArray[np.int64],
) -> None:  # pragma: no cover - compiled
    half = size / 2.0
    m = sub * sub
    dcol = np.empty(m)
    drow = np.empty(m)
    for i in range(first):
        a = sign * 2.0 * math.pi * (i + 1) / rotations
        ca, sa = math.cos(a), math.sin(a)
        for u in range(sub):  # the turned sample offsets inside a cell
            for w in range(sub):
                ox, oy = (u + 0.5) / sub - 0.5, (w + 0.5) / sub - 0.5
                dcol[u * sub + w] = ca * ox - sa * oy + half
                drow[u * sub + w] = sa * ox + ca * oy + half
        for n in range(cells.shape[0]):
            x, y = cells[n, 0], cells[n, 1]
            bc = ca * x - sa * y  # R(a)·q in cells from P_b
            br = sa * x + ca * y
            for q in range(m):
                vc = bc + dcol[q]
                vr = br + drow[q]
                if 0.0 <= vr < size:  # int() is floor for non-negative values
                    rows[i, int(vr)] += 1
                if 0.0 <= vc < size:
                    cols[i, int(vc)] += 1


def rotated_profiles(
    raster: npt.NDArray[np.bool_],
    rotations: int,
    sign: float = 1.0,
    first: int | None = None,
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Row and column occupancy of a centred raster turned by ``sign·θ_i`` (``i = 1..K``).

    ``θ_i = i·2π/K`` about the template centre ``P_b``. Every occupied cell is turned as
    :data:`SUBCELLS` ² sample points, each counted in the row and the column it lands in
    (samples leaving the template are dropped) [G]: the row/column projections of the turned
    LEM without re-rasterising it ``K`` times.

    Args:
        raster: ``(D, D)`` centred occupancy.
        rotations: ``K``.
        sign: ``+1`` turns counter-clockwise, ``-1`` clockwise.
        first: Compute only ``θ_1..θ_first`` (default all ``K``).

    Returns:
        ``(rows (first, D), cols (first, D))`` in units of ``1/SUBCELLS²`` cell.
    """
    size = raster.shape[0]
    r, c = np.nonzero(raster)
    half = size / 2.0
    cells = np.column_stack([c - half + 0.5, r - half + 0.5]).astype(np.float64)
    n = rotations if first is None else min(first, rotations)
    rows = np.zeros((n, size), dtype=np.int64)
    cols = np.zeros((n, size), dtype=np.int64)
    _rotated_counts(
        np.ascontiguousarray(cells), size, rotations, n, float(sign), SUBCELLS, rows, cols
    )
    return rows, cols


def views_per_viewpoint(options: LemOptions) -> int:
    """Templates per viewpoint: ``view_headings`` with ``view_heading_pooling`` ``separate``."""
    separate = options.view_mounts is not None and options.view_heading_pooling == "separate"
    return options.view_headings if separate else 1


def _sweeps(options: LemOptions) -> list[tuple[FloatArray | None, int]]:
    """``(mounts, headings)`` of each sweep drawn at a viewpoint, one per template."""
    mounts = options.view_mount_poses()
    if mounts is None or options.view_heading_pooling == "union":
        return [(mounts, options.view_headings if mounts is not None else 1)]
    out: list[tuple[FloatArray | None, int]] = []
    for h in range(options.view_headings):  # the ring turned by ψ_h, one sweep each
        psi = 2 * math.pi * h / options.view_headings
        c, s = math.cos(psi), math.sin(psi)
        turned = np.column_stack(
            [
                c * mounts[:, 0] - s * mounts[:, 1],
                s * mounts[:, 0] + c * mounts[:, 1],
                mounts[:, 2] + psi,
            ]
        )
        out.append((turned, 1))
    return out


def view_templates(
    viewpoints: FloatArray, segments: FloatArray, options: LemOptions
) -> tuple[npt.NDArray[np.uint16], npt.NDArray[np.uint16], npt.NDArray[np.uint16]]:
    """Ring, row and column counts of the views from ``viewpoints`` (one subdivision's).

    Each view is a :func:`sonar_view` (with the ring ``options.view_mounts`` at
    ``options.view_headings`` headings when given) drawn by
    :func:`smartloc_lem.clem.build_clem` (so a template is what a CLEM of that sweep would be)
    and centred on its LEM centre.

    Args:
        viewpoints: ``(V, 2)`` positions, world, metres.
        segments: ``(S, 4)`` all walls.
        options: The LEM options (template, circle model, sweep model, ``K``).

    Returns:
        ``(ring (V·n, D/2+1), rows (V·n, K/2, D), cols (V·n, K/2, D))`` counts, ``n`` =
        :func:`views_per_viewpoint` templates per viewpoint, viewpoint by viewpoint.
    """
    from smartloc_lem.clem import ClemOptions, build_clem
    from smartloc_lem.rpt import ring_index

    size = options.template.size
    ring_of, _ = ring_index(size)
    sweeps = _sweeps(options)
    rings, rows, cols = [], [], []
    for (x, y), (mounts, headings) in (
        (p, sweep) for p in viewpoints for sweep in sweeps
    ):  # viewpoint by viewpoint, each with its sweeps
        pts, rr = sonar_view(
            segments,
            (float(x), float(y)),
            beams=options.view_beams,
            cone_deg=options.view_cone_deg,
            rays_per_cone=options.view_rays_per_cone,
            specular_deg=options.view_specular_deg,
            max_range=options.sensor_range_m,
            mounts=mounts,
            headings=headings,
        )
        feats = build_clem(pts, rr, options, ClemOptions())
        start = (float(pts[:, 0].mean()), float(pts[:, 1].mean())) if len(pts) else (0.0, 0.0)
        raster, _centre = centred_raster(feats, options.template, start)
        keep = (ring_of >= 0) & raster.ravel()
        rings.append(np.bincount(ring_of[keep], minlength=size // 2 + 1).astype(np.uint16))
        r, c = rotated_profiles(raster, options.rotations, first=options.rotations // 2)
        rows.append(r.astype(np.uint16))
        cols.append(c.astype(np.uint16))
    return np.stack(rings), np.stack(rows), np.stack(cols)


def describe_ring(mounts: npt.ArrayLike | None) -> str:
    """A ring's geometry in words, for messages.

    Args:
        mounts: ``(S, 3)`` mounting poses (``x, y`` m, heading rad); ``None`` is the default
            templates' even ring at the robot's centre.

    Returns:
        e.g. ``"an even ring at the robot's centre"`` or ``"16 sonars at (x m, y m, θ°):
        (0.069, 0.136, 90), ..."``.
    """
    if mounts is None:
        return "an even ring at the robot's centre: LemOptions.view_mounts none"
    m = np.asarray(mounts, dtype=np.float64).reshape(-1, 3)
    if _is_centred_even(m, 1e-6, 1e-6):
        return f"an even ring of {len(m)} at the robot's centre"
    listed = ", ".join(f"({x:.3f}, {y:.3f}, {math.degrees(t):.0f})" for x, y, t in m[:4])
    if len(m) > 4:
        listed += ", ..."
    return f"{len(m)} sonars at (x m, y m, θ°): {listed}"


def _angle_gap(a: npt.ArrayLike, b: npt.ArrayLike) -> FloatArray:
    d = (np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64) + np.pi) % (
        2 * np.pi
    ) - np.pi
    return np.asarray(np.abs(d), dtype=np.float64)


def _is_centred_even(m: FloatArray, tol_m: float, tol_rad: float) -> bool:
    """All sonars at the centre, headings evenly spread (in any order, any common offset)."""
    if float(np.hypot(m[:, 0], m[:, 1]).max()) > tol_m:
        return False
    h = np.sort(m[:, 2] % (2 * np.pi))
    even = h[0] + 2 * np.pi * np.arange(len(h)) / len(h)
    return bool(_angle_gap(h, even).max() <= tol_rad)


def ring_mismatch(
    view_mounts: npt.ArrayLike | None,
    mounts: npt.ArrayLike,
    tolerance_m: float = 0.02,
    tolerance_deg: float = 2.0,
) -> str | None:
    """How a reading's sonar ring differs from the ring a LEM set's templates were drawn with.

    Args:
        view_mounts: The set's ring (``LemOptions.view_mount_poses()``); ``None`` is the
            default sweep, an even ring at the robot's centre (any count of sonars matches).
        mounts: ``(S, 3)`` the reading's mounting poses (``x, y`` m, heading rad).
        tolerance_m: Largest position difference of a sonar, metres [G].
        tolerance_deg: Largest heading difference of a sonar, degrees [G].

    Returns:
        ``None`` when they match, else what differs (in words).
    """
    m = np.asarray(mounts, dtype=np.float64).reshape(-1, 3)
    tol_rad = math.radians(tolerance_deg)
    if view_mounts is None:
        if _is_centred_even(m, tolerance_m, tol_rad):
            return None
        off = float(np.hypot(m[:, 0], m[:, 1]).max())
        if off > tolerance_m:
            return f"a sonar is mounted {off:.3f} m from the centre (tolerance {tolerance_m:g} m)"
        return f"the {len(m)} headings are not evenly spread (tolerance {tolerance_deg:g}°)"
    v = np.asarray(view_mounts, dtype=np.float64).reshape(-1, 3)
    if len(v) != len(m):
        return f"the readings have {len(m)} sonars, the set's ring {len(v)}"
    dist = np.hypot(*(m[:, :2] - v[:, :2]).T)
    turn = _angle_gap(m[:, 2], v[:, 2])
    bad = np.flatnonzero((dist > tolerance_m) | (turn > tol_rad))
    if len(bad) == 0:
        return None
    i = int(bad[0])
    return (
        f"{len(bad)} of the {len(m)} sonars differ, first sonar {i}: {dist[i]:.3f} m and"
        f" {math.degrees(turn[i]):.1f}° from the set's (tolerance {tolerance_m:g} m,"
        f" {tolerance_deg:g}°)"
    )
