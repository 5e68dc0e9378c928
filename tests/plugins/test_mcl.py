"""The Monte Carlo localizer on synthetic maps whose truth is known exactly."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import PluginError
from smartloc.hookspecs import Localizer, SetupContext
from smartloc.io.records import LaserScan
from smartloc.maps.grid import OccupancyGrid
from smartloc.maps.raycast import make_raycaster
from smartloc.se2 import Pose2D, between, compose
from smartloc.sources import Frame
from smartloc_mcl import MclOptions, MonteCarloLocalizer, beam_subset
from smartloc_mcl.motion import sample_odometry_motion
from smartloc_mcl.options import MotionNoise
from smartloc_mcl.resample import kld_sample_count, low_variance_resample


def _room() -> OccupancyGrid:
    """A 10 m x 6 m room at 5 cm with an L-shaped notch and a pillar: no symmetry."""
    occ = np.zeros((120, 200), dtype=bool)
    occ[0, :] = occ[-1, :] = True
    occ[:, 0] = occ[:, -1] = True
    occ[80:, 140:] = True  # notch in the top-right corner
    occ[30:40, 50:60] = True  # pillar
    return OccupancyGrid.from_masks(occ, 0.05)


def _scan(grid: OccupancyGrid, pose: np.ndarray, rng: np.random.Generator) -> LaserScan:
    angles = -math.pi / 2 + math.pi / 180 * np.arange(181)
    exact = make_raycaster(grid, "exact").ranges(pose[None, :], angles, 30.0)[0]
    ranges = exact + rng.normal(0.0, 0.01, exact.shape)
    return LaserScan(
        timestamp=0.0,
        ranges=ranges.astype(np.float64),
        angle_min=-math.pi / 2,
        angle_increment=math.pi / 180,
        max_range=30.0,
    )


def _drive(mcl: MonteCarloLocalizer, grid, start, steps, rng):
    """Drive a circle of 1.5 m radius (clear of the walls) with 5 % odometry noise."""
    truth = np.array(start, dtype=float)
    step = np.array([0.15, 0.0, 0.1])
    errors = []
    for _ in range(steps):
        noisy = step * (1 + rng.normal(0, 0.05, 3))
        mcl.predict(Pose2D.from_array(noisy), Frame(time=0.0, odometry=Pose2D(0, 0, 0)))
        truth = compose(truth, step)
        mcl.update(_scan(grid, truth, rng), grid)
        e = mcl.estimate()
        errors.append(math.hypot(e.pose.x - truth[0], e.pose.y - truth[1]))
    return np.array(errors), mcl.estimate()


@pytest.mark.parametrize("model", ["risf", "risf_asf", "likelihood_field"])
def test_tracking_stays_within_a_few_centimetres(model):
    grid = _room()
    rng = np.random.default_rng(5)
    start = (5.0, 1.5, 0.0)
    opts = MclOptions(sensor_model=model, initial_pose=start, tracking_samples=300)
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(1), world_map=grid))
    assert isinstance(mcl, Localizer)
    errors, est = _drive(mcl, grid, start, 25, rng)
    assert np.median(errors) < 0.05
    assert errors.max() < 0.2
    assert est.figures["reliability"] > 0.9
    assert est.figures["v_s_mm2"] < 3e7


def test_global_localization_converges_from_uniform_samples():
    grid = _room()
    rng = np.random.default_rng(11)
    opts = MclOptions(sensor_model="risf", global_samples=3000)
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(2), world_map=grid))
    first = mcl.estimate()
    # v(s) of samples spread uniformly over a 10 x 6 m room: (10000² + 6000²)/12 mm² minus walls
    assert 0.6 * (1e8 + 3.6e7) / 12 < first.figures["v_s_mm2"] < 1.1 * (1e8 + 3.6e7) / 12
    errors, est = _drive(mcl, grid, (5.0, 1.5, 0.0), 30, rng)
    assert errors[-5:].max() < 0.15
    assert est.figures["v_s_mm2"] < 3e7  # the paper's LocSucc spread threshold


def test_same_seed_same_samples_and_different_seed_different():
    grid = _room()

    def run(seed):
        mcl = MonteCarloLocalizer(
            MclOptions(global_samples=200),
            SetupContext(rng=np.random.default_rng(seed), world_map=grid),
        )
        mcl.predict(Pose2D(0.1, 0.0, 0.0), Frame(time=0.0, odometry=Pose2D(0, 0, 0)))
        mcl.update(_scan(grid, np.array([2.0, 2.0, 0.0]), np.random.default_rng(0)), grid)
        return mcl.estimate().samples

    assert np.array_equal(run(7), run(7))
    assert not np.array_equal(run(7), run(8))


def test_sample_modes_grow_and_shrink_the_set():
    grid = _room()
    opts = MclOptions(global_samples=800, tracking_samples=200, initial_pose=(3.0, 3.0, 0.0))
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(3), world_map=grid))
    assert len(mcl.particles) == 200
    mcl.set_sample_mode("global")  # a known start pose is kept until a scan was judged
    assert len(mcl.particles) == 200
    mcl.update(_scan(grid, np.array([3.0, 3.0, 0.0]), np.random.default_rng(0)), grid)
    mcl.set_sample_mode("global")
    assert len(mcl.particles) == 800
    assert mcl.weights.sum() == pytest.approx(1.0)
    mcl.set_sample_mode("tracking")
    assert len(mcl.particles) == 200
    mcl.anchor(Pose2D(5.0, 1.0, 0.0), np.diag([0.01, 0.01, 0.001]))
    assert np.abs(mcl.particles[:, 0] - 5.0).max() < 0.6


def test_agreement_at_true_pose_is_high_and_at_a_wrong_pose_low():
    grid = _room()
    mcl = MonteCarloLocalizer(
        MclOptions(initial_pose=(3.0, 3.0, 0.0)),
        SetupContext(rng=np.random.default_rng(0), world_map=grid),
    )
    scan = _scan(grid, np.array([3.0, 3.0, 0.0]), np.random.default_rng(1))
    assert mcl.agreement_at(Pose2D(3.0, 3.0, 0.0), scan) > 0.95
    assert mcl.agreement_at(Pose2D(7.0, 1.5, 2.0), scan) < 0.5


def test_no_map_is_a_plugin_error():
    with pytest.raises(PluginError, match="needs a map"):
        MonteCarloLocalizer(MclOptions(), SetupContext(rng=np.random.default_rng(0)))


def test_motion_model_mean_and_spread():
    rng = np.random.default_rng(0)
    start = np.zeros((20000, 3))
    noise = MotionNoise(
        alpha1=0.0,
        alpha2=0.0,
        alpha3=0.01,
        alpha4=0.0,
        min_translation_std=0.0,
        min_rotation_std=0.0,
    )
    moved = sample_odometry_motion(start, [1.0, 0.0, 0.0], noise, rng)
    assert moved[:, 0].mean() == pytest.approx(1.0, abs=0.005)
    assert moved[:, 0].std() == pytest.approx(0.1, rel=0.05)  # sqrt(alpha3 * 1 m²)
    assert np.abs(moved[:, 2]).max() == 0.0
    back = sample_odometry_motion(start, [-0.5, 0.0, 0.0], MotionNoise(), rng)
    assert back[:, 0].mean() == pytest.approx(-0.5, abs=0.01)  # reversing, not two half turns
    assert np.cos(back[:, 2]).min() > 0.5  # no sample turned round by pi


def test_low_variance_resampling_counts_follow_the_weights():
    w = np.array([0.5, 0.25, 0.125, 0.125])
    idx = low_variance_resample(w, 8, np.random.default_rng(4))
    assert np.bincount(idx, minlength=4).tolist() == [4, 2, 1, 1]


def test_kld_bound_grows_with_occupied_bins_and_beam_subset():
    counts = [kld_sample_count(k, 0.05, 0.99) for k in (2, 10, 100)]
    assert counts == sorted(counts) and counts[0] < counts[-1]
    assert kld_sample_count(1, 0.05, 0.99) == 1
    assert beam_subset(181, 60).size == 60
    assert beam_subset(10, 60).tolist() == list(range(10))
    sub = beam_subset(361, 4)
    assert sub[0] == 0 and sub[-1] == 360
    assert between(np.zeros(3), np.array([1.0, 0.0, 0.0]))[0] == 1.0


def test_refinement_moves_an_offset_estimate_back_to_the_true_pose():
    grid = _room()
    truth = np.array([4.0, 2.5, 0.3])
    start = (4.12, 2.42, 0.3 + math.radians(3.0))  # 14 cm and 3 degrees off
    opts = MclOptions(
        sensor_model="likelihood_field",
        initial_pose=start,
        initial_std=(0.001, 0.001, 0.0005),
        tracking_samples=50,
        refine_steps=(0.05, 1.0),
        likelihood_field={"sigma_hit": 0.1},
    )
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(4), world_map=grid))
    mcl.update(_scan(grid, truth, np.random.default_rng(5)), grid)
    pose = mcl.estimate().pose
    # within a cell of 5 cm (the field is sampled at cell centres)
    assert math.hypot(pose.x - truth[0], pose.y - truth[1]) < 0.05
    assert abs(pose.theta - truth[2]) < math.radians(1.0)
    unrefined = MonteCarloLocalizer(
        opts.model_copy(update={"refine_steps": None}),
        SetupContext(rng=np.random.default_rng(4), world_map=grid),
    )
    unrefined.update(_scan(grid, truth, np.random.default_rng(5)), grid)
    raw = unrefined.estimate().pose
    assert math.hypot(raw.x - truth[0], raw.y - truth[1]) > 0.1


@settings(max_examples=60, deadline=None)
@given(
    st.integers(1, 6),
    st.integers(1, 12),
    st.booleans(),
    st.integers(0, 2**32 - 1),
)
def test_risf_kernel_equals_the_shared_risf(n, b, skip, seed):
    from smartloc.similarity import risf
    from smartloc_mcl.kernels import risf_kernel

    rng = np.random.default_rng(seed)
    max_range = 8.0
    z = rng.uniform(0.0, 9.0, b)
    z[rng.random(b) < 0.2] = np.nan
    z[rng.random(b) < 0.2] = max_range
    zhat = rng.uniform(0.0, 9.0, (n, b))
    zhat[rng.random((n, b)) < 0.3] = max_range
    want_sim, want_count = risf(
        z, zhat, max_range, sigma0=0.03, sigma_per_metre=0.05, skip_max_range=skip
    )
    sim, count = risf_kernel(z, zhat, max_range, 0.03, 0.05, skip)
    np.testing.assert_allclose(sim, want_sim, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(count, want_count)
