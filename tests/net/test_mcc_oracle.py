"""The MCC models of ../shared/data/pnml reproduce the contest's numbers exactly.

Models above 10^5 states (SharedMemory-PT-000010) run only in ``smartloc bench reach``.
"""

from __future__ import annotations

import csv
from functools import cache

import numpy as np
import pytest

from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.graph_analysis import GraphAnalysis, analyze_graph
from smartloc.net.invariants import p_invariants
from smartloc.net.pnml import load_pnml
from smartloc.net.reachability import ReachabilityGraph, explore
from tests.conftest import SHARED_DATA, shared_file

CI_STATE_LIMIT = 100_000

#: Verdicts of GenericPropertiesVerdict.xml that are not about this P/T net. The first two say
#: so in their own explanation; the third has "No explanation", and the test below proves the
#: P/T net reversible independently (every state reaches the initial one, by a backward search
#: over the edges, on a graph whose state and edge counts equal the oracle's).
ORACLE_NOT_ABOUT_THIS_PT_NET = {
    ("DatabaseWithMutex-PT-02", "safe"): "false for the colored net, true for its P/T unfolding",
    ("TokenRing-PT-005", "live"): "true in the colored version, false in the P/T unfolding",
    ("SimpleLoadBal-PT-02", "reversible"): "family verdict, no explanation",
}


def _expected_rows() -> list[dict[str, str]]:
    path = SHARED_DATA / "pnml" / "expected.csv"
    if not path.exists():
        return []
    with path.open(encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


ROWS = _expected_rows()
SMALL = [r for r in ROWS if int(r["states"]) <= CI_STATE_LIMIT]
DEADLOCKING = [r for r in SMALL if r["deadlock"] == "true"]


@cache
def _graph(model: str) -> tuple[CompiledNet, ReachabilityGraph]:
    cnet = compile_net(load_pnml(shared_file(f"pnml/{model}/model.pnml")))
    return cnet, explore(cnet)


@cache
def _analysis(model: str) -> GraphAnalysis:
    return analyze_graph(_graph(model)[1])


def _verdict(value: bool | None) -> str:
    return "unknown" if value is None else str(value).lower()


def test_the_oracle_table_is_there() -> None:
    shared_file("pnml/expected.csv")
    assert len(ROWS) == 20
    assert len(SMALL) == 19


@pytest.mark.parametrize("row", SMALL, ids=[r["model"] for r in SMALL])
def test_state_space_numbers_are_exact(row: dict[str, str]) -> None:
    _, g = _graph(row["model"])
    assert g.complete
    assert g.n_states == int(row["states"])
    assert g.n_edges == int(row["transitions"])
    assert g.max_tokens_place == int(row["max_token_in_place"])
    assert g.max_tokens_marking == int(row["max_token_per_marking"])
    # No marking is stored twice.
    assert len(np.unique(g.packed, axis=0)) == g.n_states


@pytest.mark.parametrize("row", SMALL, ids=[r["model"] for r in SMALL])
def test_verdicts_match_the_oracle(row: dict[str, str]) -> None:
    a = _analysis(row["model"])
    got = {
        "deadlock": a.has_deadlock,
        "safe": a.safe,
        "live": a.live,
        "reversible": a.reversible,
    }
    for key, value in got.items():
        if row[key] == "unknown":
            continue
        if (row["model"], key) in ORACLE_NOT_ABOUT_THIS_PT_NET:
            assert _verdict(value) != row[key]
            continue
        assert _verdict(value) == row[key], key


def test_simpleloadbal_is_reversible_by_a_backward_search() -> None:
    _, g = _graph("SimpleLoadBal-PT-02")
    preds: dict[int, list[int]] = {}
    for s, d in zip(g.edge_src.tolist(), g.edge_dst.tolist(), strict=True):
        preds.setdefault(d, []).append(s)
    seen, stack = {0}, [0]
    while stack:
        for s in preds.get(stack.pop(), []):
            if s not in seen:
                seen.add(s)
                stack.append(s)
    assert len(seen) == g.n_states == 832


@pytest.mark.parametrize(
    "model", ["Philosophers-PT-000005", "Railroad-PT-005", "FMS-PT-00002", "ERK-PT-000010"]
)
def test_every_reachable_marking_satisfies_every_p_invariant(model: str) -> None:
    cnet, g = _graph(model)
    invariants = p_invariants(cnet)
    assert invariants
    markings = g.markings.astype(np.int64)
    for inv in invariants:
        y = np.zeros(cnet.n_places, dtype=np.int64)
        for p, w in inv.weights.items():
            y[cnet.place_index[p]] = w
        assert np.all(markings @ y == inv.constant), inv.equation()


@pytest.mark.parametrize("row", DEADLOCKING, ids=[r["model"] for r in DEADLOCKING])
def test_deadlock_paths_fire_to_a_dead_marking(row: dict[str, str]) -> None:
    from smartloc.net import engine

    cnet, g = _graph(row["model"])
    a = _analysis(row["model"])
    assert len(a.deadlocks) > 0
    for s, path in list(zip(a.deadlocks, a.deadlock_paths, strict=True))[:3]:
        m = engine.initial_marking(cnet)
        for t in path:
            m = engine.fire(cnet, m, t)
        assert list(m) == g.marking(int(s)).tolist()
        assert engine.enabled(cnet, m) == ()
