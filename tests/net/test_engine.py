"""The token engine against the normative semantics of DESIGN.md section 4."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import (
    InvalidMarkingError,
    LivelockError,
    TransitionNotEnabledError,
    UnknownNameError,
)
from smartloc.net.compiled import compile_net
from smartloc.net.engine import (
    Marking,
    Step,
    check_events,
    close,
    dispatch,
    enabled,
    fire,
    initial_marking,
    is_enabled,
    is_stable,
    marking_from_dict,
    marking_from_places,
    marking_to_dict,
    run_cycle,
    start,
    why_disabled,
)
from smartloc.net.model import Net


def make(places: list[Any], transitions: list[Any]) -> Any:
    net = Net.model_validate({"format": 1, "places": places, "transitions": transitions})
    return compile_net(net)


# ---------------------------------------------------------------------------------------------
# markings


def test_marking_is_an_immutable_hashable_tuple() -> None:
    cnet = make([{"id": "A", "tokens": 2}, {"id": "B"}], [])
    m = initial_marking(cnet)
    assert isinstance(m, Marking)
    assert m == (2, 0)
    assert hash(m) == hash((2, 0))
    assert {m: "x"}[Marking((2, 0))] == "x"
    with pytest.raises(TypeError):
        m[0] = 3  # type: ignore[index]
    assert repr(m) == "Marking((2, 0))"


def test_marking_dict_round_trip_lists_marked_places_only() -> None:
    cnet = make([{"id": "A"}, {"id": "B"}, {"id": "C"}], [])
    m = marking_from_dict(cnet, {"C": 3, "A": 1})
    assert m == (1, 0, 3)
    assert marking_to_dict(cnet, m) == {"A": 1, "C": 3}
    assert marking_from_places(cnet, ["B", "B", "C"]) == (0, 2, 1)


def test_marking_from_dict_rejects_bad_input_with_a_hint() -> None:
    cnet = make([{"id": "P10"}, {"id": "P11", "capacity": 1}], [])
    with pytest.raises(UnknownNameError, match=r"no place 'P1O'; did you mean .*'P10'"):
        marking_from_dict(cnet, {"P1O": 1})
    with pytest.raises(InvalidMarkingError, match=">= 0"):
        marking_from_dict(cnet, {"P10": -1})
    with pytest.raises(InvalidMarkingError, match="capacity is 1"):
        marking_from_dict(cnet, {"P11": 2})
    with pytest.raises(InvalidMarkingError, match="integer"):
        marking_from_dict(cnet, {"P10": 1.5})  # type: ignore[dict-item]
    with pytest.raises(InvalidMarkingError, match="3 entries but the net has 2 places"):
        enabled(cnet, (0, 0, 0))


# ---------------------------------------------------------------------------------------------
# enabledness and firing


def test_weights_read_and_inhibitor_arcs() -> None:
    cnet = make(
        [{"id": "A", "tokens": 2}, {"id": "R", "tokens": 1}, {"id": "I"}, {"id": "B"}],
        [{"id": "t", "in": {"A": 2}, "read": ["R"], "inhibit": {"I": 2}, "out": {"B": 3}}],
    )
    m = initial_marking(cnet)
    assert is_enabled(cnet, m, "t") and is_enabled(cnet, m, 0)
    assert fire(cnet, m, "t") == (0, 1, 0, 3)  # read arc keeps R's token
    assert is_enabled(cnet, marking_from_dict(cnet, {"A": 2, "R": 1, "I": 1}), "t")
    blocked = marking_from_dict(cnet, {"A": 2, "R": 1, "I": 2})
    assert not is_enabled(cnet, blocked, "t")
    assert "inhibitor arc allows fewer than 2" in why_disabled(cnet, blocked, "t")
    no_read = marking_from_dict(cnet, {"A": 2})
    assert why_disabled(cnet, no_read, "t") == "R holds 0 token(s), the read arc needs 1"
    short = marking_from_dict(cnet, {"A": 1, "R": 1})
    assert why_disabled(cnet, short, "t") == "A holds 1 token(s), the input arc needs 2"
    assert why_disabled(cnet, m, "t") == ""


def test_capacity_is_checked_after_firing() -> None:
    cnet = make(
        [{"id": "A", "tokens": 1}, {"id": "B", "tokens": 1, "capacity": 2}],
        [
            {"id": "fill", "in": ["A"], "out": {"B": 2}},
            {"id": "loop", "in": ["B"], "out": ["B"]},  # net change 0: never blocked
            {"id": "swap", "in": {"B": 1}, "out": {"B": 2}},  # net change +1
        ],
    )
    m = initial_marking(cnet)
    assert not is_enabled(cnet, m, "fill")  # B would hold 3 > 2
    assert "would hold 3 token(s) after firing, above its capacity 2" in why_disabled(
        cnet, m, "fill"
    )
    assert is_enabled(cnet, m, "loop")
    assert fire(cnet, m, "swap") == (1, 2)
    assert not is_enabled(cnet, (1, 2), "swap")
    assert is_enabled(cnet, (1, 2), "loop")


def test_firing_a_disabled_transition_is_an_error_never_a_no_op() -> None:
    cnet = make([{"id": "A"}, {"id": "B"}], [{"id": "t", "in": ["A"], "out": ["B"]}])
    with pytest.raises(TransitionNotEnabledError, match="'t' is not enabled: A holds 0") as exc:
        fire(cnet, (0, 0), "t")
    assert exc.value.transition == "t"


def test_unknown_transition_names_suggest_close_ones() -> None:
    cnet = make([{"id": "A"}], [{"id": "t10", "in": ["A"]}])
    with pytest.raises(UnknownNameError, match="did you mean 't10'"):
        is_enabled(cnet, (0,), "t1O")
    with pytest.raises(UnknownNameError, match="out of range"):
        fire(cnet, (1,), 5)


def test_enabled_lists_event_and_immediate_transitions_in_file_order() -> None:
    cnet = make(
        [{"id": "A", "tokens": 1}],
        [
            {"id": "z", "event": "E", "read": ["A"]},
            {"id": "a", "read": ["A"]},
            {"id": "never", "in": {"A": 2}},
        ],
    )
    assert enabled(cnet, initial_marking(cnet)) == ("z", "a")


# ---------------------------------------------------------------------------------------------
# dispatch


def test_dispatch_fires_each_enabled_labelled_transition_once_by_priority() -> None:
    # two independent subsystems move on one event; a conflict is won by priority
    cnet = make(
        [{"id": "A", "tokens": 1}, {"id": "B", "tokens": 1}, {"id": "X"}, {"id": "Y"}],
        [
            {"id": "low", "event": "E", "in": ["A"], "out": ["X"]},
            {"id": "high", "event": "E", "priority": 5, "in": ["A"], "out": ["Y"]},
            {"id": "other", "event": "E", "in": ["B"], "out": ["B"]},
            {"id": "imm", "in": ["Y"], "out": ["X"]},
        ],
    )
    step = dispatch(cnet, initial_marking(cnet), "E")
    assert step.fired == ("high", "other")  # low re-checked and skipped: A is empty now
    assert marking_to_dict(cnet, step.marking) == {"B": 1, "Y": 1}  # no closure in dispatch
    assert step.by_event == (("E", ("high", "other")),)
    assert not is_stable(cnet, step.marking)


def test_dispatch_fires_once_even_if_still_enabled() -> None:
    cnet = make([{"id": "A", "tokens": 3}], [{"id": "t", "event": "E", "in": ["A"]}])
    assert dispatch(cnet, initial_marking(cnet), "E").marking == (2,)


def test_dispatch_of_an_unused_event_changes_nothing_but_check_events_names_it() -> None:
    cnet = make([{"id": "A", "tokens": 1}], [{"id": "t", "event": "LocSucc", "in": ["A"]}])
    m = initial_marking(cnet)
    assert dispatch(cnet, m, "Nothing") == Step(m, (), (("Nothing", ()),))
    check_events(cnet, ["LocSucc"])
    with pytest.raises(UnknownNameError, match=r"'LocSuc'.*did you mean 'LocSucc'"):
        check_events(cnet, ["LocSuc"])


# ---------------------------------------------------------------------------------------------
# closure


def test_closure_runs_to_completion_highest_priority_first_then_file_order() -> None:
    cnet = make(
        [{"id": "S", "tokens": 1}, {"id": "A"}, {"id": "B"}, {"id": "C"}],
        [
            {"id": "first_in_file", "in": ["S"], "out": ["A"]},
            {"id": "urgent", "priority": 1, "in": ["S"], "out": ["B"]},
            {"id": "then", "in": ["B"], "out": ["C"]},
        ],
    )
    step = start(cnet)
    assert step.fired == ("urgent", "then")
    assert marking_to_dict(cnet, step.marking) == {"C": 1}
    assert step.by_event == ((None, ("urgent", "then")),)
    assert is_stable(cnet, step.marking)


def test_tie_is_broken_by_file_order() -> None:
    cnet = make(
        [{"id": "S", "tokens": 1}, {"id": "A"}, {"id": "B"}],
        [{"id": "ta", "in": ["S"], "out": ["A"]}, {"id": "tb", "in": ["S"], "out": ["B"]}],
    )
    assert start(cnet).fired == ("ta",)


def test_livelock_names_the_repeating_cycle() -> None:
    cnet = make(
        [{"id": "S", "tokens": 1}, {"id": "A"}, {"id": "B"}],
        [
            {"id": "enter", "in": ["S"], "out": ["A"]},
            {"id": "ab", "in": ["A"], "out": ["B"]},
            {"id": "ba", "in": ["B"], "out": ["A"]},
        ],
    )
    with pytest.raises(LivelockError) as exc:
        start(cnet, bound=50)
    assert sorted(exc.value.cycle) == ["ab", "ba"]
    assert exc.value.bound == 50
    assert "ab -> ba" in str(exc.value) or "ba -> ab" in str(exc.value)


def test_livelock_with_growing_tokens_reports_the_period() -> None:
    cnet = make([{"id": "S", "tokens": 1}], [{"id": "grow", "read": ["S"], "out": ["S"]}])
    with pytest.raises(LivelockError) as exc:
        close(cnet, initial_marking(cnet), bound=20)
    assert exc.value.cycle == ("grow",)


# ---------------------------------------------------------------------------------------------
# cycles


def test_run_cycle_dispatches_events_in_order_each_followed_by_its_closure() -> None:
    cnet = make(
        [{"id": "A", "tokens": 1}, {"id": "B"}, {"id": "C"}, {"id": "D"}],
        [
            {"id": "e1", "event": "E1", "in": ["A"], "out": ["B"]},
            {"id": "i1", "in": ["B"], "out": ["C"]},
            {"id": "e2", "event": "E2", "in": ["C"], "out": ["D"]},
        ],
    )
    step = run_cycle(cnet, initial_marking(cnet), ["E2", "E1", "E2"])
    assert step.by_event == (("E2", ()), ("E1", ("e1", "i1")), ("E2", ("e2",)))
    assert step.fired == ("e1", "i1", "e2")
    assert step.events == ("E2", "E1", "E2")
    assert marking_to_dict(cnet, step.marking) == {"D": 1}


def test_run_cycle_memo_returns_the_same_step_and_respects_the_bound() -> None:
    chain = [{"id": f"c{i}", "in": [f"Q{i}"], "out": [f"Q{i + 1}"]} for i in range(5)]
    cnet = make(
        [{"id": "S", "tokens": 1}] + [{"id": f"Q{i}"} for i in range(6)],
        [{"id": "go", "event": "Go", "in": ["S"], "out": ["Q0"]}, *chain],
    )
    m0 = initial_marking(cnet)
    first = run_cycle(cnet, m0, ["Go"])
    assert first.fired == ("go", "c0", "c1", "c2", "c3", "c4")
    assert run_cycle(cnet, m0, ("Go",)) is first  # memo hit
    assert run_cycle(cnet, list(m0), iter(["Go"])) is first  # any sequence types
    assert run_cycle(cnet, m0, ["Go"], memo=False) == first
    with pytest.raises(LivelockError) as exc:  # the memo never hides a bound violation
        run_cycle(cnet, m0, ["Go"], bound=3)
    assert exc.value.cycle == ("c3", "c4")  # no repetition: the firings past the bound
    assert run_cycle(cnet, m0, ["Go"], bound=5) is first  # exactly the bound is fine
    assert len(cnet.cycle_memo) == 1


def test_memo_stops_growing_at_its_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    import smartloc.net.engine as engine

    monkeypatch.setattr(engine, "MEMO_LIMIT", 2)
    cnet = make([{"id": "A", "tokens": 5}], [{"id": "t", "event": "E", "in": ["A"]}])
    m = initial_marking(cnet)
    for _ in range(4):
        m = run_cycle(cnet, m, ["E"]).marking
    assert m == (1,)
    assert len(cnet.cycle_memo) == 2


# ---------------------------------------------------------------------------------------------
# properties on random nets


@st.composite
def random_nets(draw: st.DrawFn) -> tuple[Any, Marking]:
    n_p = draw(st.integers(1, 6))
    n_t = draw(st.integers(1, 6))
    places = [
        {
            "id": f"p{i}",
            "tokens": draw(st.integers(0, 3)),
            **({"capacity": 4} if draw(st.booleans()) else {}),
        }
        for i in range(n_p)
    ]
    for p in places:
        p["tokens"] = min(p["tokens"], p.get("capacity", 99))
    arcs = st.dictionaries(st.sampled_from([p["id"] for p in places]), st.integers(1, 3))
    transitions = [
        {
            "id": f"t{j}",
            "in": draw(arcs),
            "out": draw(arcs),
            "read": draw(arcs),
            "inhibit": draw(arcs),
            "priority": draw(st.integers(0, 2)),
            **({"event": draw(st.sampled_from(["E", "F"]))} if draw(st.booleans()) else {}),
        }
        for j in range(n_t)
    ]
    cnet = make(places, transitions)
    return cnet, initial_marking(cnet)


def _enabled_by_arrays(cnet: Any, m: Marking, t: int) -> bool:
    """The DESIGN section 4 definition, evaluated on the numpy arrays (independent path)."""
    mv = np.array(m)
    after = mv - cnet.pre[t] + cnet.post[t]
    return bool(
        np.all(mv >= cnet.pre[t])
        and np.all(mv >= cnet.read[t])
        and np.all((cnet.inhibit[t] == 0) | (mv < cnet.inhibit[t]))
        and np.all(after <= cnet.capacity)
    )


@settings(max_examples=150, deadline=None)
@given(random_nets(), st.lists(st.integers(0, 5), max_size=15))
def test_fire_matches_the_array_definition_and_never_goes_negative(
    case: tuple[Any, Marking], choices: list[int]
) -> None:
    cnet, m = case
    for c in choices:
        ok = [t for t in range(cnet.n_transitions) if _enabled_by_arrays(cnet, m, t)]
        assert enabled(cnet, m) == tuple(cnet.transitions[t] for t in ok)
        for t in range(cnet.n_transitions):
            assert (why_disabled(cnet, m, t) == "") == (t in ok)
        if not ok:
            t = c % cnet.n_transitions
            with pytest.raises(TransitionNotEnabledError):
                fire(cnet, m, t)
            return
        t = ok[c % len(ok)]
        nxt = fire(cnet, m, t)
        assert nxt == tuple(int(x) for x in np.array(m) - cnet.pre[t] + cnet.post[t])
        assert min(nxt, default=0) >= 0
        assert all(n <= cap for n, cap in zip(nxt, cnet.capacity, strict=True))
        m = nxt


@settings(max_examples=100, deadline=None)
@given(random_nets(), st.lists(st.sampled_from(["E", "F", "G"]), max_size=4))
def test_cycles_end_stable_and_replay_exactly(case: tuple[Any, Marking], events: list[str]) -> None:
    cnet, _ = case
    try:
        m0 = start(cnet, bound=60).marking
        step = run_cycle(cnet, m0, events, bound=60)
    except LivelockError as exc:
        assert exc.cycle  # a livelock always names its transitions
        return
    assert is_stable(cnet, step.marking)
    assert step == run_cycle(cnet, m0, events, bound=60)
    assert step == run_cycle(cnet, m0, events, bound=60, memo=False)
    # the cycle equals dispatch + close per event, composed by hand
    m = m0
    for i, e in enumerate(events):
        d = dispatch(cnet, m, e)
        c = close(cnet, d.marking, bound=60)
        assert step.by_event[i] == (e, d.fired + c.fired)
        m = c.marking
    assert m == step.marking
    # the recorded firings replay through fire() to the same marking
    m = m0
    for t in step.fired:
        m = fire(cnet, m, t)
    assert m == step.marking
    assert tuple(t for _, ts in step.by_event for t in ts) == step.fired


def test_docs_engine_examples_run(monkeypatch: pytest.MonkeyPatch) -> None:
    import doctest

    from tests.conftest import REPO

    monkeypatch.chdir(REPO)  # the examples use paths relative to the checkout
    result = doctest.testfile(str(REPO / "docs" / "engine.md"), module_relative=False)
    assert result.attempted >= 15
    assert result.failed == 0
