"""``smartloc verify --require-properties``: a net with nothing to check fails (exit 1) for CI."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from smartloc.cli import main

PLAIN = (
    "format: 1\nplaces: [{id: A, tokens: 1}, {id: B}]\n"
    "transitions: [{id: t, event: Go, in: [A], out: [B]}]\n"
)
WITH_ONE = PLAIN + "properties:\n  - {name: b_reachable, formula: EF B}\n"


@pytest.fixture
def nets(tmp_path: Path) -> tuple[Path, Path]:
    plain, checked = tmp_path / "plain.yaml", tmp_path / "checked.yaml"
    plain.write_text(PLAIN, encoding="utf-8")
    checked.write_text(WITH_ONE, encoding="utf-8")
    return plain, checked


def _verify(*args: str | Path) -> Result:
    return CliRunner().invoke(main, ["verify", *map(str, args)])


def test_without_the_flag_a_net_without_properties_still_exits_0(nets: tuple[Path, Path]) -> None:
    plain, _ = nets
    res = _verify(plain)
    assert res.exit_code == 0 and "nothing was checked" in res.stdout
    info = json.loads(_verify(plain, "--format", "json").stdout)
    assert info["passed"] is True and info["without_properties"] == [str(plain)]


def test_with_the_flag_it_fails_and_says_how_to_fix_it(nets: tuple[Path, Path]) -> None:
    plain, checked = nets
    res = _verify(plain, checked, "--require-properties")
    assert res.exit_code == 1, res.output
    assert f"{plain}: FAILED: no properties, nothing was checked" in res.stdout
    assert "add a `properties:` block" in res.stdout and "-p FORMULA" in res.stdout
    assert "1 property, 0 failed" in res.stdout  # the other net is still checked and shown
    info = json.loads(_verify(plain, checked, "--require-properties", "--format", "json").stdout)
    assert info["passed"] is False and info["without_properties"] == [str(plain)]
    first, second = info["nets"]
    assert first["passed"] is False and "--require-properties" in first["failure"]
    assert second["passed"] is True and "failure" not in second


def test_a_net_with_properties_or_a_formula_given_passes(nets: tuple[Path, Path]) -> None:
    plain, checked = nets
    assert _verify(checked, "--require-properties").exit_code == 0
    res = _verify(plain, "--require-properties", "-p", "EF B")
    assert res.exit_code == 0, res.output
    assert _verify(plain, "--require-properties", "-p", "AG A").exit_code == 1  # it fails


def test_bad_input_is_still_exit_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: 1\nplaces: [{id: A, tokens: -1}]\n", encoding="utf-8")
    assert _verify(bad, "--require-properties").exit_code == 2


def test_the_junit_report_has_a_failure_for_the_unchecked_net(
    nets: tuple[Path, Path], tmp_path: Path
) -> None:
    plain, checked = nets
    report = tmp_path / "reports" / "verify.xml"
    assert _verify(plain, checked, "--require-properties", "--junit", report).exit_code == 1
    root = ET.parse(report).getroot()
    assert root.get("tests") == "2" and root.get("failures") == "1"
    suite = root.find(f"testsuite[@name='{plain}']")
    assert suite is not None and suite.get("failures") == "1"
    (case,) = suite.findall("testcase")
    assert case.get("name") == "properties declared"
    failure = case.find("failure")
    assert failure is not None and failure.get("type") == "NoProperties"
    # without the flag the same net is an empty suite, as before
    assert _verify(plain, "--junit", report).exit_code == 0
    root = ET.parse(report).getroot()
    assert root.get("tests") == "0" and root.get("failures") == "0"
