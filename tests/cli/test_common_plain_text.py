"""Messages print as plain text: no emoji codes, no rich markup taken from the message.

Found walking the net-editing journey: a problem at line 100 of a net printed as
"my3.yaml💯8" (rich read ":100:" as an emoji code).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.cli._common import report_user_error
from smartloc.errors import PluginError


def test_a_problem_at_line_100_keeps_its_location(tmp_path: Path) -> None:
    net = tmp_path / "long.yaml"
    lines = ["format: 1", "places:"] + [f"  - {{id: P{i}}}" for i in range(97)]
    lines.append("  - {id: Q, tokens: -1}")  # line 100
    net.write_text("\n".join(lines) + "\n", encoding="utf-8")
    result = CliRunner().invoke(main, ["net", "check", str(net)])
    assert result.exit_code == 2
    assert f"{net}:100:" in result.output
    assert "\N{HUNDRED POINTS SYMBOL}" not in result.output


def test_error_messages_are_not_read_as_markup(capsys: pytest.CaptureFixture[str]) -> None:
    report_user_error(PluginError("start [x m, y m, theta rad]; EX[LocSucc] P7; [bold]x[/bold]"))
    assert capsys.readouterr().err == (
        "error: start [x m, y m, theta rad]; EX[LocSucc] P7; [bold]x[/bold]\n"
    )
