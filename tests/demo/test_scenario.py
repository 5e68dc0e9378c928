"""Scenario files: validation with located errors, and the world they produce."""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.demo import apply_scenario, bundled_scenario_path, load_scenario
from smartloc.errors import ConfigError
from smartloc.sim.world import CrowdEvent, KidnapEvent, load_world


def test_the_bundled_scenario_loads_in_its_world() -> None:
    world = load_world("exhibition_hall")
    scenario = load_scenario(bundled_scenario_path(), world)
    assert scenario.crowds and scenario.kidnaps
    assert scenario.judge.tolerance_m == 0.5
    assert scenario.judge.localize_within_cycles == 40
    assert scenario.judge.recover_within_cycles == 60


def test_apply_scenario_replaces_the_worlds_events() -> None:
    world = load_world("exhibition_hall")
    assert world.model.events  # the hall has its own crowd
    scenario = load_scenario(bundled_scenario_path())
    staged = apply_scenario(world, scenario)
    crowds = [e for e in staged.model.events if isinstance(e, CrowdEvent)]
    kidnaps = [e for e in staged.model.events if isinstance(e, KidnapEvent)]
    assert [(c.time_s, c.duration_s, c.count) for c in crowds] == [
        (s.time_s, s.duration_s, s.count) for s in scenario.crowds
    ]
    assert [k.to for k in kidnaps] == [s.to for s in scenario.kidnaps]
    assert world.model.events != staged.model.events  # the original is unchanged


def test_unknown_key_is_located(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("format: 1\nduration_s: 10\ncrowds:\n  - {time_s: 1, duration: 2, count: 3}\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    diags = info.value.diagnostics
    assert any(d.line == 4 for d in diags), diags
    assert str(path) in str(info.value)


def test_kidnap_into_a_wall_is_located(tmp_path: Path) -> None:
    path = tmp_path / "wall.yaml"
    path.write_text("format: 1\nduration_s: 10\nkidnaps:\n  - {time_s: 1, to: [0.0, 5.0, 0]}\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path, load_world("exhibition_hall"))
    (diag,) = info.value.diagnostics
    assert diag.line == 4
    assert "kidnap target" in diag.message and diag.hint


def test_negative_duration_is_rejected(tmp_path: Path) -> None:
    path = tmp_path / "neg.yaml"
    path.write_text("format: 1\nduration_s: -1\n")
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    assert info.value.diagnostics[0].line == 2
