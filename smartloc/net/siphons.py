"""Siphons and traps: structural sets of places that, once empty (siphon) or marked (trap), stay so.

A set of places ``S`` is a **siphon** when every transition that puts tokens into ``S`` also
takes tokens from ``S`` (``•S ⊆ S•``): an empty siphon never gains a token again, so the
transitions around it are dead. It is a **trap** when every transition that takes from ``S``
also puts into ``S`` (``S• ⊆ •S``): a marked trap never empties. A read arc counts as an input
and an output of its transition (a self-loop), unless an input arc of the same transition
on the same place already covers it.

Commoner's condition — every minimal siphon contains an initially marked trap — implies that
an *ordinary* net (all arc weights 1) has no deadlock, and for free-choice nets it is exactly
liveness (Commoner 1972; Murata 1989, section VII) [R]. Inhibitor arcs and capacities are
outside this theory: :func:`siphon_report` does not compute anything for such nets.

Minimal siphons (and traps) are enumerated by a depth-first search that grows a set until it
is one, branching over the input places of a transition that violates the condition; the
number of minimal siphons can be exponential, so the search has a node budget.

Example:
    >>> from smartloc.net.model import Net
    >>> from smartloc.net.compiled import compile_net
    >>> net = Net.model_validate({
    ...     "format": 1,
    ...     "places": [{"id": "a", "tokens": 1}, {"id": "b"}],
    ...     "transitions": [{"id": "ab", "in": ["a"], "out": ["b"]},
    ...                     {"id": "ba", "in": ["b"], "out": ["a"]}],
    ... })
    >>> report = siphon_report(compile_net(net))
    >>> report.siphons, report.commoner
    ((('a', 'b'),), True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from smartloc.errors import AnalysisLimitError
from smartloc.net.compiled import UNBOUNDED, CompiledNet

__all__ = [
    "DEFAULT_MAX_SEARCH_NODES",
    "SiphonReport",
    "is_siphon",
    "is_trap",
    "maximal_trap_in",
    "minimal_siphons",
    "minimal_traps",
    "siphon_report",
]

#: Node budget of the minimal siphon/trap search [G].
DEFAULT_MAX_SEARCH_NODES: int = 20_000

BoolArray = npt.NDArray[np.bool_]


def _weights(cnet: CompiledNet) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """``(T, P)`` input and output weights of the equivalent plain net.

    A read arc of weight ``r`` on a place the transition consumes ``c`` from is an input of
    ``max(c, r)`` and an output of ``max(0, r - c)`` (a self-loop when ``c = 0``).
    """
    extra = np.maximum(0, cnet.read - cnet.pre)
    return cnet.need, cnet.post + extra


def _arcs(cnet: CompiledNet) -> tuple[BoolArray, BoolArray]:
    """``(T, P)`` input and output incidence of the equivalent plain net."""
    inputs, outputs = _weights(cnet)
    return inputs > 0, outputs > 0


def _violations(inputs: BoolArray, outputs: BoolArray, members: BoolArray) -> npt.NDArray[np.intp]:
    """Transitions that put tokens into the set but take none from it."""
    into = outputs[:, members].any(axis=1)
    from_ = inputs[:, members].any(axis=1)
    out: npt.NDArray[np.intp] = np.flatnonzero(into & ~from_)
    return out


def _members(cnet: CompiledNet, places: tuple[str, ...] | list[str]) -> BoolArray:
    members = np.zeros(cnet.n_places, dtype=np.bool_)
    for p in places:
        members[cnet.place_index[p]] = True
    return members


def is_siphon(cnet: CompiledNet, places: tuple[str, ...] | list[str]) -> bool:
    """Whether a non-empty set of places is a siphon (``•S ⊆ S•``)."""
    inputs, outputs = _arcs(cnet)
    members = _members(cnet, places)
    return bool(members.any()) and len(_violations(inputs, outputs, members)) == 0


def is_trap(cnet: CompiledNet, places: tuple[str, ...] | list[str]) -> bool:
    """Whether a non-empty set of places is a trap (``S• ⊆ •S``)."""
    inputs, outputs = _arcs(cnet)
    members = _members(cnet, places)
    return bool(members.any()) and len(_violations(outputs, inputs, members)) == 0


def maximal_trap_in(cnet: CompiledNet, places: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """The largest trap contained in a set of places (empty when there is none).

    Places are removed while some transition takes from the place but puts nothing back into
    the remaining set; what is left is the union of every trap inside the set.
    """
    inputs, outputs = _arcs(cnet)
    members = _members(cnet, places)
    changed = True
    while changed:
        changed = False
        for p in np.flatnonzero(members):
            takers = np.flatnonzero(inputs[:, p])
            if takers.size and not outputs[np.ix_(takers, members)].any(axis=1).all():
                members[p] = False
                changed = True
    return tuple(cnet.places[i] for i in np.flatnonzero(members))


def _minimal_sets(
    inputs: BoolArray, outputs: BoolArray, n_places: int, max_nodes: int, what: str
) -> list[frozenset[int]]:
    """Minimal non-empty sets with no violation, by depth-first growth from each place.

    Sets are Python integers used as bit sets (bit ``p`` for place ``p``); a violation is a
    transition with an output in the set and no input in it.
    """
    in_mask = [sum(1 << int(p) for p in np.flatnonzero(row)) for row in inputs]
    out_mask = [sum(1 << int(p) for p in np.flatnonzero(row)) for row in outputs]
    in_places = [[1 << int(p) for p in np.flatnonzero(row)] for row in inputs]
    arcs = list(zip(in_mask, out_mask, in_places, strict=True))
    found: list[int] = []
    seen: set[int] = set()
    nodes = 0
    for start in range(n_places):
        stack = [1 << start]
        while stack:
            current = stack.pop()
            if current in seen or any(f & ~current == 0 for f in found):
                continue
            seen.add(current)
            nodes += 1
            if nodes > max_nodes:
                raise AnalysisLimitError(
                    f"{what}: the search visited more than {max_nodes} sets",
                    hint="the net has very many minimal siphons or traps; skip them (--no-siphons)",
                )
            violation = None
            for ins, outs, places in arcs:
                if outs & current and not ins & current:
                    violation = places
                    break
            if violation is None:
                found = [f for f in found if current & ~f != 0]
                found.append(current)
                continue
            # The violating transition needs one of its inputs in the set.
            stack.extend(current | bit for bit in violation)
    sets = [frozenset(p for p in range(n_places) if f >> p & 1) for f in found]
    return sorted(sets, key=lambda f: (len(f), sorted(f)))


def minimal_siphons(
    cnet: CompiledNet, *, max_nodes: int = DEFAULT_MAX_SEARCH_NODES
) -> tuple[tuple[str, ...], ...]:
    """Every minimal siphon, smallest first, each as place ids in net order.

    Raises:
        AnalysisLimitError: The search outgrew ``max_nodes``.
    """
    inputs, outputs = _arcs(cnet)
    sets = _minimal_sets(inputs, outputs, cnet.n_places, max_nodes, "minimal siphons")
    return tuple(tuple(cnet.places[i] for i in sorted(s)) for s in sets)


def minimal_traps(
    cnet: CompiledNet, *, max_nodes: int = DEFAULT_MAX_SEARCH_NODES
) -> tuple[tuple[str, ...], ...]:
    """Every minimal trap, smallest first, each as place ids in net order.

    Raises:
        AnalysisLimitError: The search outgrew ``max_nodes``.
    """
    inputs, outputs = _arcs(cnet)
    sets = _minimal_sets(outputs, inputs, cnet.n_places, max_nodes, "minimal traps")
    return tuple(tuple(cnet.places[i] for i in sorted(s)) for s in sets)


@dataclass(frozen=True)
class SiphonReport:
    """Minimal siphons and traps and Commoner's condition.

    Attributes:
        siphons: Minimal siphons (place ids).
        traps: Minimal traps (place ids).
        unmarked_siphons: Minimal siphons without a token in the initial marking (their
            output transitions can never fire).
        siphons_without_marked_trap: Minimal siphons whose maximal trap is empty or unmarked.
        ordinary: All arc weights are 1.
        commoner: Every minimal siphon contains an initially marked trap.
    """

    siphons: tuple[tuple[str, ...], ...]
    traps: tuple[tuple[str, ...], ...]
    unmarked_siphons: tuple[tuple[str, ...], ...]
    siphons_without_marked_trap: tuple[tuple[str, ...], ...]
    ordinary: bool
    commoner: bool

    @property
    def deadlock_free_by_commoner(self) -> bool:
        """True when the net is ordinary and Commoner's condition holds (no deadlock)."""
        return self.ordinary and self.commoner

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready mapping."""
        return {
            "siphons": [list(s) for s in self.siphons],
            "traps": [list(t) for t in self.traps],
            "unmarked_siphons": [list(s) for s in self.unmarked_siphons],
            "siphons_without_marked_trap": [list(s) for s in self.siphons_without_marked_trap],
            "ordinary": self.ordinary,
            "commoner": self.commoner,
            "deadlock_free_by_commoner": self.deadlock_free_by_commoner,
        }


def siphon_report(cnet: CompiledNet, *, max_nodes: int = DEFAULT_MAX_SEARCH_NODES) -> SiphonReport:
    """Minimal siphons and traps, and whether every siphon holds a marked trap.

    Args:
        cnet: A net without inhibitor arcs or capacities.
        max_nodes: Node budget of each search.

    Returns:
        The report.

    Raises:
        AnalysisLimitError: The net has inhibitor arcs or capacities (the theory does not
            apply), or a search outgrew ``max_nodes``.
    """
    if cnet.has_inhibitors or bool(np.any(cnet.capacity != UNBOUNDED)):
        raise AnalysisLimitError(
            "siphons and traps: not computed for nets with inhibitor arcs or capacities"
            " (Commoner's condition is about plain P/T nets)"
        )
    siphons = minimal_siphons(cnet, max_nodes=max_nodes)
    traps = minimal_traps(cnet, max_nodes=max_nodes)
    marked = {p for p, n in zip(cnet.places, cnet.initial, strict=True) if n > 0}
    unmarked = tuple(s for s in siphons if not marked.intersection(s))
    without = tuple(s for s in siphons if not marked.intersection(maximal_trap_in(cnet, s)))
    w_in, w_out = _weights(cnet)
    ordinary = bool(np.all(w_in <= 1) and np.all(w_out <= 1))
    return SiphonReport(
        siphons=siphons,
        traps=traps,
        unmarked_siphons=unmarked,
        siphons_without_marked_trap=without,
        ordinary=ordinary,
        commoner=len(without) == 0,
    )
