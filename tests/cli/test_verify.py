"""``smartloc verify``: exit codes, JSON, JUnit XML, errors without tracebacks."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner
from defusedxml.ElementTree import parse as parse_xml

from smartloc.cli import main
from tests.conftest import REPO

NET = str(REPO / "nets" / "smart_localization.yaml")
BROKEN = str(REPO / "docs" / "examples" / "broken_crowd_net.yaml")


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, ["verify", *args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stdout, result.stderr


def test_shipped_net_passes_with_table() -> None:
    code, out, _ = run(NET)
    assert code == 0
    assert "move_back_only_when_crowded" in out and "26 properties, 0 failed" in out
    assert "counterexample" not in out


def test_bundled_net_by_name() -> None:
    code, out, _ = run("smart_localization", "-p", "safe")
    assert code == 0 and "1 property, 0 failed" in out


def test_broken_net_exits_1_with_counterexample() -> None:
    code, out, _ = run(BROKEN)
    assert code == 1
    assert "FAILED" in out
    assert "counterexample:" in out
    assert "2. NotObstacles: t4 -> {P2, P3, P5, P10, P12}" in out


def test_json_is_pure_and_has_the_documented_shape() -> None:
    code, out, _ = run(NET, BROKEN, "--format", "json")
    assert code == 1
    data = json.loads(out)
    assert [n["file"] for n in data["nets"]] == [NET, BROKEN]
    first = data["nets"][0]
    assert first["states"] == 6 and first["passed"]
    prop = first["properties"][0]
    assert {"name", "formula", "holds", "expected", "trace"} <= set(prop)
    broken = {p["name"]: p for p in data["nets"][1]["properties"]}
    trace = broken["move_back_only_when_crowded"]["trace"]
    assert trace[-1]["marking"] == {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P12": 1}
    assert data["passed"] is False


def test_junit_report(tmp_path: Path) -> None:
    out_file = tmp_path / "reports" / "verify.xml"
    code, _, _ = run(NET, BROKEN, "--junit", str(out_file))
    assert code == 1
    root = parse_xml(out_file).getroot()
    assert root.tag == "testsuites"
    assert root.get("tests") == str(26 + 4) and root.get("failures") == "2"
    suites = root.findall("testsuite")
    assert [s.get("name") for s in suites] == [NET, BROKEN]
    failures = suites[1].findall("testcase/failure")
    assert len(failures) == 2
    assert failures[0].get("type") == "PropertyViolation"
    assert "NotObstacles: t4 -> {P2, P3, P5, P10, P12}" in (failures[0].text or "")
    case_names = [c.get("name") for c in suites[0].findall("testcase")]
    assert "locsucc_gives_absolute_in_one_cycle" in case_names


def test_ad_hoc_formula_on_the_plain_graph() -> None:
    code, out, _ = run(NET, "-p", "AG (P1 + P2 == 1)", "--graph", "plain", "--format", "json")
    assert code == 0
    (prop,) = json.loads(out)["nets"][0]["properties"]
    assert prop["graph"] == "plain" and prop["holds"]


def test_cycle_alphabet_option() -> None:
    code, out, _ = run(
        NET,
        "--cycle",
        "LocSucc|NotLocSucc,Obstacles|NotObstacles",
        "-p",
        "AG AX[LocSucc] P7",
        "--format",
        "json",
    )
    assert code == 0
    assert json.loads(out)["nets"][0]["graphs"]["behaviour"]["edges"] == 24


def test_bad_formula_exits_2_with_location() -> None:
    code, _, err = run(NET, "-p", "AG (P13 -> P9)")
    assert code == 2
    assert "no place 'P13'" in err and "Traceback" not in err
    code, out, _ = run(NET, "-p", "AG (P1 ->", "--format", "json")
    assert code == 2
    data = json.loads(out)
    assert "expected" in data["nets"][0]["diagnostics"][0]["message"]


def test_unknown_cycle_event_exits_2() -> None:
    code, _, err = run(NET, "--cycle", "LocSuc")
    assert code == 2 and "did you mean 'LocSucc'" in err


def test_missing_file_exits_2_and_other_nets_still_run(tmp_path: Path) -> None:
    junit = tmp_path / "j.xml"
    code, out, err = run(str(tmp_path / "absent.yaml"), NET, "--junit", str(junit))
    assert code == 2
    assert "absent.yaml" in err
    assert "26 properties, 0 failed" in out
    root = parse_xml(junit).getroot()
    assert root.get("errors") == "1"
    assert root.find("testsuite/testcase/error").get("type") == "InputError"


def test_help_has_an_example() -> None:
    result = CliRunner().invoke(main, ["verify", "--help"])
    assert result.exit_code == 0 and "smartloc verify nets/smart_localization.yaml" in result.output


def test_docs_counterexamples_match_the_real_output() -> None:
    """The transcripts in docs/verification.md are what the command prints."""
    doc = (REPO / "docs" / "verification.md").read_text(encoding="utf-8")
    for net, lines in (
        (
            BROKEN,
            [
                "  1. Obstacles: t3 t11 -> {P2, P3, P5, P9, P12}",
                "  2. NotObstacles: t4 -> {P2, P3, P5, P10, P12}",
                "4 properties, 2 failed",
            ],
        ),
        (
            str(REPO / "docs" / "examples" / "livelock_net.yaml"),
            ["  1. Obstacles: t3 then forever speak -> hush -> ... (livelock)"],
        ),
    ):
        _, out, _ = run(net)
        for line in lines:
            assert line in doc and line in out.splitlines()


def test_pre_commit_hook_definition() -> None:
    import re

    import yaml

    (hook,) = yaml.safe_load((REPO / ".pre-commit-hooks.yaml").read_text(encoding="utf-8"))
    assert hook["id"] == "smartloc-verify"
    assert hook["entry"] == "smartloc verify --require-properties"
    files = re.compile(hook["files"])
    assert files.search("nets/smart_localization.yaml")
    assert files.search("robot/nets/custom.pnml")
    assert not files.search("nets/scenarios/crowd.yaml")
