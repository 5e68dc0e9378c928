from __future__ import annotations

import json

from click.testing import CliRunner

from smartloc.cli import main


def test_plugins_json_lists_builtins_with_distribution_and_provides() -> None:
    result = CliRunner().invoke(main, ["plugins", "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    by_name = {p["name"]: p for p in data["plugins"]}
    assert by_name["smart_monitors"]["distribution"] == "smartloc"
    assert by_name["smart_monitors"]["hooks"] == ["smartloc_monitors"]
    assert data["monitors"]["smart_monitors"]["events"] == [
        "LocSucc",
        "NotLocSucc",
        "Obstacles",
        "NotObstacles",
    ]
    assert "say" in data["behaviours"]["speech"]["actions"]
    assert "recorded" in data["sources"]


def test_plugins_text_table() -> None:
    result = CliRunner().invoke(main, ["plugins"])
    assert result.exit_code == 0
    assert "hough_gate" in result.output and "dead_reckoning" in result.output
