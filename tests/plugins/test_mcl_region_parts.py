"""MCL seeded in a region with weighted parts (LEM's posterior) and by scored candidates."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import PluginError
from smartloc.hookspecs import Region, SetupContext
from smartloc.io.records import LaserScan
from smartloc.maps.grid import OccupancyGrid
from smartloc.sim.geometry import point_in_polygon
from smartloc_mcl import MclOptions, MonteCarloLocalizer
from smartloc_mcl.region import WeightedRegions, region_parts, uniform_in_parts

#: Three rooms of a 10 m x 6 m floor (free space, no walls between them: only the parts count).
WEST = np.array([[0.5, 0.5], [3.0, 0.5], [3.0, 5.5], [0.5, 5.5]])
MIDDLE = np.array([[3.5, 0.5], [6.0, 0.5], [6.0, 5.5], [3.5, 5.5]])
EAST = np.array([[6.5, 0.5], [9.5, 0.5], [9.5, 5.5], [6.5, 5.5]])


@dataclass(frozen=True, eq=False)
class _Posterior(Region):
    """A region with parts, as the ``lem`` localizer publishes with ``region: posterior``."""

    parts: tuple[Region, ...]
    part_weights: npt.NDArray[np.float64]


def _posterior(weights: list[float]) -> _Posterior:
    parts = (Region("west", WEST), Region("middle", MIDDLE), Region("east", EAST))
    return _Posterior("west", WEST, parts=parts, part_weights=np.asarray(weights))


def _floor() -> OccupancyGrid:
    occ = np.zeros((120, 200), dtype=bool)  # 10 m x 6 m at 5 cm
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[60:64, 20:40] = True  # a wall piece in the west room: a scan tells the rooms apart
    return OccupancyGrid.from_masks(occ, 0.05)


def _shares(xy: np.ndarray) -> list[float]:
    return [float(point_in_polygon(xy, p).mean()) for p in (WEST, MIDDLE, EAST)]


def test_a_plain_region_is_one_part_of_weight_one() -> None:
    polygons, weights = region_parts(Region("west", WEST))
    assert len(polygons) == 1 and np.array_equal(polygons[0], WEST)
    assert weights.tolist() == [1.0]
    assert not isinstance(Region("west", WEST), WeightedRegions)


def test_weighted_parts_are_normalised_and_shared_in_proportion() -> None:
    region = _posterior([0.6, 0.3, 0.1])
    assert isinstance(region, WeightedRegions)
    parts = region_parts(_posterior([6.0, 3.0, 1.0]))
    assert parts[1] == pytest.approx([0.6, 0.3, 0.1])
    poses = uniform_in_parts(parts, 6000, np.random.default_rng(1), _floor())
    assert poses.shape == (6000, 3)
    assert _shares(poses[:, :2]) == pytest.approx([0.6, 0.3, 0.1], abs=0.02)


@pytest.mark.parametrize(
    ("weights", "message"),
    [
        ([0.5, 0.5], "3 parts but 2 part weights"),
        ([1.0, -0.1, 0.1], ">= 0"),
        ([0, 0, 0], "not all 0"),
    ],
)
def test_bad_part_weights_are_clear_plugin_errors(weights: list[float], message: str) -> None:
    with pytest.raises(PluginError, match=message):
        region_parts(_posterior(weights))


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3).filter(lambda w: sum(w) > 1e-3),
    st.integers(1, 300),
    st.integers(0, 2**32 - 1),
)
def test_property_every_sample_lies_in_a_part_of_positive_weight(
    weights: list[float], n: int, seed: int
) -> None:
    poses = uniform_in_parts(region_parts(_posterior(weights)), n, np.random.default_rng(seed))
    assert len(poses) == n
    inside = np.zeros(n, dtype=bool)
    for w, polygon in zip(weights, (WEST, MIDDLE, EAST), strict=True):
        if w > 0:
            inside |= point_in_polygon(poses[:, :2], polygon)
    assert inside.all()
    assert np.all((poses[:, 2] >= -math.pi) & (poses[:, 2] < math.pi))


def test_seed_in_a_posterior_spreads_the_samples_and_the_seeded_injection() -> None:
    opts = MclOptions(
        global_samples=5000,
        sensor_model="likelihood_field",
        global_injection=0.5,
        seeded_injection_share=1.0,
    )
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(2), world_map=_floor()))
    assert mcl.seed_in_region(_posterior([0.7, 0.0, 0.3])) == 5000
    assert _shares(mcl.particles[:, :2]) == pytest.approx([0.7, 0.0, 0.3], abs=0.02)
    assert _shares(mcl.injected_samples(5000)[:, :2]) == pytest.approx([0.7, 0.0, 0.3], abs=0.02)


def test_same_seed_same_seeding() -> None:
    def seeded(seed: int) -> np.ndarray:
        ctx = SetupContext(rng=np.random.default_rng(seed), world_map=_floor())
        mcl = MonteCarloLocalizer(MclOptions(global_samples=400), ctx)
        mcl.seed_in_region(_posterior([0.5, 0.25, 0.25]))
        return mcl.particles

    assert np.array_equal(seeded(7), seeded(7)) and not np.array_equal(seeded(7), seeded(8))


def _scan_at(mcl: MonteCarloLocalizer, pose: np.ndarray) -> LaserScan:
    angles = np.linspace(-math.pi / 2, math.pi / 2, 181)
    ranges = mcl.raycaster.ranges(pose[None, :], angles, 8.0)[0]
    return LaserScan(0.0, np.asarray(ranges), float(angles[0]), float(angles[1] - angles[0]), 8.0)


def test_seed_candidates_put_the_seeded_samples_where_the_latest_scan_fits() -> None:
    truth = np.array([2.0, 1.5, math.pi / 2])  # in the west room, facing the wall piece

    def near_truth(candidates: int) -> float:
        opts = MclOptions(
            global_samples=3000,
            sensor_model="likelihood_field",
            beams=60,
            seed_candidates=candidates,
            global_tempering=0.5,
        )
        ctx = SetupContext(rng=np.random.default_rng(3), world_map=_floor())
        mcl = MonteCarloLocalizer(opts, ctx)
        mcl.update(_scan_at(mcl, truth), None)
        mcl.seed_in_region(_posterior([0.5, 0.5, 0.0]))
        assert len(mcl.particles) == 3000
        d = np.hypot(*(mcl.particles[:, :2] - truth[:2]).T)
        dtheta = np.abs(np.angle(np.exp(1j * (mcl.particles[:, 2] - truth[2]))))
        return float(np.mean((d < 0.5) & (dtheta < 0.5)))

    uniform, scored = near_truth(1), near_truth(20)
    # uniform: ~ (pi 0.5^2 / 25 m^2) x (1 / 2pi) ~ 0.5 %; the scored candidates many times that
    assert uniform < 0.01
    assert scored > 8 * uniform


def test_seed_candidates_need_the_likelihood_field() -> None:
    ctx = SetupContext(rng=np.random.default_rng(0), world_map=_floor())
    with pytest.raises(PluginError, match="seed_candidates > 1"):
        MonteCarloLocalizer(MclOptions(sensor_model="risf", seed_candidates=5), ctx)
