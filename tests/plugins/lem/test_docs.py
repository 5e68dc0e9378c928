"""The Python example of docs/lem.md runs as written, and its command lines are real."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
DOC = REPO / "docs" / "lem.md"


def test_python_example_runs(tmp_path: Path) -> None:
    (block,) = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)
    script = tmp_path / "example.py"
    script.write_text(block, encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(REPO / "plugins")])}
    res = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300,
        env=env,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 2
    assert lines[0].split()[0].startswith("E") and lines[1].startswith("E")


def test_quick_start_commands_exist() -> None:
    from click.testing import CliRunner

    from smartloc.cli import main

    text = DOC.read_text(encoding="utf-8")
    for cmd in ("lem build", "lem render", "bench lem"):
        assert f"smartloc {cmd}" in text
        res = CliRunner().invoke(main, [*cmd.split(), "--help"])
        assert res.exit_code == 0, res.output
