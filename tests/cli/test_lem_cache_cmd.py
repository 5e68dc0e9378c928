"""``smartloc lem cache path|list|clear|prune`` on a temporary cache folder."""

from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner, Result

from smartloc.cli import main
from smartloc_lem.cache import CACHE_ENV, cached_lemset
from smartloc_lem.lemset import LemOptions, MapGeometry
from smartloc_lem.template import TemplateOptions

FAST = LemOptions(template=TemplateOptions(size=32), rotations=8, viewpoint_spacing_m=0.8)
DAY = 86400.0


@pytest.fixture(scope="module")
def one_set(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real cached set of a two-room geometry, built once for the module."""
    segments = np.array([[0, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], dtype=float)
    cells = (
        ("W", np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0]])),
        ("E", np.array([[2.0, 0.0], [4.0, 0.0], [4.0, 3.0], [2.0, 3.0]])),
    )
    got = cached_lemset(MapGeometry("room", segments, cells), FAST, 0, tmp_path_factory.mktemp("b"))
    assert got.path is not None
    return got.path


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """``$SMARTLOC_CACHE_DIR`` at a fresh folder; its ``lemsets`` is the LEM set cache."""
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache" / "lemsets"


def _fill(folder: Path, source: Path, ages_days: list[float]) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    now = time.time()
    paths = []
    for seed, age in enumerate(ages_days):
        path = folder / f"room-seed{seed}-{seed:032x}.npz"
        shutil.copyfile(source, path)
        os.utime(path, (now - age * DAY, now - age * DAY))
        paths.append(path)
    return paths


def _run(*args: str) -> Result:
    return CliRunner().invoke(main, ["lem", "cache", *args])


def test_path_says_where_and_why(cache: Path) -> None:
    res = _run("path", "--format", "json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout) == {
        "folder": str(cache),
        "chosen_by": "$SMARTLOC_CACHE_DIR",
        "exists": False,
    }
    res = _run("path")
    assert res.exit_code == 0 and str(cache) in res.stdout and "does not exist yet" in res.stdout


def test_list_shows_sets_newest_first_and_leaves_other_files(cache: Path, one_set: Path) -> None:
    old, new = _fill(cache, one_set, [10.0, 0.5])
    (cache / "notes.txt").write_text("mine", encoding="utf-8")
    res = _run("list", "--format", "json")
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert [e["file"] for e in info["entries"]] == [new.name, old.name]
    assert info["entries"][0]["world"] == "room" and info["entries"][0]["subdivisions"] == 2
    assert info["entries"][1]["age_days"] == pytest.approx(10.0, abs=0.01)
    assert {e["status"] for e in info["entries"]} == {"ok"}
    assert info["total_bytes"] == 2 * one_set.stat().st_size
    assert info["other_files"] == 1
    text = _run("list")
    assert text.exit_code == 0
    assert "2 files" in text.stdout and "10.0 days ago" in text.stdout
    assert "1 file in the folder not the cache's" in text.stdout


def test_an_empty_or_missing_cache_lists_nothing(cache: Path) -> None:
    res = _run("list")
    assert res.exit_code == 0 and "no cached LEM sets" in res.stdout
    assert json.loads(_run("list", "--format", "json").stdout)["entries"] == []


def test_prune_older_than_then_max_size(cache: Path, one_set: Path) -> None:
    size = one_set.stat().st_size
    a, b, c = _fill(cache, one_set, [1.0, 2.0, 40.0])
    res = _run("prune", "--older-than", "30", "--format", "json")
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert [(e["file"], e["reason"]) for e in info["removed"]] == [(c.name, "older than the limit")]
    assert info["freed_bytes"] == size and info["kept_bytes"] == 2 * size
    assert not c.exists() and a.exists() and b.exists()
    # a dry run says what would go and deletes nothing
    mb = f"{size * 1.5 / 1e6:.6f}"
    res = _run("prune", "--max-size", mb, "--dry-run")
    assert res.exit_code == 0, res.output
    assert f"would delete {b.name}" in res.stdout and "over the size limit" in res.stdout
    assert b.exists()
    res = _run("prune", "--max-size", mb)
    assert res.exit_code == 0 and f"deleted {b.name}" in res.stdout
    assert a.exists() and not b.exists()


def test_clear_deletes_only_the_caches_files(cache: Path, one_set: Path) -> None:
    paths = _fill(cache, one_set, [1.0, 2.0])
    (cache / "notes.txt").write_text("mine", encoding="utf-8")
    res = _run("clear", "--dry-run", "--format", "json")
    assert res.exit_code == 0 and json.loads(res.stdout)["dry_run"] is True
    assert all(p.exists() for p in paths)
    res = _run("clear", "--format", "json")
    info = json.loads(res.stdout)
    assert [e["file"] for e in info["removed"]] == [p.name for p in paths]
    assert info["freed_bytes"] == 2 * one_set.stat().st_size
    assert not any(p.exists() for p in paths) and (cache / "notes.txt").exists()


def test_dir_names_a_localizers_own_folder(tmp_path: Path, cache: Path, one_set: Path) -> None:
    own = tmp_path / "configs" / ".lemsets"
    (path,) = _fill(own, one_set, [3.0])
    info = json.loads(_run("list", "--dir", str(own), "--format", "json").stdout)
    assert info["chosen_by"] == "--dir" and [e["file"] for e in info["entries"]] == [path.name]
    assert _run("prune", "--dir", str(own), "--max-size", "0").exit_code == 0
    assert not path.exists()


def test_bad_usage_exits_2_with_the_fix(cache: Path, tmp_path: Path) -> None:
    res = _run("prune")
    assert res.exit_code == 2 and "--max-size MB" in res.output and "--older-than" in res.output
    assert "Traceback" not in res.output
    res = _run("prune", "--max-size", "-1")
    assert res.exit_code == 2 and "--max-size" in res.output
    a_file = tmp_path / "x.npz"
    a_file.write_bytes(b"")
    res = _run("list", "--dir", str(a_file))
    assert res.exit_code == 2 and "is a file" in res.output
    res = _run("prune", "--format", "json")
    assert res.exit_code == 2 and "--max-size" in json.loads(res.stdout)["error"]
