import numpy as np
import pytest

from smartloc.maps.himm import HimmGrid, HimmOptions


def _wall_scan(distance: float, n: int = 181) -> tuple[np.ndarray, np.ndarray]:
    """Ranges of a laser at the origin facing +x towards a wall x = distance."""
    angles = np.linspace(-np.pi / 4, np.pi / 4, n)
    return distance / np.cos(angles), angles


def _cell(grid: HimmGrid, x: float, y: float) -> tuple[int, int]:
    res = grid.options.resolution
    return int((y - grid.origin.y) // res), int((x - grid.origin.x) // res)


def test_modified_counts_three_hits_minus_misses_exactly():
    g = HimmGrid(HimmOptions(method="modified", resolution=0.1))
    # one beam straight ahead to x = 1.05: cells 0..9 along x are missed, cell 10 is hit
    for _ in range(4):
        g.integrate([0.0, 0.05, 0.0], [1.05], [0.0], max_range=30.0)
    assert g.values[_cell(g, 1.05, 0.05)] == 12
    assert g.values[_cell(g, 0.55, 0.05)] == -4
    assert g.scans_integrated == 4
    occ = g.to_occupancy_grid()
    assert occ.occupied.sum() == 1
    assert occ.free.sum() == 10


def test_original_clamps_to_fifteen_and_never_below_zero():
    g = HimmGrid(HimmOptions(method="original", resolution=0.1, growth_rate_operator=False))
    for _ in range(10):
        g.integrate([0.0, 0.05, 0.0], [1.05], [0.0], max_range=30.0)
    assert g.values[_cell(g, 1.05, 0.05)] == 15
    assert g.values[_cell(g, 0.55, 0.05)] == 0


def test_growth_rate_operator_boosts_cells_next_to_occupied_ones():
    plain = HimmGrid(HimmOptions(method="original", resolution=0.1, growth_rate_operator=False))
    boosted = HimmGrid(HimmOptions(method="original", resolution=0.1))
    r, a = _wall_scan(2.0, n=21)  # beams about 0.16 m apart on the wall: neighbours
    for g in (plain, boosted):
        g.integrate([0.0, 0.0, 0.0], r, a, max_range=30.0)
        g.integrate([0.0, 0.0, 0.0], r, a, max_range=30.0)
    assert plain.values.max() == 6  # two hits of +3 each, no boost
    assert boosted.values.sum() > plain.values.sum()
    assert boosted.values.max() <= 15


def test_papers_example_late_obstacle_free_in_modified_occupied_in_original():
    """A cell free for most of the run and occupied only at its end (seed 001, section 2.1)."""
    grids = {m: HimmGrid(HimmOptions(method=m, resolution=0.1)) for m in ("original", "modified")}
    for g in grids.values():
        for _ in range(60):  # a long free history: the beam passes the cell at x = 1.0
            g.integrate([0.0, 0.05, 0.0], [3.05], [0.0], max_range=30.0)
        for _ in range(8):  # then a person stands at x = 1.0 for the last seconds
            g.integrate([0.0, 0.05, 0.0], [1.05], [0.0], max_range=30.0)
    cell = _cell(grids["modified"], 1.05, 0.05)
    assert not grids["modified"].occupied_mask()[cell]
    assert grids["original"].occupied_mask()[_cell(grids["original"], 1.05, 0.05)]


def test_grid_grows_to_hold_far_scans_and_keeps_earlier_cells():
    g = HimmGrid(HimmOptions(resolution=0.1), origin=(-1.0, -1.0), size=(2.0, 2.0))
    g.integrate([0.0, 0.05, 0.0], [0.55], [0.0], max_range=30.0)
    before = g.values[_cell(g, 0.55, 0.05)]
    g.integrate([0.0, 0.05, 0.0], [12.05], [np.pi], max_range=30.0)  # 12 m to the left
    assert g.values[_cell(g, 0.55, 0.05)] == before
    assert g.values[_cell(g, -12.05, 0.05)] == 3
    assert g.origin.x < -12.0


def test_no_return_beams_clear_but_never_hit():
    g = HimmGrid(HimmOptions(resolution=0.1, free_range_limit=2.0))
    g.integrate([0.0, 0.05, 0.0], [81.83, np.nan], [0.0, 0.1], max_range=81.83)
    assert g.values.max() <= 0
    assert g.seen.sum() == pytest.approx(21, abs=1)
