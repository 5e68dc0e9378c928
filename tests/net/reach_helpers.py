"""Independent references for the reachability tests: BFS over the engine, SNAKES, random nets."""

from __future__ import annotations

from collections import deque
from typing import Any

from hypothesis import strategies as st

from smartloc.net import engine
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.model import Net

Edge = tuple[tuple[int, ...], int, tuple[int, ...]]


def make_net(places: list[dict[str, Any]], transitions: list[dict[str, Any]]) -> CompiledNet:
    return compile_net(
        Net.model_validate({"format": 1, "places": places, "transitions": transitions})
    )


def engine_graph(cnet: CompiledNet, limit: int = 20_000) -> tuple[set[tuple[int, ...]], list[Edge]]:
    """Reachable markings and edges by BFS over the engine's ``enabled``/``fire``."""
    m0 = tuple(engine.initial_marking(cnet))
    seen = {m0}
    edges: list[Edge] = []
    queue = deque([m0])
    while queue:
        m = queue.popleft()
        for name in engine.enabled(cnet, m):
            t = cnet.transition_index[name]
            m2 = tuple(engine.fire(cnet, m, t))
            edges.append((m, t, m2))
            if m2 not in seen:
                if len(seen) >= limit:
                    raise AssertionError("engine BFS exceeded its limit (net unbounded?)")
                seen.add(m2)
                queue.append(m2)
    return seen, edges


def graph_sets(graph: Any) -> tuple[set[tuple[int, ...]], list[Edge]]:
    """The markings and edges of a ReachabilityGraph as plain tuples."""
    ms = [tuple(int(x) for x in row) for row in graph.markings]
    edges = [
        (ms[int(s)], int(t), ms[int(d)])
        for s, t, d in zip(graph.edge_src, graph.edge_transition, graph.edge_dst, strict=True)
    ]
    return set(ms), edges


def snakes_markings(cnet: CompiledNet) -> set[tuple[int, ...]]:
    """Reachable markings computed by SNAKES's StateGraph (plain P/T arcs and read arcs only)."""
    from snakes.nets import MultiArc, PetriNet, Place, StateGraph, Test, Transition, Value, dot

    net = PetriNet("n")
    for p, n in zip(cnet.places, cnet.initial, strict=True):
        net.add_place(Place(p, [dot] * int(n)))

    def arc(k: int) -> Any:
        return Value(dot) if k == 1 else MultiArc([Value(dot)] * k)

    for ti, t in enumerate(cnet.transitions):
        net.add_transition(Transition(t))
        for pi, p in enumerate(cnet.places):
            pre, post, read = (int(a[ti, pi]) for a in (cnet.pre, cnet.post, cnet.read))
            if int(cnet.inhibit[ti, pi]):
                raise ValueError("inhibitor arcs are not converted")
            if pre and read > pre:
                raise ValueError("a read arc above an input arc on one place is not converted")
            if pre:
                net.add_input(p, t, arc(pre))
            elif read:
                net.add_input(p, t, Test(arc(read)))
            if post:
                net.add_output(p, t, arc(post))
    sg = StateGraph(net)
    sg.build()
    out = set()
    for state in sg:
        sg.goto(state)
        marking = sg.net.get_marking()
        out.add(tuple(len(marking[p]) if p in marking else 0 for p in cnet.places))
    return out


@st.composite
def random_nets(
    draw: st.DrawFn, *, extensions: bool = True, capacities: bool = True
) -> CompiledNet:
    """Small random nets; with ``capacities`` every place has a capacity (so it is bounded)."""
    n_p = draw(st.integers(1, 5))
    n_t = draw(st.integers(1, 5))
    names = [f"p{i}" for i in range(n_p)]
    places = []
    for name in names:
        cap = draw(st.integers(1, 3)) if capacities else None
        tokens = draw(st.integers(0, cap if cap is not None else 2))
        place: dict[str, Any] = {"id": name, "tokens": tokens}
        if cap is not None:
            place["capacity"] = cap
        places.append(place)
    weight = st.integers(0, 2)
    transitions = []
    for i in range(n_t):
        arcs: dict[str, dict[str, int]] = {"in": {}, "out": {}, "read": {}, "inhibit": {}}
        for name in names:
            for kind in ("in", "out"):
                w = draw(weight)
                if w:
                    arcs[kind][name] = w
            if extensions and draw(st.integers(0, 5)) == 0:
                arcs["read"][name] = draw(st.integers(1, 2))
            if extensions and capacities and draw(st.integers(0, 5)) == 0:
                arcs["inhibit"][name] = draw(st.integers(1, 2))
        transitions.append({"id": f"t{i}", **{k: v for k, v in arcs.items() if v}})
    return make_net(places, transitions)
