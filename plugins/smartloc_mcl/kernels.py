"""numba kernels of the Monte Carlo localizer's hot loop (single-threaded, one core).

:func:`endpoint_log_weights` is the likelihood-field sensor model fused into one pass: for
every particle and beam it places the beam endpoint in the grid and adds the precomputed
log-likelihood of that cell. The table (:func:`endpoint_log_table`) holds
``log(z_hit N(d; 0, sigma_hit) + z_rand / max_range)`` per cell, ``d`` the clipped distance to
the nearest obstacle, exactly what :meth:`smartloc.maps.likelihood.LikelihoodField.likelihood_at`
computes, so the kernel gives the same numbers as
:meth:`~smartloc.maps.likelihood.LikelihoodField.log_likelihood` (to float32 rounding) without
allocating ``(N, B)`` temporaries. :func:`risf_kernel` computes the paper's RISF from the
expected ranges the same way, in one pass without temporaries.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit

from smartloc.maps.likelihood import LikelihoodField

__all__ = ["endpoint_log_table", "endpoint_log_weights", "risf_kernel"]

FloatArray = npt.NDArray[np.float64]


def endpoint_log_table(field: LikelihoodField) -> tuple[npt.NDArray[np.float32], float]:
    """Per-cell log endpoint likelihood of a field, and the value for points off the grid.

    Args:
        field: The likelihood field.

    Returns:
        ``(H, W)`` float32 log-likelihoods and the log of the uniform term (off the grid).
    """
    o = field.options
    d = field.distance_m.astype(np.float64)
    gauss = np.exp(-0.5 * (d / o.sigma_hit) ** 2) / (o.sigma_hit * math.sqrt(2.0 * math.pi))
    uniform = o.z_rand / o.max_range
    table = np.log(o.z_hit * gauss + uniform).astype(np.float32)
    outside = math.log(uniform) if uniform > 0 else -1e6
    return np.ascontiguousarray(table), outside


@njit(cache=True, nogil=True, fastmath=True)
def endpoint_log_weights(
    grid_poses: FloatArray,
    ranges_cells: FloatArray,
    cos_a: FloatArray,
    sin_a: FloatArray,
    table: npt.NDArray[np.float32],
    outside: float,
) -> FloatArray:  # pragma: no cover - compiled; tested through the filter
    """Sum over beams of the cell log-likelihood at each beam endpoint, for every pose.

    Args:
        grid_poses: ``(N, 3)`` laser poses in grid units ``(u, v, heading)``.
        ranges_cells: ``(B,)`` measured ranges in cells (only the beams to use).
        cos_a: ``(B,)`` cosines of the beam angles in the laser frame.
        sin_a: ``(B,)`` sines of the beam angles.
        table: ``(H, W)`` log-likelihood per cell (row = v, column = u).
        outside: Log-likelihood of an endpoint off the grid.

    Returns:
        ``(N,)`` log-likelihoods.
    """
    n = grid_poses.shape[0]
    b = ranges_cells.shape[0]
    h, w = table.shape
    out = np.empty(n)
    for i in range(n):
        u0 = grid_poses[i, 0]
        v0 = grid_poses[i, 1]
        c = math.cos(grid_poses[i, 2])
        s = math.sin(grid_poses[i, 2])
        acc = 0.0
        for k in range(b):
            r = ranges_cells[k]
            dx = c * cos_a[k] - s * sin_a[k]
            dy = s * cos_a[k] + c * sin_a[k]
            u = u0 + r * dx
            v = v0 + r * dy
            if u >= 0.0 and v >= 0.0:
                col = int(u)
                row = int(v)
                if col < w and row < h:
                    acc += table[row, col]
                    continue
            acc += outside
        out[i] = acc
    return out


def risf_kernel(
    z: FloatArray,
    zhat: npt.NDArray[np.floating],
    max_range: float,
    sigma0: float,
    sigma_per_metre: float,
    skip_max_range: bool,
) -> tuple[FloatArray, FloatArray]:
    """RISF of every pose in one pass: the numbers of :func:`smartloc.similarity.risf`.

    Args:
        z: ``(B,)`` measured ranges, metres (NaN for invalid readings).
        zhat: ``(N, B)`` expected ranges, metres (finite).
        max_range: The sensor's maximum range, metres.
        sigma0: Base tolerance, metres.
        sigma_per_metre: Tolerance growth with the expected range.
        skip_max_range: Leave out beams at max range in both.

    Returns:
        ``(N,)`` RISF in [0, 1] and ``(N,)`` the number of beams compared.
    """
    zz = np.asarray(z, dtype=np.float64)
    usable = np.isfinite(zz) & (zz > 0.0)
    # NaNs are resolved here, so the compiled loop may use fast math
    zc = np.where(usable, np.minimum(np.where(usable, zz, 0.0), max_range), 0.0)
    at_max = usable & (zz >= max_range)
    sim, count = _risf_loop(
        np.ascontiguousarray(zc),
        usable.astype(np.uint8),
        at_max.astype(np.uint8),
        np.ascontiguousarray(zhat),
        max_range,
        sigma0,
        sigma_per_metre,
        skip_max_range,
    )
    return np.asarray(sim, dtype=np.float64), np.asarray(count, dtype=np.float64)


@njit(cache=True, nogil=True, fastmath=True)
def _risf_loop(
    zc: FloatArray,
    usable: npt.NDArray[np.uint8],
    at_max: npt.NDArray[np.uint8],
    zhat: npt.NDArray[np.floating],
    max_range: float,
    sigma0: float,
    sigma_per_metre: float,
    skip_max_range: bool,
) -> tuple[FloatArray, FloatArray]:  # pragma: no cover - compiled; tested against risf()
    n, b = zhat.shape
    sim = np.zeros(n)
    count = np.zeros(n)
    for i in range(n):
        total = 0.0
        used = 0.0
        for k in range(b):
            if usable[k] == 0:
                continue
            e = zhat[i, k]
            if skip_max_range and at_max[k] == 1 and e >= max_range:
                continue
            d = (zc[k] - e) / (sigma0 + sigma_per_metre * e)
            total += math.exp(-0.5 * d * d)
            used += 1.0
        count[i] = used
        sim[i] = total / used if used > 0.0 else 0.0
    return sim, count
