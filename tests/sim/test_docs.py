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


def test_the_doc_has_its_four_examples() -> None:
    assert len(yaml_blocks()) == 4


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
    opts = load_model(SimOptions, yaml_blocks()[2], filename="simulator.md")
    assert opts.laser.beams == 361 and opts.motion.planner == "astar"


def test_run_config_example_is_valid(tmp_path: Path) -> None:
    write_ros_map(rasterize_world(load_world("exhibition_hall")), tmp_path / "hall.yaml")
    config = tmp_path / "sim_hall.yaml"
    config.write_text(yaml_blocks()[3], encoding="utf-8")
    loaded = load_config(config, build_registry())
    assert loaded.source.provided.plugin == "simulator"


def test_pioneer_mounting_example_is_the_p3dx_ring() -> None:
    import numpy as np

    from tests.io.test_records import pioneer_mounts

    opts = load_model(SimOptions, yaml_blocks()[1], filename="simulator.md")
    assert opts.sonar.count == 16
    np.testing.assert_allclose(opts.sonar.mount_poses(), pioneer_mounts(), atol=1e-15)


def test_frame_format_example_reads_and_its_error_is_real(tmp_path: Path) -> None:
    import json

    from smartloc.errors import InputFileError
    from smartloc.sources import frame_from_json, read_frames_jsonl

    (block,) = re.findall(r"```json\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)
    data = json.loads(block)
    frame = frame_from_json(data)
    assert len(frame.sonar) == 1 and frame.sonar[0].n_sonars == 2
    data["sonar"][0]["mounts"] = data["sonar"][0]["mounts"][:1]
    path = tmp_path / "frames.jsonl"
    path.write_text(json.dumps(data) + "\n", encoding="utf-8")
    with pytest.raises(
        InputFileError, match=r"frames.jsonl:1: sonar\[0\]\.mounts: expected 2 mounting"
    ):
        list(read_frames_jsonl(path))


@pytest.mark.parametrize("name", ["world_exhibition_hall", "world_office_floor", "world_corridor"])
def test_pictures_exist(name: str) -> None:
    assert (DOC.parent / "images" / f"{name}.png").is_file()
