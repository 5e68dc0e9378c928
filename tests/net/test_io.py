"""load_net given a folder: says so and names net files in it (analyze, net show, net run)."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.errors import NetFileError
from smartloc.net.io import load_net
from tests.conftest import REPO


def test_a_folder_is_not_a_net_file_and_the_hint_names_nets_inside(tmp_path: Path) -> None:
    (tmp_path / "model").mkdir()
    (tmp_path / "model" / "model.pnml").write_text("<pnml/>", encoding="utf-8")
    (tmp_path / "model" / "GenericPropertiesVerdict.xml").write_text("<x/>", encoding="utf-8")
    with pytest.raises(NetFileError) as info:
        load_net(tmp_path)
    (diag,) = info.value.diagnostics
    assert diag.message == "is not a file: it is a folder"
    assert diag.file == str(tmp_path)
    assert diag.hint is not None
    # the .pnml first: a .xml may be any XML file (the MCC's verdicts)
    assert "(here: model/model.pnml, model/GenericPropertiesVerdict.xml)" in diag.hint
    assert "`smartloc verify` and `smartloc net check` take a folder" in diag.hint


def test_an_empty_folder_gets_the_hint_without_examples(tmp_path: Path) -> None:
    with pytest.raises(NetFileError) as info:
        load_net(tmp_path)
    (diag,) = info.value.diagnostics
    assert diag.hint is not None and "(here:" not in diag.hint


def test_analyze_on_a_folder_exits_2_with_the_message() -> None:
    result = CliRunner().invoke(main, ["analyze", str(REPO / "nets")])
    assert result.exit_code == 2
    assert "is not a file: it is a folder" in result.output
    assert "unknown net file type" not in result.output
    assert "Traceback" not in result.output
