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
from pydantic import BaseModel, ConfigDict, Field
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
def _plane_scores(
    headings: npt.NDArray[np.float64],
    lasers: npt.NDArray[np.float64],
    z: npt.NDArray[np.float64],
    angles: npt.NDArray[np.float64],
    hit_u: npt.NDArray[np.float64],
    hit_v: npt.NDArray[np.float64],
    nrm_u: npt.NDArray[np.float64],
    nrm_v: npt.NDArray[np.float64],
    min_cos: float,
    tolerance: float,
) -> npt.NDArray[np.float64]:
    """Agreement scores by plane prediction, ``(T, P)`` for T laser headings x P positions.

    ``lasers[t, p]`` is the laser position (grid frame, cells) of candidate ``(t, p)``, whose
    laser heading is ``headings[t]``; beam ``b`` is predicted to end on the plane through
    ``(hit_u, hit_v)[b]`` with the unit normal ``(nrm_u, nrm_v)[b]`` (every beam given is
    planar). The heading terms are computed once per heading, so the inner loop holds no
    trigonometry.
    """
    nt = headings.shape[0]
    npos = lasers.shape[1]
    nb = z.shape[0]
    out = np.zeros((nt, npos))
    scale = 1.0 / (nb + 1.0)
    inv = np.empty(nb)
    k0 = np.empty(nb)
    use = np.empty(nb, dtype=np.bool_)
    for b in range(nb):
        k0[b] = nrm_u[b] * hit_u[b] + nrm_v[b] * hit_v[b]
    for t in range(nt):
        for b in range(nb):
            a = headings[t] + angles[b]
            den = nrm_u[b] * math.cos(a) + nrm_v[b] * math.sin(a)
            use[b] = den < -min_cos
            inv[b] = 1.0 / den if use[b] else 0.0
        for p in range(npos):
            u = lasers[t, p, 0]
            v = lasers[t, p, 1]
            count = 0.0
            margin = 0.0
            for b in range(nb):
                if not use[b]:
                    continue
                zh = (k0[b] - nrm_u[b] * u - nrm_v[b] * v) * inv[b]
                if zh <= 0.0:
                    continue
                r = abs(z[b] - zh)
                lim = tolerance * zh
                if r < lim:
                    count += 1.0
                    margin += 1.0 - r / lim
            out[t, p] = count + margin * scale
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


def _offsets(half: int) -> tuple[FloatArray, FloatArray]:
    """Lattice offsets in steps: ``(P, 2)`` positions (P = (2 half + 1)²) and the headings."""
    r = np.arange(-half, half + 1, dtype=np.float64)
    gx, gy = np.meshgrid(r, r, indexing="ij")
    return np.stack([gx.ravel(), gy.ravel()], axis=1), r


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
        self._free = np.asarray(grid.free, dtype=bool)
        half = options.grid // 2
        self._half = half
        self._xy_steps, self._th_steps = _offsets(half)
        self._centre = (half, len(self._xy_steps) // 2)
        self._min_cos = math.cos(math.radians(options.max_incidence_deg))

    def _is_free(self, xy: FloatArray) -> npt.NDArray[np.bool_]:
        rc = self.grid.world_to_cell(xy)
        inside = self.grid.contains_cell(rc)
        out = np.zeros(len(xy), dtype=bool)
        out[inside] = self._free[rc[inside, 0], rc[inside, 1]]
        return out

    def _planes(
        self,
        laser_grid: FloatArray,
        zhat_cells: FloatArray,
        angles: FloatArray,
        hit: npt.NDArray[np.bool_],
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, npt.NDArray[np.bool_]]:
        """Hit points and unit wall normals (grid frame, cells) of the beams that hit."""
        a = laser_grid[2] + angles
        c, s = np.cos(a), np.sin(a)
        hu = laser_grid[0] + zhat_cells * c
        hv = laser_grid[1] + zhat_cells * s
        # The normal one cell in front of the wall, on the free side the beam came through.
        col = np.floor(hu - c).astype(np.int64)
        row = np.floor(hv - s).astype(np.int64)
        h, w = self._grad_u.shape
        ok = hit & (row >= 0) & (row < h) & (col >= 0) & (col < w)
        nu = np.zeros_like(hu)
        nv = np.zeros_like(hv)
        nu[ok] = self._grad_u[row[ok], col[ok]]
        nv[ok] = self._grad_v[row[ok], col[ok]]
        norm = np.hypot(nu, nv)
        ok &= norm > 1e-3
        nu = np.where(ok, nu / np.where(norm > 0, norm, 1.0), 0.0)
        nv = np.where(ok, nv / np.where(norm > 0, norm, 1.0), 0.0)
        return hu, hv, nu, nv, ok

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
        origin_th = self.grid.origin.theta
        moves = 0
        for _ in range(o.rounds):
            xy = best[None, :2] + self._xy_steps * step_xy  # (P, 2) robot positions
            th = best[2] + self._th_steps * step_th  # (T,) robot headings
            allowed_xy = np.hypot(*(xy - start[None, :2]).T) <= o.radius_m + 1e-12
            allowed_xy &= self._is_free(xy)
            allowed_th = np.abs(th - start[2]) <= max_turn
            c, s = np.cos(th), np.sin(th)
            lx = xy[None, :, 0] + (c * offset[0] - s * offset[1])[:, None]  # (T, P)
            ly = xy[None, :, 1] + (s * offset[0] + c * offset[1])[:, None]
            lasers = self.grid.world_to_grid(np.stack([lx, ly], axis=-1))
            headings = th + offset[2] - origin_th
            t0, p0 = self._centre
            centre = np.array([lasers[t0, p0, 0], lasers[t0, p0, 1], headings[t0]])
            hu, hv, nu, nv, planar = self._planes(centre, best_zhat / res, a, best_zhat < max_range)
            predicted = _plane_scores(
                np.ascontiguousarray(headings),
                np.ascontiguousarray(lasers),
                np.ascontiguousarray(z_cells[planar]),
                np.ascontiguousarray(a[planar]),
                hu[planar],
                hv[planar],
                nu[planar],
                nv[planar],
                self._min_cos,
                tolerance,
            )
            predicted[~allowed_th, :] = -1.0
            predicted[:, ~allowed_xy] = -1.0
            t, p = np.unravel_index(int(np.argmax(predicted)), predicted.shape)
            if predicted[t, p] > predicted[t0, p0]:
                candidate = np.array([xy[p, 0], xy[p, 1], th[t]])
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
