"""The behaviour graph: what the robot can actually go through.

States are the **stable** markings (no immediate transition enabled). From each one, every
*cycle* of the edge alphabet gives edges: a cycle is a sequence of events dispatched in order,
each dispatch followed by the closure of immediate transitions, exactly as
:func:`smartloc.net.engine.run_cycle` does at run time. The runtime breaks ties by file
order; the graph explores **every** tie choice (equal-priority immediate transitions enabled
together, and the order of equal-priority transitions of one event), so the runtime's choice is
always one of the edges. An edge whose cycle fires nothing is a self-loop: the robot went
through a cycle and nothing changed.

The edge alphabet (:class:`BehaviourOptions`): by default each event of the net alone, one
cycle per event. Nets whose monitors raise several events per cycle declare the combinations,
e.g. ``cycles_from_patterns(["LocSucc|NotLocSucc, Obstacles|NotObstacles"])`` gives the four
cycles ``(LocSucc, Obstacles)``, ``(LocSucc, NotObstacles)``, ... each dispatched in that order.
The edge label is the *set* of the cycle's events, so ``AX[LocSucc] f`` quantifies over every
cycle in which LocSucc was raised.

The initial states are the stable markings the start-up closure of the initial marking can
reach (several when ties matter). A closure that never ends — a cycle of immediate transitions
— is recorded as a :class:`Livelock` with the stable marking and cycle it starts from and the
repeating transitions; the edge is left out.

Example:
    >>> from smartloc.net.model import Net
    >>> from smartloc.net.compiled import compile_net
    >>> net = Net.model_validate({
    ...     "format": 1,
    ...     "places": [{"id": "A", "tokens": 1}, {"id": "B"}, {"id": "C"}],
    ...     "transitions": [
    ...         {"id": "go", "event": "Go", "in": ["A"], "out": ["B"]},
    ...         {"id": "auto", "in": ["B"], "out": ["C"]},
    ...     ],
    ... })
    >>> g = build_behaviour_graph(compile_net(net))
    >>> [g.marking_dict(s) for s in range(g.n_states)], g.edge_fired
    ([{'A': 1}, {'C': 1}], (('go', 'auto'), ()))
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import UnknownNameError
from smartloc.net.compiled import CompiledNet
from smartloc.net.ctl.checker import BoolArray, StateSpace
from smartloc.net.engine import (
    DEFAULT_CLOSURE_BOUND,
    Marking,
    check_events,
    fire,
    initial_marking,
    is_enabled,
    marking_to_dict,
)

__all__ = [
    "BehaviourGraph",
    "BehaviourOptions",
    "Livelock",
    "build_behaviour_graph",
    "cycles_from_patterns",
]

IntArray = npt.NDArray[np.int64]


class BehaviourOptions(BaseModel):
    """How the behaviour graph is built.

    Attributes:
        cycles: The edge alphabet: each entry is one cycle's events in dispatch order.
            ``None`` means every event of the net alone.
        closure_bound: Firings allowed along one closure before it is a livelock [G].
        max_states: Stop after this many stable markings (the graph is then incomplete) [G].
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    cycles: tuple[tuple[str, ...], ...] | None = Field(
        None,
        description="Cycles (event sequences, dispatch order) forming the edge alphabet;"
        " omit for each event alone.",
    )
    closure_bound: int = Field(
        DEFAULT_CLOSURE_BOUND, ge=1, description="Firings per closure before a livelock (count)."
    )
    max_states: int = Field(100_000, ge=1, description="Stable markings to explore (count).")


def cycles_from_patterns(patterns: Sequence[str]) -> tuple[tuple[str, ...], ...]:
    """Expand cycle patterns into cycles.

    A pattern lists a cycle's events in dispatch order, comma-separated; ``|`` separates
    alternatives for one position. ``"LocSucc|NotLocSucc, Obstacles|NotObstacles"`` gives four
    cycles; ``"LocSucc"`` gives one.

    Args:
        patterns: The patterns.

    Returns:
        The cycles, duplicates removed, in pattern order.

    Raises:
        UnknownNameError: A pattern or one of its positions is empty.
    """
    out: dict[tuple[str, ...], None] = {}
    for pattern in patterns:
        positions = [pos.strip() for pos in pattern.split(",")]
        choices = [[e.strip() for e in pos.split("|")] for pos in positions]
        if not pattern.strip() or any(not e for c in choices for e in c):
            raise UnknownNameError(
                f"cycle pattern {pattern!r} has an empty event; write events separated by ','"
                " with alternatives separated by '|', e.g. 'LocSucc|NotLocSucc,Obstacles'"
            )
        for combo in itertools.product(*choices):
            out.setdefault(tuple(combo), None)
    return tuple(out)


@dataclass(frozen=True)
class Livelock:
    """A closure that does not terminate.

    Attributes:
        state: The stable marking it starts from (``-1``: the start-up closure).
        events: The cycle being dispatched (empty for start-up).
        prefix: Transitions fired in that cycle before the repetition starts.
        cycle: The immediate transitions that keep firing, in order.
    """

    state: int
    events: tuple[str, ...]
    prefix: tuple[str, ...]
    cycle: tuple[str, ...]


class _LivelockFoundError(Exception):
    def __init__(self, prefix: tuple[str, ...], cycle: tuple[str, ...]) -> None:
        super().__init__("livelock")
        self.prefix = prefix
        self.cycle = cycle


@dataclass(frozen=True, eq=False)
class BehaviourGraph:
    """The behaviour graph of a net (see the module docstring).

    Attributes:
        cnet: The compiled net.
        states: The stable markings, in breadth-first discovery order.
        initial: The initial states (stable markings of the start-up closure).
        initial_fired: Per initial state, the transitions the start-up closure fired.
        cycles: The edge alphabet.
        edge_src: ``(E,)`` source state.
        edge_dst: ``(E,)`` target state.
        edge_cycle: ``(E,)`` index into :attr:`cycles`.
        edge_fired: Per edge, the transitions fired (dispatch and closure, in order).
        livelocks: Closures that never end (their edges are left out).
        complete: False when ``max_states`` stopped the exploration.
    """

    cnet: CompiledNet
    states: tuple[Marking, ...]
    initial: tuple[int, ...]
    initial_fired: tuple[tuple[str, ...], ...]
    cycles: tuple[tuple[str, ...], ...]
    edge_src: IntArray
    edge_dst: IntArray
    edge_cycle: IntArray
    edge_fired: tuple[tuple[str, ...], ...]
    livelocks: tuple[Livelock, ...]
    complete: bool

    @property
    def n_states(self) -> int:
        """Number of stable markings."""
        return len(self.states)

    @property
    def n_edges(self) -> int:
        """Number of edges."""
        return len(self.edge_fired)

    @cached_property
    def markings(self) -> IntArray:
        """``(S, P)`` token counts of the states."""
        arr = np.array(self.states, dtype=np.int64).reshape(len(self.states), self.cnet.n_places)
        arr.setflags(write=False)
        return arr

    def marking_dict(self, state: int) -> dict[str, int]:
        """The marked places of a state as ``{place: tokens}``."""
        return marking_to_dict(self.cnet, self.states[state])

    def state_space(self) -> StateSpace:
        """This graph as a :class:`~smartloc.net.ctl.checker.StateSpace` for the CTL checker.

        Edge labels are the cycles' event sets; ``enabled(t)`` uses the engine.
        """
        cnet = self.cnet
        states = self.states

        def enabled(t: str) -> BoolArray:
            return np.array([is_enabled(cnet, m, t) for m in states], dtype=bool)

        return StateSpace(
            kind="behaviour",
            places=cnet.places,
            markings=self.markings,
            initial=np.array(self.initial, dtype=np.int64),
            edge_src=self.edge_src,
            edge_dst=self.edge_dst,
            edge_action=self.edge_cycle,
            actions=tuple("+".join(c) for c in self.cycles),
            action_labels=tuple(frozenset(c) for c in self.cycles),
            edge_fired=self.edge_fired,
            transitions=cnet.transitions,
            events=tuple(dict.fromkeys([*cnet.net.events, *(e for c in self.cycles for e in c)])),
            enabled=enabled,
            complete=self.complete,
        )


class _Explorer:
    """All-tie-choices dispatch and closure on top of the engine's ``is_enabled``/``fire``."""

    def __init__(self, cnet: CompiledNet, bound: int) -> None:
        self.cnet = cnet
        self.bound = bound
        self.immediate = [i for i, e in enumerate(cnet.events) if e is None]
        self.names = cnet.transitions
        self._closure_memo: dict[Marking, dict[Marking, tuple[str, ...]]] = {}

    def enabled_immediate(self, m: Marking) -> list[int]:
        return [t for t in self.immediate if is_enabled(self.cnet, m, t)]

    def top_choices(self, m: Marking) -> list[int]:
        """The enabled immediate transitions of highest priority (the tie set), file order."""
        en = self.enabled_immediate(m)
        if not en:
            return []
        top = max(int(self.cnet.priority[t]) for t in en)
        return [t for t in en if int(self.cnet.priority[t]) == top]

    def closure(self, m: Marking) -> dict[Marking, tuple[str, ...]]:
        """Every stable marking the closure from ``m`` can reach, each with one firing sequence.

        Raises:
            _LivelockFoundError: Some tie choice leads to a closure that never ends.
        """
        memo = self._closure_memo
        if m in memo:
            return memo[m]
        first = self.top_choices(m)
        if not first:
            memo[m] = {m: ()}
            return memo[m]
        # Iterative depth-first search over tie choices (closures may be long: no recursion).
        # A frame is [marking, its tie choices, next choice index, stable results so far];
        # trail holds the transitions fired along the current path, on_path where each
        # marking of the path starts in it. A marking repeating on the path is a livelock.
        names = self.names
        stack: list[tuple[Marking, list[int], list[int], dict[Marking, tuple[str, ...]]]] = [
            (m, first, [0], {})
        ]
        on_path: dict[Marking, int] = {m: 0}
        trail: list[str] = []
        while stack:
            cur, choices, nxt_i, out = stack[-1]
            if nxt_i[0] == len(choices):
                stack.pop()
                del on_path[cur]
                memo[cur] = out
                if stack:
                    t_name = trail.pop()
                    parent = stack[-1][3]
                    for stable, seq in out.items():
                        parent.setdefault(stable, (t_name, *seq))
                continue
            t = choices[nxt_i[0]]
            nxt_i[0] += 1
            child = fire(self.cnet, cur, t)
            known = memo.get(child)
            if known is None:
                child_choices = self.top_choices(child)
                if not child_choices:
                    known = memo[child] = {child: ()}
            if known is not None:
                for stable, seq in known.items():
                    out.setdefault(stable, (names[t], *seq))
                continue
            if child in on_path:
                begin = on_path[child]
                raise _LivelockFoundError(tuple(trail[:begin]), (*trail[begin:], names[t]))
            trail.append(names[t])
            if len(trail) >= self.bound:
                raise _LivelockFoundError(tuple(trail[: -min(len(trail), 20)]), _period(trail))
            on_path[child] = len(trail)
            stack.append((child, child_choices, [0], {}))
        return memo[m]

    def dispatch(self, m: Marking, event: str) -> dict[Marking, tuple[str, ...]]:
        """Every marking one dispatch of ``event`` can give, over the orders of its ties."""
        ts = list(self.cnet.by_event.get(event, ()))
        groups = [
            list(g) for _, g in itertools.groupby(ts, key=lambda t: int(self.cnet.priority[t]))
        ]
        results: dict[Marking, tuple[str, ...]] = {}
        seen: set[tuple[Marking, int, frozenset[int]]] = set()

        # Depth-first (explicit stack, runtime order first) over the orders of each tie group.
        Frame = tuple[Marking, int, frozenset[int], tuple[str, ...]]
        stack: list[Frame] = [(m, 0, frozenset(groups[0]) if groups else frozenset(), ())]
        while stack:
            cur, gi, left, fired = stack.pop()
            while gi < len(groups) and not left:
                gi += 1
                left = frozenset(groups[gi]) if gi < len(groups) else frozenset()
            if gi >= len(groups):
                results.setdefault(cur, fired)
                continue
            key = (cur, gi, left)
            if key in seen:
                continue
            seen.add(key)
            children: list[Frame] = []
            for t in sorted(left):
                rest = left - {t}
                if is_enabled(self.cnet, cur, t):
                    children.append((fire(self.cnet, cur, t), gi, rest, (*fired, self.names[t])))
                else:
                    children.append((cur, gi, rest, fired))
            stack.extend(reversed(children))
        return results

    def cycle(self, m: Marking, events: tuple[str, ...]) -> dict[Marking, tuple[str, ...]]:
        """Every stable marking one cycle can give (dispatch + closure per event)."""
        current: dict[Marking, tuple[str, ...]] = {m: ()}
        for event in events:
            nxt: dict[Marking, tuple[str, ...]] = {}
            for cur, fired in current.items():
                for after, seq in self.dispatch(cur, event).items():
                    try:
                        closed = self.closure(after)
                    except _LivelockFoundError as found:
                        prefix = (*fired, *seq, *found.prefix)
                        raise _LivelockFoundError(prefix, found.cycle) from None
                    for stable, seq2 in closed.items():
                        nxt.setdefault(stable, (*fired, *seq, *seq2))
            current = nxt
        return current


def _period(trail: list[str]) -> tuple[str, ...]:
    n = len(trail)
    for k in range(1, n // 2 + 1):
        if trail[n - k :] == trail[n - 2 * k : n - k]:
            return tuple(trail[n - k :])
    return tuple(trail[-min(n, 20) :])


def build_behaviour_graph(
    cnet: CompiledNet, options: BehaviourOptions | None = None
) -> BehaviourGraph:
    """Build the behaviour graph of a net by breadth-first search over stable markings.

    Args:
        cnet: The compiled net.
        options: The edge alphabet and limits (defaults: each event alone).

    Returns:
        The graph; ``livelocks`` lists closures that never end, ``complete`` says whether
        every stable marking was found.

    Raises:
        UnknownNameError: A cycle names an event no transition of the net carries.
    """
    opts = options or BehaviourOptions()
    cycles = opts.cycles if opts.cycles is not None else tuple((e,) for e in cnet.net.events)
    check_events(cnet, [e for c in cycles for e in c])
    explorer = _Explorer(cnet, opts.closure_bound)
    livelocks: list[Livelock] = []
    index: dict[Marking, int] = {}
    states: list[Marking] = []
    initial: list[int] = []
    initial_fired: list[tuple[str, ...]] = []
    queue: deque[int] = deque()
    complete = True

    def add(m: Marking) -> int | None:
        nonlocal complete
        if m in index:
            return index[m]
        if len(states) >= opts.max_states:
            complete = False
            return None
        index[m] = len(states)
        states.append(m)
        queue.append(index[m])
        return index[m]

    try:
        for stable, seq in explorer.closure(initial_marking(cnet)).items():
            s = add(stable)
            if s is not None and s not in initial:
                initial.append(s)
                initial_fired.append(seq)
    except _LivelockFoundError as found:
        livelocks.append(Livelock(-1, (), found.prefix, found.cycle))

    src: list[int] = []
    dst: list[int] = []
    cyc: list[int] = []
    fired: list[tuple[str, ...]] = []
    while queue:
        s = queue.popleft()
        for ci, events in enumerate(cycles):
            try:
                outcomes = explorer.cycle(states[s], events)
            except _LivelockFoundError as found:
                livelocks.append(Livelock(s, events, found.prefix, found.cycle))
                continue
            for stable, seq in outcomes.items():
                d = add(stable)
                if d is None:
                    continue
                src.append(s)
                dst.append(d)
                cyc.append(ci)
                fired.append(seq)
    return BehaviourGraph(
        cnet=cnet,
        states=tuple(states),
        initial=tuple(initial),
        initial_fired=tuple(initial_fired),
        cycles=cycles,
        edge_src=_ints(src),
        edge_dst=_ints(dst),
        edge_cycle=_ints(cyc),
        edge_fired=tuple(fired),
        livelocks=tuple(livelocks),
        complete=complete,
    )


def _ints(values: list[int]) -> IntArray:
    arr = np.array(values, dtype=np.int64)
    arr.setflags(write=False)
    return arr
