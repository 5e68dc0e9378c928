"""The examples of docs/simulator.md really run."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from smartloc.maps.ros_map import write_ros_map
from smartloc.registry import build_registry
from smartloc.runtime import load_config
from smartloc.sim.rasterize import rasterize_world
from smartloc.sim.simulator import SimOptions, Simulator
from smartloc.sim.world import load_world
from smartloc.yamlfile import load_model

DOC = Path(__file__).resolve().parents[2] / "docs" / "simulator.md"


def yaml_blocks() -> list[str]:
    return re.findall(r"```yaml\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)


def test_the_doc_has_its_three_examples() -> None:
    assert len(yaml_blocks()) == 3


def test_world_example_loads_and_simulates_its_events(tmp_path: Path) -> None:
    path = tmp_path / "two_rooms.yaml"
    path.write_text(yaml_blocks()[0], encoding="utf-8")
    world = load_world(path)
    assert [c.id for c in world.cells] == ["E1", "E2", "E3"]
    sim = Simulator(world, seed=0)
    for _ in range(45 * 32):  # 45 s: the crowd at 20 s and the kidnap at 40 s
        sim.step()
    assert sim.kidnaps == 1


def test_options_example_is_valid() -> None:
    opts = load_model(SimOptions, yaml_blocks()[1], filename="simulator.md")
    assert opts.laser.beams == 361 and opts.motion.planner == "astar"


def test_run_config_example_is_valid(tmp_path: Path) -> None:
    write_ros_map(rasterize_world(load_world("exhibition_hall")), tmp_path / "hall.yaml")
    config = tmp_path / "sim_hall.yaml"
    config.write_text(yaml_blocks()[2], encoding="utf-8")
    loaded = load_config(config, build_registry())
    assert loaded.source.provided.plugin == "simulator"


@pytest.mark.parametrize("name", ["world_exhibition_hall", "world_office_floor", "world_corridor"])
def test_pictures_exist(name: str) -> None:
    assert (DOC.parent / "images" / f"{name}.png").is_file()
