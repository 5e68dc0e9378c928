"""numba kernels of the HIMM grid updates: one call integrates a whole scan.

Beams are traversed cell by cell (Amanatides-Woo) in continuous grid coordinates ``(u, v)``
(columns, rows). Every cell a beam passes before its end cell is a *miss*; the end cell is a
*hit* when the beam returned (``hit[b]``), else one more miss.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt

__all__ = ["integrate_scan"]


@numba.njit(cache=True, nogil=True)
def _walk(
    u0: float,
    v0: float,
    u1: float,
    v1: float,
    cells: npt.NDArray[np.int64],
) -> int:
    """Write the (row, col) cells of the segment from start to end into ``cells``; return count."""
    i = math.floor(u0)
    j = math.floor(v0)
    i_end = math.floor(u1)
    j_end = math.floor(v1)
    du = u1 - u0
    dv = v1 - v0
    step_i = 1 if du > 0 else -1
    step_j = 1 if dv > 0 else -1
    if du != 0.0:
        t_max_u = ((i + (1 if du > 0 else 0)) - u0) / du
        t_delta_u = abs(1.0 / du)
    else:
        t_max_u = math.inf
        t_delta_u = math.inf
    if dv != 0.0:
        t_max_v = ((j + (1 if dv > 0 else 0)) - v0) / dv
        t_delta_v = abs(1.0 / dv)
    else:
        t_max_v = math.inf
        t_delta_v = math.inf
    n = 0
    limit = cells.shape[0]
    while n < limit:
        cells[n, 0] = j
        cells[n, 1] = i
        n += 1
        if i == i_end and j == j_end:
            break
        if t_max_u < t_max_v:
            if t_max_u > 1.0:
                break
            i += step_i
            t_max_u += t_delta_u
        else:
            if t_max_v > 1.0:
                break
            j += step_j
            t_max_v += t_delta_v
    return n


@numba.njit(cache=True, nogil=True)
def integrate_scan(
    cv: npt.NDArray[np.int32],
    seen: npt.NDArray[np.bool_],
    origin_uv: npt.NDArray[np.float64],
    ends_uv: npt.NDArray[np.float64],
    hit: npt.NDArray[np.bool_],
    increment: int,
    decrement: int,
    bounded: bool,
    max_value: int,
    gro: bool,
    w_centre: float,
    w_neighbour: float,
) -> None:
    """Integrate one scan, beam by beam: ``+increment`` at hits, ``-decrement`` along beams.

    ``bounded`` is the original Borenstein-Koren HIMM: values clamped to ``[0, max_value]``
    and, when ``gro``, the growth-rate operator replaces an incremented hit cell by
    ``min(max_value, w_centre * g + w_neighbour * sum(8 neighbours))``. Unbounded is the
    KIST variant: plain accumulation, no clamp, no operator.
    """
    h, w = cv.shape
    cells = np.empty((4 * (h + w) + 8, 2), dtype=np.int64)
    for b in range(ends_uv.shape[0]):
        n = _walk(origin_uv[0], origin_uv[1], ends_uv[b, 0], ends_uv[b, 1], cells)
        for k in range(n):
            r = cells[k, 0]
            c = cells[k, 1]
            if r < 0 or r >= h or c < 0 or c >= w:
                continue
            seen[r, c] = True
            if not (k == n - 1 and hit[b]):
                cv[r, c] = max(0, cv[r, c] - decrement) if bounded else cv[r, c] - decrement
                continue
            if not bounded:
                cv[r, c] += increment
                continue
            value = min(max_value, cv[r, c] + increment)
            if gro:
                total = w_centre * value
                for dr in range(-1, 2):
                    for dc in range(-1, 2):
                        if dr == 0 and dc == 0:
                            continue
                        rr = r + dr
                        cc = c + dc
                        if 0 <= rr < h and 0 <= cc < w:
                            total += w_neighbour * cv[rr, cc]
                value = min(max_value, int(total))
            cv[r, c] = value
