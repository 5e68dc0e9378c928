from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from smartloc.cli import main
from smartloc.io.carmen import read_carmen
from smartloc.io.tum import read_tum


def run(args: list[str]) -> tuple[int, str]:
    r = CliRunner().invoke(main, ["sim", *args])
    return r.exit_code, r.output


def test_sim_writes_carmen_log_and_tum_truth(tmp_path: Path) -> None:
    out = tmp_path / "run"
    code, text = run(
        ["exhibition_hall", "--steps", "120", "--seed", "4", "--people", "6",
         "--out", str(out), "--format", "json"]
    )  # fmt: skip
    assert code == 0, text
    summary = json.loads(text)
    assert summary["frames"] == 120 and summary["people"] == 6
    log = read_carmen(out / "sim.log", strict=True)
    assert len(log.scans) == summary["scans"] and len(log.truth) == 120
    assert len(log.odometry) == 120
    assert log.scans[0].n_beams == 181
    assert log.scans[0].max_range == 81.83
    assert "FLASER 181" in (out / "sim.log").read_text(encoding="utf-8")
    traj = read_tum(out / "truth.tum")
    assert len(traj) == 120
    assert traj.poses[0][:2].tolist() == [3.9, 14.5]


def test_same_seed_same_bytes_other_seed_other_bytes(tmp_path: Path) -> None:
    for name, seed in (("a", 11), ("b", 11), ("c", 12)):
        code, text = run(
            ["office_floor", "--steps", "80", "--seed", str(seed), "--out", str(tmp_path / name)]
        )
        assert code == 0, text
    for f in ("sim.log", "truth.tum", "odometry.tum", "frames.jsonl", "map.pgm", "summary.json"):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f
    assert (tmp_path / "a" / "sim.log").read_bytes() != (tmp_path / "c" / "sim.log").read_bytes()


def test_laser_rate_and_options_file(tmp_path: Path) -> None:
    opts = tmp_path / "sim.yaml"
    opts.write_text("laser: {beams: 91, fov_deg: 270, max_range_m: 20}\nsonar: {enabled: false}\n")
    code, text = run(
        ["corridor", "--steps", "20", "--laser-rate", "5", "--options", str(opts),
         "--out", str(tmp_path / "o"), "--format", "json"]
    )  # fmt: skip
    assert code == 0, text
    summary = json.loads(text)
    assert summary["scans"] == 20 and summary["sonar_readings"] == 0
    assert summary["duration_s"] == 19 / 5
    assert "ROBOTLASER1" in (tmp_path / "o" / "sim.log").read_text(encoding="utf-8")


def test_bad_options_file_is_located(tmp_path: Path) -> None:
    opts = tmp_path / "sim.yaml"
    opts.write_text("laser:\n  beems: 90\n")
    code, text = run(["corridor", "--options", str(opts), "--out", str(tmp_path / "o")])
    assert code == 2
    assert f"{opts}:2:" in text and "beams" in text


def test_too_many_people_is_a_user_error(tmp_path: Path) -> None:
    code, text = run(["corridor", "--people", "50", "--out", str(tmp_path / "o")])
    assert code == 2
    assert "at most 10" in text


def test_scenario_options_add_and_replace_events(tmp_path: Path) -> None:
    code, text = run(
        ["exhibition_hall", "--steps", "120", "--no-world-events", "--crowd", "1:2:3:1.0",
         "--kidnap", "2:5,25,90", "--out", str(tmp_path / "o"), "--format", "json"]
    )  # fmt: skip
    assert code == 0, text
    assert json.loads(text)["kidnaps"] == 1
    traj = read_tum(tmp_path / "o" / "truth.tum")
    k = int((traj.timestamps >= 2.0 - 1e-9).argmax())
    assert traj.poses[k][:2].tolist() == [5.0, 25.0]  # carried there at t = 2 s
    assert abs(traj.poses[k - 1][1] - 25.0) > 5.0  # from somewhere else


def test_bad_scenario_options_exit_2(tmp_path: Path) -> None:
    for args in (["--crowd", "1:x"], ["--kidnap", "1:5,9"], ["--kidnap", "1:5,9,0"],
                 ["--crowd", "1:2:0"]):  # fmt: skip
        code, text = run(["corridor", *args, "--out", str(tmp_path / "o")])
        assert code == 2, (args, text)
        assert "Traceback" not in text


def test_an_earlier_run_is_never_overwritten_silently(tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert run(["corridor", "--steps", "5", "--out", str(out)])[0] == 0
    before = (out / "sim.log").read_bytes()
    code, text = run(["corridor", "--steps", "7", "--seed", "1", "--out", str(out)])
    assert code == 2 and "--overwrite" in text
    assert (out / "sim.log").read_bytes() == before
    code, _ = run(["corridor", "--steps", "7", "--seed", "1", "--out", str(out), "--overwrite"])
    assert code == 0 and (out / "sim.log").read_bytes() != before
    (tmp_path / "file").write_text("x")
    assert run(["corridor", "--out", str(tmp_path / "file")])[0] == 2
