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
from smartloc_lem.views import normalise

ROOM = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]])


def _room_geometry() -> MapGeometry:
    # walls of a 4 m x 3 m room with a 1 m door gap in the bottom wall (x 1..2)
    segs = np.array(
        [[0, 0, 1, 0], [2, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], dtype=float
    )
    return MapGeometry("room", segs, (("E1", ROOM),))


def test_one_room_lem_has_walls_but_not_the_door() -> None:
    ls = build_lemset(_room_geometry(), LemOptions(tlem_source="walls"), np.random.default_rng(0))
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
    # the paper's variant matches its one TLEM: the view arrays are the TLEM's profiles
    assert len(ls.views) == 1 and ls.views.owner.tolist() == [0]
    assert ls.views.ring[0] == pytest.approx(normalise(ls.ring[0]), abs=1e-5)
    assert ls.views.rows[0] == pytest.approx(normalise(ls.rows[0]), abs=1e-5)


def test_viewpoint_templates_of_one_room() -> None:
    opts = LemOptions(viewpoint_spacing_m=0.5)
    ls = build_lemset(_room_geometry(), opts, np.random.default_rng(0))
    views = ls.views
    # a 0.5 m grid in the 4 m x 3 m room, at least 0.3 m from the walls: 6 x 4 viewpoints,
    # and two in the doorway (y = 0.25, x = 1.25 and 1.75: 0.35 m from the door posts)
    assert len(views) == 26 and np.all(views.owner == 0)
    assert np.all((views.points > 0.2) & (views.points < [3.7, 2.7]))
    assert np.count_nonzero(views.points[:, 1] < 0.3) == 2
    assert views.row_counts.shape == (26, 36, 128)  # K/2 stored, the rest mirrored
    assert views.rows.shape == (26, 72, 128) and views.ring.shape == (26, 65)
    norms = np.linalg.norm(views.rows, axis=-1)
    assert norms == pytest.approx(np.ones_like(norms), abs=1e-4)
    assert np.abs(views.rows.mean(axis=-1)).max() < 1e-5
    # the walls TLEM is still built (render and orientation use it)
    assert len(ls.features[0].capsules) == 5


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


def test_save_and_load_round_trip(tmp_path: Path) -> None:
    room_set = build_lemset(
        _room_geometry(), LemOptions(viewpoint_spacing_m=0.5), np.random.default_rng(3)
    )
    path = tmp_path / "room.npz"
    save_lemset(room_set, path)
    back = load_lemset(path)
    assert back.ids == room_set.ids
    assert back.options == room_set.options
    assert np.array_equal(back.rasters, room_set.rasters)
    assert np.allclose(back.rows, room_set.rows, atol=1e-6)
    for name in ("owner", "points", "ring_counts", "row_counts", "col_counts"):
        assert np.array_equal(getattr(back.views, name), getattr(room_set.views, name))
    assert np.array_equal(back.views.rows, room_set.views.rows)
    assert all(
        np.array_equal(a.capsules, b.capsules)
        for a, b in zip(back.features, room_set.features, strict=True)
    )
    assert all(
        np.array_equal(u, v)
        for a, b in zip(back.evr, room_set.evr, strict=True)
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


def test_damaged_view_arrays_are_refused(tmp_path: Path) -> None:
    opts = LemOptions(viewpoint_spacing_m=1.0)
    ls = build_lemset(_room_geometry(), opts, np.random.default_rng(0))
    good = tmp_path / "room.npz"
    save_lemset(ls, good)
    with np.load(good, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files}
    bad = tmp_path / "bad.npz"
    np.savez(bad, **{**data, "view_owner": data["view_owner"] + 1})  # a view of no subdivision
    with pytest.raises(LemSetFileError, match="shapes disagree"):
        load_lemset(bad)
    old = tmp_path / "old.npz"
    meta = str(data["meta"]).replace('"version": 3', '"version": 2')
    np.savez(old, **{**data, "meta": np.array(meta)})
    with pytest.raises(LemSetFileError, match=r"version 2, expected 3.*rebuild"):
        load_lemset(old)


def test_visible_source_builds_too() -> None:
    opts = LemOptions(tlem_source="visible", visible_poses=5, visible_rays=60)
    ls = build_lemset(_room_geometry(), opts, np.random.default_rng(1))
    assert ls.rasters[0].any()


def test_no_subdivisions_is_an_error() -> None:
    with pytest.raises(ValueError, match="no convex subdivisions"):
        build_lemset(MapGeometry("x", np.zeros((0, 4)), ()), LemOptions(), np.random.default_rng(0))
