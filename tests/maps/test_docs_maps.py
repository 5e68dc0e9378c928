"""The Python examples of docs/maps.md run as written (from the checkout, with the shared data)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

from tests.conftest import REPO, shared_file


def test_docs_maps_examples_run(tmp_path: Path) -> None:
    shared_file("maps/basement_hallways_10cm.png")
    shared_file("laser/cmu-wean/wean.dat.gz")
    text = (REPO / "docs" / "maps.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 3
    script = tmp_path / "examples.py"
    script.write_text("\n".join(blocks), encoding="utf-8")
    res = subprocess.run(
        [sys.executable, str(script)], cwd=REPO, capture_output=True, text=True, timeout=300
    )
    assert res.returncode == 0, res.stderr
    # The outputs the page shows.
    assert "(40, 60) (6.0, 4.0)" in res.stdout
    assert "{'free': 2360, 'occupied': 40, 'unknown': 0}" in res.stdout
    assert "(1000, 61) float32 360 40 MiB" in res.stdout
