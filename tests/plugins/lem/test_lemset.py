from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from smartloc.errors import LemSetFileError
from smartloc_lem.lemset import (
    LemOptions,
    MapGeometry,
    build_lemset,
    load_lemset,
    measurement_radius,
    reference_scan,
    save_lemset,
)
from smartloc_lem.rpt import ring_profile

ROOM = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]])


def _room_geometry() -> MapGeometry:
    # walls of a 4 m x 3 m room with a 1 m door gap in the bottom wall (x 1..2)
    segs = np.array(
        [[0, 0, 1, 0], [2, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], dtype=float
    )
    return MapGeometry("room", segs, (("E1", ROOM),))


def test_one_room_lem_has_walls_but_not_the_door() -> None:
    ls = build_lemset(_room_geometry(), LemOptions(), np.random.default_rng(0))
    assert ls.ids == ("E1",)
    caps = ls.features[0].capsules
    assert len(caps) == 5  # the bottom wall is two pieces, the door is left out
    mids = (caps[:, 0:2] + caps[:, 3:5]) / 2
    assert not np.any((np.abs(mids[:, 1]) < 1e-6) & (mids[:, 0] > 1.0) & (mids[:, 0] < 2.0))
    # circles grow with the bearing noise, but stay well below a metre here
    assert np.all((ls.features[0].discs[:, 2] > 0.05) & (ls.features[0].discs[:, 2] < 0.6))
    assert ls.rows.shape == (1, 72, 128) and ls.ring.shape == (1, 65)
    assert ls.rasters[0].any()
    # the ring profile stored equals the one of the stored raster
    assert ls.ring[0] == pytest.approx(ring_profile(ls.rasters[0]))


def test_measurement_radius_model() -> None:
    opts = LemOptions()
    r = measurement_radius(np.array([0.0, 1.0, 4.0]), opts)
    assert r[0] == opts.min_radius_m
    assert r[2] == pytest.approx(4.0 * np.radians(opts.bearing_noise_deg))


def test_reference_scan_hits_the_walls() -> None:
    pts = reference_scan(_room_geometry().segments, (3.0, 1.5), 90, 5.0)
    x, y = pts[:, 0], pts[:, 1]
    on_wall = (
        np.isclose(x, 0)
        | np.isclose(x, 4)
        | np.isclose(y, 3)
        | (np.isclose(y, 0) & ((x <= 1) | (x >= 2)))
    )
    assert on_wall.all()
    assert len(pts) < 90  # rays through the door and beyond 5 m are dropped


def test_office_floor_set(office_lemset: Any) -> None:
    ls = office_lemset
    assert len(ls) == 26  # the reflex-corner cut of the shipped floor
    assert ls.distances.shape == (26, 26)
    assert np.allclose(np.diag(ls.distances), 0.0)
    assert all(len(s) > 0 for s in ls.reference_scans)


def test_save_and_load_round_trip(tmp_path: Path, office_lemset: Any) -> None:
    path = tmp_path / "office.npz"
    save_lemset(office_lemset, path)
    back = load_lemset(path)
    assert back.ids == office_lemset.ids
    assert back.options == office_lemset.options
    assert np.array_equal(back.rasters, office_lemset.rasters)
    assert np.allclose(back.rows, office_lemset.rows, atol=1e-6)
    assert all(
        np.array_equal(a.capsules, b.capsules)
        for a, b in zip(back.features, office_lemset.features, strict=True)
    )
    assert all(
        np.array_equal(u, v)
        for a, b in zip(back.evr, office_lemset.evr, strict=True)
        for u, v in zip(a, b, strict=True)
    )


def test_bad_files_give_located_errors(tmp_path: Path) -> None:
    with pytest.raises(LemSetFileError, match="no such file"):
        load_lemset(tmp_path / "missing.npz")
    junk = tmp_path / "junk.npz"
    junk.write_text("not a zip")
    with pytest.raises(LemSetFileError, match=r"junk\.npz"):
        load_lemset(junk)
    other = tmp_path / "other.npz"
    np.savez(other, a=np.zeros(3))
    with pytest.raises(LemSetFileError, match="missing arrays"):
        load_lemset(other)


def test_visible_source_builds_too() -> None:
    opts = LemOptions(tlem_source="visible", visible_poses=5, visible_rays=60)
    ls = build_lemset(_room_geometry(), opts, np.random.default_rng(1))
    assert ls.rasters[0].any()


def test_no_subdivisions_is_an_error() -> None:
    with pytest.raises(ValueError, match="no convex subdivisions"):
        build_lemset(MapGeometry("x", np.zeros((0, 4)), ()), LemOptions(), np.random.default_rng(0))
