"""Plain image maps (PNG, PGM, ...): pixels to occupancy, with map_server's interpretation.

An image carries no resolution or origin, so they are arguments. Pixel rows run top to bottom;
grid rows run bottom to top (row 0 is the lowest y), so the image is flipped on the way in and
out. A pixel's occupancy probability is ``p = (255 - value) / 255`` (black = occupied), or
``value / 255`` with ``negate``; RGB(A) images are averaged over the colour channels first (as
map_server does), fully transparent pixels are unknown.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Literal

import numpy as np
import numpy.typing as npt

from smartloc.errors import MapFileError
from smartloc.maps.grid import FREE, OCCUPIED, UNKNOWN, OccupancyGrid
from smartloc.se2 import Pose2D

__all__ = [
    "Mode",
    "grid_to_image",
    "image_to_grid",
    "read_image",
    "read_image_map",
    "render_grid",
    "write_image",
]

Mode = Literal["trinary", "scale", "raw"]


def read_image(path: str | Path) -> npt.NDArray[np.float64]:
    """Read an image as ``(H, W)`` grey levels 0..255 (NaN where fully transparent).

    Raises:
        MapFileError: The file is missing or is not an image Pillow can decode.
    """
    from PIL import Image, UnidentifiedImageError

    p = Path(path)
    if not p.is_file():
        raise MapFileError.single("map image not found", file=str(path), hint="check the path")
    try:
        with Image.open(p) as im:
            im.load()
            if im.mode in ("I;16", "I;16B", "I;16L", "I"):
                raise MapFileError.single(
                    f"{im.mode} images are not supported",
                    file=str(path),
                    hint="save the map as an 8-bit grey or RGB image",
                )
            if im.mode in ("RGBA", "LA", "PA") or (im.mode == "P" and "transparency" in im.info):
                rgba: npt.NDArray[np.float64] = np.asarray(im.convert("RGBA"), dtype=np.float64)
                grey: npt.NDArray[np.float64] = rgba[..., :3].mean(axis=-1)
                grey[rgba[..., 3] == 0] = np.nan
                return grey
            if im.mode == "L":
                grey_l: npt.NDArray[np.float64] = np.asarray(im, dtype=np.float64)
                return grey_l
            rgb: npt.NDArray[np.float64] = np.asarray(im.convert("RGB"), dtype=np.float64)
            return np.asarray(rgb.mean(axis=-1), dtype=np.float64)
    except (UnidentifiedImageError, OSError, SyntaxError) as exc:
        raise MapFileError.single(
            f"cannot decode the image: {exc}",
            file=str(path),
            hint="use a PNG, PGM or another format Pillow reads",
        ) from exc


def image_to_grid(
    pixels: npt.ArrayLike,
    resolution: float,
    origin: Pose2D | tuple[float, float, float] = (0.0, 0.0, 0.0),
    *,
    negate: bool = False,
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    mode: Mode = "trinary",
) -> OccupancyGrid:
    """Turn image grey levels into a grid the way ROS map_server does.

    Args:
        pixels: ``(H, W)`` grey levels 0..255, image row 0 at the top; NaN is unknown.
        resolution: Metres per pixel.
        origin: World pose of the lower-left pixel's lower-left corner.
        negate: Whether white means occupied.
        occupied_thresh: ``p`` above which a pixel is occupied (trinary and scale).
        free_thresh: ``p`` below which a pixel is free (trinary and scale).
        mode: ``trinary`` (occupied 100 / free 0 / unknown -1), ``scale`` (in-between pixels
            keep ``100 p``; map_server rescales them between the thresholds instead) or
            ``raw`` (the grey level is the cell value, 0..100, anything else unknown).
    """
    v = np.asarray(pixels, dtype=np.float64)
    transparent = np.isnan(v)
    v = np.where(transparent, 0.0, v)
    if mode == "raw":
        if negate:
            v = 255.0 - v
        raw = np.where((v >= 0) & (v <= 100) & ~transparent, v, UNKNOWN)
        values = np.flipud(raw).astype(np.int8)
    else:
        p = v / 255.0 if negate else (255.0 - v) / 255.0
        if mode == "trinary":
            cells = np.full(v.shape, UNKNOWN, dtype=np.int8)
        else:
            # In-between pixels keep P(occupied) in percent (map_server rescales them).
            cells = np.clip(np.rint(100.0 * p), 0, 100).astype(np.int8)
        cells[p > occupied_thresh] = OCCUPIED
        cells[p < free_thresh] = FREE
        cells[transparent] = UNKNOWN
        values = np.flipud(cells)
    return OccupancyGrid(
        values=values,
        resolution=resolution,
        origin=Pose2D(*origin),
        occupied_thresh=occupied_thresh,
        free_thresh=free_thresh,
    )


def grid_to_image(grid: OccupancyGrid, *, mode: Mode = "trinary") -> npt.NDArray[np.uint8]:
    """Grey levels of a grid as map_saver writes them (image row 0 at the top).

    ``trinary``: occupied 0, free 254, unknown 205. ``scale``: ``255 - 255 * p``, unknown 205.
    ``raw``: the cell value, unknown 255.
    """
    v = grid.values
    if mode == "trinary":
        img = np.full(v.shape, 205, dtype=np.uint8)
        img[grid.free] = 254
        img[grid.occupied] = 0
    elif mode == "scale":
        img = np.where(v < 0, 205, np.rint(255.0 - 2.55 * v.astype(np.float64))).astype(np.uint8)
    else:
        img = np.where(v < 0, 255, v).astype(np.uint8)
    return np.ascontiguousarray(np.flipud(img))


def write_image(path: str | Path, pixels: npt.NDArray[np.uint8]) -> None:
    """Write grey levels ``(H, W)`` or colours ``(H, W, 3)`` as an 8-bit image.

    The format follows the suffix (.pgm, .png).
    """
    from PIL import Image

    a = np.ascontiguousarray(pixels, dtype=np.uint8)
    Image.fromarray(a, mode="RGB" if a.ndim == 3 else "L").save(Path(path))


def read_image_map(
    path: str | Path,
    resolution: float,
    origin: Pose2D | tuple[float, float, float] = (0.0, 0.0, 0.0),
    *,
    negate: bool = False,
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    mode: Mode = "trinary",
) -> OccupancyGrid:
    """Read a plain image map (e.g. ``../shared/data/maps/basement_hallways_5cm.png``).

    Args:
        path: The image file.
        resolution: Metres per pixel (the file does not say).
        origin: World pose of the lower-left corner of the image.
        negate: Whether white means occupied.
        occupied_thresh: See :func:`image_to_grid`.
        free_thresh: See :func:`image_to_grid`.
        mode: See :func:`image_to_grid`.

    Raises:
        MapFileError: The file is missing or not an image.
    """
    return image_to_grid(
        read_image(path),
        resolution,
        origin,
        negate=negate,
        occupied_thresh=occupied_thresh,
        free_thresh=free_thresh,
        mode=mode,
    )


def render_grid(
    grid: OccupancyGrid,
    paths: Sequence[tuple[npt.ArrayLike, tuple[int, int, int]]] = (),
    *,
    line_width: int = 2,
) -> npt.NDArray[np.uint8]:
    """An RGB picture of a grid (map_saver grey levels) with trajectories drawn over it.

    Args:
        grid: The map.
        paths: ``(poses (N, 2+) in the world, (r, g, b))`` pairs, drawn as polylines in order;
            parts outside the grid are clipped.
        line_width: Pixels.

    Returns:
        ``(H, W, 3)`` uint8, image row 0 at the top.
    """
    from PIL import Image, ImageDraw

    grey = grid_to_image(grid)
    im = Image.fromarray(np.stack([grey] * 3, axis=-1), mode="RGB")
    draw = ImageDraw.Draw(im)
    for poses, colour in paths:
        p = np.asarray(poses, dtype=np.float64)
        uv = grid.world_to_grid(p[:, :2])
        pts = [(float(u), float(grid.height - v)) for u, v in uv]
        if len(pts) >= 2:
            draw.line(pts, fill=tuple(colour), width=line_width, joint="curve")
    return np.asarray(im, dtype=np.uint8)
