from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy.spatial import cKDTree

from smartloc.se2 import inverse, transform_points
from smartloc_lem.icp import IcpOptions, icp_localize, icp_register
from smartloc_lem.lemset import reference_scan


def test_register_recovers_a_known_offset() -> None:
    rng = np.random.default_rng(2)
    ref = np.vstack([np.column_stack([np.linspace(0, 4, 800), np.zeros(800)]),
                     np.column_stack([np.zeros(600), np.linspace(0, 3, 600)]),
                     np.column_stack([np.full(600, 4.0), np.linspace(0, 3, 600)])])  # fmt: skip
    truth = np.array([1.5, 1.0, 0.3])
    cur = transform_points(inverse(truth), ref) + rng.normal(0, 0.005, ref.shape)
    start = truth + np.array([0.2, -0.15, 0.1])
    pose, frac, rms = icp_register(
        cur, cKDTree(ref), start[None], IcpOptions(iterations=200, tolerance=1e-7)
    )
    assert pose[0] == pytest.approx(truth, abs=0.02)
    assert frac[0] > 0.95 and rms[0] < 0.05


def test_noise_free_scan_from_a_room_centroid_finds_that_room(
    office_world: Any, office_lemset: Any
) -> None:
    ls = office_lemset
    j = ls.index("E4")
    pose = np.array([*ls.centroids[j], 0.7])
    pts = reference_scan(office_world.shapes.segments, (pose[0], pose[1]), 180, 5.0)
    res = icp_localize(ls, transform_points(inverse(pose), pts))
    assert res.best == j
    assert res.score[j] > 0.95
    assert (res.pose[j, 2] - 0.7 + np.pi) % (2 * np.pi) - np.pi == pytest.approx(0.0, abs=0.05)


def test_no_points_score_zero(office_lemset: Any) -> None:
    res = icp_localize(office_lemset, np.zeros((0, 2)))
    assert np.all(res.score == 0.0)
