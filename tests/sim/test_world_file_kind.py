"""A net or a robot config given as a world says so first (``load_world``, ``world check``)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import ConfigError
from smartloc.sim.world import load_world

_NET = """\
format: smartloc-net/1
name: tiny
places:
  - {id: P1, tokens: 1}
transitions:
  - {id: T1, in: [P1], out: [P1], event: LocSucc}
"""

_CONFIG = """\
source:
  plugin: recorded
  path: frames.gz
localizers:
  - plugin: mcl
"""

_BROKEN_WORLD = """\
name: w
walls:
  - {kind: polyline, points: [[0, 0], [4, 0]]}
robot: {start: [1, 1, 0]}
colour: red
"""


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(("text", "kind"), [(_NET, "behaviour net"), (_CONFIG, "robot config")])
def test_another_kind_of_file_is_named_on_line_1(tmp_path: Path, text: str, kind: str) -> None:
    path = _write(tmp_path, "wrong.yaml", text)
    with pytest.raises(ConfigError) as info:
        load_world(path)
    first = info.value.diagnostics[0]
    assert first.line == 1 and first.file == str(path)
    assert first.message.startswith(f"this is a {kind} ")
    assert first.message.endswith("not a world")
    assert first.hint is not None and "docs/simulator.md" in first.hint
    # the key-by-key problems still follow, so nothing is hidden
    assert len(info.value.diagnostics) > 1


def test_a_broken_world_gets_only_its_own_problems(tmp_path: Path) -> None:
    path = _write(tmp_path, "broken.yaml", _BROKEN_WORLD)
    with pytest.raises(ConfigError) as info:
        load_world(path)
    messages = [d.message for d in info.value.diagnostics]
    assert not any("not a world" in m for m in messages), messages
    assert any("colour" in m for m in messages), messages


def test_world_check_cli_puts_the_kind_first_and_exits_2(tmp_path: Path) -> None:
    path = _write(tmp_path, "net.yaml", _NET)
    r = CliRunner().invoke(main, ["world", "check", str(path)])
    assert r.exit_code == 2, r.output
    problem_lines = [ln.strip() for ln in r.output.splitlines() if ln.startswith("  ")]
    assert problem_lines[0].startswith(f"{path}:1: this is a behaviour net"), r.output
    assert "Traceback" not in r.output


def test_sim_cli_with_a_robot_config_says_what_it_is(tmp_path: Path) -> None:
    path = _write(tmp_path, "robot.yaml", _CONFIG)
    r = CliRunner().invoke(main, ["sim", str(path), "--steps", "1", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2, r.output
    assert "this is a robot config" in r.output and "not a world" in r.output
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_world_check_json_is_not_affected_for_a_good_world() -> None:
    r = CliRunner().invoke(main, ["world", "check", "corridor", "--format", "json"])
    assert r.exit_code == 0, r.output
    json.loads(r.output)
