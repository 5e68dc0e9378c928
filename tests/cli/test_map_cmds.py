from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner
from PIL import Image

from smartloc.cli import main
from smartloc.maps.ros_map import read_ros_map
from smartloc.maps.wean import read_wean_map
from tests.conftest import shared_file


def _run(*args: str) -> tuple[int, str]:
    res = CliRunner().invoke(main, list(args))
    return res.exit_code, res.output


def test_map_info_text_and_json() -> None:
    png = str(shared_file("maps/basement_hallways_10cm.png"))
    code, out = _run("map", "info", png, "--resolution", "0.1", "--format", "json")
    assert code == 0, out
    data = json.loads(out)
    assert data["format"] == "image" and data["width_cells"] == 600
    assert data["resolution_m"] == 0.1
    code, out = _run("map", "info", png, "--resolution", "0.1")
    assert code == 0 and "600 x 600" in out and "free cells" in out
    code, out = _run("map", "info", png)
    assert code == 2 and "resolution" in out and "Traceback" not in out


def test_map_convert_wean_to_ros_and_back(tmp_path: Path) -> None:
    wean = shared_file("laser/cmu-wean/wean.dat.gz")
    out = tmp_path / "wean.yaml"
    code, text = _run("map", "convert", str(wean), str(out), "--format", "json")
    assert code == 0, text
    assert json.loads(text)["image"].endswith("wean.pgm")
    back = read_ros_map(out)
    original = read_wean_map(wean)
    np.testing.assert_array_equal(back.free, original.free)
    np.testing.assert_array_equal(back.occupied, original.occupied)
    code, text = _run("map", "convert", str(wean), str(out))
    assert code == 2 and "--force" in text
    code, text = _run("map", "convert", str(wean), str(out), "--force", "--mode", "scale")
    assert code == 0 and "wrote" in text
    code, text = _run("map", "convert", str(wean), str(tmp_path / "x.png"))
    assert code == 2 and ".yaml" in text


def test_bad_map_yaml_is_reported_with_its_line(tmp_path: Path) -> None:
    Image.fromarray(np.zeros((2, 2), dtype=np.uint8), mode="L").save(tmp_path / "m.pgm")
    bad = tmp_path / "m.yaml"
    bad.write_text("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fuzzy\n")
    code, out = _run("map", "info", str(bad))
    assert code == 2 and "m.yaml:4" in out and "mode" in out and "Traceback" not in out


def test_map_from_log_builds_the_intel_map(tmp_path: Path) -> None:
    log = shared_file("laser/intel-910-raw.clf.gz")
    tum = shared_file("laser/intel-910-gmapping.tum.gz")
    out = tmp_path / "intel"
    pic = tmp_path / "intel.png"
    code, text = _run(
        "map",
        "from-log",
        str(log),
        "--poses",
        str(tum),
        "--out",
        str(out),
        "--image",
        str(pic),
        "--format",
        "json",
    )
    assert code == 0, text
    report = json.loads(text)
    assert report["scans_used"] == 910 and report["scans_without_pose"] == 0
    assert report["endpoint_agreement_known_poses"] > 0.9
    drift = report["odometry_replay"]
    assert drift["endpoint_agreement_first_10_scans"] > 0.4
    assert drift["endpoint_agreement_last_100_scans"] < 0.1
    assert drift["position_error_max_m"] > 20
    grid = read_ros_map(out / "map.yaml")
    assert grid.occupied.sum() > 5000 and grid.free.sum() > 100_000
    assert Image.open(pic).mode == "RGB"
    code, text = _run("map", "from-log", str(log), "--poses", str(tum), "--out", str(out))
    assert code == 2 and "--force" in text


def test_map_from_log_with_unrelated_poses(tmp_path: Path) -> None:
    log = shared_file("laser/intel-910-raw.clf.gz")
    tum = tmp_path / "other.tum"
    tum.write_text("1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n")
    code, text = _run("map", "from-log", str(log), "--poses", str(tum), "--out", str(tmp_path))
    assert code == 2 and "no scan" in text
