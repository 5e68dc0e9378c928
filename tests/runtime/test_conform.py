"""Token-replay conformance of run records, and the record format."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from smartloc.errors import InputFileError
from smartloc.net.io import load_net
from smartloc.registry import build_registry
from smartloc.resources import find_bundled_net
from smartloc.runtime import Runtime, RunWriter, conform_run, load_config, open_source, read_run
from smartloc.runtime.record import file_sha256

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def paper_run(tmp_path: Path) -> Path:
    registry = build_registry()
    loaded = load_config(REPO / "configs" / "scripted_paper.yaml", registry)
    runtime = Runtime(loaded, registry)
    out = tmp_path / "run.jsonl"
    with RunWriter(out) as writer:
        runtime.run(open_source(loaded, runtime), writer=writer)
    return out


def _net_path() -> Path:
    path = find_bundled_net("smart_localization")
    assert path is not None
    return path


def test_record_has_a_header_and_one_line_per_cycle(paper_run: Path) -> None:
    lines = [json.loads(x) for x in paper_run.read_text().splitlines()]
    assert lines[0]["kind"] == "header"
    assert lines[0]["net_sha256"] == file_sha256(_net_path())
    assert lines[0]["start_marking"] == {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P11": 1}
    cycles = lines[1:]
    assert [c["cycle"] for c in cycles] == list(range(8))
    keys = {"time", "inputs", "figures", "events", "fired", "marking", "pose", "pose_source"}
    assert keys <= set(cycles[0])


def test_a_recorded_run_conforms_to_its_net(paper_run: Path) -> None:
    net = load_net(_net_path())
    report = conform_run(read_run(paper_run), net, net_sha256=file_sha256(_net_path()))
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
    report = conform_run(read_run(paper_run), load_net(_net_path()))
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
    text = _net_path().read_text().replace("event: LocSucc\n", "event: LocalizationOk\n", 1)
    other.write_text(text)
    report = conform_run(read_run(paper_run), load_net(other))
    assert not report.ok
    assert report.first is not None and report.first.cycle == 2


@pytest.mark.parametrize(
    ("content", "needle"),
    [
        ("{bad\n", "not valid JSON"),
        ('{"kind": "cycle", "cycle": 0, "events": []}\n', "has no 'marking'"),
        ('{"cycle": 0, "events": "LocSucc", "marking": {}}\n', "events must be a list"),
        ('{"cycle": 0, "events": [], "marking": {"P1": -1}}\n', "token counts"),
    ],
)
def test_bad_records_are_located(tmp_path: Path, content: str, needle: str) -> None:
    path = tmp_path / "run.jsonl"
    path.write_text(content)
    with pytest.raises(InputFileError) as err:
        read_run(path)
    assert needle in str(err.value)
    assert f"{path}:1" in str(err.value)


def test_recorded_unknown_place_is_a_deviation(tmp_path: Path) -> None:
    path = tmp_path / "run.jsonl"
    path.write_text('{"cycle": 0, "events": ["LocSucc"], "marking": {"P99": 1}}\n')
    report = conform_run(read_run(path), load_net(_net_path()))
    assert report.first is not None
    assert report.first.recorded is None
    assert "P99" in report.first.reason


def test_writer_keeps_finished_cycles_when_a_run_stops(tmp_path: Path) -> None:
    from smartloc.runtime.record import CycleRecord

    path = tmp_path / "run.jsonl"
    writer = RunWriter(path)
    record: Any = CycleRecord(
        cycle=0,
        time=0.0,
        inputs={},
        updated=False,
        update_next=True,
        figures={},
        events=(),
        fired=(),
        marking={"P1": 1},
        pose=None,
        pose_source="none",
    )
    writer.cycle(record)
    # not closed: the line is already on disk
    assert json.loads(path.read_text())["marking"] == {"P1": 1}
    writer.close()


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
    report = conform_run(read_run(path), load_net(_net_path()))
    assert [d.cycle for d in report.deviations] == [0, 1]
    assert "does not terminate (t11 -> t12" in report.deviations[1].reason
