"""load_map: a missing path or a folder is named as such, before any format question."""

from pathlib import Path

import pytest

from smartloc.errors import MapFileError
from smartloc.maps.formats import load_map


@pytest.mark.parametrize("name", ["missing.png", "missing.yaml", "missing.dat"])
def test_a_missing_map_is_reported_as_missing(tmp_path: Path, name: str) -> None:
    with pytest.raises(MapFileError, match="map file not found") as err:
        load_map(tmp_path / name)
    assert str(tmp_path / name) in str(err.value)
    assert "resolution" not in str(err.value)


def test_a_folder_is_not_a_map(tmp_path: Path) -> None:
    with pytest.raises(MapFileError, match="is a folder"):
        load_map(tmp_path, resolution=0.05)


def test_an_image_still_needs_a_resolution(tmp_path: Path) -> None:
    image = tmp_path / "m.png"
    image.write_bytes(b"\x89PNG\r\n\x1a\n")
    with pytest.raises(MapFileError, match="no resolution"):
        load_map(image)
