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
