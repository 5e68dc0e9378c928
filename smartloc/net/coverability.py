"""Karp-Miller coverability: decides boundedness and names each unbounded place.

The Karp-Miller graph is built breadth-first over *ω-markings* (a place may hold ``ω``,
"as many tokens as wanted"). When a new marking ``M'`` strictly covers a marking ``M`` on the
path from the initial marking to it (``M' >= M``, ``M' != M``), the firing sequence ``σ``
from ``M`` to ``M'`` can be repeated forever, so every place where ``M'`` exceeds ``M``
becomes ``ω`` (the acceleration). Markings already in the graph are not expanded again, so
the procedure ends on every P/T net; on a bounded net no acceleration happens and the graph
is exactly the reachability graph.

Extensions: ``σ`` can only be repeated when the enabling conditions are monotone in the
growing places, so a place with a finite capacity or tested by an inhibitor arc is never
accelerated (a place with a capacity is bounded anyway). For nets where an unbounded place is
tested by an inhibitor the exploration may then not end; the node and time budgets stop it
and the result says ``complete=False``.

Example:
    >>> from smartloc.net.model import Net
    >>> from smartloc.net.compiled import compile_net
    >>> net = Net.model_validate({
    ...     "format": 1,
    ...     "places": [{"id": "A", "tokens": 1}, {"id": "B"}],
    ...     "transitions": [{"id": "t", "in": ["A"], "out": {"A": 1, "B": 1}}],
    ... })
    >>> km = karp_miller(compile_net(net))
    >>> km.unbounded_places, km.witnesses()[0].pump_names
    (('B',), ('t',))
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt

from smartloc.net.compiled import UNBOUNDED, CompiledNet

__all__ = [
    "DEFAULT_MAX_NODES",
    "OMEGA",
    "CoverabilityGraph",
    "PumpingWitness",
    "karp_miller",
]

#: Token count standing for ω in the markings of a :class:`CoverabilityGraph`.
OMEGA: int = -1

#: Default node budget of :func:`karp_miller` [G].
DEFAULT_MAX_NODES: int = 200_000

IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True)
class PumpingWitness:
    """Why one place is unbounded.

    Firing :attr:`prefix` from the initial marking and then :attr:`pump` over and over adds
    tokens to :attr:`place` each round. When :attr:`exact` is False the prefix passes through
    markings that already hold ω in other places: repeat the earlier pumps enough times first.

    Attributes:
        place: The unbounded place.
        prefix: Transition indices from the initial marking to the pumping loop.
        pump: Transition indices of the loop.
        prefix_names: The same as transition ids.
        pump_names: The same as transition ids.
        exact: True when ``prefix`` followed by ``pump`` is fireable as it stands.
    """

    place: str
    prefix: tuple[int, ...]
    pump: tuple[int, ...]
    prefix_names: tuple[str, ...]
    pump_names: tuple[str, ...]
    exact: bool

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready mapping."""
        return {
            "place": self.place,
            "prefix": list(self.prefix_names),
            "pump": list(self.pump_names),
            "exact": self.exact,
        }


@dataclass(frozen=True, eq=False)
class CoverabilityGraph:
    """The Karp-Miller graph of a net.

    Attributes:
        places: Place ids.
        transitions: Transition ids.
        markings: One ω-marking per node (tuples, :data:`OMEGA` for ω); node 0 is initial.
        parent: Per node, ``(parent node, transition)`` of the tree edge that created it,
            ``(-1, -1)`` for the root.
        edges: ``(src, transition, dst)`` for every firing, tree edges and the others.
        accelerations: ``(node, ancestor, places, real)``: the node's marking strictly
            covered the ancestor's, and these place indices became ω there; ``real`` is True
            when the covering holds for the actual token counts (no ω involved), so the loop
            pumps as it stands.
        complete: False when a budget stopped the construction.
        stop_reason: ``"max_nodes"``, ``"time_budget"`` or ``None``.
        seconds: Wall-clock time (s).
    """

    places: tuple[str, ...]
    transitions: tuple[str, ...]
    markings: tuple[tuple[int, ...], ...]
    parent: tuple[tuple[int, int], ...]
    edges: tuple[tuple[int, int, int], ...]
    accelerations: tuple[tuple[int, int, tuple[int, ...], bool], ...]
    complete: bool
    stop_reason: str | None
    seconds: float

    @cached_property
    def unbounded_places(self) -> tuple[str, ...]:
        """Places that hold ω in some node (unbounded), in place order."""
        seen: set[int] = set()
        for _, _, places, _ in self.accelerations:
            seen.update(places)
        return tuple(self.places[p] for p in sorted(seen))

    @property
    def bounded(self) -> bool | None:
        """True (bounded), False (unbounded) or None (budget hit before any ω was found)."""
        if self.unbounded_places:
            return False
        return True if self.complete else None

    @cached_property
    def max_tokens_per_place(self) -> IntArray:
        """``(P,)`` most tokens per place over the nodes, :data:`UNBOUNDED` for ω places."""
        out = np.zeros(len(self.places), dtype=np.int64)
        for m in self.markings:
            for p, n in enumerate(m):
                if n == OMEGA:
                    out[p] = UNBOUNDED
                elif out[p] != UNBOUNDED and n > out[p]:
                    out[p] = n
        return out

    def path_to(self, node: int) -> tuple[int, ...]:
        """Transition indices of the tree path from the root to ``node``."""
        out: list[int] = []
        while node > 0:
            node, t = self.parent[node]
            out.append(t)
        out.reverse()
        return tuple(out)

    def witnesses(self) -> tuple[PumpingWitness, ...]:
        """One pumping witness per unbounded place (the first acceleration that made it ω)."""
        first: dict[int, tuple[int, int, bool]] = {}
        for node, ancestor, places, real in self.accelerations:
            for p in places:
                first.setdefault(p, (node, ancestor, real))
        out = []
        for p in sorted(first):
            node, ancestor, real = first[p]
            full = self.path_to(node)
            prefix = self.path_to(ancestor)
            pump = full[len(prefix) :]
            exact = real and all(OMEGA not in self.markings[a] for a in self._ancestors(node))
            out.append(
                PumpingWitness(
                    place=self.places[p],
                    prefix=prefix,
                    pump=pump,
                    prefix_names=tuple(self.transitions[t] for t in prefix),
                    pump_names=tuple(self.transitions[t] for t in pump),
                    exact=exact,
                )
            )
        return tuple(out)

    def _ancestors(self, node: int) -> list[int]:
        out = []
        node = self.parent[node][0]
        while node >= 0:
            out.append(node)
            node = self.parent[node][0]
        return out


def karp_miller(
    cnet: CompiledNet,
    *,
    max_nodes: int = DEFAULT_MAX_NODES,
    time_budget: float | None = None,
) -> CoverabilityGraph:
    """Build the Karp-Miller coverability graph (breadth-first, with acceleration).

    Args:
        cnet: The compiled net.
        max_nodes: Stop after this many nodes (``complete`` is then False).
        time_budget: Stop after about this many seconds (s).

    Returns:
        The graph; see :attr:`CoverabilityGraph.bounded` and
        :meth:`CoverabilityGraph.witnesses`.
    """
    start = time.perf_counter()
    n_places = cnet.n_places
    need = [tuple((int(p), int(v)) for p, v in _nz(row)) for row in cnet.need]
    inhibit = [tuple((int(p), int(v)) for p, v in _nz(row)) for row in cnet.inhibit]
    change = [tuple((int(p), int(v)) for p, v in _nz(row)) for row in cnet.change]
    cap = [int(c) for c in cnet.capacity]
    capacity = [
        tuple((p, cap[p] - v) for p, v in ch if v > 0 and cap[p] != UNBOUNDED) for ch in change
    ]
    # Places whose growth keeps every enabling condition monotone (may become ω).
    tested = {p for arcs in inhibit for p, _ in arcs}
    can_pump = [p not in tested and cap[p] == UNBOUNDED for p in range(n_places)]

    root = tuple(int(x) for x in cnet.initial)
    markings: list[tuple[int, ...]] = [root]
    parent: list[tuple[int, int]] = [(-1, -1)]
    index: dict[tuple[int, ...], int] = {root: 0}
    edges: list[tuple[int, int, int]] = []
    accelerations: list[tuple[int, int, tuple[int, ...], bool]] = []
    queue: deque[int] = deque([0])
    stop_reason: str | None = None
    while queue:
        if time_budget is not None and time.perf_counter() - start > time_budget:
            stop_reason = "time_budget"
            break
        node = queue[0]
        m = markings[node]
        successors: list[tuple[int, tuple[int, ...]]] = []
        for t in range(cnet.n_transitions):
            if not _enabled(m, need[t], inhibit[t], capacity[t]):
                continue
            tokens = list(m)
            for p, v in change[t]:
                if tokens[p] != OMEGA:
                    tokens[p] += v
            successors.append((t, tuple(tokens)))
        new_count = sum(1 for _, s in successors if s not in index)
        if len(markings) + new_count > max_nodes:
            stop_reason = "max_nodes"
            break
        queue.popleft()
        for t, succ in successors:
            if succ in index:
                edges.append((node, t, index[succ]))
                continue
            accelerated, grown = _accelerate(succ, node, markings, parent, can_pump)
            if accelerated in index:
                dst = index[accelerated]
            else:
                dst = len(markings)
                markings.append(accelerated)
                parent.append((node, t))
                index[accelerated] = dst
                queue.append(dst)
                accelerations.extend((dst, a, places, real) for a, places, real in grown)
            edges.append((node, t, dst))
    return CoverabilityGraph(
        places=cnet.places,
        transitions=cnet.transitions,
        markings=tuple(markings),
        parent=tuple(parent),
        edges=tuple(edges),
        accelerations=tuple(accelerations),
        complete=stop_reason is None,
        stop_reason=stop_reason,
        seconds=time.perf_counter() - start,
    )


def _nz(row: IntArray) -> list[tuple[int, int]]:
    return [(int(p), int(row[p])) for p in np.flatnonzero(row)]


def _enabled(
    m: tuple[int, ...],
    need: tuple[tuple[int, int], ...],
    inhibit: tuple[tuple[int, int], ...],
    capacity: tuple[tuple[int, int], ...],
) -> bool:
    for p, v in need:
        if m[p] != OMEGA and m[p] < v:
            return False
    for p, v in inhibit:
        # Inhibitor-tested places are never accelerated, so m[p] is a number here.
        if m[p] >= v:
            return False
    return all(m[p] <= v for p, v in capacity)


def _accelerate(
    succ: tuple[int, ...],
    node: int,
    markings: list[tuple[int, ...]],
    parent: list[tuple[int, int]],
    can_pump: list[bool],
) -> tuple[tuple[int, ...], list[tuple[int, tuple[int, ...], bool]]]:
    """Apply the Karp-Miller acceleration against every ancestor (the node itself included)."""
    current = list(succ)
    grown: list[tuple[int, tuple[int, ...], bool]] = []
    a = node
    while a >= 0:
        anc = markings[a]
        covers = True
        bigger: list[int] = []
        for p, n in enumerate(current):
            k = anc[p]
            if n == OMEGA:
                if k != OMEGA:
                    bigger.append(p)
            elif k == OMEGA or n < k:
                covers = False
                break
            elif n > k:
                bigger.append(p)
        if covers and bigger:
            pumpable = [p for p in bigger if current[p] != OMEGA]
            if pumpable and all(can_pump[p] for p in pumpable):
                for p in pumpable:
                    current[p] = OMEGA
                # Real when the actual successor covers the ancestor without any ω.
                real = (
                    OMEGA not in succ
                    and OMEGA not in anc
                    and all(n >= k for n, k in zip(succ, anc, strict=True))
                )
                grown.append((a, tuple(pumpable), real))
        a = parent[a][0]
    return tuple(current), grown
