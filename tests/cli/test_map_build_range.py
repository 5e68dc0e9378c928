"""``smartloc map build --start-scan/--max-scans``: a map of one part of a log."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from smartloc.io import read_tum
from smartloc.io.robot_log import read_log
from tests.conftest import shared_file


def _run(*args: str) -> tuple[int, str]:
    res = CliRunner().invoke(main, list(args))
    return res.exit_code, res.output


def test_a_scan_range_maps_exactly_those_scans(tmp_path: Path) -> None:
    log = shared_file("laser/intel-910-raw.clf.gz")
    out = tmp_path / "part"
    code, text = _run(
        "map", "build", str(log), "--start-scan", "100", "--max-scans", "20",
        "--out", str(out), "--format", "json",
    )  # fmt: skip
    assert code == 0, text
    summary = json.loads(text)
    assert summary["scans"] == 20 and summary["start_scan"] == 100
    stamps = [s.timestamp for s in read_log(log).scans[100:120]]
    assert list(read_tum(out / "trajectory.tum").timestamps) == stamps


def test_a_start_past_the_end_is_a_clear_error(tmp_path: Path) -> None:
    log = shared_file("laser/intel-910-raw.clf.gz")
    out = tmp_path / "none"
    code, text = _run("map", "build", str(log), "--start-scan", "5000", "--out", str(out))
    assert code == 2
    assert "--start-scan 5000" in text and "910" in text and "Traceback" not in text
    assert not out.exists()
