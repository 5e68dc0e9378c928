"""Structural analysis: incidence matrix, P- and T-invariants, structural place bounds.

The invariants are computed as the *minimal-support semi-positive* generating set with the
Farkas algorithm in the form of Martinez and Silva (1982): start from ``[C | I]``, eliminate
one column of the incidence matrix at a time by positive combinations of row pairs of opposite
sign, and drop every row whose support contains the support of another row. Every
semi-positive invariant is a non-negative rational combination of the returned ones.

A P-invariant ``y >= 0`` with ``y^T C = 0`` gives ``y . M = y . M0`` for every reachable
marking ``M`` (read arcs, inhibitors and capacities only restrict reachability, so the
equation still holds). It is shown as an equation, e.g. ``P1 + 2*P3 = 1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from numba import njit

from smartloc.errors import AnalysisLimitError
from smartloc.net.compiled import CompiledNet

__all__ = [
    "DEFAULT_MAX_ROWS",
    "Invariant",
    "incidence_matrix",
    "p_invariant_matrix",
    "p_invariants",
    "structural_bounds",
    "t_invariants",
]

#: Default limit on the rows of the Farkas tableau before it gives up (the algorithm is
#: exponential in the worst case).
DEFAULT_MAX_ROWS: int = 20_000

_SAFE_MAGNITUDE = 1 << 40

IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True)
class Invariant:
    """One semi-positive invariant with minimal support.

    Attributes:
        kind: ``"P"`` (place weights, a conserved weighted token sum) or ``"T"`` (transition
            firing counts that reproduce a marking).
        weights: ``{element id: positive integer weight}`` in net order.
        constant: For a P-invariant, the conserved value ``y . M0``; ``None`` for T.
    """

    kind: str
    weights: dict[str, int]
    constant: int | None = None

    @property
    def support(self) -> tuple[str, ...]:
        """The element ids with a non-zero weight."""
        return tuple(self.weights)

    def equation(self) -> str:
        """The invariant as readable text: ``P1 + 2*P3 = 1`` or ``t1 + t2`` for T."""
        terms = " + ".join(name if w == 1 else f"{w}*{name}" for name, w in self.weights.items())
        if self.kind == "P":
            return f"{terms} = {self.constant}"
        return terms

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready mapping."""
        out: dict[str, object] = {"equation": self.equation(), "weights": dict(self.weights)}
        if self.constant is not None:
            out["constant"] = self.constant
        return out


def incidence_matrix(cnet: CompiledNet) -> IntArray:
    """The ``(P, T)`` incidence matrix ``C = post - pre`` (rows places, columns transitions)."""
    out: IntArray = np.ascontiguousarray(cnet.change.T, dtype=np.int64)
    return out


@njit(cache=True)
def _gcd(a: int, b: int) -> int:  # pragma: no cover - compiled
    while b:
        a, b = b, a % b
    return a


@njit(cache=True)
def _non_minimal(bitsets: np.ndarray, order: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Rows whose support bitset contains another row's (or duplicates an earlier one)."""
    n, words = bitsets.shape
    drop = np.zeros(n, dtype=np.bool_)
    for ia in range(n):
        a = order[ia]
        for ib in range(ia):  # rows sorted by support size: only smaller or equal ones
            b = order[ib]
            if drop[b]:
                continue
            subset = True
            for w in range(words):
                if bitsets[b, w] & ~bitsets[a, w]:
                    subset = False
                    break
            if subset and (size[b] < size[a] or b != a):
                drop[a] = True
                break
    return drop


_OK, _TOO_MANY_PAIRS, _TOO_MANY_ROWS, _TOO_BIG = 0, 1, 2, 3


@njit(cache=True)
def _farkas_kernel(
    matrix: np.ndarray, max_rows: int, safe_magnitude: int
) -> tuple[int, int, int, np.ndarray]:  # pragma: no cover - compiled
    """Farkas / Martinez-Silva elimination on ``[A | I]``; see :func:`_farkas`.

    Returns:
        ``(status, eliminated columns, rows, identity part of the final tableau)``.
    """
    n, m = matrix.shape
    width = m + n
    tab = np.zeros((n, width), dtype=np.int64)
    for i in range(n):
        for j in range(m):
            tab[i, j] = matrix[i, j]
        tab[i, m + i] = 1
    rows = n
    remaining = np.ones(m, dtype=np.bool_)
    n_words = (n + 63) // 64
    eliminated = 0
    while True:
        best = -1
        best_score = np.iinfo(np.int64).max
        for j in range(m):
            if not remaining[j]:
                continue
            p = 0
            q = 0
            for r in range(rows):
                v = tab[r, j]
                if v > 0:
                    p += 1
                elif v < 0:
                    q += 1
            if p + q == 0:
                remaining[j] = False  # already zero everywhere
                continue
            score = p * q - p - q
            if score < best_score:
                best, best_score = j, score
        if best < 0:
            break
        j = best
        remaining[j] = False
        eliminated += 1
        pos = np.empty(rows, dtype=np.int64)
        neg = np.empty(rows, dtype=np.int64)
        n_pos = 0
        n_neg = 0
        for r in range(rows):
            v = tab[r, j]
            if v > 0:
                pos[n_pos] = r
                n_pos += 1
            elif v < 0:
                neg[n_neg] = r
                n_neg += 1
        n_keep = rows - n_pos - n_neg
        n_new = n_pos * n_neg
        if n_keep + n_new > 50 * max_rows:
            return _TOO_MANY_PAIRS, eliminated, n_keep + n_new, tab[:0, m:]
        out = np.empty((n_keep + n_new, width), dtype=np.int64)
        k = 0
        for r in range(rows):
            if tab[r, j] == 0:
                out[k] = tab[r]
                k += 1
        for ia in range(n_pos):
            a = pos[ia]
            for ib in range(n_neg):
                b = neg[ib]
                ca = tab[a, j]
                cb = -tab[b, j]
                g = 0
                for c in range(width):
                    v = cb * tab[a, c] + ca * tab[b, c]
                    out[k, c] = v
                    if v != 0:
                        g = _gcd(g, abs(v))
                if g > 1:
                    for c in range(width):
                        out[k, c] //= g
                for c in range(width):
                    if abs(out[k, c]) > safe_magnitude:
                        return _TOO_BIG, eliminated, k, tab[:0, m:]
                k += 1
        if n_new > 0:
            bitsets = np.zeros((k, n_words), dtype=np.uint64)
            size = np.zeros(k, dtype=np.int64)
            for r in range(k):
                for i in range(n):
                    if out[r, m + i] != 0:
                        bitsets[r, i // 64] |= np.uint64(1) << np.uint64(i % 64)
                        size[r] += 1
            order = np.argsort(size, kind="mergesort")
            drop = _non_minimal(bitsets, order, size)
            kept = 0
            for r in range(k):
                if not drop[r]:
                    if kept != r:
                        out[kept] = out[r]
                    kept += 1
            k = kept
        tab = out[:k]
        rows = k
        if rows > max_rows:
            return _TOO_MANY_ROWS, eliminated, rows, tab[:0, m:]
    return _OK, eliminated, rows, tab[:rows, m:].copy()


def _farkas(matrix: IntArray, max_rows: int, what: str) -> IntArray:
    """Minimal-support semi-positive solutions ``y`` of ``y^T A = 0`` (A is ``(n, m)``).

    Raises:
        AnalysisLimitError: The tableau outgrew ``max_rows`` or its numbers grew too large.
    """
    n, m = matrix.shape
    if n == 0:
        return np.zeros((0, 0), dtype=np.int64)
    status, eliminated, rows, result = _farkas_kernel(
        np.ascontiguousarray(matrix, dtype=np.int64), max_rows, _SAFE_MAGNITUDE
    )
    hint = "raise the limit (--max-invariant-rows) or skip invariants (--no-invariants)"
    if status == _TOO_MANY_PAIRS:
        raise AnalysisLimitError(
            f"{what}: the Farkas tableau would grow to {rows} rows (limit {max_rows}) when"
            f" eliminating column {eliminated} of {m}",
            hint=hint,
        )
    if status == _TOO_MANY_ROWS:
        raise AnalysisLimitError(
            f"{what}: more than {max_rows} candidate invariants after eliminating"
            f" {eliminated} of {m} columns",
            hint=hint,
        )
    if status == _TOO_BIG:
        raise AnalysisLimitError(
            f"{what}: invariant coefficients exceed 2^40, integer overflow is near",
            hint="skip invariants (--no-invariants) for this net",
        )
    out: IntArray = np.asarray(result, dtype=np.int64)
    # Deterministic order: by support, lexicographically on the element order.
    if out.shape[0] > 1:
        keys = [tuple(np.flatnonzero(r)) for r in out]
        order = sorted(range(len(keys)), key=lambda i: keys[i])
        out = out[order]
    return out


def p_invariant_matrix(cnet: CompiledNet, *, max_rows: int = DEFAULT_MAX_ROWS) -> IntArray:
    """The minimal semi-positive P-invariants as the rows of a ``(k, P)`` weight matrix.

    The same invariants, in the same order, as :func:`p_invariants`, without building an
    :class:`Invariant` per row (what a caller that only computes with the weights needs).

    Args:
        cnet: The compiled net.
        max_rows: Tableau row limit, as for :func:`p_invariants`.

    Returns:
        ``(k, P)`` int64 weights, one row per invariant (``(0, 0)`` for a net without places).

    Raises:
        AnalysisLimitError: The tableau outgrew ``max_rows``.
    """
    return _farkas(incidence_matrix(cnet), max_rows, "P-invariants")


def p_invariants(cnet: CompiledNet, *, max_rows: int = DEFAULT_MAX_ROWS) -> tuple[Invariant, ...]:
    """The minimal semi-positive P-invariants of the net.

    Args:
        cnet: The compiled net.
        max_rows: Give up (with :class:`~smartloc.errors.AnalysisLimitError`) when the Farkas
            tableau holds more rows than this.

    Returns:
        The invariants, each with its conserved constant ``y . M0``.

    Raises:
        AnalysisLimitError: The tableau outgrew ``max_rows``.
    """
    rows = p_invariant_matrix(cnet, max_rows=max_rows)
    initial = cnet.initial
    out = []
    for r in rows:
        weights = {cnet.places[i]: int(r[i]) for i in np.flatnonzero(r)}
        out.append(Invariant("P", weights, int(r @ initial)))
    return tuple(out)


def t_invariants(cnet: CompiledNet, *, max_rows: int = DEFAULT_MAX_ROWS) -> tuple[Invariant, ...]:
    """The minimal semi-positive T-invariants (firing count vectors ``x`` with ``C x = 0``).

    Args:
        cnet: The compiled net.
        max_rows: Tableau row limit, as for :func:`p_invariants`.

    Returns:
        The invariants.

    Raises:
        AnalysisLimitError: The tableau outgrew ``max_rows``.
    """
    rows = _farkas(incidence_matrix(cnet).T.copy(), max_rows, "T-invariants")
    out = []
    for r in rows:
        weights = {cnet.transitions[i]: int(r[i]) for i in np.flatnonzero(r)}
        out.append(Invariant("T", weights))
    return tuple(out)


def structural_bounds(
    cnet: CompiledNet, invariants: tuple[Invariant, ...] | None = None
) -> IntArray:
    """An upper bound on the tokens of each place over all reachable markings.

    The bound of place ``p`` is the smallest ``floor((y . M0) / y_p)`` over the P-invariants
    ``y`` covering ``p``, and never more than the place's capacity (an uncovered place keeps
    the capacity, or :data:`~smartloc.net.compiled.UNBOUNDED`).

    Args:
        cnet: The compiled net.
        invariants: Its P-invariants (computed when ``None``).

    Returns:
        ``(P,)`` bounds; :data:`~smartloc.net.compiled.UNBOUNDED` where none is known.
    """
    if invariants is None:
        invariants = p_invariants(cnet)
    bounds = np.maximum(cnet.capacity, cnet.initial)
    for inv in invariants:
        if inv.kind != "P" or inv.constant is None:
            continue
        for name, w in inv.weights.items():
            i = cnet.place_index[name]
            bounds[i] = min(int(bounds[i]), inv.constant // w)
    return bounds
