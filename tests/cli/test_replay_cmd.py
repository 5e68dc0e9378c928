"""``smartloc replay`` on the real Intel log: JSON summary, run directory, bad input."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import shared_file


def _intel() -> tuple[Path, Path]:
    return (
        shared_file("laser/intel-910-raw.clf.gz"),
        shared_file("laser/intel-910-gmapping.tum.gz"),
    )


def test_replay_tracking_writes_the_run_directory(tmp_path: Path) -> None:
    log, ref = _intel()
    out = tmp_path / "run"
    args = ["replay", str(log), "--reference", str(ref), "--max-scans", "40", "--out", str(out)]
    result = CliRunner().invoke(main, [*args, "--format", "json"])
    assert result.exit_code == 0, result.output
    s = json.loads(result.output)
    assert s["cycles"] == 40
    assert s["start"] == "tracking"
    assert s["converged_after_scans"] == 1
    assert s["wrong_absolute_poses"] == 0
    assert s["position_error_m"]["max"] < 0.3
    assert set(s["position_error_m"]) == {"median", "p95", "max"}
    assert sum(s["pose_source_share"].values()) == 1.0
    for name in ("cycles.jsonl", "estimate.tum", "truth.tum", "summary.json", "report.html"):
        assert (out / name).is_file(), name
    lines = (out / "cycles.jsonl").read_text().splitlines()
    assert json.loads(lines[0])["kind"] == "header"
    assert len(lines) == 41
    again = CliRunner().invoke(main, args)
    assert again.exit_code == 2 and "--force" in again.output


def test_replay_text_output_and_start_scan(tmp_path: Path) -> None:
    log, ref = _intel()
    result = CliRunner().invoke(
        main,
        ["replay", str(log), "--reference", str(ref), "--start-scan", "500", "--max-scans", "10"],
    )
    assert result.exit_code == 0, result.output
    assert "10 scans" in result.output
    assert "wrong absolute poses (> 0.5 m): 0" in result.output


def test_replay_bad_input_exits_2_without_traceback(tmp_path: Path) -> None:
    log, _ = _intel()
    runner = CliRunner()
    missing = runner.invoke(main, ["replay", str(tmp_path / "nope.log")])
    assert missing.exit_code == 2 and "Traceback" not in missing.output
    no_map = runner.invoke(main, ["replay", str(log), "--max-scans", "2"])
    assert no_map.exit_code == 2 and "--map" in no_map.output
    bad_pose = runner.invoke(main, ["replay", str(log), "--initial-pose", "1,2"])
    assert bad_pose.exit_code == 2 and "x,y,theta" in bad_pose.output
    both = runner.invoke(main, ["replay", str(log), "--global", "--initial-pose", "1,2,0"])
    assert both.exit_code == 2
    beyond = runner.invoke(main, ["replay", str(log), "--map", "x.yaml", "--start-scan", "5000"])
    assert beyond.exit_code == 2 and "Traceback" not in beyond.output
