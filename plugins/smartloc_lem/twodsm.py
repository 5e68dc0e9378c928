"""2DSM: row and column duty-ratio profiles over K rotations (ALGORITHMS.md I.4).

``w_r(j) = N_rj/D`` and ``w_c(j) = N_cj/D`` are the occupied fractions of row and column ``j``
[S]. The target LEM is rotated about ``P_i`` by ``θ_i = i·360°/K`` (``K = 72``, 5° steps [G])
and rasterised again (done offline, when the LEM set is built); ``ρ_r(i)`` and ``ρ_c(i)`` are
the normalised correlations of the current profiles with the rotated target's [S].

Disagreeing angles [S (i); (ii) R/G]: ``i_r = argmax ρ_r``, ``i_c = argmax ρ_c``; both profiles
are read at both angles, ``p_x = (ρ_r(i_r) + ρ_r(i_c))/2``, ``p_y = (ρ_c(i_r) + ρ_c(i_c))/2``,
and ``p_2d = max(0, (p_x + p_y)/2)``. The alternative rule (``"circular_mean"``) reads both
profiles at the circular mean of the two angles [G].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from smartloc_lem.rpt import ncc

__all__ = [
    "DisagreementRule",
    "TwoDsmResult",
    "combine",
    "profiles",
    "two_dsm",
    "two_dsm_normalised",
]

FloatArray = npt.NDArray[np.float64]
DisagreementRule = Literal["both_angles", "circular_mean"]


def profiles(raster: npt.NDArray[np.bool_]) -> tuple[FloatArray, FloatArray]:
    """Row and column duty ratios ``(w_r, w_c)`` of ``(..., D, D)`` rasters (row = +y)."""
    size = raster.shape[-1]
    rows = raster.sum(axis=-1, dtype=np.float64) / size
    cols = raster.sum(axis=-2, dtype=np.float64) / size
    return np.asarray(rows), np.asarray(cols)


@dataclass(frozen=True)
class TwoDsmResult:
    """2DSM of one current LEM against ``m`` targets.

    Attributes:
        p2d: ``(m,)`` matching rates in ``[0, 1]``.
        angle: ``(m,)`` rotation (radians) of the target that best explains the current LEM:
            the current LEM's frame is the target's frame turned by ``-angle``.
        rho_rows: ``(m, K)`` ``ρ_r``.
        rho_cols: ``(m, K)`` ``ρ_c``.
    """

    p2d: FloatArray
    angle: FloatArray
    rho_rows: FloatArray
    rho_cols: FloatArray


def two_dsm(
    current_rows: npt.ArrayLike,
    current_cols: npt.ArrayLike,
    target_rows: npt.ArrayLike,
    target_cols: npt.ArrayLike,
    rule: DisagreementRule = "both_angles",
) -> TwoDsmResult:
    """Match the current profiles against every target's K rotated profiles.

    Args:
        current_rows: ``(D,)`` current ``w_r``.
        current_cols: ``(D,)`` current ``w_c``.
        target_rows: ``(m, K, D)`` targets' ``w_r`` at ``θ_i = i·2π/K``, ``i = 1..K``.
        target_cols: ``(m, K, D)`` targets' ``w_c``.
        rule: How disagreeing row and column angles are combined.

    Returns:
        The matching rates, angles and correlation curves.
    """
    tr = np.asarray(target_rows, dtype=np.float64)
    tc = np.asarray(target_cols, dtype=np.float64)
    rho_r = ncc(np.asarray(current_rows, dtype=np.float64)[None, None, :], tr)
    rho_c = ncc(np.asarray(current_cols, dtype=np.float64)[None, None, :], tc)
    return combine(rho_r, rho_c, rule)


def two_dsm_normalised(
    current_rows: npt.ArrayLike,
    current_cols: npt.ArrayLike,
    target_rows: npt.NDArray[np.float32],
    target_cols: npt.NDArray[np.float32],
    rule: DisagreementRule = "both_angles",
) -> TwoDsmResult:
    """:func:`two_dsm` against targets already normalised (:func:`smartloc_lem.views.normalise`).

    The correlations of all ``V·K`` rotated targets are one float32 matrix-vector product
    each for rows and columns.

    Args:
        current_rows: ``(D,)`` current ``w_r``.
        current_cols: ``(D,)`` current ``w_c``.
        target_rows: ``(V, K, D)`` zero-mean unit-norm target row profiles at ``θ_i``.
        target_cols: ``(V, K, D)`` the same for columns.
        rule: How disagreeing row and column angles are combined.

    Returns:
        The matching rates, angles and correlation curves of the ``V`` targets.
    """
    from smartloc_lem.views import normalise

    v, k, d = target_rows.shape
    rho_r = target_rows.reshape(v * k, d) @ normalise(current_rows)
    rho_c = target_cols.reshape(v * k, d) @ normalise(current_cols)
    return combine(
        rho_r.reshape(v, k).astype(np.float64), rho_c.reshape(v, k).astype(np.float64), rule
    )


def combine(rho_r: FloatArray, rho_c: FloatArray, rule: DisagreementRule) -> TwoDsmResult:
    """The matching rate and angle from the row and column correlation curves ``(m, K)``."""
    m, k = rho_r.shape
    steps = 2.0 * np.pi * (np.arange(k) + 1) / k
    ir = np.argmax(rho_r, axis=1)
    ic = np.argmax(rho_c, axis=1)
    rows = np.arange(m)
    if rule == "both_angles":
        px = (rho_r[rows, ir] + rho_r[rows, ic]) / 2.0
        py = (rho_c[rows, ir] + rho_c[rows, ic]) / 2.0
        # the angle estimate: the candidate with the larger combined score
        score_r = rho_r[rows, ir] + rho_c[rows, ir]
        score_c = rho_r[rows, ic] + rho_c[rows, ic]
        angle = np.where(score_r >= score_c, steps[ir], steps[ic])
    else:
        mean = np.arctan2(
            np.sin(steps[ir]) + np.sin(steps[ic]), np.cos(steps[ir]) + np.cos(steps[ic])
        )
        im = np.round((mean % (2 * np.pi)) / (2 * np.pi) * k).astype(np.intp) - 1
        im %= k
        px = rho_r[rows, im]
        py = rho_c[rows, im]
        angle = steps[im]
    p2d = np.maximum((px + py) / 2.0, 0.0)
    return TwoDsmResult(np.asarray(p2d), np.asarray(angle), rho_r, rho_c)
