from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main

REPO = Path(__file__).resolve().parents[2]
CONFIG = REPO / "configs" / "scripted_paper.yaml"


def test_run_writes_the_record_and_a_json_summary(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = CliRunner().invoke(
        main, ["run", str(CONFIG), "--out", str(out), "--format", "json", "--seed", "4"]
    )
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["cycles"] == 8
    assert summary["seed"] == 4
    assert summary["events"] == {"NotLocSucc": 3, "LocSucc": 5, "NotObstacles": 3, "Obstacles": 1}
    assert summary["pose_sources"] == {"none": 2, "localizer": 5, "odometry": 1}
    assert summary["final_marking"] == {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}
    lines = (out / "run.jsonl").read_text().splitlines()
    assert len(lines) == 9


def test_run_steps_and_text_output(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["run", str(CONFIG), "--steps", "3"])
    assert result.exit_code == 0, result.output
    assert "3 cycles" in result.output
    assert "final marking: P1, P4, P7, P10, P11" in result.output


def test_bad_config_exits_2_with_a_located_message(tmp_path: Path) -> None:
    bad = tmp_path / "robot.yaml"
    bad.write_text(CONFIG.read_text().replace("plugin: smart_monitors", "plugin: smart"))
    (tmp_path / "paper").mkdir()
    result = CliRunner().invoke(main, ["run", str(bad)])
    assert result.exit_code == 2
    assert "monitors[0].plugin: no plugin provides a monitor named 'smart'" in result.output
    assert "Traceback" not in result.output


def test_bad_config_json_error_is_pure_json(tmp_path: Path) -> None:
    bad = tmp_path / "robot.yaml"
    bad.write_text("format: 1\nnet: smart_localization\n")
    # A subprocess: the JSON error report looks at the real command line.
    result = subprocess.run(
        [sys.executable, "-m", "smartloc", "run", str(bad), "--format", "json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 2
    data = json.loads(result.stdout)
    assert any(d["path"] == "source" for d in data["diagnostics"])


def test_an_existing_record_is_not_overwritten_without_force(tmp_path: Path) -> None:
    out = tmp_path / "run"
    out.mkdir()
    record = out / "run.jsonl"
    record.write_text("precious\n")
    result = CliRunner().invoke(main, ["run", str(CONFIG), "--out", str(out)])
    assert result.exit_code == 2
    assert "pass --force to overwrite it" in result.output
    assert record.read_text() == "precious\n"
    forced = CliRunner().invoke(main, ["run", str(CONFIG), "--out", str(out), "--force"])
    assert forced.exit_code == 0
    assert record.read_text().startswith('{"kind":"header"')
