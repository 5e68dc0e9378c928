"""Estimate refinement by beam agreement (``smartloc_mcl.refine``) on synthetic maps."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.hookspecs import SetupContext
from smartloc.io.records import LaserScan
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.raycast import make_raycaster
from smartloc.se2 import Pose2D, compose
from smartloc.similarity import agreement_ratio
from smartloc.sources import Frame
from smartloc_mcl import MclOptions, MonteCarloLocalizer
from smartloc_mcl.refine import AgreementRefiner, RefineOptions, agreement_scores

TRUTH = np.array([4.2, 2.3, 0.35])
OFFSET = np.array([0.25, 0.0, 0.0])  # the CMU robots' laser, 25 cm ahead of the centre


def _room() -> OccupancyGrid:
    """A 10 m x 6 m room at 5 cm with a notch, a pillar and a door recess: no symmetry."""
    occ = np.zeros((120, 200), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[80:, 140:] = True  # notch in the top-right corner
    occ[30:40, 50:60] = True  # pillar
    occ[0:3, 100:112] = False  # door recess in the bottom wall
    occ[0, 100:112] = True
    return OccupancyGrid.from_masks(occ, 0.05)


GRID = _room()
CASTER = make_raycaster(GRID, "exact")


def _scan(pose: npt.NDArray[np.float64], rng: np.random.Generator) -> LaserScan:
    """180 beams at -89.5 + i degrees from the laser of a robot at ``pose``, 1 cm noise."""
    angles = np.radians(-89.5 + np.arange(180))
    laser = compose(pose, OFFSET)
    exact = CASTER.ranges(laser[None, :], angles, 30.0)[0].astype(np.float64)
    return LaserScan(
        timestamp=0.0,
        ranges=exact + rng.normal(0.0, 0.01, exact.shape),
        angle_min=float(angles[0]),
        angle_increment=math.radians(1.0),
        max_range=30.0,
        laser_offset=Pose2D(*OFFSET),
    )


def _agreement(pose: npt.NDArray[np.float64], scan: LaserScan) -> float:
    zh = CASTER.ranges(compose(pose, OFFSET)[None, :], scan.angles, scan.max_range)[0]
    return agreement_ratio(scan.ranges, zh.astype(np.float64), scan.max_range, 0.1)


def _refiner(**kw: object) -> AgreementRefiner:
    return AgreementRefiner(GRID, CASTER, RefineOptions(method="agreement", **kw))  # type: ignore[arg-type]


def test_off_by_default() -> None:
    assert not MclOptions().refine.enabled
    assert RefineOptions(method="agreement").enabled


def test_an_even_lattice_is_refused_with_the_fix() -> None:
    with pytest.raises(ValueError, match="must be odd"):
        RefineOptions(method="agreement", grid=6)


def test_the_score_counts_agreeing_beams_first() -> None:
    z = np.array([1.0, 2.0, 3.0, 4.0])
    zhat = np.array([[1.0, 2.0, 9.0, 9.0], [1.09, 2.19, 3.29, 9.0]])
    scores = agreement_scores(z, zhat, 0.1)
    assert math.floor(scores[0]) == 2
    assert math.floor(scores[1]) == 3  # three beams, each barely agreeing, beat two exact ones
    assert scores[1] > scores[0]


@pytest.mark.parametrize(
    "error", [(0.15, -0.1, 2.0), (-0.2, 0.05, -2.5), (0.0, 0.2, 0.0), (0.1, 0.1, 1.5)]
)
def test_a_perturbed_pose_moves_back_to_the_truth(error: tuple[float, float, float]) -> None:
    scan = _scan(TRUTH, np.random.default_rng(3))
    start = TRUTH + np.array([error[0], error[1], math.radians(error[2])])
    result = _refiner().refine(start, scan.ranges, scan.angles, OFFSET, 30.0, 0.1)
    assert math.hypot(*(result.pose[:2] - TRUTH[:2])) < 0.03
    assert abs(result.pose[2] - TRUTH[2]) < math.radians(0.5)
    assert result.agreement_after >= 0.97
    assert _agreement(result.pose, scan) >= _agreement(start, scan)
    # With a tight tolerance the perturbed pose loses beams and the refinement wins them back.
    tight = _refiner().refine(start, scan.ranges, scan.angles, OFFSET, 30.0, 0.02)
    assert tight.agreement_after > tight.agreement_before
    assert math.hypot(*(tight.pose[:2] - TRUTH[:2])) < 0.03


def test_a_pose_at_the_truth_stays() -> None:
    scan = _scan(TRUTH, np.random.default_rng(4))
    result = _refiner().refine(TRUTH, scan.ranges, scan.angles, OFFSET, 30.0, 0.1)
    assert math.hypot(*(result.pose[:2] - TRUTH[:2])) < 0.02
    assert result.agreement_after >= result.agreement_before


@settings(max_examples=40, deadline=None)
@given(
    x=st.floats(0.3, 9.7),
    y=st.floats(0.3, 5.7),
    theta=st.floats(-math.pi, math.pi),
    dx=st.floats(-0.3, 0.3),
    dy=st.floats(-0.3, 0.3),
    dth=st.floats(-0.06, 0.06),
    seed=st.integers(0, 2**16),
)
def test_never_worse_never_far_never_outside_free_space(
    x: float, y: float, theta: float, dx: float, dy: float, dth: float, seed: int
) -> None:
    truth = np.array([x, y, theta])
    cell = GRID.world_to_cell(truth[:2])
    if not GRID.free[int(cell[0]), int(cell[1])]:
        return
    scan = _scan(truth, np.random.default_rng(seed))
    start = truth + np.array([dx, dy, dth])
    options = RefineOptions(method="agreement")
    result = AgreementRefiner(GRID, CASTER, options).refine(
        start, scan.ranges, scan.angles, OFFSET, 30.0, 0.1
    )
    assert result.agreement_after >= result.agreement_before
    assert math.hypot(*(result.pose[:2] - start[:2])) <= options.radius_m + 1e-9
    turn = math.remainder(result.pose[2] - start[2], 2 * math.pi)
    assert abs(turn) <= math.radians(options.radius_deg) + 1e-9
    moved = not np.allclose(result.pose, start)
    if moved:
        rc = GRID.world_to_cell(result.pose[:2])
        assert GRID.free[int(rc[0]), int(rc[1])]


def test_it_does_not_step_into_a_wall() -> None:
    """A start beside the pillar, the truth behind it: candidates inside it are refused."""
    grid = GRID
    free = grid.free.copy()
    scan = _scan(TRUTH, np.random.default_rng(5))
    # Make the cells around the truth unknown (not free, and blocking beams): the refined
    # pose must not end there even though the scan was taken there.
    values = grid.values.copy()
    rc = grid.world_to_cell(TRUTH[:2])
    values[rc[0] - 2 : rc[0] + 3, rc[1] - 2 : rc[1] + 3] = 50
    blocked = grid.with_values(values)
    refiner = AgreementRefiner(
        blocked, make_raycaster(blocked, "exact"), RefineOptions(method="agreement")
    )
    start = TRUTH + np.array([0.2, 0.0, 0.0])
    result = refiner.refine(start, scan.ranges, scan.angles, OFFSET, 30.0, 0.1)
    end = blocked.world_to_cell(result.pose[:2])
    assert blocked.free[int(end[0]), int(end[1])]
    assert free.any()


def test_it_replays_exactly() -> None:
    scan = _scan(TRUTH, np.random.default_rng(6))
    start = TRUTH + np.array([0.12, -0.08, 0.03])
    a = _refiner().refine(start, scan.ranges, scan.angles, OFFSET, 30.0, 0.1)
    b = _refiner().refine(start, scan.ranges, scan.angles, OFFSET, 30.0, 0.1)
    assert np.array_equal(a.pose, b.pose)
    assert a.agreement_after == b.agreement_after


def test_no_returned_beam_leaves_the_pose() -> None:
    scan = _scan(TRUTH, np.random.default_rng(7))
    ranges = np.full_like(scan.ranges, 30.0)
    result = _refiner().refine(TRUTH, ranges, scan.angles, OFFSET, 30.0, 0.1)
    assert np.array_equal(result.pose, TRUTH)
    assert result.agreement_after == 0.0


def _filter(refine: dict[str, object], seed: int = 1) -> MonteCarloLocalizer:
    start = TRUTH + np.array([0.0, 0.0, 0.0])
    opts = MclOptions(
        sensor_model="likelihood_field",
        initial_pose=(float(start[0]), float(start[1]), float(start[2])),
        tracking_samples=300,
        refine=RefineOptions.model_validate(refine),
    )
    return MonteCarloLocalizer(
        opts,
        SetupContext(rng=np.random.default_rng(seed), world_map=GRID, laser_offset=Pose2D(*OFFSET)),
    )


def _step(mcl: MonteCarloLocalizer, seed: int) -> None:
    rng = np.random.default_rng(seed)
    mcl.predict(Pose2D(0.0, 0.0, 0.0), Frame(time=0.0, odometry=Pose2D(0, 0, 0)))
    mcl.update(_scan(TRUTH, rng), GRID)


@pytest.mark.parametrize("reliability_at", ["filter", "published"])
def test_the_filter_publishes_the_refined_pose(reliability_at: str) -> None:
    mcl = _filter({"method": "agreement", "reliability_at": reliability_at})
    plain = _filter({})
    for k in range(3):
        _step(mcl, k)
        _step(plain, k)
    refined, own = mcl.estimate(), plain.estimate()
    # The samples are the same draws: the refinement only moves the published pose.
    assert np.array_equal(refined.samples, own.samples)
    f = refined.figures
    assert f["reliability_published"] >= own.figures["reliability"] - 1e-9
    expected = (
        f["reliability_published"] if reliability_at == "published" else own.figures["reliability"]
    )
    assert f["reliability"] == pytest.approx(expected)
    assert f["refine_shift_m"] <= 0.3 + 1e-9
    assert math.hypot(refined.pose.x - TRUTH[0], refined.pose.y - TRUTH[1]) < 0.05


def test_shifted_samples_follow_the_correction() -> None:
    mcl = _filter({"method": "agreement", "shift_samples": True})
    _step(mcl, 0)
    before = mcl.estimate()
    assert np.isfinite(before.samples).all()
    # The filter's own mean moves with the samples onto the refined pose's side.
    mean = np.average(before.samples[:, :2], axis=0, weights=before.weights)
    assert math.hypot(*(mean - TRUTH[:2])) < 0.1


def test_a_refined_filter_replays_exactly() -> None:
    def run() -> npt.NDArray[np.float64]:
        mcl = _filter({"method": "agreement"}, seed=9)
        for k in range(3):
            _step(mcl, k)
        return np.asarray(mcl.estimate().pose, dtype=np.float64)

    assert np.array_equal(run(), run())
