"""``smartloc run`` says what the robot said (the ``speech`` behaviour), with the cycle.

Found walking the plugin journey: docs/plugins.md says the example config makes the shipped
net say "Please move back.", but the summary of ``smartloc run`` did not show it anywhere;
only the run record had it.
"""

from __future__ import annotations

import json
from pathlib import Path

import yaml
from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO

CONFIG = REPO / "configs" / "scripted_paper.yaml"
FRAME = (REPO / "configs" / "paper" / "paper.frames.jsonl").read_text(encoding="utf-8")


def run(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(main, ["run", *args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stdout


def test_text_summary_lists_what_was_said_with_the_cycle() -> None:
    code, out = run(str(CONFIG))
    assert code == 0
    assert "said at cycle 6: Please move back.\n" in out


def test_json_summary_has_every_message() -> None:
    code, out = run(str(CONFIG), "--format", "json")
    assert code == 0
    assert json.loads(out)["said"] == [{"cycle": 6, "text": "Please move back."}]


def _crowd_comes_and_goes(tmp_path: Path, times: int) -> Path:
    """A config whose scripted figures bring a crowd and take it away ``times`` times."""
    first = json.loads(FRAME.splitlines()[0])
    with (tmp_path / "frames.jsonl").open("w", encoding="utf-8") as fh:
        for i in range(2 * times):
            fh.write(json.dumps({**first, "time": 0.1 * i}) + "\n")
    crowd = {"v_s_mm2": 1.0e6, "reliability": 0.2, "corruption": 0.9}
    clear = {"v_s_mm2": 1.0e6, "reliability": 0.95, "corruption": 0.0}
    cycles = [{"figures": crowd if i % 2 == 0 else clear} for i in range(2 * times)]
    (tmp_path / "figures.yaml").write_text(
        yaml.safe_dump({"format": 1, "cycles": cycles}), encoding="utf-8"
    )
    config = yaml.safe_load(CONFIG.read_text(encoding="utf-8"))
    config["source"]["options"]["path"] = "frames.jsonl"
    config["localizers"][0]["options"]["path"] = "figures.yaml"
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(config), encoding="utf-8")
    return path


def test_text_shows_ten_messages_then_how_many_more(tmp_path: Path) -> None:
    config = _crowd_comes_and_goes(tmp_path, 12)
    code, out = run(str(config))
    assert code == 0
    lines = [line for line in out.splitlines() if line.startswith("said at cycle ")]
    assert lines == [f"said at cycle {2 * i}: Please move back." for i in range(10)]
    assert "... and 2 more messages said (see the run record)" in out
    code, out = run(str(config), "--format", "json")
    assert [s["cycle"] for s in json.loads(out)["said"]] == [2 * i for i in range(12)]
