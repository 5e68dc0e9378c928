"""A command that succeeds leaves standard error empty when it is not a terminal.

Found walking the replay journey: ``smartloc replay ... 2>err.txt`` left a lone blank line in
``err.txt`` (rich's transient progress bar on a non-terminal), and so did ``run`` and ``sim``.
"""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO, shared_file


def _stderr(*args: str) -> str:
    result = CliRunner().invoke(main, list(args))
    assert result.exit_code == 0, result.output
    return result.stderr


def test_run() -> None:
    assert _stderr("run", str(REPO / "configs" / "scripted_paper.yaml")) == ""


def test_sim(tmp_path: Path) -> None:
    assert _stderr("sim", "corridor", "--steps", "20", "--out", str(tmp_path / "s")) == ""


def test_replay() -> None:
    log = shared_file("laser/intel-910-raw.clf.gz")
    reference = shared_file("laser/intel-910-gmapping.tum.gz")
    assert _stderr("replay", str(log), "--reference", str(reference), "--max-scans", "3") == ""
