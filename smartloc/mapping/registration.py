"""Scan registration by the range-image gradient method over 27 candidate poses (seed 001).

[S outline, G details — ALGORITHMS II.3] Around the odometry prediction ``x_c`` the 3x3x3 grid
``x_c + (iΔx, jΔy, kΔθ)``, ``i, j, k ∈ {-1, 0, 1}`` is evaluated: each candidate's certainty is
the similarity of the scan to the range image ray-cast at it in the *local reference map* (the
map of all earlier registered scans around the robot, so a revisited place is registered
against its earlier scans). The best candidate becomes the new centre; when the centre is
already the best, the steps are halved. The search stops when the steps fall below
``(min_step_xy, min_step_theta)`` or after ``max_iterations``. A scan whose best certainty stays
below ``threshold`` is discarded.

The search maximises RISF (:func:`smartloc.similarity.risf`), times ASF
(:func:`smartloc.similarity.angle_similarity`) when line features are given (the Hough gate
said the surroundings are polygonal); the acceptance test compares RISF alone with the
threshold [G: τ_reg is on the RISF scale].

Additions [G], each an option: when the search from the prediction stays below the threshold
it is repeated from the prediction turned by each of ``retry_turns_deg`` (raw odometry heading
is poor) and the most certain result is kept; ``similarity="endpoint"`` scores a candidate by
the distances of the beam endpoints to the reference's occupied cells instead of ray casting;
``prior_sigma_xy`` weights candidates by a Gaussian odometry prior.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage

from smartloc.io.records import LaserScan
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.raycast import ExactRayCaster, RayCastOptions
from smartloc.se2 import compose, wrap_angle
from smartloc.similarity import LineFeature, angle_similarity, risf

__all__ = [
    "CANDIDATE_OFFSETS",
    "LineExtractor",
    "RegistrationOptions",
    "RegistrationResult",
    "register_scan",
]

FloatArray = npt.NDArray[np.float64]

#: The 27 unit offsets (i, j, k) of the candidate grid, the centre first.
CANDIDATE_OFFSETS: npt.NDArray[np.float64] = np.array(
    sorted(
        ((i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)),
        key=lambda o: (o != (0, 0, 0), o),
    ),
    dtype=np.float64,
)

#: Line features of an expected range image: ``(ranges, angles, max_range) -> lines``.
LineExtractor = Callable[[FloatArray, FloatArray, float], Sequence[LineFeature]]


class RegistrationOptions(BaseModel):
    """Constants of the 27-candidate search (defaults from ALGORITHMS II.3)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    step_xy: float = Field(0.10, gt=0, description="Initial Δx = Δy, metres [G].")
    step_theta_deg: float = Field(2.0, gt=0, description="Initial Δθ, degrees [G].")
    min_step_xy: float = Field(0.01, gt=0, description="Stop below this Δx, metres [G].")
    min_step_theta_deg: float = Field(0.25, gt=0, description="Stop below this Δθ, deg [G].")
    max_iterations: int = Field(30, ge=1, description="Most candidate evaluations rounds [G].")
    threshold: float = Field(
        0.5, ge=0, le=1, description="Discard the scan when its certainty stays below [G]."
    )
    beams: int = Field(90, ge=4, description="Beams compared per candidate (subsampled) [G].")
    sigma0: float = Field(0.03, gt=0, description="RISF base tolerance, metres [G].")
    sigma_per_metre: float = Field(0.05, ge=0, description="RISF tolerance growth [G].")
    skip_unmapped: bool = Field(
        True,
        description="Compare only beams the reference map can explain (its expected range is "
        "below max range); the local map is partial while it is being built [G].",
    )
    min_beams: int = Field(
        10, ge=1, description="A candidate comparing fewer beams gets certainty 0 [G]."
    )
    prior_sigma_xy: float | None = Field(
        None,
        gt=0,
        description="Odometry prior: candidates are weighted by a Gaussian of their distance "
        "from the prediction with this std, metres; None searches by similarity alone [G].",
    )
    prior_sigma_theta_deg: float = Field(
        5.0, gt=0, description="Odometry prior: heading std, degrees [G]."
    )
    asf_sigma_deg: float = Field(2.0, gt=0, description="ASF angle tolerance, degrees [G].")
    asf_merge_deg: float = Field(
        0.0,
        ge=0,
        description="Before ASF, keep only the strongest of lines whose directions (modulo "
        "180°) are closer than this, degrees; near-duplicate Hough peaks of one wall otherwise "
        "count twice. 0 keeps every line [G].",
    )
    max_range: float | None = Field(
        None, gt=0, description="Compare beams only up to this range, metres (None: sensor's)."
    )
    retry_turns_deg: tuple[float, ...] = Field(
        (-8.0, 8.0, -16.0, 16.0),
        description="When the search from the prediction stays below the threshold, search "
        "again from the prediction turned by each of these angles and keep the best, degrees "
        "(raw odometry heading is poor); () is the paper's single search [G].",
    )
    similarity: Literal["risf", "endpoint"] = Field(
        "risf",
        description="Certainty of a candidate: 'risf' compares the scan with the range image "
        "ray-cast in the reference map (the paper's method [S]); 'endpoint' scores how close "
        "each beam endpoint lies to an occupied reference cell (likelihood field) [G].",
    )
    endpoint_sigma: float = Field(
        0.05,
        gt=0,
        description="endpoint: tolerance of an endpoint's distance to the nearest occupied "
        "cell, metres; its score is exp(-d²/2σ²) [G].",
    )
    endpoint_max_distance: float = Field(
        0.5,
        gt=0,
        description="endpoint: distances are computed up to this, metres; farther endpoints "
        "score 0 [G].",
    )
    endpoint_margin: float = Field(
        1.0,
        gt=0,
        description="endpoint: the distance field covers the scan's endpoints at the "
        "prediction (turned ±10°) plus this margin, metres; farther endpoints score 0 [G].",
    )


@dataclass(frozen=True)
class RegistrationResult:
    """Outcome of registering one scan.

    Attributes:
        pose: The registered robot pose ``x*`` (map frame).
        certainty: The similarity (RISF, or the endpoint score) at ``x*``, in [0, 1] (the
            acceptance test; ASF and the prior only steer the search).
        iterations: Rounds of 27 candidates evaluated (over all restarts).
        accepted: ``certainty >= threshold``.
        feature_matching: Whether ASF was part of the certainty.
        beams_compared: Beams that entered the similarity at ``x*``.
    """

    pose: tuple[float, float, float]
    certainty: float
    iterations: int
    accepted: bool
    feature_matching: bool
    beams_compared: int


@dataclass(frozen=True)
class _TurnedLine:
    """A reference line seen from a pose turned by ``turn`` radians."""

    line: LineFeature
    turn: float

    @property
    def theta(self) -> float:
        return float(self.line.theta + self.turn)

    @property
    def votes(self) -> int:
        return int(self.line.votes)


@dataclass(frozen=True, eq=False)
class _DistanceField:
    """Distances (metres, clipped) to the nearest occupied cell over a crop of the reference."""

    grid: OccupancyGrid
    distance: FloatArray
    max_distance: float

    @classmethod
    def around(
        cls, reference: OccupancyGrid, points: FloatArray, margin: float, max_distance: float
    ) -> _DistanceField:
        """The field over the bounding box of ``points`` (world, ``(K, 2)``) plus ``margin``."""
        res = reference.resolution
        lo = reference.world_to_grid(points.min(axis=0) - margin)
        hi = reference.world_to_grid(points.max(axis=0) + margin)
        c0 = int(np.clip(np.floor(min(lo[0], hi[0])), 0, reference.width))
        c1 = int(np.clip(np.ceil(max(lo[0], hi[0])), 0, reference.width))
        r0 = int(np.clip(np.floor(min(lo[1], hi[1])), 0, reference.height))
        r1 = int(np.clip(np.ceil(max(lo[1], hi[1])), 0, reference.height))
        # free cells around the crop carry the distances past the reference's edge, so a
        # point just beyond a wall on the edge still measures to that wall
        pad = math.ceil(max_distance / res) + 1
        occupied = np.pad(reference.occupied[r0:r1, c0:c1], pad, constant_values=False)
        if not occupied.any():
            distance = np.full(occupied.shape, max_distance)
        else:
            cells = ndimage.distance_transform_edt(~occupied)
            distance = np.minimum(np.asarray(cells, dtype=np.float64) * res, max_distance)
        ox, oy = reference.cell_to_world(np.array([r0 - pad, c0 - pad]))
        crop = OccupancyGrid.from_masks(
            np.zeros(distance.shape, dtype=bool), res, (ox - res / 2, oy - res / 2, 0.0)
        )
        return cls(crop, distance, max_distance)

    def at(self, xy: FloatArray) -> FloatArray:
        """Bilinearly interpolated distance at world points ``(..., 2)``."""
        uv = self.grid.world_to_grid(xy) - 0.5
        h, w = self.distance.shape
        u = uv[..., 0]
        v = uv[..., 1]
        # a cell's whole area is inside (the outer half of an edge cell takes its value)
        inside = (u >= -0.5) & (v >= -0.5) & (u <= w - 0.5) & (v <= h - 0.5)
        i = np.clip(np.floor(u).astype(np.int64), 0, w - 2)
        j = np.clip(np.floor(v).astype(np.int64), 0, h - 2)
        fu = np.clip(u - i, 0.0, 1.0)
        fv = np.clip(v - j, 0.0, 1.0)
        d = self.distance
        value = (
            d[j, i] * (1 - fu) * (1 - fv)
            + d[j, i + 1] * fu * (1 - fv)
            + d[j + 1, i] * (1 - fu) * fv
            + d[j + 1, i + 1] * fu * fv
        )
        return np.where(inside, value, self.max_distance)


def _merged(lines: Sequence[LineFeature], min_gap_deg: float) -> list[LineFeature]:
    """The strongest line of every group of directions closer than ``min_gap_deg``."""
    if min_gap_deg <= 0:
        return list(lines)
    gap = math.radians(min_gap_deg)
    kept: list[LineFeature] = []
    for line in sorted(lines, key=lambda ln: -int(ln.votes)):
        far = all(
            abs((float(line.theta) - float(k.theta) + math.pi / 2) % math.pi - math.pi / 2) >= gap
            for k in kept
        )
        if far:
            kept.append(line)
    return kept


def _endpoints(lasers: FloatArray, z: FloatArray, angles: FloatArray) -> FloatArray:
    heading = lasers[:, 2:3] + angles[None, :]
    return np.stack(
        [lasers[:, 0:1] + z * np.cos(heading), lasers[:, 1:2] + z * np.sin(heading)], axis=-1
    )


def _subset(n: int, wanted: int) -> npt.NDArray[np.int64]:
    if wanted >= n:
        return np.arange(n, dtype=np.int64)
    return np.unique(np.round(np.linspace(0, n - 1, wanted)).astype(np.int64))


def register_scan(
    scan: LaserScan,
    predicted: npt.ArrayLike,
    reference: OccupancyGrid,
    options: RegistrationOptions | None = None,
    *,
    laser_offset: npt.ArrayLike = (0.0, 0.0, 0.0),
    scan_lines: Sequence[LineFeature] = (),
    line_extractor: LineExtractor | None = None,
) -> RegistrationResult:
    """Register a scan against the local reference map, starting at the predicted pose.

    Args:
        scan: The scan to register.
        predicted: The odometry-predicted robot pose (previous registered pose ⊕ motion).
        reference: The local reference map (occupied cells of earlier registered scans).
        options: Search constants.
        laser_offset: The laser's pose on the robot.
        scan_lines: Line features of the scan; with ``line_extractor`` they add ASF.
        line_extractor: Extracts line features from an expected range image.

    Returns:
        The registered pose, its certainty and whether the scan is accepted.
    """
    o = options or RegistrationOptions()
    idx = _subset(scan.n_beams, o.beams)
    z = np.asarray(scan.ranges[idx], dtype=np.float64)
    angles = np.asarray(scan.angles[idx], dtype=np.float64)
    max_range = float(min(scan.max_range, o.max_range or scan.max_range))
    z = np.where(z > max_range, max_range, z)
    offset = np.asarray(laser_offset, dtype=np.float64)
    centre = np.asarray(predicted, dtype=np.float64).copy()
    endpoint_mode = o.similarity == "endpoint"
    field: _DistanceField | None = None
    returned = np.isfinite(z) & (z > 0) & (z < max_range)
    if endpoint_mode:
        z_ret, a_ret = z[returned], angles[returned]
        spread = np.radians([-10.0, 0.0, 10.0])
        around = centre[None, :] + np.column_stack([np.zeros((3, 2)), spread])
        ends = _endpoints(compose(around, offset), z_ret, a_ret).reshape(-1, 2)
        if ends.size == 0:
            ends = centre[None, :2]
        margin = o.endpoint_margin + o.endpoint_max_distance
        field = _DistanceField.around(reference, ends, margin, o.endpoint_max_distance)
    use_features = bool(scan_lines) and line_extractor is not None
    caster = (
        ExactRayCaster(reference, RayCastOptions(unknown_is_occupied=False))
        if use_features or not endpoint_mode
        else None
    )
    sigma_theta = math.radians(o.asf_sigma_deg)
    reference_lines: Sequence[LineFeature] = ()
    if use_features and line_extractor is not None and caster is not None:
        # Line directions in the laser frame depend on the heading only (a translation moves
        # their rho, not their theta): extract the reference lines once, at the prediction,
        # and turn them by each candidate's heading difference.
        all_angles = np.asarray(scan.angles, dtype=np.float64)
        zhat0 = caster.ranges(compose(centre, offset)[None, :], all_angles, max_range)[0]
        reference_lines = _merged(
            line_extractor(np.asarray(zhat0, dtype=np.float64), all_angles, max_range),
            o.asf_merge_deg,
        )
        scan_lines = _merged(scan_lines, o.asf_merge_deg)
    theta0 = float(centre[2])
    origin = centre.copy()
    prior_sigma = (
        None
        if o.prior_sigma_xy is None
        else np.array([o.prior_sigma_xy, o.prior_sigma_xy, math.radians(o.prior_sigma_theta_deg)])
    )

    def certainty(candidates: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        lasers = compose(candidates, offset)
        if field is not None:
            d = field.at(_endpoints(lasers, z[returned], angles[returned]))
            count = np.full(len(candidates), float(returned.sum()))
            sim = (
                np.exp(-0.5 * (d / o.endpoint_sigma) ** 2).mean(axis=1)
                if returned.any()
                else np.zeros(len(candidates))
            )
        else:
            assert caster is not None  # built whenever RISF is the similarity
            zhat = caster.ranges(lasers, angles, max_range)
            sim, count = risf(
                z,
                zhat,
                max_range,
                sigma0=o.sigma0,
                sigma_per_metre=o.sigma_per_metre,
                skip_unmapped=o.skip_unmapped,
            )
        sim = np.where(count >= o.min_beams, sim, 0.0)
        score = sim
        if use_features:
            asf = np.array(
                [
                    angle_similarity(
                        scan_lines,
                        [_TurnedLine(ln, theta0 - float(c[2])) for ln in reference_lines],
                        sigma_theta,
                    )
                    for c in candidates
                ]
            )
            score = sim * asf
        if prior_sigma is not None:
            d = candidates - origin[None, :]
            d[:, 2] = wrap_angle(d[:, 2])
            score = score * np.exp(-0.5 * np.sum((d / prior_sigma[None, :]) ** 2, axis=1))
        return score, sim, count

    steps0 = np.array([o.step_xy, o.step_xy, math.radians(o.step_theta_deg)])
    min_steps = np.array([o.min_step_xy, o.min_step_xy, math.radians(o.min_step_theta_deg)])

    def search(start: FloatArray) -> tuple[FloatArray, float, float, int]:
        """Hill-climb the 27-candidate grid from ``start``: pose, certainty, beams, rounds."""
        centre, steps = start.copy(), steps0.copy()
        best_value, best_count, rounds = 0.0, 0.0, 0
        kept: tuple[FloatArray, FloatArray, FloatArray] | None = None  # the centre's scores
        while rounds < o.max_iterations:
            rounds += 1
            candidates = centre[None, :] + CANDIDATE_OFFSETS * steps[None, :]
            candidates[:, 2] = wrap_angle(candidates[:, 2])
            if kept is None:
                scores, values, counts = certainty(candidates)
            else:
                # the centre was scored in the previous round (as its centre or its best)
                rest = certainty(candidates[1:])
                joined = [np.concatenate([k, r]) for k, r in zip(kept, rest, strict=True)]
                scores, values, counts = joined
            best = int(np.argmax(scores))
            best_value, best_count = float(values[best]), float(counts[best])
            kept = (scores[best : best + 1], values[best : best + 1], counts[best : best + 1])
            if best != 0 and scores[best] > scores[0]:
                centre = candidates[best]
            else:
                kept = (scores[:1], values[:1], counts[:1])
                steps = steps / 2.0
                if np.all(steps < min_steps):
                    break
        return centre, best_value, best_count, rounds

    centre, best_value, best_count, iterations = search(origin)
    if best_value < o.threshold:
        # The odometry heading can be off by more than the local search reaches: try again
        # from turned starts and keep the most certain result.
        for turn in o.retry_turns_deg:
            start = origin + np.array([0.0, 0.0, math.radians(turn)])
            pose, value, count, rounds = search(start)
            iterations += rounds
            if value > best_value:
                centre, best_value, best_count = pose, value, count
    return RegistrationResult(
        pose=(float(centre[0]), float(centre[1]), float(centre[2])),
        certainty=best_value,
        iterations=iterations,
        accepted=best_value >= o.threshold,
        feature_matching=use_features,
        beams_compared=int(best_count),
    )
