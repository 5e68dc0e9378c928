"""Dead reckoning: SE(2) composition and covariance growth against Monte Carlo sampling."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from smartloc.se2 import Pose2D, compose
from smartloc_dead_reckoning import (
    DeadReckoning,
    DeadReckoningOptions,
    decompose_motion,
    propagate,
)


def test_decompose_motion_round_trips() -> None:
    rot1, trans, rot2 = decompose_motion((1.0, 1.0, 0.5))
    assert rot1 == pytest.approx(math.pi / 4)
    assert trans == pytest.approx(math.sqrt(2))
    assert rot2 == pytest.approx(0.5 - math.pi / 4)
    assert decompose_motion((0.0, 0.0, 0.3)) == (0.0, 0.0, pytest.approx(0.3))


def test_pose_follows_se2_composition() -> None:
    pose, _ = propagate((1.0, 2.0, 0.3), np.zeros((3, 3)), (0.5, -0.1, 0.2), (0, 0, 0, 0))
    np.testing.assert_allclose(pose, compose([1.0, 2.0, 0.3], [0.5, -0.1, 0.2]))


def test_zero_noise_and_zero_motion_keep_the_covariance() -> None:
    cov = np.diag([0.1, 0.2, 0.05])
    _, out = propagate((0, 0, 0), cov, (0, 0, 0), (0.1, 0.1, 0.1, 0.1))
    np.testing.assert_allclose(out, cov)


def test_covariance_matches_monte_carlo_sampling_of_the_noise_model() -> None:
    """Independent truth: sample the odometry motion model (Probabilistic Robotics, Table 5.6)."""
    alphas = (0.02, 0.01, 0.02, 0.01)
    rng = np.random.default_rng(42)
    n = 40000
    motions = [(0.3, 0.05, 0.1), (0.25, 0.0, -0.15), (0.4, -0.02, 0.05)]
    pose, cov = Pose2D(0.0, 0.0, 0.2), np.diag([1e-4, 1e-4, 1e-4])
    samples = rng.multivariate_normal(np.asarray(pose), cov, size=n)
    a1, a2, a3, a4 = alphas
    for m in motions:
        pose, cov = propagate(pose, cov, m, alphas)
        rot1, trans, rot2 = decompose_motion(m)
        r1 = rot1 + rng.normal(0, 1, n) * math.sqrt(a1 * rot1**2 + a2 * trans**2)
        tr = trans + rng.normal(0, 1, n) * math.sqrt(a3 * trans**2 + a4 * (rot1**2 + rot2**2))
        r2 = rot2 + rng.normal(0, 1, n) * math.sqrt(a1 * rot2**2 + a2 * trans**2)
        h = samples[:, 2] + r1
        samples = np.stack(
            [samples[:, 0] + tr * np.cos(h), samples[:, 1] + tr * np.sin(h), h + r2], axis=1
        )
    empirical = np.cov(samples.T)
    np.testing.assert_allclose(np.diag(cov), np.diag(empirical), rtol=0.08)
    np.testing.assert_allclose(
        cov[0, 1], empirical[0, 1], atol=0.1 * math.sqrt(cov[0, 0] * cov[1, 1])
    )
    np.testing.assert_allclose(samples.mean(axis=0), np.asarray(pose), atol=0.01)


def test_localizer_grows_covariance_and_restarts_at_an_anchor() -> None:
    dr = DeadReckoning(DeadReckoningOptions(initial_sigma=(0.01, 0.01, 0.01)))
    traces = []
    for _ in range(5):
        dr.predict(Pose2D(0.2, 0.0, 0.05), frame=None)  # type: ignore[arg-type]
        traces.append(float(np.trace(dr.estimate().covariance)))
    assert all(b > a for a, b in itertools.pairwise(traces))
    assert dr.estimate().figures["dr_travel_m"] == pytest.approx(1.0)
    dr.anchor(Pose2D(5.0, 5.0, 0.0), np.eye(3) * 0.001)
    est = dr.estimate()
    assert est.pose == Pose2D(5.0, 5.0, 0.0)
    assert est.figures["dr_travel_m"] == 0.0
    np.testing.assert_allclose(est.covariance, np.eye(3) * 0.001)


def test_options_reject_negative_alphas() -> None:
    with pytest.raises(ValueError, match="alpha1"):
        DeadReckoningOptions(alpha1=-1)
