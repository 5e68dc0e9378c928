"""The Python examples of the docs pages run, and print what their comments say.

Each ``python`` block of the pages below runs as a script in a sandbox copy of the checkout
(``nets/``, ``configs/``, ``docs/``; ``../shared`` linked when present). When every ``print``
of a block is at the top level and says what it prints (``print(x)  # 64 0``, or a comment
line right after it), the printed lines must be exactly those. Pages whose examples other tests
run already (``engine.md`` as a doctest, ``maps.md``, ``mapping.md``) are not repeated here.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import REPO, SHARED_DATA

pytestmark = pytest.mark.doc_commands

PAGES = ("analysis.md", "net-format.md", "pnml.md", "runtime.md", "verification.md")


def _blocks() -> list[tuple[str, int, str]]:
    out = []
    for page in PAGES:
        text = (REPO / "docs" / page).read_text(encoding="utf-8")
        for match in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M):
            out.append((page, text[: match.start()].count("\n") + 1, match.group(1)))
    return out


BLOCKS = _blocks()


def _expected_prints(code: str) -> list[str] | None:
    """What the block's prints print, from their comments; None when that cannot be told."""
    lines = code.splitlines()
    expected: list[str] = []
    for i, line in enumerate(lines):
        if "print(" not in line:
            continue
        if line.startswith((" ", "\t")):
            return None  # a print in a loop or a function: its count is not the line count
        inline = re.search(r"\)\s+#\s?(.*)$", line)
        following = lines[i + 1].strip() if i + 1 < len(lines) else ""
        if inline:
            expected.append(inline.group(1).strip())
        elif following.startswith("# "):
            expected.append(following[2:].strip())
        else:
            return None
    return expected


def test_the_pages_have_python_examples() -> None:
    assert len(BLOCKS) >= len(PAGES)


@pytest.mark.parametrize(("page", "line", "code"), BLOCKS, ids=[f"{p}:{n}" for p, n, _ in BLOCKS])
def test_the_python_example_runs_and_prints_what_it_says(
    page: str, line: int, code: str, tmp_path: Path
) -> None:
    if "../shared" in code and not SHARED_DATA.is_dir():
        pytest.skip(f"the example reads ../shared/data, absent (looked in {SHARED_DATA})")
    checkout = tmp_path / "checkout"
    checkout.mkdir()
    for folder in ("nets", "configs", "docs"):
        shutil.copytree(REPO / folder, checkout / folder, ignore=shutil.ignore_patterns("build"))
    if SHARED_DATA.is_dir():
        (tmp_path / "shared").mkdir()
        (tmp_path / "shared" / "data").symlink_to(SHARED_DATA)
    script = tmp_path / "example.py"
    script.write_text(code, encoding="utf-8")
    result = subprocess.run(
        [sys.executable, str(script)], cwd=checkout, capture_output=True, text=True, timeout=120
    )
    assert result.returncode == 0, f"{page}:{line}\n{result.stderr}"
    expected = _expected_prints(code)
    if expected is not None:
        assert result.stdout.splitlines() == expected, f"{page}:{line} printed\n{result.stdout}"
