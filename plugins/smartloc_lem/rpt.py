"""RPT matching: ring projection duty ratios and normalised correlation (ALGORITHMS.md I.3).

Both LEMs are rasterised with their centre on the template centre ``P_b`` (the coincident point
``P_i``). Ring ``R_r`` is the annulus ``r ≤ ‖q − P_i‖ < r + 1`` (cell units, ``r = 0..D/2``)
[S rings, G ring width one cell]; its duty ratio is ``v(r) = U_r/N_r`` with ``N_r`` the
template cells in the ring and ``U_r`` those the LEM occupies [S]. ``ρ`` is the normalised
cross-correlation of the two duty-ratio vectors, Eq. (3) [R, Lee & Chen], and
``p_rpt = max(0, ρ)`` [G]. The ring projection does not change when the LEM rotates about its
centre, so RPT needs no orientation.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import numpy.typing as npt

__all__ = ["ncc", "ring_index", "ring_profile", "rpt_probability"]

FloatArray = npt.NDArray[np.float64]


def ncc(a: npt.ArrayLike, b: npt.ArrayLike) -> FloatArray:
    """Normalised cross-correlation (Eq. 3) along the last axis, broadcasting.

    A constant vector has no defined correlation; it scores 0.
    """
    x = np.asarray(a, dtype=np.float64)
    y = np.asarray(b, dtype=np.float64)
    x = x - x.mean(axis=-1, keepdims=True)
    y = y - y.mean(axis=-1, keepdims=True)
    num = (x * y).sum(axis=-1)
    den = np.sqrt((x * x).sum(axis=-1) * (y * y).sum(axis=-1))
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(den > 1e-15, num / np.where(den > 1e-15, den, 1.0), 0.0)
    return np.asarray(out, dtype=np.float64)


@lru_cache(maxsize=8)
def ring_index(size: int) -> tuple[npt.NDArray[np.intp], FloatArray]:
    """Ring number of every template cell (``-1`` beyond ``D/2``) and the cell count per ring.

    Returns:
        ``(index (D*D,), counts (D/2 + 1,))``.
    """
    half = size / 2.0
    c = np.arange(size) - half + 0.5
    dist = np.hypot(c[None, :], c[:, None]).ravel()
    ring = np.floor(dist).astype(np.intp)
    ring[ring > size // 2] = -1
    counts = np.bincount(ring[ring >= 0], minlength=size // 2 + 1).astype(np.float64)
    ring.setflags(write=False)
    counts.setflags(write=False)
    return ring, counts


def ring_profile(raster: npt.NDArray[np.bool_]) -> FloatArray:
    """Duty-ratio vector ``v`` (length ``D/2 + 1``) of a centred ``(D, D)`` raster."""
    size = raster.shape[0]
    ring, counts = ring_index(size)
    flat = raster.ravel()
    keep = (ring >= 0) & flat
    used = np.bincount(ring[keep], minlength=size // 2 + 1).astype(np.float64)
    return np.asarray(used / np.maximum(counts, 1.0), dtype=np.float64)


def rpt_probability(current: npt.ArrayLike, targets: npt.ArrayLike) -> FloatArray:
    """``p_rpt = max(0, ρ)`` of the current profile against each target profile.

    Args:
        current: ``(R,)`` current duty ratios.
        targets: ``(m, R)`` the subdivisions' duty ratios.

    Returns:
        ``(m,)`` matching rates in ``[0, 1]``.
    """
    return np.maximum(ncc(np.asarray(current)[None, :], targets), 0.0)
