"""Token-replay conformance of run records, and the record format."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from smartloc.net.io import load_net
from smartloc.runtime import conform_run, read_run
from smartloc.runtime.record import file_sha256
from tests.runtime.conftest import shipped_net_path

REPO = Path(__file__).resolve().parents[2]


def test_a_recorded_run_conforms_to_its_net(paper_run: Path) -> None:
    net = load_net(shipped_net_path())
    report = conform_run(read_run(paper_run), net, net_sha256=file_sha256(shipped_net_path()))
    assert report.ok
    assert report.cycles == 8
    assert report.fitness == 1.0
    assert report.net_hash_matches is True


def _tamper(path: Path, cycle: int, marking: dict[str, int]) -> None:
    lines = path.read_text().splitlines()
    data = json.loads(lines[cycle + 1])
    data["marking"] = marking
    lines[cycle + 1] = json.dumps(data)
    path.write_text("\n".join(lines) + "\n")


def test_first_deviation_is_the_first_wrong_marking(paper_run: Path) -> None:
    # Cycle 3 claims the robot went back to random motion although LocSucc was raised.
    _tamper(paper_run, 3, {"P1": 1, "P3": 1, "P7": 1, "P10": 1, "P11": 1})
    _tamper(paper_run, 5, {"P2": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1})
    report = conform_run(read_run(paper_run), load_net(shipped_net_path()))
    assert not report.ok
    first = report.first
    assert first is not None
    assert first.cycle == 3 and first.line == 5
    assert first.events == ("LocSucc",)
    assert first.expected == {"P1": 1, "P4": 1, "P7": 1, "P10": 1, "P11": 1}
    assert "P3, P4 differ" in first.reason
    assert len(report.deviations) == 2  # replay resumes from the recorded marking
    assert report.fitness == pytest.approx(6 / 8)


def test_a_run_of_another_net_fails_conformance(tmp_path: Path, paper_run: Path) -> None:
    other = tmp_path / "other.yaml"
    # t1 now waits for another event, so LocSucc no longer moves the robot to P1.
    text = shipped_net_path().read_text().replace("event: LocSucc\n", "event: LocalizationOk\n", 1)
    other.write_text(text)
    report = conform_run(read_run(paper_run), load_net(other))
    assert not report.ok
    assert report.first is not None and report.first.cycle == 2


def test_recorded_unknown_place_is_a_deviation(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    path.write_text('{"cycle": 0, "events": ["LocSucc"], "marking": {"P99": 1}}\n')
    report = conform_run(read_run(path), load_net(shipped_net_path()))
    assert report.first is not None
    assert report.first.recorded is None
    assert "P99" in report.first.reason


def test_replay_from_a_livelocking_recorded_marking_is_a_deviation(tmp_path: Path) -> None:
    # Cycle 0 records both P9 and P10 (impossible in the net): resuming there, t11 and t12
    # would fire forever; the replay reports it instead of hanging or crashing.
    path = tmp_path / "run.jsonl"
    bad = {"P2": 1, "P3": 1, "P5": 1, "P9": 1, "P10": 1, "P11": 1}
    path.write_text(
        json.dumps({"cycle": 0, "events": [], "marking": bad})
        + "\n"
        + json.dumps({"cycle": 1, "events": ["NotLocSucc"], "marking": bad})
        + "\n"
    )
    report = conform_run(read_run(path), load_net(shipped_net_path()))
    assert [d.cycle for d in report.deviations] == [0, 1]
    assert "does not terminate (t11 -> t12" in report.deviations[1].reason
