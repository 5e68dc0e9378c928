from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner
from PIL import Image

from smartloc.cli import main
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.ros_map import write_ros_map


def _run(*args: str) -> tuple[int, str]:
    res = CliRunner().invoke(main, list(args))
    return res.exit_code, res.output


def _write(tmp_path: Path) -> tuple[Path, Path]:
    occ = np.zeros((120, 160), dtype=bool)
    occ[5, 5:155] = occ[115, 5:155] = True
    occ[5:116, 5] = occ[5:116, 154] = True
    occ[5:70, 60] = True
    occ[50, 60:120] = True
    given = tmp_path / "given.yaml"
    write_ros_map(OccupancyGrid.from_masks(occ, 0.1), given)
    # the same walls plus a short one the given map lacks, in another frame
    extra = occ.copy()
    extra[90, 100:120] = True
    built = tmp_path / "built.yaml"
    write_ros_map(OccupancyGrid.from_masks(extra, 0.1, (-3.0, 2.0, 0.0)), built)
    return built, given


def test_overlay_json_image_and_exit_status(tmp_path: Path) -> None:
    built, given = _write(tmp_path)
    png = tmp_path / "overlay.png"
    code, out = _run(
        "map", "overlay", str(built), str(given), "--image", str(png), "--format", "json"
    )
    assert code == 0, out
    data = json.loads(out)
    assert 0.95 < data["fraction_within"] < 0.99
    assert abs(data["transform"]["x"] - 3.0) < 0.1 and abs(data["transform"]["y"] + 2.0) < 0.1
    assert Image.open(png).size == (160, 120)
    code, out = _run("map", "overlay", str(built), str(given), "--min-fraction", "0.9")
    assert code == 0 and "occupied cells within 10 cm of a wall" in out
    code, out = _run("map", "overlay", str(built), str(given), "--min-fraction", "0.99")
    assert code == 1


def test_an_empty_built_map_is_a_clear_error(tmp_path: Path) -> None:
    _, given = _write(tmp_path)
    empty = tmp_path / "empty.yaml"
    write_ros_map(OccupancyGrid.from_masks(np.zeros((10, 10), dtype=bool), 0.1), empty)
    code, out = _run("map", "overlay", str(empty), str(given))
    assert code == 2 and "occupied cells" in out and "Traceback" not in out
