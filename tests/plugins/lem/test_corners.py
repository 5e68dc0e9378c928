import numpy as np
import pytest

from smartloc_lem.corners import CornerOptions, detect_corners, ellipse_axes, scatter, sliding_evr


def test_scatter_is_equation_one_with_divisor_n() -> None:
    rng = np.random.default_rng(1)
    p = rng.normal(size=(50, 2))
    mean, cov = scatter(p)
    assert cov == pytest.approx(np.cov(p.T, bias=True))
    big, small = ellipse_axes(cov)
    assert sorted([float(small), float(big)]) == pytest.approx(np.linalg.eigvalsh(cov))
    assert mean == pytest.approx(p.mean(axis=0))


def test_evr_is_zero_on_a_wall_and_large_at_a_corner() -> None:
    line = np.column_stack([np.linspace(0, 2, 30), np.full(30, 1.0)])
    assert np.allclose(sliding_evr(line, 10), 0.0, atol=1e-12)
    a = np.column_stack([np.linspace(2, 0, 15), np.zeros(15)])
    b = np.column_stack([np.zeros(15), np.linspace(0.15, 2, 15)])
    corner = np.vstack([a, b])
    evr = sliding_evr(corner, 10)
    assert evr.max() > 0.2
    found = detect_corners(corner, CornerOptions())
    assert len(found) == 1
    assert np.hypot(*found[0].mean) < 0.5


def test_few_points_give_nothing() -> None:
    assert len(sliding_evr(np.zeros((3, 2)), 10)) == 0
    assert detect_corners(np.zeros((3, 2)), CornerOptions()) == []
