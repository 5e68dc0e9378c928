"""Per-world demo lookup, the scenario's start, and the story's LEM chapter (no runs)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.demo import (
    DEFAULT_WORLD,
    DEMO_WORLDS,
    DemoRun,
    DemoScenario,
    LemContext,
    apply_scenario,
    bundled_config_path,
    bundled_scenario_path,
    draw_start,
    load_scenario,
    prepare_demo,
    start_pose,
    tell_story,
)
from smartloc.errors import ConfigError
from smartloc.sim.geometry import point_in_polygon
from smartloc.sim.world import load_world


def test_each_demo_world_has_its_bundled_pair() -> None:
    assert DEFAULT_WORLD == "exhibition_hall"
    assert set(DEMO_WORLDS) == {"exhibition_hall", "office_floor"}
    for world in DEMO_WORLDS:
        assert bundled_config_path(world).is_file()
        assert bundled_scenario_path(world).is_file()
    assert bundled_config_path().name == "exhibition_hall.robot.yaml"
    assert bundled_scenario_path().name == "exhibition_hall.scenario.yaml"
    assert bundled_config_path("office_floor").name == "office_floor.robot.yaml"
    assert bundled_config_path("corridor") == bundled_config_path()  # no demo of its own


@pytest.fixture(scope="module")
def office() -> DemoRun:
    """One prepared office demo (building its LEM set takes seconds)."""
    return prepare_demo(world="office_floor", seed=3)


def test_office_floor_world_picks_its_config_and_scenario(office: DemoRun) -> None:
    demo = office
    assert demo.config_path == bundled_config_path("office_floor")
    assert demo.scenario_path == bundled_scenario_path("office_floor")
    assert demo.world.name == "office_floor"
    assert demo.loaded.net.name == "lem_then_mcl"
    assert [p.name for p in demo.loaded.localizers] == ["mcl", "dead_reckoning", "lem"]
    assert [p.name for p in demo.loaded.monitors] == ["smart_monitors", "lem_monitor"]
    assert "seed" in [p.name for p in demo.loaded.behaviours]
    assert demo.loaded.primary == "mcl"


def test_the_hall_stays_the_default() -> None:
    hall = prepare_demo(seed=1)
    assert hall.config_path == bundled_config_path()
    assert hall.scenario_path == bundled_scenario_path()
    assert hall.world.name == "exhibition_hall" and hall.loaded.net.name == "smart_localization"
    assert hall.start == tuple(load_world("exhibition_hall").model.robot.start)


def test_a_world_without_a_demo_runs_under_the_halls_config_or_says_why() -> None:
    with pytest.raises(ConfigError) as info:
        prepare_demo(world="corridor", seed=1)  # the hall's 30 people do not fit
    text = str(info.value)
    assert "exhibition_hall.robot.yaml" in text and "room for 0..10" in text
    assert "--config" in text


def test_an_explicit_config_brings_its_worlds_scenario() -> None:
    from smartloc.bench.lem_demo import without_lem_stage
    from smartloc.registry import build_registry

    registry = build_registry()
    # the office config (without its LEM stage, which would build the LEM set): its world
    loaded = without_lem_stage(bundled_config_path("office_floor"), registry)
    demo = prepare_demo(loaded, seed=1, registry=registry)
    assert demo.scenario_path == bundled_scenario_path("office_floor")
    assert demo.world.name == "office_floor"
    assert demo.config_path == bundled_config_path("office_floor")


def test_random_start_is_drawn_from_the_simulator_seed_inside_a_subdivision(
    office: DemoRun,
) -> None:
    world, scenario = load_world("office_floor"), office.scenario
    assert office.start == start_pose(scenario, world, office.sim_seed)
    assert office.source.simulator.world.model.robot.start == office.start
    a = start_pose(scenario, world, 11)
    assert a == start_pose(scenario, world, 11) != start_pose(scenario, world, 12)
    for sim_seed in range(20):
        pose = start_pose(scenario, world, sim_seed)
        assert pose is not None
        x, y, heading = pose
        assert world.clearance_at(x, y) >= scenario.start_clearance_m
        assert any(point_in_polygon([[x, y]], cell.polygon)[0] for cell in world.cells)
        assert -180.0 <= heading <= 180.0
    hall = load_scenario(bundled_scenario_path())
    assert start_pose(hall, load_world("exhibition_hall"), 5) is None  # start: world


def test_draw_start_refuses_an_impossible_clearance() -> None:
    world = load_world("office_floor")
    with pytest.raises(ConfigError, match="start_clearance_m"):
        draw_start(world, 50.0, np.random.default_rng(0))


def test_a_fixed_start_in_a_wall_is_located(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("format: 1\nduration_s: 5\nstart: [0.0, 3.0, 0]\n", encoding="utf-8")
    world = load_world("office_floor")
    with pytest.raises(ConfigError) as info:
        load_scenario(path, world)
    text = str(info.value)
    assert "start (0.0, 3.0)" in text and ":3:" in text
    fine = tmp_path / "ok.yaml"
    fine.write_text("format: 1\nduration_s: 5\nstart: [4.0, 7.0, 90]\n", encoding="utf-8")
    moved = apply_scenario(world, load_scenario(fine, world))
    assert moved.model.robot.start == (4.0, 7.0, 90.0)


SQUARE_A = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
SQUARE_B = np.array([[4.0, 0.0], [8.0, 0.0], [8.0, 4.0], [4.0, 4.0]])


def _record(
    cycle: int, events: tuple[str, ...], source: str, pose: Any, best: int | None = None
) -> dict[str, Any]:
    figures = {} if best is None else {"lem_best": float(best)}
    return {
        "cycle": cycle,
        "time": cycle / 10,
        "events": list(events),
        "pose": pose,
        "pose_source": source,
        "figures": figures,
        "inputs": {"truth": [6.0, 2.0, 0.0]},  # the robot is in B
    }


def test_the_lem_chapter_judges_located_and_seeded_subdivisions(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("format: 1\nduration_s: 1\n", encoding="utf-8")
    scenario = load_scenario(path)
    records = [
        _record(0, ("NotLocSucc",), "none", None),
        _record(1, ("NotLocSucc", "SubdivisionLocated"), "none", None, best=0),  # wrong: A
        _record(2, ("NotLocSucc", "SubdivisionLocated"), "none", None, best=1),
        _record(3, ("LocSucc",), "localizer", [6.1, 2.0, 0.0]),
        _record(4, ("LocSucc",), "localizer", [6.0, 2.1, 0.0]),
    ]
    context = LemContext((("A", SQUARE_A), ("B", SQUARE_B)), seedings=((2, "B"),))
    story = tell_story(records, scenario, context)
    lem = story.lem
    assert lem is not None
    assert (lem.located, lem.located_region, lem.located_truth) == (1, "A", "B")
    assert lem.located_right is False
    assert (lem.seeded, lem.seeded_region, lem.seeded_right) == (2, "B", True)
    assert lem.locsucc_after_seeding == 3 and lem.right_absolute_after_seeding == 3
    assert lem.first_locsucc == 3 and lem.wrong_absolute_before_locsucc == 0
    assert story.ok
    assert story.to_json()["lem"]["seeded_right"] is True
    assert context.to_json() == {"subdivisions": ["A", "B"], "seedings": [[2, "B"]]}
    assert tell_story(records, scenario).lem is None  # no context: no LEM chapter


def test_the_lem_checks_fail_when_locsucc_came_first(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("format: 1\nduration_s: 1\n", encoding="utf-8")
    records = [
        _record(0, ("NotLocSucc",), "none", None),
        _record(1, ("LocSucc",), "localizer", [1.0, 1.0, 0.0]),  # wrong, before LEM
        _record(2, ("LocSucc", "SubdivisionLocated"), "localizer", [6.0, 2.0, 0.0], best=1),
    ]
    context = LemContext((("A", SQUARE_A), ("B", SQUARE_B)), seedings=())
    story = tell_story(records, load_scenario(path), context)
    failed = {c.name for c in story.checks if not c.ok}
    assert failed == {"lem.seeded", "lem.locsucc_after_seeding"}
    assert story.lem is not None and story.lem.seeded_right is None
    assert story.lem.located_right is True
    assert story.wrong_absolute == 1


def test_docs_explain_every_office_option_the_hall_does_not_share(repo_root: Path) -> None:
    import yaml

    page = (repo_root / "docs" / "demo.md").read_text(encoding="utf-8")
    section = page[page.index("## The office floor") :]
    rows = [line for line in section.splitlines() if line.startswith("| `")]

    def options(world: str) -> dict[tuple[str, str], Any]:
        config = yaml.safe_load(bundled_config_path(world).read_text(encoding="utf-8"))
        parts = [*config["localizers"], *config["monitors"]]
        return {(p["plugin"], k): v for p in parts for k, v in p.get("options", {}).items()}

    hall = options("exhibition_hall")
    own = {key for key, value in options("office_floor").items() if hall.get(key) != value}
    assert own, "the office config differs from the hall's in nothing?"
    missing = [
        f"{plugin}.{key}"
        for plugin, key in sorted(own)
        if not any(f"`{plugin}.{key}`" in r for r in rows)
    ]
    assert not missing, f"docs/demo.md's office section does not explain {missing}"


_EVENTS = ("LocSucc", "NotLocSucc", "SubdivisionLocated")


@st.composite
def _runs(draw: st.DrawFn) -> tuple[list[dict[str, Any]], tuple[tuple[int, str], ...]]:
    n = draw(st.integers(1, 30))
    records = []
    for cycle in range(n):
        events = tuple(e for e in _EVENTS if draw(st.booleans()))
        source = draw(st.sampled_from(("none", "odometry", "localizer")))
        x = draw(st.floats(0.5, 7.5))
        best = draw(st.sampled_from((None, 0, 1)))
        records.append(_record(cycle, events, source, [x, 2.0, 0.0], best=best))
    seedings = tuple(
        (c, draw(st.sampled_from(("A", "B"))))
        for c in sorted(draw(st.sets(st.integers(0, n - 1), max_size=2)))
    )
    return records, seedings


@settings(max_examples=150, deadline=None)
@given(_runs())
def test_the_lem_chapter_reads_what_the_records_say(
    run: tuple[list[dict[str, Any]], tuple[tuple[int, str], ...]],
) -> None:
    records, seedings = run
    scenario = DemoScenario(format=1, duration_s=1.0)
    context = LemContext((("A", SQUARE_A), ("B", SQUARE_B)), seedings)
    lem = tell_story(records, scenario, context).lem
    assert lem is not None
    located = [r["cycle"] for r in records if "SubdivisionLocated" in r["events"]]
    assert lem.located == (located[0] if located else None)
    assert (lem.located_right is None) == (lem.located is None)
    assert lem.seedings == len(seedings)
    assert lem.seeded == (seedings[0][0] if seedings else None)
    assert (lem.seeded_right is None) == (lem.seeded is None)
    if lem.seeded is not None:
        assert lem.seeded_truth == "B"  # every truth here is (6, 2), inside B
        assert lem.seeded_right == (lem.seeded_region == "B")
        after = lem.locsucc_after_seeding
        assert after is None or (after > lem.seeded and "LocSucc" in records[after]["events"])
    else:
        assert lem.locsucc_after_seeding is None and lem.right_absolute_after_seeding is None
    locsucc = [r["cycle"] for r in records if "LocSucc" in r["events"]]
    first = locsucc[0] if locsucc else len(records)
    wrong = sum(
        r["pose_source"] == "localizer" and abs(r["pose"][0] - 6.0) > 0.5 for r in records[:first]
    )
    assert lem.first_locsucc == (locsucc[0] if locsucc else None)
    assert lem.wrong_absolute_before_locsucc == wrong
