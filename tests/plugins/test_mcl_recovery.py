"""MCL recovery from a wrong belief: augmented-MCL start, regime switch mass, doubt injection.

The synthetic room of ``test_mcl`` (no symmetry, exact ray casting) gives the truth; every
run is seeded, so each assertion is about one exact replay.
"""

import math

import numpy as np
import pytest

from smartloc.errors import PluginError
from smartloc.hookspecs import SetupContext
from smartloc.se2 import Pose2D
from smartloc_mcl import MclOptions, MonteCarloLocalizer
from tests.plugins.test_mcl import _drive, _room, _scan

TRUTH = np.array([5.0, 1.5, 0.0])
WRONG = Pose2D(2.0, 4.5, 1.0)


def _field(**kw: object) -> MclOptions:
    return MclOptions.model_validate({"sensor_model": "likelihood_field", **kw})


def _stuck(opts: MclOptions, seed: int) -> MonteCarloLocalizer:
    """A global-mode filter whose belief sits at WRONG (all but a few samples there)."""
    grid = _room()
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(seed), world_map=grid))
    mcl.anchor(WRONG, np.diag([0.01, 0.01, 0.001]))
    mcl.set_sample_mode("global")
    return mcl


def test_augmented_mcl_injects_from_the_first_match_drop():
    grid = _room()
    opts = _field(
        initial_pose=tuple(TRUTH),
        tracking_samples=300,
        alpha_slow=0.01,
        alpha_fast=0.3,
        resample_threshold=1.0,  # resample at every update, so injection shows at once
    )
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(2), world_map=grid))
    mcl.update(_scan(grid, TRUTH, np.random.default_rng(3)), grid)
    near = np.hypot(*(mcl.particles[:, :2] - TRUTH[:2]).T)
    assert near.max() < 1.0  # a good first match: nothing injected
    # carried away: the scan now comes from elsewhere; the short-term average drops below the
    # long-term one at once (both started at the first match, not at 0)
    mcl.update(_scan(grid, np.array([8.5, 4.0, 2.5]), np.random.default_rng(4)), grid)
    far = np.hypot(*(mcl.particles[:, :2] - TRUTH[:2]).T) > 1.0
    assert far.sum() > 0.05 * len(far)
    # the estimate still describes the weighted belief after the measurement, not the
    # uniform samples prepared for the next cycle
    est = mcl.estimate()
    assert est.figures["v_s_m2"] < 0.5
    assert len(est.samples) == 300


@pytest.mark.parametrize(("keep", "want"), [(None, 300 / 2000), (0.9, 0.9)])
def test_switch_to_global_keeps_the_configured_mass(keep, want):
    grid = _room()
    opts = _field(
        initial_pose=tuple(TRUTH),
        tracking_samples=300,
        global_samples=2000,
        global_switch_keep=keep,
    )
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(5), world_map=grid))
    mcl.update(_scan(grid, TRUTH, np.random.default_rng(6)), grid)
    mcl.set_sample_mode("global")
    assert len(mcl.weights) == 2000
    assert mcl.weights[:300].sum() == pytest.approx(want)
    assert mcl.weights.sum() == pytest.approx(1.0)


def test_doubt_injection_gets_a_converged_wrong_belief_out():
    common = {
        "global_samples": 310,
        "tracking_samples": 300,
        "global_switch_keep": 0.999,
        "global_tempering": 0.2,
        "global_injection": 0.0,  # doubt alone
        "likelihood_field": {"sigma_hit": 0.2},
    }

    def final_error(doubt: float) -> tuple[float, float]:
        mcl = _stuck(_field(doubt_injection=doubt, doubt_reliability=0.6, **common), 7)
        errors, est = _drive(mcl, _room(), tuple(TRUTH), 40, np.random.default_rng(8))
        return float(errors[-1]), est.figures["doubted"]

    stuck, _ = final_error(0.0)
    freed, doubted = final_error(0.5)
    assert stuck > 1.0  # without injection the ten uniform samples never find the truth
    assert freed < 0.3  # doubting the refused fit redraws half the samples every update
    assert doubted == 0.0  # and the doubt ends once the belief agrees with the scan


def test_doubt_leaves_a_right_belief_alone():
    opts = _field(global_samples=2000, doubt_injection=0.5, doubt_reliability=0.6)
    grid = _room()
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(9), world_map=grid))
    mcl.anchor(Pose2D(*TRUTH), np.diag([0.0025, 0.0025, 0.0005]))
    mcl.set_sample_mode("global")
    mcl.update(_scan(grid, TRUTH, np.random.default_rng(10)), grid)
    est = mcl.estimate()
    assert est.figures["reliability"] > 0.9
    assert est.figures["doubted"] == 0.0
    assert math.hypot(est.pose.x - TRUTH[0], est.pose.y - TRUTH[1]) < 0.1


def test_doubt_options_are_validated():
    with pytest.raises(ValueError, match="doubt_injection"):
        _field(doubt_injection=1.5)
    with pytest.raises(ValueError, match="global_switch_keep"):
        _field(global_switch_keep=1.0)


def test_scored_injection_lands_where_the_scan_fits():
    grid = _room()
    scan = _scan(grid, TRUTH, np.random.default_rng(11))

    def injected(candidates: int) -> np.ndarray:
        opts = _field(global_samples=2000, injection_candidates=candidates)
        mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(12), world_map=grid))
        mcl.update(scan, grid)
        return mcl.injected_samples(1000)

    def near_truth(samples: np.ndarray) -> float:
        dist = np.hypot(*(samples[:, :2] - TRUTH[:2]).T)
        turn = np.abs(np.angle(np.exp(1j * (samples[:, 2] - TRUTH[2]))))
        return float(np.mean((dist < 0.5) & (turn < math.radians(20))))

    plain, scored = injected(1), injected(20)
    assert len(scored) == 1000
    rc = grid.world_to_cell(scored[:, :2])
    assert grid.free[rc[:, 0], rc[:, 1]].all()
    # uniform: about 0.8 m² x 40° of the room's ~52 m² x 360° (~0.2 %); scored: many times more
    assert near_truth(plain) < 0.01
    assert near_truth(scored) > 10 * max(near_truth(plain), 0.001)


def test_scored_injection_needs_the_likelihood_field():
    with pytest.raises(PluginError, match="injection_candidates"):
        MonteCarloLocalizer(
            MclOptions(sensor_model="risf", injection_candidates=5),
            SetupContext(rng=np.random.default_rng(0), world_map=_room()),
        )


@pytest.mark.parametrize(("doubt_at", "want"), [("estimate", 1.0), ("best", 0.0)])
def test_doubt_at_the_best_sample_spares_a_belief_whose_best_mode_fits(doubt_at, want):
    grid = _room()
    opts = _field(
        global_samples=600,
        doubt_injection=0.5,
        doubt_reliability=0.6,
        doubt_spread_m2=1000.0,
        doubt_at=doubt_at,
        global_tempering=1e-4,  # both modes keep about half the mass after the update
    )
    mcl = MonteCarloLocalizer(opts, SetupContext(rng=np.random.default_rng(13), world_map=grid))
    rng = np.random.default_rng(14)
    right = TRUTH + rng.normal(0.0, 1.0, (300, 3)) * [0.03, 0.03, 0.01]
    wrong = np.asarray(WRONG) + rng.normal(0.0, 1.0, (300, 3)) * [0.03, 0.03, 0.01]
    mcl.particles = np.vstack([right, wrong])
    mcl.weights = np.full(600, 1.0 / 600)
    mcl.update(_scan(grid, TRUTH, np.random.default_rng(15)), grid)
    est = mcl.estimate()
    # the mean lies between the two modes: the published estimate fits nothing
    assert est.figures["reliability"] < 0.6
    assert est.figures["doubted"] == want
