from __future__ import annotations

from itertools import combinations
from math import gcd

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from smartloc.errors import AnalysisLimitError
from smartloc.net.compiled import UNBOUNDED, CompiledNet, compile_net
from smartloc.net.invariants import (
    Invariant,
    incidence_matrix,
    p_invariants,
    structural_bounds,
    t_invariants,
)
from smartloc.net.pnml import load_pnml
from smartloc.net.reachability import explore
from tests.conftest import shared_file
from tests.net.reach_helpers import make_net, random_nets


def brute_force_minimal_supports(matrix: np.ndarray) -> set[frozenset[int]]:
    """Supports of the minimal semi-positive solutions of ``y^T A = 0``, by enumeration.

    A support ``S`` is minimal exactly when the solutions restricted to ``S`` form a line
    (null space of dimension 1) spanned by a vector with no zero and one sign.
    """
    n = matrix.shape[0]
    out = set()
    for k in range(1, n + 1):
        for subset in combinations(range(n), k):
            sub = matrix[list(subset)].astype(float)  # (k, m)
            rank = np.linalg.matrix_rank(sub.T) if sub.size else 0
            if k - rank != 1:
                continue
            _, _, vt = np.linalg.svd(sub.T if sub.shape[1] else np.zeros((1, k)))
            y = vt[-1]
            if np.all(y > 1e-9) or np.all(y < -1e-9):
                out.add(frozenset(subset))
    return out


def _vector(inv: Invariant, names: tuple[str, ...]) -> np.ndarray:
    index = {n: i for i, n in enumerate(names)}
    y = np.zeros(len(names), dtype=np.int64)
    for name, w in inv.weights.items():
        y[index[name]] = w
    return y


def test_equations_are_readable() -> None:
    cnet = make_net(
        [{"id": "P1", "tokens": 1}, {"id": "P2"}, {"id": "P3"}],
        [
            {"id": "t1", "in": ["P1"], "out": {"P3": 1}},
            {"id": "t2", "in": {"P3": 1}, "out": ["P1"]},
            {"id": "t3", "in": {"P2": 2}, "out": ["P3"]},
            {"id": "t4", "in": ["P3"], "out": {"P2": 2}},
        ],
    )
    invs = p_invariants(cnet)
    # t1/t2 move one token between P1 and P3, t3/t4 trade two P2 tokens for one P3 token.
    assert [i.equation() for i in invs] == ["2*P1 + P2 + 2*P3 = 2"]
    assert invs[0].to_dict()["constant"] == 2
    assert [i.equation() for i in t_invariants(cnet)] == ["t1 + t2", "t3 + t4"]


def test_philosophers_invariants() -> None:
    cnet = compile_net(load_pnml(shared_file("pnml/Philosophers-PT-000005/model.pnml")))
    invs = p_invariants(cnet)
    # One per philosopher (think/catch/eat states) and one per fork.
    assert len(invs) == 10
    assert all(inv.constant == 1 for inv in invs)
    assert all(set(inv.weights.values()) == {1} for inv in invs)
    bounds = structural_bounds(cnet, invs)
    assert bounds.tolist() == [1] * cnet.n_places


def test_tableau_limit_is_a_clear_error() -> None:
    cnet = compile_net(load_pnml(shared_file("pnml/CircularTrains-PT-024/model.pnml")))
    with pytest.raises(AnalysisLimitError, match="--max-invariant-rows"):
        p_invariants(cnet, max_rows=50)


def test_capacity_bounds_a_place_no_invariant_covers() -> None:
    cnet = make_net(
        [{"id": "src", "tokens": 1}, {"id": "box", "capacity": 4}, {"id": "log"}, {"id": "idle"}],
        [{"id": "put", "in": ["src"], "out": ["src", "box", "log"]}],
    )
    bounds = structural_bounds(cnet, p_invariants(cnet))
    # src: invariant src = 1; box: its capacity; log: nothing bounds it; idle: no arc, 0.
    assert bounds.tolist() == [1, 4, UNBOUNDED, 0]


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets(extensions=False, capacities=False))
def test_p_and_t_invariants_are_the_minimal_supports(cnet: CompiledNet) -> None:
    c = incidence_matrix(cnet)
    for kind, matrix, names, compute in (
        ("P", c, cnet.places, p_invariants),
        ("T", c.T, cnet.transitions, t_invariants),
    ):
        invs = compute(cnet)
        supports = set()
        for inv in invs:
            assert inv.kind == kind
            y = _vector(inv, names)
            assert np.all(y >= 0) and np.any(y > 0)
            assert np.all(y @ matrix == 0)
            assert gcd(*y.tolist()) == 1
            supports.add(frozenset(np.flatnonzero(y).tolist()))
        assert len(supports) == len(invs)
        assert supports == brute_force_minimal_supports(matrix)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_nets())
def test_reachable_markings_satisfy_invariants_and_structural_bounds(cnet: CompiledNet) -> None:
    invs = p_invariants(cnet)
    g = explore(cnet)
    markings = g.markings.astype(np.int64)
    for inv in invs:
        assert np.all(markings @ _vector(inv, cnet.places) == inv.constant)
    bounds = structural_bounds(cnet, invs)
    assert np.all(markings.max(axis=0) <= bounds)
