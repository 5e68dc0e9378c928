"""Orientation matching by eigenvalue ratios in the four half-planes (ALGORITHMS.md I.5).

A point set is split into four half-plane sets about its origin: above and below the x axis
(slid along x) and left and right of the y axis (slid along y) [S split, G slide direction]. A
window of ``N`` consecutive points (sorted along the slide axis) slides one point per step and
gives one EVR per window; the EVR curve is resampled with a constant step along the slide axis
into a vector ``s`` [S resample, G step]. Each current vector ``s_c`` is compared with each of
the target's four vectors ``s_t^i`` (the 0°/90°/180°/270° hypotheses [G]) by Eq. (4) [G]:

    φ_i = NCC(s_c, s_t^i) · exp(−α·|n_c − n_t^i| / max(n_c, n_t^i))

(the correlation is taken over the common leading samples). ``φ_max`` holds the best ``φ`` of
each current vector; ``p_dir = #{φ_max > φ_th}/4`` [S], ``α = 1``, ``φ_th = 0.8`` [G].
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc_lem.corners import sliding_evr
from smartloc_lem.rpt import ncc

__all__ = [
    "OrientationOptions",
    "direction_probability",
    "evr_vectors",
    "similarity",
]

FloatArray = npt.NDArray[np.float64]


class OrientationOptions(BaseModel):
    """Orientation matching [G defaults]."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    window: int = Field(10, ge=3, description="N, points per EVR window [G].")
    step_m: float = Field(0.1, gt=0, description="Resampling step along the slide axis, m [G].")
    alpha: float = Field(1.0, ge=0, description="Adjusting factor α of Eq. (4) [G].")
    threshold: float = Field(0.8, ge=-1, le=1, description="φ_th [G].")


def _vector(points: FloatArray, axis: int, options: OrientationOptions) -> FloatArray:
    if len(points) < options.window:
        return np.zeros(0)
    order = np.argsort(points[:, axis], kind="stable")
    p = points[order]
    evr = sliding_evr(p, options.window)
    coord = np.convolve(p[:, axis], np.ones(options.window) / options.window, mode="valid")
    lo, hi = float(coord[0]), float(coord[-1])
    n = int(np.floor((hi - lo) / options.step_m)) + 1
    grid = lo + options.step_m * np.arange(n)
    return np.asarray(np.interp(grid, coord, evr), dtype=np.float64)


def evr_vectors(points: npt.ArrayLike, options: OrientationOptions) -> list[FloatArray]:
    """The four resampled EVR vectors: above, below (along x), left, right (along y).

    Args:
        points: ``(n, 2)`` points relative to the split origin, metres.
        options: Window, step.

    Returns:
        Four vectors (an empty one when a half-plane holds fewer than ``N`` points).
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    return [
        _vector(p[p[:, 1] > 0], 0, options),
        _vector(p[p[:, 1] < 0], 0, options),
        _vector(p[p[:, 0] < 0], 1, options),
        _vector(p[p[:, 0] > 0], 1, options),
    ]


def similarity(current: FloatArray, target: FloatArray, alpha: float) -> float:
    """Eq. (4): correlation over the common samples, damped by the length mismatch."""
    nc, nt = len(current), len(target)
    n = min(nc, nt)
    if n < 3:
        return 0.0
    rho = float(ncc(current[:n], target[:n]))
    return rho * float(np.exp(-alpha * abs(nc - nt) / max(nc, nt)))


def direction_probability(
    current: list[FloatArray], targets: list[list[FloatArray]], options: OrientationOptions
) -> FloatArray:
    """``p_dir`` of the current EVR vectors against each subdivision's four target vectors.

    Args:
        current: The four current vectors (:func:`evr_vectors`).
        targets: Per subdivision, its four vectors.
        options: ``α`` and ``φ_th``.

    Returns:
        ``(m,)`` values in ``{0, 0.25, 0.5, 0.75, 1}``.
    """
    out = np.zeros(len(targets))
    for j, tvecs in enumerate(targets):
        hits = 0
        for c in current:
            best = max((similarity(c, t, options.alpha) for t in tvecs), default=0.0)
            if best > options.threshold:
                hits += 1
        out[j] = hits / 4.0
    return out
