"""Hough line features of a laser scan and the polygonal / non-polygonal decision (ALGORITHMS II.1).

Every valid beam end point ``(x, y)`` votes once per θ bin at ``ρ = x cos θ + y sin θ``
[R, Jensfelt & Christensen; Censi et al.]. θ runs over ``(0°, 180°]`` in ``theta_step`` bins
(so a line perpendicular to the x axis appears at 180°, as the paper reports its peaks) and ρ
is signed, in ``rho_step`` bins [G]. Peaks come from greedy non-maximum suppression within
``±nms_theta`` and ``±nms_rho`` [G]; the θ axis wraps (a line at 180° is next to one at 1° with
ρ negated). A peak is a *feature* when its votes exceed the threshold ``T_H``; the scan is
*polygonal* iff it has at least one feature [S]. ``T_H`` defaults to 100 votes for a 361-beam
scan [G, within the paper's 70 < T_H ≤ 119] and scales linearly with the beam count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from numba import njit

from smartloc.features.hough_options import HoughOptions
from smartloc.io.records import LaserScan

__all__ = [
    "HoughAccumulator",
    "HoughLine",
    "HoughOptions",
    "HoughResult",
    "accumulate",
    "detect_lines",
    "scan_points",
    "threshold_for",
]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class HoughLine:
    """One line feature.

    Attributes:
        rho: Signed distance of the line from the sensor, metres.
        theta: Normal direction of the line, radians in ``(0, π]``.
        votes: Number of beam end points on it (within one ρ bin).
    """

    rho: float
    theta: float
    votes: int

    @property
    def theta_deg(self) -> float:
        """θ in degrees."""
        return math.degrees(self.theta)


@dataclass(frozen=True, eq=False)
class HoughAccumulator:
    """A vote accumulator.

    Attributes:
        votes: ``(n_theta, n_rho)`` vote counts.
        thetas: ``(n_theta,)`` bin centres, radians.
        rhos: ``(n_rho,)`` bin centres, metres.
    """

    votes: npt.NDArray[np.int64]
    thetas: FloatArray
    rhos: FloatArray


@dataclass(frozen=True)
class HoughResult:
    """The gate's findings for one scan.

    Attributes:
        lines: Every suppressed peak above the threshold (the features), strongest first.
        threshold: The threshold used (votes), after beam-count scaling.
        max_votes: The largest accumulator cell.
        n_points: Beam end points that voted.
    """

    lines: tuple[HoughLine, ...]
    threshold: float
    max_votes: int
    n_points: int

    @property
    def polygonal(self) -> bool:
        """True iff at least one feature exists [S]."""
        return bool(self.lines)


def threshold_for(n_beams: int, options: HoughOptions) -> float:
    """T_H for a scan of ``n_beams`` beams."""
    if not options.scale_with_beams:
        return options.threshold_votes
    return options.threshold_votes * n_beams / options.reference_beams


def scan_points(scan: LaserScan, max_range: float | None = None) -> FloatArray:
    """``(n, 2)`` end points of the valid beams in the laser frame."""
    r = scan.ranges
    ok = scan.valid
    if max_range is not None:
        ok &= r <= max_range
    a = scan.angles[ok]
    rr = r[ok]
    return np.stack([rr * np.cos(a), rr * np.sin(a)], axis=-1)


def _bins(options: HoughOptions, max_rho: float) -> tuple[FloatArray, FloatArray]:
    n_theta = round(180.0 / options.theta_step_deg)
    thetas = np.radians(options.theta_step_deg * np.arange(1, n_theta + 1, dtype=np.float64))
    half = math.ceil(max_rho / options.rho_step_m)
    rhos = options.rho_step_m * np.arange(-half, half + 1, dtype=np.float64)
    return thetas, rhos


@njit(cache=True, nogil=True)
def _vote(
    xs: FloatArray,
    ys: FloatArray,
    cos_t: FloatArray,
    sin_t: FloatArray,
    step: float,
    half: int,
    out: npt.NDArray[np.int64],
) -> None:  # pragma: no cover - compiled by numba
    # divide by the step (not multiply by its inverse): rho = 0.35, step 0.1 must fall in bin 3
    # as rint(0.35 / 0.1) says, not in bin 4 as rint(0.35 * 10.000000000000002) would
    for i in range(xs.shape[0]):
        x, y = xs[i], ys[i]
        for t in range(cos_t.shape[0]):
            r = int(np.rint((x * cos_t[t] + y * sin_t[t]) / step)) + half
            out[t, r] += 1


def accumulate(points: FloatArray, options: HoughOptions) -> HoughAccumulator:
    """Vote: every point once per θ bin (a numba loop, no temporary arrays).

    Args:
        points: ``(n, 2)`` points, metres.
        options: Bin sizes.

    Returns:
        The accumulator; the ρ axis is symmetric about 0 and covers every point.
    """
    max_rho = float(np.max(np.hypot(points[:, 0], points[:, 1]))) if len(points) else 0.0
    thetas, rhos = _bins(options, max_rho)
    votes = np.zeros((len(thetas), len(rhos)), dtype=np.int64)
    _vote(
        np.ascontiguousarray(points[:, 0]),
        np.ascontiguousarray(points[:, 1]),
        np.cos(thetas),
        np.sin(thetas),
        options.rho_step_m,
        (len(rhos) - 1) // 2,
        votes,
    )
    return HoughAccumulator(votes=votes, thetas=thetas, rhos=rhos)


def _peaks(acc: HoughAccumulator, threshold: float, options: HoughOptions) -> list[HoughLine]:
    votes = acc.votes
    if votes.size == 0 or votes.max() <= threshold:
        return []
    wt = max(0, round(options.nms_theta_deg / options.theta_step_deg))
    wr = max(0, round(options.nms_rho_m / options.rho_step_m))
    # Greedy non-maximum suppression over the cells above the threshold, strongest first: a
    # cell is a peak unless a stronger peak lies within ±wt θ bins and ±wr ρ bins. The θ axis
    # wraps: θ bin 0 (one step) neighbours the last bin (180°) with ρ negated.
    cand_t, cand_r = np.nonzero(votes > threshold)
    order = np.argsort(-votes[cand_t, cand_r], kind="stable")
    n_theta, n_rho = votes.shape
    kept: list[tuple[int, int]] = []
    for k in order:
        t, r = int(cand_t[k]), int(cand_r[k])
        clash = False
        for kt, kr in kept:
            dt = abs(t - kt)
            if dt <= wt and abs(r - kr) <= wr:
                clash = True
                break
            if n_theta - dt <= wt and abs((n_rho - 1 - r) - kr) <= wr:  # across the wrap
                clash = True
                break
        if not clash:
            kept.append((t, r))
    return [
        HoughLine(rho=float(acc.rhos[r]), theta=float(acc.thetas[t]), votes=int(votes[t, r]))
        for t, r in kept
    ]


def detect_lines(scan: LaserScan, options: HoughOptions | None = None) -> HoughResult:
    """Hough features of a scan and the polygonal decision.

    Args:
        scan: The laser scan (laser frame).
        options: Gate options (defaults: ALGORITHMS II.1).

    Returns:
        The features (strongest first), the threshold used, the largest vote and the number of
        points that voted.
    """
    options = options or HoughOptions()
    points = scan_points(scan, options.max_range_m)
    threshold = threshold_for(scan.n_beams, options)
    if len(points) == 0:
        return HoughResult(lines=(), threshold=threshold, max_votes=0, n_points=0)
    acc = accumulate(points, options)
    return HoughResult(
        lines=tuple(_peaks(acc, threshold, options)),
        threshold=threshold,
        max_votes=int(acc.votes.max()),
        n_points=len(points),
    )
