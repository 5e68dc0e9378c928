"""The behaviour graph: the shipped net's stable markings and cycles, tie choices, livelocks."""

from __future__ import annotations

from typing import Any

import pytest

from smartloc.errors import UnknownNameError
from smartloc.net.behaviour_graph import (
    BehaviourGraph,
    BehaviourOptions,
    build_behaviour_graph,
    cycles_from_patterns,
)
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.engine import is_stable, marking_from_places, run_cycle, start
from smartloc.net.model import Net
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO

MONITORS = cycles_from_patterns(["LocSucc|NotLocSucc, Obstacles|NotObstacles"])


@pytest.fixture(scope="module")
def cnet() -> CompiledNet:
    return compile_net(load_net_yaml(REPO / "nets" / "smart_localization.yaml"))


def mk(places: list[dict[str, Any]], transitions: list[dict[str, Any]]) -> CompiledNet:
    return compile_net(
        Net.model_validate({"format": 1, "places": places, "transitions": transitions})
    )


def state_of(g: BehaviourGraph, *places: str) -> int:
    return g.states.index(marking_from_places(g.cnet, places))


def successors(g: BehaviourGraph, s: int, events: tuple[str, ...]) -> dict[int, tuple[str, ...]]:
    ci = g.cycles.index(events)
    return {
        int(g.edge_dst[e]): g.edge_fired[e]
        for e in range(g.n_edges)
        if int(g.edge_src[e]) == s and int(g.edge_cycle[e]) == ci
    }


# Variant B's stable markings: the paper's resting markings (ALGORITHMS.md II.6) with the
# crowd pair P9/P10 added.
STABLE = {
    ("P2", "P3", "P5", "P10", "P11"),  # start
    ("P1", "P4", "P7", "P10", "P11"),  # absolute localization
    ("P2", "P3", "P6", "P9", "P12"),  # crowd, Fig. 9c
    ("P2", "P3", "P6", "P10", "P11"),  # people left, Fig. 9d
    ("P2", "P3", "P5", "P9", "P12"),  # crowded before the first fix
    ("P1", "P4", "P7", "P9", "P12"),  # localized but crowded
}


@pytest.mark.parametrize("cycles", [None, MONITORS], ids=["single-events", "monitor-pairs"])
def test_shipped_net_stable_markings(cnet: CompiledNet, cycles: Any) -> None:
    g = build_behaviour_graph(cnet, BehaviourOptions(cycles=cycles))
    assert g.complete and not g.livelocks
    assert {tuple(g.marking_dict(s)) for s in range(g.n_states)} == STABLE
    assert [g.marking_dict(s) for s in g.initial] == [
        {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P11": 1}
    ]
    assert g.initial_fired == ((),)  # M0 is stable: nothing fires at start-up


def test_paper_scenarios_are_edges(cnet: CompiledNet) -> None:
    g = build_behaviour_graph(cnet, BehaviourOptions(cycles=MONITORS))
    s0 = state_of(g, "P2", "P3", "P5", "P10", "P11")
    s1 = state_of(g, "P1", "P4", "P7", "P10", "P11")
    crowd = state_of(g, "P2", "P3", "P6", "P9", "P12")
    left = state_of(g, "P2", "P3", "P6", "P10", "P11")
    # 1. start: NotLocSucc + NotObstacles changes nothing
    assert successors(g, s0, ("NotLocSucc", "NotObstacles")) == {s0: ()}
    # 2. LocSucc: t1, t5, t7, t9
    assert successors(g, s0, ("LocSucc", "NotObstacles")) == {s1: ("t1", "t5", "t7", "t9")}
    # 3. crowd: t2, t6, t10, then t3 + t11
    assert successors(g, s1, ("NotLocSucc", "Obstacles")) == {
        crowd: ("t2", "t6", "t10", "t3", "t11")
    }
    assert successors(g, crowd, ("NotLocSucc", "Obstacles")) == {crowd: ()}
    # 4. people leave: t4 + t12; next LocSucc: t1, t5, t8, t9
    assert successors(g, crowd, ("NotLocSucc", "NotObstacles")) == {left: ("t4", "t12")}
    assert successors(g, left, ("LocSucc", "NotObstacles")) == {s1: ("t1", "t5", "t8", "t9")}


def test_every_runtime_cycle_is_an_edge(cnet: CompiledNet) -> None:
    g = build_behaviour_graph(cnet, BehaviourOptions(cycles=MONITORS))
    for s, m in enumerate(g.states):
        assert is_stable(cnet, m)
        for events in MONITORS:
            step = run_cycle(cnet, m, events)
            succ = successors(g, s, events)
            assert g.states.index(step.marking) in succ
            assert succ[g.states.index(step.marking)] == step.fired


def test_initial_states_follow_the_start_up_closure() -> None:
    cnet = mk(
        [{"id": "A", "tokens": 1}, {"id": "B"}],
        [
            {"id": "auto", "in": ["A"], "out": ["B"]},
            {"id": "go", "event": "Go", "in": ["B"], "out": ["A"]},
        ],
    )
    g = build_behaviour_graph(cnet)
    assert [g.marking_dict(s) for s in g.initial] == [{"B": 1}]
    assert g.initial_fired == (("auto",),)
    assert start(cnet).marking == g.states[g.initial[0]]


def test_all_tie_choices_of_immediate_transitions() -> None:
    # 'left' and 'right' compete for the token in C with equal priority: both outcomes.
    cnet = mk(
        [{"id": "A", "tokens": 1}, {"id": "C"}, {"id": "L"}, {"id": "R"}],
        [
            {"id": "go", "event": "Go", "in": ["A"], "out": ["C"]},
            {"id": "left", "in": ["C"], "out": ["L"]},
            {"id": "right", "in": ["C"], "out": ["R"]},
        ],
    )
    g = build_behaviour_graph(cnet)
    assert successors(g, 0, ("Go",)) == {
        state_of(g, "L"): ("go", "left"),
        state_of(g, "R"): ("go", "right"),
    }
    # the runtime's choice (file order) is the first one found
    assert g.edge_fired[0] == ("go", "left")


def test_priority_is_not_a_tie() -> None:
    cnet = mk(
        [{"id": "A", "tokens": 1}, {"id": "C"}, {"id": "L"}, {"id": "R"}],
        [
            {"id": "go", "event": "Go", "in": ["A"], "out": ["C"]},
            {"id": "left", "in": ["C"], "out": ["L"]},
            {"id": "right", "in": ["C"], "out": ["R"], "priority": 1},
        ],
    )
    g = build_behaviour_graph(cnet)
    assert successors(g, 0, ("Go",)) == {state_of(g, "R"): ("go", "right")}


def test_all_orders_of_an_events_tied_transitions() -> None:
    # Two Go transitions share A's single token: whichever is tried first wins.
    cnet = mk(
        [{"id": "A", "tokens": 1}, {"id": "X"}, {"id": "Y"}],
        [
            {"id": "gx", "event": "Go", "in": ["A"], "out": ["X"]},
            {"id": "gy", "event": "Go", "in": ["A"], "out": ["Y"]},
        ],
    )
    g = build_behaviour_graph(cnet)
    assert successors(g, 0, ("Go",)) == {state_of(g, "X"): ("gx",), state_of(g, "Y"): ("gy",)}


def test_livelock_is_recorded_with_its_cycle() -> None:
    cnet = compile_net(load_net_yaml(REPO / "docs" / "examples" / "livelock_net.yaml"))
    g = build_behaviour_graph(cnet)
    (ll,) = g.livelocks
    assert ll.events == ("Obstacles",)
    assert ll.prefix == ("t3",)
    assert ll.cycle == ("speak", "hush")
    assert g.marking_dict(ll.state) == {"P10": 1, "P11": 1}


def test_start_up_livelock() -> None:
    cnet = mk(
        [{"id": "A", "tokens": 1}, {"id": "B"}],
        [{"id": "ab", "in": ["A"], "out": ["B"]}, {"id": "ba", "in": ["B"], "out": ["A"]}],
    )
    g = build_behaviour_graph(cnet)
    assert g.n_states == 0 and g.initial == ()
    (ll,) = g.livelocks
    assert ll.state == -1 and ll.cycle == ("ab", "ba")


def test_growing_closure_is_a_livelock_by_bound() -> None:
    cnet = mk(
        [{"id": "A", "tokens": 1}, {"id": "B"}],
        [{"id": "grow", "read": ["A"], "out": ["B"]}],
    )
    g = build_behaviour_graph(cnet, BehaviourOptions(closure_bound=30))
    (ll,) = g.livelocks
    assert ll.cycle == ("grow",)


def test_state_budget_makes_the_graph_incomplete(cnet: CompiledNet) -> None:
    g = build_behaviour_graph(cnet, BehaviourOptions(max_states=2))
    assert not g.complete and g.n_states == 2


def test_cycle_patterns() -> None:
    assert cycles_from_patterns(["A|B, C", "D", "A,C"]) == (("A", "C"), ("B", "C"), ("D",))
    with pytest.raises(UnknownNameError, match="empty event"):
        cycles_from_patterns(["A,,B"])


def test_unknown_event_in_the_alphabet(cnet: CompiledNet) -> None:
    with pytest.raises(UnknownNameError, match="did you mean 'LocSucc'"):
        build_behaviour_graph(cnet, BehaviourOptions(cycles=(("LocSuc",),)))


def test_state_space_labels_and_enabled(cnet: CompiledNet) -> None:
    g = build_behaviour_graph(cnet, BehaviourOptions(cycles=MONITORS))
    space = g.state_space()
    assert space.kind == "behaviour"
    assert frozenset({"LocSucc", "Obstacles"}) in space.action_labels
    assert space.enabled is not None
    en = space.enabled("t1")
    for s, m in enumerate(g.states):
        assert bool(en[s]) == (m[cnet.place_index["P2"]] == 1)


def test_long_closure_needs_no_recursion() -> None:
    cnet = mk(
        [{"id": "A"}, {"id": "B"}, {"id": "S", "tokens": 1}],
        [
            {"id": "fill", "event": "Go", "in": ["S"], "out": {"A": 900}},
            {"id": "move", "in": ["A"], "out": ["B"]},
        ],
    )
    g = build_behaviour_graph(cnet)
    assert not g.livelocks
    assert g.marking_dict(1) == {"B": 900}
    assert g.edge_fired[0] == ("fill",) + ("move",) * 900


def test_many_transitions_of_one_event() -> None:
    n = 1100  # more than the default recursion limit
    places = [{"id": "S", "tokens": 1}] + [{"id": f"Q{i}", "capacity": 1} for i in range(n)]
    transitions = [
        {"id": f"t{i}", "event": "Go", "read": ["S"], "out": [f"Q{i}"], "priority": -i}
        for i in range(n)
    ]
    g = build_behaviour_graph(mk(places, transitions))
    assert not g.livelocks
    assert g.edge_fired[0] == tuple(f"t{i}" for i in range(n))
