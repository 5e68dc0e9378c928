"""A net compiled once into index arrays, shared by the engine and the analysers.

Places and transitions keep their file order; index ``i`` of every array is the ``i``-th place
or transition of the file. Arrays are read-only so a compiled net can be shared freely.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
import numpy.typing as npt

from smartloc.net.model import Net

__all__ = ["UNBOUNDED", "CompiledNet", "SparseArcs", "compile_net"]

#: Capacity value meaning "no capacity limit".
UNBOUNDED: int = np.iinfo(np.int64).max

IntArray = npt.NDArray[np.int64]

#: Sparse arcs of one transition: ``((place_index, value), ...)`` in place order.
SparseArcs = tuple[tuple[int, int], ...]


def _frozen(a: npt.ArrayLike) -> IntArray:
    arr = np.array(a, dtype=np.int64)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class CompiledNet:
    """Index arrays of a net (T transitions x P places).

    Attributes:
        net: The source net.
        places: Place ids, index order.
        transitions: Transition ids, index order.
        place_index: Place id -> index.
        transition_index: Transition id -> index.
        pre: ``(T, P)`` tokens consumed by each transition (input arc weights).
        post: ``(T, P)`` tokens produced (output arc weights).
        read: ``(T, P)`` tokens a read arc requires (0 where there is none).
        inhibit: ``(T, P)`` inhibitor thresholds: enabled only while ``M[p] < inhibit``
            (0 where there is none).
        need: ``(T, P)`` tokens required to be enabled: ``max(pre, read)``.
        change: ``(T, P)`` effect of firing, ``post - pre``.
        capacity: ``(P,)`` capacities, :data:`UNBOUNDED` where there is none.
        initial: ``(P,)`` initial marking.
        events: Event label of each transition, ``None`` for immediate ones.
        priority: ``(T,)`` priorities.
        immediate_order: Immediate transitions, highest priority first, then file order.
        by_event: Event -> its transitions, highest priority first, then file order.
        need_arcs: Per transition, the places it needs tokens in, ``(place, max(pre, read))``
            (fast path of the engine, derived from the arrays).
        inhibit_arcs: Per transition, its inhibitor arcs ``(place, threshold)``.
        change_arcs: Per transition, the places its firing changes ``(place, post - pre)``.
        capacity_arcs: Per transition, ``(place, capacity - (post - pre))`` for each place with
            a finite capacity that its firing increases: enabled only while ``M[p]`` is at most
            that value.
        immediate: Per transition, ``True`` when it has no event.
        fast_arcs: Per transition, ``(need_arcs, inhibit_arcs, capacity_arcs, change_arcs)``
            in one tuple (one lookup in the engine's inner loop).
        cycle_memo: The engine's memo of whole cycles, ``(marking, events) -> (Step, longest
            closure)``, filled by :func:`smartloc.net.engine.run_cycle` (bounded in size).
            The engine is a pure function, so this lazily built table of the behaviour graph
            never changes a result; it only skips recomputing cycles seen before.
    """

    net: Net
    places: tuple[str, ...]
    transitions: tuple[str, ...]
    place_index: Mapping[str, int]
    transition_index: Mapping[str, int]
    pre: IntArray
    post: IntArray
    read: IntArray
    inhibit: IntArray
    need: IntArray
    change: IntArray
    capacity: IntArray
    initial: IntArray
    events: tuple[str | None, ...]
    priority: IntArray
    immediate_order: tuple[int, ...]
    by_event: Mapping[str, tuple[int, ...]]
    need_arcs: tuple[SparseArcs, ...] = field(init=False, repr=False)
    inhibit_arcs: tuple[SparseArcs, ...] = field(init=False, repr=False)
    change_arcs: tuple[SparseArcs, ...] = field(init=False, repr=False)
    capacity_arcs: tuple[SparseArcs, ...] = field(init=False, repr=False)
    immediate: tuple[bool, ...] = field(init=False, repr=False)
    fast_arcs: tuple[tuple[SparseArcs, SparseArcs, SparseArcs, SparseArcs], ...] = field(
        init=False, repr=False
    )
    cycle_memo: dict[Any, Any] = field(init=False, repr=False, default_factory=dict)

    def __post_init__(self) -> None:
        def sparse(rows: IntArray) -> tuple[SparseArcs, ...]:
            return tuple(tuple((int(p), int(row[p])) for p in np.flatnonzero(row)) for row in rows)

        capacity_arcs = []
        for row in self.change:
            capacity_arcs.append(
                tuple(
                    (int(p), int(self.capacity[p] - row[p]))
                    for p in np.flatnonzero(row > 0)
                    if self.capacity[p] != UNBOUNDED
                )
            )
        object.__setattr__(self, "need_arcs", sparse(self.need))
        object.__setattr__(self, "inhibit_arcs", sparse(self.inhibit))
        object.__setattr__(self, "change_arcs", sparse(self.change))
        object.__setattr__(self, "capacity_arcs", tuple(capacity_arcs))
        object.__setattr__(self, "immediate", tuple(e is None for e in self.events))
        object.__setattr__(
            self,
            "fast_arcs",
            tuple(
                zip(
                    self.need_arcs,
                    self.inhibit_arcs,
                    self.capacity_arcs,
                    self.change_arcs,
                    strict=True,
                )
            ),
        )

    @property
    def n_places(self) -> int:
        """Number of places."""
        return len(self.places)

    @property
    def n_transitions(self) -> int:
        """Number of transitions."""
        return len(self.transitions)

    @property
    def has_capacities(self) -> bool:
        """True when some place has a finite capacity."""
        return bool(np.any(self.capacity != UNBOUNDED))

    @property
    def has_inhibitors(self) -> bool:
        """True when some transition has an inhibitor arc."""
        return bool(np.any(self.inhibit))


def compile_net(net: Net) -> CompiledNet:
    """Compile a (validated) net into index arrays.

    Args:
        net: A net that passed :func:`smartloc.net.validate.check_net`.

    Returns:
        The compiled net.

    Raises:
        KeyError: An arc names a place that does not exist (the net was not validated).
    """
    places = net.place_ids
    transitions = net.transition_ids
    pidx = {p: i for i, p in enumerate(places)}
    tidx = {t: i for i, t in enumerate(transitions)}
    shape = (len(transitions), len(places))
    arrays = {k: np.zeros(shape, dtype=np.int64) for k in ("inputs", "outputs", "read", "inhibit")}
    for ti, t in enumerate(net.transitions):
        for kind, arr in arrays.items():
            for place, weight in getattr(t, kind).items():
                arr[ti, pidx[place]] = weight
    capacity = [UNBOUNDED if p.capacity is None else p.capacity for p in net.places]
    priority = [t.priority for t in net.transitions]

    def ordered(indices: list[int]) -> tuple[int, ...]:
        return tuple(sorted(indices, key=lambda i: (-priority[i], i)))

    by_event: dict[str, list[int]] = {}
    for ti, t in enumerate(net.transitions):
        if t.event is not None:
            by_event.setdefault(t.event, []).append(ti)
    pre, post = arrays["inputs"], arrays["outputs"]
    return CompiledNet(
        net=net,
        places=places,
        transitions=transitions,
        place_index=MappingProxyType(pidx),
        transition_index=MappingProxyType(tidx),
        pre=_frozen(pre),
        post=_frozen(post),
        read=_frozen(arrays["read"]),
        inhibit=_frozen(arrays["inhibit"]),
        need=_frozen(np.maximum(pre, arrays["read"])),
        change=_frozen(post - pre),
        capacity=_frozen(capacity),
        initial=_frozen([p.tokens for p in net.places]),
        events=tuple(t.event for t in net.transitions),
        priority=_frozen(priority),
        immediate_order=ordered([i for i, t in enumerate(net.transitions) if t.event is None]),
        by_event=MappingProxyType({e: ordered(ix) for e, ix in by_event.items()}),
    )
