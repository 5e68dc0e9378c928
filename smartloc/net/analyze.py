"""The ``analyze`` report: state space, behavioural verdicts and invariants of one net.

:func:`analyze_net` runs, in order: P-invariants (Farkas) and the structural bounds they give,
Karp-Miller coverability when some place has no structural bound (an unbounded net stops
here, with a pumping witness per unbounded place), the reachability graph, the behavioural
analysis on it, T-invariants, and minimal siphons and traps (Commoner's condition). Each
step's limit is an option; a step that hits its limit is reported as such, never silently
dropped.

Example:
    >>> from smartloc.net.model import Net
    >>> from smartloc.net.compiled import compile_net
    >>> net = Net.model_validate({
    ...     "format": 1,
    ...     "places": [{"id": "A", "tokens": 1}, {"id": "B"}],
    ...     "transitions": [{"id": "go", "in": ["A"], "out": ["B"]}],
    ... })
    >>> report = analyze_net(compile_net(net))
    >>> report.states, report.deadlocks, report.deadlock_examples[0]["path"]
    (2, 1, ['go'])
    >>> [inv.equation() for inv in report.p_invariants]
    ['A + B = 1']
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import AnalysisLimitError
from smartloc.net.compiled import UNBOUNDED, CompiledNet
from smartloc.net.coverability import DEFAULT_MAX_NODES, PumpingWitness, karp_miller
from smartloc.net.graph_analysis import analyze_graph
from smartloc.net.invariants import (
    DEFAULT_MAX_ROWS,
    Invariant,
    p_invariants,
    structural_bounds,
    t_invariants,
)
from smartloc.net.reachability import ProgressInfo, explore
from smartloc.net.siphons import DEFAULT_MAX_SEARCH_NODES, SiphonReport, siphon_report

__all__ = ["AnalysisReport", "AnalyzeOptions", "analyze_net"]


class AnalyzeOptions(BaseModel):
    """Limits and switches of :func:`analyze_net`."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    max_states: int | None = Field(
        None, ge=1, description="Stop the reachability graph after this many states (count)."
    )
    time_budget: float | None = Field(
        None, gt=0, description="Stop exploring after about this long (seconds)."
    )
    invariants: bool = Field(
        True,
        description="Report P- and T-invariants (P-invariants are computed anyway: their"
        " structural bounds size the packed markings).",
    )
    max_invariant_rows: int = Field(
        DEFAULT_MAX_ROWS, ge=1, description="Farkas tableau row limit (rows) [G]."
    )
    max_coverability_nodes: int = Field(
        DEFAULT_MAX_NODES, ge=1, description="Karp-Miller node budget (nodes) [G]."
    )
    siphons: bool = Field(
        True, description="Compute minimal siphons and traps and Commoner's condition."
    )
    max_siphon_nodes: int = Field(
        DEFAULT_MAX_SEARCH_NODES, ge=1, description="Siphon/trap search budget (sets) [G]."
    )
    max_paths: int = Field(
        10, ge=0, description="Deadlocks shown with a shortest path (count) [G]."
    )


@dataclass(frozen=True)
class AnalysisReport:
    """Everything ``smartloc analyze`` reports about one net.

    Counts and verdicts are ``None`` when unknown (a budget stopped the exploration, or the
    net is unbounded so there is no finite graph).

    Attributes:
        net: Net name.
        n_places: Places.
        n_transitions: Transitions.
        bounded: Whether every place is bounded.
        complete: Whether the whole reachability graph was built.
        stop_reason: ``"max_states"``, ``"time_budget"``, ``"unbounded"`` or ``None``.
        states: Reachable markings.
        edges: Reachability-graph edges (MCC ``TRANSITIONS``).
        max_tokens_place: Most tokens in one place (the net is k-bounded for this k).
        max_tokens_marking: Most tokens in one marking.
        deadlocks: Number of deadlock markings.
        deadlock_examples: Up to ``max_paths`` deadlocks, each ``{"marking", "path"}``.
        safe: No place ever holds more than one token.
        live: Every transition is L4-live.
        reversible: The initial marking is reachable from every reachable marking.
        home_markings: Number of home markings.
        dead_transitions: Transitions never enabled.
        liveness: Per transition ``"L0"``/``"L1"``/``"L4"`` (``None``: unknown).
        unbounded: Per unbounded place, its pumping witness.
        p_invariants: Minimal semi-positive P-invariants (``None``: not computed).
        t_invariants: Minimal semi-positive T-invariants (``None``: not computed).
        siphons: Minimal siphons and traps and Commoner's condition (``None``: not computed).
        notes: Why something is missing or partial.
        seconds: Total wall-clock time (s).
        explore_seconds: Time of the reachability graph alone (s).
    """

    net: str
    n_places: int
    n_transitions: int
    bounded: bool | None
    complete: bool
    stop_reason: str | None
    states: int | None = None
    edges: int | None = None
    max_tokens_place: int | None = None
    max_tokens_marking: int | None = None
    deadlocks: int | None = None
    deadlock_examples: list[dict[str, Any]] = field(default_factory=list)
    safe: bool | None = None
    live: bool | None = None
    reversible: bool | None = None
    home_markings: int | None = None
    dead_transitions: list[str] | None = None
    liveness: dict[str, str | None] = field(default_factory=dict)
    unbounded: tuple[PumpingWitness, ...] = ()
    p_invariants: tuple[Invariant, ...] | None = None
    t_invariants: tuple[Invariant, ...] | None = None
    siphons: SiphonReport | None = None
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0
    explore_seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping (the ``--format json`` output of ``smartloc analyze``)."""
        return {
            "net": self.net,
            "places": self.n_places,
            "transitions": self.n_transitions,
            "complete": self.complete,
            "stop_reason": self.stop_reason,
            "states": self.states,
            "edges": self.edges,
            "max_tokens_place": self.max_tokens_place,
            "max_tokens_marking": self.max_tokens_marking,
            "deadlocks": self.deadlocks,
            "deadlock_examples": self.deadlock_examples,
            "bounded": self.bounded,
            "safe": self.safe,
            "live": self.live,
            "reversible": self.reversible,
            "home_markings": self.home_markings,
            "dead_transitions": self.dead_transitions,
            "liveness": self.liveness,
            "unbounded": [w.to_dict() for w in self.unbounded],
            "invariants": {
                "p": None
                if self.p_invariants is None
                else [inv.to_dict() for inv in self.p_invariants],
                "t": None
                if self.t_invariants is None
                else [inv.to_dict() for inv in self.t_invariants],
            },
            "siphons": None if self.siphons is None else self.siphons.to_dict(),
            "notes": self.notes,
            "seconds": round(self.seconds, 6),
            "explore_seconds": round(self.explore_seconds, 6),
        }


def analyze_net(
    cnet: CompiledNet,
    options: AnalyzeOptions | None = None,
    *,
    progress: Callable[[ProgressInfo], None] | None = None,
) -> AnalysisReport:
    """Analyse a net: invariants, boundedness, reachability graph and its verdicts.

    Args:
        cnet: The compiled net.
        options: Limits and switches (defaults when ``None``).
        progress: Passed to :func:`~smartloc.net.reachability.explore`.

    Returns:
        The report.
    """
    opts = options or AnalyzeOptions()
    start = time.perf_counter()
    notes: list[str] = []
    base: dict[str, Any] = {
        "net": cnet.net.name,
        "n_places": cnet.n_places,
        "n_transitions": cnet.n_transitions,
    }
    # P-invariants also size the packed markings (structural bounds), so they are computed
    # even when they are not reported.
    pinv = _try(lambda: p_invariants(cnet, max_rows=opts.max_invariant_rows), notes)
    tinv: tuple[Invariant, ...] | None = None
    if opts.invariants:
        tinv = _try(lambda: t_invariants(cnet, max_rows=opts.max_invariant_rows), notes)
    siphons: SiphonReport | None = None
    if opts.siphons:
        try:
            siphons = siphon_report(cnet, max_nodes=opts.max_siphon_nodes)
        except AnalysisLimitError as exc:
            notes.append(f"siphons and traps not computed: {exc}")
    bounds = structural_bounds(cnet, pinv if pinv is not None else ())
    if not opts.invariants:
        pinv = None
    if np.any(bounds == UNBOUNDED):
        km = karp_miller(cnet, max_nodes=opts.max_coverability_nodes, time_budget=opts.time_budget)
        if km.unbounded_places:
            return AnalysisReport(
                **base,
                bounded=False,
                safe=False,  # an unbounded place eventually holds two tokens
                complete=False,
                stop_reason="unbounded",
                unbounded=km.witnesses(),
                p_invariants=pinv,
                t_invariants=tinv,
                siphons=siphons,
                notes=[
                    *notes,
                    "the net is unbounded (Karp-Miller): no reachability graph is built",
                ],
                seconds=time.perf_counter() - start,
            )
        if km.complete:
            bounds = np.minimum(bounds, km.max_tokens_per_place)
        else:
            notes.append(
                f"Karp-Miller stopped ({km.stop_reason}) before deciding boundedness; the"
                " reachability graph may not end (use --max-states or --time-budget)"
            )
    remaining = None
    if opts.time_budget is not None:
        remaining = max(0.0, opts.time_budget - (time.perf_counter() - start))
    graph = explore(
        cnet,
        max_states=opts.max_states,
        time_budget=remaining,
        progress=progress,
        bounds=bounds,
        check_bounded=False,
    )
    ga = analyze_graph(graph)
    if not graph.complete:
        notes.append(
            f"partial answer: the exploration stopped ({graph.stop_reason}) after"
            f" {graph.n_states} states; counts are lower bounds and unproved verdicts unknown"
        )
    examples = []
    for s in ga.deadlocks[: opts.max_paths]:
        examples.append(
            {"marking": graph.marking_dict(int(s)), "path": list(graph.path_names(int(s)))}
        )
    dead = ga.dead_transitions
    return AnalysisReport(
        **base,
        bounded=True if graph.complete else None,
        complete=graph.complete,
        stop_reason=graph.stop_reason,
        states=graph.n_states,
        edges=graph.n_edges,
        max_tokens_place=graph.max_tokens_place,
        max_tokens_marking=graph.max_tokens_marking,
        deadlocks=len(ga.deadlocks),
        deadlock_examples=examples,
        safe=ga.safe,
        live=ga.live,
        reversible=ga.reversible,
        home_markings=None if ga.home_states is None else len(ga.home_states),
        dead_transitions=None if dead is None else list(dead),
        liveness=dict(zip(graph.transitions, ga.liveness, strict=True)),
        p_invariants=pinv,
        t_invariants=tinv,
        siphons=siphons,
        notes=notes,
        seconds=time.perf_counter() - start,
        explore_seconds=graph.seconds,
    )


def _try(
    compute: Callable[[], tuple[Invariant, ...]], notes: list[str]
) -> tuple[Invariant, ...] | None:
    try:
        return compute()
    except AnalysisLimitError as exc:
        notes.append(f"not computed: {exc}")
        return None
