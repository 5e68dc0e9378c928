"""Estimate refinement by beam agreement: the published pose moved to where most beams agree.

The filter's estimate (the weighted mean, or the likelihood-field refinement of it) fits the
beam *endpoints* to the map; the monitors judge the pose by the share of beams whose range
agrees with the ray-cast range within a tolerance (``|z - ẑ| < tol ẑ``, the paper's
reliability). The two optima differ by about a decimetre on cluttered maps, and a grazing
beam along a jagged wall turns a few centimetres across the wall into most of a metre along
the beam. :class:`AgreementRefiner` searches near the estimate for the pose that maximises
that agreement itself, as a scan-matching step after AMCL would [G]:

1. ray cast the scan's beams once at the current pose; each beam's hit point and the wall's
   normal there (the gradient of the smoothed distance transform, precomputed at set-up)
   give a local wall plane per beam;
2. on a ``grid`` x ``grid`` x ``grid`` lattice of poses around the current one, predict every
   beam's range as the distance to its wall plane (no ray casting: one fused numba pass over
   candidates x beams) and score each candidate by the agreement count, ties broken by how
   well the agreeing beams agree;
3. ray cast the best candidate and move there only if its *exact* score beats the current
   one; then shrink the lattice by ``grid // 2`` and repeat for ``rounds`` rounds.

The refined pose stays within ``radius_m`` / ``radius_deg`` of the estimate it started from
and on a free cell of the map; it never scores lower than the start (the exact score decides
every move). Nothing is random, so a refinement replays exactly. The cost is ``rounds + 1``
ray casts of the scan's beams and ``rounds`` passes of ``grid³`` x beams plane predictions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
from numba import njit
from pydantic import BaseModel, ConfigDict, Field, field_validator
from scipy import ndimage

from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.likelihood import distance_transform_cells
from smartloc.maps.raycast import RayCaster
from smartloc.se2 import compose, wrap_angle

__all__ = ["AgreementRefiner", "RefineOptions", "Refinement", "agreement_scores"]

FloatArray = npt.NDArray[np.float64]


class RefineOptions(BaseModel):
    """The ``refine:`` block of the ``mcl`` options: estimate refinement by beam agreement."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    method: Literal["off", "agreement"] = Field(
        "off",
        description="off: publish the filter's estimate; agreement: move it to the nearby pose "
        "where most beams agree with the map within the reliability tolerance [G].",
    )
    radius_m: float = Field(
        0.3, gt=0, description="Farthest the refined pose moves from the estimate, metres [G]."
    )
    radius_deg: float = Field(
        3.0, ge=0, description="Largest heading change of the refinement, degrees [G]."
    )
    grid: int = Field(
        7,
        ge=3,
        le=15,
        description="Candidate poses per axis of each round's lattice (odd; grid³ candidates) [G].",
    )
    rounds: int = Field(
        3,
        ge=1,
        le=8,
        description="Coarse-to-fine rounds; each shrinks the lattice by grid // 2 [G].",
    )
    beams: int | None = Field(
        None,
        ge=4,
        description="Beams the agreement is counted on (evenly subsampled); None: every beam "
        "of the scan [G].",
    )
    max_incidence_deg: float = Field(
        85.0,
        gt=0,
        lt=90,
        description="Beams meeting their wall more obliquely than this (degrees from the "
        "normal) are not predicted: they count as disagreeing for every candidate but the "
        "exact check [G].",
    )
    normal_smoothing_cells: float = Field(
        1.0,
        ge=0,
        description="Gaussian smoothing of the distance transform the wall normals are taken "
        "from, cells (0: none) [G].",
    )
    modes: Literal["all", "tracking"] = Field(
        "all",
        description="When to refine: after every update, or only while tracking (not while "
        "the filter searches globally) [G].",
    )
    reliability_at: Literal["filter", "published"] = Field(
        "filter",
        description="Where the reliability figure the monitors judge is taken: at the "
        "filter's estimate before this refinement (a refined wrong fix on a look-alike place "
        "agrees about as well as a right one), or at the published refined pose; the "
        "reliability_published figure is always the latter [G].",
    )
    shift_samples: bool = Field(
        False,
        description="Also move the samples by the refinement's correction (a rigid motion), "
        "so the next prediction starts from the refined belief; off: the samples are "
        "unchanged [G].",
    )

    @field_validator("grid")
    @classmethod
    def _odd(cls, value: int) -> int:
        if value % 2 == 0:
            raise ValueError(
                f"refine.grid must be odd so the lattice has a centre, e.g. {value + 1}"
            )
        return value

    @property
    def enabled(self) -> bool:
        """Whether the refinement runs at all."""
        return self.method != "off"


@dataclass(frozen=True)
class Refinement:
    """The outcome of one refinement.

    Attributes:
        pose: The refined robot pose ``(x, y, theta)``, metres and radians.
        start: The pose it started from.
        agreement_before: Share of the counted beams agreeing at ``start``.
        agreement_after: Share agreeing at ``pose`` (never below ``agreement_before``).
        moves: Rounds whose best candidate was accepted.
    """

    pose: FloatArray
    start: FloatArray
    agreement_before: float
    agreement_after: float
    moves: int


@njit(cache=True, nogil=True)
def _lattice_round(
    best: npt.NDArray[np.float64],
    start: npt.NDArray[np.float64],
    step_xy: float,
    step_th: float,
    half: int,
    radius_m: float,
    max_turn: float,
    offset: npt.NDArray[np.float64],
    frame: npt.NDArray[np.float64],
    free: npt.NDArray[np.uint8],
    grad_u: npt.NDArray[np.float32],
    grad_v: npt.NDArray[np.float32],
    z: npt.NDArray[np.float64],
    angles: npt.NDArray[np.float64],
    zhat: npt.NDArray[np.float64],
    max_cells: float,
    min_cos: float,
    tolerance: float,
) -> npt.NDArray[np.float64]:
    """One lattice round: the best candidate robot pose by plane-predicted agreement.

    ``frame`` is the grid's ``(origin x, origin y, origin theta, resolution)``; ``z`` and
    ``zhat`` (the exact ranges at ``best``) are in cells. The wall plane of beam ``b`` goes
    through its hit point at ``best`` with the unit normal of the smoothed distance transform
    one cell in front of the wall; a candidate's range of that beam is the distance along it
    to the plane. Candidates off the free cells, farther than ``radius_m`` or turned more
    than ``max_turn`` from ``start`` are skipped.

    Returns:
        ``(x, y, theta, score, centre score)``; the pose is ``best`` when no candidate
        scores above the centre.
    """
    ox, oy, oth, res = frame[0], frame[1], frame[2], frame[3]
    co, so = math.cos(oth), math.sin(oth)
    h, w = free.shape
    nb = z.shape[0]

    def laser_grid(x: float, y: float, th: float) -> tuple[float, float, float]:
        c, s = math.cos(th), math.sin(th)
        lx = x + c * offset[0] - s * offset[1]
        ly = y + s * offset[0] + c * offset[1]
        dx, dy = lx - ox, ly - oy
        return (co * dx + so * dy) / res, (-so * dx + co * dy) / res, th + offset[2] - oth

    u0, v0, h0 = laser_grid(best[0], best[1], best[2])
    k0 = np.empty(nb)
    nu = np.empty(nb)
    nv = np.empty(nb)
    zp = np.empty(nb)
    ap = np.empty(nb)
    n = 0
    for b in range(nb):
        if zhat[b] >= max_cells:
            continue
        a = h0 + angles[b]
        c, s = math.cos(a), math.sin(a)
        hu = u0 + zhat[b] * c
        hv = v0 + zhat[b] * s
        col = math.floor(hu - c)
        row = math.floor(hv - s)
        if row < 0 or row >= h or col < 0 or col >= w:
            continue
        gu = float(grad_u[row, col])
        gv = float(grad_v[row, col])
        norm = math.hypot(gu, gv)
        if norm <= 1e-3:
            continue
        nu[n] = gu / norm
        nv[n] = gv / norm
        k0[n] = nu[n] * hu + nv[n] * hv
        zp[n] = z[b]
        ap[n] = angles[b]
        n += 1
    scale = 1.0 / (n + 1.0)
    inv = np.empty(n)
    out = np.empty(5)
    out[0], out[1], out[2] = best[0], best[1], best[2]
    best_score = -1.0
    centre = -1.0
    for t in range(-half, half + 1):
        th = best[2] + t * step_th
        if abs(th - start[2]) > max_turn:
            continue
        ht = th + offset[2] - oth
        for b in range(n):
            den = nu[b] * math.cos(ht + ap[b]) + nv[b] * math.sin(ht + ap[b])
            inv[b] = 1.0 / den if den < -min_cos else 0.0
        for i in range(-half, half + 1):
            x = best[0] + i * step_xy
            for j in range(-half, half + 1):
                y = best[1] + j * step_xy
                if math.hypot(x - start[0], y - start[1]) > radius_m:
                    continue
                dx, dy = x - ox, y - oy
                col = math.floor((co * dx + so * dy) / res)
                row = math.floor((-so * dx + co * dy) / res)
                if row < 0 or row >= h or col < 0 or col >= w or free[row, col] == 0:
                    continue
                u, v, _ = laser_grid(x, y, th)
                count = 0.0
                margin = 0.0
                # A candidate that cannot reach the best count any more is dropped (the
                # margin term is below 1); the centre is always scored in full.
                bound = best_score - 1.0 if not (t == 0 and i == 0 and j == 0) else -2.0
                for b in range(n):
                    if count + (n - b) < bound:
                        break
                    if inv[b] == 0.0:
                        continue
                    zh = (k0[b] - nu[b] * u - nv[b] * v) * inv[b]
                    if zh <= 0.0:
                        continue
                    r = abs(zp[b] - zh)
                    lim = tolerance * zh
                    if r < lim:
                        count += 1.0
                        margin += 1.0 - r / lim
                score = count + margin * scale
                if t == 0 and i == 0 and j == 0:
                    centre = score
                if score > best_score:
                    best_score = score
                    out[0], out[1], out[2] = x, y, th
    out[3] = best_score
    out[4] = centre
    return out


def agreement_scores(
    z: npt.ArrayLike, zhat: npt.ArrayLike, tolerance: float
) -> npt.NDArray[np.float64]:
    """Agreement score per row of expected ranges: the count, ties broken by the margin.

    A beam agrees when ``|z - ẑ| < tolerance ẑ``; the score is the number of agreeing beams
    plus ``sum(1 - |z - ẑ| / (tolerance ẑ)) / (B + 1)`` over them, which is below 1, so a
    higher score never has fewer agreeing beams.

    Args:
        z: ``(B,)`` measured ranges (only returned beams).
        zhat: ``(N, B)`` or ``(B,)`` expected ranges, same units.
        tolerance: The relative tolerance.

    Returns:
        ``(N,)`` scores.
    """
    zz = np.asarray(z, dtype=np.float64)
    zh = np.atleast_2d(np.asarray(zhat, dtype=np.float64))
    lim = tolerance * zh
    r = np.abs(zz[None, :] - zh)
    agree = (r < lim) & (zh > 0)
    margin = np.where(agree, 1.0 - r / np.where(lim > 0, lim, 1.0), 0.0)
    return np.asarray(agree.sum(axis=1) + margin.sum(axis=1) / (zz.size + 1.0), dtype=np.float64)


class AgreementRefiner:
    """Moves a pose to where most beams agree with the map (see the module docstring).

    Args:
        grid: The map.
        raycaster: The filter's ray caster on ``grid`` (its blocked cells define the walls).
        options: The refinement options.
        unknown_is_occupied: Whether unknown cells are walls for the normals (as for the
            ray caster; the filter's default).
    """

    def __init__(
        self,
        grid: OccupancyGrid,
        raycaster: RayCaster,
        options: RefineOptions,
        *,
        unknown_is_occupied: bool = True,
    ) -> None:
        self.grid = grid
        self.raycaster = raycaster
        self.options = options
        blocked = grid.blocked(unknown_is_occupied=unknown_is_occupied)
        dist = distance_transform_cells(blocked).astype(np.float64)
        dist = np.minimum(dist, 10.0)  # normals only matter next to walls
        if options.normal_smoothing_cells > 0:
            dist = ndimage.gaussian_filter(dist, options.normal_smoothing_cells)
        gv, gu = np.gradient(dist)  # rows are v, columns are u
        self._grad_u = np.ascontiguousarray(gu, dtype=np.float32)
        self._grad_v = np.ascontiguousarray(gv, dtype=np.float32)
        self._free = np.ascontiguousarray(grid.free, dtype=np.uint8)
        self._half = options.grid // 2
        self._min_cos = math.cos(math.radians(options.max_incidence_deg))
        o = grid.origin
        self._frame = np.array([o.x, o.y, o.theta, grid.resolution], dtype=np.float64)

    def refine(
        self,
        pose: npt.ArrayLike,
        ranges: npt.ArrayLike,
        angles: npt.ArrayLike,
        laser_offset: npt.ArrayLike,
        max_range: float,
        tolerance: float,
    ) -> Refinement:
        """Refine ``pose`` against one scan.

        Args:
            pose: ``(x, y, theta)`` robot pose to start from, metres and radians.
            ranges: ``(B,)`` measured ranges, metres (non-finite, non-positive and beams at
                or beyond ``max_range`` are not counted).
            angles: ``(B,)`` beam angles in the laser frame, radians.
            laser_offset: The laser's pose on the robot ``(x, y, theta)``.
            max_range: Range at which a beam counts as no return, metres.
            tolerance: A beam agrees when ``|z - ẑ| < tolerance ẑ``.

        Returns:
            The :class:`Refinement`; its pose is ``pose`` itself when nothing nearby agrees
            better.
        """
        o = self.options
        start = np.asarray(pose, dtype=np.float64).reshape(3).copy()
        z_all = np.asarray(ranges, dtype=np.float64).reshape(-1)
        a_all = np.asarray(angles, dtype=np.float64).reshape(-1)
        if o.beams is not None and o.beams < len(z_all):
            idx = np.unique(np.round(np.linspace(0, len(z_all) - 1, o.beams)).astype(np.int64))
            z_all, a_all = z_all[idx], a_all[idx]
        returned = np.isfinite(z_all) & (z_all > 0) & (z_all < max_range)
        n_counted = int(returned.sum())
        if n_counted == 0:
            return Refinement(start, start.copy(), 0.0, 0.0, 0)
        z = np.ascontiguousarray(z_all[returned])
        a = np.ascontiguousarray(a_all[returned])
        offset = np.asarray(laser_offset, dtype=np.float64).reshape(3)
        res = self.grid.resolution
        z_cells = z / res

        def exact(robot: FloatArray) -> tuple[float, FloatArray]:
            zh = np.asarray(
                self.raycaster.ranges(compose(robot, offset)[None, :], a, max_range)[0],
                dtype=np.float64,
            )
            return float(agreement_scores(z, zh, tolerance)[0]), zh

        best = start.copy()
        best_score, best_zhat = exact(best)
        score_before = best_score
        step_xy = o.radius_m / self._half
        step_th = math.radians(o.radius_deg) / self._half
        max_turn = math.radians(o.radius_deg) + 1e-12
        moves = 0
        for _ in range(o.rounds):
            found = _lattice_round(
                best,
                start,
                step_xy,
                step_th,
                self._half,
                o.radius_m + 1e-12,
                max_turn,
                offset,
                self._frame,
                self._free,
                self._grad_u,
                self._grad_v,
                z_cells,
                a,
                best_zhat / res,
                max_range / res,
                self._min_cos,
                tolerance,
            )
            if found[3] > found[4]:
                candidate = found[:3].copy()
                score, zhat = exact(candidate)
                if score > best_score:
                    best, best_score, best_zhat = candidate, score, zhat
                    moves += 1
            step_xy /= self._half
            step_th /= self._half
        best[2] = float(wrap_angle(best[2]))
        return Refinement(
            pose=best,
            start=start,
            agreement_before=math.floor(score_before) / n_counted,
            agreement_after=math.floor(best_score) / n_counted,
            moves=moves,
        )
