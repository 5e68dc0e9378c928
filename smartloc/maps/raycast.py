"""Expected laser ranges for many poses at once: exact traversal, EDT marching, lookup table.

Every ray caster answers the same question: for ``N`` sensor poses in the world and ``B`` beam
angles in the sensor frame, how far does each beam travel before it enters a blocked cell?
The answer is an ``(N, B)`` float32 array in metres, ``max_range`` where nothing is hit within
``max_range`` (space outside the grid is free, so a beam leaving the map reads ``max_range``)
and 0 for a pose inside a blocked cell.

Methods (see ``docs/maps.md`` for measured error and speed):

* ``exact`` - Amanatides-Woo grid traversal, cell by cell. The reference.
* ``edt`` - sphere tracing on the Euclidean distance transform with a cell-by-cell finish near
  obstacles. It returns the exact ranges (up to rounding); it beats ``exact`` only on open maps
  with long beams (measured 1.6x there, 0.7-1.4x on corridor maps).
* ``lut`` - a precomputed table of ranges from every free cell centre for ``theta_bins``
  headings (fixed-point uint16), built with the ``edt`` kernel. Queries round the heading to a
  bin and correct to first order for the offset from the cell centre. Its memory is
  ``free_cells * theta_bins * 2`` bytes, bounded by ``max_memory_mb``; ``cache_dir`` keeps
  built tables on disk for later processes.
* ``auto`` - ``lut`` when a table with at least ``min_auto_bins`` headings fits the budget,
  else ``edt``.

All kernels run on one core (numba, ``parallel=False``).
"""

from __future__ import annotations

import hashlib
import math
import os
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from smartloc.maps import _raycast_kernels as kernels
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.likelihood import distance_transform_cells

__all__ = [
    "EdtRayCaster",
    "ExactRayCaster",
    "LutRayCaster",
    "Method",
    "RayCastOptions",
    "RayCaster",
    "make_raycaster",
]

#: The ray-casting methods :func:`make_raycaster` knows.
Method = Literal["auto", "exact", "edt", "lut"]
F32 = npt.NDArray[np.float32]
F64 = npt.NDArray[np.float64]


class RayCastOptions(BaseModel):
    """How a ray caster treats the map and how big its lookup table may be."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    unknown_is_occupied: bool = Field(
        True, description="Whether unknown cells stop beams (a sensor sees no further)."
    )
    theta_bins: int | None = Field(
        None,
        ge=8,
        le=8192,
        description="Lookup table: headings per full turn (bins of 360/n degrees); None picks "
        "the most that fit max_memory_mb, at most 720.",
    )
    max_memory_mb: float = Field(
        512.0, gt=0, description="Lookup table: memory budget of the table, mebibytes."
    )
    lut_max_range: float | None = Field(
        None,
        gt=0,
        description="Lookup table: longest range it stores, metres; queries may not ask for "
        "more. None means the grid's diagonal (any range).",
    )
    min_auto_bins: int = Field(
        360, ge=8, description="auto: the fewest headings for which the table is chosen."
    )
    cache_dir: Path | None = Field(
        None,
        description="Lookup table: folder where built tables are kept and reused, keyed by a "
        "hash of the blocked cells and the table parameters; None builds every time.",
    )


@runtime_checkable
class RayCaster(Protocol):
    """Anything that computes expected ranges for many poses on one grid."""

    @property
    def grid(self) -> OccupancyGrid:
        """The map the ranges are cast in."""

    @property
    def method(self) -> str:
        """``exact``, ``edt`` or ``lut``."""

    @property
    def memory_bytes(self) -> int:
        """Bytes of precomputed data held (distance transform, table)."""

    @property
    def build_seconds(self) -> float:
        """Wall-clock seconds spent precomputing."""

    def ranges(self, poses: npt.ArrayLike, angles: npt.ArrayLike, max_range: float) -> F32:
        """Expected ranges.

        Args:
            poses: ``(N, 3)`` (or ``(3,)``) sensor poses ``(x, y, theta)`` in the world,
                metres and radians.
            angles: ``(B,)`` beam angles in the sensor frame, radians.
            max_range: Sensor maximum range, metres.

        Returns:
            ``(N, B)`` float32 ranges, metres.
        """


def _prepare(
    grid: OccupancyGrid, poses: npt.ArrayLike, angles: npt.ArrayLike, max_range: float
) -> tuple[F64, F64, float]:
    p = np.asarray(poses, dtype=np.float64)
    if p.ndim == 1:
        p = p.reshape(1, -1)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"poses must have shape (N, 3), got {np.shape(poses)}")
    a = np.asarray(angles, dtype=np.float64).reshape(-1)
    if not (np.isfinite(max_range) and max_range > 0):
        raise ValueError(f"max_range must be a positive number of metres, got {max_range}")
    if not (np.isfinite(p).all() and np.isfinite(a).all()):
        raise ValueError("poses and angles must be finite")
    g = grid.world_poses_to_grid(p)
    g[:, 2] = np.mod(g[:, 2], 2.0 * np.pi)
    return np.ascontiguousarray(g), np.ascontiguousarray(a), float(max_range) / grid.resolution


@dataclass(frozen=True, eq=False)
class ExactRayCaster:
    """Exact ranges by cell-by-cell grid traversal (Amanatides & Woo 1987)."""

    grid: OccupancyGrid
    options: RayCastOptions = field(default_factory=RayCastOptions)
    blocked: npt.NDArray[np.uint8] = field(init=False, repr=False)
    build_seconds: float = field(init=False)

    def __post_init__(self) -> None:
        t0 = time.perf_counter()
        b = self.grid.blocked(unknown_is_occupied=self.options.unknown_is_occupied)
        object.__setattr__(self, "blocked", np.ascontiguousarray(b, dtype=np.uint8))
        object.__setattr__(self, "build_seconds", time.perf_counter() - t0)

    @property
    def method(self) -> str:
        """Always ``exact``."""
        return "exact"

    @property
    def memory_bytes(self) -> int:
        """The blocked-cell mask."""
        return int(self.blocked.nbytes)

    def ranges(self, poses: npt.ArrayLike, angles: npt.ArrayLike, max_range: float) -> F32:
        """Expected ranges, metres; see :class:`RayCaster`."""
        g, a, max_cells = _prepare(self.grid, poses, angles, max_range)
        return kernels.dda_ranges(self.blocked, g, a, max_cells, self.grid.resolution)


@dataclass(frozen=True, eq=False)
class EdtRayCaster:
    """Sphere tracing on the Euclidean distance transform, exact finish near obstacles."""

    grid: OccupancyGrid
    options: RayCastOptions = field(default_factory=RayCastOptions)
    blocked: npt.NDArray[np.uint8] = field(init=False, repr=False)
    distance: npt.NDArray[np.float32] = field(init=False, repr=False)
    build_seconds: float = field(init=False)

    def __post_init__(self) -> None:
        t0 = time.perf_counter()
        b = self.grid.blocked(unknown_is_occupied=self.options.unknown_is_occupied)
        d = distance_transform_cells(b)
        # A grid without obstacles: every jump may reach the grid's edge at once.
        d = np.minimum(d, np.float32(self.grid.width + self.grid.height + 2))
        object.__setattr__(self, "blocked", np.ascontiguousarray(b, dtype=np.uint8))
        object.__setattr__(self, "distance", np.ascontiguousarray(d, dtype=np.float32))
        object.__setattr__(self, "build_seconds", time.perf_counter() - t0)

    @property
    def method(self) -> str:
        """Always ``edt``."""
        return "edt"

    @property
    def memory_bytes(self) -> int:
        """The mask and the float32 distance transform."""
        return int(self.blocked.nbytes + self.distance.nbytes)

    def ranges(self, poses: npt.ArrayLike, angles: npt.ArrayLike, max_range: float) -> F32:
        """Expected ranges, metres; see :class:`RayCaster`."""
        g, a, max_cells = _prepare(self.grid, poses, angles, max_range)
        res = self.grid.resolution
        return kernels.edt_ranges(self.blocked, self.distance, g, a, max_cells, res)


def _lut_bins(n_free: int, options: RayCastOptions) -> int:
    budget = options.max_memory_mb * 1024 * 1024
    if options.theta_bins is not None:
        need = n_free * options.theta_bins * 2
        if need > budget:
            raise ValueError(
                f"a lookup table of {n_free} free cells x {options.theta_bins} headings needs "
                f"{need / 2**20:.0f} MiB, more than max_memory_mb={options.max_memory_mb:g}; "
                "raise max_memory_mb or lower theta_bins"
            )
        return options.theta_bins
    return int(min(720, budget // max(1, n_free * 2)))


#: Bump when the table's content for the same inputs changes (kernel or fixed-point format).
_LUT_FORMAT = 1


def _cache_name(blocked: npt.NDArray[np.uint8], bins: int, max_cells: float) -> str:
    h = hashlib.sha256()
    h.update(f"lut{_LUT_FORMAT}:{blocked.shape}:{bins}:{max_cells!r}:".encode())
    h.update(np.ascontiguousarray(blocked).tobytes())
    return f"lut-{h.hexdigest()[:40]}.npy"


def _load_cached_table(path: Path, shape: tuple[int, int]) -> npt.NDArray[np.uint16] | None:
    """The cached table, or None when absent or not the expected array (then it is rebuilt)."""
    if not path.is_file():
        return None
    try:
        table = np.load(path, allow_pickle=False)
    except (OSError, ValueError):
        return None
    if table.dtype != np.uint16 or table.shape != shape:
        return None
    return np.ascontiguousarray(table)


def _store_cached_table(path: Path, table: npt.NDArray[np.uint16]) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(tmp, "wb") as fh:
            np.save(fh, table, allow_pickle=False)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        warnings.warn(f"lookup table not cached in {path.parent}: {exc}", stacklevel=3)


@dataclass(frozen=True, eq=False)
class LutRayCaster:
    """Ranges read from a precomputed (free cell x heading bin) table of uint16 ranges."""

    grid: OccupancyGrid
    options: RayCastOptions = field(default_factory=RayCastOptions)
    blocked: npt.NDArray[np.uint8] = field(init=False, repr=False)
    distance: npt.NDArray[np.float32] = field(init=False, repr=False)
    index: npt.NDArray[np.int32] = field(init=False, repr=False)
    table: npt.NDArray[np.uint16] = field(init=False, repr=False)
    theta_bins: int = field(init=False)
    max_range_m: float = field(init=False)
    units_per_cell: float = field(init=False, repr=False)
    bin_cos: F64 = field(init=False, repr=False)
    bin_sin: F64 = field(init=False, repr=False)
    build_seconds: float = field(init=False)
    loaded_from_cache: bool = field(init=False)

    def __post_init__(self) -> None:
        t0 = time.perf_counter()
        edt = EdtRayCaster(self.grid, self.options)
        free = np.argwhere(edt.blocked == 0).astype(np.int32)
        bins = _lut_bins(len(free), self.options)
        if bins < 8:
            raise ValueError(
                f"max_memory_mb={self.options.max_memory_mb:g} leaves fewer than 8 headings for "
                f"{len(free)} free cells; raise max_memory_mb"
            )
        diag_cells = math.hypot(self.grid.width, self.grid.height) + 1.0
        if self.options.lut_max_range is None:
            max_cells = diag_cells
        else:
            max_cells = min(diag_cells, self.options.lut_max_range / self.grid.resolution)
        units_per_cell = (kernels.LUT_NO_HIT - 2) / max_cells
        cache_file = None
        table = None
        if self.options.cache_dir is not None:
            cache_file = self.options.cache_dir / _cache_name(edt.blocked, bins, max_cells)
            table = _load_cached_table(cache_file, (len(free), bins))
        object.__setattr__(self, "loaded_from_cache", table is not None)
        if table is None:
            table = kernels.lut_build(
                edt.blocked, edt.distance, free, bins, max_cells, units_per_cell
            )
            if cache_file is not None:
                _store_cached_table(cache_file, table)
        index = np.full(self.grid.shape, -1, dtype=np.int32)
        index[free[:, 0], free[:, 1]] = np.arange(len(free), dtype=np.int32)
        k = 2.0 * np.pi * np.arange(bins) / bins
        object.__setattr__(self, "blocked", edt.blocked)
        object.__setattr__(self, "distance", edt.distance)
        object.__setattr__(self, "index", index)
        object.__setattr__(self, "table", table)
        object.__setattr__(self, "theta_bins", bins)
        # Built over the whole diagonal, the table holds every hit: any max_range works.
        covers_all = self.options.lut_max_range is None or max_cells >= diag_cells
        max_m = math.inf if covers_all else max_cells * self.grid.resolution
        object.__setattr__(self, "max_range_m", max_m)
        object.__setattr__(self, "units_per_cell", units_per_cell)
        object.__setattr__(self, "bin_cos", np.cos(k))
        object.__setattr__(self, "bin_sin", np.sin(k))
        object.__setattr__(self, "build_seconds", time.perf_counter() - t0)

    @property
    def method(self) -> str:
        """Always ``lut``."""
        return "lut"

    @property
    def memory_bytes(self) -> int:
        """The table, its cell index, the mask and the distance transform."""
        extra = self.index.nbytes + self.blocked.nbytes + self.distance.nbytes
        return int(self.table.nbytes + extra)

    @property
    def table_bytes(self) -> int:
        """Bytes of the range table alone."""
        return int(self.table.nbytes)

    @property
    def bin_width_rad(self) -> float:
        """Angular width of a heading bin, radians (the rounding error is at most half)."""
        return 2.0 * math.pi / self.theta_bins

    def ranges(self, poses: npt.ArrayLike, angles: npt.ArrayLike, max_range: float) -> F32:
        """Expected ranges, metres; see :class:`RayCaster`.

        Raises:
            ValueError: ``max_range`` exceeds the range the table was built for.
        """
        if max_range > self.max_range_m * (1 + 1e-9):
            raise ValueError(
                f"max_range {max_range:g} m exceeds the lookup table's {self.max_range_m:g} m; "
                "build it with a larger lut_max_range"
            )
        g, a, max_cells = _prepare(self.grid, poses, angles, max_range)
        a_bins = (np.mod(a + np.pi, 2.0 * np.pi) - np.pi) * (self.theta_bins / (2.0 * np.pi))
        return kernels.lut_ranges(
            self.index,
            self.table,
            self.bin_cos,
            self.bin_sin,
            self.blocked,
            self.distance,
            g,
            np.ascontiguousarray(a_bins),
            max_cells,
            1.0 / self.units_per_cell,
            self.grid.resolution,
        )


def make_raycaster(
    grid: OccupancyGrid,
    method: Method = "auto",
    options: RayCastOptions | None = None,
) -> ExactRayCaster | EdtRayCaster | LutRayCaster:
    """Build a ray caster for ``grid``.

    Args:
        grid: The map.
        method: ``exact``, ``edt``, ``lut`` or ``auto`` (``lut`` when a table of at least
            ``options.min_auto_bins`` headings fits ``options.max_memory_mb``, else ``edt``).
        options: Map treatment and table size; the defaults when omitted.

    Returns:
        The ray caster; all satisfy :class:`RayCaster`.

    Example:
        >>> import numpy as np
        >>> from smartloc.maps.grid import OccupancyGrid
        >>> occ = np.zeros((20, 20), dtype=bool); occ[:, 15] = True
        >>> rc = make_raycaster(OccupancyGrid.from_masks(occ, 0.1), "exact")
        >>> float(rc.ranges([[0.55, 1.0, 0.0]], [0.0], 5.0)[0, 0])
        0.95
    """
    o = options or RayCastOptions()
    if method == "exact":
        return ExactRayCaster(grid, o)
    if method == "edt":
        return EdtRayCaster(grid, o)
    if method == "lut":
        return LutRayCaster(grid, o)
    if method == "auto":
        n_free = int((~grid.blocked(unknown_is_occupied=o.unknown_is_occupied)).sum())
        fits = n_free * o.min_auto_bins * 2 <= o.max_memory_mb * 1024 * 1024
        if fits and (o.theta_bins is None or o.theta_bins >= o.min_auto_bins):
            return LutRayCaster(grid, o)
        return EdtRayCaster(grid, o)
    raise ValueError(f"unknown ray-casting method {method!r}; use auto, exact, edt or lut")
