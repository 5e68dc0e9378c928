"""``net convert`` writes an editor header that points at a schema that exists.

Found walking the net-editing journey: a net converted into another folder started with
``$schema=../docs/net.schema.json`` wherever it was written, a path that pointed nowhere.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.cli.net_convert import schema_header_path
from tests.conftest import REPO

NET = str(REPO / "nets" / "smart_localization.yaml")
SCHEMA = REPO / "docs" / "net.schema.json"


def _first_line(target: Path) -> str:
    result = CliRunner().invoke(main, ["net", "convert", NET, str(target)])
    assert result.exit_code == 0, result.output
    return target.read_text(encoding="utf-8").splitlines()[0]


def test_a_schema_beside_the_target(tmp_path: Path) -> None:
    shutil.copy(SCHEMA, tmp_path / "net.schema.json")
    assert _first_line(tmp_path / "robot.yaml") == (
        "# yaml-language-server: $schema=net.schema.json"
    )


def test_the_docs_schema_of_a_checkout_above(tmp_path: Path) -> None:
    (tmp_path / "docs").mkdir()
    shutil.copy(SCHEMA, tmp_path / "docs" / "net.schema.json")
    (tmp_path / "nets" / "robot").mkdir(parents=True)
    assert _first_line(tmp_path / "nets" / "robot" / "x.yaml") == (
        "# yaml-language-server: $schema=../../docs/net.schema.json"
    )


def test_no_schema_anywhere_no_header(tmp_path: Path) -> None:
    if any((above / "docs" / "net.schema.json").is_file() for above in tmp_path.parents):
        pytest.skip("a docs/net.schema.json above the temporary folder")
    assert schema_header_path(tmp_path / "x.yaml") is None
    assert _first_line(tmp_path / "x.yaml") == "format: 1"


def test_inside_this_checkout_it_is_the_usual_header() -> None:
    assert schema_header_path(REPO / "nets" / "x.yaml") == "../docs/net.schema.json"
