import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc_lem.rpt import ncc, ring_index, ring_profile, rpt_probability
from smartloc_lem.template import Features, TemplateOptions, rasterize

OPTS = TemplateOptions(size=64, cell_m=0.1)
SQUARE = [
    [-1.0, -1.0, 0.2, 1.0, -1.0, 0.2],
    [1.0, -1.0, 0.2, 1.0, 1.5, 0.2],
    [1.0, 1.5, 0.2, -1.0, 1.5, 0.2],
    [-1.0, 1.5, 0.2, -1.0, -1.0, 0.2],
]


def test_ncc_matches_numpy_corrcoef() -> None:
    rng = np.random.default_rng(3)
    a, b = rng.random(20), rng.random(20)
    assert float(ncc(a, b)) == pytest.approx(np.corrcoef(a, b)[0, 1])
    assert float(ncc(a, 3 * a + 1)) == pytest.approx(1.0)
    assert float(ncc(a, np.ones(20))) == 0.0


def test_ring_counts_cover_the_inscribed_disc() -> None:
    ring, counts = ring_index(64)
    assert counts.sum() == np.count_nonzero(ring >= 0)
    # the cells with ring < 32 fill a disc of radius 32 cells
    assert np.count_nonzero((ring >= 0) & (ring < 32)) == pytest.approx(math.pi * 32**2, rel=0.02)


def test_a_full_template_has_duty_ratio_one() -> None:
    full = np.ones((64, 64), dtype=bool)
    assert np.allclose(ring_profile(full), 1.0)


@settings(max_examples=20, deadline=None)
@given(st.floats(0.0, 2 * math.pi))
def test_ring_projection_is_rotation_invariant(angle: float) -> None:
    f = Features([], SQUARE)
    base = ring_profile(rasterize(f, OPTS, centre=(0.0, 0.25)))
    turned = ring_profile(rasterize(f, OPTS, centre=(0.0, 0.25), angle=angle))
    assert float(rpt_probability(base, turned[None, :])[0]) > 0.97


def test_rpt_prefers_the_same_shape() -> None:
    f = Features([], SQUARE)
    small = Features([], (np.array(SQUARE) * [0.5, 0.5, 1, 0.5, 0.5, 1]).tolist())
    cur = ring_profile(rasterize(f, OPTS, centre=(0.0, 0.25), angle=0.7))
    targets = np.stack(
        [
            ring_profile(rasterize(small, OPTS, centre=(0.0, 0.125))),
            ring_profile(rasterize(f, OPTS, centre=(0.0, 0.25))),
        ]
    )
    p = rpt_probability(cur, targets)
    assert p[1] > p[0]
    assert np.all((p >= 0) & (p <= 1))
