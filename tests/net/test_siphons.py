from __future__ import annotations

from itertools import combinations

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from smartloc.errors import AnalysisLimitError
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.graph_analysis import analyze_graph
from smartloc.net.pnml import load_pnml
from smartloc.net.reachability import explore
from smartloc.net.siphons import (
    is_siphon,
    is_trap,
    maximal_trap_in,
    minimal_siphons,
    minimal_traps,
    siphon_report,
)
from tests.conftest import shared_file
from tests.net.reach_helpers import make_net, random_nets


def brute_force_minimal(cnet: CompiledNet, test: object) -> set[frozenset[str]]:
    sets = [
        frozenset(c)
        for k in range(1, cnet.n_places + 1)
        for c in combinations(cnet.places, k)
        if test(cnet, list(c))  # type: ignore[operator]
    ]
    return {s for s in sets if not any(o < s for o in sets)}


def test_mutex_siphons_and_traps() -> None:
    cnet = make_net(
        [
            {"id": "idle_a", "tokens": 1},
            {"id": "crit_a"},
            {"id": "idle_b", "tokens": 1},
            {"id": "crit_b"},
            {"id": "lock", "tokens": 1},
        ],
        [
            {"id": "enter_a", "in": ["idle_a", "lock"], "out": ["crit_a"]},
            {"id": "leave_a", "in": ["crit_a"], "out": ["idle_a", "lock"]},
            {"id": "enter_b", "in": ["idle_b", "lock"], "out": ["crit_b"]},
            {"id": "leave_b", "in": ["crit_b"], "out": ["idle_b", "lock"]},
        ],
    )
    report = siphon_report(cnet)
    expected = {("idle_a", "crit_a"), ("idle_b", "crit_b"), ("crit_a", "crit_b", "lock")}
    assert set(report.siphons) == expected
    assert set(report.traps) == expected  # P-invariant supports are both
    assert report.unmarked_siphons == ()
    assert report.ordinary and report.commoner and report.deadlock_free_by_commoner


def test_philosophers_have_a_siphon_that_empties() -> None:
    cnet = compile_net(load_pnml(shared_file("pnml/Philosophers-PT-000005/model.pnml")))
    report = siphon_report(cnet)
    # The net deadlocks, so Commoner's condition must fail on this ordinary net.
    assert report.ordinary and not report.commoner
    assert report.siphons_without_marked_trap
    for s in report.siphons:
        assert is_siphon(cnet, list(s))


def test_read_arc_covered_by_an_input_is_not_a_self_loop() -> None:
    cnet = make_net(
        [{"id": "a", "tokens": 1}, {"id": "b"}],
        [{"id": "t", "in": ["a"], "read": ["a"], "out": ["b"]}],
    )
    assert not is_trap(cnet, ["a"])  # t takes from a and gives nothing back
    assert maximal_trap_in(cnet, ["a"]) == ()
    assert is_trap(cnet, ["a", "b"]) and is_trap(cnet, ["b"])
    assert is_siphon(cnet, ["a"])


def test_extensions_are_refused() -> None:
    cnet = make_net([{"id": "a", "capacity": 2}], [{"id": "t", "out": ["a"]}])
    with pytest.raises(AnalysisLimitError, match="inhibitor arcs or capacities"):
        siphon_report(cnet)


def test_search_budget_is_a_clear_error() -> None:
    cnet = compile_net(load_pnml(shared_file("pnml/Philosophers-PT-000010/model.pnml")))
    with pytest.raises(AnalysisLimitError, match="--no-siphons"):
        minimal_siphons(cnet, max_nodes=3)


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(capacities=False))
def test_minimal_sets_equal_a_brute_force_enumeration(cnet: CompiledNet) -> None:
    assert set(map(frozenset, minimal_siphons(cnet))) == brute_force_minimal(cnet, is_siphon)
    assert set(map(frozenset, minimal_traps(cnet))) == brute_force_minimal(cnet, is_trap)


@st.composite
def ordinary_marked_nets(draw: st.DrawFn) -> CompiledNet:
    """Ordinary nets whose places all start marked (so many of them meet Commoner)."""
    names = [f"p{i}" for i in range(draw(st.integers(2, 5)))]
    places = [{"id": n, "tokens": 1} for n in names]
    some = st.lists(st.sampled_from(names), min_size=1, max_size=2, unique=True)
    transitions = [
        {"id": f"t{i}", "in": draw(some), "out": draw(some)} for i in range(draw(st.integers(1, 5)))
    ]
    return make_net(places, transitions)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(random_nets(capacities=False, extensions=False), ordinary_marked_nets()))
def test_commoner_implies_no_deadlock_on_ordinary_nets(cnet: CompiledNet) -> None:
    from smartloc.errors import UnboundedNetError

    report = siphon_report(cnet)
    for s in report.traps:
        trap = maximal_trap_in(cnet, list(s))
        assert set(trap) == set(s)  # a trap is its own maximal trap
    if not report.deadlock_free_by_commoner:
        event("Commoner's condition fails")
        return
    try:
        graph = explore(cnet)
    except UnboundedNetError:
        event("Commoner's condition holds, unbounded")
        return
    event("Commoner's condition holds, graph checked")
    assert analyze_graph(graph).has_deadlock is False


FAST_MCC = [
    "ERK-PT-000001",
    "Eratosthenes-PT-010",
    "ResAllocation-PT-R003C003",
    "CircadianClock-PT-000001",
    "DatabaseWithMutex-PT-02",
    "CircularTrains-PT-012",
    "Philosophers-PT-000005",
    "RwMutex-PT-r0010w0010",
    "HouseConstruction-PT-00002",
    "SharedMemory-PT-000005",
    "FMS-PT-00002",
    "Philosophers-PT-000010",
    "SharedMemory-PT-000010",
]


@pytest.mark.parametrize("model", FAST_MCC)
def test_commoner_agrees_with_the_mcc_deadlock_oracle(model: str) -> None:
    import csv

    with shared_file("pnml/expected.csv").open(encoding="utf-8", newline="") as fh:
        oracle = {r["model"]: r for r in csv.DictReader(fh)}[model]
    cnet = compile_net(load_pnml(shared_file(f"pnml/{model}/model.pnml")))
    report = siphon_report(cnet)
    for s in report.siphons:
        assert is_siphon(cnet, list(s))
    for t in report.traps:
        assert is_trap(cnet, list(t))
    if report.deadlock_free_by_commoner:
        assert oracle["deadlock"] in ("false", "unknown")
    if oracle["deadlock"] == "true":
        assert not report.commoner
