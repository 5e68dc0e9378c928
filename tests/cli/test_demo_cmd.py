"""``smartloc demo``: the run directory, JSON output, exit codes, bad input."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main

SHORT = """\
format: 1
name: short
duration_s: 16
kidnaps:
  - {time_s: 8, to: [5.0, 28.5, 90]}
"""


def test_help_has_an_example() -> None:
    result = CliRunner().invoke(main, ["demo", "--help"])
    assert result.exit_code == 0
    assert "smartloc demo --seed" in result.output


def test_a_short_scenario_writes_the_run_directory(tmp_path: Path) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT)
    out = tmp_path / "run"
    args = ["demo", "--scenario", str(scenario), "--seed", "1", "--out", str(out)]
    result = CliRunner().invoke(main, [*args, "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["cycles"] == 160 and data["seed"] == 1
    assert data["story"]["ok"] is True
    assert data["story"]["kidnaps"][0]["cycles_to_recover"] <= 60
    for name in ("cycles.jsonl", "estimate.tum", "truth.tum", "summary.json", "report.html"):
        assert (out / name).is_file(), name
    assert json.loads((out / "summary.json").read_text())["story"] == data["story"]
    # the run is kept: a second run into the same folder is refused, --force replaces it
    again = CliRunner().invoke(main, args)
    assert again.exit_code == 2 and "--force" in again.output
    forced = CliRunner().invoke(main, [*args, "--force"])
    assert forced.exit_code == 0, forced.output
    assert "What happened" in forced.output and "kidnap" in forced.output


def test_failed_checks_exit_1(tmp_path: Path) -> None:
    scenario = tmp_path / "strict.yaml"
    scenario.write_text("format: 1\nduration_s: 1\njudge: {localize_within_cycles: 1}\n")
    result = CliRunner().invoke(
        main, ["demo", "--scenario", str(scenario), "--out", str(tmp_path / "r")]
    )
    assert result.exit_code == 1, result.output
    assert "FAIL start.localized" in result.output


def test_bad_scenario_exits_2_with_the_line(tmp_path: Path) -> None:
    scenario = tmp_path / "bad.yaml"
    scenario.write_text("format: 1\nduration_s: 10\nkidnaps:\n  - {time_s: 1, to: [0, 5, 0]}\n")
    result = CliRunner().invoke(
        main, ["demo", "--scenario", str(scenario), "--out", str(tmp_path / "r")]
    )
    assert result.exit_code == 2
    assert "Traceback" not in result.output
    assert "bad.yaml:4" in result.output and "kidnap target" in result.output
    assert not (tmp_path / "r").exists()


def test_unknown_world_exits_2(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["demo", "--world", "atlantis", "--out", str(tmp_path / "r")])
    assert result.exit_code == 2
    assert "atlantis" in result.output and "exhibition_hall" in result.output


def test_the_crowd_steps_are_listed_in_the_order_they_happened() -> None:
    from types import SimpleNamespace

    from rich.console import Console

    from smartloc.cli.demo_cmd import _story_table

    crowd = SimpleNamespace(
        start_cycle=120,
        obstacles=208,
        said="Please move back.",
        move_back=208,
        update_skipped=209,
        odometry_pose=155,  # localization failed as the crowd gathered, before Obstacles
        end_cycle=400,
        normal_again=446,
        absolute_again=None,
    )
    story = SimpleNamespace(
        lem=None,
        start=SimpleNamespace(first_locsucc=1, first_right_absolute=1),
        crowds=(crowd,),
        kidnaps=(),
    )
    records = tuple({"cycle": c, "time": c / 10} for c in range(500))
    console = Console(width=120, record=True)
    console.print(_story_table(story, records))
    text = console.export_text()
    labels = ["crowd gathers", "odometry pose", "Obstacles", "Please move back.", "update skipped"]
    positions = [text.index(label) for label in labels]
    assert positions == sorted(positions)
    assert text.index("absolute again") > text.index("normal localization again")
