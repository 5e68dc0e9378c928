import math

import numpy as np
import pytest

from smartloc_lem.rpt import ring_profile
from smartloc_lem.template import Features, TemplateOptions, centred_raster, rasterize
from smartloc_lem.twodsm import profiles, two_dsm

OPTS = TemplateOptions(size=64, cell_m=0.1)
K = 72
ANGLES = 2 * np.pi * (np.arange(K) + 1) / K
# an asymmetric room: an L of walls with a short spur
ROOM = Features(
    [],
    [
        [0.0, 0.0, 0.15, 2.5, 0.0, 0.15],
        [0.0, 0.0, 0.15, 0.0, 1.5, 0.15],
        [2.5, 0.0, 0.15, 2.5, 0.6, 0.15],
    ],
)
BOX = Features(
    [],
    [
        [0.0, 0.0, 0.15, 1.0, 0.0, 0.15],
        [1.0, 0.0, 0.15, 1.0, 1.0, 0.15],
        [1.0, 1.0, 0.15, 0.0, 1.0, 0.15],
        [0.0, 1.0, 0.15, 0.0, 0.0, 0.15],
    ],
)


def _target(f: Features) -> tuple[np.ndarray, np.ndarray]:
    _r, centre = centred_raster(f, OPTS, (1.0, 0.5))
    rot = np.stack([rasterize(f, OPTS, centre, float(a)) for a in ANGLES])
    return profiles(rot)


def test_profiles_are_occupied_fractions() -> None:
    raster = np.zeros((64, 64), dtype=bool)
    raster[10, :32] = True
    rows, cols = profiles(raster)
    assert rows[10] == pytest.approx(0.5)
    assert cols[:32].sum() == pytest.approx(32 / 64)


@pytest.mark.parametrize("heading_deg", [0.0, 35.0, 90.0, 200.0, 305.0])
def test_recovers_the_rotation_and_prefers_the_right_room(heading_deg: float) -> None:
    # the current LEM is the room seen by a robot turned by heading: frame rotated by -heading
    heading = math.radians(heading_deg)
    raster, _c = centred_raster(Features([], _rotate(ROOM.capsules, -heading)), OPTS, (0.0, 0.0))
    rows, cols = profiles(raster)
    tr = np.stack([_target(ROOM)[0], _target(BOX)[0]])
    tc = np.stack([_target(ROOM)[1], _target(BOX)[1]])
    for rule in ("both_angles", "circular_mean"):
        res = two_dsm(rows, cols, tr, tc, rule)  # type: ignore[arg-type]
        assert res.p2d[0] > res.p2d[1]
        assert res.p2d[0] > 0.8
        err = (res.angle[0] + heading + math.pi) % (2 * math.pi) - math.pi
        assert abs(err) <= math.radians(10.0)
    assert ring_profile(raster).shape == (33,)


def _rotate(caps: np.ndarray, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    out = caps.copy()
    for xi, yi in ((0, 1), (3, 4)):
        out[:, xi] = c * caps[:, xi] - s * caps[:, yi]
        out[:, yi] = s * caps[:, xi] + c * caps[:, yi]
    return out


def test_half_stored_rotations_equal_the_full_rasterised_ones() -> None:
    """The set stores K/2 rotations and mirrors the rest (θ + π = reversed profile):
    ``two_dsm_normalised`` on them gives what :func:`two_dsm` gives on all K independently
    re-rasterised TLEM rotations."""
    from smartloc_lem.lemset import LemOptions, MapGeometry, build_lemset
    from smartloc_lem.twodsm import two_dsm_normalised

    room = np.array([[0.0, 0.0], [5.0, 0.0], [5.0, 3.0], [2.0, 3.0], [2.0, 4.5], [0.0, 4.5]])
    segs = np.column_stack([room, np.roll(room, -1, axis=0)])
    segs = segs[[0, 1, 2, 4, 5]]  # an opening in the wall (5,3)-(2,3)
    geo = MapGeometry("ell", segs, (("E1", room),))
    ls = build_lemset(geo, LemOptions(tlem_source="walls"), np.random.default_rng(0))
    rng = np.random.default_rng(4)
    for _ in range(5):
        cur = rng.random((128, 128)) < 0.02
        rows, cols = profiles(cur)
        full = two_dsm(rows, cols, ls.rows, ls.cols)
        half = two_dsm_normalised(rows, cols, ls.views.rows, ls.views.cols)
        assert half.rho_rows == pytest.approx(full.rho_rows, abs=1e-4)
        assert half.rho_cols == pytest.approx(full.rho_cols, abs=1e-4)
        assert half.p2d == pytest.approx(full.p2d, abs=1e-4)


def test_rotations_must_be_even() -> None:
    from pydantic import ValidationError

    from smartloc_lem.lemset import LemOptions

    with pytest.raises(ValidationError, match="even"):
        LemOptions(rotations=71)
