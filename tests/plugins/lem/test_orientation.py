import math

import numpy as np

from smartloc_lem.orientation import (
    OrientationOptions,
    direction_probability,
    evr_vectors,
    similarity,
)

OPTS = OrientationOptions()


def _room(w: float, h: float, step: float = 0.05) -> np.ndarray:
    xs = np.arange(-w / 2, w / 2, step)
    ys = np.arange(-h / 2, h / 2, step)
    return np.vstack(
        [
            np.column_stack([xs, np.full_like(xs, -h / 2)]),
            np.column_stack([np.full_like(ys, w / 2), ys]),
            np.column_stack([xs[::-1], np.full_like(xs, h / 2)]),
            np.column_stack([np.full_like(ys, -w / 2), ys[::-1]]),
        ]
    )


def test_four_vectors_with_corner_peaks() -> None:
    vecs = evr_vectors(_room(4.0, 3.0), OPTS)
    assert len(vecs) == 4
    assert all(len(v) > 10 for v in vecs)
    # straight walls give ~0, the corners stand out
    assert all(v.max() > 0.02 and np.median(v) < 0.01 for v in vecs)


def test_same_room_scores_one_other_room_lower() -> None:
    room = _room(4.0, 3.0)
    target = [evr_vectors(room, OPTS), evr_vectors(_room(1.6, 6.0), OPTS)]
    turned = room @ np.array([[0.0, 1.0], [-1.0, 0.0]])  # 90 degrees
    p = direction_probability(evr_vectors(turned, OPTS), target, OPTS)
    assert p[0] == 1.0
    assert p[1] < p[0]


def test_similarity_damps_length_mismatch() -> None:
    a = np.sin(np.linspace(0, 3, 40))
    assert similarity(a, a, 1.0) == 1.0
    assert math.isclose(similarity(a, a[:20], 1.0), math.exp(-0.5), rel_tol=1e-9)
    assert similarity(a[:2], a, 1.0) == 0.0
