"""dump_net_yaml folds a long description over lines an editor shows (and reads it back)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.net.io import load_net
from smartloc.net.model import Net
from smartloc.net.yaml_io import dump_net_yaml, parse_net_yaml
from tests.conftest import REPO


def _net(description: str) -> Net:
    return Net.model_validate(
        {
            "format": 1,
            "name": "n",
            "description": description,
            "places": [{"id": "p", "tokens": 1}],
            "transitions": [{"id": "t", "event": "E", "in": ["p"], "out": ["p"]}],
        }
    )


def test_the_shipped_nets_description_is_folded_and_reads_back() -> None:
    net = load_net(REPO / "nets" / "smart_localization.yaml")
    text = dump_net_yaml(net, schema=None)
    assert "description: >-\n" in text
    block = text.split("description: >-\n", 1)[1].split("places:", 1)[0].splitlines()
    assert len(block) > 3 and max(len(line) for line in block) <= 96
    assert parse_net_yaml(text).description == net.description


def test_a_short_description_stays_on_its_line() -> None:
    assert "description: A small net.\n" in dump_net_yaml(_net("A small net."), schema=None)


def test_a_description_folding_would_change_stays_one_quoted_line() -> None:
    tricky = "two  spaces " * 12 + "end "  # double and trailing spaces do not survive folding
    text = dump_net_yaml(_net(tricky), schema=None)
    assert ">-" not in text
    assert parse_net_yaml(text).description == tricky


@settings(max_examples=60, deadline=None)
@given(st.text(min_size=0, max_size=300).filter(lambda s: s.strip() == s and s != ""))
def test_any_description_reads_back_exactly(description: str) -> None:
    net = _net(description)
    assert parse_net_yaml(dump_net_yaml(net, schema=None)).description == description
