"""``cast_rays_from``: rays each from its own point, bit for bit what ``cast_rays`` gives.

A sonar ring whose sonars sit at different mounting points (a Pioneer's) used to cost one
``cast_rays`` call per mount; it is now one call. The results must not change by one bit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.bench.sim import PIONEER_P3DX_MM_DEG as PIONEER_MM_DEG
from smartloc.se2 import Pose2D
from smartloc.sim.geometry import Shapes, cast_rays, cast_rays_from, cast_rays_reference
from smartloc.sim.sensors import SonarOptions, simulate_sonar
from smartloc.sim.world import load_world


@pytest.fixture(scope="module")
def hall_shapes() -> Shapes:
    """The exhibition hall: segments, arcs and round obstacles."""
    shapes = load_world("exhibition_hall").shapes
    assert len(shapes.segments) and len(shapes.arcs) and len(shapes.discs)
    return shapes


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def test_random_rays_from_many_origins_equal_one_call_per_origin(hall_shapes: Shapes) -> None:
    rng = np.random.default_rng(7)
    xmin, ymin, xmax, ymax = hall_shapes.bounds()
    n = 4000
    origins = np.column_stack([rng.uniform(xmin, xmax, n), rng.uniform(ymin, ymax, n)])
    angles = rng.uniform(-3 * math.pi, 3 * math.pi, n)
    people = np.column_stack(
        [rng.uniform(xmin, xmax, 25), rng.uniform(ymin, ymax, 25), np.full(25, 0.25)]
    )
    ranges, cos = cast_rays_from(origins, angles, hall_shapes, 30.0, people)
    one_r = np.empty(n)
    one_c = np.empty(n)
    for b in range(n):
        r, c = cast_rays(tuple(origins[b]), angles[b : b + 1], hall_shapes, 30.0, people)
        one_r[b], one_c[b] = r[0], c[0]
    assert _same_bits(ranges, one_r) and _same_bits(cos, one_c)
    # and they are the right ranges (the numpy reference, to rounding)
    ref = np.array(
        [
            cast_rays_reference(tuple(origins[b]), angles[b : b + 1], hall_shapes, 30.0, people)[0]
            for b in range(0, n, 10)
        ]
    )
    np.testing.assert_allclose(ranges[::10], ref, rtol=0, atol=1e-9)
    assert np.any(ranges < 30.0) and np.any(ranges == 0.0)  # hits, and origins inside a disc


@settings(max_examples=60, deadline=None)
@given(
    x=st.floats(-5, 60, allow_nan=False),
    y=st.floats(-5, 20, allow_nan=False),
    beams=st.integers(1, 40),
    seed=st.integers(0, 2**31 - 1),
)
def test_one_origin_repeated_equals_cast_rays(
    hall_shapes: Shapes, x: float, y: float, beams: int, seed: int
) -> None:
    angles = np.random.default_rng(seed).uniform(-math.pi, math.pi, beams)
    origins = np.tile([x, y], (beams, 1))
    got = cast_rays_from(origins, angles, hall_shapes, 12.0)
    want = cast_rays((x, y), angles, hall_shapes, 12.0)
    assert _same_bits(got[0], want[0]) and _same_bits(got[1], want[1])


def test_origins_must_match_the_angles(hall_shapes: Shapes) -> None:
    with pytest.raises(ValueError, match=r"origins must be \(3, 2\), one per angle"):
        cast_rays_from(np.zeros((2, 2)), np.zeros(3), hall_shapes, 5.0)
    empty = cast_rays_from(np.zeros((0, 2)), np.zeros(0), hall_shapes, 5.0)
    assert empty[0].shape == (0,) and empty[1].shape == (0,)


def _per_mount_sonar(
    options: SonarOptions,
    pose: Pose2D,
    shapes: Shapes,
    people: np.ndarray,
    rng: np.random.Generator,
) -> np.ndarray:
    """The ring as it was simulated before: one cast_rays call per mount."""
    m = options.mount_poses()
    n, k = m.shape[0], options.rays_per_cone
    half = math.radians(options.cone_deg) / 2
    spread = np.linspace(-half, half, k) if k > 1 else np.zeros(1)
    angles = (m[:, 2][:, None] + spread[None, :]).ravel() + pose.theta
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    ox = pose.x + c * m[:, 0] - s * m[:, 1]
    oy = pose.y + s * m[:, 0] + c * m[:, 1]
    rng_true = np.empty(n * k)
    cos_inc = np.empty(n * k)
    for i in range(n):
        part = slice(i * k, (i + 1) * k)
        rng_true[part], cos_inc[part] = cast_rays(
            (float(ox[i]), float(oy[i])), angles[part], shapes, options.max_range_m, people
        )
    specular = cos_inc < math.cos(math.radians(options.specular_deg))
    usable = np.where(specular | (rng_true >= options.max_range_m), np.inf, rng_true)
    nearest = usable.reshape(n, k).min(axis=1)
    noise = rng.standard_normal(n) * options.range_noise_m
    top = options.max_range_m
    out = np.where(np.isfinite(nearest), np.clip(nearest + noise, 0.0, top), top)
    return np.asarray(out, dtype=np.float64)


def test_a_pioneer_ring_reads_the_same_as_one_call_per_mount(hall_shapes: Shapes) -> None:
    options = SonarOptions(
        mounts=[{"x_m": x / 1000, "y_m": y / 1000, "theta_deg": d} for x, y, d in PIONEER_MM_DEG]
    )
    rng = np.random.default_rng(3)
    xmin, ymin, xmax, ymax = hall_shapes.bounds()
    people = np.column_stack(
        [rng.uniform(xmin, xmax, 20), rng.uniform(ymin, ymax, 20), np.full(20, 0.25)]
    )
    for trial in range(60):
        pose = Pose2D(
            float(rng.uniform(xmin, xmax)),
            float(rng.uniform(ymin, ymax)),
            float(rng.uniform(-math.pi, math.pi)),
        )
        got = simulate_sonar(options, pose, hall_shapes, people, np.random.default_rng(trial))
        want = _per_mount_sonar(options, pose, hall_shapes, people, np.random.default_rng(trial))
        assert _same_bits(got, want), trial
