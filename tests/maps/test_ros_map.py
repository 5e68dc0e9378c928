from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from smartloc.errors import MapFileError, OutputFileError
from smartloc.maps.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from smartloc.maps.image_map import image_to_grid, read_image_map
from smartloc.maps.ros_map import read_ros_map, write_ros_map
from tests.conftest import shared_file


def _image(tmp_path: Path, pixels: list[list[int]], name: str = "m.pgm") -> Path:
    path = tmp_path / name
    Image.fromarray(np.array(pixels, dtype=np.uint8), mode="L").save(path)
    return path


def _yaml(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "m.yaml"
    path.write_text(text)
    return path


GOOD = "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"


def test_map_server_trinary_interpretation(tmp_path: Path) -> None:
    # Image row 0 is the top of the map; map_saver's levels: 0 occupied, 254 free, 205 unknown.
    _image(tmp_path, [[0, 254, 205], [255, 100, 30]])
    g = read_ros_map(_yaml(tmp_path, GOOD + "occupied_thresh: 0.65\nfree_thresh: 0.196\n"))
    assert g.resolution == 0.5 and tuple(g.origin) == (-1.0, 2.0, 0.0)
    # p = (255 - v) / 255: 0 -> 1.0, 254 -> 0.004, 205 -> 0.196 (not below free_thresh),
    # 255 -> 0, 100 -> 0.61 (unknown), 30 -> 0.88.
    np.testing.assert_array_equal(g.values, [[FREE, UNKNOWN, OCCUPIED], [OCCUPIED, FREE, UNKNOWN]])
    assert g.world_to_cell([-0.75, 2.25]).tolist() == [0, 0]  # bottom-left pixel (255)


def test_negate_scale_and_raw_modes(tmp_path: Path) -> None:
    _image(tmp_path, [[0, 255, 128]])
    neg = read_ros_map(_yaml(tmp_path, GOOD.replace("negate: 0", "negate: 1")))
    np.testing.assert_array_equal(neg.values, [[FREE, OCCUPIED, UNKNOWN]])
    scale = read_ros_map(_yaml(tmp_path, GOOD + "mode: scale\n"))
    assert scale.values.tolist() == [[OCCUPIED, FREE, 50]]
    _image(tmp_path, [[0, 42, 100, 200]])
    raw = read_ros_map(_yaml(tmp_path, GOOD + "mode: raw\n"))
    assert raw.values.tolist() == [[0, 42, 100, UNKNOWN]]


def test_rgba_transparent_pixels_are_unknown() -> None:
    px = np.array([[0.0, np.nan, 255.0]])
    g = image_to_grid(px, 0.1)
    assert g.values.tolist() == [[OCCUPIED, UNKNOWN, FREE]]


def test_write_read_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(4)
    values = rng.choice([FREE, OCCUPIED, UNKNOWN], size=(7, 9)).astype(np.int8)
    grid = OccupancyGrid(values=values, resolution=0.05, origin=(1.5, -2.0, 0.3))
    ypath, ipath = write_ros_map(grid, tmp_path / "out.yaml")
    assert ipath.name == "out.pgm" and ipath.read_bytes()[:2] == b"P5"
    back = read_ros_map(ypath)
    np.testing.assert_array_equal(back.values, values)
    assert back.resolution == 0.05 and back.origin == grid.origin
    # Nothing is overwritten unless asked.
    before = ypath.read_text()
    with pytest.raises(OutputFileError, match="exists"):
        write_ros_map(grid, ypath)
    assert ypath.read_text() == before
    write_ros_map(grid, ypath, overwrite=True, image_name="out.png")
    assert (tmp_path / "out.png").is_file()
    with pytest.raises(OutputFileError, match="unknown image type"):
        write_ros_map(grid, tmp_path / "x.yaml", image_name="x.tiffy")


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        (GOOD.replace("m.pgm", "absent.pgm"), 1, "does not exist"),
        (GOOD + "mode: fancy\n", 5, "mode"),
        (GOOD + "free_thresh: 0.9\noccupied_thresh: 0.5\n", 5, "free_thresh"),
        (GOOD + "occupied_thresh: 1.5\n", 5, "occupied_thresh"),
        (GOOD.replace("resolution: 0.5", "resolution: -1"), 2, "resolution"),
        (GOOD.replace("[-1.0, 2.0, 0.0]", "[1, 2]"), 3, "origin"),
        ("image: m.pgm\nresolution: 0.5\n", 1, "origin"),
        (GOOD + "colour: red\n", 5, "colour"),
        ("image: [m.pgm\n", 2, None),
    ],
)
def test_bad_map_yaml_is_located(tmp_path: Path, text: str, line: int, message: str | None) -> None:
    _image(tmp_path, [[0]])
    with pytest.raises(MapFileError, match=message) as info:
        read_ros_map(_yaml(tmp_path, text))
    diags = info.value.diagnostics
    assert diags[0].file and diags[0].file.endswith("m.yaml")
    assert diags[0].line == line, diags[0].format()


def test_undecodable_image_is_located_at_the_image_key(tmp_path: Path) -> None:
    (tmp_path / "m.pgm").write_text("not an image")
    with pytest.raises(MapFileError, match="cannot be read") as info:
        read_ros_map(_yaml(tmp_path, GOOD))
    assert info.value.diagnostics[0].line == 1


def test_real_png_maps() -> None:
    g = read_image_map(shared_file("maps/basement_hallways_5cm.png"), 0.05)
    assert g.shape == (1200, 1200)
    # The PNG's grey levels: 0 (walls), 205 (unknown), 254 and 255 (free).
    img = np.asarray(Image.open(shared_file("maps/basement_hallways_5cm.png")))
    assert g.occupied.sum() == (img == 0).sum()
    assert g.free.sum() == (img >= 254).sum()
    assert g.unknown.sum() == (img == 205).sum()
    rgb = read_image_map(shared_file("maps/basement_fixed.png"), 0.05)
    assert rgb.shape == (1300, 1300) and rgb.occupied.any() and rgb.free.any()
    rgba = read_image_map(shared_file("maps/synthetic3.png"), 0.05)
    assert rgba.free.mean() > 0.9
