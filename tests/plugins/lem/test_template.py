import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from smartloc_lem.template import (
    Features,
    TemplateOptions,
    centred_raster,
    occupied_centroid,
    rasterize,
)

OPTS = TemplateOptions(size=64, cell_m=0.1)


def test_size_must_be_even() -> None:
    with pytest.raises(ValidationError, match="even"):
        TemplateOptions(size=63)


def test_disc_area_matches_pi_r_squared() -> None:
    r = 1.0
    raster = rasterize(Features([[0.0, 0.0, r]], []), OPTS)
    area = raster.sum() * OPTS.cell_m**2
    assert area == pytest.approx(math.pi * r * r, rel=0.03)


def test_capsule_area_matches_rectangle_plus_disc() -> None:
    r, length = 0.3, 2.0
    raster = rasterize(Features([], [[-1.0, 0.0, r, 1.0, 0.0, r]]), OPTS)
    area = raster.sum() * OPTS.cell_m**2
    assert area == pytest.approx(2 * r * length + math.pi * r * r, rel=0.05)


def test_row_axis_is_y() -> None:
    raster = rasterize(Features([[0.0, 2.0, 0.2]], []), OPTS)
    rows, cols = np.nonzero(raster)
    assert rows.mean() > OPTS.size / 2 + 15
    assert abs(cols.mean() - (OPTS.size / 2 - 0.5)) < 1


def test_centre_and_rotation_move_the_drawing() -> None:
    f = Features([[3.0, 1.0, 0.2]], [])
    moved = rasterize(f, OPTS, centre=(3.0, 1.0))
    x, y = occupied_centroid(moved, OPTS)
    assert abs(x) < 0.06 and abs(y) < 0.06
    turned = rasterize(Features([[1.0, 0.0, 0.2]], []), OPTS, angle=math.pi / 2)
    x, y = occupied_centroid(turned, OPTS)
    assert x == pytest.approx(0.0, abs=0.06) and y == pytest.approx(1.0, abs=0.06)


@settings(max_examples=30, deadline=None)
@given(
    st.floats(-1.5, 1.5),
    st.floats(-1.5, 1.5),
    st.floats(-math.pi, math.pi),
)
def test_centred_raster_puts_the_centroid_on_the_template_centre(
    x: float, y: float, angle: float
) -> None:
    c, s = math.cos(angle), math.sin(angle)
    caps = [
        [x, y, 0.15, x + 1.2 * c, y + 1.2 * s, 0.15],
        [x, y, 0.15, x - 0.7 * s, y + 0.7 * c, 0.1],
    ]
    raster, centre = centred_raster(Features([], caps), OPTS, (0.0, 0.0))
    cx, cy = occupied_centroid(raster, OPTS)
    assert abs(cx) <= OPTS.cell_m and abs(cy) <= OPTS.cell_m
    assert raster.any()
    assert np.hypot(centre[0] - x, centre[1] - y) < 1.5
