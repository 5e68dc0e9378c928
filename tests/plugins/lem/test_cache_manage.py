"""Managing the LEM set cache: listing from headers, pruning by age and size (LRU), use marks."""

from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from smartloc_lem.cache import (
    CACHE_ENV,
    PARTIAL_STALE_S,
    cache_path,
    cached_lemset,
    default_cache_dir_origin,
    list_cache,
    prune_cache,
)
from smartloc_lem.lemset import LemOptions, MapGeometry
from smartloc_lem.template import TemplateOptions

SEGMENTS = np.array(
    [[0, 0, 1, 0], [2, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], dtype=float
)
LEFT = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0]])
RIGHT = np.array([[2.0, 0.0], [4.0, 0.0], [4.0, 3.0], [2.0, 3.0]])
FAST = LemOptions(template=TemplateOptions(size=32), rotations=8, viewpoint_spacing_m=0.8)
NOW = 2_000_000_000.0
DAY = 86400.0


def _geometry(name: str = "room") -> MapGeometry:
    return MapGeometry(name, SEGMENTS, (("W", LEFT), ("E", RIGHT)))


@pytest.fixture(scope="module")
def one_set(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real cached set of the two-room geometry (seed 0), built once for the module."""
    folder = tmp_path_factory.mktemp("built")
    got = cached_lemset(_geometry(), FAST, 0, folder)
    assert got.path is not None
    return got.path


def _put(folder: Path, source: Path, seed: int, age_days: float, name: str = "room") -> Path:
    """A copy of ``source`` under another seed's cache name, last used ``age_days`` ago."""
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / f"{name}-seed{seed}-{seed:032x}.npz"
    shutil.copyfile(source, target)
    os.utime(target, (NOW - age_days * DAY, NOW - age_days * DAY))
    return target


def test_list_reads_headers_and_tells_each_kind_of_file(tmp_path: Path, one_set: Path) -> None:
    ok = _put(tmp_path, one_set, 1, 1.0)
    damaged = tmp_path / f"room-seed2-{2:032x}.npz"
    damaged.write_bytes(b"not a zip file")
    os.utime(damaged, (NOW - 2 * DAY, NOW - 2 * DAY))
    other = tmp_path / f"hall-seed3-{3:032x}.npz"
    meta = {"format": "smartloc-lemset", "version": 999, "name": "hall", "ids": ["A"]}
    with other.open("wb") as fh:
        np.savez(fh, meta=np.array(json.dumps(meta)))
    os.utime(other, (NOW - 3 * DAY, NOW - 3 * DAY))
    partial = tmp_path / f".room-seed4-{4:032x}.k2j_x9ab.tmp.npz"
    partial.write_bytes(b"half")
    os.utime(partial, (NOW - 4 * DAY, NOW - 4 * DAY))
    (tmp_path / "notes.txt").write_text("mine", encoding="utf-8")
    (tmp_path / f"room-seed5-{5:032x}.npz").mkdir()  # a folder with a cache name: not a set

    entries = list_cache(tmp_path)
    assert [e.path for e in entries] == [ok, damaged, other, partial]  # most recent first
    assert [e.status for e in entries] == ["ok", "unreadable", "other-format", "partial"]
    assert [e.seed for e in entries] == [1, 2, 3, 4]
    assert entries[0].world == "room" and entries[0].subdivisions == 2
    assert entries[0].size_bytes == one_set.stat().st_size
    assert entries[0].modified == pytest.approx(NOW - DAY)
    assert entries[0].key == f"{1:032x}"
    assert entries[2].world == "hall" and entries[2].subdivisions == 1
    assert entries[1].subdivisions is None and entries[1].world == "room"  # from the name
    assert list_cache(tmp_path / "missing") == ()


def test_prune_by_age_deletes_only_the_sets_unused_for_longer(
    tmp_path: Path, one_set: Path
) -> None:
    fresh, old, older = (_put(tmp_path, one_set, s, age) for s, age in ((1, 1), (2, 10), (3, 40)))
    (tmp_path / "notes.txt").write_text("mine", encoding="utf-8")
    os.utime(tmp_path / "notes.txt", (0, 0))  # older than everything, but not the cache's
    dry = prune_cache(tmp_path, older_than_s=5 * DAY, now=NOW, dry_run=True)
    assert {e.path for e, _ in dry.removed} == {old, older}
    assert all(p.exists() for p in (fresh, old, older))  # a dry run deletes nothing
    done = prune_cache(tmp_path, older_than_s=5 * DAY, now=NOW)
    assert [(e.path, why) for e, why in done.removed] == [
        (old, "older than the limit"),
        (older, "older than the limit"),
    ]
    assert [e.path for e in done.kept] == [fresh]
    assert done.freed_bytes == 2 * one_set.stat().st_size
    assert done.kept_bytes == one_set.stat().st_size
    assert fresh.exists() and not old.exists() and not older.exists()
    assert (tmp_path / "notes.txt").exists()


def test_prune_by_size_deletes_the_least_recently_used_first(tmp_path: Path, one_set: Path) -> None:
    size = one_set.stat().st_size
    paths = [_put(tmp_path, one_set, seed, age) for seed, age in ((1, 3), (2, 1), (3, 2), (4, 5))]
    got = prune_cache(tmp_path, max_bytes=2 * size, now=NOW)
    # ages 5 and 3 days go, the two used most recently stay
    assert [e.path for e, _ in got.removed] == [paths[3], paths[0]]
    assert {why for _, why in got.removed} == {"over the size limit"}
    assert [e.path for e in got.kept] == [paths[1], paths[2]]
    assert got.kept_bytes == 2 * size
    # exactly at the limit: nothing to do; one byte less: the older of the two goes
    assert prune_cache(tmp_path, max_bytes=2 * size, now=NOW).removed == ()
    got = prune_cache(tmp_path, max_bytes=2 * size - 1, now=NOW)
    assert [e.path for e, _ in got.removed] == [paths[2]]
    assert [e.path for e, _ in prune_cache(tmp_path, max_bytes=0, now=NOW).removed] == [paths[1]]
    assert list_cache(tmp_path) == ()


def test_age_then_size_together(tmp_path: Path, one_set: Path) -> None:
    size = one_set.stat().st_size
    paths = [_put(tmp_path, one_set, seed, age) for seed, age in ((1, 1), (2, 2), (3, 50))]
    got = prune_cache(tmp_path, max_bytes=size, older_than_s=30 * DAY, now=NOW)
    assert [(e.path, why) for e, why in got.removed] == [
        (paths[2], "older than the limit"),
        (paths[1], "over the size limit"),
    ]
    assert [e.path for e in got.kept] == [paths[0]]


def test_temporary_files_young_are_kept_and_stale_ones_deleted(
    tmp_path: Path, one_set: Path
) -> None:
    kept_set = _put(tmp_path, one_set, 1, 0.5)
    writing = tmp_path / f".room-seed2-{2:032x}.abc.tmp.npz"
    writing.write_bytes(b"x" * 10_000_000)  # a build being written: large, but not counted
    os.utime(writing, (NOW - 60, NOW - 60))
    stale = tmp_path / f".room-seed3-{3:032x}.def.tmp.npz"
    stale.write_bytes(b"x" * 100)
    os.utime(stale, (NOW - PARTIAL_STALE_S - 1, NOW - PARTIAL_STALE_S - 1))
    got = prune_cache(tmp_path, max_bytes=one_set.stat().st_size, now=NOW)
    assert [(e.path, why) for e, why in got.removed] == [(stale, "left by a killed writer")]
    assert {e.path for e in got.kept} == {kept_set, writing}
    assert writing.exists() and kept_set.exists() and not stale.exists()


def test_prune_refuses_negative_limits(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="max_bytes"):
        prune_cache(tmp_path, max_bytes=-1)
    with pytest.raises(ValueError, match="older_than_s"):
        prune_cache(tmp_path, older_than_s=-1.0)
    assert prune_cache(tmp_path / "missing", max_bytes=0).removed == ()


def test_a_set_read_from_the_cache_counts_as_used(tmp_path: Path, one_set: Path) -> None:
    """A hit sets the file's modification time to now, so the size pruning keeps it."""
    now = time.time()
    path = cache_path(tmp_path, _geometry(), FAST, 0)
    shutil.copyfile(one_set, path)
    os.utime(path, (now - 100 * DAY, now - 100 * DAY))
    other = tmp_path / f"room-seed7-{7:032x}.npz"
    shutil.copyfile(one_set, other)
    os.utime(other, (now - DAY, now - DAY))
    got = cached_lemset(_geometry(), FAST, 0, tmp_path)
    assert got.loaded and got.path == path
    assert path.stat().st_mtime >= now - 1  # marked as used now
    pruned = prune_cache(tmp_path, max_bytes=one_set.stat().st_size)
    assert [e.path for e, _ in pruned.removed] == [other]


def test_the_origin_of_the_default_folder() -> None:
    assert default_cache_dir_origin({CACHE_ENV: "/x"}) == "$SMARTLOC_CACHE_DIR"
    assert default_cache_dir_origin({"XDG_CACHE_HOME": "/c"}) == "$XDG_CACHE_HOME"
    assert default_cache_dir_origin({"XDG_CACHE_HOME": "relative"}) == "~/.cache"
    assert default_cache_dir_origin({}) == "~/.cache"
