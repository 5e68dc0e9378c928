"""nets/smart_localization_timeout.yaml: smart localization with a way out of a skipped update.

The shipped net leaves P12 ("Please move back.", update skipped) only on NotObstacles; when the
monitors keep raising NotLocSucc + Obstacles (the crowd judged at a wrong odometry pose) the
update stays skipped for good. The timeout net adds UpdateTimeout, P13 and t14..t17; the
``update_timeout`` monitor raises the event. Its properties are also verified by
``tests/net/test_verify.py::test_every_shipped_net_verifies`` (every net in nets/).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.net.behaviour_graph import BehaviourOptions, cycles_from_patterns
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.engine import initial_marking, marking_to_dict, run_cycle
from smartloc.net.io import load_net
from smartloc.net.verify import VerifyOptions, verify_file
from smartloc.resources import find_bundled_net
from tests.conftest import REPO
from tests.net.reach_helpers import engine_graph, snakes_markings

TIMEOUT = REPO / "nets" / "smart_localization_timeout.yaml"
SHIPPED = REPO / "nets" / "smart_localization.yaml"

#: Properties of the shipped net the timeout net narrows, with the timeout net's formula.
NARROWED = {
    "obstacles_stop_the_update_in_one_cycle": "AG (!P13 -> AX[Obstacles] P12)",
    "invariant_crowd": "invariant(P9 + P10 + P13 == 1)",
}

MONITOR_EVENTS = [
    "LocSucc",
    "NotLocSucc",
    "Obstacles",
    "NotObstacles",
    "LocalizerFault",
    "MonitorFault",
]


@cache
def _compiled(path: Path) -> CompiledNet:
    return compile_net(load_net(path))


def _stuck(*extra: str) -> VerifyOptions:
    """The behaviour graph of a monitor stuck at NotLocSucc + Obstacles (plus other cycles)."""
    cycles = cycles_from_patterns(["NotLocSucc,Obstacles", *extra])
    return VerifyOptions(behaviour=BehaviourOptions(cycles=cycles))


def test_it_is_a_shipped_net_found_by_name() -> None:
    assert find_bundled_net("smart_localization_timeout") == TIMEOUT
    assert load_net(TIMEOUT).name == "smart_localization_timeout"
    assert TIMEOUT.with_suffix(".pnml").is_file()


def test_every_property_passes() -> None:
    report = verify_file(TIMEOUT)
    failed = [r.name for r in report.properties if not r.passed]
    assert not failed
    assert report.graphs["behaviour"].states == 9 and report.graphs["plain"].states == 96
    assert len(report.properties) == 34


def test_its_plain_state_space_equals_snakes_and_a_bfs_over_the_engine() -> None:
    cnet = compile_net(load_net(TIMEOUT))
    ours, _ = engine_graph(cnet)
    assert len(ours) == 96
    assert snakes_markings(cnet) == ours


def test_it_is_the_shipped_net_plus_the_timeout() -> None:
    shipped, timeout = load_net(SHIPPED), load_net(TIMEOUT)
    assert [p.id for p in timeout.places] == [*(p.id for p in shipped.places), "P13"]
    assert timeout.places[: len(shipped.places)] == shipped.places
    assert timeout.transitions[: len(shipped.transitions)] == shipped.transitions
    assert [t.id for t in timeout.transitions[len(shipped.transitions) :]] == [
        "t14",
        "t15",
        "t16",
        "t17",
    ]
    assert timeout.actions == shipped.actions
    ours = {p.name: p.formula.strip() for p in timeout.properties}
    for prop in shipped.properties:
        assert ours[prop.name] == NARROWED.get(prop.name, prop.formula.strip()), prop.name


def test_the_shipped_net_traps_the_update_and_the_timeout_net_does_not() -> None:
    trap = "AG (P12 -> AX P12)"
    (shipped,) = verify_file(SHIPPED, select=[trap], options=_stuck()).properties
    assert shipped.holds  # once skipped, skipped for good
    with_timeout = _stuck("NotLocSucc,Obstacles,UpdateTimeout")
    held, way_out = verify_file(
        TIMEOUT, select=[trap, "AG (P12 -> EX P11)"], options=with_timeout
    ).properties
    assert not held.holds and way_out.holds
    assert [s.describe() for s in held.trace] == [
        "start -> {P2, P3, P5, P10, P11}",
        "NotLocSucc+Obstacles: t3 t11 -> {P2, P3, P5, P9, P12}",
        "NotLocSucc+Obstacles+UpdateTimeout: t14 t15 -> {P2, P3, P5, P11, P13}",
    ]


def test_the_timeout_runs_the_update_until_localization_succeeds() -> None:
    cnet = compile_net(load_net(TIMEOUT))
    m = initial_marking(cnet)
    seen = []
    for events in (
        ("NotLocSucc", "Obstacles"),
        ("NotLocSucc", "Obstacles"),
        ("NotLocSucc", "Obstacles", "UpdateTimeout"),
        ("NotLocSucc", "Obstacles"),
        ("LocSucc", "NotObstacles"),
        ("NotLocSucc", "Obstacles"),
    ):
        step = run_cycle(cnet, m, events)
        m = step.marking
        marked = {p for p, n in marking_to_dict(cnet, m).items() if n}
        seen.append((marked, step.fired))
    assert seen == [
        ({"P2", "P3", "P5", "P9", "P12"}, ("t3", "t11")),  # crowded: update skipped
        ({"P2", "P3", "P5", "P9", "P12"}, ()),  # stuck, as in the shipped net
        ({"P2", "P3", "P5", "P13", "P11"}, ("t14", "t15")),  # the timeout runs the update
        ({"P2", "P3", "P5", "P13", "P11"}, ()),  # Obstacles ignored while suspended
        ({"P1", "P4", "P7", "P10", "P11"}, ("t1", "t16", "t5", "t7", "t9")),  # located
        ({"P2", "P3", "P6", "P9", "P12"}, ("t2", "t6", "t10", "t3", "t11")),  # crowd rule back
    ]


@settings(max_examples=150, deadline=None)
@given(
    st.lists(st.lists(st.sampled_from([*MONITOR_EVENTS, "UpdateTimeout"]), max_size=4), max_size=25)
)
def test_without_update_timeout_it_runs_like_the_shipped_net(cycles: list[list[str]]) -> None:
    """Until the first UpdateTimeout both nets reach the same markings (P13 never marked);
    with it, the crowd subsystem keeps exactly one token and P12 is never held with P13."""
    shipped, timeout = _compiled(SHIPPED), _compiled(TIMEOUT)
    ms, mt = initial_marking(shipped), initial_marking(timeout)
    diverged = False
    for events in cycles:
        diverged = diverged or "UpdateTimeout" in events
        mt = run_cycle(timeout, mt, events).marking
        marked = marking_to_dict(timeout, mt)
        assert sum(marked.get(p, 0) for p in ("P9", "P10", "P13")) == 1
        assert not (marked.get("P13") and marked.get("P12"))
        if not diverged:
            ms = run_cycle(shipped, ms, [e for e in events if e != "UpdateTimeout"]).marking
            assert marking_to_dict(shipped, ms) == marked
