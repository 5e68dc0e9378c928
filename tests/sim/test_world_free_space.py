"""free_space must trace the walls: beyond them, or leaving rooms out, is a located error."""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.errors import ConfigError
from smartloc.sim.world import load_world
from tests.conftest import REPO

LAB = (REPO / "docs" / "examples" / "my_lab" / "lab.yaml").read_text(encoding="utf-8")


def _problem(tmp_path: Path, free_space: str) -> tuple[str, tuple[str | int, ...], int | None]:
    path = tmp_path / "lab.yaml"
    path.write_text(LAB.replace("free_space: *outline", f"free_space: {free_space}"), "utf-8")
    with pytest.raises(ConfigError) as info:
        load_world(path)
    (diag,) = info.value.diagnostics
    return diag.message, diag.path, diag.line


def test_a_rectangle_round_an_l_shaped_lab_reaches_beyond_the_walls(tmp_path: Path) -> None:
    message, path, line = _problem(tmp_path, "[[0, 0], [12, 0], [12, 10], [0, 10]]")
    assert path == ("subdivisions", "free_space") and line is not None
    assert message.startswith("free_space reaches beyond the walls (2")  # 24 m² less the rim
    assert "m², e.g. near (" in message


def test_leaving_the_wing_out_is_reported_too(tmp_path: Path) -> None:
    message, _, _ = _problem(tmp_path, "[[0, 0], [12, 0], [12, 6], [0, 6]]")
    assert message.startswith("free_space leaves free space out")
    assert "LEM cannot locate the robot there" in message


@pytest.mark.parametrize("world", ["office_floor", "corridor", "docs/examples/my_lab/lab.yaml"])
def test_the_bundled_and_example_outlines_pass(world: str) -> None:
    name = str(REPO / world) if world.endswith(".yaml") else world
    assert load_world(name).cells
