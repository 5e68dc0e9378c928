"""`smartloc demo --world my.yaml`: a world of one's own, as docs/simulator.md walks it."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.demo.run import bundled_config_path, prepare_demo
from smartloc.demo.scenario import DemoScenario, scenario_world_diagnostics
from smartloc.errors import ConfigError
from smartloc.sim.world import load_world
from tests.conftest import REPO

EXAMPLE = REPO / "docs" / "examples" / "my_lab"
LAB = EXAMPLE / "lab.yaml"
CONFIG = EXAMPLE / "lab.robot.yaml"
SCENARIO = EXAMPLE / "lab.scenario.yaml"


def test_the_example_config_is_the_halls_with_the_world_and_people_changed() -> None:
    hall = yaml.safe_load(bundled_config_path().read_text(encoding="utf-8"))
    lab = yaml.safe_load(CONFIG.read_text(encoding="utf-8"))
    assert lab["source"]["options"]["world"] == "lab.yaml"
    assert lab["source"]["options"]["people"] == load_world(LAB).model.people.max_count
    for data in (hall, lab):
        for key in ("name", "description"):
            data.pop(key)
        data["source"]["options"].pop("world")
        data["source"]["options"].pop("people")
    assert lab == hall  # so the page's "a copy of the hall's config" stays true


def test_the_halls_config_on_another_world_says_what_to_copy_and_where_the_steps_are() -> None:
    with pytest.raises(ConfigError) as info:
        prepare_demo(world=str(LAB))
    (diag,) = info.value.diagnostics
    assert "asks for 30 people but world 'my_lab' has room for 0..8" in diag.message
    assert f"copy {bundled_config_path()}" in diag.hint
    assert "`people: 8` or fewer" in diag.hint and "--config" in diag.hint
    assert "The demo in your own world" in diag.hint


def test_the_halls_scenario_on_another_world_is_refused_point_by_point() -> None:
    with pytest.raises(ConfigError) as info:
        prepare_demo(CONFIG)
    messages = [d.message for d in info.value.diagnostics]
    assert "a crowd of 12 people, but world 'my_lab' holds at most 8" in messages[0]
    # (8.0, 10.5) is beyond the L's walls, where the clearance is positive
    assert "kidnap target (8.0, 10.5) is outside the walls of world 'my_lab'" in messages[1]
    assert "no demo of its own, so the hall's scenario was used" in messages[-1]
    assert "--scenario" in info.value.diagnostics[-1].hint


def test_a_config_and_a_scenario_for_the_world_run(tmp_path: Path) -> None:
    demo = prepare_demo(CONFIG, SCENARIO)
    assert demo.world.name == "my_lab" and demo.cycles == 600
    short = tmp_path / "short.scenario.yaml"  # the page's scenario, cut to its first 20 s
    data = yaml.safe_load(SCENARIO.read_text(encoding="utf-8"))
    data.update(duration_s=20, kidnaps=[])
    short.write_text(yaml.safe_dump(data), encoding="utf-8")
    result = CliRunner().invoke(
        main,
        [
            "demo",
            "--config",
            str(CONFIG),
            "--scenario",
            str(short),
            "--out",
            str(tmp_path / "run"),
            "--format",
            "json",
        ],
    )
    assert result.exit_code in (0, 1), result.output  # 1: a story check failed, still a run
    assert (tmp_path / "run" / "summary.json").is_file()


def test_a_start_outside_the_walls_is_refused_and_an_inside_one_is_not() -> None:
    world = load_world(LAB)
    outside = DemoScenario.model_validate(
        {"format": 1, "name": "s", "duration_s": 5, "start": [9.0, 9.0, 0.0]}
    )
    (diag,) = scenario_world_diagnostics(outside, world)
    assert diag.path == ("start",) and "outside the walls" in diag.message
    inside = DemoScenario.model_validate(
        {"format": 1, "name": "s", "duration_s": 5, "start": [3.0, 8.0, 0.0]}
    )
    assert scenario_world_diagnostics(inside, world) == []
