"""The explicit reachability graph of the plain P/T net (interleaving semantics).

Every transition is considered in every marking (events and priorities are ignored; that is
the *behaviour* graph's business); read arcs, inhibitor arcs and capacities are honoured
exactly as the engine does (:mod:`smartloc.net.engine`).

How it is fast:

- markings are packed into fixed-width rows of uint64 words, each place in a bit field as
  narrow as its bound allows (a 1-safe place takes one bit), so a stored state costs a few
  words, not a Python tuple;
- bounds come from P-invariants (structural bounds), then capacities, then Karp-Miller
  (which also proves the net bounded); a place with no known bound starts narrow and the
  exploration restarts with a wider field when a marking would not fit;
- successor generation and duplicate removal run in one compiled numba loop with an
  open-addressing hash table over the packed rows (:mod:`smartloc.net._reach_kernels`);
- the per-call set-up is small, so a graph of a few hundred states costs about 0.1-0.2 ms:
  the firing tables are built by one compiled pass over the arcs, the bounds by one over
  the P-invariant matrix, and the buffers start sized for
  :data:`DEFAULT_INITIAL_CAPACITY` states (fewer when the fields cannot tell more apart)
  and double as the graph grows.

Example:
    >>> from smartloc.net.model import Net
    >>> from smartloc.net.compiled import compile_net
    >>> net = Net.model_validate({
    ...     "format": 1,
    ...     "places": [{"id": "A", "tokens": 1}, {"id": "B"}],
    ...     "transitions": [{"id": "go", "in": ["A"], "out": ["B"]},
    ...                     {"id": "back", "in": ["B"], "out": ["A"]}],
    ... })
    >>> graph = explore(compile_net(net))
    >>> graph.n_states, graph.n_edges, graph.marking_dict(1)
    (2, 2, {'B': 1})
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from smartloc.errors import AnalysisLimitError, UnboundedNetError
from smartloc.net import _reach_kernels as kern
from smartloc.net.compiled import UNBOUNDED, CompiledNet

__all__ = [
    "DEFAULT_GROWTH_BITS",
    "DEFAULT_INITIAL_CAPACITY",
    "PackedLayout",
    "ProgressInfo",
    "ReachabilityGraph",
    "explore",
    "place_bounds",
]

#: Field width (bits) first given to a place with no known bound [G]; doubled on overflow.
DEFAULT_GROWTH_BITS: int = 4

#: States the exploration buffers are first sized for [G]; they double as the graph grows.
DEFAULT_INITIAL_CAPACITY: int = 1024

_MAX_FIELD_BITS = 63
_MAX_STATES = 2**31 - 1
_WORD_BITS = 64

IntArray = npt.NDArray[np.int64]
U64Array = npt.NDArray[np.uint64]


@dataclass(frozen=True)
class ProgressInfo:
    """A snapshot of a running exploration, given to the ``progress`` callback.

    Attributes:
        states: States discovered so far.
        edges: Edges generated so far.
        frontier: States discovered but not yet expanded.
        seconds: Wall-clock time since the exploration started (s).
        rate: States discovered per second so far (states/s).
    """

    states: int
    edges: int
    frontier: int
    seconds: float
    rate: float


@dataclass(frozen=True, eq=False)
class PackedLayout:
    """Where each place lives in a packed marking row.

    Attributes:
        bits: ``(P,)`` field width of each place (bits).
        word: ``(P,)`` index of the uint64 word holding the place.
        shift: ``(P,)`` bit offset of the field in its word.
        n_words: Words per packed row.
    """

    bits: IntArray
    word: IntArray
    shift: IntArray
    n_words: int

    @classmethod
    def from_bits(cls, bits: Sequence[int] | IntArray) -> PackedLayout:
        """Lay fields out in place order, starting a new word when one does not fit.

        Args:
            bits: Field width of each place (1 to 63 bits).

        Returns:
            The layout.
        """
        widths = np.array(bits, dtype=np.int64)
        word, shift, n_words = kern.layout_fields(widths)
        return cls(widths, word, shift, int(n_words))

    @property
    def field_max(self) -> IntArray:
        """``(P,)`` largest token count each field can hold."""
        out: IntArray = (np.int64(1) << self.bits) - 1
        return out

    def pack(self, marking: Sequence[int] | IntArray) -> U64Array:
        """Pack one marking into a row of ``n_words`` uint64 words.

        Args:
            marking: Tokens per place (each within its field).

        Returns:
            The packed row.
        """
        words = [0] * self.n_words
        for p, n in enumerate(marking):
            words[int(self.word[p])] |= int(n) << int(self.shift[p])
        return np.array(words, dtype=np.uint64)

    def unpack(self, packed: U64Array, dtype: npt.DTypeLike = np.int64) -> npt.NDArray[np.integer]:
        """Unpack ``(S, n_words)`` rows into ``(S, P)`` token counts.

        Args:
            packed: Packed rows.
            dtype: Integer dtype of the result.

        Returns:
            The markings.
        """
        out = np.empty((packed.shape[0], len(self.bits)), dtype=dtype)
        kern.unpack_rows(packed, self.word, self._ushift, self._umask, out)
        return out

    @cached_property
    def _ushift(self) -> U64Array:
        return self.shift.astype(np.uint64)

    @cached_property
    def _umask(self) -> U64Array:
        return self.field_max.astype(np.uint64)

    def token_stats(self, packed: U64Array) -> tuple[IntArray, int]:
        """Most tokens per place and most tokens in one marking over packed rows.

        Args:
            packed: ``(S, n_words)`` packed rows.

        Returns:
            ``((P,) maximum per place, maximum of the per-marking sums)``.
        """
        per_place, best = kern.token_stats(packed, self.word, self._ushift, self._umask)
        return np.asarray(per_place, dtype=np.int64), int(best)


@dataclass(frozen=True, eq=False)
class ReachabilityGraph:
    """An explicit reachability graph: markings as packed rows, edges as three arrays.

    State ``0`` is the initial marking; states are numbered in breadth-first discovery order
    and edges are sorted by source state, so the first edge into each state
    (``parent_edge``) gives a shortest firing sequence to it.

    Attributes:
        places: Place ids (the columns of :attr:`markings`).
        transitions: Transition ids (the values of :attr:`edge_transition` index them).
        packed: ``(S, W)`` uint64 packed markings (see :attr:`layout`).
        layout: Bit layout of the packed rows.
        edge_src: ``(E,)`` int32 source state of each edge.
        edge_dst: ``(E,)`` int32 target state.
        edge_transition: ``(E,)`` int32 transition fired.
        parent_edge: ``(S,)`` int64 edge through which each state was first reached (``-1``
            for the initial state).
        n_expanded: States whose successors were all generated (all of them when complete).
        complete: ``False`` when a budget stopped the exploration.
        stop_reason: ``"max_states"``, ``"time_budget"`` or ``None``.
        seconds: Wall-clock time of the exploration (s).
    """

    places: tuple[str, ...]
    transitions: tuple[str, ...]
    packed: U64Array
    layout: PackedLayout
    edge_src: npt.NDArray[np.int32]
    edge_dst: npt.NDArray[np.int32]
    edge_transition: npt.NDArray[np.int32]
    parent_edge: IntArray
    n_expanded: int
    complete: bool
    stop_reason: str | None
    seconds: float

    @property
    def n_states(self) -> int:
        """Number of states (markings)."""
        return int(self.packed.shape[0])

    @property
    def n_edges(self) -> int:
        """Number of edges (firings ``M -t-> M'``; MCC calls them TRANSITIONS)."""
        return int(self.edge_src.shape[0])

    @cached_property
    def markings(self) -> npt.NDArray[np.integer]:
        """``(S, P)`` token counts, row ``0`` the initial marking (unpacked on first use).

        The dtype is the narrowest signed integer that holds every field.
        """
        top = int(self.layout.bits.max()) if len(self.layout.bits) else 1
        dtype: type[np.signedinteger] = np.int64
        for candidate, width in ((np.int8, 7), (np.int16, 15), (np.int32, 31)):
            if top <= width:
                dtype = candidate
                break
        out = self.layout.unpack(self.packed, dtype)
        out.setflags(write=False)
        return out

    def marking(self, state: int) -> IntArray:
        """Token counts of one state as an int64 ``(P,)`` array."""
        out: IntArray = self.layout.unpack(self.packed[state : state + 1])[0]
        return out

    def marking_dict(self, state: int) -> dict[str, int]:
        """The marked places of one state as ``{place: tokens}``, in place order."""
        m = self.marking(state)
        return {p: int(n) for p, n in zip(self.places, m, strict=True) if n}

    def index_of(self, marking: Sequence[int] | IntArray) -> int | None:
        """The state number of a marking (in place order), or ``None`` if it is not a state.

        A linear scan of the packed rows (one comparison per state); for many lookups, index
        :attr:`markings` yourself.
        """
        m = np.asarray(marking, dtype=np.int64)
        if m.shape != (len(self.places),) or np.any(m < 0) or np.any(m > self.layout.field_max):
            return None
        row = self.layout.pack(m)
        hits = np.flatnonzero(np.all(self.packed == row[None, :], axis=1))
        return int(hits[0]) if len(hits) else None

    @cached_property
    def successors(self) -> tuple[IntArray, npt.NDArray[np.int32], npt.NDArray[np.int32]]:
        """CSR adjacency ``(indptr, dst, transition)``.

        State ``s`` has the edges ``indptr[s]:indptr[s + 1]`` of ``dst`` and ``transition``.
        """
        counts = np.bincount(self.edge_src, minlength=self.n_states)
        indptr = np.zeros(self.n_states + 1, dtype=np.int64)
        np.cumsum(counts, out=indptr[1:])
        return indptr, self.edge_dst, self.edge_transition

    @cached_property
    def out_degree(self) -> IntArray:
        """``(S,)`` number of edges leaving each state."""
        out: IntArray = np.bincount(self.edge_src, minlength=self.n_states).astype(np.int64)
        return out

    def path_to(self, state: int) -> tuple[int, ...]:
        """A shortest firing sequence from the initial marking to ``state`` (transition ids).

        Args:
            state: A state number.

        Returns:
            Transition indices in firing order (empty for the initial state).
        """
        path: list[int] = []
        s = state
        while s != 0:
            e = int(self.parent_edge[s])
            path.append(int(self.edge_transition[e]))
            s = int(self.edge_src[e])
        path.reverse()
        return tuple(path)

    def path_names(self, state: int) -> tuple[str, ...]:
        """Like :meth:`path_to`, with transition ids as strings."""
        return tuple(self.transitions[t] for t in self.path_to(state))

    @cached_property
    def _token_stats(self) -> tuple[IntArray, int]:
        return self.layout.token_stats(self.packed)

    @property
    def max_tokens_per_place(self) -> IntArray:
        """``(P,)`` most tokens each place holds in any stored marking."""
        return self._token_stats[0]

    @property
    def max_tokens_place(self) -> int:
        """Most tokens in one place over every stored marking."""
        per = self.max_tokens_per_place
        return int(per.max()) if len(per) else 0

    @property
    def max_tokens_marking(self) -> int:
        """Most tokens in one marking (sum over places) over every stored marking."""
        return self._token_stats[1]


def place_bounds(cnet: CompiledNet) -> IntArray:
    """Structural token bounds from P-invariants and capacities.

    The bound of place ``p`` is the smallest ``floor((y . M0) / y_p)`` over the P-invariants
    ``y`` covering ``p``, never more than its capacity, never less than its initial tokens
    (the same numbers as :func:`smartloc.net.invariants.structural_bounds`, computed in one
    compiled pass over the invariant matrix).

    Args:
        cnet: The compiled net.

    Returns:
        ``(P,)`` bounds, :data:`~smartloc.net.compiled.UNBOUNDED` where none is known.
    """
    from smartloc.net.invariants import p_invariant_matrix

    bounds: IntArray = np.maximum(cnet.capacity, cnet.initial)
    try:
        weights = p_invariant_matrix(cnet)
    except AnalysisLimitError:
        return bounds
    kern.invariant_bounds(weights, cnet.initial, bounds)
    return bounds


class _FiringTables(NamedTuple):
    """The per-transition tables of :func:`~smartloc.net._reach_kernels.bfs_chunk`.

    Built by :func:`~smartloc.net._reach_kernels.firing_tables`; the fields are the kernel's
    parameters in order (``ushift`` is its ``shift``), plus the packed initial marking.
    """

    ushift: npt.NDArray[Any]
    fmask: npt.NDArray[Any]
    req_mask: npt.NDArray[Any]
    zero_mask: npt.NDArray[Any]
    always: npt.NDArray[Any]
    trig_mask: npt.NDArray[Any]
    trig_ptr: npt.NDArray[Any]
    trig_tr: npt.NDArray[Any]
    need_ptr: npt.NDArray[Any]
    need_place: npt.NDArray[Any]
    need_val: npt.NDArray[Any]
    inh_ptr: npt.NDArray[Any]
    inh_place: npt.NDArray[Any]
    inh_val: npt.NDArray[Any]
    lim_ptr: npt.NDArray[Any]
    lim_place: npt.NDArray[Any]
    lim_val: npt.NDArray[Any]
    ovf_ptr: npt.NDArray[Any]
    ovf_place: npt.NDArray[Any]
    ovf_val: npt.NDArray[Any]
    delta: npt.NDArray[Any]
    initial_row: npt.NDArray[Any]


@dataclass
class _Buffers:
    keys: U64Array
    table: U64Array
    parent_edge: IntArray
    edge_src: npt.NDArray[np.int32]
    edge_dst: npt.NDArray[np.int32]
    edge_tr: npt.NDArray[np.int32]
    counters: IntArray

    @classmethod
    def start(cls, initial: U64Array, state_cap: int, edge_cap: int) -> _Buffers:
        """Buffers for ``state_cap`` states and ``edge_cap`` edges, holding the initial row.

        Only the hash table must start zeroed (0 is a free slot); the other arrays are
        written before they are read.
        """
        keys = np.empty((state_cap, initial.shape[0]), dtype=np.uint64)
        keys[0] = initial
        table = np.zeros((_pow2(4 * state_cap), initial.shape[0] + 1), dtype=np.uint64)
        kern.rebuild_table(keys, 1, table)
        parent = np.empty(state_cap, dtype=np.int64)
        parent[0] = -1
        return cls(
            keys,
            table,
            parent,
            np.empty(edge_cap, dtype=np.int32),
            np.empty(edge_cap, dtype=np.int32),
            np.empty(edge_cap, dtype=np.int32),
            np.array([1, 0, 0, -1], dtype=np.int64),
        )

    def grow(self, n_tr: int) -> None:
        """Make room for one more expansion (``n_tr`` states and edges at most).

        Arrays grow in place with ``ndarray.resize`` (``realloc``; large blocks are remapped,
        not copied); no view of them exists outside this object.
        """
        n_states, _, n_edges, _ = (int(x) for x in self.counters)
        if n_states + n_tr > self.keys.shape[0]:
            new_cap = max(2 * self.keys.shape[0], n_states + n_tr)
            self.keys.resize((new_cap, self.keys.shape[1]), refcheck=False)
            self.parent_edge.resize(new_cap, refcheck=False)
        if n_edges + n_tr > self.edge_src.shape[0]:
            new_cap = max(2 * self.edge_src.shape[0], n_edges + n_tr)
            for edge_array in (self.edge_src, self.edge_dst, self.edge_tr):
                edge_array.resize(new_cap, refcheck=False)
        if 2 * (n_states + n_tr) > self.table.shape[0]:
            width = self.keys.shape[1] + 1
            self.table = np.zeros((_pow2(4 * (n_states + n_tr)), width), dtype=np.uint64)
            kern.rebuild_table(self.keys, n_states, self.table)


def _pow2(n: int) -> int:
    return 1 << max(4, (n - 1).bit_length())


def explore(
    cnet: CompiledNet,
    *,
    max_states: int | None = None,
    time_budget: float | None = None,
    progress: Callable[[ProgressInfo], None] | None = None,
    bounds: Sequence[int] | IntArray | None = None,
    check_bounded: bool = True,
    initial_capacity: int = DEFAULT_INITIAL_CAPACITY,
) -> ReachabilityGraph:
    """Build the reachability graph of the plain P/T net by breadth-first search.

    Args:
        cnet: The compiled net.
        max_states: Stop after discovering this many states (``complete`` is then False).
        time_budget: Stop after about this many seconds (s), checked between chunks.
        progress: Called about four times a second with a :class:`ProgressInfo`.
        bounds: Known token bound per place (sizes the packed fields); computed from
            P-invariants, capacities and Karp-Miller when ``None``.
        check_bounded: When places have no structural bound, run Karp-Miller first and
            raise :class:`~smartloc.errors.UnboundedNetError` on an unbounded net.
        initial_capacity: States the buffers and the hash table are first sized for
            (count); they double whenever they fill, so this only trades a few regrowths
            on big graphs against zeroing memory a small graph never uses.

    Returns:
        The graph; ``complete`` tells whether every reachable marking was found.

    Raises:
        UnboundedNetError: Karp-Miller proved the net unbounded (names the places and a
            firing sequence pumping each).
        AnalysisLimitError: A place without a known bound outgrew 63 bits.
        ValueError: ``max_states`` or ``initial_capacity`` is less than 1.
    """
    start = time.perf_counter()
    if max_states is not None and max_states < 1:
        raise ValueError(f"max_states must be at least 1, got {max_states}")
    if initial_capacity < 1:
        raise ValueError(f"initial_capacity must be at least 1, got {initial_capacity}")
    if bounds is None:
        b = place_bounds(cnet)
        if check_bounded and np.any(b == UNBOUNDED):
            b = _bounds_from_coverability(cnet, b, time_budget)
    else:
        b = np.maximum(np.asarray(bounds, dtype=np.int64), cnet.initial)
    # A place without a known bound starts at DEFAULT_GROWTH_BITS, or wider when its initial
    # tokens need it.
    bits = kern.field_widths(b, cnet.initial, UNBOUNDED, DEFAULT_GROWTH_BITS)
    while True:
        layout = PackedLayout.from_bits(bits)
        result = _run(cnet, layout, max_states, time_budget, progress, start, initial_capacity)
        if isinstance(result, ReachabilityGraph):
            return result
        place = result
        if bits[place] >= _MAX_FIELD_BITS:
            raise AnalysisLimitError(
                f"place {cnet.places[place]!r} would hold 2^63 tokens or more",
                hint="the net is very likely unbounded; set --max-states or a capacity",
            )
        bits[place] = min(_MAX_FIELD_BITS, 2 * bits[place])


def _bounds_from_coverability(
    cnet: CompiledNet, bounds: IntArray, time_budget: float | None
) -> IntArray:
    from smartloc.net.coverability import karp_miller

    km = karp_miller(cnet, time_budget=time_budget)
    if km.unbounded_places:
        raise UnboundedNetError(
            [(w.place, w.prefix_names, w.pump_names, w.exact) for w in km.witnesses()],
            net=cnet.net.name,
        )
    if not km.complete:
        return bounds
    out: IntArray = np.minimum(bounds, km.max_tokens_per_place)
    return out


def _run(
    cnet: CompiledNet,
    layout: PackedLayout,
    max_states: int | None,
    time_budget: float | None,
    progress: Callable[[ProgressInfo], None] | None,
    start: float,
    initial_capacity: int,
) -> ReachabilityGraph | int:
    """One exploration with a fixed layout; returns the overflowing place on overflow."""
    n_tr = cnet.n_transitions
    tables = kern.firing_tables(
        cnet.need,
        cnet.inhibit,
        cnet.capacity,
        cnet.change,
        cnet.initial,
        layout.word,
        layout.shift,
        layout.bits,
        layout.n_words,
        UNBOUNDED,
    )
    ft = _FiringTables(*tables)
    # Edge arrays hold state numbers as int32: never more states than that.
    cap_states = min(max_states or _MAX_STATES, _MAX_STATES)
    # No net has more states than its fields can tell apart: 2 ** (total bits).
    total_bits = int(layout.bits.sum())
    distinct = 1 << total_bits if total_bits < _WORD_BITS - 2 else _MAX_STATES
    first_cap = min(cap_states, distinct, initial_capacity) + n_tr
    buf = _Buffers.start(ft.initial_row, first_cap, first_cap * max(1, min(n_tr, 4)))
    chunk = 1024
    last_report = start
    stop_reason: str | None = None
    while True:
        t0 = time.perf_counter()
        status = kern.bfs_chunk(
            buf.keys,
            buf.table,
            buf.parent_edge,
            buf.edge_src,
            buf.edge_dst,
            buf.edge_tr,
            buf.counters,
            layout.word,
            ft.ushift,
            ft.fmask,
            ft.req_mask,
            ft.zero_mask,
            ft.always,
            ft.trig_mask,
            ft.trig_ptr,
            ft.trig_tr,
            ft.need_ptr,
            ft.need_place,
            ft.need_val,
            ft.inh_ptr,
            ft.inh_place,
            ft.inh_val,
            ft.lim_ptr,
            ft.lim_place,
            ft.lim_val,
            ft.ovf_ptr,
            ft.ovf_place,
            ft.ovf_val,
            ft.delta,
            cap_states,
            int(buf.counters[1]) + chunk,
        )
        now = time.perf_counter()
        if status == kern.STATUS_DONE:
            break
        if status == kern.STATUS_OVERFLOW:
            return int(buf.counters[3])
        if status == kern.STATUS_MAX_STATES:
            stop_reason = "max_states"
            break
        if status == kern.STATUS_BUFFER_FULL:
            buf.grow(n_tr)
        elif now - t0 < 0.05:
            chunk = min(chunk * 2, 1 << 24)
        elif now - t0 > 0.2:
            chunk = max(64, chunk // 2)
        if time_budget is not None and now - start > time_budget:
            stop_reason = "time_budget"
            break
        if progress is not None and now - last_report > 0.25:
            last_report = now
            progress(_info(buf.counters, now - start))
    n_states, head, n_edges, _ = (int(x) for x in buf.counters)
    seconds = time.perf_counter() - start
    if progress is not None:
        progress(_info(buf.counters, seconds))
    # Shrink the buffers in place to their used length (no copy), then freeze them.
    buf.table = np.zeros((0, 0), dtype=np.uint64)
    buf.keys.resize((n_states, buf.keys.shape[1]), refcheck=False)
    buf.parent_edge.resize(n_states, refcheck=False)
    arrays = [buf.edge_src, buf.edge_dst, buf.edge_tr]
    for edge_array in arrays:
        edge_array.resize(n_edges, refcheck=False)
        edge_array.setflags(write=False)
    packed, parent = buf.keys, buf.parent_edge
    packed.setflags(write=False)
    parent.setflags(write=False)
    complete = stop_reason is None
    return ReachabilityGraph(
        places=cnet.places,
        transitions=cnet.transitions,
        packed=packed,
        layout=layout,
        edge_src=arrays[0],
        edge_dst=arrays[1],
        edge_transition=arrays[2],
        parent_edge=parent,
        n_expanded=n_states if complete else head,
        complete=complete,
        stop_reason=stop_reason,
        seconds=seconds,
    )


def _info(counters: IntArray, seconds: float) -> ProgressInfo:
    n_states, head, n_edges, _ = (int(x) for x in counters)
    return ProgressInfo(
        states=n_states,
        edges=n_edges,
        frontier=n_states - head,
        seconds=seconds,
        rate=n_states / seconds if seconds > 0 else 0.0,
    )
