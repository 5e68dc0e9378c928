"""A count that is not a number gets a hint in the file's own dialect (PIPE, Jarp, standard)."""

from __future__ import annotations

import pytest

from smartloc.errors import NetFileError
from smartloc.net.pnml import PNML_NAMESPACE, PTNET_TYPE, parse_pnml


def _net(net_type: str, marking: str, *, namespace: bool) -> bytes:
    ns = f' xmlns="{PNML_NAMESPACE}"' if namespace else ""
    return (
        f'<?xml version="1.0"?>\n<pnml{ns}>\n<net id="n" type="{net_type}">\n'
        f'<place id="p1"><initialMarking>{marking}</initialMarking></place>\n'
        '<transition id="t1"/>\n<arc id="a1" source="p1" target="t1"/>\n</net>\n</pnml>\n'
    ).encode()


@pytest.mark.parametrize(
    ("net_type", "marking", "namespace", "example"),
    [
        (PTNET_TYPE, "<text>two</text>", True, "<text>1</text>"),
        (PTNET_TYPE, "two", True, "<text>1</text>"),
        ("P/T net", "<value>Default,two</value>", False, "<value>Default,1</value>"),
        ("P/T net", "<value>Black,x</value>", False, "<value>Black,1</value>"),
        ("PTNet", "<value>two</value>", False, "<value>1</value>"),
    ],
)
def test_the_hint_writes_the_count_the_way_the_file_does(
    net_type: str, marking: str, namespace: bool, example: str
) -> None:
    with pytest.raises(NetFileError) as info:
        parse_pnml(_net(net_type, marking, namespace=namespace), "edited.xml")
    (diag,) = info.value.diagnostics
    assert diag.element == "p1" and diag.line == 4
    assert "is not a whole number" in diag.message
    assert diag.hint == f"write a whole number of at least 0, e.g. {example}"


def test_a_good_pipe_marking_still_reads() -> None:
    doc = parse_pnml(_net("P/T net", "<value>Default,2</value>", namespace=False), "ok.xml")
    assert doc.dialect == "pipe"
    assert doc.net.places[0].tokens == 2
