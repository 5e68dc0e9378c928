"""``smartloc conform RUN NET`` takes the run directory too.

Found walking the journeys: ``smartloc run --out`` writes ``run.jsonl``, ``replay`` and
``demo`` write ``cycles.jsonl``; giving the run directory said "File 'runs/p' is a directory".
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO

CONFIG = REPO / "configs" / "scripted_paper.yaml"
NET = str(REPO / "nets" / "smart_localization.yaml")


def invoke(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, list(args))
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stdout, result.stderr


def test_run_directories_of_run_and_of_replay_or_demo(tmp_path: Path) -> None:
    out = tmp_path / "paper"
    assert invoke("run", str(CONFIG), "--out", str(out))[0] == 0
    code, stdout, _ = invoke("conform", str(out), NET, "--format", "json")
    assert code == 0
    assert json.loads(stdout)["run"] == str(out / "run.jsonl")
    replay_like = tmp_path / "replay"
    replay_like.mkdir()
    shutil.copy(out / "run.jsonl", replay_like / "cycles.jsonl")
    code, stdout, _ = invoke("conform", str(replay_like), NET)
    assert code == 0
    assert stdout.startswith(f"{replay_like / 'cycles.jsonl'}: 8 cycles replayed")


def test_a_folder_without_a_record_is_a_located_error(tmp_path: Path) -> None:
    code, stdout, stderr = invoke("conform", str(tmp_path), NET)
    assert code == 2
    assert (
        f"{tmp_path}: a run directory without a run record (looked for run.jsonl and cycles.jsonl)"
        in stderr
    )
    assert "Traceback" not in stdout + stderr
