"""The LEM set cache: keyed by content, loaded not rebuilt, damaged files rebuilt, atomic."""

from __future__ import annotations

import dataclasses
import logging
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import smartloc_lem.cache as cache
from smartloc.hookspecs import SetupContext
from smartloc.sim.world import load_world
from smartloc_lem.cache import (
    CACHE_ENV,
    cache_path,
    cached_lemset,
    cached_world_lemset,
    clear_cache,
    default_cache_dir,
    lemset_key,
    resolve_cache_dir,
)
from smartloc_lem.lemset import LemOptions, LemSet, MapGeometry, build_lemset, load_lemset
from smartloc_lem.localizer import LemLocalizerOptions, create_localizer
from smartloc_lem.template import TemplateOptions

# walls of a 4 m x 3 m room with a 1 m door gap in the bottom wall, cut into two subdivisions
SEGMENTS = np.array(
    [[0, 0, 1, 0], [2, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], dtype=float
)
LEFT = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0]])
RIGHT = np.array([[2.0, 0.0], [4.0, 0.0], [4.0, 3.0], [2.0, 3.0]])
#: Small, fast templates: the build takes a fraction of a second.
FAST = LemOptions(template=TemplateOptions(size=32), rotations=8, viewpoint_spacing_m=0.8)

ROOM_WORLD = """\
name: two_rooms
walls:
  - kind: polyline
    closed: true
    points: [[0, 0], [4, 0], [4, 3], [0, 3]]
subdivisions:
  - {id: W, polygon: [[0, 0], [2, 0], [2, 3], [0, 3]]}
  - {id: E, polygon: [[2, 0], [4, 0], [4, 3], [2, 3]]}
robot:
  start: [1.0, 1.5, 0]
"""


def _geometry(segments: np.ndarray = SEGMENTS, name: str = "room") -> MapGeometry:
    return MapGeometry(name, segments, (("W", LEFT), ("E", RIGHT)))


class _Counting:
    """A build callable that counts its calls (the default builder's set)."""

    def __init__(self, geometry: MapGeometry, options: LemOptions, seed: int) -> None:
        self.args = (geometry, options, seed)
        self.calls = 0

    def __call__(self) -> LemSet:
        self.calls += 1
        geometry, options, seed = self.args
        return build_lemset(geometry, options, np.random.default_rng(seed))


def _assert_same_set(a: LemSet, b: LemSet) -> None:
    """Every field and array of two LEM sets is equal."""
    for f in dataclasses.fields(LemSet):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name == "views":
            for g in dataclasses.fields(x):
                np.testing.assert_array_equal(getattr(x, g.name), getattr(y, g.name), g.name)
        elif f.name == "features":
            for fx, fy in zip(x, y, strict=True):
                np.testing.assert_array_equal(fx.discs, fy.discs)
                np.testing.assert_array_equal(fx.capsules, fy.capsules)
        elif f.name == "evr":
            for vx, vy in zip(x, y, strict=True):
                for ex, ey in zip(vx, vy, strict=True):
                    np.testing.assert_array_equal(ex, ey)
        elif isinstance(x, tuple) and x and isinstance(x[0], np.ndarray):
            assert len(x) == len(y)
            for ex, ey in zip(x, y, strict=True):
                np.testing.assert_array_equal(ex, ey, f.name)
        elif isinstance(x, np.ndarray):
            assert x.dtype == y.dtype, f.name
            np.testing.assert_array_equal(x, y, f.name)
        else:
            assert x == y, f.name


def test_same_key_is_loaded_not_rebuilt_and_equals_the_built_set(tmp_path: Path) -> None:
    geometry = _geometry()
    build = _Counting(geometry, FAST, 3)
    first = cached_lemset(geometry, FAST, 3, tmp_path, build)
    assert build.calls == 1 and not first.loaded
    assert first.path == cache_path(tmp_path, geometry, FAST, 3) and first.path.is_file()
    second = cached_lemset(geometry, FAST, 3, tmp_path, build)
    assert build.calls == 1 and second.loaded and second.path == first.path
    # the set read back is the set built, array for array, and the default builder's set
    _assert_same_set(first.lemset, second.lemset)
    _assert_same_set(second.lemset, build_lemset(geometry, FAST, np.random.default_rng(3)))
    # an equal geometry made anew (another object, the same content) hits too
    again = _geometry(SEGMENTS.copy())
    assert cached_lemset(again, FAST, 3, tmp_path, build).loaded and build.calls == 1


def test_the_key_changes_with_everything_that_determines_the_set(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    base = lemset_key(_geometry(), FAST, 0)
    moved = SEGMENTS.copy()
    moved[2, 0] = 4.01
    changed = {
        "wall": lemset_key(_geometry(moved), FAST, 0),
        "name": lemset_key(_geometry(name="other"), FAST, 0),
        "seed": lemset_key(_geometry(), FAST, 1),
        "options": lemset_key(_geometry(), FAST.model_copy(update={"circle_scale": 2.0}), 0),
        "cell ids": lemset_key(MapGeometry("room", SEGMENTS, (("A", LEFT), ("E", RIGHT))), FAST, 0),
        "obstacle": lemset_key(
            dataclasses.replace(_geometry(), discs=np.array([[1.0, 1.0, 0.2]])), FAST, 0
        ),
    }
    monkeypatch.setattr(cache, "BUILDER_VERSION", cache.BUILDER_VERSION + 1)
    changed["builder version"] = lemset_key(_geometry(), FAST, 0)
    monkeypatch.undo()
    monkeypatch.setattr(cache, "FORMAT_VERSION", cache.FORMAT_VERSION + 1)
    changed["file format"] = lemset_key(_geometry(), FAST, 0)
    monkeypatch.undo()
    assert lemset_key(_geometry(), FAST, 0) == base  # deterministic
    assert base not in changed.values()
    assert len(set(changed.values())) == len(changed)


def test_the_key_is_the_worlds_content_not_its_path(tmp_path: Path) -> None:
    """The same world from two paths hits; people (not read by LEM) do not enter the key."""
    from smartloc.bench.lem import world_geometry

    a, b = tmp_path / "a" / "w.yaml", tmp_path / "b.yaml"
    a.parent.mkdir()
    a.write_text(ROOM_WORLD, encoding="utf-8")
    b.write_text(ROOM_WORLD + "people: {count: 0, max_count: 3}\n", encoding="utf-8")
    keys = {lemset_key(world_geometry(load_world(p)), FAST, 0) for p in (a, b)}
    assert len(keys) == 1
    c = tmp_path / "c.yaml"
    c.write_text(ROOM_WORLD.replace("[4, 0], [4, 3]", "[4.5, 0], [4.5, 3]"), encoding="utf-8")
    assert lemset_key(world_geometry(load_world(c)), FAST, 0) not in keys


@pytest.mark.parametrize(
    "damage",
    [b"", b"not a zip file at all", "truncated", "foreign"],
    ids=["empty", "garbage", "truncated", "foreign set"],
)
def test_a_damaged_cache_file_is_rebuilt_and_replaced(
    tmp_path: Path, caplog: pytest.LogCaptureFixture, damage: bytes | str
) -> None:
    geometry = _geometry()
    build = _Counting(geometry, FAST, 0)
    good = cached_lemset(geometry, FAST, 0, tmp_path / "good", build).path
    assert good is not None
    path = cache_path(tmp_path, geometry, FAST, 0)
    if damage == "truncated":
        path.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    elif damage == "foreign":  # a whole LEM set, but not the one of this key
        other = build_lemset(_geometry(name="other"), FAST, np.random.default_rng(0))
        cache._store(other, path)
    else:
        assert isinstance(damage, bytes)
        path.write_bytes(damage)
    with caplog.at_level(logging.WARNING, logger="smartloc.lem.cache"):
        got = cached_lemset(geometry, FAST, 0, tmp_path, build)
    assert build.calls == 2 and not got.loaded and got.path == path
    assert any(
        "unusable" in r.getMessage() and "rebuilding" in r.getMessage() for r in caplog.records
    )
    _assert_same_set(load_lemset(path), got.lemset)  # replaced by a whole, right file
    assert cached_lemset(geometry, FAST, 0, tmp_path, build).loaded and build.calls == 2


def test_the_final_file_appears_only_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The set is written to a temporary file in the cache folder and renamed into place."""
    geometry = _geometry()
    path = cache_path(tmp_path, geometry, FAST, 0)
    seen: list[tuple[str, bool]] = []
    real = cache.save_lemset

    def watching(lemset: LemSet, target: str | Path) -> None:
        real(lemset, target)
        seen.append((Path(target).name, path.exists()))

    monkeypatch.setattr(cache, "save_lemset", watching)
    cached_lemset(geometry, FAST, 0, tmp_path)
    ((written, final_existed),) = seen
    assert written != path.name and written.endswith(".tmp.npz") and not final_existed
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary file left


def test_concurrent_writers_and_readers_never_see_a_half_file(tmp_path: Path) -> None:
    geometry = _geometry()
    lemset = build_lemset(geometry, FAST, np.random.default_rng(0))
    path = cache_path(tmp_path, geometry, FAST, 0)
    errors: list[BaseException] = []
    stop = threading.Event()
    reads: list[bool] = []

    def write() -> None:
        try:
            for _ in range(4):
                assert cache._store(lemset, path)
        except BaseException as exc:  # handed to the main thread
            errors.append(exc)

    def read() -> None:
        try:
            while not stop.is_set():
                existed = path.exists()  # once there, a file is only ever replaced whole
                found = cache._load(path, geometry, FAST)
                assert found is not None or not existed
                reads.append(found is not None)
        except BaseException as exc:  # handed to the main thread
            errors.append(exc)

    writers = [threading.Thread(target=write) for _ in range(3)]
    reader = threading.Thread(target=read)
    reader.start()
    for t in writers:
        t.start()
    for t in writers:
        t.join()
    stop.set()
    reader.join()
    assert not errors, errors
    assert any(reads)
    _assert_same_set(load_lemset(path), lemset)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


def test_an_unwritable_cache_folder_only_costs_the_reuse(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder should be", encoding="utf-8")
    with caplog.at_level(logging.WARNING, logger="smartloc.lem.cache"):
        got = cached_lemset(_geometry(), FAST, 0, blocker / "lemsets")
    assert got.path is None and not got.loaded and len(got.lemset) == 2
    assert any("not cached" in r.getMessage() for r in caplog.records)


def test_no_cache_folder_always_builds(tmp_path: Path) -> None:
    geometry = _geometry()
    build = _Counting(geometry, FAST, 0)
    for _ in range(2):
        got = cached_lemset(geometry, FAST, 0, None, build)
        assert got.path is None and not got.loaded
    assert build.calls == 2


def test_default_folder_env_var_then_xdg_then_home(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    home = Path.home()
    assert default_cache_dir({CACHE_ENV: "/srv/c"}) == Path("/srv/c/lemsets")
    assert default_cache_dir({"XDG_CACHE_HOME": "/x"}) == Path("/x/smartloc/lemsets")
    relative = {"XDG_CACHE_HOME": "rel"}  # not absolute: ignored, as the XDG spec asks
    assert default_cache_dir(relative) == home / ".cache" / "smartloc" / "lemsets"
    assert default_cache_dir({}) == home / ".cache" / "smartloc" / "lemsets"
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "session-cache"))
    assert default_cache_dir() == tmp_path / "session-cache" / "lemsets"


def test_the_session_cache_is_a_temporary_folder(tmp_path_factory: pytest.TempPathFactory) -> None:
    folder = default_cache_dir()
    assert folder.parent.is_relative_to(tmp_path_factory.getbasetemp().parent)
    assert not folder.is_relative_to(Path.home() / ".cache")


def test_resolve_cache_dir(tmp_path: Path) -> None:
    assert resolve_cache_dir(False, "anything", tmp_path) is None
    assert resolve_cache_dir(True, "cache", tmp_path) == tmp_path / "cache"
    assert resolve_cache_dir(True, str(tmp_path / "abs"), Path("/elsewhere")) == tmp_path / "abs"
    assert resolve_cache_dir(True, None, tmp_path) == default_cache_dir()


def test_localizer_world_option_uses_its_cache_dir(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``cache_dir`` resolves beside the config; the second start loads; ``cache: false``
    builds every time and writes nothing."""
    import smartloc.bench.lem as bench_lem

    (tmp_path / "two_rooms.yaml").write_text(ROOM_WORLD, encoding="utf-8")
    real = bench_lem.lemset_for_world
    seeds: list[int] = []

    def counting(world: Any, seed: int = 0, options: Any = None) -> Any:
        seeds.append(seed)
        return real(world, seed, options)

    monkeypatch.setattr(bench_lem, "lemset_for_world", counting)
    ctx = SetupContext(rng=np.random.default_rng(0), base_dir=tmp_path)
    opts = LemLocalizerOptions(world="two_rooms.yaml", build_seed=2, cache_dir="cache")
    first = create_localizer(opts, ctx)
    second = create_localizer(opts, ctx)
    assert seeds == [2] and first.lemset.ids == ("W", "E")
    _assert_same_set(first.lemset, second.lemset)
    (file,) = (tmp_path / "cache").iterdir()
    assert file.name.startswith("two_rooms-seed2-") and file.suffix == ".npz"
    off = opts.model_copy(update={"cache": False, "cache_dir": "off"})
    create_localizer(off, ctx)
    create_localizer(off, ctx)
    assert seeds == [2, 2, 2] and not (tmp_path / "off").exists()


def test_the_demo_localizer_finds_the_sessions_office_floor_set(office_lemset: Any) -> None:
    """The demo's `lem` localizer (world office_floor, seed 0) hits office_lemset's entry, and
    the set read back (per-viewpoint templates, 2,960 of them) equals the one built."""
    got = cached_world_lemset("office_floor", 0, None, default_cache_dir())
    assert got.loaded and got.path is not None and len(got.lemset.views) == 2960
    _assert_same_set(got.lemset, office_lemset)


def test_prebuilt_lemset_of_the_bench_builds_nothing_when_warm(
    office_lemset: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``bench lem-demo``'s prebuilt copy comes from the cache: no second build."""
    import smartloc.bench.lem as bench_lem
    from smartloc.bench.lem_demo import with_prebuilt_lemset
    from smartloc.demo import bundled_config_path
    from smartloc.registry import build_registry

    def no_build(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("the LEM set was built although it is cached")

    del office_lemset  # it filled the session cache
    monkeypatch.setattr(bench_lem, "lemset_for_world", no_build)
    loaded = with_prebuilt_lemset(bundled_config_path("office_floor"), build_registry(), tmp_path)
    lem = next(p for p in loaded.localizers if p.name == "lem")
    assert Path(lem.options.lemset).parent == tmp_path.resolve()
    assert len(load_lemset(lem.options.lemset)) == 26


def test_clear_cache_deletes_only_cache_files(tmp_path: Path) -> None:
    geometry = _geometry()
    cached_lemset(geometry, FAST, 0, tmp_path)
    cached_lemset(geometry, FAST, 1, tmp_path)
    left_over = tmp_path / f".{cache_path(tmp_path, geometry, FAST, 2).stem}.abc123.tmp.npz"
    left_over.write_bytes(b"")
    mine = tmp_path / "my_office.npz"
    mine.write_bytes(b"")
    assert clear_cache(tmp_path) == 3
    assert [p.name for p in tmp_path.iterdir()] == [mine.name]
    assert clear_cache(tmp_path / "absent") == 0


def test_lem_build_copies_a_cached_set_and_no_cache_builds(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``smartloc lem build`` reads the cache (the file is the cached file's bytes), fills it
    on a miss, and with ``--no-cache`` builds without touching it."""
    import json

    from click.testing import CliRunner

    import smartloc.bench.lem as bench_lem
    from smartloc.cli import main

    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    (tmp_path / "two_rooms.yaml").write_text(ROOM_WORLD, encoding="utf-8")
    real = bench_lem.lemset_for_world
    builds: list[int] = []

    def counting(world: Any, seed: int = 0, options: Any = None) -> Any:
        builds.append(seed)
        return real(world, seed, options)

    monkeypatch.setattr(bench_lem, "lemset_for_world", counting)
    world = str(tmp_path / "two_rooms.yaml")

    def build(out: str, *extra: str) -> dict[str, Any]:
        args = ["lem", "build", world, "--out", str(tmp_path / out), "--spacing", "0.8"]
        res = CliRunner().invoke(main, [*args, "--seed", "5", *extra, "--format", "json"])
        assert res.exit_code == 0, res.output
        info: dict[str, Any] = json.loads(res.stdout)
        return info

    assert not build("a.npz")["from_cache"] and builds == [5]
    assert build("b.npz")["from_cache"] and builds == [5]
    (cached,) = (tmp_path / "cache" / "lemsets").iterdir()
    assert (tmp_path / "b.npz").read_bytes() == cached.read_bytes()
    assert not build("c.npz", "--no-cache")["from_cache"] and builds == [5, 5]
    _assert_same_set(load_lemset(tmp_path / "c.npz"), load_lemset(tmp_path / "a.npz"))
    assert list((tmp_path / "cache" / "lemsets").iterdir()) == [cached]


def test_two_processes_filling_the_same_entry_both_succeed(tmp_path: Path) -> None:
    """Two processes that miss at once both build and store; the entry is one whole file."""
    import subprocess
    import sys

    script = (
        "import sys\n"
        "from pathlib import Path\n"
        "import numpy as np\n"
        "from smartloc_lem.cache import cached_lemset\n"
        "from smartloc_lem.lemset import LemOptions, MapGeometry\n"
        "from smartloc_lem.template import TemplateOptions\n"
        "segs = np.array([[0, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0]], float)\n"
        "box = MapGeometry('box', segs, (('A', np.array([[0, 0], [4, 0], [4, 3], [0, 3]])),))\n"
        "opts = LemOptions(template=TemplateOptions(size=32), rotations=8)\n"
        "for _ in range(3):\n"
        "    got = cached_lemset(box, opts, 0, Path(sys.argv[1]))\n"
        "    assert got.path is not None and len(got.lemset) == 1\n"
        "    got.path.unlink(missing_ok=True)  # a miss again: more overlapping writes\n"
        "assert cached_lemset(box, opts, 0, Path(sys.argv[1])).path is not None\n"
    )
    procs = [
        subprocess.Popen([sys.executable, "-c", script, str(tmp_path)], stderr=subprocess.PIPE)
        for _ in range(2)
    ]
    for p in procs:
        _, err = p.communicate(timeout=120)
        assert p.returncode == 0, err.decode()
    (file,) = tmp_path.iterdir()  # one entry, no temporary file left
    assert file.name.startswith("box-seed0-") and len(load_lemset(file)) == 1
