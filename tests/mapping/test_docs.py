"""The Python example of docs/mapping.md runs and prints what the page shows."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from tests.conftest import shared_file

ROOT = Path(__file__).resolve().parents[2]


def _blocks(kind: str) -> list[str]:
    text = (ROOT / "docs" / "mapping.md").read_text(encoding="utf-8")
    return re.findall(rf"```{kind}\n(.*?)```", text, flags=re.S)


def test_the_python_example_prints_what_the_page_shows(tmp_path: Path) -> None:
    shared_file("laser/intel-910-raw.clf.gz")  # skips with a reason when the data is absent
    (code,) = _blocks("python")
    (expected,) = _blocks("text")
    script = tmp_path / "example.py"
    script.write_text(code, encoding="utf-8")
    run = subprocess.run(
        [sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, check=False
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout == expected
