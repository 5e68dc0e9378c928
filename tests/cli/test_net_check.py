"""``smartloc net check`` / ``net show``: every problem of every file, exit codes, pure JSON."""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO
from tests.net.golden.update import GOLDEN

SHIPPED = REPO / "nets" / "smart_localization.yaml"
VALID = GOLDEN / "valid_full.yaml"
BROKEN = GOLDEN / "several_errors.yaml"


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner(env={"COLUMNS": "200"}).invoke(main, ["net", *args])
    return result.exit_code, result.stdout, result.stderr


def test_check_valid_files_exit_0() -> None:
    code, out, _ = run("check", str(VALID), str(GOLDEN / "valid_minimal.yaml"))
    assert code == 0
    assert f"✓ {VALID}: valid (4 places, 4 transitions, 2 events, 2 properties)" in out
    assert "2 of 2 files valid" in out


def test_check_lists_all_errors_of_all_files() -> None:
    code, out, _ = run("check", str(BROKEN), str(VALID), str(GOLDEN / "zero_weight.yaml"))
    assert code == 2
    lines = out.splitlines()
    assert f"✗ {BROKEN}: 8 problems" in lines
    expected = (GOLDEN / "several_errors.expected").read_text().splitlines()
    for line in expected:
        assert f"  {GOLDEN}/{line}" in lines
    assert any(line.startswith(f"  {GOLDEN}/zero_weight.yaml:9:15: ") for line in lines)
    assert "1 of 3 files valid" in out


def test_check_json_is_pure_json() -> None:
    code, out, _ = run("check", str(VALID), str(BROKEN), "--format", "json")
    assert code == 2
    data = json.loads(out)
    files = data["files"]
    assert [f["valid"] for f in files] == [True, False]
    assert files[0] == {"file": str(VALID), "valid": True, "errors": []}
    first = files[1]["errors"][0]
    assert first == {
        "file": str(BROKEN),
        "line": 4,
        "column": 22,
        "path": "places[1].tokens",
        "message": "initial tokens must be 0 or more, got -1",
        "hint": "write a whole number >= 0",
        "element": "P2",
    }
    assert len(files[1]["errors"]) == 8


def test_check_missing_file_and_bad_suffix(tmp_path: Path) -> None:
    code, out, _ = run("check", str(tmp_path / "nope.yaml"), str(tmp_path / "x.txt"))
    assert code == 2
    assert "nope.yaml: file not found (hint: check the path" in out
    assert "unknown net file type '.txt'" in out


def test_check_plain_pt(tmp_path: Path) -> None:
    path = GOLDEN / "immediate_always_enabled.yaml"
    assert run("check", str(path))[0] == 2
    assert run("check", "--plain-pt", str(path))[0] == 0


def test_check_shipped_net() -> None:
    if not SHIPPED.is_file():
        pytest.skip("nets/smart_localization.yaml not written yet")
    code, out, _ = run("check", str(SHIPPED))
    assert code == 0, out


def test_show_text_tables() -> None:
    code, out, _ = run("show", str(VALID))
    assert code == 0
    for title in ("Places", "Transitions", "Events", "Properties"):
        assert title in out
    assert "every_feature" in out
    assert "(immediate)" in out
    assert "motion: planned; say: Working." in out
    assert "samples: {global: 500}" in out
    assert "initial marking: {Idle, Jobs×2}" in out


def test_show_json_matches_the_net() -> None:
    code, out, _ = run("show", str(VALID), "--format", "json")
    assert code == 0
    data = json.loads(out)
    net = load_net_yaml(VALID)
    assert [p["id"] for p in data["places"]] == list(net.place_ids)
    assert data["transitions"][0] == {
        "id": "submit",
        "label": "A job arrives",
        "event": "Job",
        "priority": 0,
        "in": {},
        "out": {"Jobs": 1},
        "read": {},
        "inhibit": {"Jobs": 5},
    }
    assert data["events"] == {"Job": ["submit"], "Done": ["done"]}
    assert data["immediate"] == ["start", "alarm"]
    assert data["initial_marking"] == {"Idle": 1, "Jobs": 2}
    assert data["places"][1]["actions"] == {"motion": "planned", "say": "Working."}
    assert data["properties"][0]["formula"] == "bounded(5)"


def test_show_invalid_file_is_a_user_error() -> None:
    code, out, err = run("show", str(BROKEN))
    assert code == 2
    assert "Traceback" not in out + err
    assert "several_errors.yaml:9:14: transitions[0].in.P7" in err


def test_show_invalid_file_json() -> None:
    code, out, _ = run("show", str(BROKEN), "--format", "json")
    assert code == 2
    assert len(json.loads(out)["diagnostics"]) == 8


def test_help_has_examples() -> None:
    for sub in ("check", "show"):
        code, out, _ = run(sub, "--help")
        assert code == 0
        assert f"smartloc net {sub} nets/smart_localization.yaml" in out


@pytest.mark.parametrize(("page", "count"), [("cli.md", 2), ("net-format.md", 2)])
def test_doc_transcripts(page: str, count: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """The `net check` examples of the docs print what the page shows (`...` elides lines)."""
    monkeypatch.chdir(REPO)
    text = (REPO / "docs" / page).read_text(encoding="utf-8")
    blocks = [b.split("\n", 1)[1] for b in text.split("```")[1::2] if b.startswith("console")]
    checked = 0
    for block in blocks:
        command, _, shown = block.partition("\n")
        args = shlex.split(command.removeprefix("$ "))
        if args[:3] != ["smartloc", "net", "check"]:
            continue
        result = CliRunner(env={"COLUMNS": "200"}).invoke(main, args[1:])
        if "  ...\n" in shown:
            printed = result.stdout.splitlines()
            for line in shown.splitlines():
                assert line.strip() == "..." or line in printed, (command, line)
        else:
            assert result.stdout == shown, command
        checked += 1
    assert checked == count


def test_check_parses_property_formulas(tmp_path: Path) -> None:
    path = tmp_path / "formulas.yaml"
    path.write_text(
        "format: 1\n"
        "places: [{id: P1, tokens: 1}, {id: P2}]\n"
        "transitions: [{id: t1, event: Go, in: [P1], out: [P2]}]\n"
        "properties:\n"
        '  - {name: a, formula: "AG (P1 -> P3)"}\n'
        '  - {name: b, formula: "EX[Gone] P2"}\n'
        "  - {name: c, formula: AG EF P1, graph: plain}\n"
    )
    code, out, _ = run("check", str(path), "--format", "json")
    assert code == 2
    errors = json.loads(out)["files"][0]["errors"]
    assert [(e["line"], e["column"], e["path"], e["element"]) for e in errors] == [
        (5, 35, "properties[0].formula", "P3"),
        (6, 28, "properties[1].formula", "Gone"),
    ]
    assert "the net has no place 'P3'" in errors[0]["message"]
    assert errors[1]["hint"] == "did you mean 'Go'?"


def test_check_a_folder(tmp_path: Path) -> None:
    (tmp_path / "a.yaml").write_text((GOLDEN / "valid_minimal.yaml").read_text())
    (tmp_path / "b.yml").write_text((GOLDEN / "zero_weight.yaml").read_text())
    (tmp_path / "notes.txt").write_text("not a net")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "c.yaml").write_text("format: 2\n")  # folders are not recursed
    code, out, _ = run("check", str(tmp_path), "--format", "json")
    assert code == 2
    files = json.loads(out)["files"]
    assert [(Path(f["file"]).name, f["valid"]) for f in files] == [
        ("a.yaml", True),
        ("b.yml", False),
    ]
    code, out, _ = run("check", str(tmp_path / "sub" / "c.yaml"), str(tmp_path / "a.yaml"))
    assert code == 2


def test_check_an_empty_folder(tmp_path: Path) -> None:
    code, out, _ = run("check", str(tmp_path))
    assert code == 2
    assert "no net files in this folder" in out


def test_show_pnml_matches_yaml(tmp_path: Path) -> None:
    from smartloc.net.io import save_net

    pnml = save_net(load_net_yaml(VALID), tmp_path / "valid_full.pnml")
    _, from_yaml, _ = run("show", str(VALID), "--format", "json")
    code, from_pnml, _ = run("show", str(pnml), "--format", "json")
    assert code == 0
    a, b = json.loads(from_yaml), json.loads(from_pnml)
    a.pop("file")
    b.pop("file")
    assert a == b


def test_check_pnml_files(tmp_path: Path) -> None:
    from smartloc.net.io import save_net
    from smartloc.net.model import Net

    good = save_net(load_net_yaml(VALID), tmp_path / "good.pnml")
    looping = Net.model_validate(
        {"format": 1, "places": [{"id": "P1"}], "transitions": [{"id": "t1", "out": ["P1"]}]}
    )
    bad = save_net(looping, tmp_path / "bad.pnml")
    code, out, _ = run("check", str(good), str(bad), "--format", "json")
    assert code == 2
    files = json.loads(out)["files"]
    assert files[0]["valid"] is True
    (error,) = files[1]["errors"]
    assert error["element"] == "t1"
    assert error["line"] is not None
    assert "fires forever" in error["message"]
    assert run("check", "--plain-pt", str(bad))[0] == 0
