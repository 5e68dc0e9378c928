"""Buffer and hash-table growth on MCC models far bigger than the first allocation.

The exploration sizes its buffers for :data:`~smartloc.net.reachability.DEFAULT_INITIAL_CAPACITY`
states and doubles them as the graph grows; these models (up to 47,047 states) regrow them many
times, and the counts must still equal the contest's oracle (``expected.csv``).
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from smartloc.net.compiled import compile_net
from smartloc.net.invariants import p_invariant_matrix, p_invariants, structural_bounds
from smartloc.net.pnml import load_pnml
from smartloc.net.reachability import DEFAULT_INITIAL_CAPACITY, explore, place_bounds
from tests.conftest import shared_file

#: Models of a few thousand to tens of thousands of states, from one to three words a row.
MODELS = ("SharedMemory-PT-000005", "FMS-PT-00002", "Dekker-PT-010", "ERK-PT-000010")


def _oracle() -> dict[str, dict[str, str]]:
    with shared_file("pnml/expected.csv").open(encoding="utf-8", newline="") as fh:
        return {row["model"]: row for row in csv.DictReader(fh)}


@pytest.mark.parametrize("model", MODELS)
def test_growth_from_a_small_first_allocation_keeps_the_oracle_counts(model: str) -> None:
    row = _oracle()[model]
    assert int(row["states"]) > DEFAULT_INITIAL_CAPACITY
    cnet = compile_net(load_pnml(shared_file(f"pnml/{model}/model.pnml")))
    for capacity in (16, DEFAULT_INITIAL_CAPACITY):
        g = explore(cnet, initial_capacity=capacity)
        assert g.complete
        assert (g.n_states, g.n_edges) == (int(row["states"]), int(row["transitions"]))
        assert len(np.unique(g.packed, axis=0)) == g.n_states
        assert g.max_tokens_place == int(row["max_token_in_place"])


@pytest.mark.parametrize("model", MODELS)
def test_place_bounds_equal_structural_bounds_on_mcc_models(model: str) -> None:
    cnet = compile_net(load_pnml(shared_file(f"pnml/{model}/model.pnml")))
    assert place_bounds(cnet).tolist() == structural_bounds(cnet).tolist()
    # The matrix place_bounds reads holds p_invariants' weights, row for row.
    weights = p_invariant_matrix(cnet)
    invariants = p_invariants(cnet)
    assert weights.shape == (len(invariants), cnet.n_places)
    for row, inv in zip(weights, invariants, strict=True):
        assert {cnet.places[i]: int(row[i]) for i in np.flatnonzero(row)} == inv.weights
