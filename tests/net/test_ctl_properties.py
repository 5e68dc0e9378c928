"""Property tests (hypothesis): the checker against a naive reference, CTL dualities, paths."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import LivelockError
from smartloc.net.behaviour_graph import BehaviourOptions, build_behaviour_graph
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.ctl import Checker, StateSpace, parse_formula
from smartloc.net.ctl.ast import (
    BinBool,
    BoolConst,
    Compare,
    Deadlock,
    Formula,
    Next,
    Not,
    Num,
    PlaceRef,
    Unary,
    Until,
)
from smartloc.net.engine import is_stable, run_cycle
from smartloc.net.model import Net
from tests.net.ctl_helpers import kripke, naive_sat

PROPS = ("p", "q", "r")


@st.composite
def structures(draw: st.DrawFn) -> StateSpace:
    n = draw(st.integers(1, 9))
    labels = draw(st.lists(st.sets(st.sampled_from(PROPS)), min_size=n, max_size=n))
    edges = draw(
        st.lists(
            st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), st.sampled_from("ab")),
            max_size=3 * n,
        )
    )
    initial = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=2, unique=True))
    return kripke(["".join(sorted(lab)) for lab in labels], edges, initial, PROPS)


def formulas() -> st.SearchStrategy[Formula]:
    atoms = st.one_of(
        st.builds(lambda p: Compare(PlaceRef(p), ">=", Num(1)), st.sampled_from(PROPS)),
        st.builds(BoolConst, st.booleans()),
        st.just(Deadlock()),
    )

    def extend(sub: st.SearchStrategy[Formula]) -> st.SearchStrategy[Formula]:
        return st.one_of(
            st.builds(Not, sub),
            st.builds(BinBool, st.sampled_from(["&", "|", "->", "<->"]), sub, sub),
            st.builds(Unary, st.sampled_from(["EF", "AF", "EG", "AG"]), sub),
            st.builds(
                lambda q, f, ev: Next(q, f, ev),
                st.sampled_from(["E", "A"]),
                sub,
                st.sampled_from([(), ("a",), ("b",), ("a", "b")]),
            ),
            st.builds(Until, st.sampled_from(["E", "A"]), sub, sub),
        )

    return st.recursive(atoms, extend, max_leaves=6)  # type: ignore[arg-type]


def as_set(arr: np.ndarray) -> set[int]:
    return {int(s) for s in np.flatnonzero(arr)}


@settings(max_examples=250, deadline=None)
@given(structures(), formulas())
def test_checker_agrees_with_naive_fixpoints(space: StateSpace, f: Formula) -> None:
    assert as_set(Checker(space).sat(f)) == naive_sat(space, f)


@settings(max_examples=250, deadline=None)
@given(structures(), formulas())
def test_ctl_dualities(space: StateSpace, f: Formula) -> None:
    c = Checker(space)

    def same(a: Formula, b: Formula) -> None:
        assert np.array_equal(c.sat(a), c.sat(b)), (a, b)

    nf = Not(f)
    same(Unary("AG", f), Not(Unary("EF", nf)))
    same(Unary("AF", f), Not(Unary("EG", nf)))
    same(Next("A", f), Not(Next("E", nf)))
    same(Next("A", f, ("a",)), Not(Next("E", nf, ("a",))))
    same(Unary("EF", f), Until("E", BoolConst(True), f))
    same(Unary("AF", f), Until("A", BoolConst(True), f))
    g = Compare(PlaceRef("q"), ">=", Num(1))
    ng = Not(g)
    same(
        Until("A", f, g),
        Not(BinBool("|", Until("E", ng, BinBool("&", nf, ng)), Unary("EG", ng))),
    )


@settings(max_examples=200, deadline=None)
@given(
    structures(),
    st.sampled_from(
        [
            "AG !q",
            "AG (p -> AX[a] q)",
            "AF q",
            "A[p U q]",
            "EF (p & q)",
            "EG p",
            "E[p U r]",
            "AG EF r",
        ]
    ),
)
def test_explanations_are_real_paths(space: StateSpace, text: str) -> None:
    f = parse_formula(text)
    c = Checker(space)
    ex = c.explain(f)
    path = ex.path
    assert path.states[0] in {int(s) for s in space.initial}
    if not ex.holds:
        assert not c.sat(f)[path.states[0]]
    for i, e in enumerate(path.edges):
        assert (int(space.edge_src[e]), int(space.edge_dst[e])) == path.states[i : i + 2]
    if path.loop_start is not None:
        assert path.states[-1] == path.states[path.loop_start]
    # The shapes with a definite end state: check the end really shows the verdict.
    end = path.states[-1]
    if text == "AG !q" and not ex.holds:
        assert space.markings[end, PROPS.index("q")] == 1
    if text == "EF (p & q)" and ex.holds:
        assert space.markings[end, 0] == 1 and space.markings[end, 1] == 1
    if text == "AF q" and not ex.holds:
        assert all(space.markings[s, 1] == 0 for s in path.states)
    if text == "AG (p -> AX[a] q)" and not ex.holds:
        last = path.edges[-1]
        assert space.actions[int(space.edge_action[last])] == "a"
        assert space.markings[end, 1] == 0


@settings(max_examples=100, deadline=None)
@given(structures())
def test_ag_counterexample_is_shortest(space: StateSpace) -> None:
    c = Checker(space)
    f = parse_formula("AG !q")
    ex = c.explain(f)
    if ex.holds:
        return
    # breadth-first distance from the start state to the nearest q state
    start = ex.path.states[0]
    dist = {start: 0}
    frontier = [start]
    while frontier:
        nxt = []
        for u in frontier:
            for e in np.flatnonzero(space.edge_src == u):
                v = int(space.edge_dst[e])
                if v not in dist:
                    dist[v] = dist[u] + 1
                    nxt.append(v)
        frontier = nxt
    best = min(d for s, d in dist.items() if space.markings[s, 1] == 1)
    assert len(ex.path.edges) == best


# ---------------------------------------------------------------------- behaviour graph
@st.composite
def random_nets(draw: st.DrawFn) -> CompiledNet:
    n_p = draw(st.integers(1, 4))
    places = [{"id": f"p{i}", "tokens": draw(st.integers(0, 2)), "capacity": 3} for i in range(n_p)]
    ids = [f"p{i}" for i in range(n_p)]
    transitions = []
    for j in range(draw(st.integers(1, 5))):
        t: dict[str, object] = {"id": f"t{j}", "priority": draw(st.integers(0, 1))}
        for key in ("in", "out", "read", "inhibit"):
            chosen = draw(st.lists(st.sampled_from(ids), unique=True, max_size=2))
            if chosen:
                t[key] = {p: draw(st.integers(1, 2)) for p in chosen}
        event = draw(st.sampled_from([None, None, "a", "b"]))
        if event is not None:
            t["event"] = event
        if "in" not in t and "out" not in t:
            t["in"] = {ids[0]: 1}
        transitions.append(t)
    net = Net.model_validate({"format": 1, "places": places, "transitions": transitions})
    return compile_net(net)


@settings(max_examples=150, deadline=None)
@given(random_nets())
def test_behaviour_graph_holds_only_stable_markings(cnet: CompiledNet) -> None:
    opts = BehaviourOptions(closure_bound=60, max_states=200)
    g = build_behaviour_graph(cnet, opts)
    for m in g.states:
        assert is_stable(cnet, m)
    # The runtime's deterministic cycle is always one of the graph's edges.
    livelocked = {(ll.state, ll.events) for ll in g.livelocks}
    for s, m in enumerate(g.states):
        for ci, events in enumerate(g.cycles):
            if (s, events) in livelocked:
                continue
            try:
                step = run_cycle(cnet, m, events, bound=60)
            except LivelockError:
                continue  # the graph may find the livelock on another tie branch first
            targets = {
                int(g.edge_dst[e]): g.edge_fired[e]
                for e in range(g.n_edges)
                if int(g.edge_src[e]) == s and int(g.edge_cycle[e]) == ci
            }
            if step.marking in g.states:
                assert g.states.index(step.marking) in targets
            else:
                assert not g.complete
