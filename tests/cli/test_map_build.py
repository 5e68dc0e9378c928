from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from smartloc.cli import main
from smartloc.io import read_tum
from smartloc.io.tum import write_tum
from smartloc.maps.ros_map import read_ros_map
from tests.conftest import shared_file


def _run(*args: str) -> tuple[int, str]:
    res = CliRunner().invoke(main, list(args))
    return res.exit_code, res.output


def test_build_writes_every_output_and_refuses_to_overwrite(tmp_path: Path) -> None:
    log = str(shared_file("laser/intel-910-raw.clf.gz"))
    out = tmp_path / "map"
    code, text = _run(
        "map", "build", log, "--max-scans", "30", "--out", str(out), "--format", "json"
    )
    assert code == 0, text
    summary = json.loads(text)
    assert summary["scans"] == 30 and summary["registered"] is True
    assert summary["accepted"] + summary["discarded"] == 30
    for name in ("map.yaml", "map.pgm", "map.png", "trajectory.tum", "summary.json"):
        assert (out / name).is_file(), name
    lines = (out / "registration.jsonl").read_text().splitlines()
    assert len(lines) == 30 and json.loads(lines[1])["events"][1] in (
        "Registered",
        "RegistrationFailed",
    )
    assert read_ros_map(out / "map.yaml").counts()["occupied"] > 100
    code, text = _run("map", "build", log, "--max-scans", "5", "--out", str(out))
    assert code == 2 and "--force" in text and "Traceback" not in text


def test_build_at_known_poses_places_every_scan_there(tmp_path: Path) -> None:
    log = str(shared_file("laser/intel-910-raw.clf.gz"))
    poses = shared_file("laser/intel-910-gmapping.tum.gz")
    out = tmp_path / "gm"
    code, text = _run(
        "map",
        "build",
        log,
        "--poses",
        str(poses),
        "--max-scans",
        "40",
        "--out",
        str(out),
        "--format",
        "json",
    )
    assert code == 0, text
    summary = json.loads(text)
    assert summary["registered"] is False and summary["discarded"] == 0
    placed = read_tum(out / "trajectory.tum")
    reference = read_tum(poses)
    assert np.allclose(placed.poses, reference.poses[:40], atol=1e-6)


def test_poses_of_another_run_are_a_clear_error(tmp_path: Path) -> None:
    log = str(shared_file("laser/intel-910-raw.clf.gz"))
    other = tmp_path / "other.tum"
    write_tum(other, [1.0, 2.0], [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    code, text = _run("map", "build", log, "--poses", str(other), "--out", str(tmp_path / "m"))
    assert code == 2
    assert "have no pose within 1 ms" in text and "Traceback" not in text
