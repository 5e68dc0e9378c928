"""ROS map_server maps: a YAML file naming an image, its resolution, origin and thresholds.

The YAML keys (http://wiki.ros.org/map_server, nav2 ``map_io``)::

    image: hallway.pgm          # relative to the YAML file
    resolution: 0.05            # metres per pixel
    origin: [-10.0, -5.0, 0.0]  # pose of the lower-left pixel: x, y (metres), yaw (radians)
    negate: 0                   # 1: white is occupied
    occupied_thresh: 0.65       # p above this: occupied
    free_thresh: 0.196          # p below this: free
    mode: trinary               # trinary | scale | raw

Pixels become cells as :func:`smartloc.maps.image_map.image_to_grid` describes. One deliberate
difference: in ``scale`` mode in-between cells keep ``100 * p`` (their occupancy probability)
where map_server rescales them between the thresholds, so a grid's values always mean
P(occupied) in percent. Yaw is applied (map_server and AMCL ignore it).

Reading errors are :class:`~smartloc.errors.MapFileError` located at the YAML line and column
(missing image, thresholds out of order, unknown mode, bad YAML). Writing never overwrites an
existing file unless asked and writes through a temporary file, so a failed write loses nothing.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, field_validator

from smartloc.errors import Diagnostic, MapFileError, OutputFileError
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.image_map import grid_to_image, image_to_grid, read_image
from smartloc.se2 import Pose2D
from smartloc.yamlfile import load_yaml, validate_located

__all__ = ["RosMapYaml", "read_ros_map", "write_ros_map"]


class RosMapYaml(BaseModel):
    """The keys of a ROS map_server YAML file."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    image: str = Field(min_length=1, description="Image file, relative to the YAML file.")
    resolution: float = Field(gt=0, description="Metres per pixel.")
    origin: tuple[float, float, float] = Field(
        description="Pose of the lower-left pixel: x, y in metres, yaw in radians."
    )
    negate: Literal[0, 1] | bool = Field(0, description="1 (or true): white means occupied.")
    occupied_thresh: float = Field(
        0.65, ge=0, le=1, description="Occupancy probability above which a pixel is occupied."
    )
    free_thresh: float = Field(
        0.196, ge=0, le=1, description="Occupancy probability below which a pixel is free."
    )
    mode: Literal["trinary", "scale", "raw"] = Field(
        "trinary", description="How pixels become cell values."
    )

    @field_validator("origin")
    @classmethod
    def _finite_origin(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        if not all(math.isfinite(c) for c in v):
            raise ValueError("origin must hold three finite numbers [x, y, yaw]")
        return v


def _threshold_checks(m: RosMapYaml) -> Iterable[Diagnostic]:
    if m.free_thresh >= m.occupied_thresh:
        yield Diagnostic(
            message=f"free_thresh ({m.free_thresh:g}) must be below occupied_thresh "
            f"({m.occupied_thresh:g})",
            path=("free_thresh",),
            hint="the map_server defaults are free_thresh: 0.196 and occupied_thresh: 0.65",
        )


def read_ros_map(path: str | Path) -> OccupancyGrid:
    """Read a ROS map_server map (the YAML file and the image it names).

    Args:
        path: The YAML file.

    Returns:
        The grid, with the file's thresholds.

    Raises:
        MapFileError: The YAML is invalid or the image is missing or unreadable; located at the
            YAML line and column.
    """
    doc = load_yaml(Path(path), error_cls=MapFileError)
    meta = validate_located(RosMapYaml, doc, error_cls=MapFileError, checks=_threshold_checks)
    image = Path(meta.image)
    if not image.is_absolute():
        image = Path(path).parent / image
    line, column = doc.locate(("image",))
    if not image.is_file():
        raise MapFileError.single(
            f"the map image {meta.image!r} does not exist (looked for {image})",
            file=str(path),
            line=line,
            column=column,
            path=("image",),
            hint="image paths are relative to the YAML file",
        )
    try:
        pixels = read_image(image)
    except MapFileError as exc:
        first = exc.diagnostics[0]
        raise MapFileError.single(
            f"the map image {meta.image!r} cannot be read: {first.message}",
            file=str(path),
            line=line,
            column=column,
            path=("image",),
            hint=first.hint,
        ) from None
    return image_to_grid(
        pixels,
        meta.resolution,
        Pose2D(*meta.origin),
        negate=bool(meta.negate),
        occupied_thresh=meta.occupied_thresh,
        free_thresh=meta.free_thresh,
        mode=meta.mode,
    )


def _atomic_write(target: Path, write: Callable[[Path], None], overwrite: bool) -> None:
    """Write through a temporary file in the same folder, then rename into place."""
    if target.exists() and not overwrite:
        raise OutputFileError(f"{target} exists; pass overwrite (--force) to replace it")
    if target.is_dir():
        raise OutputFileError(f"{target} is a folder; give a file name")
    tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    try:
        write(Path(tmp))
        os.replace(tmp, target)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise OutputFileError(f"{target}: cannot write the file: {exc.strerror or exc}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_ros_map(
    grid: OccupancyGrid,
    yaml_path: str | Path,
    *,
    image_name: str | None = None,
    mode: Literal["trinary", "scale", "raw"] = "trinary",
    overwrite: bool = False,
) -> tuple[Path, Path]:
    """Write a grid as a ROS map: a YAML file and a PGM image beside it.

    Args:
        grid: The map.
        yaml_path: The YAML file to write.
        image_name: The image's file name, beside the YAML (default: the YAML's stem + .pgm).
        mode: ``trinary`` (map_saver: occupied 0, free 254, unknown 205), ``scale`` or ``raw``.
        overwrite: Replace existing files.

    Returns:
        The paths of the YAML file and the image.

    Raises:
        OutputFileError: A file exists (without ``overwrite``) or cannot be written.
    """
    ypath = Path(yaml_path)
    if not ypath.parent.is_dir():
        raise OutputFileError(f"{ypath.parent} is not a folder; create it first")
    name = image_name or (ypath.stem + ".pgm")
    ipath = ypath.parent / name
    if not overwrite:
        for p in (ypath, ipath):
            if p.exists():
                raise OutputFileError(f"{p} exists; pass overwrite (--force) to replace it")
    from PIL import Image

    fmt = Image.registered_extensions().get(ipath.suffix.lower())
    if fmt is None:
        raise OutputFileError(f"{ipath}: unknown image type; name it .pgm or .png")
    pixels = grid_to_image(grid, mode=mode)
    meta = {
        "image": name,
        "mode": mode,
        "resolution": grid.resolution,
        "origin": [grid.origin.x, grid.origin.y, grid.origin.theta],
        "negate": 0,
        "occupied_thresh": grid.occupied_thresh,
        "free_thresh": grid.free_thresh,
    }

    def write_image_file(tmp: Path) -> None:
        Image.fromarray(pixels, mode="L").save(tmp, format=fmt)

    def write_yaml_file(tmp: Path) -> None:
        tmp.write_text(yaml.safe_dump(meta, sort_keys=False, default_flow_style=None))

    _atomic_write(ipath, write_image_file, overwrite)
    _atomic_write(ypath, write_yaml_file, overwrite)
    return ypath, ipath
