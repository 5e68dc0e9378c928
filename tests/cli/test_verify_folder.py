"""``smartloc verify FOLDER``: a folder stands for the net files directly inside it.

Found walking the CI journey: ``smartloc verify nets/`` said "unknown net file type '(no
suffix)'" while ``smartloc net check nets`` checked the folder's nets.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import REPO

NET = REPO / "nets" / "smart_localization.yaml"
BROKEN = REPO / "docs" / "examples" / "broken_crowd_net.yaml"


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, ["verify", *args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stdout, result.stderr


def test_folder_verifies_each_net_inside(tmp_path: Path) -> None:
    shutil.copy(NET, tmp_path / "a.yaml")
    shutil.copy(BROKEN, tmp_path / "b.yaml")
    (tmp_path / "notes.txt").write_text("not a net\n", encoding="utf-8")
    (tmp_path / "scenarios").mkdir()  # sub-folders are not entered
    shutil.copy(BROKEN, tmp_path / "scenarios" / "c.yaml")
    code, out, _ = run(str(tmp_path), "--format", "json")
    assert code == 1  # b.yaml has failing properties
    files = [Path(n["file"]).name for n in json.loads(out)["nets"]]
    assert files == ["a.yaml", "b.yaml"]


def test_folder_of_passing_nets_exits_0(tmp_path: Path) -> None:
    shutil.copy(NET, tmp_path / "robot.yaml")
    code, out, _ = run(str(tmp_path), "-p", "safe")
    assert code == 0
    assert "robot.yaml" in out and "1 property, 0 failed" in out


def test_folder_without_nets_is_a_located_error(tmp_path: Path) -> None:
    code, out, err = run(str(tmp_path))
    assert code == 2
    assert f"{tmp_path}: no net files in this folder" in err
    assert "hint: net files end in .yaml, .yml, .pnml, .xml" in err
    assert "Traceback" not in err + out
