"""Reading a P/T net without any event says that every transition is then immediate."""

from __future__ import annotations

from smartloc.net.io import load_net
from smartloc.net.pnml import dump_pnml, parse_pnml, read_pnml
from tests.conftest import REPO, shared_file

NOTE = "no transition has an event, so as a behaviour net every transition is immediate"


def test_a_pipe_file_gets_the_note_with_the_way_to_check_it() -> None:
    doc = read_pnml(shared_file("pnml-dialects/dining_philosophers_pipe.xml"))
    (note,) = [w for w in doc.warnings if w.message == NOTE]
    assert "--graph plain" in note.hint and note.line == 3


def test_a_net_with_events_gets_none() -> None:
    net = load_net(REPO / "nets" / "smart_localization.yaml")
    doc = parse_pnml(dump_pnml(net).encode(), "sl.pnml")
    assert not [w for w in doc.warnings if w.message == NOTE]
    # its PIPE export drops the events: reading that back gets the note
    pipe = parse_pnml(dump_pnml(net, dialect="pipe").encode(), "sl_pipe.xml")
    assert [w for w in pipe.warnings if w.message == NOTE]
