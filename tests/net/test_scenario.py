"""Scenario files: format, located errors, net resolution, expectations."""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.errors import ConfigError
from smartloc.net.compiled import compile_net
from smartloc.net.io import load_net
from smartloc.net.scenario import (
    ScenarioCycle,
    bundled_scenario_names,
    find_scenario,
    load_scenario,
    resolve_scenario_net,
    run_scenario,
    run_scenario_file,
)
from tests.conftest import REPO

SHIPPED = REPO / "nets" / "smart_localization.yaml"


def write(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_shipped_scenarios_are_found_by_name() -> None:
    assert bundled_scenario_names() == ("crowd", "locsucc", "people_leave", "start")
    assert find_scenario("crowd").name == "crowd.yaml"
    assert find_scenario("crowd.yaml") == find_scenario("crowd")
    with pytest.raises(ConfigError, match="did you mean crowd"):
        find_scenario("crwd")


def test_unknown_keys_and_names_are_located(tmp_path: Path) -> None:
    path = write(tmp_path, "format: 1\ncycles:\n  - events: [LocSucc]\n    expct: [P1]\n")
    with pytest.raises(ConfigError) as exc:
        load_scenario(path)
    (d,) = exc.value.diagnostics
    assert (d.line, d.column) == (4, 5) and "expect" in d.hint
    path = write(
        tmp_path, "format: 1\nstart: [P99]\ncycles:\n  - events: [Obstacle]\n    fired: [t99]\n"
    )
    with pytest.raises(ConfigError) as exc:
        load_scenario(path, net=load_net(SHIPPED))
    lines = {(d.line, d.message) for d in exc.value.diagnostics}
    assert (2, "the net has no place 'P99'") in lines
    assert (4, "the net has no transition for event 'Obstacle'") in lines
    assert (5, "the net has no transition 't99'") in lines


def test_net_is_resolved_relative_to_the_scenario_or_by_shipped_name(tmp_path: Path) -> None:
    rel = write(tmp_path, "format: 1\nnet: ../nowhere.yaml\n")
    with pytest.raises(ConfigError, match="not found"):
        resolve_scenario_net(load_scenario(rel), rel)
    by_name = write(tmp_path, "format: 1\nnet: smart_localization\n")
    assert resolve_scenario_net(load_scenario(by_name), by_name).name == "smart_localization.yaml"
    none = write(tmp_path, "format: 1\n")
    with pytest.raises(ConfigError, match="names no net"):
        resolve_scenario_net(load_scenario(none), none)


def test_expectations_report_what_differs(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        "format: 1\nnet: smart_localization\nstart: {P2: 1, P3: 1, P5: 1, P10: 1, P11: 1}\n"
        "cycles:\n  - events: [LocSucc]\n    expect: [P1, P4, P7, P10, P12]\n"
        "    fired: [t1, t5]\n",
    )
    result = run_scenario_file(path)
    assert not result.ok
    assert result.cycles[0].ok
    (marking, fired) = result.cycles[1].problems()
    assert "missing P12" in marking and "unexpected P11" in marking
    assert fired == "fired [t1, t5, t7, t9], expected [t1, t5]"
    assert result.failures()[0].startswith("cycle 1 (events LocSucc): marking")


def test_run_scenario_takes_plain_event_lists() -> None:
    cnet = compile_net(load_net(SHIPPED))
    result = run_scenario(cnet, [["LocSucc"], ScenarioCycle(events=("NotLocSucc", "Obstacles"))])
    assert [c.index for c in result.cycles] == [0, 1, 2]
    assert result.cycles[2].marking == {"P2": 1, "P3": 1, "P6": 1, "P9": 1, "P12": 1}
    assert result.ok  # nothing expected, nothing fails
    assert result.cycles[1].to_dict() == {
        "cycle": 1,
        "events": ["LocSucc"],
        "fired": ["t1", "t5", "t7", "t9"],
        "marking": {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1},
    }
