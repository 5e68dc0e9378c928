"""Every seed a user gives is checked before numpy sees it (a negative seed was a traceback).

``smartloc sim --seed -1``, ``smartloc world render --at 1 --seed -1`` and ``smartloc lem build
--seed -1`` ended in numpy's ``ValueError: expected non-negative integer`` with a traceback;
a simulator source's ``seed: -1`` in a robot config failed only when the run started.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import ConfigError
from smartloc.registry import build_registry
from smartloc.runtime.config import load_config
from tests.conftest import REPO


@pytest.mark.parametrize(
    "args",
    [
        ["sim", "exhibition_hall", "--steps", "2", "--seed", "-1"],
        ["world", "render", "exhibition_hall", "--at", "1", "--seed", "-1"],
        ["lem", "build", "exhibition_hall", "--out", "set.npz", "--seed", "-1"],
    ],
    ids=["sim", "world-render", "lem-build"],
)
def test_a_negative_seed_is_a_usage_error(args: list[str], tmp_path: Path) -> None:
    result = CliRunner().invoke(main, [*args, "--format", "json"], catch_exceptions=False)
    assert result.exit_code == 2, result.output
    assert "--seed" in result.output
    assert "-1 is not in the range x>=0" in result.output
    assert "Traceback" not in result.output


def test_a_negative_simulator_seed_in_a_config_is_located(tmp_path: Path) -> None:
    demo = (REPO / "smartloc" / "demo" / "exhibition_hall.robot.yaml").read_text(encoding="utf-8")
    bad = demo.replace(
        "    world: exhibition_hall\n", "    world: exhibition_hall\n    seed: -1\n", 1
    )
    assert bad != demo
    path = tmp_path / "robot.yaml"
    path.write_text(bad, encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_config(path, build_registry())
    [diag] = info.value.diagnostics
    assert diag.path == ("source", "options", "seed")
    assert diag.line == 14
    assert diag.message == "must be >= 0, got -1"
