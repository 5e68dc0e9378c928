"""docs/examples/update_timeout_net.yaml: a timeout out of a skipped update (not a shipped net).

The shipped net leaves P12 ("Please move back.", update skipped) only on NotObstacles; when the
monitors keep raising NotLocSucc + Obstacles (the crowd judged at a wrong odometry pose) the
update stays skipped for good. The example adds UpdateTimeout, P13 and t14..t17.
"""

from __future__ import annotations

from smartloc.net.behaviour_graph import BehaviourOptions, cycles_from_patterns
from smartloc.net.compiled import compile_net
from smartloc.net.engine import initial_marking, marking_to_dict, run_cycle
from smartloc.net.io import load_net
from smartloc.net.verify import VerifyOptions, verify_file
from tests.conftest import REPO

EXAMPLE = REPO / "docs" / "examples" / "update_timeout_net.yaml"
SHIPPED = REPO / "nets" / "smart_localization.yaml"

#: Properties of the shipped net the example narrows, with the example's formula.
NARROWED = {"obstacles_stop_the_update_in_one_cycle": "AG (!P13 -> AX[Obstacles] P12)"}


def _stuck(*extra: str) -> VerifyOptions:
    """The behaviour graph of a monitor stuck at NotLocSucc + Obstacles (plus other cycles)."""
    cycles = cycles_from_patterns(["NotLocSucc,Obstacles", *extra])
    return VerifyOptions(behaviour=BehaviourOptions(cycles=cycles))


def test_every_property_of_the_example_passes() -> None:
    report = verify_file(EXAMPLE)
    failed = [r.name for r in report.properties if not r.passed]
    assert not failed
    assert report.graphs["behaviour"].states == 9 and report.graphs["plain"].states == 96
    assert len(report.properties) == 33


def test_it_keeps_the_shipped_nets_properties() -> None:
    shipped = {p.name: p.formula.strip() for p in load_net(SHIPPED).properties}
    example = {p.name: p.formula.strip() for p in load_net(EXAMPLE).properties}
    for name, formula in shipped.items():
        if name == "invariant_crowd":
            assert example[name] == "invariant(P9 + P10 + P13 == 1)"
        else:
            assert example[name] == NARROWED.get(name, formula), name


def test_the_shipped_net_traps_the_update_and_the_example_does_not() -> None:
    trap = "AG (P12 -> AX P12)"
    (shipped,) = verify_file(SHIPPED, select=[trap], options=_stuck()).properties
    assert shipped.holds  # once skipped, skipped for good
    with_timeout = _stuck("NotLocSucc,Obstacles,UpdateTimeout")
    held, way_out = verify_file(
        EXAMPLE, select=[trap, "AG (P12 -> EX P11)"], options=with_timeout
    ).properties
    assert not held.holds and way_out.holds
    assert [s.describe() for s in held.trace] == [
        "start -> {P2, P3, P5, P10, P11}",
        "NotLocSucc+Obstacles: t3 t11 -> {P2, P3, P5, P9, P12}",
        "NotLocSucc+Obstacles+UpdateTimeout: t14 t15 -> {P2, P3, P5, P11, P13}",
    ]


def test_the_timeout_runs_the_update_until_localization_succeeds() -> None:
    cnet = compile_net(load_net(EXAMPLE))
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
