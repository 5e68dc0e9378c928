"""`smartloc plugins PART`: one part's options in a table (brackets kept) or as JSON."""

from __future__ import annotations

import json
import re

from click.testing import CliRunner

from smartloc.cli import main


def test_the_options_table_keeps_bracketed_units_and_types() -> None:
    result = CliRunner().invoke(main, ["plugins", "dead_reckoning"])
    assert result.exit_code == 0, result.output
    text = re.sub(r"[│\s]+", " ", result.output)  # cells wrap in a narrow terminal
    assert "localizer dead_reckoning (plugin dead_reckoning)" in text
    assert "[x m, y m, theta rad]" in text  # not swallowed as console markup
    assert "tuple[float, float," in text  # the type's brackets too (the cell may wrap)


def test_json_lists_a_monitors_events_and_options() -> None:
    result = CliRunner().invoke(main, ["plugins", "smart_monitors", "--format", "json"])
    assert result.exit_code == 0, result.output
    (part,) = json.loads(result.output)["parts"]
    assert part["events"] == ["LocSucc", "NotLocSucc", "Obstacles", "NotObstacles"]
    tolerance = next(o for o in part["options"] if o["name"] == "tolerance")
    assert tolerance["default"] == 0.1 and tolerance["type"] == "float"


def test_an_unknown_part_exits_2_with_a_hint() -> None:
    result = CliRunner().invoke(main, ["plugins", "dead_reckonin"])
    assert result.exit_code == 2
    assert "did you mean 'dead_reckoning'?" in result.output
    assert "Traceback" not in result.output
