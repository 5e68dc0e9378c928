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


def _normalise_rows(rows: IntArray) -> IntArray:
    if rows.shape[0] == 0:
        return rows
    g = np.gcd.reduce(np.abs(rows), axis=1)
    g[g == 0] = 1
    out: IntArray = rows // g[:, None]
    return out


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


def _minimal_supports(rows: IntArray, n_cols: int) -> IntArray:
    """Drop rows whose support (in the identity part) contains another row's support."""
    if rows.shape[0] <= 1:
        return rows
    supp = rows[:, n_cols:] != 0
    n_words = max(1, (supp.shape[1] + 63) // 64)
    padded = np.zeros((supp.shape[0], n_words * 64), dtype=np.bool_)
    padded[:, : supp.shape[1]] = supp
    bits = np.packbits(padded.reshape(supp.shape[0], n_words, 64), axis=2, bitorder="little")
    bitsets = np.ascontiguousarray(bits).view(np.uint64).reshape(supp.shape[0], n_words)
    size = supp.sum(axis=1).astype(np.int64)
    order = np.argsort(size, kind="stable").astype(np.int64)
    out: IntArray = rows[~_non_minimal(bitsets, order, size)]
    return out


def _farkas(matrix: IntArray, max_rows: int, what: str) -> IntArray:
    """Minimal-support semi-positive solutions ``y`` of ``y^T A = 0`` (A is ``(n, m)``)."""
    n, m = matrix.shape
    if n == 0:
        return np.zeros((0, 0), dtype=np.int64)
    tableau: IntArray = np.hstack([matrix.astype(np.int64), np.eye(n, dtype=np.int64)])
    remaining = list(range(m))
    while remaining:
        # Eliminate the column that creates the fewest new rows first (a standard heuristic).
        col_block = tableau[:, remaining]
        n_pos = (col_block > 0).sum(axis=0)
        n_neg = (col_block < 0).sum(axis=0)
        k = int(np.argmin(n_pos * n_neg - n_pos - n_neg))
        j = remaining.pop(k)
        column = tableau[:, j]
        pos = np.flatnonzero(column > 0)
        neg = np.flatnonzero(column < 0)
        keep = tableau[column == 0]
        if len(pos) and len(neg):
            a = np.repeat(pos, len(neg))
            b = np.tile(neg, len(pos))
            if len(a) + len(keep) > 50 * max_rows:
                raise AnalysisLimitError(
                    f"{what}: the Farkas tableau would grow to {len(a) + len(keep)} rows"
                    f" (limit {max_rows})",
                    hint="the net has very many minimal invariants; raise the limit"
                    " (--max-invariant-rows) or skip invariants (--no-invariants)",
                )
            new = (-column[b])[:, None] * tableau[a] + column[a][:, None] * tableau[b]
            new = _normalise_rows(new)
            combined = np.vstack([keep, new])
        else:
            combined = keep
        tableau = _minimal_supports(combined, m)
        if tableau.shape[0] > max_rows:
            raise AnalysisLimitError(
                f"{what}: more than {max_rows} candidate invariants after eliminating"
                f" {m - len(remaining)} of {m} columns",
                hint="raise the limit (--max-invariant-rows) or skip invariants (--no-invariants)",
            )
        if tableau.size and int(np.abs(tableau).max()) > _SAFE_MAGNITUDE:
            raise AnalysisLimitError(
                f"{what}: invariant coefficients exceed 2^40, integer overflow is near",
                hint="skip invariants (--no-invariants) for this net",
            )
    result: IntArray = tableau[:, m:]
    # Deterministic order: by support, lexicographically on the element order.
    if result.shape[0] > 1:
        keys = [tuple(np.flatnonzero(r)) for r in result]
        order = sorted(range(len(keys)), key=lambda i: keys[i])
        result = result[order]
    return result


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
    rows = _farkas(incidence_matrix(cnet), max_rows, "P-invariants")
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
