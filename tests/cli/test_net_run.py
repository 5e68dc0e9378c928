"""``smartloc net run`` and ``smartloc net render`` from the command line."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.cli.net_run import parse_event_cycles, parse_marking
from smartloc.errors import UserError
from tests.conftest import REPO

SHIPPED = REPO / "nets" / "smart_localization.yaml"


def _run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(main, ["net", *args])
    return result.exit_code, result.stdout, result.stderr


def test_events_json_lists_cycles_with_marked_places_only() -> None:
    code, out, _ = _run(
        "run",
        str(SHIPPED),
        "--events",
        "NotLocSucc,NotObstacles;LocSucc,NotObstacles",
        "--format",
        "json",
    )
    assert code == 0
    data = json.loads(out)
    cycles = data["cycles"]
    assert [c["cycle"] for c in cycles] == [0, 1, 2]
    assert cycles[0]["events"] == [] and cycles[0]["fired"] == []
    assert cycles[0]["marking"] == {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P11": 1}
    assert cycles[1]["events"] == ["NotLocSucc", "NotObstacles"] and cycles[1]["fired"] == []
    assert cycles[2]["fired"] == ["t1", "t5", "t7", "t9"]
    assert cycles[2]["marking"] == {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}
    assert cycles[2]["by_event"] == [
        {"event": "LocSucc", "fired": ["t1", "t5", "t7", "t9"]},
        {"event": "NotObstacles", "fired": []},
    ]
    assert cycles[2]["actions"] == {
        "samples": "tracking",
        "motion": "planned",
        "pose_source": "localizer",
        "update": "normal",
    }
    assert "ok" not in data  # nothing was expected


def test_quick_start_crowd_scenario_text() -> None:
    code, out, _ = _run("run", str(SHIPPED), "--scenario", "crowd")
    assert code == 0, out
    assert "scenario crowd" in out
    assert "NotLocSucc → t2 t6 t10" in out
    assert "Obstacles → t3 t11" in out
    assert "P2 P3 P6 P9 P12" in out
    assert "say: Please move back." in out
    assert "every expected marking and firing sequence matched" in out


@pytest.mark.parametrize("name", ["start", "locsucc", "crowd", "people_leave"])
def test_every_shipped_scenario_passes_in_json(name: str) -> None:
    code, out, _ = _run("run", str(SHIPPED), "--scenario", name, "--format", "json")
    assert code == 0
    data = json.loads(out)
    assert data["ok"] is True and data["failures"] == []
    assert data["scenario"] == name


def test_unknown_event_is_a_usage_error_with_did_you_mean() -> None:
    code, _, err = _run("run", str(SHIPPED), "--events", "LocSucc;Obstacle")
    assert code == 2
    assert "--events, cycle 2" in err
    assert "did you mean 'Obstacles'" in err
    assert "Traceback" not in err


def test_mismatching_scenario_exits_1_and_says_where(tmp_path: Path) -> None:
    scenario = tmp_path / "wrong.yaml"
    scenario.write_text(
        "format: 1\n"
        "cycles:\n"
        "  - events: [LocSucc, NotObstacles]\n"
        "    expect: [P1, P4, P7, P10, P11]\n"
        "  - events: [NotLocSucc, Obstacles]\n"
        "    expect: [P2, P3, P6, P10, P11]\n",
        encoding="utf-8",
    )
    code, out, _ = _run("run", str(SHIPPED), "--scenario", str(scenario))
    assert code == 1
    assert "cycle 2 (events NotLocSucc, Obstacles)" in out
    assert "missing P10, P11" in out and "unexpected P9, P12" in out
    code, out, _ = _run("run", str(SHIPPED), "--scenario", str(scenario), "--format", "json")
    assert code == 1
    data = json.loads(out)
    assert data["ok"] is False
    assert data["cycles"][1]["ok"] is True and data["cycles"][2]["ok"] is False


def test_scenario_with_unknown_names_is_located(tmp_path: Path) -> None:
    scenario = tmp_path / "typo.yaml"
    scenario.write_text(
        "format: 1\ncycles:\n  - events: [LocSuc]\n    expect: [P1, P44]\n", encoding="utf-8"
    )
    code, _, err = _run("run", str(SHIPPED), "--scenario", str(scenario))
    assert code == 2
    assert f"{scenario}:3:" in err and "LocSuc" in err and "LocSucc" in err
    assert f"{scenario}:4:" in err and "P44" in err


def test_livelock_is_reported_with_its_cycle(tmp_path: Path) -> None:
    net = tmp_path / "loop.yaml"
    net.write_text(
        "format: 1\n"
        "places: [{id: A, tokens: 1}, {id: B}]\n"
        "transitions:\n"
        "  - {id: go, event: Go, in: [A], out: [B]}\n"
        "  - {id: there, in: [B], out: [A]}\n"
        "  - {id: back, event: Back, in: [A], out: [B]}\n",
        encoding="utf-8",
    )
    code, out, _ = _run("run", str(net), "--events", "Go", "--format", "json")
    assert code == 0  # there fires once, then nothing is enabled: no livelock
    assert json.loads(out)["cycles"][1]["fired"] == ["go", "there"]
    loop = tmp_path / "livelock.yaml"
    loop.write_text(
        "format: 1\n"
        "places: [{id: S, tokens: 1}, {id: A}, {id: B}]\n"
        "transitions:\n"
        "  - {id: go, event: Go, in: [S], out: [A]}\n"
        "  - {id: ab, in: [A], out: [B]}\n"
        "  - {id: ba, in: [B], out: [A]}\n",
        encoding="utf-8",
    )
    result = CliRunner().invoke(main, ["net", "run", str(loop), "--events", "Go", "--bound", "30"])
    assert result.exit_code == 2
    assert "livelock" in result.stderr and "after 30 firings" in result.stderr
    assert "ab -> ba" in result.stderr or "ba -> ab" in result.stderr
    assert "Traceback" not in result.stderr


def test_events_and_scenario_together_are_refused() -> None:
    code, _, err = _run("run", str(SHIPPED), "--events", "LocSucc", "--scenario", "crowd")
    assert code == 2 and "not both" in err


def test_parse_event_cycles() -> None:
    assert parse_event_cycles(" A , B ;C;") == [["A", "B"], ["C"]]
    with pytest.raises(UserError, match="cycle 2 is empty"):
        parse_event_cycles("A;;B")
    with pytest.raises(UserError, match="empty event name"):
        parse_event_cycles("A,,B")


def test_parse_marking() -> None:
    assert parse_marking("P1, P4=2,P1") == {"P1": 2, "P4": 2}
    with pytest.raises(UserError, match="integer"):
        parse_marking("P1=x")


def test_render_dot_with_marking(tmp_path: Path) -> None:
    out = tmp_path / "net.dot"
    code, stdout, _ = _run(
        "render", str(SHIPPED), "-o", str(out), "--marking", "P2,P3,P6,P9,P12", "--format", "json"
    )
    assert code == 0
    data = json.loads(stdout)
    assert data["marking"] == {"P2": 1, "P3": 1, "P6": 1, "P9": 1, "P12": 1}
    assert data["format"] == "dot" and data["bytes"] == out.stat().st_size
    text = out.read_text(encoding="utf-8")
    assert text.startswith('digraph "smart_localization"')


def test_render_refuses_to_overwrite_and_bad_markings(tmp_path: Path) -> None:
    out = tmp_path / "net.dot"
    out.write_text("keep me", encoding="utf-8")
    code, _, err = _run("render", str(SHIPPED), "-o", str(out))
    assert code == 2 and "--force" in err
    assert out.read_text(encoding="utf-8") == "keep me"
    code, _, err = _run("render", str(SHIPPED), "-o", str(tmp_path / "x.dot"), "--marking", "P13")
    assert code == 2 and "no place 'P13'" in err
    assert not (tmp_path / "x.dot").exists()


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' is not installed")
def test_render_svg_with_graphviz(tmp_path: Path) -> None:
    out = tmp_path / "net.svg"
    code, stdout, _ = _run("render", str(SHIPPED), "-o", str(out))
    assert code == 0, stdout
    svg = out.read_text(encoding="utf-8")
    assert "<svg" in svg and "LocalizerFault" in svg and "P12" in svg


def test_render_svg_without_graphviz_says_how_to_install(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))  # no 'dot' here
    out = tmp_path / "net.png"
    code, _, err = _run("render", str(SHIPPED), "-o", str(out))
    assert code == 2
    assert "apt-get install graphviz" in err
    assert not out.exists()


def _doc_block(after: str) -> str:
    text = (REPO / "docs" / "engine.md").read_text(encoding="utf-8")
    start = text.index("```\n", text.index(after)) + 4
    return text[start : text.index("```", start)]


def test_docs_show_the_real_crowd_output() -> None:
    code, out, _ = _run("run", str(SHIPPED), "--scenario", "crowd")
    assert code == 0
    block = _doc_block("the stable marking and the actions in force:")
    lines = out.splitlines()
    assert block.splitlines() == lines[lines.index(block.splitlines()[0]) :]


def test_docs_show_the_real_unknown_event_error() -> None:
    block = _doc_block("unknown event gets a did-you-mean:")
    command, message = block.strip().splitlines()
    assert (
        command == '$ smartloc net run nets/smart_localization.yaml --events "LocSuc,NotObstacles"'
    )
    code, _, err = _run("run", str(SHIPPED), "--events", "LocSuc,NotObstacles")
    assert code == 2
    assert err.strip() == message


def test_the_pnml_copy_of_the_shipped_net_runs_the_same() -> None:
    pnml = REPO / "nets" / "smart_localization.pnml"
    if not pnml.is_file():
        pytest.skip("nets/smart_localization.pnml is not generated yet")
    outs = []
    for path in (SHIPPED, pnml):
        code, out, _ = _run("run", str(path), "--scenario", "people_leave", "--format", "json")
        assert code == 0
        outs.append([(c["fired"], c["marking"]) for c in json.loads(out)["cycles"]])
    assert outs[0] == outs[1]
