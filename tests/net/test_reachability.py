from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings

from smartloc.errors import UnboundedNetError
from smartloc.net import engine
from smartloc.net.compiled import CompiledNet
from smartloc.net.reachability import PackedLayout, ProgressInfo, explore, place_bounds
from tests.net.reach_helpers import (
    engine_graph,
    graph_sets,
    make_net,
    random_nets,
    snakes_markings,
    wide_nets,
)


def ring(n: int, tokens: int = 1) -> CompiledNet:
    places = [{"id": f"p{i}", "tokens": tokens if i == 0 else 0} for i in range(n)]
    transitions = [{"id": f"t{i}", "in": [f"p{i}"], "out": [f"p{(i + 1) % n}"]} for i in range(n)]
    return make_net(places, transitions)


def test_ring_with_two_tokens_has_all_distributions() -> None:
    g = explore(ring(3, tokens=2))
    # 2 tokens over 3 places: C(4, 2) = 6 markings; each marking enables one transition per
    # marked place.
    assert g.n_states == 6
    assert g.complete and g.stop_reason is None
    assert g.markings.shape == (6, 3)
    assert g.markings[0].tolist() == [2, 0, 0]
    assert g.max_tokens_place == 2 and g.max_tokens_marking == 2
    assert g.n_edges == sum(int(np.count_nonzero(row)) for row in g.markings)


def test_read_inhibitor_and_capacity_match_the_engine() -> None:
    cnet = make_net(
        [
            {"id": "a", "tokens": 2},
            {"id": "b", "capacity": 2},
            {"id": "c"},
            {"id": "guard", "tokens": 1},
        ],
        [
            {"id": "move", "in": ["a"], "out": ["b"], "read": ["guard"]},
            {"id": "drain", "in": ["b"], "out": ["c"], "inhibit": {"a": 1}},
            {"id": "flip", "in": ["guard"], "inhibit": {"c": 2}},
            {"id": "refill", "in": {"c": 2}, "out": {"a": 1, "b": 2}},
        ],
    )
    g = explore(cnet)
    ref_states, ref_edges = engine_graph(cnet)
    states, edges = graph_sets(g)
    assert states == ref_states
    assert sorted(edges) == sorted(ref_edges)
    assert g.max_tokens_per_place[cnet.place_index["b"]] <= 2


def test_paths_are_shortest_firing_sequences_that_reach_the_marking() -> None:
    cnet = ring(5)
    g = explore(cnet)
    for s in range(g.n_states):
        m = engine.initial_marking(cnet)
        path = g.path_names(s)
        for t in path:
            m = engine.fire(cnet, m, t)
        assert list(m) == g.marking(s).tolist()
        assert len(path) == s  # a ring: state s is s firings away
    assert g.path_to(0) == ()


def test_edges_sorted_by_source_and_csr_matches() -> None:
    g = explore(ring(4, tokens=2))
    assert np.all(np.diff(g.edge_src) >= 0)
    indptr, dst, tr = g.successors
    for s in range(g.n_states):
        sel = g.edge_src == s
        assert dst[indptr[s] : indptr[s + 1]].tolist() == g.edge_dst[sel].tolist()
        assert tr[indptr[s] : indptr[s + 1]].tolist() == g.edge_transition[sel].tolist()
    assert g.out_degree.sum() == g.n_edges


def test_index_of_and_marking_dict() -> None:
    g = explore(ring(3, tokens=2))
    s = g.index_of([0, 1, 1])
    assert s is not None and g.marking_dict(s) == {"p1": 1, "p2": 1}
    assert g.index_of([3, 0, 0]) is None
    assert g.index_of([1, 1]) is None


def test_max_states_stops_with_a_partial_answer_that_says_so() -> None:
    g = explore(ring(6, tokens=3), max_states=10)
    assert not g.complete and g.stop_reason == "max_states"
    assert g.n_states == 10
    assert g.n_expanded < g.n_states
    # Every stored edge is a real firing.
    cnet = ring(6, tokens=3)
    for s, t, d in zip(g.edge_src, g.edge_transition, g.edge_dst, strict=True):
        assert (
            list(engine.fire(cnet, g.marking(int(s)).tolist(), int(t)))
            == g.marking(int(d)).tolist()
        )


def test_time_budget_stops_cleanly() -> None:
    # 12 tokens on a 12-place ring: C(23, 11) = 1,352,078 states, far more than 0 s allows.
    g = explore(ring(12, tokens=12), time_budget=0.0)
    assert not g.complete and g.stop_reason == "time_budget"
    assert 0 < g.n_states < 1_352_078


def test_progress_reports_states_frontier_and_rate() -> None:
    seen: list[ProgressInfo] = []
    g = explore(ring(8, tokens=4), progress=seen.append)
    assert seen, "the final progress report is always made"
    last = seen[-1]
    assert last.states == g.n_states and last.edges == g.n_edges and last.frontier == 0
    assert last.rate > 0


def test_too_narrow_fields_are_widened_and_the_answer_stays_exact() -> None:
    cnet = ring(3, tokens=5)
    narrow = explore(cnet, bounds=[1, 1, 1])
    exact = explore(cnet)
    assert graph_sets(narrow)[0] == graph_sets(exact)[0]
    assert narrow.n_states == 21  # C(7, 2)
    assert int(narrow.layout.bits.min()) >= 3


def test_unbounded_net_is_refused_with_the_pumping_place() -> None:
    cnet = make_net(
        [{"id": "src", "tokens": 1}, {"id": "sink"}, {"id": "idle"}],
        [
            {"id": "produce", "in": ["src"], "out": ["src", "sink"]},
            {"id": "stop", "in": ["src"], "out": ["idle"]},
        ],
    )
    with pytest.raises(UnboundedNetError) as info:
        explore(cnet)
    assert [w[0] for w in info.value.witnesses] == ["sink"]
    assert info.value.witnesses[0][2] == ("produce",)
    assert "sink" in str(info.value)


def test_layout_packs_fields_without_straddling_words() -> None:
    layout = PackedLayout.from_bits([40, 30, 1, 63])
    assert layout.n_words == 3
    assert layout.word.tolist() == [0, 1, 1, 2]
    row = layout.pack([2**40 - 1, 5, 1, 2**63 - 1])
    assert layout.unpack(row[None, :]).tolist() == [[2**40 - 1, 5, 1, 2**63 - 1]]


def test_memory_per_state_is_a_few_words() -> None:
    g = explore(ring(20, tokens=1))
    assert g.packed.dtype == np.uint64 and g.packed.shape == (20, 1)
    assert g.markings.dtype == np.int8


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets())
def test_random_nets_with_extensions_match_the_engine(cnet: CompiledNet) -> None:
    g = explore(cnet)
    ref_states, ref_edges = engine_graph(cnet)
    states, edges = graph_sets(g)
    assert g.complete
    assert states == ref_states
    assert sorted(edges) == sorted(ref_edges)
    assert g.n_states == len(ref_states)  # no duplicates stored


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(inputs=True))
def test_random_nets_with_extensions_match_snakes_state_graph(cnet: CompiledNet) -> None:
    g = explore(cnet)
    assert graph_sets(g)[0] == snakes_markings(cnet)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(extensions=False, capacities=False, inputs=True))
def test_random_plain_nets_match_snakes_state_graph(cnet: CompiledNet) -> None:
    try:
        g = explore(cnet)
    except UnboundedNetError as exc:
        event("unbounded")
        # Check the witness: prefix then the pump, fired on the engine, grows the place.
        for place, prefix, pump, exact in exc.witnesses:
            if not exact:
                continue
            m = engine.initial_marking(cnet)
            for t in prefix:
                m = engine.fire(cnet, m, t)
            p = cnet.place_index[place]
            before = m[p]
            for _ in range(3):
                for t in pump:
                    m = engine.fire(cnet, m, t)
            assert m[p] >= before + 3
        return
    event("bounded")
    assert graph_sets(g)[0] == snakes_markings(cnet)


def test_degenerate_nets() -> None:
    empty = explore(make_net([], []))
    assert (empty.n_states, empty.n_edges, empty.markings.shape) == (1, 0, (1, 0))
    # A transition with no arcs is always enabled: one state with a self-loop.
    source_free = explore(make_net([], [{"id": "t"}]))
    assert (source_free.n_states, source_free.n_edges) == (1, 1)
    assert source_free.edge_dst.tolist() == [0]
    # Seventy tokens drained one by one: a 7-bit field, int8 markings.
    drain = explore(make_net([{"id": "a", "tokens": 70}], [{"id": "t", "in": {"a": 1}}]))
    assert drain.n_states == 71 and drain.max_tokens_place == 70
    assert drain.markings.dtype == np.int8 and int(drain.layout.bits[0]) == 7


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(wide_nets())
def test_multi_word_rows_match_the_engine(cnet: CompiledNet) -> None:
    # Size the fields by the capacities (the invariants would give one bit per place).
    g = explore(cnet, bounds=cnet.capacity)
    assert g.layout.n_words >= 2
    ref_states, ref_edges = engine_graph(cnet)
    states, edges = graph_sets(g)
    assert states == ref_states
    assert sorted(edges) == sorted(ref_edges)


def test_a_place_without_bound_gets_a_field_wide_enough_for_its_initial_tokens() -> None:
    # 'a' starts with 100 tokens and has no structural bound ('u' pumps 'b'); without the
    # Karp-Miller check its field must still hold 100, or the initial row would be corrupt.
    cnet = make_net(
        [{"id": "a", "tokens": 100}, {"id": "b"}],
        [
            {"id": "t", "in": ["a"], "out": ["b"]},
            {"id": "u", "in": ["b"], "out": ["a", "b"]},
        ],
    )
    g = explore(cnet, check_bounded=False, max_states=5)
    assert g.markings[0].tolist() == [100, 0]
    assert int(g.layout.bits[0]) == 7
    for s, t, d in zip(g.edge_src, g.edge_transition, g.edge_dst, strict=True):
        fired = engine.fire(cnet, g.marking(int(s)).tolist(), int(t))
        assert list(fired) == g.marking(int(d)).tolist()


def test_initial_capacity_must_be_positive() -> None:
    with pytest.raises(ValueError, match="initial_capacity"):
        explore(ring(3), initial_capacity=0)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets())
def test_place_bounds_equal_the_invariant_structural_bounds(cnet: CompiledNet) -> None:
    from smartloc.net.invariants import structural_bounds

    assert place_bounds(cnet).tolist() == structural_bounds(cnet).tolist()


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets())
def test_buffers_grown_from_one_state_give_the_same_graph(cnet: CompiledNet) -> None:
    # Every buffer and the hash table start for one state and regrow many times; the graph
    # (states in discovery order, edges, parents) must not depend on it.
    small = explore(cnet, initial_capacity=1)
    default = explore(cnet)
    assert np.array_equal(small.packed, default.packed)
    assert np.array_equal(small.edge_dst, default.edge_dst)
    assert np.array_equal(small.edge_transition, default.edge_transition)
    assert np.array_equal(small.parent_edge, default.parent_edge)
