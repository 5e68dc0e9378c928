from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from tests.conftest import shared_file

MUTEX = """\
format: 1
name: mutex
places:
  - {id: idle_a, tokens: 1}
  - {id: crit_a}
  - {id: idle_b, tokens: 1}
  - {id: crit_b}
  - {id: lock, tokens: 1}
transitions:
  - {id: enter_a, in: [idle_a, lock], out: [crit_a]}
  - {id: leave_a, in: [crit_a], out: [idle_a, lock]}
  - {id: enter_b, in: [idle_b, lock], out: [crit_b]}
  - {id: leave_b, in: [crit_b], out: [idle_b, lock]}
"""

LEAKY = """\
format: 1
name: leaky
places:
  - {id: ready, tokens: 1}
  - {id: queue}
transitions:
  - {id: submit, in: [ready], out: [ready, queue]}
"""


def _write(tmp_path: Path, text: str, name: str = "net.yaml") -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_json_report_has_every_field(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["analyze", _write(tmp_path, MUTEX), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["states"] == 3 and data["edges"] == 4
    assert data["max_tokens_place"] == 1 and data["max_tokens_marking"] == 3
    assert data["deadlocks"] == 0
    assert data["bounded"] is True and data["safe"] is True
    assert data["live"] is True and data["reversible"] is True
    assert data["complete"] is True and data["stop_reason"] is None
    equations = {inv["equation"] for inv in data["invariants"]["p"]}
    assert equations == {"idle_a + crit_a = 1", "idle_b + crit_b = 1", "crit_a + crit_b + lock = 1"}
    assert [inv["equation"] for inv in data["invariants"]["t"]] == [
        "enter_a + leave_a",
        "enter_b + leave_b",
    ]
    assert data["seconds"] >= 0
    siphons = data["siphons"]
    assert {tuple(x) for x in siphons["siphons"]} == {
        ("idle_a", "crit_a"),
        ("idle_b", "crit_b"),
        ("crit_a", "crit_b", "lock"),
    }
    assert siphons["commoner"] is True and siphons["deadlock_free_by_commoner"] is True


def test_text_report_and_liveness(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["analyze", _write(tmp_path, MUTEX), "--liveness", "-q"])
    assert result.exit_code == 0, result.output
    assert "states" in result.stdout and "3" in result.stdout
    assert "crit_a + crit_b + lock = 1" in result.stdout
    assert "enter_a: L4" in result.stdout
    assert "every siphon holds a marked trap (Commoner): yes" in result.stdout


def test_unbounded_net_is_reported_with_its_pump(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["analyze", _write(tmp_path, LEAKY), "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["bounded"] is False and data["stop_reason"] == "unbounded"
    assert data["states"] is None
    assert data["unbounded"] == [
        {"place": "queue", "prefix": [], "pump": ["submit"], "exact": True}
    ]
    text = CliRunner().invoke(main, ["analyze", _write(tmp_path, LEAKY)])
    assert "unbounded queue: fire [] then repeat [submit]" in text.stdout


def test_state_budget_gives_a_partial_answer_that_says_so() -> None:
    model = shared_file("pnml/Dekker-PT-010/model.pnml")
    result = CliRunner().invoke(
        main, ["analyze", str(model), "--max-states", "100", "--format", "json"]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["complete"] is False and data["stop_reason"] == "max_states"
    assert data["states"] == 100
    assert data["live"] is None and data["reversible"] is None
    assert any("partial answer" in n for n in data["notes"])


def test_mcc_model_numbers(tmp_path: Path) -> None:
    model = shared_file("pnml/Philosophers-PT-000005/model.pnml")
    result = CliRunner().invoke(main, ["analyze", str(model), "--format", "json"])
    data = json.loads(result.stdout)
    assert (data["states"], data["edges"], data["deadlocks"]) == (243, 945, 2)
    assert data["live"] is False and data["safe"] is True
    assert len(data["deadlock_examples"]) == 2
    assert all(len(d["path"]) == 5 for d in data["deadlock_examples"])


def test_bad_input_exits_2_without_traceback(tmp_path: Path) -> None:
    missing = CliRunner().invoke(main, ["analyze", str(tmp_path / "nope.yaml")])
    assert missing.exit_code == 2
    assert "file not found" in missing.stderr and "Traceback" not in missing.output
    broken = _write(tmp_path, "format: 1\nplaces: [{id: a, tokens: -1}]\n", "bad.yaml")
    result = CliRunner().invoke(main, ["analyze", broken])
    assert result.exit_code == 2
    assert "bad.yaml:2:26" in result.stderr and "initial tokens must be 0 or more" in result.stderr
    assert "Traceback" not in result.output


def test_help_has_an_example() -> None:
    result = CliRunner().invoke(main, ["analyze", "--help"])
    assert result.exit_code == 0
    assert "smartloc analyze" in result.stdout and "--format" in result.stdout


INHIBITED = """\
format: 1
name: inhibited
places:
  - {id: ready, tokens: 1}
  - {id: queue}
transitions:
  - {id: submit, in: [ready], out: [ready, queue]}
  - {id: idle_check, read: [ready], inhibit: {queue: 1}}
"""


def test_coverability_budget_then_state_budget(tmp_path: Path) -> None:
    # "queue" is tested by an inhibitor arc, so Karp-Miller may not accelerate it and never
    # ends; its budget stops it, then the state budget stops the growing exploration.
    result = CliRunner().invoke(
        main,
        [
            "analyze",
            _write(tmp_path, INHIBITED),
            "--max-coverability-nodes",
            "50",
            "--max-states",
            "100",
            "--format",
            "json",
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["complete"] is False and data["stop_reason"] == "max_states"
    assert data["states"] == 100 and data["max_tokens_place"] >= 99
    assert any("Karp-Miller stopped (max_nodes)" in n for n in data["notes"])


def test_incidence_matrix(tmp_path: Path) -> None:
    net = _write(tmp_path, MUTEX)
    result = CliRunner().invoke(main, ["analyze", net, "--incidence", "--format", "json"])
    inc = json.loads(result.stdout)["incidence"]
    assert inc["transitions"] == ["enter_a", "leave_a", "enter_b", "leave_b"]
    lock = inc["places"].index("lock")
    assert inc["matrix"][lock] == [-1, 1, -1, 1]
    text = CliRunner().invoke(main, ["analyze", net, "--incidence", "-q"]).stdout
    assert "incidence matrix C = post - pre" in text
