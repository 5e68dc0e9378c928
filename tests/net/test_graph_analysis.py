from __future__ import annotations

from collections import deque

import numpy as np
from hypothesis import HealthCheck, given, settings

from smartloc.net.compiled import CompiledNet
from smartloc.net.graph_analysis import analyze_graph, components, deadlock_states
from smartloc.net.reachability import ReachabilityGraph, explore
from tests.net.reach_helpers import make_net, random_nets


def _reach_from(g: ReachabilityGraph, start: int) -> set[int]:
    indptr, dst, _ = g.successors
    seen, queue = {start}, deque([start])
    while queue:
        s = queue.popleft()
        for d in dst[indptr[s] : indptr[s + 1]].tolist():
            if d not in seen:
                seen.add(d)
                queue.append(d)
    return seen


def test_deadlock_with_shortest_path() -> None:
    cnet = make_net(
        [{"id": "a", "tokens": 1}, {"id": "b"}, {"id": "c"}],
        [
            {"id": "ab", "in": ["a"], "out": ["b"]},
            {"id": "bc", "in": ["b"], "out": ["c"]},
            {"id": "ac", "in": ["a"], "out": ["c"]},
        ],
    )
    a = analyze_graph(explore(cnet))
    assert a.has_deadlock is True
    assert len(a.deadlocks) == 1
    assert a.deadlock_paths == (("ac",),)  # the shortest of the two ways to c
    assert a.live is False and a.reversible is False
    assert a.liveness == ("L1", "L1", "L1")
    assert a.home_states is not None and a.home_states.tolist() == a.deadlocks.tolist()


def test_live_reversible_ring() -> None:
    cnet = make_net(
        [{"id": f"p{i}", "tokens": 1 if i == 0 else 0} for i in range(4)],
        [{"id": f"t{i}", "in": [f"p{i}"], "out": [f"p{(i + 1) % 4}"]} for i in range(4)],
    )
    a = analyze_graph(explore(cnet))
    assert a.has_deadlock is False
    assert a.live is True and a.reversible is True
    assert a.liveness == ("L4",) * 4
    assert a.home_states is not None and len(a.home_states) == 4
    assert a.dead_transitions == ()
    assert a.safe is True and a.k_bound == 1


def test_dead_and_l1_transitions_and_home_cycle_without_the_initial_marking() -> None:
    # start -> loop of two markings; "never" needs a token that never comes.
    cnet = make_net(
        [{"id": "s", "tokens": 1}, {"id": "x"}, {"id": "y"}, {"id": "ghost"}],
        [
            {"id": "enter", "in": ["s"], "out": ["x"]},
            {"id": "xy", "in": ["x"], "out": ["y"]},
            {"id": "yx", "in": ["y"], "out": ["x"]},
            {"id": "never", "in": ["ghost"], "out": ["s"]},
        ],
    )
    g = explore(cnet)
    a = analyze_graph(g)
    assert a.liveness == ("L1", "L4", "L4", "L0")
    assert a.dead_transitions == ("never",)
    assert a.live is False and a.reversible is False and a.has_deadlock is False
    assert a.home_states is not None
    assert [g.marking_dict(int(s)) for s in sorted(a.home_states)] == [{"x": 1}, {"y": 1}]
    comps = components(g)
    assert comps.n_components == 2 and comps.terminal.sum() == 1


def test_two_terminal_components_mean_no_home_marking() -> None:
    cnet = make_net(
        [{"id": "s", "tokens": 1}, {"id": "l"}, {"id": "r"}],
        [
            {"id": "left", "in": ["s"], "out": ["l"]},
            {"id": "right", "in": ["s"], "out": ["r"]},
            {"id": "spin_l", "in": ["l"], "out": ["l"]},
            {"id": "spin_r", "in": ["r"], "out": ["r"]},
        ],
    )
    a = analyze_graph(explore(cnet))
    assert a.home_states is not None and len(a.home_states) == 0
    assert a.liveness == ("L1", "L1", "L1", "L1")
    assert a.has_deadlock is False


def test_partial_graph_gives_only_proved_verdicts() -> None:
    cnet = make_net(
        [{"id": f"p{i}", "tokens": 4 if i == 0 else 0} for i in range(5)],
        [{"id": f"t{i}", "in": [f"p{i}"], "out": [f"p{(i + 1) % 5}"]} for i in range(5)],
    )
    g = explore(cnet, max_states=5)
    a = analyze_graph(g)
    assert not a.complete
    assert a.live is None and a.reversible is None and a.has_deadlock is None
    assert a.dead_transitions is None and a.home_states is None
    assert a.safe is False  # 4 tokens in p0 is proof enough
    assert "L1" in a.liveness and None in a.liveness
    # Unexpanded states are not called deadlocks.
    assert len(deadlock_states(g)) == 0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets())
def test_verdicts_match_their_definitions(cnet: CompiledNet) -> None:
    g = explore(cnet)
    a = analyze_graph(g)
    reach = [_reach_from(g, s) for s in range(g.n_states)]
    enabling = [set(g.edge_src[g.edge_transition == t].tolist()) for t in range(len(g.transitions))]
    for t, level in enumerate(a.liveness):
        l4 = all(reach[s] & enabling[t] for s in range(g.n_states))
        expected = "L4" if l4 else ("L1" if enabling[t] else "L0")
        assert level == expected
    assert a.reversible == all(0 in r for r in reach)
    home = {h for h in range(g.n_states) if all(h in r for r in reach)}
    assert a.home_states is not None and set(a.home_states.tolist()) == home
    assert set(a.deadlocks.tolist()) == {s for s in range(g.n_states) if g.out_degree[s] == 0}
    assert a.k_bound == int(np.asarray(g.markings).max(initial=0))
