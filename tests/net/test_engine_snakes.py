"""The engine against SNAKES, the reference implementation: random nets and the shipped net."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smartloc.errors import LivelockError
from smartloc.net._snakes_compat import _iter_snakes_modules, snakes_nets
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.engine import enabled, fire, initial_marking, run_cycle, start
from smartloc.net.model import Net
from smartloc.net.snakes_bridge import (
    COMPLEMENT_SUFFIX,
    SnakesConversionError,
    from_snakes,
    snakes_enabled,
    snakes_fire,
    snakes_marking,
    to_snakes,
)
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO


@st.composite
def pt_nets(draw: st.DrawFn) -> Net:
    """Random P/T nets: <= 10 places and transitions, weights <= 3, read/inhibitor arcs,
    some capacities."""
    n_p = draw(st.integers(1, 10))
    n_t = draw(st.integers(1, 10))
    ids = [f"p{i}" for i in range(n_p)]
    places = []
    for pid in ids:
        tokens = draw(st.integers(0, 3))
        cap = draw(st.one_of(st.none(), st.integers(max(tokens, 1), 4)))
        places.append({"id": pid, "tokens": tokens, "capacity": cap})
    arcs = st.dictionaries(st.sampled_from(ids), st.integers(1, 3), max_size=3)
    transitions = [
        {
            "id": f"t{j}",
            "in": draw(arcs),
            "out": draw(arcs),
            "read": draw(arcs),
            "inhibit": draw(arcs),
            "event": draw(st.sampled_from([None, "A", "B"])),
            "priority": draw(st.integers(0, 2)),
        }
        for j in range(n_t)
    ]
    return Net.model_validate(
        {"format": 1, "name": "random", "places": places, "transitions": transitions}
    )


def assert_same_structure(a: CompiledNet, b: CompiledNet) -> None:
    assert a.places == b.places and a.transitions == b.transitions
    for name in ("pre", "post", "need", "inhibit", "capacity", "initial", "priority"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.events == b.events


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(pt_nets(), st.lists(st.integers(0, 1000), min_size=1, max_size=12))
def test_enabled_sets_and_markings_equal_snakes_at_every_step(net: Net, choices: list[int]) -> None:
    cnet = compile_net(net)
    pn = to_snakes(net)
    m = initial_marking(cnet)
    for c in choices:
        ours = enabled(cnet, m)
        assert set(ours) == snakes_enabled(pn), f"marking {m}"
        assert snakes_marking(pn, cnet.places) == m
        if not ours:
            break
        t = ours[c % len(ours)]
        m = fire(cnet, m, t)
        snakes_fire(pn, t)
    assert snakes_marking(pn, cnet.places) == m
    # the complement places hold exactly the free capacity
    for p in net.places:
        if p.capacity is not None:
            free = len(pn.place(p.id + COMPLEMENT_SUFFIX).tokens)
            assert free == p.capacity - m[cnet.place_index[p.id]]


@settings(max_examples=60, deadline=None)
@given(pt_nets())
def test_round_trip_through_snakes_keeps_the_net(net: Net) -> None:
    back = from_snakes(to_snakes(net))
    assert_same_structure(compile_net(back), compile_net(net))
    assert [t.label for t in back.transitions] == [t.label for t in net.transitions]


@settings(max_examples=40, deadline=None)
@given(pt_nets(), st.lists(st.sampled_from(["A", "B"]), max_size=4))
def test_cycles_replay_in_snakes(net: Net, events: list[str]) -> None:
    """Every transition the engine fires in a cycle is enabled in SNAKES when it fires."""
    cnet = compile_net(net)
    try:
        first = start(cnet, bound=40)
        step = run_cycle(cnet, first.marking, events, bound=40)
    except LivelockError:  # livelocks of random nets are tested in test_engine.py
        return
    pn = to_snakes(net)
    for t in (*first.fired, *step.fired):
        assert t in snakes_enabled(pn)
        snakes_fire(pn, t)
    assert snakes_marking(pn, cnet.places) == step.marking


@st.composite
def bounded_nets(draw: st.DrawFn) -> Net:
    """Small nets whose places all have a capacity (at most 3**5 markings)."""
    n_p = draw(st.integers(1, 5))
    ids = [f"p{i}" for i in range(n_p)]
    places = []
    for pid in ids:
        cap = draw(st.integers(1, 2))
        places.append({"id": pid, "tokens": draw(st.integers(0, cap)), "capacity": cap})
    arcs = st.dictionaries(st.sampled_from(ids), st.integers(1, 2), max_size=2)
    transitions = [
        {
            "id": f"t{j}",
            "in": draw(arcs),
            "out": draw(arcs),
            "read": draw(arcs),
            "inhibit": draw(arcs),
        }
        for j in range(draw(st.integers(1, 6)))
    ]
    return Net.model_validate({"format": 1, "places": places, "transitions": transitions})


def engine_reachable(cnet: CompiledNet) -> set[tuple[int, ...]]:
    m0 = initial_marking(cnet)
    seen = {m0}
    todo = [m0]
    while todo:
        m = todo.pop()
        for t in enabled(cnet, m):
            nxt = fire(cnet, m, t)
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return set(seen)


@settings(max_examples=25, deadline=None)
@given(bounded_nets())
def test_reachable_markings_equal_snakes_state_graph(net: Net) -> None:
    cnet = compile_net(net)
    graph = snakes_nets().StateGraph(to_snakes(net))
    graph.build()
    states = set()
    for state in graph:
        graph.goto(state)
        states.add(snakes_marking(graph.net, cnet.places))
    assert states == engine_reachable(cnet)


# ---------------------------------------------------------------------------------------------
# the shipped net


@pytest.fixture(scope="module")
def shipped() -> Net:
    return load_net_yaml(REPO / "nets" / "smart_localization.yaml")


def test_shipped_net_state_space_matches_snakes(shipped: Net) -> None:
    sn = snakes_nets()
    graph = sn.StateGraph(to_snakes(shipped))
    graph.build()
    cnet = compile_net(shipped)
    seen = engine_reachable(cnet)
    assert len(graph) == len(seen) == 64
    snakes_states = set()
    for state in graph:
        graph.goto(state)
        snakes_states.add(snakes_marking(graph.net, cnet.places))
    assert snakes_states == seen


def test_shipped_net_round_trip(shipped: Net) -> None:
    back = from_snakes(to_snakes(shipped))
    assert_same_structure(compile_net(back), compile_net(shipped))
    assert [p.label for p in back.places] == [p.label for p in shipped.places]


# ---------------------------------------------------------------------------------------------
# conversion limits and the compatibility shim


def test_coloured_nets_are_refused_with_a_reason() -> None:
    sn = snakes_nets()
    pn = sn.PetriNet("coloured")
    pn.add_place(sn.Place("p", [1, 2]))
    with pytest.raises(SnakesConversionError, match="coloured tokens"):
        from_snakes(pn)
    pn = sn.PetriNet("variables")
    pn.add_place(sn.Place("p", [sn.dot]))
    pn.add_transition(sn.Transition("t"))
    pn.add_input("p", "t", sn.Variable("x"))
    with pytest.raises(SnakesConversionError, match="not a black-token weight"):
        from_snakes(pn)


def test_plain_snakes_net_without_labels_converts() -> None:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        import snakes.nets as plain
    pn = plain.PetriNet("plain")
    pn.add_place(plain.Place("a", [plain.dot, plain.dot]))
    pn.add_place(plain.Place("b", []))
    pn.add_transition(plain.Transition("t"))
    pn.add_input("a", "t", plain.MultiArc([plain.Value(plain.dot)] * 2))
    pn.add_input("b", "t", plain.Inhibitor(plain.Value(plain.dot)))
    pn.add_output("b", "t", plain.Value(plain.dot))
    net = from_snakes(pn)
    t = net.transitions[0]
    assert (t.event, t.inputs, t.inhibit, t.outputs) == (None, {"a": 2}, {"b": 1}, {"b": 1})
    assert net.place("a").tokens == 2


def test_module_walker_without_impimporter_finds_snakes_modules() -> None:
    names = [name for name, _ in _iter_snakes_modules()]
    assert "snakes.nets" in names and "snakes.pnml" in names
    assert sys.version_info >= (3, 11)
