"""The PNML reader and writer: grammar, dialects, references, errors and smartloc extensions."""

from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import NetFileError
from smartloc.net.model import Net, Place, Property, Transition
from smartloc.net.pnml import (
    PNML_NAMESPACE,
    PTNET_TYPE,
    dump_pnml,
    layout,
    load_pnml,
    parse_pnml,
    read_pnml,
)
from tests.conftest import REPO, shared_file


def _doc(body: str, *, net_extra: str = "", net_type: str = PTNET_TYPE) -> bytes:
    return (
        f'<?xml version="1.0"?>\n<pnml xmlns="{PNML_NAMESPACE}">\n'
        f'<net id="n" type="{net_type}">{net_extra}\n'
        f"{body}\n</net>\n</pnml>\n"
    ).encode()


def _error(data: bytes, **kwargs: object) -> NetFileError:
    with pytest.raises(NetFileError) as info:
        parse_pnml(data, "t.pnml", **kwargs)  # type: ignore[arg-type]
    return info.value


def _messages(err: NetFileError) -> list[str]:
    return [d.message for d in err.diagnostics]


SIMPLE = """<page id="g">
<place id="p1"><name><text>start</text></name><initialMarking><text>2</text></initialMarking>
</place>
<place id="p2"/>
<transition id="t1"><name><text>move</text></name></transition>
<arc id="a1" source="p1" target="t1"><inscription><text>2</text></inscription></arc>
<arc id="a2" source="t1" target="p2"/>
</page>"""


# ------------------------------------------------------------------------- the standard grammar


def test_standard_net_is_read() -> None:
    doc = parse_pnml(_doc(SIMPLE), "t.pnml")
    net = doc.net
    assert doc.dialect == "pnml-ptnet"
    assert net.name == ""  # no <name>: the id "n" is not a name
    assert net.places == (Place(id="p1", label="start", tokens=2), Place(id="p2"))
    (t,) = net.transitions
    assert (t.id, t.label, t.inputs, t.outputs, t.event) == (
        "t1",
        "move",
        {"p1": 2},
        {"p2": 1},
        None,
    )
    assert doc.positions["p1"][0] == 5 and doc.positions["a1"][0] == 9


def test_net_name_is_the_name_label_or_the_file_stem(tmp_path: Path) -> None:
    net = parse_pnml(_doc(SIMPLE, net_extra="<name><text> Model </text></name>"), "t").net
    assert net.name == "Model"
    path = tmp_path / "my_model.pnml"
    path.write_bytes(_doc(SIMPLE))
    assert load_pnml(path).name == "my_model"
    nameless = Net(format=1, places=(Place(id="P1"),))
    assert parse_pnml(dump_pnml(nameless).encode(), "t").net == nameless


def test_nested_pages_are_flattened_in_document_order() -> None:
    body = """<page id="g1"><place id="a"/>
      <page id="g2"><place id="b"><initialMarking><text>1</text></initialMarking></place>
        <page id="g3"><transition id="t"/></page></page>
      <place id="c"/></page>
      <page id="g4"><arc id="x" source="b" target="t"/><arc id="y" source="t" target="c"/></page>"""
    net = parse_pnml(_doc(body), "t").net
    assert net.place_ids == ("a", "b", "c")
    assert net.transition("t").inputs == {"b": 1}
    assert net.transition("t").outputs == {"c": 1}


def test_reference_chains_resolve_to_the_real_place_and_transition() -> None:
    body = """<page id="g1"><place id="p"><initialMarking><text>1</text></initialMarking></place>
      <transition id="t"/><place id="q"/></page>
      <page id="g2"><referencePlace id="r1" ref="p"/><referencePlace id="r2" ref="r1"/>
      <referenceTransition id="rt" ref="t"/>
      <arc id="a" source="r2" target="rt"/><arc id="b" source="rt" target="q"/></page>"""
    net = parse_pnml(_doc(body), "t").net
    assert net.place_ids == ("p", "q")
    assert net.transition("t").inputs == {"p": 1}
    assert net.transition("t").outputs == {"q": 1}


def test_dangling_reference_is_an_error_with_did_you_mean() -> None:
    body = """<page id="g"><place id="place1"/><transition id="t"/>
      <referencePlace id="r" ref="place2"/><arc id="a" source="r" target="t"/></page>"""
    err = _error(_doc(body))
    (diag,) = err.diagnostics
    assert diag.message == "referencePlace 'r' refers to 'place2', which does not exist"
    assert diag.hint == "did you mean 'place1'?"
    assert diag.element == "r" and diag.line == 5


def test_cyclic_reference_is_an_error() -> None:
    body = """<page id="g"><transition id="t"/>
      <referencePlace id="r1" ref="r2"/><referencePlace id="r2" ref="r1"/>
      <arc id="a" source="r1" target="t"/></page>"""
    (diag,) = _error(_doc(body)).diagnostics
    assert diag.message == "the references r1 -> r2 -> r1 form a cycle"


def test_a_broken_reference_is_reported_once_used_or_not() -> None:
    body = """<page id="g"><place id="p"/><transition id="t"/><transition id="u"/>
      <referencePlace id="r" ref="gone"/><referencePlace id="r2" ref="r"/>
      <referencePlace id="unused" ref="nowhere"/>
      <arc id="a" source="r" target="t"/><arc id="b" source="r2" target="u"/></page>"""
    assert _messages(_error(_doc(body))) == [
        "referencePlace 'r' refers to 'gone', which does not exist",
        "referencePlace 'unused' refers to 'nowhere', which does not exist",
    ]


def test_reference_to_the_wrong_kind_is_an_error() -> None:
    body = """<page id="g"><transition id="t"/><place id="p"/>
      <referencePlace id="r" ref="t"/><arc id="a" source="r" target="t"/></page>"""
    (diag,) = _error(_doc(body)).diagnostics
    assert diag.message == "referencePlace 'r' refers to 't', which is a transition"


# ------------------------------------------------------------------------- markings and weights


@pytest.mark.parametrize(
    ("marking", "message", "line"),
    [
        (
            "<initialMarking/>",
            "initialMarking of place 'p' has no <text> (or <value>) holding the number",
            5,
        ),
        (
            "<initialMarking><graphics/></initialMarking>",
            "initialMarking of place 'p' has no <text> (or <value>) holding the number",
            5,
        ),
        (
            "<initialMarking>\n<text>one</text></initialMarking>",
            "initialMarking of place 'p' is not a whole number: 'one'",
            6,
        ),
        (
            "<initialMarking><text> </text></initialMarking>",
            "initialMarking of place 'p' is empty",
            5,
        ),
        (
            "<initialMarking><text>-1</text></initialMarking>",
            "initialMarking of place 'p' is -1; it must be at least 0",
            5,
        ),
        (
            "<initialMarking><text>1.5</text></initialMarking>",
            "initialMarking of place 'p' is not a whole number: '1.5'",
            5,
        ),
    ],
)
def test_malformed_marking_fails_loudly(marking: str, message: str, line: int) -> None:
    body = f'<page id="g">\n<place id="p">{marking}</place></page>'
    (diag,) = _error(_doc(body)).diagnostics
    assert diag.message == message
    assert (diag.file, diag.line, diag.element) == ("t.pnml", line, "p")
    assert diag.hint


@pytest.mark.parametrize(
    ("inscription", "message"),
    [
        (
            "<inscription><text>0</text></inscription>",
            "inscription of arc 'a' is 0; it must be at least 1",
        ),
        (
            "<inscription><text>x</text></inscription>",
            "inscription of arc 'a' is not a whole number: 'x'",
        ),
        ("<inscription/>", "inscription of arc 'a' has no <text> (or <value>) holding the number"),
    ],
)
def test_malformed_inscription_fails_loudly(inscription: str, message: str) -> None:
    body = f"""<page id="g"><place id="p"/><transition id="t"/>
<arc id="a" source="p" target="t">{inscription}</arc></page>"""
    (diag,) = _error(_doc(body)).diagnostics
    assert diag.message == message
    assert diag.element == "a" and diag.line == 5


def test_every_problem_is_reported_at_once() -> None:
    body = """<page id="g"><place id="p"><initialMarking><text>x</text></initialMarking></place>
      <place id="q"><initialMarking><text>-2</text></initialMarking></place>
      <transition id="t"/><arc id="a" source="p" target="q"/><arc id="b" source="zz" target="t"/>
      </page>"""
    err = _error(_doc(body))
    assert len(err.diagnostics) == 4
    assert "arc 'a' connects two places ('p' -> 'q')" in _messages(err)
    assert err.summary == "t.pnml: 4 problems in the PNML net"


# ------------------------------------------------------------------------- structure errors


def test_structure_errors() -> None:
    body = """<page id="g"><place id="p"/><place id="p"/><transition/>
      <transition id="t"/><arc id="a" source="p" target="tt"/></page>"""
    err = _error(_doc(body))
    assert _messages(err) == [
        "the id 'p' is used twice",
        "a <transition> has no id attribute",
        "arc 'a' has target 'tt', which is not a place or transition of the net",
    ]
    assert err.diagnostics[2].hint == "did you mean 't'?"


def test_parallel_arcs_are_summed_with_a_warning() -> None:
    body = """<page id="g"><place id="p"><initialMarking><text>3</text></initialMarking></place>
      <transition id="t"/><arc id="a" source="p" target="t"/>
      <arc id="b" source="p" target="t"><inscription><text>2</text></inscription></arc></page>"""
    doc = parse_pnml(_doc(body), "t")
    assert doc.net.transition("t").inputs == {"p": 3}
    assert any("parallel" in w.message and w.element == "b" for w in doc.warnings)


def test_the_2004_pnml_framework_type_is_a_pt_net() -> None:
    data = _doc(SIMPLE, net_type="http://www.informatik.hu-berlin.de/top/pntd/ptNetb")
    assert parse_pnml(data, "old.pnml").dialect == "pnml-ptnet"


def test_wrong_root_type_and_number_of_nets() -> None:
    assert _messages(_error(b"<petrinet/>")) == ["the root element is <petrinet>, not <pnml>"]
    assert _messages(_error(b"<pnml/>")) == ["the <pnml> element holds no <net>"]
    symmetric = _doc("", net_type="http://www.pnml.org/version-2009/grammar/symmetricnet")
    assert "is not a place/transition net" in _messages(_error(symmetric))[0]
    assert _messages(_error(b'<pnml><net id="n"/></pnml>')) == ["the net 'n' has no type attribute"]
    two = (
        f'<pnml><net id="a" type="{PTNET_TYPE}"><place id="p"/></net>'
        f'<net id="b" type="{PTNET_TYPE}"><place id="q"/></net></pnml>'
    ).encode()
    assert "holds 2 nets (a, b)" in _messages(_error(two))[0]
    assert parse_pnml(two, "t", net_id="b").net.place_ids == ("q",)
    assert _messages(_error(two, net_id="c")) == ["no net with id 'c'"]


def test_semantic_checks_are_located_at_the_element() -> None:
    ext = '<toolspecific tool="smartloc" version="1"><capacity>1</capacity></toolspecific>'
    body = f"""<page id="g">
<place id="p"><initialMarking><text>2</text></initialMarking>{ext}</place>
<transition id="t"/>
<arc id="a" source="p" target="t"/></page>"""
    (diag,) = _error(_doc(body)).diagnostics
    assert diag.message == "place 'p' starts with 2 tokens but its capacity is 1"
    assert (diag.line, diag.element) == (5, "p")


def test_closure_checks_can_be_turned_off_for_plain_nets() -> None:
    body = """<page id="g"><place id="p"/><transition id="source"/>
      <arc id="a" source="source" target="p"/></page>"""
    err = _error(_doc(body))
    (diag,) = err.diagnostics
    assert "always enabled" in diag.message and diag.element == "source" and diag.line == 4
    assert "--plain-pt" in err.summary
    net = parse_pnml(_doc(body), "t", closure_checks=False).net
    assert net.transition("source").outputs == {"p": 1}


def test_missing_file_is_a_user_error(tmp_path: object) -> None:
    with pytest.raises(NetFileError, match="no such file"):
        load_pnml("does/not/exist.pnml")


# ------------------------------------------------------------------------- dialects


def test_pipe_dialect() -> None:
    path = shared_file("pnml-dialects/dining_philosophers_pipe.xml")
    raw = path.read_text(encoding="iso-8859-1")
    doc = read_pnml(path)
    assert doc.dialect == "pipe"
    assert "PIPE" in doc.warnings[0].message
    net = doc.net
    # Independent truth: the <value> of every initialMarking, by a plain regular expression.
    expected = {
        m.group(1): int(m.group(2))
        for m in re.finditer(
            r'<place id="([^"]+)">.*?<initialMarking>\s*<value>(\d+)</value>', raw, re.S
        )
    }
    assert {p.id: p.tokens for p in net.places} == expected
    assert sum(expected.values()) == 10  # 5 philosophers thinking, 5 forks on the table
    assert all(p.label == p.id for p in net.places)  # PIPE names equal the ids here
    assert len(net.transitions) == len(re.findall(r"<transition ", raw))
    assert sum(len(t.inputs) + len(t.outputs) for t in net.transitions) == raw.count("<arc ")


def test_jarp_dialect_keeps_names_as_labels() -> None:
    path = shared_file("pnml-dialects/sensing_jarp.pnml")
    doc = read_pnml(path)
    assert doc.dialect == "jarp"
    net = doc.net
    assert net.name == "sensing_jarp"  # Jarp's default net name "P/T net" names nothing
    assert net.place("p1").label == "init" and net.place("p1").tokens == 1
    assert net.place("p8").label == ""  # Jarp wrote a single space
    labels = {t.label for t in net.transitions}
    assert {"sense1.end [obstacle]", "sense1.end [not obstacle]"} <= labels
    assert sum(p.tokens for p in net.places) == 1
    assert any("'JARP'" in w.message for w in doc.warnings)


def test_pipe_token_classes_inhibitor_arcs_and_capacity() -> None:
    data = b"""<pnml><net id="pipe" type="P/T net">
      <place id="p"><name><value>Ready</value></name>
        <initialMarking><value>Default,2</value></initialMarking>
        <capacity><value>3</value></capacity></place>
      <place id="q"><initialMarking><value>Default,0</value></initialMarking>
        <capacity><value>0</value></capacity></place>
      <transition id="t"><name><value>Go</value></name></transition>
      <arc id="p to t" source="p" target="t"><inscription><value>Default,1</value></inscription>
        <type value="normal"/></arc>
      <arc id="q to t" source="q" target="t"><inscription><value>Default,1</value></inscription>
        <type value="inhibitor"/></arc>
      <arc id="t to q" source="t" target="q"><inscription><value>1</value></inscription></arc>
    </net></pnml>"""
    doc = parse_pnml(data, "pipe.xml")
    assert doc.dialect == "pipe"
    net = doc.net
    assert net.place("p") == Place(id="p", label="Ready", tokens=2, capacity=3)
    assert net.place("q").capacity is None  # PIPE capacity 0 means unbounded
    t = net.transition("t")
    assert (t.label, t.inputs, t.inhibit, t.outputs) == ("Go", {"p": 1}, {"q": 1}, {"q": 1})


def test_pipe5_files_without_type_and_with_empty_values() -> None:
    # PIPE 5 writes no net type, declares token classes, leaves empty places' values empty
    # and omits the value of default-weight arcs.
    data = b"""<?xml version="1.0" encoding="UTF-8"?>
<pnml><net>
  <token id="Default" enabled="true" red="0" green="0" blue="0"/>
  <place id="A"><name><value>A</value></name><capacity><value>0</value></capacity>
    <initialMarking><graphics><offset x="0.0" y="0.0"/></graphics><value></value></initialMarking>
  </place>
  <place id="B"><name><value>B</value></name>
    <initialMarking><value>Default,3</value></initialMarking></place>
  <transition id="T0"><name><value>T0</value></name><timed><value>false</value></timed>
    <priority><value>1</value></priority></transition>
  <arc id="B TO T0" source="B" target="T0"><type value="normal"/></arc>
  <arc id="A TO T0" source="A" target="T0"><inscription><graphics/></inscription>
    <type value="inhibitor"/></arc>
  <arc id="T0 TO A" source="T0" target="A"><inscription><value>Default,2</value></inscription>
    <type value="normal"/></arc>
</net></pnml>"""
    doc = parse_pnml(data, "pipe5.xml")
    assert doc.dialect == "pipe"
    assert not [w for w in doc.warnings if "ignored" in w.message]
    net = doc.net
    assert net.initial_tokens() == {"B": 3}
    t = net.transition("T0")
    assert (t.inputs, t.inhibit, t.outputs) == ({"B": 1}, {"A": 1}, {"A": 2})


def test_empty_marking_is_an_error_outside_pipe() -> None:
    body = (
        '<page id="g">\n<place id="p"><initialMarking><text></text></initialMarking></place></page>'
    )
    (diag,) = _error(_doc(body)).diagnostics
    assert diag.message == "initialMarking of place 'p' is empty"


def test_pipe_coloured_tokens_are_refused() -> None:
    data = b"""<pnml><net id="n" type="P/T net"><place id="p">
      <initialMarking><value>Default,1,Red,2</value></initialMarking></place></net></pnml>"""
    (diag,) = _error(data).diagnostics
    assert "several colours" in diag.message and diag.element == "p"


def test_read_arcs_by_type_element_or_attribute() -> None:
    body = """<page id="g"><place id="p"><initialMarking><text>2</text></initialMarking></place>
      <place id="q"/><transition id="t" /><transition id="u"/>
      <arc id="a" source="p" target="t"><type value="test"/></arc>
      <arc id="b" source="t" target="q"/>
      <arc id="c" source="p" target="u" type="read"><inscription><text>2</text></inscription></arc>
      <arc id="d" source="u" target="q"/></page>"""
    net = parse_pnml(_doc(body), "t", closure_checks=False).net
    assert (net.transition("t").read, net.transition("t").inputs) == ({"p": 1}, {})
    assert net.transition("u").read == {"p": 2}


def test_unknown_arc_type_and_backwards_inhibitor() -> None:
    data = b"""<pnml><net id="n" type="P/T net"><place id="p"/><transition id="t"/>
      <arc id="a" source="p" target="t"><type value="reset"/></arc>
      <arc id="b" source="t" target="p"><type value="inhibitor"/></arc></net></pnml>"""
    assert _messages(_error(data)) == [
        "arc 'a' has the unknown type 'reset'",
        "the inhibit arc 'b' goes from transition 't' to a place",
    ]


def test_foreign_toolspecific_blocks_are_ignored() -> None:
    foreign = (
        '<toolspecific tool="Tina" version="3"><anything><deep x="1"/></anything></toolspecific>'
    )
    body = SIMPLE.replace('<place id="p2"/>', f'<place id="p2">{foreign}</place>')
    doc = parse_pnml(_doc(body, net_extra=foreign), "t")
    assert doc.net == parse_pnml(_doc(SIMPLE), "t").net
    assert any("2 toolspecific blocks of tool 'Tina'" in w.message for w in doc.warnings)


# ------------------------------------------------------------------------- smartloc extensions


def _behaviour_net() -> Net:
    return Net(
        format=1,
        name="behaviour",
        description='Crowd "handling" <demo> & more\n  second line\r\n\tend ',
        places=(
            Place(id="P1", label="Local success", tokens=1),
            Place(id="P2", label="Crowded & noisy <!>", capacity=2),
            Place(id="P3"),
        ),
        transitions=(
            Transition.model_validate(
                {"id": "t1", "event": "LocSucc", "priority": 3, "in": {"P1": 1}, "out": {"P2": 2}}
            ),
            Transition.model_validate(
                {
                    "id": "t2",
                    "label": "back",
                    "priority": -1,
                    "in": {"P2": 2},
                    "out": ["P1"],
                    "read": {"P3": 1},
                    "inhibit": {"P1": 1},
                }
            ),
        ),
        actions={
            "P1": {"motion": "planned", "samples": 500, "gain": 0.25, "on": True, "none": None},
            "P2": {"say": "Please move back.", "nested": {"speed": 0.3, "mode": {"a": [1, 2]}}},
        },
        properties=(
            Property(name="safe", formula="bounded: 2", graph="plain"),
            Property(name="p12", formula="AG (P2 -> P1)", expected=False, description="known"),
        ),
    )


def test_extensions_round_trip() -> None:
    net = _behaviour_net()
    text = dump_pnml(net)
    assert parse_pnml(text.encode(), "rt.pnml").net == net


def test_written_file_is_standard_pnml_with_smartloc_blocks() -> None:
    text = dump_pnml(_behaviour_net())
    root = ET.fromstring(text)  # trusted: our own output
    ns = {"p": PNML_NAMESPACE}
    assert root.tag == f"{{{PNML_NAMESPACE}}}pnml"
    (net,) = root.findall("p:net", ns)
    assert net.get("type") == PTNET_TYPE
    (page,) = net.findall("p:page", ns)
    assert [p.get("id") for p in page.findall("p:place", ns)] == ["P1", "P2", "P3"]
    # Read and inhibitor arcs are not plain arcs: other tools see only in/out arcs.
    arcs = {(a.get("source"), a.get("target")) for a in page.findall("p:arc", ns)}
    assert arcs == {("P1", "t1"), ("t1", "P2"), ("P2", "t2"), ("t2", "P1")}
    ids = [e.get("id") for e in root.iter() if e.get("id") is not None]
    assert len(ids) == len(set(ids))
    tools = {t.get("tool") for t in root.iter(f"{{{PNML_NAMESPACE}}}toolspecific")}
    assert tools == {"smartloc"}
    positions = [g.attrib for g in root.iter(f"{{{PNML_NAMESPACE}}}position")]
    assert len(positions) == 5


def test_writer_avoids_id_clashes_and_cleans_the_net_id() -> None:
    net = Net.model_validate(
        {
            "format": 1,
            "name": "my net/v2",
            "places": [{"id": "P1-t1", "tokens": 1}, {"id": "P1"}],
            "transitions": [{"id": "t1", "event": "E", "in": ["P1"], "out": ["P1-t1"]}],
        }
    )
    text = dump_pnml(net)
    root = ET.fromstring(text)
    ids = [e.get("id") for e in root.iter() if e.get("id") is not None]
    assert len(ids) == len(set(ids))
    assert 'id="my_net_v2"' in text and "<name><text>my net/v2</text></name>" in text
    assert parse_pnml(text.encode(), "t").net == net


def test_layout_is_layered_from_the_marked_places() -> None:
    pos = layout(_behaviour_net())
    assert pos["P1"][0] < pos["t1"][0] < pos["P2"][0]
    assert pos["P1"][0] < pos["t2"][0]
    assert len(set(pos.values())) == len(pos)


def test_given_positions_are_written() -> None:
    net = _behaviour_net()
    text = dump_pnml(net, positions={"P1": (5, 7)})
    assert '<place id="P1">' in text and '<position x="5" y="7"/>' in text
    assert f'<position x="{layout(net)["t1"][0]}"' in text  # the others keep the layout's
    spaced = layout(net, origin=(0, 0), spacing=(10, 10))
    assert spaced["P1"] == (0, 0) and spaced["t1"][0] == 10


def test_an_invalid_net_is_still_written_without_loss() -> None:
    net = Net.model_validate(
        {
            "format": 1,
            "name": "broken",
            "places": [{"id": "P1"}],
            "transitions": [{"id": "t1", "event": "E", "in": ["P1"], "read": ["P9"]}],
            "actions": {"P7": {"say": "hello"}},
        }
    )
    text = dump_pnml(net)
    assert parse_pnml(text.encode(), "b.pnml", check=False).net == net
    err = _error(text.encode())
    assert {d.element for d in err.diagnostics} == {"t1", "P7"}
    assert dump_pnml(net, dialect="pipe")


def test_a_plain_arc_to_a_missing_place_cannot_be_written() -> None:
    net = Net.model_validate(
        {
            "format": 1,
            "name": "n",
            "places": [{"id": "P1"}],
            "transitions": [{"id": "t1", "event": "E", "in": ["P1"], "out": ["P9"]}],
        }
    )
    with pytest.raises(ValueError, match="out arc to 'P9', which is not a place"):
        dump_pnml(net)


def test_writer_refuses_what_xml_cannot_hold() -> None:
    net = Net(format=1, name="n", places=(Place(id="P1", label="bell\x07"),))
    with pytest.raises(ValueError, match="U\\+0007"):
        dump_pnml(net)
    bad_action = Net(
        format=1, name="n", places=(Place(id="P1"),), actions={"P1": {"x": float("nan")}}
    )
    with pytest.raises(ValueError, match="JSON"):
        dump_pnml(bad_action)


@pytest.mark.parametrize(
    ("block", "message"),
    [
        (
            '<toolspecific tool="smartloc" version="1"><evnt>E</evnt></toolspecific>',
            "unknown element <evnt> in the smartloc block of transition 't'",
        ),
        (
            '<toolspecific tool="smartloc" version="2"><event>E</event></toolspecific>',
            "smartloc block of transition 't' has version '2'; this smartloc reads version '1'",
        ),
        (
            '<toolspecific tool="smartloc" version="1"><priority>high</priority></toolspecific>',
            "priority of transition 't' is not a whole number: 'high'",
        ),
        (
            '<toolspecific tool="smartloc" version="1"><read weight="1"/></toolspecific>',
            "<read> in the smartloc block of transition 't' has no 'place' attribute",
        ),
        (
            '<toolspecific tool="smartloc" version="1"><inhibit place="p" weight="0"/>'
            "</toolspecific>",
            "inhibit weight of transition 't' is 0; it must be at least 1",
        ),
    ],
)
def test_bad_smartloc_blocks_are_located_errors(block: str, message: str) -> None:
    body = f"""<page id="g"><place id="p"><initialMarking><text>1</text></initialMarking></place>
<transition id="t">
{block}</transition><arc id="a" source="p" target="t"/></page>"""
    err = _error(_doc(body))
    assert message in _messages(err)
    diag = next(d for d in err.diagnostics if d.message == message)
    assert diag.element == "t" and diag.line == 6


def test_unknown_element_gets_a_did_you_mean() -> None:
    body = """<page id="g"><place id="p"/><transition id="t">
<toolspecific tool="smartloc" version="1"><evnt>E</evnt></toolspecific></transition>
<arc id="a" source="p" target="t"/></page>"""
    diag = _error(_doc(body)).diagnostics[0]
    assert diag.hint.startswith("did you mean <event>?")


def test_bad_action_json_is_a_located_error() -> None:
    ext = (
        '<toolspecific tool="smartloc" version="1"><action name="motion">random</action>'
        "</toolspecific>"
    )
    body = f'<page id="g"><place id="p">\n{ext}</place></page>'
    (diag,) = _error(_doc(body)).diagnostics
    assert diag.message.startswith("action 'motion' of place 'p' is not a JSON value")
    assert diag.line == 5 and '"random"' in diag.hint


def test_bad_property_is_a_located_error() -> None:
    ext = """<toolspecific tool="smartloc" version="1">
<property name="x" graph="both"><formula>safe</formula></property></toolspecific>"""
    (diag,) = _error(_doc('<page id="g"><place id="p"/></page>', net_extra=ext)).diagnostics
    assert diag.message == "property 'x' has graph 'both'"
    assert diag.line == 4


# ------------------------------------------------------------------------- property test

_ids = st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,6}", fullmatch=True)
_xml_text = st.text(
    alphabet=st.characters(
        blacklist_categories=("Cs",),
        blacklist_characters=[chr(c) for c in range(32) if c not in (9, 10, 13)]
        + ["\ufffe", "\uffff"],
    ),
    max_size=12,
)
_label = _xml_text.map(str.strip)
_scalar = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-1000, 1000),
    st.floats(allow_nan=False, allow_infinity=False),
    _xml_text,
)


@st.composite
def _nets(draw: st.DrawFn) -> Net:
    ids = draw(st.lists(_ids, min_size=2, max_size=10, unique=True))
    n_places = draw(st.integers(1, len(ids) - 1))
    place_ids, transition_ids = ids[:n_places], ids[n_places:]
    places = tuple(
        Place(
            id=p,
            label=draw(_label),
            tokens=draw(st.integers(0, 5)),
            capacity=draw(st.one_of(st.none(), st.integers(5, 9))),
        )
        for p in place_ids
    )
    arcs = st.dictionaries(st.sampled_from(place_ids), st.integers(1, 4), max_size=3)
    transitions = tuple(
        Transition.model_validate(
            {
                "id": t,
                "label": draw(_label),
                "event": draw(st.one_of(st.none(), _ids)),
                "priority": draw(st.integers(-5, 5)),
                "in": draw(arcs),
                "out": draw(arcs),
                "read": draw(arcs),
                "inhibit": draw(arcs),
            }
        )
        for t in transition_ids
    )
    actions = draw(
        st.dictionaries(
            st.sampled_from(place_ids),
            # A place with an empty action mapping has nothing to write (documented).
            st.dictionaries(
                _ids,
                st.one_of(_scalar, st.dictionaries(_ids, _scalar, max_size=2)),
                min_size=1,
                max_size=3,
            ),
            max_size=3,
        )
    )
    properties = tuple(
        Property(name=f"prop{i}", formula=f, graph=g, expected=e, description=d)
        for i, (f, g, e, d) in enumerate(
            draw(
                st.lists(
                    st.tuples(
                        _label.filter(bool),
                        st.sampled_from(["plain", "behaviour"]),
                        st.booleans(),
                        _xml_text,
                    ),
                    max_size=3,
                )
            )
        )
    )
    return Net(
        format=1,
        name=draw(_label),
        description=draw(_xml_text),
        places=places,
        transitions=transitions,
        actions=actions,
        properties=properties,
    )


@settings(max_examples=60, deadline=None)
@given(_nets())
def test_any_net_round_trips(net: Net) -> None:
    text = dump_pnml(net)
    again = parse_pnml(text.encode("utf-8"), "rt.pnml", check=False).net
    assert again == net
    assert dump_pnml(again) == text


def test_the_python_example_of_the_docs_runs() -> None:
    shared_file("pnml/ERK-PT-000001/model.pnml")
    shared_file("pnml-dialects/sensing_jarp.pnml")
    text = (REPO / "docs" / "pnml.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks
    for code in blocks:
        result = subprocess.run(
            [sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=120
        )
        assert result.returncode == 0, result.stderr
    assert "jarp" in result.stdout
