"""The 20 Model Checking Contest models load with the right structure and round-trip.

The reference counts come from the raw files by plain regular expressions, independently of the
reader; the models' folder names name the models.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from smartloc.net.pnml import dump_pnml, parse_pnml, read_pnml
from tests.conftest import SHARED_DATA, shared_file

MODELS = sorted(path.parent.name for path in (SHARED_DATA / "pnml").glob("*/model.pnml")) or [
    "ERK-PT-000001"
]

_PLACE = re.compile(rb"<place[\s/>]")
_TRANSITION = re.compile(rb"<transition[\s/>]")
_ARC = re.compile(rb"<arc[\s/>]")
_MARKING = re.compile(
    rb"<initialMarking>(?:(?!</initialMarking>).)*?<text>\s*(\d+)\s*</text>", re.S
)
_INSCRIPTION = re.compile(rb"<inscription>(?:(?!</inscription>).)*?<text>\s*(\d+)\s*</text>", re.S)


def _model(name: str) -> Path:
    return shared_file(f"pnml/{name}/model.pnml")


def test_all_twenty_models_are_present() -> None:
    shared_file("pnml/expected.csv")
    assert len(MODELS) == 20


@pytest.mark.parametrize("name", MODELS)
def test_model_structure_matches_the_file(name: str) -> None:
    path = _model(name)
    raw = path.read_bytes()
    doc = read_pnml(path)
    net = doc.net
    assert doc.dialect == "pnml-ptnet"
    assert net.name == name
    assert len(net.places) == len(_PLACE.findall(raw))
    assert len(net.transitions) == len(_TRANSITION.findall(raw))
    n_arcs = sum(len(t.inputs) + len(t.outputs) for t in net.transitions)
    assert n_arcs == len(_ARC.findall(raw))
    assert sum(p.tokens for p in net.places) == sum(int(m) for m in _MARKING.findall(raw))
    weights = [int(w) for w in _INSCRIPTION.findall(raw)]
    total_weight = sum(
        w for t in net.transitions for w in (*t.inputs.values(), *t.outputs.values())
    )
    # Arcs without an inscription weigh 1 (the standard's default).
    assert total_weight == sum(weights) + (n_arcs - len(weights))
    # Plain P/T models: no smartloc extension appears out of nowhere.
    assert all(t.event is None and not t.read and not t.inhibit for t in net.transitions)
    assert all(p.capacity is None for p in net.places)


@pytest.mark.parametrize("name", MODELS)
def test_model_round_trips_through_the_writer(name: str) -> None:
    net = read_pnml(_model(name)).net
    text = dump_pnml(net)
    again = parse_pnml(text.encode("utf-8"), f"{name}-rewritten.pnml").net
    assert again == net
    # The written file is stable: writing the re-read net gives the same text.
    assert dump_pnml(again) == text


def test_known_initial_marking_of_erk() -> None:
    net = read_pnml(_model("ERK-PT-000001")).net
    assert net.initial_tokens() == {
        "Raf1Star": 1,
        "RKIP": 1,
        "MEKPP": 1,
        "ERK": 1,
        "RP": 1,
    }
