from __future__ import annotations

import pytest
from hypothesis import HealthCheck, event, given, settings

from smartloc.net import engine
from smartloc.net.compiled import UNBOUNDED, CompiledNet, compile_net
from smartloc.net.coverability import OMEGA, karp_miller
from smartloc.net.pnml import load_pnml
from smartloc.net.reachability import explore
from tests.conftest import shared_file
from tests.net.reach_helpers import engine_graph, graph_sets, make_net, random_nets


def _pumps(cnet: CompiledNet, place: str, prefix: tuple[str, ...], pump: tuple[str, ...]) -> bool:
    m = engine.initial_marking(cnet)
    for t in prefix:
        m = engine.fire(cnet, m, t)
    p = cnet.place_index[place]
    before = m[p]
    for _ in range(4):
        for t in pump:
            m = engine.fire(cnet, m, t)
    return m[p] >= before + 4


def producer_consumer() -> CompiledNet:
    # The producer loops forever and fills the buffer; the consumer takes from it.
    return make_net(
        [{"id": "ready", "tokens": 1}, {"id": "buffer"}, {"id": "done"}],
        [
            {"id": "produce", "in": ["ready"], "out": ["ready", "buffer"]},
            {"id": "consume", "in": ["buffer"], "out": ["done"]},
        ],
    )


def test_unbounded_places_are_named_with_an_exact_pumping_sequence() -> None:
    cnet = producer_consumer()
    km = karp_miller(cnet)
    assert km.complete and km.bounded is False
    assert km.unbounded_places == ("buffer", "done")
    witnesses = {w.place: w for w in km.witnesses()}
    buffer = witnesses["buffer"]
    assert buffer.exact and buffer.prefix_names == () and buffer.pump_names == ("produce",)
    assert _pumps(cnet, "buffer", buffer.prefix_names, buffer.pump_names)
    assert km.max_tokens_per_place[cnet.place_index["buffer"]] == UNBOUNDED
    assert km.max_tokens_per_place[cnet.place_index["ready"]] == 1


def test_a_witness_through_an_omega_marking_is_marked_inexact() -> None:
    km = karp_miller(producer_consumer())
    done = {w.place: w for w in km.witnesses()}["done"]
    # "done" grows by consuming from the already unbounded buffer.
    assert not done.exact
    assert done.pump_names[-1] == "consume"


def test_bounded_net_graph_is_the_reachability_graph() -> None:
    cnet = make_net(
        [{"id": "a", "tokens": 2}, {"id": "b"}],
        [
            {"id": "ab", "in": ["a"], "out": ["b"]},
            {"id": "ba", "in": ["b"], "out": ["a"]},
        ],
    )
    km = karp_miller(cnet)
    assert km.bounded is True
    assert all(OMEGA not in m for m in km.markings)
    assert set(km.markings) == graph_sets(explore(cnet))[0]
    assert len(km.edges) == explore(cnet).n_edges


def test_capacity_places_are_never_accelerated() -> None:
    cnet = make_net(
        [{"id": "ready", "tokens": 1}, {"id": "buffer", "capacity": 3}],
        [{"id": "produce", "in": ["ready"], "out": ["ready", "buffer"]}],
    )
    km = karp_miller(cnet)
    assert km.bounded is True
    assert len(km.markings) == 4


def test_budget_stops_without_a_verdict() -> None:
    ring = make_net(
        [{"id": f"p{i}", "tokens": 3 if i == 0 else 0} for i in range(6)],
        [{"id": f"t{i}", "in": [f"p{i}"], "out": [f"p{(i + 1) % 6}"]} for i in range(6)],
    )
    km = karp_miller(ring, max_nodes=5)
    assert not km.complete and km.stop_reason == "max_nodes"
    assert km.bounded is None
    assert len(km.markings) <= 5


@pytest.mark.parametrize(
    ("model", "states"), [("Eratosthenes-PT-010", 32), ("HouseConstruction-PT-00002", 1501)]
)
def test_mcc_nets_without_structural_bounds_are_proved_bounded(model: str, states: int) -> None:
    cnet = compile_net(load_pnml(shared_file(f"pnml/{model}/model.pnml")))
    km = karp_miller(cnet)
    assert km.bounded is True
    assert len(km.markings) == states


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(extensions=False, capacities=False))
def test_verdict_agrees_with_an_exhaustive_search(cnet: CompiledNet) -> None:
    km = karp_miller(cnet)
    assert km.complete
    if km.bounded:
        event("bounded")
        states, _ = engine_graph(cnet)
        assert set(km.markings) == states
        return
    event("unbounded")
    for w in km.witnesses():
        if w.exact:
            assert _pumps(cnet, w.place, w.prefix_names, w.pump_names)
    # An unbounded net has infinitely many reachable markings: a search capped at 3000 of
    # them runs out.
    with pytest.raises(AssertionError, match="exceeded its limit"):
        engine_graph(cnet, limit=3000)


def test_a_covering_that_needs_omega_tokens_is_not_called_exact() -> None:
    # Found by hypothesis: t0 needs two p2, t1 gives one back per round. After t0 t1 the
    # marking (p2=1, p3=1) does not cover the initial (p2=2, p3=0); it only does once p2 is ω.
    cnet = make_net(
        [{"id": "p2", "tokens": 2}, {"id": "p3"}],
        [
            {"id": "t0", "in": {"p2": 2}, "out": ["p3"]},
            {"id": "t1", "in": ["p3"], "out": ["p2", "p3"]},
        ],
    )
    witnesses = {w.place: w for w in karp_miller(cnet).witnesses()}
    assert witnesses["p2"].exact and _pumps(cnet, "p2", ("t0",), ("t1",))
    assert not witnesses["p3"].exact
