"""Eigenvalue-ratio (EVR) statistics of point sets, and corner detection with them.

For ``n`` measurements ``(x_i, y_i)`` of a feature, Eq. (1) of seed 000 gives the scatter matrix
``M = [[σxx, σxy], [σxy, σyy]]`` (divisor ``n`` [G]). Its eigenvalues
``λ± = (σxx + σyy)/2 ± sqrt(((σxx − σyy)/2)² + σxy²)`` give the EVR ``λmin/λmax``, close to 0 on
a straight wall and larger at a corner (ALGORITHMS.md I.5). The same matrix, for a corner's
repeated measurements, is its error ellipse (I.2).

Corner detection [G]: points are put in scan order (bearing round the sensor), a window of ``N``
consecutive points slides one point per step, and a window whose EVR is a local maximum above
``evr_threshold`` and whose points span at most ``max_span_m`` is a corner; its points are the
corner's measurements.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from numpy.lib.stride_tricks import sliding_window_view
from pydantic import BaseModel, ConfigDict, Field

__all__ = [
    "Corner",
    "CornerOptions",
    "detect_corners",
    "ellipse_axes",
    "scatter",
    "sliding_evr",
]

FloatArray = npt.NDArray[np.float64]


class CornerOptions(BaseModel):
    """EVR corner detection [G]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    window: int = Field(10, ge=3, description="N, points per EVR window [G].")
    evr_threshold: float = Field(0.15, ge=0, le=1, description="Smallest corner EVR [G].")
    max_span_m: float = Field(
        1.5, gt=0, description="A window wider than this (metres) is not one corner [G]."
    )


@dataclass(frozen=True)
class Corner:
    """A detected corner.

    Attributes:
        mean: ``(x, y)`` mean of its measurements, metres.
        cov: ``(2, 2)`` scatter matrix, Eq. (1), square metres.
        evr: Its eigenvalue ratio.
    """

    mean: tuple[float, float]
    cov: FloatArray
    evr: float


def scatter(points: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Mean and Eq. (1) scatter matrix (divisor ``n``) of ``(..., n, 2)`` point sets."""
    p = np.asarray(points, dtype=np.float64)
    mean = p.mean(axis=-2)
    d = p - mean[..., None, :]
    cov = np.einsum("...ni,...nj->...ij", d, d) / p.shape[-2]
    return mean, cov


def ellipse_axes(cov: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Eigenvalues ``(λmax, λmin)`` of ``(..., 2, 2)`` symmetric matrices, closed form."""
    m = np.asarray(cov, dtype=np.float64)
    sxx, syy, sxy = m[..., 0, 0], m[..., 1, 1], m[..., 0, 1]
    mid = (sxx + syy) / 2.0
    rad = np.sqrt(((sxx - syy) / 2.0) ** 2 + sxy**2)
    return mid + rad, np.maximum(mid - rad, 0.0)


def sliding_evr(points: npt.ArrayLike, window: int) -> FloatArray:
    """EVR of every window of ``window`` consecutive points of ``(n, 2)`` points.

    Returns:
        ``(n - window + 1,)`` ratios (empty when there are fewer points than ``window``).
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(p) < window:
        return np.zeros(0)
    w = sliding_window_view(p, window, axis=0)  # (n-w+1, 2, window)
    _mean, cov = scatter(np.swapaxes(w, 1, 2))
    big, small = ellipse_axes(cov)
    with np.errstate(invalid="ignore", divide="ignore"):
        evr = np.where(big > 1e-18, small / big, 0.0)
    return np.asarray(evr, dtype=np.float64)


def detect_corners(points_in_scan_order: npt.ArrayLike, options: CornerOptions) -> list[Corner]:
    """Corners of a scan-ordered point sequence (see the module text).

    Args:
        points_in_scan_order: ``(n, 2)`` points, metres, consecutive along the scan.
        options: Detection thresholds.

    Returns:
        The corners, in scan order.
    """
    p = np.asarray(points_in_scan_order, dtype=np.float64).reshape(-1, 2)
    n_win = options.window
    evr = sliding_evr(p, n_win)
    if len(evr) == 0:
        return []
    left = np.concatenate([[-np.inf], evr[:-1]])
    right = np.concatenate([evr[1:], [-np.inf]])
    peaks = np.flatnonzero((evr >= left) & (evr > right) & (evr >= options.evr_threshold))
    out: list[Corner] = []
    for i in peaks:
        pts = p[i : i + n_win]
        span = float(np.hypot(*(pts.max(axis=0) - pts.min(axis=0))))
        if span > options.max_span_m:
            continue
        mean, cov = scatter(pts)
        out.append(Corner((float(mean[0]), float(mean[1])), cov, float(evr[i])))
    return out
