"""verify on P/T nets from other tools: plain-graph counterexamples and the no-event note."""

from __future__ import annotations

from smartloc.net.model import Net, Property
from smartloc.net.verify import TraceStep, verify_net
from tests.conftest import shared_file


def _two_philosophers() -> Net:
    """Two philosophers who each take their left fork first: a deadlock after two firings."""
    return Net.model_validate(
        {
            "format": 1,
            "name": "forks",
            "places": [
                {"id": "f1", "tokens": 1},
                {"id": "f2", "tokens": 1},
                {"id": "h1"},
                {"id": "h2"},
                {"id": "eat1"},
                {"id": "eat2"},
            ],
            "transitions": [
                {"id": "take1", "in": ["f1"], "out": ["h1"]},
                {"id": "take2", "in": ["f2"], "out": ["h2"]},
                {"id": "both1", "in": ["h1", "f2"], "out": ["eat1"]},
                {"id": "both2", "in": ["h2", "f1"], "out": ["eat2"]},
                {"id": "done1", "in": ["eat1"], "out": ["f1", "f2"]},
                {"id": "done2", "in": ["eat2"], "out": ["f1", "f2"]},
            ],
        }
    )


def test_a_plain_counterexample_lists_the_transitions_without_a_start_head() -> None:
    report = verify_net(
        _two_philosophers(),
        properties=[Property(name="dl", formula="deadlock_free", graph="plain")],
    )
    (result,) = report.properties
    assert not result.holds
    lines = [s.describe() for s in result.trace]
    assert lines[0] == "start -> {f1, f2}"
    assert lines[1:] in (
        ["take1 -> {f2, h1}", "take2 -> {h1, h2}"],
        ["take2 -> {f1, h2}", "take1 -> {h1, h2}"],
    )
    assert all(s.plain for s in result.trace[1:])


def test_a_behaviour_start_up_closure_keeps_its_head() -> None:
    step = TraceStep((), ("t5", "t7"), {"P1": 1})
    assert step.describe() == "start: t5 t7 -> {P1}"
    assert TraceStep((), ("t3",), {"P9": 1}, plain=True).describe() == "t3 -> {P9}"
    assert TraceStep((), ("t3", "t4"), None, plain=True).describe() == "t3 t4 -> ..."


def test_a_net_without_events_on_the_behaviour_graph_points_to_the_plain_graph() -> None:
    report = verify_net(
        _two_philosophers(), properties=[Property(name="dl", formula="deadlock_free")]
    )
    livelock = next(r for r in report.properties if r.name == "livelock_free")
    assert any("--graph plain" in note for note in livelock.notes)
    assert any("no transition of this net has an event" in note for note in livelock.notes)


def test_a_net_with_events_gets_no_such_note() -> None:
    net = _two_philosophers().model_copy(deep=True)
    data = net.model_dump(by_alias=True)
    data["transitions"][0]["event"] = "Hungry"
    report = verify_net(
        Net.model_validate(data), properties=[Property(name="dl", formula="deadlock_free")]
    )
    for result in report.properties:
        assert not any("no transition of this net has an event" in n for n in result.notes)


def test_the_mcc_philosophers_deadlock_reads_as_transitions() -> None:
    path = shared_file("pnml/Philosophers-PT-000005/model.pnml")
    from smartloc.net.pnml import load_pnml

    report = verify_net(
        load_pnml(path, closure_checks=False),
        properties=[Property(name="dl", formula="deadlock_free", graph="plain")],
    )
    (result,) = report.properties
    assert not result.holds  # the MCC verdict: Philosophers has a deadlock
    assert not any(s.describe().startswith("start:") for s in result.trace)
    assert len(result.trace) == 6  # each of the five philosophers takes a fork
