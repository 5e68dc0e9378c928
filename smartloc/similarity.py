"""Similarity of a scan to the map: RISF, ASF (seed 001), reliability and corruption ratios.

Shared by the Monte Carlo localizer and the scan registration of map building.

RISF [G, ALGORITHMS II.2]: ``RISF(x) = (1/n') Σ exp(-(z_i - ẑ_i(x))² / (2 σ_i²))`` with
``σ_i = σ_0 + 0.05 ẑ_i``, over the beams that are not at maximum range in both the scan and the
expected range image. ASF [G]: ``exp(-Σ_k w_k wrap(θ_k - θ̂_k)² / (2 σ_θ²))`` pairing each
Hough line of the scan with the nearest-angle line of the scan simulated at ``x``, ``w_k`` the
vote shares.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

import numpy as np
import numpy.typing as npt

__all__ = ["ASF_FLOOR", "LineFeature", "agreement_ratio", "angle_similarity", "risf"]

FloatArray = npt.NDArray[np.float64]

#: ASF of a pose whose simulated scan shows none of the scan's lines [G].
ASF_FLOOR = 1e-3


class LineFeature(Protocol):
    """A Hough line feature: normal direction ``theta`` (radians) and its ``votes``."""

    @property
    def theta(self) -> float:
        """Normal direction of the line, radians."""
        ...

    @property
    def votes(self) -> int:
        """Points on the line."""
        ...


def _compared(
    z: FloatArray, zhat: npt.NDArray[np.floating], max_range: float
) -> npt.NDArray[np.bool_]:
    """Beams that count: the measurement is usable and not both readings are at max range."""
    usable = np.isfinite(z) & (z > 0)
    z_max = z >= max_range
    return usable[None, :] & ~(z_max[None, :] & (zhat >= max_range))


def risf(
    z: FloatArray,
    zhat: npt.NDArray[np.floating],
    max_range: float,
    *,
    sigma0: float,
    sigma_per_metre: float,
    skip_max_range: bool = True,
    skip_unmapped: bool = False,
) -> tuple[FloatArray, FloatArray]:
    """Range-image similarity of every pose.

    Args:
        z: ``(B,)`` measured ranges, metres (NaN for invalid readings).
        zhat: ``(N, B)`` expected ranges at ``N`` poses, metres.
        max_range: The sensor's maximum range, metres.
        sigma0: Base tolerance, metres.
        sigma_per_metre: Tolerance growth with the expected range.
        skip_max_range: Leave out beams at max range in both.
        skip_unmapped: Leave out every beam whose expected range is at max range (the map
            has nothing there yet), as scan registration against a partial map needs.

    Returns:
        ``(N,)`` RISF in [0, 1] and ``(N,)`` the number of beams compared.
    """
    zc = np.minimum(np.where(np.isfinite(z), z, max_range), max_range)
    if skip_max_range:
        mask = _compared(z, zhat, max_range)
    else:
        mask = np.broadcast_to((np.isfinite(z) & (z > 0))[None, :], zhat.shape)
    if skip_unmapped:
        mask = mask & (zhat < max_range)
    sigma = sigma0 + sigma_per_metre * zhat
    term = np.exp(-0.5 * ((zc[None, :] - zhat) / sigma) ** 2)
    count = mask.sum(axis=1).astype(np.float64)
    total = np.where(mask, term, 0.0).sum(axis=1)
    return np.where(count > 0, total / np.maximum(count, 1.0), 0.0), count


def agreement_ratio(
    z: FloatArray,
    zhat: npt.NDArray[np.floating],
    max_range: float,
    tolerance: float,
) -> float:
    """Share of beams whose range agrees with the expectation: ``|z - ẑ| < tol · ẑ`` [S].

    Beams at max range in both count as agreeing; beams with an invalid measurement are left
    out. This is the paper's *reliability* at the estimated pose; one minus it, at the
    odometry-predicted pose, is the *corruption ratio*.

    Args:
        z: ``(B,)`` measured ranges.
        zhat: ``(B,)`` expected ranges at one pose.
        max_range: The sensor's maximum range, metres.
        tolerance: Relative tolerance (0.10 in the paper).
    """
    usable = np.isfinite(z) & (z > 0)
    if not usable.any():
        return 0.0
    zc = np.minimum(z[usable], max_range)
    e = np.asarray(zhat, dtype=np.float64)[usable]
    both_max = (zc >= max_range) & (e >= max_range)
    agree = (np.abs(zc - e) < tolerance * e) | both_max
    return float(agree.mean())


def _line_direction(line: LineFeature) -> float:
    return line.theta % math.pi


def angle_similarity(
    scan_lines: Sequence[LineFeature],
    simulated_lines: Sequence[LineFeature],
    sigma_rad: float,
    gate_sigmas: float = 3.0,
) -> float:
    """ASF between the scan's Hough lines and those of a scan simulated at a pose.

    Each scan line is paired with the simulated line of nearest normal direction (directions
    compared modulo π); the squared angle differences are averaged with the vote shares as
    weights. A difference is clipped at ``gate_sigmas`` standard deviations [G]: a line with
    no counterpart that close costs the same wherever the pose turns, so an unmatched line
    cannot pull the heading towards a wrong one. With no line in the scan the similarity is 1
    (nothing to compare); with lines in the scan but none simulated it is :data:`ASF_FLOOR`.
    """
    if not scan_lines:
        return 1.0
    if not simulated_lines:
        return ASF_FLOOR
    sim = np.array([_line_direction(s) for s in simulated_lines])
    votes = np.array([line.votes for line in scan_lines], dtype=np.float64)
    weights = votes / votes.sum()
    total = 0.0
    for w, line in zip(weights, scan_lines, strict=True):
        d = np.abs(((_line_direction(line) - sim) + math.pi / 2) % math.pi - math.pi / 2)
        total += w * min(float(d.min()), gate_sigmas * sigma_rad) ** 2
    return max(ASF_FLOOR, math.exp(-total / (2.0 * sigma_rad**2)))
