"""The shipped smart-localization net against seed 001 and the checks of ALGORITHMS.md II.6."""

from __future__ import annotations

import re
from collections import deque
from typing import Any

import numpy as np
import pytest

from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.engine import (
    Marking,
    dispatch,
    enabled,
    fire,
    initial_marking,
    is_stable,
    marking_from_places,
    marking_to_dict,
    run_cycle,
    start,
)
from smartloc.net.model import Net
from smartloc.net.scenario import bundled_scenario_names, find_scenario, run_scenario_file
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO

NET_FILE = REPO / "nets" / "smart_localization.yaml"
SEEDS = REPO.parent / "shared" / "seeds"
PAPER_EVENTS = ("LocSucc", "NotLocSucc", "Obstacles", "NotObstacles")


@pytest.fixture(scope="module")
def net() -> Net:
    return load_net_yaml(NET_FILE)


@pytest.fixture(scope="module")
def cnet(net: Net) -> CompiledNet:
    return compile_net(net)


def places(cnet: CompiledNet, m: Marking) -> set[str]:
    d = marking_to_dict(cnet, m)
    assert set(d.values()) <= {1}
    return set(d)


def marked(*names: str) -> set[str]:
    return set(names)


# ---------------------------------------------------------------------------------------------
# the file itself


def test_file_header_points_editors_at_the_schema() -> None:
    first = NET_FILE.read_text(encoding="utf-8").splitlines()[0]
    assert first == "# yaml-language-server: $schema=../docs/net.schema.json"


def test_initial_marking_and_actions(net: Net, cnet: CompiledNet) -> None:
    assert places(cnet, initial_marking(cnet)) == marked("P2", "P3", "P5", "P10", "P11")
    assert net.actions == {
        "P1": {"samples": "tracking"},
        "P2": {"samples": "global"},
        "P3": {"motion": "random"},
        "P4": {"motion": "planned"},
        "P5": {"pose_source": "none"},
        "P6": {"pose_source": "odometry"},
        "P7": {"pose_source": "localizer"},
        "P11": {"update": "normal"},
        "P12": {"say": "Please move back.", "update": "skip"},
    }
    assert set(net.events) == {*PAPER_EVENTS, "LocalizerFault", "MonitorFault"}
    assert "LocalizerFault" in net.description and "MonitorFault" in net.description


def test_labels_are_table_1_of_the_paper(net: Net) -> None:
    seed = next(iter(sorted(SEEDS.glob("001_*.txt"))), None) if SEEDS.is_dir() else None
    if seed is None:
        pytest.skip(f"seed 001 text is absent (looked in {SEEDS})")
    table: dict[str, str] = {}
    text = seed.read_text(encoding="utf-8")
    body = text.split("Table 1 Description of places and transitions", 1)[1]
    for line in body.splitlines():
        match = re.match(r"^([Pt]\d+)\t(.+)$", line)
        if match:
            table[match.group(1)] = match.group(2).strip()
        if line.startswith("PN of localization"):
            break
    assert len(table) == 24
    for p in net.places:
        assert p.label == table[p.id], p.id
    for t in net.transitions:
        if t.id in table:
            assert t.label == table[t.id], t.id
            if t.id in ("t1", "t2", "t3", "t4"):
                assert t.event is not None and t.event in t.label
            else:
                assert t.event is None


# ---------------------------------------------------------------------------------------------
# ALGORITHMS.md II.6 "hand and script check", step by step through the engine


def test_check_1_start_notlocsucc_changes_nothing(cnet: CompiledNet) -> None:
    first = start(cnet)
    assert first.fired == ()
    m = first.marking
    assert places(cnet, m) == marked("P2", "P3", "P5", "P10", "P11")
    assert "t2" not in enabled(cnet, m)  # "t2 is not enabled so the transition cannot be fired"
    step = run_cycle(cnet, m, ["NotLocSucc", "NotObstacles"])
    assert step.fired == ()
    assert step.marking == m


def test_check_2_locsucc_goes_through_the_stated_markings(cnet: CompiledNet) -> None:
    m = start(cnet).marking
    d = dispatch(cnet, m, "LocSucc")
    assert d.fired == ("t1",)
    assert places(cnet, d.marking) == marked("P1", "P3", "P5", "P10", "P11")
    m = fire(cnet, d.marking, "t5")
    assert places(cnet, m) == marked("P1", "P4", "P5", "P10", "P11")
    m = fire(cnet, m, "t7")
    assert places(cnet, m) == marked("P1", "P4", "P8", "P10", "P11")
    m = fire(cnet, m, "t9")
    assert places(cnet, m) == marked("P1", "P4", "P7", "P10", "P11")
    assert is_stable(cnet, m)
    # the engine's cycle gives the same firing order and result
    cycle = run_cycle(cnet, start(cnet).marking, ["LocSucc"])
    assert cycle.fired == ("t1", "t5", "t7", "t9")
    assert cycle.marking == m
    # a repeat LocSucc changes nothing (t1 disabled)
    again = run_cycle(cnet, m, ["LocSucc"])
    assert again.fired == () and again.marking == m


def test_check_3_crowd(cnet: CompiledNet) -> None:
    localized = marking_from_places(cnet, ["P1", "P4", "P7", "P10", "P11"])
    d = dispatch(cnet, localized, "NotLocSucc")
    assert places(cnet, d.marking) == marked("P2", "P4", "P7", "P10", "P11")
    m = fire(cnet, d.marking, "t6")
    assert places(cnet, m) == marked("P2", "P3", "P7", "P10", "P11")
    m = fire(cnet, m, "t10")
    assert places(cnet, m) == marked("P2", "P3", "P6", "P10", "P11")  # odometry pose
    assert is_stable(cnet, m)
    step = run_cycle(cnet, localized, ["NotLocSucc", "Obstacles"])
    assert step.by_event == (("NotLocSucc", ("t2", "t6", "t10")), ("Obstacles", ("t3", "t11")))
    # variant B keeps the crowd token in P9 (read by t11); "please move back", no update
    assert places(cnet, step.marking) == marked("P2", "P3", "P6", "P9", "P12")
    still = run_cycle(cnet, step.marking, ["NotLocSucc", "Obstacles"])
    assert still.fired == () and still.marking == step.marking


def test_check_4_people_leave(cnet: CompiledNet) -> None:
    crowded = marking_from_places(cnet, ["P2", "P3", "P6", "P9", "P12"])
    step = run_cycle(cnet, crowded, ["NotLocSucc", "NotObstacles"])
    assert step.fired == ("t4", "t12")
    assert places(cnet, step.marking) == marked("P2", "P3", "P6", "P10", "P11")
    back = run_cycle(cnet, step.marking, ["LocSucc", "NotObstacles"])
    assert back.fired == ("t1", "t5", "t8", "t9")
    assert places(cnet, back.marking) == marked("P1", "P4", "P7", "P10", "P11")


def test_localizer_fault_falls_back_to_dead_reckoning(cnet: CompiledNet) -> None:
    localized = marking_from_places(cnet, ["P1", "P4", "P7", "P10", "P11"])
    step = run_cycle(cnet, localized, ["LocalizerFault"])
    assert step.fired == ("t13", "t6", "t10")
    assert places(cnet, step.marking) == marked("P2", "P3", "P6", "P10", "P11")
    # a fault while not localized changes nothing
    assert run_cycle(cnet, start(cnet).marking, ["LocalizerFault"]).fired == ()


def test_monitor_fault_demotes_like_notlocsucc(cnet: CompiledNet) -> None:
    """Without the monitors' check the localizer is not trusted: P1 -> P2, odometry."""
    localized = marking_from_places(cnet, ["P1", "P4", "P7", "P10", "P11"])
    step = run_cycle(cnet, localized, ["MonitorFault"])
    assert step.fired == ("t13m", "t6", "t10")
    assert places(cnet, step.marking) == marked("P2", "P3", "P6", "P10", "P11")
    # raised after the other monitors' events: a LocSucc of the same cycle does not stand
    both = run_cycle(cnet, localized, ["LocSucc", "NotObstacles", "MonitorFault"])
    assert places(cnet, both.marking) == marked("P2", "P3", "P6", "P10", "P11")
    assert run_cycle(cnet, start(cnet).marking, ["MonitorFault"]).fired == ()


@pytest.mark.parametrize("name", ["start", "locsucc", "crowd", "people_leave"])
def test_shipped_scenario_files_pass(name: str) -> None:
    assert name in bundled_scenario_names()
    result = run_scenario_file(find_scenario(name))
    assert result.ok, result.failures()
    assert all(c.expected is not None and c.expected_fired is not None for c in result.cycles[1:])


# ---------------------------------------------------------------------------------------------
# II.6 point 5: exhaustive facts


def resting_markings(cnet: CompiledNet, alphabet: list[list[str]]) -> set[Marking]:
    m0 = start(cnet).marking
    seen = {m0}
    todo = deque([m0])
    while todo:
        m = todo.popleft()
        for events in alphabet:
            nxt = run_cycle(cnet, m, events).marking
            assert is_stable(cnet, nxt)
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


SIX_RESTING = {
    frozenset(s.split())
    for s in (
        "P2 P3 P5 P10 P11",
        "P2 P3 P5 P9 P12",
        "P2 P3 P6 P10 P11",
        "P2 P3 P6 P9 P12",
        "P1 P4 P7 P10 P11",
        "P1 P4 P7 P9 P12",
    )
}


def test_variant_b_has_six_resting_markings(cnet: CompiledNet) -> None:
    singles = [[e] for e in cnet.net.events]
    pairs = [
        order
        for a in ("LocSucc", "NotLocSucc")
        for b in ("Obstacles", "NotObstacles")
        for order in ([a, b], [b, a])
    ]
    for alphabet in (singles, pairs, [*pairs, ["LocalizerFault"], ["MonitorFault"]]):
        found = {frozenset(places(cnet, m)) for m in resting_markings(cnet, alphabet)}
        assert found == SIX_RESTING


def variant_a(net: Net) -> Net:
    """Variant A of II.6: P9/P10 are signal places (t3/t4 produce, t11/t12 consume)."""
    data: dict[str, Any] = net.model_dump(by_alias=True)
    for p in data["places"]:
        p["tokens"] = 1 if p["id"] in ("P2", "P3", "P5", "P11") else 0
    for t in data["transitions"]:
        if t["id"] == "t3":
            t["in"] = {}
        if t["id"] == "t4":
            t["in"] = {}
        if t["id"] in ("t11", "t12"):
            t["in"] = {**t["in"], **t["read"]}
            t["read"] = {}
    return Net.model_validate(data)


def test_variant_a_has_six_resting_markings_with_signal_places_cleared(net: Net) -> None:
    cnet = compile_net(variant_a(net))
    signal = [cnet.place_index["P9"], cnet.place_index["P10"]]

    def cycle(m: Marking, events: list[str]) -> Marking:
        out = list(run_cycle(cnet, m, events).marking)
        for i in signal:  # "any token still there at the end of the cycle is removed"
            out[i] = 0
        return Marking(out)

    m0 = start(cnet).marking
    assert places(cnet, m0) == marked("P2", "P3", "P5", "P11")
    seen = {m0}
    todo = [m0]
    while todo:
        m = todo.pop()
        for e in PAPER_EVENTS:
            nxt = cycle(m, [e])
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    assert len(seen) == 6
    # the literal markings of the paper's scenarios are among them
    literal = {frozenset(places(cnet, m)) for m in seen}
    assert frozenset({"P1", "P4", "P7", "P11"}) in literal
    assert frozenset({"P2", "P3", "P6", "P12"}) in literal
    assert frozenset({"P2", "P3", "P6", "P11"}) in literal


def plain_reachable(cnet: CompiledNet) -> set[Marking]:
    """Interleaving reachability graph: any enabled transition may fire, events ignored."""
    m0 = initial_marking(cnet)
    seen = {m0}
    todo = [m0]
    while todo:
        m = todo.pop()
        for t in enabled(cnet, m):
            nxt = fire(cnet, m, t)
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


INVARIANTS = [("P1", "P2"), ("P3", "P4"), ("P5", "P6", "P7", "P8"), ("P9", "P10"), ("P11", "P12")]


def test_one_safe_and_five_p_invariants(cnet: CompiledNet) -> None:
    reach = plain_reachable(cnet)
    assert all(max(m) <= 1 for m in reach)
    assert len(reach) == 64  # = 2*2*4*2*2: events ignored, every combination is reached
    for group in INVARIANTS:
        idx = [cnet.place_index[p] for p in group]
        assert all(sum(m[i] for i in idx) == 1 for m in reach), group
        y = np.zeros(cnet.n_places, dtype=np.int64)
        y[idx] = 1
        assert not np.any(cnet.change @ y), group  # y . C = 0: a structural P-invariant
    covered = {p for group in INVARIANTS for p in group}
    assert covered == set(cnet.places)


def test_every_stable_marking_has_one_action_per_subsystem(net: Net, cnet: CompiledNet) -> None:
    for m in resting_markings(cnet, [[e] for e in net.events]):
        keys = [k for p in places(cnet, m) for k in net.actions.get(p, {})]
        assert sorted(keys) == sorted(
            ["samples", "motion", "pose_source", "update"]
            + (["say"] if "P12" in places(cnet, m) else [])
        )
