from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main

REPO = Path(__file__).resolve().parents[2]
NET = REPO / "nets" / "smart_localization.yaml"


def _record(tmp_path: Path) -> Path:
    out = tmp_path / "run"
    config = REPO / "configs" / "scripted_paper.yaml"
    result = CliRunner().invoke(main, ["run", str(config), "--out", str(out), "--format", "json"])
    assert result.exit_code == 0, result.output
    return out / "run.jsonl"


def test_conforming_run_exits_0(tmp_path: Path) -> None:
    run = _record(tmp_path)
    result = CliRunner().invoke(main, ["conform", str(run), str(NET), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["ok"] is True and data["cycles"] == 8 and data["net_hash_matches"] is True


def test_deviating_run_exits_1_and_names_the_first_cycle(tmp_path: Path) -> None:
    run = _record(tmp_path)
    lines = run.read_text().splitlines()
    cycle = json.loads(lines[7])  # cycle 6: the crowd
    cycle["marking"] = {"P2": 1, "P3": 1, "P6": 1, "P9": 1, "P11": 1}  # no "move back"
    lines[7] = json.dumps(cycle)
    run.write_text("\n".join(lines) + "\n")
    result = CliRunner().invoke(main, ["conform", str(run), str(NET)])
    assert result.exit_code == 1
    assert "first deviation: cycle 6 (line 8)" in result.output
    assert "P11, P12 differ" in result.output


def test_unreadable_run_exits_2(tmp_path: Path) -> None:
    bad = tmp_path / "run.jsonl"
    bad.write_text("not json\n")
    result = CliRunner().invoke(main, ["conform", str(bad), str(NET)])
    assert result.exit_code == 2
    assert "not valid JSON" in result.output
