"""The 20 Model Checking Contest models load with the right structure and round-trip.

The reference counts come from the raw files by plain regular expressions, independently of the
reader; the models' folder names name the models.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from defusedxml import ElementTree as DefusedET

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


def _reference_structure(raw: bytes) -> tuple[dict[str, int], set[str], dict[tuple[str, str], int]]:
    """Markings, transitions and arc weights read by a second, independent parser."""
    root = DefusedET.fromstring(raw)
    ns = "{http://www.pnml.org/version-2009/grammar/pnml}"
    marking = {}
    for place in root.iter(f"{ns}place"):
        text = place.findtext(f"{ns}initialMarking/{ns}text")
        marking[place.get("id")] = int(text) if text is not None else 0
    transitions = {t.get("id") for t in root.iter(f"{ns}transition")}
    arcs = {}
    for arc in root.iter(f"{ns}arc"):
        weight = arc.findtext(f"{ns}inscription/{ns}text")
        arcs[(arc.get("source"), arc.get("target"))] = int(weight) if weight is not None else 1
    return marking, transitions, arcs


@pytest.mark.parametrize("name", MODELS)
def test_model_matches_an_independent_parse(name: str) -> None:
    path = _model(name)
    marking, transitions, arcs = _reference_structure(path.read_bytes())
    net = read_pnml(path).net
    assert {p.id: p.tokens for p in net.places} == marking
    assert set(net.transition_ids) == transitions
    got = {(p, t.id): w for t in net.transitions for p, w in t.inputs.items()}
    got |= {(t.id, p): w for t in net.transitions for p, w in t.outputs.items()}
    assert got == arcs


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
