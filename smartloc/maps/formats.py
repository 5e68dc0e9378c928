"""Read any supported map file, choosing the reader from the file name.

* ``.yaml`` / ``.yml`` - a ROS map_server map (:mod:`smartloc.maps.ros_map`);
* ``.dat`` / ``.dat.gz`` - a BeeSoft / CMU Wean Hall map (:mod:`smartloc.maps.wean`);
* anything else - a plain image (:mod:`smartloc.maps.image_map`), which needs a resolution.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from smartloc.errors import MapFileError
from smartloc.maps.grid import OccupancyGrid
from smartloc.se2 import Pose2D

__all__ = ["MapFormat", "load_map", "map_format"]

MapFormat = Literal["ros", "wean", "image"]


def map_format(path: str | Path) -> MapFormat:
    """The format a map file name implies."""
    name = Path(path).name.lower()
    if name.endswith((".yaml", ".yml")):
        return "ros"
    if name.endswith((".dat", ".dat.gz")):
        return "wean"
    return "image"


def load_map(
    path: str | Path,
    *,
    resolution: float | None = None,
    origin: Pose2D | tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> OccupancyGrid:
    """Read a map in any supported format.

    Args:
        path: The map file.
        resolution: Metres per pixel of a plain image (required for images, ignored for the
            other formats, which say it themselves).
        origin: World pose of a plain image's lower-left corner.

    Raises:
        MapFileError: The file is missing, a folder or invalid, or an image was given without
            a resolution.
    """
    p = Path(path)
    if p.is_dir():
        raise MapFileError.single(
            "is a folder, not a map file",
            file=str(path),
            hint="give the map's .yaml, .dat or image",
        )
    if not p.exists():
        raise MapFileError.single("map file not found", file=str(path), hint="check the path")
    kind = map_format(path)
    if kind == "ros":
        from smartloc.maps.ros_map import read_ros_map

        return read_ros_map(path)
    if kind == "wean":
        from smartloc.maps.wean import read_wean_map

        return read_wean_map(path)
    if resolution is None:
        raise MapFileError.single(
            "a plain image map has no resolution",
            file=str(path),
            hint="give one (e.g. --resolution 0.05 for 5 cm pixels)",
        )
    from smartloc.maps.image_map import read_image_map

    return read_image_map(path, resolution, Pose2D(*origin))
