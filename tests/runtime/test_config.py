"""Robot config validation: located errors, plugin option blocks included."""

from __future__ import annotations

from pathlib import Path

import pytest

from smartloc.errors import ConfigError
from smartloc.registry import build_registry
from smartloc.runtime import load_config

GOOD = """\
format: 1
net: smart_localization
source: {plugin: recorded, options: {path: frames.jsonl}}
localizers:
  - plugin: replay_figures
    options: {path: figures.yaml}
  - plugin: dead_reckoning
monitors:
  - plugin: smart_monitors
behaviours:
  - {plugin: motion}
  - {plugin: pose_source}
  - {plugin: update_gate}
  - {plugin: speech}
  - {plugin: samples}
"""


def _load(tmp_path: Path, text: str):
    path = tmp_path / "robot.yaml"
    path.write_text(text, encoding="utf-8")
    return load_config(path, build_registry())


def _errors(tmp_path: Path, text: str) -> list[str]:
    with pytest.raises(ConfigError) as err:
        _load(tmp_path, text)
    return [d.format() for d in err.value.diagnostics]


def test_good_config_resolves(tmp_path: Path) -> None:
    loaded = _load(tmp_path, GOOD)
    assert [p.name for p in loaded.localizers] == ["replay_figures", "dead_reckoning"]
    assert loaded.primary == "replay_figures"
    assert loaded.odometry == "dead_reckoning"
    assert loaded.net.name == "smart_localization"
    assert loaded.warnings == ()


def test_plugin_option_errors_are_located_in_the_file(tmp_path: Path) -> None:
    text = GOOD.replace(
        "  - plugin: dead_reckoning\n",
        "  - plugin: dead_reckoning\n    options:\n      alpha1: lots\n      alpah2: 0.1\n",
    ).replace(
        "  - plugin: smart_monitors\n", "  - plugin: smart_monitors\n    options: {tolerance: 2}\n"
    )
    errors = _errors(tmp_path, text)
    path = tmp_path / "robot.yaml"
    assert any(
        e.startswith(f"{path}:9:15: localizers[1].options.alpha1:") and "'lots'" in e
        for e in errors
    ), errors
    assert any(
        e.startswith(f"{path}:10:7: localizers[1].options.alpah2:") and "alpha2" in e
        for e in errors
    ), errors
    assert any(e.startswith(f"{path}:13:26: monitors[0].options.tolerance:") for e in errors), (
        errors
    )


def test_unknown_plugin_gets_a_did_you_mean(tmp_path: Path) -> None:
    errors = _errors(tmp_path, GOOD.replace("plugin: smart_monitors", "plugin: smart_monitor"))
    assert len(errors) == 1
    assert (
        ":9:5: monitors[0].plugin: no plugin provides a monitor named 'smart_monitor'"
        in (errors[0])
    )
    assert "did you mean 'smart_monitors'" in errors[0]


def test_net_action_without_a_behaviour_is_an_error(tmp_path: Path) -> None:
    errors = _errors(tmp_path, GOOD.replace("  - {plugin: speech}\n", ""))
    assert any("action 'say' but no configured behaviour" in e for e in errors)
    assert any("add `- plugin: speech`" in e for e in errors)


def test_odometry_pose_needs_an_odometry_localizer(tmp_path: Path) -> None:
    errors = _errors(tmp_path, GOOD.replace("  - plugin: dead_reckoning\n", ""))
    assert any("asks for the odometry pose" in e for e in errors)


def test_bad_pose_source_and_duplicate_names(tmp_path: Path) -> None:
    text = GOOD + "pose_sources: {localizer: mcl}\n"
    text = text.replace("  - {plugin: motion}\n", "  - {plugin: motion}\n  - {plugin: motion}\n")
    errors = _errors(tmp_path, text)
    assert any("pose source localizer 'mcl' is not a configured localizer" in e for e in errors)
    assert any("behaviour name 'motion' is used twice" in e for e in errors)


def test_schema_errors_come_first_and_are_located(tmp_path: Path) -> None:
    errors = _errors(tmp_path, GOOD.replace("format: 1", "format: 2") + "colour: red\n")
    assert any(":1:9: format:" in e for e in errors), errors
    assert any("colour" in e for e in errors)


def test_missing_net_is_a_located_error(tmp_path: Path) -> None:
    errors = _errors(tmp_path, GOOD.replace("net: smart_localization", "net: nope.yaml"))
    assert any(":2:6: net: net 'nope.yaml' is neither a file" in e for e in errors), errors


def test_monitor_events_the_net_ignores_are_warnings(tmp_path: Path) -> None:
    loaded = _load(
        tmp_path,
        GOOD.replace(
            "  - plugin: smart_monitors\n", "  - plugin: smart_monitors\n  - plugin: hough_gate\n"
        ),
    )
    assert len(loaded.warnings) == 1
    assert "Polygonal, NotPolygonal" in loaded.warnings[0]


def test_net_action_values_are_checked_against_the_behaviours(tmp_path: Path) -> None:
    from smartloc.resources import find_bundled_net

    shipped = find_bundled_net("smart_localization")
    assert shipped is not None
    net = tmp_path / "net.yaml"
    net.write_text(shipped.read_text().replace("P3: {motion: random}", "P3: {motion: randon}"))
    errors = _errors(tmp_path, GOOD.replace("net: smart_localization", "net: net.yaml"))
    line = next(i for i, t in enumerate(net.read_text().splitlines(), 1) if "randon" in t)
    assert len(errors) == 1
    assert errors[0].startswith(f"{net}:{line}:")
    assert (
        "actions.P3.motion: action motion: 'randon' is not one of random, planned, stop"
        in (errors[0])
    )
    assert "did you mean 'random'?" in errors[0]
