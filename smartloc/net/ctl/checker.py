"""An explicit-state CTL model checker with shortest counterexamples and witnesses.

It works on any finite labelled transition system given as a :class:`StateSpace`: a marking
per state, edges as arrays, a label set per edge. The reachability graph of the plain net, the
behaviour graph over stable markings and hand-made Kripke structures (in tests) all become one.

Semantics on finite graphs with deadlocks (states without outgoing edges): paths are
*maximal* — infinite, or finite and ending in a deadlock state. Hence at a deadlock ``EX f``
is false and ``AX f`` is vacuously true; ``EG f`` holds at a deadlock satisfying ``f`` (the
path that stops there); ``AF f`` at a deadlock holds only if ``f`` does. Every duality holds:
``AX f == !EX !f``, ``AG f == !EF !f``, ``AF f == !EG !f``,
``A[f U g] == !(E[!g U (!f & !g)] | EG !g)``.

Algorithms (all linear in states + edges, each round vectorised over a whole frontier):

- ``EX``/``AX``: one pass over the edges;
- ``E[f U g]`` (and ``EF``): backward breadth-first search from the ``g`` states through ``f``
  states; ``AG f`` is the complement of the backward search from the ``!f`` states;
- ``A[f U g]`` (and ``AF``): least fixpoint by counting, per state, the successors not yet
  known to satisfy it;
- ``EG f``: greatest fixpoint by counting, per ``f`` state, its successors still in the set.

Counterexamples and witnesses (:meth:`Checker.explain`) are shortest paths found by forward
breadth-first search for ``EF``/``AG``/``EU``/``AU`` and ``EX``/``AX``; for ``EG`` (and the
``EG`` half of a failed ``AF``/``AU``) a lasso: the shortest stem to a state on a cycle of
the set (or a deadlock), then the shortest cycle back to it.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from smartloc.errors import UnknownNameError
from smartloc.net.ctl.ast import (
    BinBool,
    BoolConst,
    Compare,
    Deadlock,
    Enabled,
    Expr,
    Fireable,
    Formula,
    Initial,
    Next,
    Not,
    Num,
    PlaceRef,
    Shortcut,
    TokensAtMost,
    Unary,
    Until,
    to_text,
)
from smartloc.net.ctl.shortcuts import expand_shortcut

__all__ = ["BoolArray", "Checker", "Explanation", "Path", "StateSpace"]

BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True, eq=False)
class StateSpace:
    """A finite labelled transition system to model check.

    Attributes:
        kind: ``"plain"``, ``"behaviour"`` or ``"kripke"`` (shown in messages).
        places: Place ids, the columns of :attr:`markings`.
        markings: ``(S, P)`` token counts of each state.
        initial: The initial states.
        edge_src: ``(E,)`` source state of each edge.
        edge_dst: ``(E,)`` target state of each edge.
        edge_action: ``(E,)`` index into :attr:`actions` of each edge's label.
        actions: Display name of each edge label (a transition id on the plain graph, the
            events of a cycle joined by ``+`` on the behaviour graph).
        action_labels: The names each label answers to in ``EX[...]``/``AX[...]``.
        edge_fired: Transitions fired along each edge, or ``None`` when every edge fires just
            the transition its action names (the plain graph).
        transitions: Transition ids ``enabled(t)`` and ``fireable(t)`` may name.
        events: Names ``EX[...]``/``AX[...]`` may use.
        enabled: ``enabled(t)`` evaluator: transition id -> ``(S,)`` booleans; ``None`` when
            ``enabled(t)`` equals ``fireable(t)`` (the plain graph).
        complete: False when the state space was truncated (verdicts are then unsure).
    """

    kind: str
    places: tuple[str, ...]
    markings: npt.NDArray[np.integer]
    initial: IntArray
    edge_src: IntArray
    edge_dst: IntArray
    edge_action: IntArray
    actions: tuple[str, ...]
    action_labels: tuple[frozenset[str], ...]
    edge_fired: tuple[tuple[str, ...], ...] | None = None
    transitions: tuple[str, ...] = ()
    events: tuple[str, ...] = ()
    enabled: Callable[[str], BoolArray] | None = field(default=None, repr=False)
    complete: bool = True

    @property
    def n_states(self) -> int:
        """Number of states."""
        return int(self.markings.shape[0])

    @property
    def n_edges(self) -> int:
        """Number of edges."""
        return int(self.edge_src.shape[0])


@dataclass(frozen=True)
class Path:
    """A path through a state space.

    Attributes:
        states: Visited states; ``states[0]`` is where the path starts.
        edges: ``edges[i]`` leads from ``states[i]`` to ``states[i + 1]``.
        loop_start: For a lasso, the index in ``states`` the last state equals (the path loops
            back there forever); ``None`` for a finite path.
    """

    states: tuple[int, ...]
    edges: tuple[int, ...] = ()
    loop_start: int | None = None

    def then(self, other: Path) -> Path:
        """This path followed by ``other`` (which starts where this one ends)."""
        if self.loop_start is not None or not other.states:
            return self
        assert other.states[0] == self.states[-1]
        loop = None if other.loop_start is None else other.loop_start + len(self.states) - 1
        return Path(self.states + other.states[1:], self.edges + other.edges, loop)


@dataclass(frozen=True)
class Explanation:
    """Why a formula holds or fails, as a path from an initial state.

    Attributes:
        holds: The verdict: the formula holds in every initial state.
        path: A counterexample when it fails, a witness when an existential formula holds
            (a single state when no single path can show it, e.g. ``AG f`` holding).
        notes: Plain-words remarks on how to read the path.
    """

    holds: bool
    path: Path
    notes: tuple[str, ...]


def _gather(indptr: IntArray, nodes: IntArray) -> IntArray:
    """Positions ``indptr[n]:indptr[n + 1]`` for every ``n`` in ``nodes``, concatenated."""
    starts = indptr[nodes]
    counts = indptr[nodes + 1] - starts
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    offsets = np.repeat(starts - np.concatenate(([0], np.cumsum(counts)[:-1])), counts)
    return offsets + np.arange(total, dtype=np.int64)


class Checker:
    """Evaluates formulas on one state space, caching each sub-formula's satisfaction set.

    Example:
        >>> import numpy as np
        >>> space = StateSpace(
        ...     kind="kripke", places=("p",), markings=np.array([[0], [1]]),
        ...     initial=np.array([0]), edge_src=np.array([0, 1]), edge_dst=np.array([1, 1]),
        ...     edge_action=np.array([0, 0]), actions=("a",),
        ...     action_labels=(frozenset({"a"}),))
        >>> from smartloc.net.ctl.grammar import parse_formula
        >>> Checker(space).holds(parse_formula("AX p & EF AG p"))
        True
    """

    def __init__(self, space: StateSpace) -> None:
        self.space = space
        n = space.n_states
        self.n = n
        src = np.asarray(space.edge_src, dtype=np.int64)
        dst = np.asarray(space.edge_dst, dtype=np.int64)
        self._src, self._dst = src, dst
        # Edge order by source (the reachability graph already stores edges that way).
        if src.size < 2 or bool(np.all(src[1:] >= src[:-1])):
            self._fwd = np.arange(src.size, dtype=np.int64)
        else:
            self._fwd = np.argsort(src, kind="stable")
        self._fwd_ptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(src, minlength=n), out=self._fwd_ptr[1:])
        self._rev = np.argsort(dst, kind="stable")
        self._rev_ptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(dst, minlength=n), out=self._rev_ptr[1:])
        self.out_degree: IntArray = np.diff(self._fwd_ptr)
        self.has_succ: BoolArray = self.out_degree > 0
        self._cache: dict[Formula, BoolArray] = {}
        self._place_col = {p: i for i, p in enumerate(space.places)}

    # ------------------------------------------------------------------ public
    def sat(self, f: Formula) -> BoolArray:
        """The ``(S,)`` boolean satisfaction set of ``f`` (read-only, cached)."""
        hit = self._cache.get(f)
        if hit is None:
            hit = self._eval(f)
            hit.setflags(write=False)
            self._cache[f] = hit
        return hit

    def holds(self, f: Formula) -> bool:
        """Whether ``f`` holds in every initial state."""
        init = np.asarray(self.space.initial, dtype=np.int64)
        return bool(np.all(self.sat(f)[init]))

    def explain(self, f: Formula) -> Explanation:
        """The verdict of ``f`` with a counterexample (fails) or witness (holds).

        The path starts in an initial state where ``f`` fails (the one giving the shortest
        counterexample) or, when it holds, in the first initial state; see the module
        docstring for the kinds of paths.
        """
        holds = self.holds(f)
        init = [int(s) for s in self.space.initial]
        if not init:
            return Explanation(holds, Path(()), ("the graph has no initial state",))
        sat = self.sat(f)
        # A witness starts in the first initial state; a counterexample in whichever failing
        # initial state gives the shortest one (the first 16 are tried).
        starts = [init[0]] if holds else [s for s in init if not sat[s]][:16]
        best: tuple[Path, list[str]] | None = None
        for start in starts:
            notes: list[str] = []
            path = self._witness(start, f, holds, notes)
            if best is None or len(path.states) < len(best[0].states):
                best = (path, notes)
        assert best is not None
        return Explanation(holds, best[0], tuple(dict.fromkeys(best[1])))

    def shortest_path_to(self, target: BoolArray) -> Path | None:
        """A shortest path from an initial state to a ``target`` state, or ``None``."""
        every = np.ones(self.n, dtype=bool)
        best: Path | None = None
        for s in self.space.initial:
            p = self._shortest(int(s), every, target)
            if p is not None and (best is None or len(p.states) < len(best.states)):
                best = p
        return best

    # ------------------------------------------------------------------ evaluation
    def _all_transitions(self) -> tuple[str, ...]:
        sp = self.space
        if sp.transitions:
            return sp.transitions
        return sp.actions if sp.edge_fired is None else ()

    def _edge_mask(self, events: Sequence[str]) -> BoolArray | None:
        if not events:
            return None
        for e in events:
            if self.space.events and e not in self.space.events:
                raise _unknown("event", e, self.space.events)
        want = set(events)
        ok = np.array([want <= labels for labels in self.space.action_labels], dtype=bool)
        if ok.size == 0:
            return np.zeros(self.space.n_edges, dtype=bool)
        mask: BoolArray = ok[self.space.edge_action]
        return mask

    def _fires_mask(self, t: str) -> BoolArray:
        sp = self.space
        if sp.transitions and t not in sp.transitions:
            raise _unknown("transition", t, sp.transitions)
        if sp.edge_fired is None:
            idx = [i for i, a in enumerate(sp.actions) if a == t]
            return np.isin(sp.edge_action, idx)
        return np.array([t in fired for fired in sp.edge_fired], dtype=bool)

    def _busy_mask(self) -> BoolArray:
        sp = self.space
        if sp.edge_fired is None:
            return np.ones(sp.n_edges, dtype=bool)
        return np.array([bool(fired) for fired in sp.edge_fired], dtype=bool)

    def _expr(self, e: Expr) -> IntArray:
        if isinstance(e, Num):
            return np.full(self.n, e.value, dtype=np.int64)
        if isinstance(e, PlaceRef):
            col = self._place_col.get(e.name)
            if col is None:
                raise _unknown("place", e.name, self.space.places)
            return np.asarray(self.space.markings[:, col], dtype=np.int64)
        left, right = self._expr(e.left), self._expr(e.right)
        if e.op == "+":
            return left + right
        if e.op == "-":
            return left - right
        return left * right

    def _eval(self, f: Formula) -> BoolArray:
        sp = self.space
        if isinstance(f, BoolConst):
            return np.full(self.n, f.value, dtype=bool)
        if isinstance(f, Compare):
            left, right = self._expr(f.left), self._expr(f.right)
            ops: dict[str, Callable[[IntArray, IntArray], BoolArray]] = {
                "==": np.equal,
                "!=": np.not_equal,
                "<=": np.less_equal,
                ">=": np.greater_equal,
                "<": np.less,
                ">": np.greater,
            }
            return np.asarray(ops[f.op](left, right), dtype=bool)
        if isinstance(f, TokensAtMost):
            if sp.markings.shape[1] == 0:
                return np.ones(self.n, dtype=bool)
            return np.asarray(np.max(sp.markings, axis=1) <= f.bound, dtype=bool)
        if isinstance(f, Initial):
            out = np.zeros(self.n, dtype=bool)
            out[np.asarray(sp.initial, dtype=np.int64)] = True
            return out
        if isinstance(f, Deadlock):
            return ~self._exists_edge(self._busy_mask(), np.ones(self.n, dtype=bool))
        if isinstance(f, Fireable):
            return self._exists_edge(self._fires_mask(f.transition), np.ones(self.n, dtype=bool))
        if isinstance(f, Enabled):
            if sp.enabled is None:
                return self.sat(Fireable(f.transition))
            return np.asarray(sp.enabled(f.transition), dtype=bool).copy()
        if isinstance(f, Not):
            return ~self.sat(f.arg)
        if isinstance(f, BinBool):
            a, b = self.sat(f.left), self.sat(f.right)
            if f.op == "&":
                return a & b
            if f.op == "|":
                return a | b
            if f.op == "->":
                return ~a | b
            return np.asarray(a == b, dtype=bool)
        if isinstance(f, Next):
            mask = self._edge_mask(f.events)
            arg = self.sat(f.arg)
            if f.quantifier == "E":
                return self._exists_edge(mask, arg)
            return ~self._exists_edge(mask, ~arg)
        if isinstance(f, Unary):
            arg = self.sat(f.arg)
            if f.op == "EF":
                return self._eu(np.ones(self.n, dtype=bool), arg)
            if f.op == "AG":
                return ~self._eu(np.ones(self.n, dtype=bool), ~arg)
            if f.op == "AF":
                return self._au(np.ones(self.n, dtype=bool), arg)
            return self._eg(arg)
        if isinstance(f, Until):
            a, b = self.sat(f.left), self.sat(f.right)
            return self._eu(a, b) if f.quantifier == "E" else self._au(a, b)
        if isinstance(f, Shortcut):
            if f.name == "live" and f.arg is None:
                out = np.ones(self.n, dtype=bool)
                for t in self._all_transitions():
                    out &= self.sat(Shortcut("live", t))
                return out
            return self.sat(expand_shortcut(f))
        raise TypeError(f"not a formula: {f!r}")  # pragma: no cover

    def _exists_edge(self, mask: BoolArray | None, target: BoolArray) -> BoolArray:
        """States with an edge (in ``mask``, all when ``None``) into a ``target`` state."""
        good = target[self._dst]
        if mask is not None:
            good &= mask
        out = np.zeros(self.n, dtype=bool)
        out[self._src[good]] = True
        return out

    def _pred_edges(self, nodes: IntArray) -> IntArray:
        return self._rev[_gather(self._rev_ptr, nodes)]

    def _succ_edges(self, nodes: IntArray) -> IntArray:
        return self._fwd[_gather(self._fwd_ptr, nodes)]

    def _eu(self, a: BoolArray, b: BoolArray) -> BoolArray:
        """E[a U b]: backward search from ``b`` through ``a`` states."""
        z = b.copy()
        frontier = np.flatnonzero(z)
        while frontier.size:
            preds = self._src[self._pred_edges(frontier)]
            preds = preds[a[preds] & ~z[preds]]
            frontier = np.unique(preds)
            z[frontier] = True
        return z

    def _au(self, a: BoolArray, b: BoolArray) -> BoolArray:
        """A[a U b]: least fixpoint; a state joins once all its successors are in."""
        z = b.copy()
        remaining = self.out_degree.copy()
        frontier = np.flatnonzero(z)
        while frontier.size:
            edges = self._pred_edges(frontier)
            remaining -= np.bincount(self._src[edges], minlength=self.n)
            new = (remaining == 0) & a & ~z & self.has_succ
            frontier = np.flatnonzero(new)
            z[frontier] = True
        return z

    def _eg(self, a: BoolArray) -> BoolArray:
        """EG a: greatest fixpoint; drop ``a`` states whose successors all left the set."""
        z = a.copy()
        inside = np.bincount(self._src[z[self._dst]], minlength=self.n)
        drop = z & self.has_succ & (inside == 0)
        frontier = np.flatnonzero(drop)
        z[frontier] = False
        while frontier.size:
            edges = self._pred_edges(frontier)
            inside -= np.bincount(self._src[edges], minlength=self.n)
            drop = z & self.has_succ & (inside == 0)
            frontier = np.flatnonzero(drop)
            z[frontier] = False
        return z

    # ------------------------------------------------------------------ paths
    def _shortest(
        self,
        start: int,
        allowed: BoolArray,
        target: BoolArray,
        mask: BoolArray | None = None,
        *,
        nonempty: bool = False,
    ) -> Path | None:
        """Shortest path from ``start`` through ``allowed`` states into a ``target`` state.

        With ``nonempty`` the path has at least one edge (a shortest cycle when ``target``
        is ``start`` alone).
        """
        if target[start] and not nonempty:
            return Path((start,))
        parent = np.full(self.n, -1, dtype=np.int64)
        seen = np.zeros(self.n, dtype=bool)
        seen[start] = not nonempty
        frontier = np.array([start], dtype=np.int64)
        while frontier.size:
            edges = self._succ_edges(frontier)
            if mask is not None:
                edges = edges[mask[edges]]
            dsts = self._dst[edges]
            keep = ~seen[dsts]
            edges, dsts = edges[keep], dsts[keep]
            uniq, first = np.unique(dsts, return_index=True)
            parent[uniq] = edges[first]
            seen[uniq] = True
            hits = uniq[target[uniq]]
            if hits.size:
                end = int(hits[0])
                if end == start:  # a cycle: the last edge closes it
                    last = int(parent[start])
                    head = self._backtrack(start, int(self._src[last]), parent)
                    return Path((*head.states, start), (*head.edges, last))
                return self._backtrack(start, end, parent)
            frontier = uniq[allowed[uniq]]
        return None

    def _backtrack(self, start: int, end: int, parent: IntArray) -> Path:
        states, edges = [end], []
        while states[-1] != start:
            e = int(parent[states[-1]])
            edges.append(e)
            states.append(int(self._src[e]))
        return Path(tuple(reversed(states)), tuple(reversed(edges)))

    def _lasso(self, start: int, inside: BoolArray) -> Path:
        """A short lasso that stays inside ``inside``.

        ``inside`` must be closed under "has a successor inside, or is a deadlock" (true of
        the ``EG`` fixpoints). The lasso is the shortest stem to a state on a cycle of
        ``inside`` (or to a deadlock), then the shortest cycle back to that state.
        """
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import connected_components

        keep = inside[self._src] & inside[self._dst]
        src, dst = self._src[keep], self._dst[keep]
        adj = csr_matrix((np.ones(src.size, dtype=np.int8), (src, dst)), shape=(self.n, self.n))
        _, labels = connected_components(adj, directed=True, connection="strong")
        sizes = np.bincount(labels)
        cyclic = inside & (sizes[labels] > 1)
        looping = np.zeros(self.n, dtype=bool)
        looping[src[src == dst]] = True
        cyclic |= looping
        dead_ends = inside & ~self.has_succ
        stem = self._shortest(start, inside, cyclic | dead_ends)
        if stem is None:  # pragma: no cover - the fixpoint guarantees an end
            return Path((start,))
        # Among the nearest ends prefer a self-loop or a deadlock (the lasso closes at once).
        quick_ends = looping | dead_ends
        quick = self._shortest(start, inside, quick_ends) if quick_ends.any() else None
        if quick is not None and len(quick.states) == len(stem.states):
            stem = quick
        last = stem.states[-1]
        if not cyclic[last]:
            return stem  # ends in a deadlock
        component = inside & (labels == labels[last])
        target = np.zeros(self.n, dtype=bool)
        target[last] = True
        loop = self._shortest(last, component, target, nonempty=True)
        if loop is None:  # pragma: no cover - last lies on a cycle
            return stem
        return stem.then(Path(loop.states, loop.edges, 0))

    def _witness(self, s: int, f: Formula, positive: bool, notes: list[str]) -> Path:
        """A path from ``s`` showing ``f`` holds (``positive``) or fails there."""
        here = Path((s,))
        if isinstance(f, Shortcut):
            if f.name == "live" and f.arg is None:
                if positive:
                    return here
                dead = next(
                    t for t in self._all_transitions() if not self.sat(Shortcut("live", t))[s]
                )
                notes.append(f"transition {dead} is not live")
                return self._witness(s, Shortcut("live", dead), False, notes)
            return self._witness(s, expand_shortcut(f), positive, notes)
        if isinstance(f, Not):
            return self._witness(s, f.arg, not positive, notes)
        if isinstance(f, BinBool):
            a, b = self.sat(f.left), self.sat(f.right)
            if f.op == "->":
                # a -> b fails: a holds and b fails; holds: a fails or b holds.
                if positive:
                    if not a[s]:
                        return self._witness(s, f.left, False, notes)
                    return self._witness(s, f.right, True, notes)
                return self._witness(s, f.right, False, notes)
            if f.op == "<->":
                return here
            decisive_is_true = f.op == "|"
            # '&' true / '|' false: every operand decides -> show the first with a path;
            # '&' false / '|' true: show an operand that decides the verdict.
            if positive == decisive_is_true:
                side = f.left if (a[s] if positive else not a[s]) else f.right
                return self._witness(s, side, positive, notes)
            first = self._witness(s, f.left, positive, notes)
            if len(first.states) > 1:
                return first
            return self._witness(s, f.right, positive, notes)
        if isinstance(f, Next):
            mask = self._edge_mask(f.events)
            want = self.sat(f.arg) if f.quantifier == "E" else ~self.sat(f.arg)
            if (f.quantifier == "E") == positive:
                out = self._succ_edges(np.array([s], dtype=np.int64))
                if mask is not None:
                    out = out[mask[out]]
                out = out[want[self._dst[out]]]
                if out.size:
                    e = int(out[0])
                    t = int(self._dst[e])
                    step = Path((s, t), (e,))
                    return step.then(self._witness(t, f.arg, f.quantifier == "E", notes))
            _note(notes, _universal_note(f, positive))
            return here
        if isinstance(f, Unary):
            arg = self.sat(f.arg)
            every = np.ones(self.n, dtype=bool)
            if f.op == "EF" and positive:
                p = self._shortest(s, every, arg)
                assert p is not None
                return p.then(self._witness(p.states[-1], f.arg, True, notes))
            if f.op == "AG" and not positive:
                p = self._shortest(s, every, ~arg)
                assert p is not None
                return p.then(self._witness(p.states[-1], f.arg, False, notes))
            if (f.op == "EG" and positive) or (f.op == "AF" and not positive):
                inside = self.sat(Unary("EG", f.arg)) if positive else ~self.sat(f)
                lasso = self._lasso(s, inside)
                notes.append(_lasso_note(lasso, f.arg, positive))
                return lasso
            _note(notes, _universal_note(f, positive))
            return here
        if isinstance(f, Until):
            a, b = self.sat(f.left), self.sat(f.right)
            if f.quantifier == "E" and positive:
                p = self._shortest(s, a, b)
                assert p is not None
                return p.then(self._witness(p.states[-1], f.right, True, notes))
            if f.quantifier == "A" and not positive:
                bad = ~a & ~b
                p = self._shortest(s, a & ~b, bad)
                if p is not None:
                    notes.append(
                        f"the path reaches a state where neither {to_text(f.left)} nor"
                        f" {to_text(f.right)} holds"
                    )
                    return p
                lasso = self._lasso(s, ~self.sat(f) & ~b)
                notes.append(_lasso_note(lasso, Not(f.right), True))
                return lasso
            _note(notes, _universal_note(f, positive))
            return here
        return here


def _unknown(kind: str, name: str, known: Sequence[str]) -> UnknownNameError:
    close = difflib.get_close_matches(name, list(known), n=3, cutoff=0.5)
    hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
    return UnknownNameError(f"the state space has no {kind} {name!r}{hint}")


def _universal_note(f: Formula, positive: bool) -> str | None:
    """Why the path stops here: a claim about *all* paths, which no single path shows."""
    if positive:
        return None  # a universal formula that holds needs no explanation beyond its verdict
    if isinstance(f, Unary) and f.op == "EF":
        return f"no state reachable from the last state shown satisfies {to_text(f.arg)}"
    if isinstance(f, Next):
        label = f" along {'+'.join(f.events)}" if f.events else ""
        return f"no successor{label} of the last state shown satisfies {to_text(f.arg)}"
    if isinstance(f, Unary) and f.op == "EG":
        return f"every path from the last state shown eventually leaves {to_text(f.arg)}"
    if isinstance(f, Until):
        return f"no path from the last state shown keeps {to_text(f.left)} until {to_text(f.right)}"
    return f"{to_text(f)} fails on every path from the last state shown"


def _note(notes: list[str], note: str | None) -> None:
    if note:
        notes.append(note)


def _lasso_note(lasso: Path, f: Formula, positive: bool) -> str:
    what = to_text(f) if positive else to_text(Not(f))
    if lasso.loop_start is not None:
        return (
            f"{what} holds forever along this path: it loops back to step"
            f" {lasso.loop_start} and repeats"
        )
    return f"{what} holds along this path until it ends in a deadlock"
