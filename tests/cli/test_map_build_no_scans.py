"""``smartloc map build`` on a log without laser scans says so (it blamed ``--start-scan 0``)."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main


def test_a_log_without_scans_is_refused_for_what_it_lacks(tmp_path: Path) -> None:
    log = tmp_path / "odometry_only.log"
    log.write_text("ODOM 0 0 0 0 0 0 1.0 h 1.0\nODOM 0.1 0 0 0 0 0 2.0 h 2.0\n", encoding="utf-8")
    out = tmp_path / "map"
    result = CliRunner().invoke(main, ["map", "build", str(log), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "has no laser scans" in result.output and "--start-scan" not in result.output
    assert "Traceback" not in result.output
    assert not out.exists()
    as_json = CliRunner().invoke(
        main, ["map", "build", str(log), "--out", str(out), "--format", "json"]
    )
    assert as_json.exit_code == 2
    assert "has no laser scans" in json.loads(as_json.output)["error"]
