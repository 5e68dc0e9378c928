from __future__ import annotations

import gzip
from pathlib import Path

import numpy as np
import pytest

from smartloc.errors import MapFileError
from smartloc.maps.wean import read_wean_map
from tests.conftest import shared_file

HEADER = """robot_specifications->global_mapsize_x  300
robot_specifications->global_mapsize_y  200
robot_specifications->resolution 10
robot_specifications->autoshifted_x 0
robot_specifications->autoshifted_y 0

global_map[0]: 2 3
"""


def _write(tmp_path: Path, body: str, header: str = HEADER, gz: bool = False) -> Path:
    path = tmp_path / ("m.dat.gz" if gz else "m.dat")
    data = (header + body).encode()
    path.write_bytes(gzip.compress(data) if gz else data)
    return path


def test_small_map_axes_and_values(tmp_path: Path) -> None:
    # Three lines (x = 0, 1, 2) of two cells (y = 0, 1); values are P(free).
    body = "1.0 -1\n0.0 0.9\n0.5 1.000\n"
    for gz in (False, True):
        g = read_wean_map(_write(tmp_path, body, gz=gz))
        assert g.shape == (2, 3) and g.resolution == pytest.approx(0.1)
        # values[y, x] = 100 * (1 - file[x][y])
        np.testing.assert_array_equal(g.values, [[0, 100, 50], [-1, 10, 0]])
        assert g.occupied[0, 1] and g.free[0, 0] and g.unknown[1, 0]


@pytest.mark.parametrize(
    ("body", "line", "column", "message"),
    [
        ("1 1\n1 x\n1 1\n", 9, 3, "not a number"),
        ("1 1\n1\n1 1\n", 9, 1, "expected 2 cells"),
        ("1 1\n1 1\n", 9, 1, "expected 3 lines"),
        ("1 1\n1 1\n1 1.5\n", 10, None, "must be -1"),
    ],
)
def test_bad_cells_are_located(
    tmp_path: Path, body: str, line: int, column: int | None, message: str
) -> None:
    with pytest.raises(MapFileError, match=message) as info:
        read_wean_map(_write(tmp_path, body))
    d = info.value.diagnostics[0]
    assert d.line == line and d.column == column and d.file and d.file.endswith("m.dat")


def test_bad_header_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(MapFileError, match="global_map"):
        read_wean_map(_write(tmp_path, "", header="robot_specifications->resolution 10\n"))
    with pytest.raises(MapFileError, match="unexpected header line"):
        read_wean_map(_write(tmp_path, "", header="hello\n"))
    with pytest.raises(MapFileError, match="not found"):
        read_wean_map(tmp_path / "absent.dat")


def test_real_wean_map() -> None:
    g = read_wean_map(shared_file("laser/cmu-wean/wean.dat.gz"))
    assert g.shape == (800, 800) and g.resolution == pytest.approx(0.1)
    c = g.counts()
    # Independent facts of the file: 800 x 800 cells, 173,857 known (not -1) of which 41,473
    # read >= 0.95 (free corridors) and 16,230 read < 0.05 (walls).
    assert c["free"] + c["occupied"] + c["unknown"] == 640_000
    assert int((g.values >= 0).sum()) == 173_857
    assert int(((g.values >= 0) & (g.values <= 5)).sum()) >= 41_000
    # The building lies inside the grid: no free cell on its border.
    assert not g.free[0, :].any() and not g.free[:, 0].any()
