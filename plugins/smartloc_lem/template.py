"""The D×D background template (BT) and the rasterisation of a LEM into it (ALGORITHMS.md I.2).

A LEM is drawn as *discs* (the maximum error circles of its corners) and *capsules* (the
connections between corners adjacent along a wall: a disc swept from one corner to the next,
its radius interpolated linearly). A template cell is occupied when its centre lies inside any
disc or capsule [G].

Template frame: the template centre ``P_b`` is the origin; cell ``(row, col)`` has its centre at
``x = (col - D/2 + 0.5)·h``, ``y = (row - D/2 + 0.5)·h`` with ``h`` the cell size. Features are
given in any frame together with the point of that frame that lands on ``P_b`` (the LEM centre)
and a rotation about it.

Items: occupancy test on cell centres [G]; D even [S]; cell size application-defined [S], 0.1 m
default [G]; the LEM centre is the centroid of the occupied cells, found by re-rasterising once
around the first centroid [G].
"""

from __future__ import annotations

import math

import numba
import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field, field_validator

__all__ = [
    "Features",
    "TemplateOptions",
    "centred_raster",
    "occupied_centroid",
    "rasterize",
]

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


class TemplateOptions(BaseModel):
    """The background template."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    size: int = Field(128, ge=8, le=1024, description="D, cells per side (even) [S even, G 128].")
    cell_m: float = Field(0.1, gt=0, description="Cell size h, metres [G].")

    @field_validator("size")
    @classmethod
    def _even(cls, v: int) -> int:
        if v % 2:
            raise ValueError(f"the template size D must be even, got {v}")
        return v

    @property
    def extent_m(self) -> float:
        """Side length of the template, metres."""
        return self.size * self.cell_m


class Features:
    """A LEM as geometry: discs and capsules.

    Discs are ``(N, 3)`` rows ``x, y, r``; capsules ``(M, 6)`` rows ``x0, y0, r0, x1, y1, r1``.
    Coordinates are metres in the frame the features were measured in.
    """

    __slots__ = ("capsules", "discs")

    def __init__(self, discs: npt.ArrayLike, capsules: npt.ArrayLike) -> None:
        self.discs: FloatArray = np.ascontiguousarray(discs, dtype=np.float64).reshape(-1, 3)
        self.capsules: FloatArray = np.ascontiguousarray(capsules, dtype=np.float64).reshape(-1, 6)

    def as_capsules(self) -> FloatArray:
        """Every feature as a capsule (a disc is a capsule of zero length)."""
        d = self.discs
        as_caps = np.column_stack([d[:, 0], d[:, 1], d[:, 2], d[:, 0], d[:, 1], d[:, 2]])
        return np.ascontiguousarray(np.vstack([as_caps, self.capsules]))

    def is_empty(self) -> bool:
        """Whether there is nothing to draw."""
        return len(self.discs) == 0 and len(self.capsules) == 0


@numba.njit(cache=True)
def _draw(caps: FloatArray, size: int, h: float, out: BoolArray) -> None:  # pragma: no cover
    half = size / 2.0
    for k in range(caps.shape[0]):
        x0, y0, r0, x1, y1, r1 = caps[k]
        rmax = max(r0, r1)
        cmin = max(0, math.floor((min(x0, x1) - rmax) / h + half - 0.5))
        cmax = min(size - 1, math.ceil((max(x0, x1) + rmax) / h + half - 0.5))
        rmin_ = max(0, math.floor((min(y0, y1) - rmax) / h + half - 0.5))
        rmax_ = min(size - 1, math.ceil((max(y0, y1) + rmax) / h + half - 0.5))
        dx, dy = x1 - x0, y1 - y0
        ll = dx * dx + dy * dy
        for row in range(rmin_, rmax_ + 1):
            cy = (row - half + 0.5) * h
            for col in range(cmin, cmax + 1):
                if out[row, col]:
                    continue
                cx = (col - half + 0.5) * h
                t = 0.0
                if ll > 0.0:
                    t = ((cx - x0) * dx + (cy - y0) * dy) / ll
                    t = min(1.0, max(0.0, t))
                px = x0 + t * dx - cx
                py = y0 + t * dy - cy
                r = r0 + t * (r1 - r0)
                if px * px + py * py <= r * r:
                    out[row, col] = True


def _transform(caps: FloatArray, centre: tuple[float, float], angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    out = caps.copy()
    for xi, yi in ((0, 1), (3, 4)):
        x = caps[:, xi] - centre[0]
        y = caps[:, yi] - centre[1]
        out[:, xi] = c * x - s * y
        out[:, yi] = s * x + c * y
    return np.ascontiguousarray(out)


def rasterize(
    features: Features,
    options: TemplateOptions,
    centre: tuple[float, float] = (0.0, 0.0),
    angle: float = 0.0,
) -> BoolArray:
    """Draw a LEM into the template.

    Args:
        features: The LEM geometry.
        options: The template.
        centre: The point of the features' frame placed on the template centre, metres.
        angle: Rotation of the features about ``centre``, radians counter-clockwise.

    Returns:
        ``(D, D)`` occupancy, row index along +y, column index along +x.
    """
    out = np.zeros((options.size, options.size), dtype=np.bool_)
    caps = features.as_capsules()
    if len(caps):
        _draw(_transform(caps, centre, angle), options.size, options.cell_m, out)
    return out


def occupied_centroid(raster: BoolArray, options: TemplateOptions) -> tuple[float, float]:
    """Centroid of the occupied cells in template coordinates (metres from ``P_b``).

    An empty raster has its centroid at the template centre.
    """
    rows, cols = np.nonzero(raster)
    if len(rows) == 0:
        return 0.0, 0.0
    half = options.size / 2.0
    h = options.cell_m
    return float((cols.mean() - half + 0.5) * h), float((rows.mean() - half + 0.5) * h)


def centred_raster(
    features: Features, options: TemplateOptions, start: tuple[float, float]
) -> tuple[BoolArray, tuple[float, float]]:
    """Rasterise with the LEM centre (centroid of occupied cells) on the template centre.

    Args:
        features: The LEM geometry.
        options: The template.
        start: First guess of the centre, in the features' frame (metres).

    Returns:
        ``(raster, centre)``: the centred ``(D, D)`` raster and the centre in the features' frame.
    """
    first = rasterize(features, options, start)
    dx, dy = occupied_centroid(first, options)
    centre = (start[0] + dx, start[1] + dy)
    return rasterize(features, options, centre), centre
