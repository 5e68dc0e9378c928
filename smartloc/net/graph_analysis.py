"""Behavioural analysis on a reachability graph: deadlocks, liveness, reversibility, bounds.

Definitions (the Model Checking Contest's):

- a *deadlock* is a reachable marking that enables no transition;
- transition ``t`` is *dead* (L0) when no reachable marking enables it, *L1-live* when some
  does, and *L4-live* ("live") when from every reachable marking a marking enabling ``t`` is
  reachable; the net is *live* when every transition is L4-live;
- the net is *reversible* when the initial marking is reachable from every reachable marking;
  a *home marking* is one reachable from every reachable marking;
- the net is *k-bounded* for the largest token count ``k`` of one place, *safe* when ``k <= 1``.

L4-liveness and home markings come from the strongly connected components
(``scipy.sparse.csgraph``): every path ends in a *terminal* component (no edge leaves it), so
``t`` is L4-live exactly when every terminal component contains a ``t``-edge, the home
markings are the states of the terminal component when there is only one, and the net is
reversible exactly when the whole graph is one component.

On a partial graph (a budget stopped the exploration) only the verdicts the stored part
proves are given; the others are ``None`` (unknown).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from smartloc.net.reachability import ReachabilityGraph

__all__ = [
    "LIVENESS_LEVELS",
    "Components",
    "GraphAnalysis",
    "analyze_graph",
    "components",
    "deadlock_states",
]

#: Liveness levels reported per transition, weakest first.
LIVENESS_LEVELS: tuple[str, ...] = ("L0", "L1", "L4")

IntArray = npt.NDArray[np.int64]


def deadlock_states(graph: ReachabilityGraph) -> IntArray:
    """States that enable nothing (only fully expanded states count on a partial graph)."""
    expanded = np.arange(graph.n_states) < graph.n_expanded
    out: IntArray = np.flatnonzero((graph.out_degree == 0) & expanded).astype(np.int64)
    return out


@dataclass(frozen=True, eq=False)
class Components:
    """Strongly connected components of a reachability graph.

    Attributes:
        n_components: Number of components.
        labels: ``(S,)`` component of each state.
        terminal: ``(n_components,)`` True for a component no edge leaves.
    """

    n_components: int
    labels: IntArray
    terminal: npt.NDArray[np.bool_]

    @property
    def terminal_ids(self) -> IntArray:
        """The terminal components."""
        out: IntArray = np.flatnonzero(self.terminal).astype(np.int64)
        return out


def components(graph: ReachabilityGraph) -> Components:
    """Strongly connected components and which of them are terminal.

    Args:
        graph: A reachability graph.

    Returns:
        The components.
    """
    n = graph.n_states
    indptr, dst, _ = graph.successors
    adjacency = csr_matrix((np.ones(len(dst), dtype=np.int8), dst, indptr), shape=(n, n))
    n_comp, labels = connected_components(adjacency, directed=True, connection="strong")
    labels = labels.astype(np.int64)
    leaving = labels[graph.edge_src] != labels[graph.edge_dst]
    terminal = np.ones(n_comp, dtype=np.bool_)
    terminal[labels[graph.edge_src[leaving]]] = False
    return Components(int(n_comp), labels, terminal)


@dataclass(frozen=True, eq=False)
class GraphAnalysis:
    """Classical behavioural properties of a net, read off its reachability graph.

    Attributes:
        graph: The graph analysed.
        complete: Whether the graph is the whole reachability graph.
        deadlocks: Deadlock states (shortest paths via ``graph.path_to``).
        liveness: Per transition, ``"L0"`` (dead), ``"L1"`` (enabled somewhere, not L4) or
            ``"L4"``. On a partial graph ``"L1"`` means "at least L1" (it fired) and ``None``
            "unknown".
        home_states: States reachable from every state (``None`` when unknown).
        n_components: Number of strongly connected components (``None`` when unknown).
    """

    graph: ReachabilityGraph
    complete: bool
    deadlocks: IntArray
    liveness: tuple[str | None, ...]
    home_states: IntArray | None
    n_components: int | None

    @property
    def has_deadlock(self) -> bool | None:
        """True when some reachable marking enables nothing (``None``: not known)."""
        if len(self.deadlocks):
            return True
        return False if self.complete else None

    @property
    def dead_transitions(self) -> tuple[str, ...] | None:
        """Transitions no reachable marking enables (``None`` on a partial graph)."""
        if not self.complete:
            return None
        return tuple(
            t for t, lv in zip(self.graph.transitions, self.liveness, strict=True) if lv == "L0"
        )

    @property
    def live(self) -> bool | None:
        """True when every transition is L4-live (MCC ``LIVE``)."""
        if len(self.deadlocks) and self.graph.transitions:
            return False  # a deadlock is proof, even on a partial graph
        if not self.complete:
            return None
        return all(lv == "L4" for lv in self.liveness)

    @property
    def reversible(self) -> bool | None:
        """True when the initial marking is reachable from every reachable marking."""
        if self.n_components is None:
            return None
        return self.n_components == 1

    @property
    def k_bound(self) -> int:
        """Most tokens in one place over the stored markings (the net is k-bounded)."""
        return self.graph.max_tokens_place

    @property
    def safe(self) -> bool | None:
        """True when no place ever holds more than one token."""
        if self.k_bound > 1:
            return False
        return True if self.complete else None

    @cached_property
    def deadlock_paths(self) -> tuple[tuple[str, ...], ...]:
        """A shortest firing sequence to each deadlock (transition ids)."""
        return tuple(self.graph.path_names(int(s)) for s in self.deadlocks)


def analyze_graph(graph: ReachabilityGraph) -> GraphAnalysis:
    """Deadlocks, liveness levels, home markings and reversibility of a reachability graph.

    Args:
        graph: A complete or partial reachability graph.

    Returns:
        The analysis; verdicts a partial graph cannot prove are ``None``.
    """
    n_tr = len(graph.transitions)
    fired = np.zeros(n_tr, dtype=np.bool_)
    fired[graph.edge_transition] = True
    deadlocks = deadlock_states(graph)
    if not graph.complete:
        liveness: tuple[str | None, ...] = tuple("L1" if f else None for f in fired)
        return GraphAnalysis(graph, False, deadlocks, liveness, None, None)
    comps = components(graph)
    terminal = comps.terminal_ids
    # Which terminal components contain an edge of each transition.
    edge_comp = comps.labels[graph.edge_src]
    on_terminal = comps.terminal[edge_comp]
    # Number the terminal components 0..K-1 and mark each (component, transition) pair once.
    rank = np.full(comps.n_components, -1, dtype=np.int64)
    rank[terminal] = np.arange(len(terminal), dtype=np.int64)
    keys = rank[edge_comp[on_terminal]] * n_tr + graph.edge_transition[on_terminal]
    if len(terminal) * n_tr <= 1 << 27:
        seen = np.zeros(len(terminal) * n_tr, dtype=np.bool_)
        seen[keys] = True
        pair_keys = np.flatnonzero(seen)
    else:
        pair_keys = np.unique(keys)
    per_transition = np.bincount(pair_keys % n_tr, minlength=n_tr) if n_tr else np.zeros(0)
    levels = []
    for t in range(n_tr):
        if not fired[t]:
            levels.append("L0")
        elif per_transition[t] == len(terminal):
            levels.append("L4")
        else:
            levels.append("L1")
    if len(terminal) == 1:
        home: IntArray = np.flatnonzero(comps.labels == terminal[0]).astype(np.int64)
    else:
        home = np.zeros(0, dtype=np.int64)
    return GraphAnalysis(graph, True, deadlocks, tuple(levels), home, comps.n_components)
