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
    """Reachable markings computed by SNAKES's StateGraph on ``to_snakes(cnet.net)``.

    SNAKES finds no mode for a transition without input arcs, so the nets given here must
    give every transition an input, read or inhibitor arc.
    """
    from snakes.nets import StateGraph

    from smartloc.net.snakes_bridge import snakes_marking, to_snakes

    sg = StateGraph(to_snakes(cnet.net))
    sg.build()
    out = set()
    for state in sg:
        sg.goto(state)
        out.add(snakes_marking(sg.net, cnet.places))
    return out


@st.composite
def random_nets(
    draw: st.DrawFn, *, extensions: bool = True, capacities: bool = True, inputs: bool = False
) -> CompiledNet:
    """Small random nets.

    With ``capacities`` every place has a capacity (so the net is bounded); with ``inputs``
    every transition has an input arc (SNAKES's StateGraph needs one).
    """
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
        if inputs and not arcs["in"]:
            arcs["in"][draw(st.sampled_from(names))] = 1
        transitions.append({"id": f"t{i}", **{k: v for k, v in arcs.items() if v}})
    return make_net(places, transitions)


@st.composite
def wide_nets(draw: st.DrawFn) -> CompiledNet:
    """Nets of 10-24 places with capacities of 1024 to 4000 (11 or 12 bits each).

    Explored with the capacities as bounds, their packed rows span several words; few tokens
    keep the state space small.
    """
    n_p = draw(st.integers(10, 24))
    names = [f"q{i}" for i in range(n_p)]
    places: list[dict[str, Any]] = [
        {"id": n, "capacity": draw(st.integers(1024, 4000)), "tokens": 0} for n in names
    ]
    for _ in range(draw(st.integers(1, 3))):
        places[draw(st.integers(0, n_p - 1))]["tokens"] = 1
    transitions = []
    for i in range(draw(st.integers(1, 8))):
        src = draw(st.sampled_from(names))
        dst = draw(st.sampled_from(names))
        t: dict[str, Any] = {"id": f"m{i}", "in": [src], "out": [dst]}
        if draw(st.booleans()):
            t["read"] = [draw(st.sampled_from(names))]
        if draw(st.integers(0, 3)) == 0:
            t["inhibit"] = {draw(st.sampled_from(names)): draw(st.integers(1, 2))}
        transitions.append(t)
    return make_net(places, transitions)
