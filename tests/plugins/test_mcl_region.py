"""MCL seeded inside a region: ``uniform_in_polygon`` and ``MonteCarloLocalizer.seed_in_region``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import PluginError
from smartloc.hookspecs import Region, RegionSeedable, SetupContext
from smartloc.maps.grid import OccupancyGrid
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import point_in_polygon
from smartloc_mcl import MclOptions, MonteCarloLocalizer
from smartloc_mcl.region import uniform_in_polygon

#: An L-shaped room part (not convex, so a bounding-box sampler would fail the test).
L_SHAPE = np.array([[1.0, 1.0], [6.0, 1.0], [6.0, 2.5], [3.0, 2.5], [3.0, 5.0], [1.0, 5.0]])


def _room() -> OccupancyGrid:
    occ = np.zeros((120, 200), dtype=bool)  # 10 m x 6 m at 5 cm
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[30:40, 30:40] = True  # a pillar inside the L: 1.5..2.0 m
    return OccupancyGrid.from_masks(occ, 0.05)


def _free(grid: OccupancyGrid, xy: np.ndarray) -> np.ndarray:
    rc = grid.world_to_cell(xy)
    return np.asarray(grid.free[rc[:, 0], rc[:, 1]])


def test_all_samples_inside_the_polygon_on_free_cells_with_uniform_heading() -> None:
    grid = _room()
    poses = uniform_in_polygon(L_SHAPE, 4000, np.random.default_rng(1), grid)
    assert poses.shape == (4000, 3)
    assert point_in_polygon(poses[:, :2], L_SHAPE).all()
    assert _free(grid, poses[:, :2]).all()  # none on the pillar
    assert poses[:, 2].min() >= -math.pi and poses[:, 2].max() < math.pi
    # uniform heading: each quadrant holds about a quarter
    counts = np.histogram(poses[:, 2], bins=4, range=(-math.pi, math.pi))[0]
    assert np.all(np.abs(counts / 4000 - 0.25) < 0.03)
    # uniform position: the share in the 2 m x 4 m arm (minus nothing) ~ its area share
    arm = (poses[:, 0] < 3.0) & (poses[:, 1] > 2.5)
    area_l = 5.0 * 1.5 + 2.0 * 2.5 - 0.25  # minus the pillar (0.5 m x 0.5 m)
    assert abs(arm.mean() - 2.0 * 2.5 / area_l) < 0.03


def test_same_seed_same_samples() -> None:
    grid = _room()
    a = uniform_in_polygon(L_SHAPE, 300, np.random.default_rng(5), grid)
    b = uniform_in_polygon(L_SHAPE, 300, np.random.default_rng(5), grid)
    c = uniform_in_polygon(L_SHAPE, 300, np.random.default_rng(6), grid)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_a_region_without_free_cells_uses_the_whole_polygon() -> None:
    grid = _room()
    inside_pillar = np.array([[1.55, 1.55], [1.95, 1.55], [1.95, 1.95], [1.55, 1.95]])
    poses = uniform_in_polygon(inside_pillar, 50, np.random.default_rng(0), grid)
    assert point_in_polygon(poses[:, :2], inside_pillar).all()


@pytest.mark.parametrize(
    ("polygon", "n", "message"),
    [
        (np.array([[0.0, 0.0], [1.0, 1.0]]), 10, "K >= 3"),
        (np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]), 10, "no area"),
        (L_SHAPE, 0, "at least one sample"),
        (np.array([[0.0, 0.0], [np.nan, 1.0], [2.0, 0.0]]), 10, "finite"),
    ],
)
def test_bad_regions_are_clear_plugin_errors(polygon: np.ndarray, n: int, message: str) -> None:
    with pytest.raises(PluginError, match=message):
        uniform_in_polygon(polygon, n, np.random.default_rng(0))


@settings(max_examples=40, deadline=None)
@given(
    st.floats(0.5, 8.0),
    st.floats(0.5, 4.0),
    st.floats(0.2, 3.0),
    st.floats(0.2, 3.0),
    st.integers(1, 200),
    st.integers(0, 2**32 - 1),
)
def test_property_every_sample_lies_in_a_random_triangle(
    x: float, y: float, w: float, h: float, n: int, seed: int
) -> None:
    tri = np.array([[x, y], [x + w, y], [x, y + h]])
    poses = uniform_in_polygon(tri, n, np.random.default_rng(seed))
    assert len(poses) == n
    assert point_in_polygon(poses[:, :2], tri).all()


def test_mcl_seed_in_region_keeps_the_regime_count_and_puts_every_sample_inside() -> None:
    grid = _room()
    opts = MclOptions(global_samples=900, tracking_samples=150)
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(2), world_map=grid))
    assert isinstance(mcl, RegionSeedable)
    assert mcl.mode == "global"
    assert mcl.seed_in_region(Region("office_3", L_SHAPE)) == 900
    assert mcl.particles.shape == (900, 3) and mcl.mode == "global"
    assert mcl.weights.sum() == pytest.approx(1.0)
    assert point_in_polygon(mcl.particles[:, :2], L_SHAPE).all()
    est = mcl.estimate()
    assert est.samples is not None and point_in_polygon(est.samples[:, :2], L_SHAPE).all()
    mcl.set_sample_mode("tracking")
    assert mcl.seed_in_region(Region("office_3", L_SHAPE)) == 150


def test_seeded_injection_share_draws_that_share_of_global_injection_inside_the_region() -> None:
    grid = _room()
    opts = MclOptions(
        global_samples=4000,
        tracking_samples=150,
        sensor_model="likelihood_field",
        global_injection=0.5,
        seeded_injection_share=0.75,
    )
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(3), world_map=grid))
    mcl.seed_in_region(Region("office_3", L_SHAPE))
    pool = mcl.injected_samples(4000)
    inside = point_in_polygon(pool[:, :2], L_SHAPE).mean()
    # 75 % drawn inside, the other 25 % over the whole free map (of which the L is a part)
    area_share = point_in_polygon(mcl.uniform_samples(20000)[:, :2], L_SHAPE).mean()
    assert inside == pytest.approx(0.75 + 0.25 * area_share, abs=0.03)
    # switching to tracking forgets the region: a later global regime searches the whole map
    mcl.set_sample_mode("tracking")
    mcl.set_sample_mode("global")
    assert point_in_polygon(mcl.injected_samples(4000)[:, :2], L_SHAPE).mean() == pytest.approx(
        area_share, abs=0.03
    )


def test_without_seeded_injection_share_injection_ignores_the_seeded_region() -> None:
    grid = _room()
    opts = MclOptions(global_samples=4000, tracking_samples=150)
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(4), world_map=grid))
    mcl.seed_in_region(Region("office_3", L_SHAPE))
    area_share = point_in_polygon(mcl.uniform_samples(20000)[:, :2], L_SHAPE).mean()
    inside = point_in_polygon(mcl.injected_samples(4000)[:, :2], L_SHAPE).mean()
    assert inside == pytest.approx(area_share, abs=0.03)


def test_seeded_tempering_replaces_global_tempering_only_while_a_region_is_held() -> None:
    grid = _room()
    opts = MclOptions(
        global_samples=500,
        sensor_model="likelihood_field",
        global_tempering=0.2,
        seeded_injection_share=0.5,
        seeded_tempering=0.9,
    )
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(5), world_map=grid))
    assert mcl._tempering() == 0.2
    mcl.seed_in_region(Region("office_3", L_SHAPE))
    assert mcl._tempering() == 0.9
    mcl.anchor(Pose2D(2.0, 2.0, 0.0), np.diag([0.01, 0.01, 0.01]))
    assert mcl._tempering() == 0.2


def test_seed_keep_draws_that_share_from_the_belief_before_the_seeding() -> None:
    grid = _room()
    opts = MclOptions(global_samples=2000, tracking_samples=150, seed_keep=0.25)
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(6), world_map=grid))
    # a belief converged on one pose outside the L: all the kept samples come from it
    mcl.particles = np.tile([8.0, 4.0, 0.5], (2000, 1))
    mcl.weights = np.full(2000, 1.0 / 2000)
    assert mcl.seed_in_region(Region("office_3", L_SHAPE)) == 2000
    at_belief = np.all(mcl.particles == [8.0, 4.0, 0.5], axis=1)
    assert at_belief.sum() == 500
    assert point_in_polygon(mcl.particles[~at_belief, :2], L_SHAPE).all()
    assert mcl.weights.sum() == pytest.approx(1.0)
