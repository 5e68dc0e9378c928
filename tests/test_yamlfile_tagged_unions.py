"""Errors inside tagged unions (a world's walls and routes) keep their key and name the kind."""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.errors import ConfigError
from smartloc.sim.world import load_world
from tests.conftest import REPO

LAB = (REPO / "docs" / "examples" / "my_lab" / "lab.yaml").read_text(encoding="utf-8")


def _errors(tmp_path: Path, old: str, new: str) -> list[tuple[tuple[str | int, ...], str, str]]:
    assert old in LAB
    path = tmp_path / "lab.yaml"
    path.write_text(LAB.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        load_world(path)
    return [(d.path, d.message, d.hint) for d in info.value.diagnostics]


def test_a_bad_field_of_a_wall_is_located_at_the_field(tmp_path: Path) -> None:
    ((path, message, _),) = _errors(tmp_path, "radius: 0.5}", "radius: -0.5}")
    assert path == ("walls", 1, "radius")  # was walls[1]: the member name cut the path
    assert message == "must be > 0.0, got -0.5"


def test_an_unknown_kind_lists_the_kinds_with_a_did_you_mean(tmp_path: Path) -> None:
    ((path, message, hint),) = _errors(tmp_path, "kind: loop", "kind: lop")
    assert path == ("routes", 0, "kind")
    assert message == "expected one of 'loop', 'wander', got 'lop'"
    assert hint == "did you mean 'loop'?"
    ((path, message, hint),) = _errors(tmp_path, "kind: polyline", "kind: polyine")
    assert path == ("walls", 0, "kind")
    assert "'polyline', 'polygon', 'circle', 'arc'" in message and "'polyline'?" in hint


def test_a_deeper_error_under_a_member_keeps_every_key(tmp_path: Path) -> None:
    errors = _errors(tmp_path, "points: [[9, 4], [11, 4]", "points: [[9, 4], [eleven, 4]")
    assert errors[0][0] == ("walls", 2, "points", 1, 0)
