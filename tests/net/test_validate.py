from __future__ import annotations

from typing import Any

import pytest

from smartloc.errors import NetFileError
from smartloc.net.model import Net
from smartloc.net.validate import check_net, ensure_valid


def net(**fields: Any) -> Net:
    data: dict[str, Any] = {"format": 1, "places": [{"id": "P1", "tokens": 1}, {"id": "P2"}]}
    data.update(fields)
    return Net.model_validate(data)


def found(n: Net, **kw: Any) -> list[tuple[str, str]]:
    return [(d.dotted_path, d.message) for d in check_net(n, **kw)]


def test_valid_net_has_no_problems() -> None:
    n = net(
        transitions=[
            {"id": "t1", "event": "Go", "in": ["P1"], "out": ["P2"]},
            {"id": "t2", "in": ["P2"], "out": ["P1"], "read": {"P2": 2}},
        ],
        actions={"P1": {"motion": "random"}},
        properties=[{"name": "safe", "formula": "safe"}],
    )
    assert check_net(n) == []
    assert ensure_valid(n) is n


def test_duplicate_ids_and_shared_namespace() -> None:
    n = net(
        places=[{"id": "P1"}, {"id": "P1"}, {"id": "t1"}],
        transitions=[
            {"id": "t1", "event": "A", "in": ["P1"]},
            {"id": "t1", "event": "B", "in": ["P1"]},
        ],
    )
    assert found(n) == [
        ("places[1].id", "duplicate place id 'P1' (also places[0])"),
        ("transitions[0].id", "id 't1' is used by both a place (places[2]) and this transition"),
        ("transitions[1].id", "duplicate transition id 't1' (also transitions[0])"),
        ("transitions[1].id", "id 't1' is used by both a place (places[2]) and this transition"),
    ]


def test_unknown_places_with_did_you_mean() -> None:
    n = net(
        transitions=[{"id": "t1", "event": "A", "in": ["P1"], "inhibit": ["PP2"]}],
        actions={"Q9": {"say": "hi"}},
    )
    diags = check_net(n)
    assert [(d.dotted_path, d.message, d.hint, d.element) for d in diags] == [
        ("actions.Q9", "action on unknown place 'Q9'", "known places: P1, P2", "Q9"),
        (
            "transitions[0].inhibit.PP2",
            "inhibit arc to unknown place 'PP2'",
            "did you mean 'P2'?",
            "t1",
        ),
    ]


def test_capacity_below_initial_tokens() -> None:
    n = net(places=[{"id": "P1", "tokens": 3, "capacity": 2}])
    assert found(n) == [
        ("places[0].capacity", "place 'P1' starts with 3 tokens but its capacity is 2")
    ]


def test_event_transition_without_arcs() -> None:
    n = net(transitions=[{"id": "t3", "event": "Obstacles"}])
    assert found(n) == [
        ("transitions[0].id", "event transition 't3' has no arcs, so its event does nothing")
    ]


def test_event_transition_with_outputs_only_is_fine() -> None:
    assert check_net(net(transitions=[{"id": "t3", "event": "Obstacles", "out": ["P2"]}])) == []


@pytest.mark.parametrize(
    "transition",
    [
        {"id": "t"},
        {"id": "t", "out": ["P1"]},
    ],
)
def test_immediate_always_enabled(transition: dict[str, Any]) -> None:
    (d,) = check_net(net(transitions=[transition]))
    assert "always enabled" in d.message
    assert check_net(net(transitions=[transition]), closure_checks=False) == []


def test_immediate_source_stopped_by_capacity_is_fine() -> None:
    n = net(places=[{"id": "P1", "capacity": 1}], transitions=[{"id": "t", "out": ["P1"]}])
    assert check_net(n) == []


@pytest.mark.parametrize(
    "transition",
    [
        {"id": "t", "in": ["P1"], "out": ["P1"]},
        {"id": "t", "read": ["P1"]},
        {"id": "t", "inhibit": ["P2"], "in": {"P1": 2}, "out": {"P1": 2}},
    ],
)
def test_immediate_without_effect(transition: dict[str, Any]) -> None:
    (d,) = check_net(net(transitions=[transition]))
    assert "leaves the marking unchanged" in d.message


def test_self_loop_event_transition_is_fine() -> None:
    assert (
        check_net(net(transitions=[{"id": "t", "event": "E", "in": ["P1"], "out": ["P1"]}])) == []
    )


def test_read_and_input_same_place() -> None:
    redundant = net(transitions=[{"id": "t", "event": "E", "in": {"P1": 2}, "read": {"P1": 2}}])
    assert found(redundant) == [
        (
            "transitions[0].read.P1",
            "read arc to 'P1' is redundant: the input arc already needs 2 tokens there",
        )
    ]
    more = net(transitions=[{"id": "t", "event": "E", "in": {"P1": 1}, "read": {"P1": 2}}])
    assert check_net(more) == []


def test_inhibitor_that_blocks_what_is_needed() -> None:
    n = net(transitions=[{"id": "t", "event": "E", "in": ["P1"], "inhibit": {"P1": 1}}])
    assert found(n) == [
        (
            "transitions[0].inhibit.P1",
            "transition 't' can never fire: it needs 1 token in 'P1' but its inhibitor arc"
            " allows only fewer than 1",
        )
    ]
    ok = net(transitions=[{"id": "t", "event": "E", "in": ["P1"], "inhibit": {"P1": 2}}])
    assert check_net(ok) == []


def test_output_above_capacity() -> None:
    n = net(
        places=[{"id": "P1"}, {"id": "P2", "capacity": 1}],
        transitions=[{"id": "t", "event": "E", "in": ["P1"], "out": {"P2": 2}}],
    )
    assert found(n) == [
        (
            "transitions[0].out.P2",
            "transition 't' can never fire: it puts 2 tokens into 'P2' whose capacity is 1",
        )
    ]


def test_duplicate_property_and_whitespace_ids() -> None:
    n = net(
        places=[{"id": "P 1"}],
        transitions=[{"id": "t 1", "event": "Loc Succ", "in": ["P 1"]}],
        properties=[{"name": "a", "formula": "safe"}, {"name": "a", "formula": "deadlock_free"}],
    )
    assert [d.dotted_path for d in check_net(n)] == [
        "places[0].id",
        "transitions[0].id",
        "transitions[0].event",
        "properties[1].name",
    ]


def test_no_places() -> None:
    assert found(Net(format=1)) == [("places", "the net has no places")]


def test_ensure_valid_raises_with_file() -> None:
    n = net(transitions=[{"id": "t", "event": "E", "in": ["P3"]}])
    with pytest.raises(NetFileError) as info:
        ensure_valid(n, "x.pnml")
    assert info.value.diagnostics[0].file == "x.pnml"
    assert info.value.diagnostics[0].element == "t"


def test_python_built_net_is_checked() -> None:
    from smartloc.net.model import Place, Transition

    n = Net(
        format=1,
        places=(Place(id="P1"),),
        transitions=(Transition(id="t", event="E", inputs={"P9": 1}),),
    )
    assert [d.message for d in check_net(n)] == ["in arc to unknown place 'P9'"]


# --------------------------------------------------------------------------- against the engine
# The engine (smartloc.net.engine) is the reference for what "can never fire" and "fires
# forever" mean: every transition check_net calls dead is never enabled, and every immediate
# transition it calls always enabled / unchanged-marking livelocks the engine's closure.

from hypothesis import assume, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from smartloc.errors import LivelockError  # noqa: E402
from smartloc.net import engine  # noqa: E402
from smartloc.net.compiled import compile_net  # noqa: E402

PLACES = ("A", "B", "C")


@st.composite
def one_transition_nets(draw: st.DrawFn, events: tuple[str | None, ...] = (None, "E")) -> Net:
    arcs = {
        key: draw(st.dictionaries(st.sampled_from(PLACES), st.integers(1, 3), max_size=3))
        for key in ("in", "out", "read", "inhibit")
    }
    places = []
    for pid in PLACES:
        place: dict[str, Any] = {"id": pid}
        if draw(st.booleans()):
            place["capacity"] = draw(st.integers(1, 3))
        places.append(place)
    event = draw(st.sampled_from(events))
    return Net.model_validate(
        {"format": 1, "places": places, "transitions": [{"id": "t", "event": event, **arcs}]}
    )


markings = st.lists(st.integers(0, 4), min_size=3, max_size=3)


@settings(max_examples=300, deadline=None)
@given(one_transition_nets(), st.lists(markings, min_size=1, max_size=20))
def test_dead_transitions_are_never_enabled(net: Net, ms: list[list[int]]) -> None:
    assume(any("can never fire" in d.message for d in check_net(net)))
    cnet = compile_net(net)
    for m in ms:
        assert not engine.is_enabled(cnet, m, "t")


@st.composite
def self_sustaining(draw: st.DrawFn) -> tuple[Net, list[int]]:
    """A lone immediate transition that loses no tokens, and a marking enabling it."""
    weights = st.integers(1, 2)
    inputs = draw(st.dictionaries(st.sampled_from(PLACES), weights, max_size=2))
    extra = draw(st.dictionaries(st.sampled_from(PLACES), weights, max_size=2))
    outputs = {p: inputs.get(p, 0) + extra.get(p, 0) for p in PLACES if p in inputs or p in extra}
    read = draw(st.dictionaries(st.sampled_from(PLACES), weights, max_size=2))
    calm = [p for p in PLACES if p not in extra]  # places whose tokens never change
    need = {p: max(inputs.get(p, 0), read.get(p, 0)) for p in PLACES}
    inhibit = {p: need[p] + draw(st.integers(1, 2)) for p in calm if draw(st.booleans())}
    marking = [need[p] + (0 if p in inhibit else draw(st.integers(0, 1))) for p in PLACES]
    places = [
        {"id": p, **({"capacity": marking[i] + 1} if p in calm and draw(st.booleans()) else {})}
        for i, p in enumerate(PLACES)
    ]
    transition = {"id": "t", "in": inputs, "out": outputs, "read": read, "inhibit": inhibit}
    net = Net.model_validate({"format": 1, "places": places, "transitions": [transition]})
    return net, marking


@settings(max_examples=200, deadline=None)
@given(self_sustaining())
def test_self_sustaining_transitions_are_refused_and_livelock(case: tuple[Net, list[int]]) -> None:
    net, marking = case
    assert any("fires forever" in d.message for d in check_net(net))
    cnet = compile_net(net)
    assert engine.is_enabled(cnet, marking, "t")
    with pytest.raises(LivelockError) as info:
        engine.close(cnet, marking, bound=50)
    assert info.value.cycle == ("t",)


@settings(max_examples=100, deadline=None)
@given(one_transition_nets(events=(None,)), markings)
def test_accepted_immediate_transition_closure_ends(net: Net, m: list[int]) -> None:
    """Conversely: a lone immediate transition that check_net accepts never livelocks."""
    assume(not check_net(net))
    cnet = compile_net(net)
    capped = [min(n, c) for n, c in zip(m, cnet.capacity, strict=True)]
    engine.close(cnet, capped, bound=50)


@pytest.mark.parametrize(
    ("transition", "capacity", "flagged"),
    [
        ({"id": "t", "read": ["A"], "out": ["B"]}, None, True),  # tests A, fills B forever
        ({"id": "t", "read": ["A"], "out": ["B"]}, 2, False),  # B's capacity stops it
        ({"id": "t", "read": ["A"], "inhibit": {"B": 3}, "out": ["B"]}, None, False),
        ({"id": "t", "in": ["A"], "out": {"A": 2}}, None, True),  # gives back more
        ({"id": "t", "in": ["A"], "out": ["B"]}, None, False),  # uses A up
    ],
)
def test_self_sustaining_immediate(
    transition: dict[str, Any], capacity: int | None, flagged: bool
) -> None:
    places = [{"id": "A", "tokens": 1}, {"id": "B", "capacity": capacity}]
    n = net(places=places, transitions=[transition])
    assert any("fires forever" in d.message for d in check_net(n)) is flagged


def test_docstring_examples() -> None:
    import doctest

    import smartloc.net.validate as module

    assert doctest.testmod(module).failed == 0
