"""nets/lem_then_mcl.yaml: the LEM stage in front of smart localization, through the engine."""

from __future__ import annotations

import pytest

from smartloc.net.behaviour_graph import BehaviourOptions, cycles_from_patterns
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.engine import Marking, marking_to_dict, run_cycle, start
from smartloc.net.model import Net
from smartloc.net.verify import VerifyOptions, verify_net
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO

NET_FILE = REPO / "nets" / "lem_then_mcl.yaml"
BASE_FILE = REPO / "nets" / "smart_localization.yaml"


@pytest.fixture(scope="module")
def net() -> Net:
    return load_net_yaml(NET_FILE)


@pytest.fixture(scope="module")
def cnet(net: Net) -> CompiledNet:
    return compile_net(net)


def marked(cnet: CompiledNet, m: Marking) -> set[str]:
    return set(marking_to_dict(cnet, m))


def cycle(cnet: CompiledNet, m: Marking, *events: str) -> tuple[Marking, tuple[str, ...]]:
    step = run_cycle(cnet, m, events, memo=False)
    return step.marking, step.fired


def test_the_smart_localization_part_is_the_shipped_net_unchanged(net: Net) -> None:
    base = load_net_yaml(BASE_FILE)
    ours = {t.id: t for t in net.transitions}
    for t in base.transitions:
        assert ours[t.id].model_dump() == t.model_dump()
    by_id = {p.id: p for p in net.places}
    for p in base.places:
        assert by_id[p.id].model_dump() == p.model_dump()
    for place, acts in base.actions.items():
        assert net.actions[place] == acts


def test_lem_locates_then_seeded_mcl_matches_and_hands_over(cnet: CompiledNet) -> None:
    m = start(cnet).marking
    assert marked(cnet, m) == {"P2", "P3", "P5", "P10", "P11", "P13"}
    m, fired = cycle(cnet, m, "NotLocSucc", "NotObstacles")
    assert fired == () and "P13" in marked(cnet, m)  # still searching
    m, fired = cycle(cnet, m, "NotLocSucc", "NotObstacles", "SubdivisionLocated")
    assert fired == ("t14",)
    assert marked(cnet, m) == {"P2", "P3", "P5", "P10", "P11", "P14"}
    # the seeded belief converges: located again, no match yet -> nothing changes (no reseed)
    m, fired = cycle(cnet, m, "NotLocSucc", "NotObstacles", "SubdivisionLocated")
    assert fired == () and "P7" not in marked(cnet, m)
    m, fired = cycle(cnet, m, "LocSucc", "NotObstacles", "SubdivisionLocated")
    assert fired[:2] == ("t1", "t15")
    assert marked(cnet, m) == {"P1", "P4", "P7", "P10", "P11", "P15"}
    # from here on the ordinary logic: the crowd gives odometry and "please move back"
    m, _ = cycle(cnet, m, "NotLocSucc", "Obstacles", "SubdivisionLocated")
    assert marked(cnet, m) == {"P2", "P3", "P6", "P9", "P12", "P15"}


def test_mcl_converging_before_lem_skips_the_seeding(cnet: CompiledNet) -> None:
    m = start(cnet).marking
    m, fired = cycle(cnet, m, "LocSucc", "NotObstacles", "SubdivisionLocated")
    assert "t14" not in fired and "t16" in fired
    assert marked(cnet, m) == {"P1", "P4", "P7", "P10", "P11", "P15"}


def test_the_actions_seed_only_in_the_located_place(net: Net) -> None:
    seeding = [p for p, acts in net.actions.items() if "seed" in acts]
    assert seeding == ["P14"]
    assert net.actions["P14"] == {"seed": "located_subdivision"}


@pytest.mark.parametrize(
    "patterns",
    [
        (),
        (
            "LocSucc|NotLocSucc,Obstacles|NotObstacles,SubdivisionLocated",
            "LocSucc|NotLocSucc,Obstacles|NotObstacles",
            "LocalizerFault",
            "MonitorFault",
        ),
    ],
    ids=["one-event-per-cycle", "monitor-alphabet"],
)
def test_every_property_has_its_verdict_under_both_alphabets(
    net: Net, patterns: tuple[str, ...]
) -> None:
    opts = (
        VerifyOptions(behaviour=BehaviourOptions(cycles=cycles_from_patterns(patterns)))
        if patterns
        else None
    )
    report = verify_net(net, options=opts)
    failed = [r.name for r in report.properties if not r.passed]
    assert failed == []
    assert {"never_absolute_before_locsucc", "subdivision_located_leads_to_seeding"} <= {
        r.name for r in report.properties
    }


def _mutant(net: Net, *, drop_t16: bool, drop_read: bool) -> list[str]:
    transitions = [
        t.model_copy(update={"read": {}}) if t.id == "t14" and drop_read else t
        for t in net.transitions
        if not (drop_t16 and t.id == "t16")
    ]
    report = verify_net(net.model_copy(update={"transitions": transitions}))
    return [r.name for r in report.properties if not r.passed]


def test_the_properties_catch_a_broken_lem_stage(net: Net) -> None:
    """Mutants: the properties name exactly what each broken net gets wrong."""
    # without t16 a LocSucc while searching no longer ends the stage ...
    assert _mutant(net, drop_t16=True, drop_read=False) == ["locsucc_ends_the_lem_stage"]
    # ... and then only the read arc P2 -> t14 stops a located subdivision from reseeding
    # a tracking filter (and from publishing the absolute pose while seeded).
    assert _mutant(net, drop_t16=True, drop_read=True) == [
        "no_seeding_once_localized",
        "seeded_means_not_yet_absolute",
        "locsucc_ends_the_lem_stage",
    ]
