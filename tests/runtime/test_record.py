"""The run record: header and cycle lines, located read errors, flushed writes."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from smartloc.errors import InputFileError
from smartloc.runtime import RunWriter, read_run
from smartloc.runtime.record import file_sha256
from tests.runtime.conftest import shipped_net_path


def test_record_has_a_header_and_one_line_per_cycle(paper_run: Path) -> None:
    lines = [json.loads(x) for x in paper_run.read_text().splitlines()]
    assert lines[0]["kind"] == "header"
    assert lines[0]["net_sha256"] == file_sha256(shipped_net_path())
    assert lines[0]["start_marking"] == {"P2": 1, "P3": 1, "P5": 1, "P10": 1, "P11": 1}
    cycles = lines[1:]
    assert [c["cycle"] for c in cycles] == list(range(8))
    keys = {"time", "inputs", "figures", "events", "fired", "marking", "pose", "pose_source"}
    assert keys <= set(cycles[0])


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
