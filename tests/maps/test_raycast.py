from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.image_map import read_image_map
from smartloc.maps.raycast import (
    EdtRayCaster,
    ExactRayCaster,
    LutRayCaster,
    RayCaster,
    RayCastOptions,
    make_raycaster,
)
from smartloc.maps.wean import read_wean_map
from tests.conftest import shared_file

ALL = ("exact", "edt", "lut")


def _wall_grid() -> OccupancyGrid:
    occ = np.zeros((20, 20), dtype=bool)
    occ[:, 15] = True  # a wall at x in [1.5, 1.6)
    occ[2, 2] = True
    return OccupancyGrid.from_masks(occ, 0.1, origin=(0.0, 0.0, 0.0))


@pytest.mark.parametrize("method", ALL)
def test_wall_ranges_match_geometry(method: str) -> None:
    rc = make_raycaster(_wall_grid(), method)  # type: ignore[arg-type]
    assert isinstance(rc, RayCaster)
    assert rc.method == method
    poses = np.array(
        [
            [0.55, 1.05, 0.0],  # facing the wall: 0.95 m
            [0.55, 1.05, math.pi],  # leaves the grid: max range
            [0.25, 0.25, 0.0],  # inside the blocked cell (2, 2): 0
            [-1.0, 1.05, 0.0],  # outside the grid, looking in: enters and hits at 2.5 m
            [0.55, 1.05, math.pi / 2],  # along the wall, out of the top: max range
        ]
    )
    r = rc.ranges(poses, np.array([0.0]), 5.0)
    assert r.dtype == np.float32 and r.shape == (5, 1)
    tol = 0.1 if method == "lut" else 1e-5  # the table is exact at cell centres only
    np.testing.assert_allclose(r[:, 0], [0.95, 5.0, 0.0, 2.5, 5.0], atol=tol)
    # A short max range cuts the wall off.
    assert rc.ranges(poses[:1], [0.0], 0.5)[0, 0] == pytest.approx(0.5)
    # Beams in the sensor frame: -pi/2 from heading pi/2 faces the wall.
    np.testing.assert_allclose(
        rc.ranges([0.55, 1.05, math.pi / 2], [-math.pi / 2], 5.0), [[0.95]], atol=tol
    )


@pytest.mark.parametrize("method", ALL)
def test_rotated_grid_gives_the_same_ranges(method: str) -> None:
    base = _wall_grid()
    origin = (2.0, -1.0, 0.7)
    rot = OccupancyGrid(values=base.values, resolution=0.1, origin=origin)
    poses = np.array([[0.55, 1.05, 0.1], [1.0, 0.3, 2.0], [0.33, 1.77, -0.4]])
    c, s = math.cos(0.7), math.sin(0.7)
    world = np.column_stack(
        [2.0 + c * poses[:, 0] - s * poses[:, 1], -1.0 + s * poses[:, 0] + c * poses[:, 1]]
    )
    world = np.column_stack([world, poses[:, 2] + 0.7])
    angles = np.linspace(-1.5, 1.5, 7)
    a = make_raycaster(base, method).ranges(poses, angles, 4.0)  # type: ignore[arg-type]
    b = make_raycaster(rot, method).ranges(world, angles, 4.0)  # type: ignore[arg-type]
    np.testing.assert_allclose(a, b, atol=1e-4)


def _marched(blocked: np.ndarray, u: float, v: float, th: float, max_cells: float) -> float:
    """Independent reference: walk the ray in steps of 1e-3 cells."""
    h, w = blocked.shape
    ts = np.arange(0.0, max_cells, 1e-3)
    pu = np.floor(u + ts * math.cos(th)).astype(int)
    pv = np.floor(v + ts * math.sin(th)).astype(int)
    inside = (pu >= 0) & (pv >= 0) & (pu < w) & (pv < h)
    hit = np.zeros_like(inside)
    hit[inside] = blocked[pv[inside], pu[inside]]
    idx = np.flatnonzero(hit)
    return float(ts[idx[0]]) if idx.size else max_cells


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    density=st.floats(0.02, 0.3),
    u=st.floats(-3.0, 15.0),
    v=st.floats(-3.0, 11.0),
    th=st.floats(-math.pi, math.pi),
)
def test_exact_and_edt_match_a_brute_force_march(
    seed: int, density: float, u: float, v: float, th: float
) -> None:
    rng = np.random.default_rng(seed)
    occ = rng.random((8, 12)) < density
    grid = OccupancyGrid.from_masks(occ, 1.0)
    # The casters wrap headings to [0, 2 pi); march along the same direction (sin(-pi) and
    # sin(pi) differ in sign, which matters for a beam running along a cell boundary).
    ref = _marched(occ, u, v, float(np.mod(th, 2 * math.pi)), 12.0)
    for rc in (ExactRayCaster(grid), EdtRayCaster(grid)):
        got = float(rc.ranges([u, v, th], [0.0], 12.0)[0, 0])
        assert got == pytest.approx(ref, abs=2e-3), rc.method


def test_grid_without_obstacles_reads_max_range() -> None:
    grid = OccupancyGrid.from_masks(np.zeros((5, 5), dtype=bool), 0.2)
    for method in ALL:
        r = make_raycaster(grid, method).ranges([[0.5, 0.5, 0.3]], [0.0, 1.0], 3.0)  # type: ignore[arg-type]
        np.testing.assert_allclose(r, 3.0)


def test_bad_queries_and_options() -> None:
    rc = make_raycaster(_wall_grid(), "exact")
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        rc.ranges(np.zeros((2, 2)), [0.0], 1.0)
    with pytest.raises(ValueError, match="max_range"):
        rc.ranges(np.zeros((1, 3)), [0.0], -1.0)
    with pytest.raises(ValueError, match="finite"):
        rc.ranges([[np.nan, 0, 0]], [0.0], 1.0)
    with pytest.raises(ValueError, match="unknown ray-casting method"):
        make_raycaster(_wall_grid(), "fast")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="max_memory_mb"):
        LutRayCaster(_wall_grid(), RayCastOptions(theta_bins=720, max_memory_mb=0.1))
    lut = LutRayCaster(_wall_grid(), RayCastOptions(theta_bins=64, lut_max_range=1.0))
    with pytest.raises(ValueError, match="lut_max_range"):
        lut.ranges([[0.5, 0.5, 0.0]], [0.0], 2.0)
    with pytest.raises(ValueError, match="extra"):
        RayCastOptions(bins=3)  # type: ignore[call-arg]


def test_auto_picks_the_table_when_it_fits() -> None:
    assert make_raycaster(_wall_grid()).method == "lut"
    small = RayCastOptions(max_memory_mb=0.01)
    assert make_raycaster(_wall_grid(), options=small).method == "edt"


def test_unknown_cells_option() -> None:
    values = np.zeros((10, 10), dtype=np.int8)
    values[:, 5] = -1
    grid = OccupancyGrid(values=values, resolution=0.1)
    pose = [[0.15, 0.55, 0.0]]
    assert ExactRayCaster(grid).ranges(pose, [0.0], 3.0)[0, 0] == pytest.approx(0.35)
    see_through = RayCastOptions(unknown_is_occupied=False)
    assert ExactRayCaster(grid, see_through).ranges(pose, [0.0], 3.0)[0, 0] == pytest.approx(3.0)


# ---------------------------------------------------------------- real maps, fast vs exact

#: Bounds of the table's error against the exact ranges on the real maps, in cells; the
#: measured figures are in docs/maps.md.
LUT_MEDIAN_MAX_CELLS = 1.0
LUT_P99_MAX_CELLS = 40.0


@cache
def _basement_10cm() -> OccupancyGrid:
    return read_image_map(shared_file("maps/basement_hallways_10cm.png"), 0.10)


def _particle_queries(grid: OccupancyGrid, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    free = np.argwhere(grid.free)
    cells = free[rng.integers(0, len(free), n)]
    xy = grid.cell_to_world(cells) + rng.uniform(-0.5, 0.5, (n, 2)) * grid.resolution
    return np.column_stack([xy, rng.uniform(-math.pi, math.pi, n)])


def test_edt_equals_exact_on_a_real_map() -> None:
    grid = _basement_10cm()
    poses = _particle_queries(grid, 3000, seed=1)
    angles = np.linspace(-math.pi / 2, math.pi / 2, 61)
    exact = ExactRayCaster(grid).ranges(poses, angles, 30.0)
    edt = EdtRayCaster(grid).ranges(poses, angles, 30.0)
    np.testing.assert_allclose(edt, exact, atol=1e-4)


@cache
def _wean() -> OccupancyGrid:
    return read_wean_map(shared_file("laser/cmu-wean/wean.dat.gz"))


@pytest.mark.parametrize(
    ("which", "bins", "max_range_agreement"), [("basement", 360, 0.9), ("wean", 180, 0.8)]
)
def test_lut_error_is_bounded_on_a_real_map(
    which: str, bins: int, max_range_agreement: float
) -> None:
    grid = _basement_10cm() if which == "basement" else _wean()
    lut = LutRayCaster(grid, RayCastOptions(theta_bins=bins))
    assert lut.theta_bins == bins and lut.table_bytes == grid.free.sum() * bins * 2
    poses = _particle_queries(grid, 3000, seed=2)
    angles = np.linspace(-math.pi / 2, math.pi / 2, 61)
    max_range = 20.0
    exact = ExactRayCaster(grid).ranges(poses, angles, max_range)
    fast = lut.ranges(poses, angles, max_range)
    err = np.abs(fast - exact) / grid.resolution
    assert np.median(err) <= LUT_MEDIAN_MAX_CELLS
    assert np.percentile(err, 99) <= LUT_P99_MAX_CELLS
    # Same max-range behaviour: never beyond it, and no-return beams mostly agree (a beam
    # down a long narrow corridor may graze a wall after heading rounding: 2 degree bins on
    # the 10 cm Wean map).
    assert fast.max() <= max_range
    at_max = exact >= max_range
    assert at_max.any()
    assert np.mean(fast[at_max] >= max_range) > max_range_agreement


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), bins=st.sampled_from([9, 12, 30, 100]))
def test_lut_equals_exact_at_cell_centres_on_random_grids(seed: int, bins: int) -> None:
    # Bin counts without a 45 degree heading: a beam from a cell centre at 45 degrees runs
    # exactly through cell corners, where rounding decides which neighbour it touches.
    rng = np.random.default_rng(seed)
    occ = rng.random((9, 13)) < 0.2
    grid = OccupancyGrid.from_masks(occ, 0.5, origin=(1.0, -2.0, 0.3))
    lut = LutRayCaster(grid, RayCastOptions(theta_bins=bins))
    cells = np.argwhere(~occ)
    if len(cells) == 0:
        return
    xy = grid.cell_to_world(cells)
    k = rng.integers(0, bins, len(cells))
    poses = np.column_stack([xy, 0.3 + k * (2 * math.pi / bins)])
    exact = ExactRayCaster(grid).ranges(poses, [0.0], 6.0)
    fast = lut.ranges(poses, [0.0], 6.0)
    step = math.hypot(13, 9) / 65000 * 0.5
    np.testing.assert_allclose(fast, exact, atol=step + 1e-4)
    # Off-centre and between bins it never exceeds max_range and never goes negative.
    jitter = poses + rng.uniform(-0.24, 0.24, poses.shape)
    r = lut.ranges(jitter, np.linspace(-1, 1, 5), 6.0)
    assert (r >= 0).all() and (r <= 6.0).all()


def test_lut_is_exact_at_cell_centres_and_bin_headings() -> None:
    grid = _basement_10cm()
    lut = LutRayCaster(grid, RayCastOptions(theta_bins=180))
    rng = np.random.default_rng(3)
    free = np.argwhere(grid.free)
    cells = free[rng.integers(0, len(free), 500)]
    xy = grid.cell_to_world(cells)
    headings = rng.integers(0, 180, 500) * (2 * math.pi / 180)
    poses = np.column_stack([xy, headings])
    angles = np.arange(-45, 46, 5) * (2 * math.pi / 180)
    exact = ExactRayCaster(grid).ranges(poses, angles, 50.0)
    fast = lut.ranges(poses, angles, 50.0)
    # Fixed-point storage: (diagonal / 65533) cells of rounding.
    step = math.hypot(grid.width, grid.height) / 65000 * grid.resolution
    np.testing.assert_allclose(fast, exact, atol=step + 1e-4)


def test_lut_cache_reuses_and_rebuilds(tmp_path: Path) -> None:
    grid = _wall_grid()
    opts = RayCastOptions(theta_bins=32, cache_dir=tmp_path / "cache")
    first = LutRayCaster(grid, opts)
    assert not first.loaded_from_cache
    files = list((tmp_path / "cache").glob("lut-*.npy"))
    assert len(files) == 1
    second = LutRayCaster(grid, opts)
    assert second.loaded_from_cache
    np.testing.assert_array_equal(second.table, first.table)
    # Another map (or another bin count) gets its own table.
    other = OccupancyGrid.from_masks(np.eye(20, dtype=bool), 0.1)
    assert not LutRayCaster(other, opts).loaded_from_cache
    assert len(list((tmp_path / "cache").glob("lut-*.npy"))) == 2
    # A damaged file is rebuilt, not trusted.
    files[0].write_bytes(b"not a table")
    again = LutRayCaster(grid, opts)
    assert not again.loaded_from_cache
    np.testing.assert_array_equal(again.table, first.table)
