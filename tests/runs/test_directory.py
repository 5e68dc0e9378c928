"""The run directory: files, trajectories, summary and a self-contained report."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

import numpy as np
import pytest

from smartloc.io.tum import read_tum
from smartloc.maps.grid import OccupancyGrid
from smartloc.runs import OutputDirError, ParticleSnapshot, RunDirectory, summarize_cycles
from smartloc.runtime.record import RunHeader


def _cycles() -> list[dict]:
    out = []
    for i in range(12):
        source = "none" if i < 3 else ("odometry" if i in (7, 8) else "localizer")
        truth = [1.0 + 0.2 * i, 1.0, 0.1 * i]
        pose = None if source == "none" else [truth[0] + 0.03, truth[1] - 0.02, truth[2]]
        marking = {"P1": 1, "P7": 1} if source == "localizer" else {"P2": 1, "P5": 1}
        out.append(
            {
                "cycle": i,
                "time": 100.0 + i,
                "pose": pose,
                "pose_source": source,
                "inputs": {"truth": truth},
                "events": ["LocSucc"] if source == "localizer" else ["NotLocSucc"],
                "fired": [["LocSucc", ["t1"]]] if i == 3 else [],
                "marking": marking,
            }
        )
    return out


def _grid() -> OccupancyGrid:
    occ = np.zeros((80, 100), dtype=bool)
    occ[0, :] = occ[-1, :] = occ[:, 0] = occ[:, -1] = True
    return OccupancyGrid.from_masks(occ, 0.05)


def test_run_directory_writes_every_file(tmp_path: Path) -> None:
    cycles = _cycles()
    run = RunDirectory(tmp_path / "run")
    run.writer.header(
        RunHeader(net="n.yaml", net_sha256="0", config=None, seed=0, start_marking={"P2": 1})
    )
    summary = summarize_cycles(cycles)
    snap = ParticleSnapshot(
        cycle=3,
        label="first absolute pose",
        samples=np.array([[1.5, 1.0, 0.0], [1.6, 1.1, 0.1]]),
        pose=(1.6, 1.0, 0.3),
        truth=(1.6, 1.0, 0.3),
    )
    files = run.finish(
        cycles, summary, grid=_grid(), snapshots=[snap], places=["P1", "P2", "P5", "P7"]
    )
    assert set(files) == {"cycles", "estimate", "truth", "summary", "report"}
    est = read_tum(files["estimate"])
    assert len(est) == 9  # cycles without a published pose are left out
    assert est.poses[0, 0] == pytest.approx(1.0 + 0.2 * 3 + 0.03)
    assert len(read_tum(files["truth"])) == 12
    saved = json.loads(Path(files["summary"]).read_text())
    assert saved["wrong_absolute_poses"] == 0
    assert saved["converged_after_scans"] == 4
    page = Path(files["report"]).read_text()
    images = re.findall(r"src='data:image/png;base64,([A-Za-z0-9+/=]+)'", page)
    assert len(images) == 5  # trajectories, snapshots, error, Gantt, events
    for data in images:
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"
    assert "http" not in page  # self-contained: no external resource


def test_an_existing_run_is_not_overwritten_without_force(tmp_path: Path) -> None:
    target = tmp_path / "run"
    RunDirectory(target).finish(_cycles(), summarize_cycles(_cycles()))
    before = (target / "summary.json").read_text()
    with pytest.raises(OutputDirError, match="--force"):
        RunDirectory(target)
    assert (target / "summary.json").read_text() == before
    RunDirectory(target, overwrite=True).finish(_cycles()[:2], summarize_cycles(_cycles()[:2]))
    assert json.loads((target / "summary.json").read_text())["cycles"] == 2


def test_a_file_in_the_way_is_a_user_error(tmp_path: Path) -> None:
    (tmp_path / "f").write_text("x")
    with pytest.raises(OutputDirError, match="not a directory"):
        RunDirectory(tmp_path / "f")
